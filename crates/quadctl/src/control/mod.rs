//! The controllers of the cascade (control.md, the paper's Fig. 2):
//!
//! ```text
//! path ─► trajectory generator ─► position controller ─U1, ηc─► attitude-reference filter ─► attitude controller ─τηa─► actuator
//! ```
//!
//! - [`filter`]: the attitude-reference filter (S20);
//! - [`hinf`]: the nonlinear H∞ attitude controller (S21–S22);
//! - [`cascade`]: position controller, filter and attitude controller composed.
//!
//! Two traits, because each has two implementations: a [`PositionController`] (E-SSPC, the
//! backstepping position part) and an [`AttitudeController`] (H∞, the backstepping attitude
//! part). Gains are immutable validated values; controller state is only
//! the integrators.

pub mod cascade;
pub mod filter;
pub mod hinf;

pub use cascade::Cascade;
pub use filter::{AttitudeFilter, AttitudeReference, FilterKind};
pub use hinf::{HinfAttitude, HinfGains, HinfTuning};

use crate::error::ControlError;
use crate::model::Measurement;
use crate::path::PathSample;
use nalgebra::Vector3;

/// What a position controller commands at one outer update.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PositionCommand {
    /// Thrust U1 after the controller's own clamp [N] (S19 step 1).
    pub thrust: f64,
    /// Attitude command ηc = [φc, θc, ψc] [rad] (S19 steps 3–4).
    pub attitude: Vector3<f64>,
    /// The controller clamped U1 to its thrust limits.
    pub thrust_limited: bool,
    /// The controller scaled ū to the tilt limit.
    pub tilt_limited: bool,
}

/// An outer-loop controller: (measurement, path sample) → (U1, ηc), at Δt.
pub trait PositionController: Send {
    /// Zeroes the integrators.
    fn reset(&mut self);
    /// One update: the command for this instant, then the integrators advanced by Δt.
    fn update(
        &mut self,
        measurement: &Measurement,
        reference: &PathSample,
    ) -> Result<PositionCommand, ControlError>;
}

/// What an attitude controller receives at one inner update.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttitudeInput {
    /// Measured η [rad].
    pub eta: Vector3<f64>,
    /// Measured η̇ [rad/s].
    pub eta_dot: Vector3<f64>,
    /// The filter's reference at this instant.
    pub reference: AttitudeReference,
    /// Which body torques the actuator clamped on the previous plant step (for anti-windup).
    pub torque_saturated: [bool; 3],
}

impl AttitudeInput {
    /// A NaN or ∞ in the measurement or the reference is refused: a controller never computes on
    /// it (the simulator ends the run `non_finite`).
    pub fn check_finite(&self, controller: &'static str) -> Result<(), ControlError> {
        let bad = |v: &Vector3<f64>| !v.iter().all(|x| x.is_finite());
        let what = if bad(&self.eta) {
            "eta"
        } else if bad(&self.eta_dot) {
            "eta_dot"
        } else if bad(&self.reference.eta) {
            "eta_r"
        } else if bad(&self.reference.eta_dot) {
            "eta_r_dot"
        } else if bad(&self.reference.eta_ddot) {
            "eta_r_ddot"
        } else {
            return Ok(());
        };
        Err(ControlError::NonFiniteInput { controller, what })
    }
}

/// An inner-loop controller: (η, η̇, reference) → generalised torque τηa [N·m], at h_att.
pub trait AttitudeController: Send {
    /// Zeroes the integrators.
    fn reset(&mut self);
    /// One update: the torque for this instant, then the integrators advanced by h_att.
    fn update(&mut self, input: &AttitudeInput) -> Result<Vector3<f64>, ControlError>;
}
