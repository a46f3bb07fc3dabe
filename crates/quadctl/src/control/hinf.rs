//! Nonlinear H∞ attitude controller with integral action (paper §4, spec S21–S22).
//!
//! | code | paper | meaning | unit |
//! | --- | --- | --- | --- |
//! | `error` | e = η − ηr (ψ wrapped) | attitude error | rad |
//! | `sigma` | ∫e dt | integral of the error | rad·s |
//! | `a`, `b` | √(ω2² + 2ω1ω3)/ω1, ω3/ω1 | ratios of T = [ω1 I, √(ω2²+2ω1ω3) I, ω3 I] | 1/s, 1/s² |
//! | `s` | ė + a e + b σ | sliding-like variable | rad/s |
//! | `wu_inv2` | ωu⁻² | weight of the control effort | – |
//! | output | τ_ηa | generalised torque | N·m |
//!
//! (S21) τηa = M(η) η̈r + C(η, η̇) η̇ − M(η) (a ė + b e) − (C(η, η̇) + ωu⁻² I) s,
//! evaluated with the design model (nominal diagonal J) at the measured η, η̇. This is paper (28)
//! with the sign of the integral term corrected (docs/typos.md, typo 1); it equals the K-form
//! (S22) τηa = M η̈r + C η̇ − M (K_D ė + K_P e + K_I σ) without needing M⁻¹.
//!
//! Without integral action ω3 = 0 and σ ≡ 0 (a = ω2/ω1, b = 0).

use super::filter::AttitudeReference;
use super::integrator::{IntegralAction, Integrator};
use super::{AttitudeController, AttitudeInput};
use crate::error::{check, ControlError, ParamError};
use crate::model::kinematics::{attitude_error, EulerTrig};
use crate::model::{RotationalModel, RotationalTerms, VehicleParams};
use nalgebra::{Matrix3, Vector3};

const NAME: &str = "nonlinear H-infinity attitude";

/// The tuning of paper §6 (`[controller.hinf]`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct HinfTuning {
    /// ω1 (> 0).
    pub w1: f64,
    /// ω2 (> 0).
    pub w2: f64,
    /// ω3 (≥ 0), the weight of the integral state.
    pub w3: f64,
    /// ωu (> 0), the weight of the control effort.
    pub wu: f64,
}

impl Default for HinfTuning {
    /// ω1 = 0.1, ω2 = 3, ω3 = 9, ωu = 1.5 (paper §6).
    fn default() -> Self {
        Self {
            w1: 0.1,
            w2: 3.0,
            w3: 9.0,
            wu: 1.5,
        }
    }
}

/// The validated, immutable gains of (S21) (built by [`HinfGains::new`] only).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HinfGains {
    /// a = √(ω2² + 2 ω1 ω3) / ω1 [1/s].
    a: f64,
    /// b = ω3 / ω1 [1/s²]; 0 without integral action.
    b: f64,
    /// ωu⁻².
    wu_inv2: f64,
}

/// The linear gains of the K-form (S22) at one (η, η̇).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeedbackMatrices {
    /// K_D = a I + M⁻¹(C + ωu⁻² I).
    pub k_d: Matrix3<f64>,
    /// K_P = b I + a M⁻¹(C + ωu⁻² I).
    pub k_p: Matrix3<f64>,
    /// K_I = b M⁻¹(C + ωu⁻² I).
    pub k_i: Matrix3<f64>,
}

impl HinfGains {
    /// Gains of `tuning`; without integral action ω3 = 0 (then b = 0).
    ///
    /// # Errors
    /// A weight that is not finite, ω1, ω2, ωu not > 0, ω3 < 0, or a tuning whose gains
    /// overflow (or whose a or ωu⁻² underflow to 0); the parameter is named `w1`, `w2`, `w3` or
    /// `wu`.
    pub fn new(tuning: &HinfTuning, integral: IntegralAction) -> Result<Self, ParamError> {
        let w1 = check::positive("w1", tuning.w1)?;
        let w2 = check::positive("w2", tuning.w2)?;
        let w3 = check::non_negative("w3", tuning.w3)?;
        let wu = check::positive("wu", tuning.wu)?;
        let w3 = if integral.enabled() { w3 } else { 0.0 };
        let gains = Self {
            a: (w2 * w2 + 2.0 * w1 * w3).sqrt() / w1,
            b: w3 / w1,
            wu_inv2: 1.0 / (wu * wu),
        };
        // Extreme tunings (ω1 = 1e-300, ωu = 1e-200) overflow the gains: refuse them here
        // rather than fly a NaN. So are those that underflow a or ωu⁻² to 0 (ωu = 1e300): the
        // law would lose its damping.
        for (name, v, min) in [
            ("w1", gains.a, f64::MIN_POSITIVE),
            ("w1", gains.b, 0.0),
            ("wu", gains.wu_inv2, f64::MIN_POSITIVE),
        ] {
            if !(v.is_finite() && v >= min) {
                return Err(ParamError::new(
                    name,
                    crate::error::Rule::Other(
                        "this tuning overflows the gains a, b or 1/wu^2 of (S21), or \
                         underflows a or 1/wu^2 to 0"
                            .into(),
                    ),
                ));
            }
        }
        Ok(gains)
    }

    /// a = √(ω2² + 2 ω1 ω3) / ω1 [1/s].
    pub fn a(&self) -> f64 {
        self.a
    }

    /// b = ω3 / ω1 [1/s²]; 0 without integral action.
    pub fn b(&self) -> f64 {
        self.b
    }

    /// ωu⁻² [–].
    pub fn wu_inv2(&self) -> f64 {
        self.wu_inv2
    }

    /// The K-form gains (S22) for these M and C; `None` if M is singular.
    pub fn feedback_matrices(&self, terms: &RotationalTerms) -> Option<FeedbackMatrices> {
        let m_inv_c = terms
            .mass
            .cholesky()?
            .solve(&(terms.coriolis + Matrix3::identity() * self.wu_inv2));
        let id = Matrix3::identity();
        Some(FeedbackMatrices {
            k_d: id * self.a + m_inv_c,
            k_p: id * self.b + m_inv_c * self.a,
            k_i: m_inv_c * self.b,
        })
    }

    /// τηa of (S21) for error e, ė, integral σ and the model terms at (η, η̇) [N·m].
    #[inline]
    pub fn torque(
        &self,
        terms: &RotationalTerms,
        eta_dot: &Vector3<f64>,
        reference: &AttitudeReference,
        error: &Vector3<f64>,
        error_dot: &Vector3<f64>,
        sigma: &Vector3<f64>,
    ) -> Vector3<f64> {
        let s = error_dot + error * self.a + sigma * self.b;
        terms.mass * (reference.eta_ddot - error_dot * self.a - error * self.b)
            + terms.coriolis * (eta_dot - s)
            - s * self.wu_inv2
    }
}

/// The controller: gains, the design model, and its one piece of state, σ_η.
#[derive(Debug, Clone, PartialEq)]
pub struct HinfAttitude {
    gains: HinfGains,
    model: RotationalModel,
    /// σ_η [rad·s], integrated at h_att.
    sigma: Integrator,
}

impl HinfAttitude {
    /// A controller for the design `vehicle`, updated every `h_att` \[s\].
    ///
    /// # Errors
    /// A bad tuning (`w1` … `wu`, see [`HinfGains::new`]), `h_att` not > 0 (`step`).
    pub fn new(
        vehicle: &VehicleParams,
        tuning: &HinfTuning,
        h_att: f64,
        integral: IntegralAction,
    ) -> Result<Self, ParamError> {
        Ok(Self {
            gains: HinfGains::new(tuning, integral)?,
            model: vehicle.rotational_model(),
            sigma: Integrator::new(h_att, integral)?,
        })
    }

    /// The gains.
    pub fn gains(&self) -> &HinfGains {
        &self.gains
    }

    /// σ_η [rad·s].
    pub fn integral(&self) -> &Vector3<f64> {
        self.sigma.value()
    }

    /// Sets σ_η [rad·s] (for tests and warm starts).
    pub fn set_integral(&mut self, sigma: Vector3<f64>) {
        self.sigma.set(sigma);
    }
}

impl AttitudeController for HinfAttitude {
    fn reset(&mut self) {
        self.sigma.reset();
    }

    fn update(&mut self, input: &AttitudeInput) -> Result<Vector3<f64>, ControlError> {
        input.check_finite(NAME)?;
        // M and C depend on φ and θ only.
        let trig = EulerTrig::roll_pitch(&input.eta);
        let terms = self.model.terms(&trig, &input.eta_dot);
        let r = &input.reference;
        let e = attitude_error(&input.eta, &r.eta);
        let e_dot = input.eta_dot - r.eta_dot;
        let tau = self
            .gains
            .torque(&terms, &input.eta_dot, r, &e, &e_dot, self.sigma.value());
        // Guard: finite inputs can still overflow (e.g. η̈r of 1e300); a non-finite torque is
        // reported as an error before σ is advanced, so the controller state stays clean.
        if !tau.iter().all(|v| v.is_finite()) {
            return Err(ControlError::NonFiniteOutput {
                controller: NAME,
                what: "tau_eta",
            });
        }
        // Anti-windup (docs/control.md §2): σ_i frozen while the actuator clamps body torque i.
        self.sigma.advance(&e, input.torque_saturated);
        Ok(tau)
    }
}
