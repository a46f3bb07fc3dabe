//! The geometric SE(3) controller (docs/se3.md): RotorPy's `SE3Control` exactly (S33), with
//! the flatness feed-forward of Lee et al.'s full moment as an option (S34) and INDI as an
//! inner loop (S39–S40).
//!
//! ```text
//! F_d = m (−K_p e_p − K_v e_v + p̈_r + g e3);  U1 = F_d · R e3
//! R_d from b3_d = F_d/‖F_d‖ and ψ_r;  e_R = ½ vee(R_dᵀR − RᵀR_d)
//! τ = J (−k_R e_R − k_ω e_ω) + ω × Jω            (S33, e_ω = ω − (0, 0, ψ̇_r))
//! ```

use super::controller::{check_inputs, ControlColumns, ControlRecord, ControlRow, Controller};
use super::flatness::flat_attitude;
use super::indi::Indi;
use crate::error::{check, ControlError, ParamError};
use crate::model::kinematics::euler_from_rotation;
use crate::signals::{Actuation, Measurement, Reference};
use nalgebra::{Matrix3, Vector3};

const NAME: &str = "se3";

/// The gains of (S33): K_p \[s⁻²\], K_v \[s⁻¹\] per axis, k_R \[s⁻²\], k_ω \[s⁻¹\] (they
/// multiply J, so they are independent of the vehicle's size).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Se3Gains {
    kp: Vector3<f64>,
    kv: Vector3<f64>,
    k_r: f64,
    k_omega: f64,
}

impl Se3Gains {
    /// RotorPy's defaults (its Hummingbird values): K_p = diag(6.5, 6.5, 15),
    /// K_v = diag(4, 4, 9), k_R = 544, k_ω = 46.64.
    pub const ROTORPY: Self = Self {
        kp: Vector3::new(6.5, 6.5, 15.0),
        kv: Vector3::new(4.0, 4.0, 9.0),
        k_r: 544.0,
        k_omega: 46.64,
    };

    /// Checked gains.
    ///
    /// # Errors
    /// Any gain not finite and > 0 (named `kp[i]`, `kv[i]`, `k_r`, `k_omega`).
    pub fn new(kp: [f64; 3], kv: [f64; 3], k_r: f64, k_omega: f64) -> Result<Self, ParamError> {
        check::positive_all("kp", &kp)?;
        check::positive_all("kv", &kv)?;
        check::positive("k_r", k_r)?;
        check::positive("k_omega", k_omega)?;
        Ok(Self {
            kp: kp.into(),
            kv: kv.into(),
            k_r,
            k_omega,
        })
    }

    /// K_p \[s⁻²\].
    pub fn kp(&self) -> Vector3<f64> {
        self.kp
    }

    /// K_v \[s⁻¹\].
    pub fn kv(&self) -> Vector3<f64> {
        self.kv
    }

    /// k_R \[s⁻²\].
    pub fn k_r(&self) -> f64 {
        self.k_r
    }

    /// k_ω \[s⁻¹\].
    pub fn k_omega(&self) -> f64 {
        self.k_omega
    }
}

/// `se3.feedforward`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Feedforward {
    /// RotorPy's law: no rate feed-forward but ψ̇_r (S33).
    #[default]
    None,
    /// The reference body rate and acceleration from jerk and snap, Lee et al.'s moment (S34).
    Flatness,
}
crate::error::word_enum!(Feedforward {
    None = "none",
    Flatness = "flatness",
});

/// What the SE(3) law knows of the vehicle: the design model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Se3Vehicle {
    /// m \[kg\].
    pub mass: f64,
    /// g [m/s²].
    pub gravity: f64,
    /// J [kg·m²] (the design inertia).
    pub inertia: Matrix3<f64>,
}

/// The SE(3) controller.
#[derive(Debug, Clone)]
pub struct Se3Control {
    gains: Se3Gains,
    feedforward: Feedforward,
    vehicle: Se3Vehicle,
    indi: Option<Indi>,
    period: f64,
    record: ControlRecord,
}

impl Se3Control {
    /// The law with `gains` and `feedforward`, run every `period` \[s\]; `indi` replaces the PD
    /// moment by the INDI inner loop.
    ///
    /// # Errors
    /// A mass, g or period not finite and > 0; an inertia not finite.
    pub fn new(
        gains: Se3Gains,
        feedforward: Feedforward,
        vehicle: Se3Vehicle,
        indi: Option<Indi>,
        period: f64,
    ) -> Result<Self, ParamError> {
        check::positive("mass", vehicle.mass)?;
        check::positive("gravity", vehicle.gravity)?;
        check::finite_all("inertia", vehicle.inertia.as_slice())?;
        check::positive("period", period)?;
        Ok(Self {
            gains,
            feedforward,
            vehicle,
            indi,
            period,
            record: ControlRecord::at_rest(Vector3::zeros()),
        })
    }

    /// The gains.
    pub fn gains(&self) -> &Se3Gains {
        &self.gains
    }

    /// The law's thrust and body torque for `m` and `r`, without touching any state but the
    /// INDI filters: (U1 \[N\], τ \[N·m\], R_d).
    fn law(
        &mut self,
        m: &Measurement,
        r: &Reference,
    ) -> Result<(f64, Vector3<f64>, Matrix3<f64>), ControlError> {
        let g = &self.gains;
        let v = &self.vehicle;
        let rot = m.attitude.to_rotation_matrix().into_inner();
        let e_p = m.position - r.position;
        let e_v = m.velocity - r.velocity;
        let e3 = Vector3::z();
        let f_d = (-g.kp.component_mul(&e_p) - g.kv.component_mul(&e_v)
            + r.acceleration
            + e3 * v.gravity)
            * v.mass;
        let b3 = rot.column(2).into_owned();
        let u1 = f_d.dot(&b3);
        let norm = f_d.norm();
        if !(norm > 0.0 && norm.is_finite()) {
            return Err(ControlError::NonFiniteOutput {
                controller: NAME,
                what: "b3_d (the desired force is zero)",
            });
        }
        let b3_d = f_d / norm;
        let (s, c) = r.yaw.sin_cos();
        let omega = m.body_rate;
        let (rot_d, alpha_ff, e_w) = match self.feedforward {
            Feedforward::None => {
                let c1 = Vector3::new(c, s, 0.0);
                let b2_d = unit(b3_d.cross(&c1))?;
                let b1_d = b2_d.cross(&b3_d);
                let rot_d = Matrix3::from_columns(&[b1_d, b2_d, b3_d]);
                let e_w = omega - Vector3::new(0.0, 0.0, r.yaw_rate);
                (rot_d, Vector3::zeros(), e_w)
            }
            Feedforward::Flatness => {
                let y_c = Vector3::new(-s, c, 0.0);
                let b1_d = unit(y_c.cross(&b3_d))?;
                let b2_d = b3_d.cross(&b1_d);
                let rot_d = Matrix3::from_columns(&[b1_d, b2_d, b3_d]);
                let flat = flat_attitude(r, v.gravity).ok_or(ControlError::NonFiniteOutput {
                    controller: NAME,
                    what: "the flat attitude of the reference",
                })?;
                let to_body = rot.transpose() * rot_d;
                let w_r = to_body * flat.body_rate;
                let alpha_ff = to_body * flat.body_acceleration - omega.cross(&w_r);
                (rot_d, alpha_ff, omega - w_r)
            }
        };
        let s_mat = (rot_d.transpose() * rot - rot.transpose() * rot_d) * 0.5;
        let e_r = Vector3::new(s_mat[(2, 1)], s_mat[(0, 2)], s_mat[(1, 0)]);
        let alpha_d = -e_r * g.k_r - e_w * g.k_omega + alpha_ff;
        let tau = match &mut self.indi {
            None => v.inertia * alpha_d + omega.cross(&(v.inertia * omega)),
            Some(indi) => indi.torque(&alpha_d, m),
        };
        Ok((u1, tau, rot_d))
    }
}

/// `v/‖v‖`, or the error of a degenerate desired frame.
fn unit(v: Vector3<f64>) -> Result<Vector3<f64>, ControlError> {
    let n = v.norm();
    if n > 0.0 && n.is_finite() {
        Ok(v / n)
    } else {
        Err(ControlError::NonFiniteOutput {
            controller: NAME,
            what: "the desired frame (the thrust axis is along the heading axis)",
        })
    }
}

impl Controller for Se3Control {
    fn name(&self) -> &str {
        NAME
    }

    fn period(&self) -> f64 {
        self.period
    }

    fn reset(&mut self, measurement: &Measurement) {
        if let Some(indi) = &mut self.indi {
            indi.reset();
        }
        self.record = ControlRecord::at_rest(measurement.eta);
    }

    fn update(
        &mut self,
        _t: f64,
        measurement: &Measurement,
        reference: &Reference,
    ) -> Result<Actuation, ControlError> {
        check_inputs(NAME, measurement, reference)?;
        let (thrust, torque, rot_d) = self.law(measurement, reference)?;
        if !(thrust.is_finite() && torque.iter().all(|x| x.is_finite())) {
            return Err(ControlError::NonFiniteOutput {
                controller: NAME,
                what: "wrench",
            });
        }
        let eta_d = euler_from_rotation(&rot_d);
        self.record = ControlRecord {
            attitude_ref: eta_d,
            attitude_cmd: eta_d,
            thrust_cmd: thrust,
            torque_cmd: torque,
            outer_update: true,
            thrust_limited: false,
            tilt_limited: false,
        };
        Ok(Actuation::Wrench { thrust, torque })
    }

    fn record(&self) -> ControlRecord {
        self.record
    }

    fn columns(&self) -> Option<ControlColumns> {
        Some(if self.indi.is_some() {
            ControlColumns::FLAT_WRENCH_INDI
        } else {
            ControlColumns::FLAT_WRENCH
        })
    }

    fn fill_row(&self, row: &mut ControlRow) {
        if let Some(indi) = &self.indi {
            row.alpha_filtered = indi.alpha_filtered();
        }
    }
}

/// `se3.inner`: the moment law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Se3Inner {
    /// RotorPy's PD moment with ω × Jω (S33).
    #[default]
    Pd,
    /// INDI on the angular acceleration the PD law asks (S40).
    Indi,
}
crate::error::word_enum!(Se3Inner {
    Pd = "pd",
    Indi = "indi",
});

/// `[controller.se3.indi]`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct Se3IndiSettings {
    /// Butterworth cut-off f_c \[Hz\] (S39; default 8).
    pub cutoff_hz: f64,
}

impl Default for Se3IndiSettings {
    fn default() -> Self {
        Self { cutoff_hz: 8.0 }
    }
}

/// `[controller.se3]` as a scenario gives it (docs/se3.md): RotorPy's gains by default; `k_r`
/// and `k_omega` left unset take the vehicle preset's.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct Se3Settings {
    /// K_p \[s⁻²\].
    pub kp: [f64; 3],
    /// K_v \[s⁻¹\].
    pub kv: [f64; 3],
    /// k_R \[s⁻²\]; unset: the preset's (RotorPy's 544).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub k_r: Option<f64>,
    /// k_ω \[s⁻¹\]; unset: the preset's (RotorPy's 46.64).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub k_omega: Option<f64>,
    /// `none` (S33) or `flatness` (S34).
    pub feedforward: Feedforward,
    /// `pd` (S33) or `indi` (S40).
    pub inner: Se3Inner,
    /// `[controller.se3.indi]`.
    pub indi: Se3IndiSettings,
}

impl Default for Se3Settings {
    fn default() -> Self {
        let g = Se3Gains::ROTORPY;
        Self {
            kp: g.kp.into(),
            kv: g.kv.into(),
            k_r: None,
            k_omega: None,
            feedforward: Feedforward::None,
            inner: Se3Inner::Pd,
            indi: Se3IndiSettings::default(),
        }
    }
}
