//! The baseline: integral backstepping (Bouabdallah & Siegwart, IROS 2007; docs/control.md §5, S23).
//!
//! | code | paper | meaning | unit |
//! | --- | --- | --- | --- |
//! | `e1` | e₁ = q_d − q | tracking error (**desired − actual**, as in that paper) | m, rad |
//! | `chi` | χ = ∫ e₁ dt | integral of the error | m·s, rad·s |
//! | `e2` | e₂ = q̇_d + c₁e₁ + λχ − q̇ | virtual-control error | m/s, rad/s |
//! | `v` | v = q̈_d + (1 − c₁² + λ)e₁ + (c₁ + c₂)e₂ − c₁λχ | desired acceleration | m/s², rad/s² |
//! | `c1`, `c2`, `lambda` | c₁, c₂, λ | gains per coordinate | 1/s, 1/s, 1/s² |
//!
//! With V = ½(e₁² + e₂² + λχ²), V̇ = −c₁e₁² − c₂e₂². As state feedback,
//! v = q̈_d + (1 + λ + c₁c₂) e₁ + (c₁ + c₂) ė₁ + c₂λ χ, which [`gain_match`] uses to give the
//! baseline the same linear feedback at hover as the cascade (the default gains).
//!
//! Position (at Δt): U1 = clamp(m (g + v_z)/(cθcφ)), ū = m [v_x, v_y] / max(U1, 0.1 m g), then
//! the tilt limit and inversion of (S19). Attitude (at h_att), on Bouabdallah's simplified model:
//! τφ = Ixx v_φ − (Iyy − Izz) θ̇ψ̇, τθ = Iyy v_θ − (Izz − Ixx) φ̇ψ̇, τψ = Izz v_ψ − (Ixx − Iyy) φ̇θ̇,
//! sent to the plant as generalised torques through the same actuator (S9).

use super::integrator::{IntegralAction, Integrator};
use super::inversion::position_command;
use super::{
    check_position_inputs, AttitudeController, AttitudeInput, CommandLimits, PositionCommand,
    PositionController,
};
use crate::control::reference::THRUST_DIVISOR_FLOOR;
use crate::error::{check, ControlError, ParamError};
use crate::model::kinematics::wrap_angle;
use crate::model::VehicleParams;
use crate::signals::{Measurement, Reference};
use nalgebra::{Vector2, Vector3};

const POSITION: &str = "backstepping position";
const ATTITUDE: &str = "backstepping attitude";

/// The gains of one coordinate.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AxisGains {
    /// c₁ > 0 [1/s].
    pub c1: f64,
    /// c₂ > 0 [1/s].
    pub c2: f64,
    /// λ ≥ 0 [1/s²] (0 without integral action).
    pub lambda: f64,
}

impl AxisGains {
    /// From `[c1, c2, lambda]` of the coordinate `name` (`z`, `phi`), validated.
    ///
    /// # Errors
    /// c₁ or c₂ not > 0, λ < 0, or not finite; the parameter is named `name[i]`.
    pub fn new(name: &str, g: [f64; 3]) -> Result<Self, ParamError> {
        Ok(Self {
            c1: check::positive(&format!("{name}[0]"), g[0])?,
            c2: check::positive(&format!("{name}[1]"), g[1])?,
            lambda: check::non_negative(&format!("{name}[2]"), g[2])?,
        })
    }

    /// The same gains with λ = 0 (no integral action).
    pub fn without_integral(self) -> Self {
        Self {
            lambda: 0.0,
            ..self
        }
    }

    /// (S23): v for error e₁ = q_d − q, rate error ė₁ = q̇_d − q̇, acceleration q̈_d and χ.
    #[inline]
    pub fn desired_acceleration(&self, e1: f64, e1_dot: f64, qd_ddot: f64, chi: f64) -> f64 {
        let (c1, c2, l) = (self.c1, self.c2, self.lambda);
        let e2 = e1_dot + c1 * e1 + l * chi;
        qd_ddot + (1.0 - c1 * c1 + l) * e1 + (c1 + c2) * e2 - c1 * l * chi
    }

    /// The state-feedback form (k_p, k_d, k_i) = (1 + λ + c₁c₂, c₁ + c₂, c₂λ).
    pub fn feedback(&self) -> [f64; 3] {
        [
            1.0 + self.lambda + self.c1 * self.c2,
            self.c1 + self.c2,
            self.c2 * self.lambda,
        ]
    }
}

/// The gains (c₁, c₂, λ) whose feedback (S23) is (k_p, k_d, k_i): the real root c₁ ∈ (0, k_d)
/// of c₁³ − 2k_d c₁² + (k_d² + k_p − 1) c₁ + k_i − (k_p − 1) k_d = 0 with c₂ = k_d − c₁ > 0 and
/// λ = k_i / c₂ ≥ 0, the smallest c₁ if several (docs/control.md §5). `None` if there is none.
pub fn gain_match(k_p: f64, k_d: f64, k_i: f64) -> Option<AxisGains> {
    let f = |c: f64| {
        c * c * c - 2.0 * k_d * c * c + (k_d * k_d + k_p - 1.0) * c + k_i - (k_p - 1.0) * k_d
    };
    // Scan (0, k_d) for the first sign change, then bisect it to full precision.
    let n = 100_000;
    let mut lo = 0.0;
    for i in 1..n {
        let hi = k_d * i as f64 / n as f64;
        if f(lo) == 0.0 || f(lo).signum() != f(hi).signum() {
            let (mut a, mut b) = (lo, hi);
            for _ in 0..200 {
                let mid = 0.5 * (a + b);
                if f(a).signum() == f(mid).signum() {
                    a = mid;
                } else {
                    b = mid;
                }
            }
            let c1 = 0.5 * (a + b);
            let c2 = k_d - c1;
            let lambda = k_i / c2;
            return (c1 > 0.0 && c2 > 0.0 && lambda >= 0.0).then_some(AxisGains { c1, c2, lambda });
        }
        lo = hi;
    }
    None
}

/// `[controller.backstepping]`: `[c1, c2, lambda]` per coordinate.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct BacksteppingGains {
    /// x.
    pub x: [f64; 3],
    /// y.
    pub y: [f64; 3],
    /// z.
    pub z: [f64; 3],
    /// φ.
    pub phi: [f64; 3],
    /// θ.
    pub theta: [f64; 3],
    /// ψ.
    pub psi: [f64; 3],
}

impl Default for BacksteppingGains {
    /// The gain-matched defaults of docs/control.md §5 (same linear feedback at hover as the default
    /// cascade at Δt = 0.05 s), as tabled there.
    fn default() -> Self {
        Self {
            x: [1.3094, 5.8484, 0.7212],
            y: [1.3094, 5.8484, 0.7212],
            z: [2.3166, 5.2131, 2.9006],
            phi: [32.8507, 111.1238, 89.9898],
            theta: [32.8507, 111.1238, 89.9898],
            psi: [32.8175, 52.9559, 89.9220],
        }
    }
}

impl BacksteppingGains {
    /// The position gains [x, y, z], validated; λ = 0 without integral action.
    ///
    /// # Errors
    /// The first bad gain, named `x[1]` etc.
    pub fn position(&self, integral: bool) -> Result<[AxisGains; 3], ParamError> {
        axes([("x", self.x), ("y", self.y), ("z", self.z)], integral)
    }

    /// The attitude gains [φ, θ, ψ], validated; λ = 0 without integral action.
    ///
    /// # Errors
    /// The first bad gain, named `phi[1]` etc.
    pub fn attitude(&self, integral: bool) -> Result<[AxisGains; 3], ParamError> {
        axes(
            [("phi", self.phi), ("theta", self.theta), ("psi", self.psi)],
            integral,
        )
    }
}

fn axes(named: [(&str, [f64; 3]); 3], integral: bool) -> Result<[AxisGains; 3], ParamError> {
    let mut out = [AxisGains::default(); 3];
    for (slot, (name, values)) in out.iter_mut().zip(named) {
        let g = AxisGains::new(name, values)?;
        *slot = if integral { g } else { g.without_integral() };
    }
    Ok(out)
}

/// The position part, with its integrals χ = [χx, χy, χz].
#[derive(Debug, Clone, PartialEq)]
pub struct BacksteppingPosition {
    vehicle: VehicleParams,
    gains: [AxisGains; 3],
    limits: CommandLimits,
    /// χ = [χx, χy, χz] [m·s], integrated at Δt.
    chi: Integrator,
}

impl BacksteppingPosition {
    /// The position part for the design `vehicle`, updated every `step` = Δt \[s\].
    ///
    /// # Errors
    /// A bad gain (`x[1]`, …), `step` not > 0 (`step`).
    pub fn new(
        vehicle: &VehicleParams,
        gains: &BacksteppingGains,
        limits: &CommandLimits,
        step: f64,
        integral: IntegralAction,
    ) -> Result<Self, ParamError> {
        Ok(Self {
            vehicle: *vehicle,
            gains: gains.position(integral.enabled())?,
            limits: *limits,
            chi: Integrator::new(step, integral)?,
        })
    }

    /// χ [m·s].
    pub fn integral(&self) -> &Vector3<f64> {
        self.chi.value()
    }

    /// Sets χ [m·s] (for tests and warm starts).
    pub fn set_integral(&mut self, chi: Vector3<f64>) {
        self.chi.set(chi);
    }
}

impl PositionController for BacksteppingPosition {
    fn reset(&mut self) {
        self.chi.reset();
    }

    fn update(&mut self, m: &Measurement, r: &Reference) -> Result<PositionCommand, ControlError> {
        check_position_inputs(POSITION, m, r)?;
        let e1 = r.position - m.position;
        let e1_dot = r.velocity - m.velocity;
        let v = Vector3::from_fn(|i, _| {
            self.gains[i].desired_acceleration(
                e1[i],
                e1_dot[i],
                r.acceleration[i],
                self.chi.value()[i],
            )
        });
        let mass = self.vehicle.mass();
        let g = self.vehicle.gravity();
        let cos_tilt = m.eta[0].cos() * m.eta[1].cos();
        let (thrust, thrust_limited) = self.limits.clamp_thrust(mass * (g + v.z) / cos_tilt);
        // The floor guards the division when a downward step asks for near free fall
        // (docs/control.md §5); `f64::max` would turn a NaN thrust into the floor, so a NaN is kept.
        let divisor = if thrust.is_nan() {
            thrust
        } else {
            thrust.max(THRUST_DIVISOR_FLOOR * mass * g)
        };
        let u_bar = Vector2::new(v.x, v.y) * (mass / divisor);
        let command = position_command(
            POSITION,
            thrust,
            thrust_limited,
            u_bar,
            m.eta[2],
            r.yaw,
            self.limits.tilt_max(),
        )?;
        // χ after the control of this sample; anti-windup freezes χx, χy at the tilt limit and
        // χz at the thrust limit (docs/control.md §2).
        self.chi.advance(&e1, command.limited_axes());
        Ok(command)
    }
}

/// The attitude part, with its integrals χ = [χφ, χθ, χψ].
#[derive(Debug, Clone, PartialEq)]
pub struct BacksteppingAttitude {
    inertia: Vector3<f64>,
    gains: [AxisGains; 3],
    /// χ = [χφ, χθ, χψ] [rad·s], integrated at h_att.
    chi: Integrator,
}

impl BacksteppingAttitude {
    /// The attitude part for the design `vehicle`, updated every `h_att` \[s\].
    ///
    /// # Errors
    /// A bad gain (`phi[1]`, …), `h_att` not > 0 (`step`).
    pub fn new(
        vehicle: &VehicleParams,
        gains: &BacksteppingGains,
        h_att: f64,
        integral: IntegralAction,
    ) -> Result<Self, ParamError> {
        Ok(Self {
            inertia: vehicle.inertia(),
            gains: gains.attitude(integral.enabled())?,
            chi: Integrator::new(h_att, integral)?,
        })
    }

    /// χ [rad·s].
    pub fn integral(&self) -> &Vector3<f64> {
        self.chi.value()
    }

    /// Sets χ [rad·s] (for tests and warm starts).
    pub fn set_integral(&mut self, chi: Vector3<f64>) {
        self.chi.set(chi);
    }
}

impl AttitudeController for BacksteppingAttitude {
    fn reset(&mut self) {
        self.chi.reset();
    }

    fn update(&mut self, input: &AttitudeInput) -> Result<Vector3<f64>, ControlError> {
        input.check_finite(ATTITUDE)?;
        let r = &input.reference;
        let mut e1 = r.eta - input.eta;
        e1[2] = wrap_angle(e1[2]);
        let e1_dot = r.eta_dot - input.eta_dot;
        let v = Vector3::from_fn(|i, _| {
            self.gains[i].desired_acceleration(e1[i], e1_dot[i], r.eta_ddot[i], self.chi.value()[i])
        });
        let (ixx, iyy, izz) = (self.inertia.x, self.inertia.y, self.inertia.z);
        let d = &input.eta_dot;
        let tau = Vector3::new(
            ixx * v.x - (iyy - izz) * d.y * d.z,
            iyy * v.y - (izz - ixx) * d.x * d.z,
            izz * v.z - (ixx - iyy) * d.x * d.y,
        );
        // Guard: as above, an overflowed torque is an error, not a command.
        if !tau.iter().all(|x| x.is_finite()) {
            return Err(ControlError::NonFiniteOutput {
                controller: ATTITUDE,
                what: "tau_eta",
            });
        }
        // Anti-windup (docs/control.md §2): χ_i frozen while the actuator clamps body torque i.
        self.chi.advance(&e1, input.torque_saturated);
        Ok(tau)
    }
}
