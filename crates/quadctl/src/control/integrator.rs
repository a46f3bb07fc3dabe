//! The integral states of the controllers — σ of the E-SSPC and of the H∞ law, χ of
//! backstepping — with the one update rule they share (docs/control.md §2, S13, S21, S23):
//! after each update, x_i ← x_i + step · e_i, unless integral action is off, or anti-windup is
//! on and the limit of axis i's channel was active at this update.

use crate::error::{check, ParamError};
use nalgebra::Vector3;

/// Whether a controller integrates its errors, and whether it freezes an integral while that
/// channel is limited (anti-windup, `docs/control.md` §2; the paper has none).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum IntegralAction {
    /// No integral state (σ ≡ 0; the H∞ law then has ω3 = 0, backstepping λ = 0).
    Off,
    /// Integrals advance at every update (the paper's).
    #[default]
    On,
    /// Integrals advance except on the axes whose channel hit its limit at this update.
    OnWithAntiWindup,
}

impl IntegralAction {
    /// From the two keys `controller.integral_action` and `controller.anti_windup` (anti-windup
    /// has no effect without integral action).
    pub fn new(integral_action: bool, anti_windup: bool) -> Self {
        match (integral_action, anti_windup) {
            (false, _) => IntegralAction::Off,
            (true, false) => IntegralAction::On,
            (true, true) => IntegralAction::OnWithAntiWindup,
        }
    }

    /// Integral states exist and advance.
    pub fn enabled(self) -> bool {
        self != IntegralAction::Off
    }

    /// Limited channels freeze their integral.
    pub fn anti_windup(self) -> bool {
        self == IntegralAction::OnWithAntiWindup
    }
}

/// Three integrals and their update rule.
#[derive(Debug, Clone, PartialEq)]
pub struct Integrator {
    value: Vector3<f64>,
    /// The controller's sample time [s].
    step: f64,
    enabled: bool,
    anti_windup: bool,
}

impl Integrator {
    /// Integrals of errors sampled every `step` \[s\].
    ///
    /// # Errors
    /// `step` not finite and > 0 (parameter `step`).
    pub fn new(step: f64, action: IntegralAction) -> Result<Self, ParamError> {
        Ok(Self {
            value: Vector3::zeros(),
            step: check::positive("step", step)?,
            enabled: action.enabled(),
            anti_windup: action.anti_windup(),
        })
    }

    /// The integrals [error unit · s].
    pub fn value(&self) -> &Vector3<f64> {
        &self.value
    }

    /// Sets the integrals (for tests and warm starts).
    pub fn set(&mut self, value: Vector3<f64>) {
        self.value = value;
    }

    /// Zeroes them.
    pub fn reset(&mut self) {
        self.value = Vector3::zeros();
    }

    /// Adds step · error, axis by axis; with anti-windup, an axis whose channel is `limited`
    /// is frozen, so that the integral does not grow on an error the limit keeps from being
    /// removed. Called only after a successful update (never on a refused or non-finite one).
    #[inline]
    pub fn advance(&mut self, error: &Vector3<f64>, limited: [bool; 3]) {
        if !self.enabled {
            return;
        }
        for i in 0..3 {
            if !(self.anti_windup && limited[i]) {
                self.value[i] += self.step * error[i];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrates_freezes_limited_axes_only_with_anti_windup_and_can_be_off() {
        let e = Vector3::new(1.0, 2.0, 3.0);
        let mut i = Integrator::new(0.5, IntegralAction::OnWithAntiWindup).unwrap();
        i.advance(&e, [false, true, false]);
        assert_eq!(*i.value(), Vector3::new(0.5, 0.0, 1.5));
        let mut no_aw = Integrator::new(0.5, IntegralAction::On).unwrap();
        no_aw.advance(&e, [true, true, true]);
        assert_eq!(*no_aw.value(), Vector3::new(0.5, 1.0, 1.5));
        let mut off = Integrator::new(0.5, IntegralAction::Off).unwrap();
        off.advance(&e, [false; 3]);
        assert_eq!(*off.value(), Vector3::zeros());
        assert_eq!(
            Integrator::new(0.0, IntegralAction::On).unwrap_err().name,
            "step"
        );
        assert_eq!(IntegralAction::new(false, true), IntegralAction::Off);
        assert_eq!(
            IntegralAction::new(true, true),
            IntegralAction::OnWithAntiWindup
        );
    }
}
