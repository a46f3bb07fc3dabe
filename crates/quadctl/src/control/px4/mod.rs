//! The PX4 multicopter cascade (docs/px4.md, S35–S38), in z-up frames and physical units:
//! position P → velocity PID → thrust vector ([`position`]) every `position_period_s`; the
//! attitude loop ([`attitude`]) and the rate PID ([`rate`]) or INDI (S40) every update.
//!
//! PX4's rate gains are in normalised torque; [`torque_authority`] converts them to N·m the
//! way PX4's allocation normalises its effectiveness matrix, from the nominal rotors.

pub mod attitude;
pub mod position;
pub mod rate;
mod settings;

pub use settings::{Px4Gains, Px4Settings, RateLaw};

use super::controller::{check_inputs, ControlColumns, ControlRecord, ControlRow, Controller};
use super::indi::Indi;
use crate::error::{ControlError, ParamError};
use crate::model::allocation::allocation_matrix;
use crate::model::kinematics::euler_from_rotation;
use crate::model::rotors::RotorParams;
use crate::signals::{Actuation, Limit, Measurement, Reference};
use attitude::rate_setpoint;
use nalgebra::Vector3;
use position::{PositionSetpoint, Px4Position};
use rate::Px4Rate;

const NAME: &str = "px4";

/// S \[N·m per unit of normalised torque\] (roll, pitch, yaw): the authority PX4's allocation
/// gives a normalised torque on these rotors (S38). The mixer is the inverse of the
/// effectiveness B = T_max,i A (A of S27); its roll and pitch columns are scaled by
/// s = max over both of √(‖col‖²/(n/2)) (n the rotors that column uses), its yaw column by its
/// largest entry; a normalised torque τ_n then produces τ_n / s. For a symmetric quad at arm
/// l: x layout 2 T_max,i l, plus layout √2 T_max,i l, and 4 T_max,i k_m/k_η on yaw.
pub fn torque_authority(rotors: &RotorParams) -> Vector3<f64> {
    let t_max = rotors.k_eta * rotors.speed_max * rotors.speed_max;
    let b = allocation_matrix(&rotors.geometry, rotors.k_m / rotors.k_eta) * t_max;
    let Some(mix) = b.try_inverse() else {
        return Vector3::zeros();
    };
    let scale_rp = (1..3)
        .map(|axis| {
            let col = mix.column(axis);
            let used = col.iter().filter(|x| x.abs() > 1e-12 * col.amax()).count() as f64;
            (col.norm_squared() / (used / 2.0)).sqrt()
        })
        .fold(0.0, f64::max);
    let scale_y = mix.column(3).iter().fold(0.0_f64, |m, x| m.max(*x));
    Vector3::new(1.0 / scale_rp, 1.0 / scale_rp, 1.0 / scale_y)
}

/// The inner loop after the attitude loop. One per controller, never in a collection: the
/// variants stay inline (no pointer in the hot loop) whatever their sizes.
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)]
enum Inner {
    Pid(Px4Rate),
    /// INDI with its rate gain K_rate \[s⁻¹\] (S40: α_d = K_rate (ω_sp − ω_f)).
    Indi(Indi, Vector3<f64>),
}

/// The PX4 cascade as a [`Controller`].
#[derive(Debug, Clone)]
pub struct Px4Control {
    gains: Px4Gains,
    period: f64,
    position_every: u64,
    count: u64,
    position: Px4Position,
    inner: Inner,
    setpoint: Option<PositionSetpoint>,
    /// The attitude set-point of `setpoint` as Euler angles (for the record) \[rad\].
    setpoint_euler: Vector3<f64>,
    record: ControlRecord,
}

impl Px4Control {
    /// The cascade of `gains` for a vehicle of `mass` \[kg\] under `gravity` [m/s²], updated
    /// every `period` \[s\] (the position loop every `gains`' position period, a whole multiple
    /// of it); with `indi`, that INDI loop is the inner loop (S40), else PX4's rate PID (S38).
    ///
    /// # Errors
    /// A period not finite and > 0; a position period that is not a whole multiple of it (named
    /// `position_period_s`), a filter cut-off at or above the Nyquist frequency.
    pub fn new(
        gains: Px4Gains,
        mass: f64,
        gravity: f64,
        period: f64,
        indi: Option<Indi>,
    ) -> Result<Self, ParamError> {
        crate::error::check::positive("period", period)?;
        // The position loop on the controller's own grid, as every period sits on the plant's.
        let every = crate::grid::steps(
            "position_period_s",
            gains.position_period,
            period,
            "controller.period_s",
        )?;
        if every == 0 {
            return Err(ParamError::new(
                "position_period_s",
                crate::error::Rule::NotOnGrid {
                    value: gains.position_period,
                    step: period,
                    step_name: "controller.period_s".into(),
                },
            ));
        }
        let position = Px4Position::new(gains, mass, gravity, gains.position_period)?;
        // The inner loop is INDI exactly when one is given ([`RateLaw`] chooses in the scenario).
        let inner = match indi {
            None => Inner::Pid(
                Px4Rate::new(gains.rate_gains(), gains.rate_d_cutoff_hz, period).map_err(
                    |mut e| {
                        e.name = "rate_d_cutoff_hz".into();
                        e
                    },
                )?,
            ),
            Some(indi) => Inner::Indi(indi, gains.indi_rate_gain),
        };
        Ok(Self {
            gains,
            period,
            position_every: every,
            count: 0,
            position,
            inner,
            setpoint: None,
            setpoint_euler: Vector3::zeros(),
            record: ControlRecord::at_rest(Vector3::zeros()),
        })
    }

    /// The set-points of the last position update.
    pub fn setpoint(&self) -> Option<&PositionSetpoint> {
        self.setpoint.as_ref()
    }

    /// The velocity integrator I_v [m/s²].
    pub fn velocity_integral(&self) -> Vector3<f64> {
        self.position.integral()
    }

    /// The rate integrator I_ω [normalised torque] (zero with INDI).
    pub fn rate_integral(&self) -> Vector3<f64> {
        match &self.inner {
            Inner::Pid(r) => r.integral(),
            Inner::Indi(..) => Vector3::zeros(),
        }
    }
}

impl Controller for Px4Control {
    fn name(&self) -> &str {
        NAME
    }

    fn period(&self) -> f64 {
        self.period
    }

    fn reset(&mut self, measurement: &Measurement) {
        self.count = 0;
        self.position.reset();
        match &mut self.inner {
            Inner::Pid(r) => r.reset(),
            Inner::Indi(i, _) => i.reset(),
        }
        self.setpoint = None;
        self.record = ControlRecord::at_rest(measurement.eta);
    }

    fn update(
        &mut self,
        _t: f64,
        m: &Measurement,
        r: &Reference,
    ) -> Result<Actuation, ControlError> {
        check_inputs(NAME, m, r)?;
        let outer = self.count.is_multiple_of(self.position_every);
        self.count += 1;
        let sp = match self.setpoint {
            Some(sp) if !outer => sp,
            _ => {
                let sp = self.position.update(m, r, m.feedback.wrench[0]);
                self.setpoint = Some(sp);
                self.setpoint_euler =
                    euler_from_rotation(&sp.attitude.to_rotation_matrix().into_inner());
                sp
            }
        };
        let rate_sp = rate_setpoint(
            &self.gains.attitude_gains(),
            &m.attitude,
            &sp.attitude,
            r.yaw_rate,
        );
        let torque_limits: [Limit; 3] = [
            m.feedback.wrench[1],
            m.feedback.wrench[2],
            m.feedback.wrench[3],
        ];
        let torque = match &mut self.inner {
            Inner::Pid(rate) => rate.update(&rate_sp, &m.body_rate, torque_limits),
            Inner::Indi(indi, k_rate) => {
                indi.observe(m);
                let alpha_d = k_rate.component_mul(&(rate_sp - indi.rate_filtered()));
                indi.command(&alpha_d)
            }
        };
        if !(sp.thrust.is_finite() && torque.iter().all(|x| x.is_finite())) {
            return Err(ControlError::NonFiniteOutput {
                controller: NAME,
                what: "wrench",
            });
        }
        let eta_d = self.setpoint_euler;
        self.record = ControlRecord {
            attitude_ref: eta_d,
            attitude_cmd: eta_d,
            thrust_cmd: sp.thrust,
            torque_cmd: torque,
            outer_update: outer,
            thrust_limited: sp.thrust_limited,
            tilt_limited: sp.tilt_limited,
        };
        Ok(Actuation::Wrench {
            thrust: sp.thrust,
            torque,
        })
    }

    fn record(&self) -> ControlRecord {
        self.record
    }

    fn columns(&self) -> Option<ControlColumns> {
        Some(match self.inner {
            Inner::Pid(_) => ControlColumns::FLAT_WRENCH,
            Inner::Indi(..) => ControlColumns::FLAT_WRENCH_INDI,
        })
    }

    fn fill_row(&self, row: &mut ControlRow) {
        if let Inner::Indi(indi, _) = &self.inner {
            row.alpha_filtered = indi.alpha_filtered();
        }
    }
}
