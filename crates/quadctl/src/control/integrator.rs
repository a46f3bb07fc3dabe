//! The integral states of the controllers — σ of the E-SSPC and of the H∞ law, χ of
//! backstepping — with the one update rule they share (docs/control.md §2, S13, S21, S23):
//! after each update, x_i ← x_i + step · e_i, unless integral action is off, or anti-windup is
//! on and the limit of axis i's channel was active at this update.

use crate::error::{check, ConfigError};
use nalgebra::Vector3;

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
    /// Integrals of errors sampled every `step` [s] (`key` names that step in errors).
    pub fn new(
        key: &str,
        step: f64,
        enabled: bool,
        anti_windup: bool,
    ) -> Result<Self, ConfigError> {
        Ok(Self {
            value: Vector3::zeros(),
            step: check::positive(key, step)?,
            enabled,
            anti_windup,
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
        let mut i = Integrator::new("t", 0.5, true, true).unwrap();
        i.advance(&e, [false, true, false]);
        assert_eq!(*i.value(), Vector3::new(0.5, 0.0, 1.5));
        let mut no_aw = Integrator::new("t", 0.5, true, false).unwrap();
        no_aw.advance(&e, [true, true, true]);
        assert_eq!(*no_aw.value(), Vector3::new(0.5, 1.0, 1.5));
        let mut off = Integrator::new("t", 0.5, false, true).unwrap();
        off.advance(&e, [false; 3]);
        assert_eq!(*off.value(), Vector3::zeros());
        assert!(Integrator::new("t", 0.0, true, false).is_err());
    }
}
