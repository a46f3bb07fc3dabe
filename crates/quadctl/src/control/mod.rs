//! The controllers of the cascade (docs/control.md, the paper's Fig. 2):
//!
//! ```text
//! path ─► trajectory generator ─► position controller ─U1, ηc─► attitude-reference filter ─► attitude controller ─τηa─► actuator
//! ```
//!
//! - [`filter`]: the attitude-reference filter (S20);
//! - [`hinf`]: the nonlinear H∞ attitude controller (S21–S22);
//! - [`reference`](mod@reference): the trajectory generator (S12);
//! - [`esspc`]: the E-SSPC height and x–y controllers (S13–S18);
//! - [`inversion`]: tilt limit and attitude inversion (S19);
//! - [`backstepping`]: the integral backstepping baseline (S23);
//! - [`cascade`]: position controller, filter and attitude controller composed.
//!
//! The simulator flies any [`Controller`] ([`controller`]: a measurement and a reference in, an
//! actuation out, on the controller's own period). The paper's two laws are each a [`Cascade`],
//! which composes two traits, because each has two implementations: a [`PositionController`]
//! (E-SSPC, the backstepping position part) and an [`AttitudeController`] (H∞, the backstepping
//! attitude part), with the filter between them.
//! Gains are immutable validated values; controller state is only the integrators (and the
//! filter's state).
//!
//! ## Example: a controller outside the simulator
//!
//! The nonlinear H∞ attitude law (S21) with the paper's tuning, hovering with a roll of 0.1 rad
//! against a zero reference: with η̇ = 0 and σ = 0 it reduces to τηa = −(b Ixx + a ωu⁻²) e, a
//! restoring roll torque.
//!
//! ```
//! use nalgebra::Vector3;
//! use quadctl::control::{
//!     AttitudeController, AttitudeInput, AttitudeReference, HinfAttitude, HinfTuning,
//!     IntegralAction,
//! };
//! use quadctl::model::VehicleParams;
//!
//! let vehicle = VehicleParams::paper(); // Ixx = 0.004 kg·m²
//! let tuning = HinfTuning::default(); // ω1 = 0.1, ω2 = 3, ω3 = 9, ωu = 1.5
//! let mut hinf = HinfAttitude::new(&vehicle, &tuning, 0.001, IntegralAction::On)?;
//! let input = AttitudeInput {
//!     eta: Vector3::new(0.1, 0.0, 0.0),
//!     eta_dot: Vector3::zeros(),
//!     reference: AttitudeReference::constant(Vector3::zeros()),
//!     torque_saturated: [false; 3],
//! };
//! let tau = hinf.update(&input)?;
//! let a = (3.0_f64.powi(2) + 2.0 * 0.1 * 9.0).sqrt() / 0.1;
//! let b = 9.0 / 0.1;
//! let expected = -(b * 0.004 + a / 1.5_f64.powi(2)) * 0.1; // ≈ −1.497 N·m
//! assert!((tau.x - expected).abs() < 1e-12 && tau.x < 0.0);
//! assert!(tau.y.abs() < 1e-12 && tau.z.abs() < 1e-12);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The E-SSPC position controller (S13–S19) with the paper's tuning, at rest at the origin with
//! the reference 1 m ahead (x) and 1 m up: more thrust than the weight, and a positive pitch
//! (z up, R = Rz Ry Rx: θ > 0 tilts the thrust towards +x).
//!
//! ```
//! use nalgebra::Vector3;
//! use quadctl::control::{CommandLimits, Esspc, EsspcTuning, IntegralAction, PositionController};
//! use quadctl::model::VehicleParams;
//! use quadctl::signals::{Measurement, Reference};
//!
//! let vehicle = VehicleParams::paper();
//! let limits = CommandLimits::default();
//! let mut esspc = Esspc::new(&vehicle, &EsspcTuning::default(), &limits, 0.05, IntegralAction::On)?;
//! let z = Vector3::zeros();
//! let at_rest = Measurement::from_euler(z, z, z, z);
//! let reference = Reference::hold(Vector3::new(1.0, 0.0, 1.0), 0.0);
//! let command = esspc.update(&at_rest, &reference)?;
//! assert!(command.thrust.is_finite() && command.attitude.iter().all(|v| v.is_finite()));
//! assert!(command.thrust > vehicle.hover_thrust()); // U1 > m g = 7.26 N
//! assert!(command.attitude.y > 0.0); // θc > 0: towards +x
//! assert!(command.attitude.x.abs() < 1e-12); // φc = 0: no y error
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod backstepping;
pub mod butterworth;
pub mod cascade;
pub mod controller;
pub mod esspc;
pub mod filter;
pub mod flatness;
pub mod hinf;
pub mod indi;
pub mod integrator;
pub mod inversion;
pub mod limits;
pub mod px4;
pub mod reference;
pub mod se3;

pub use cascade::Cascade;
pub use controller::{ControlColumns, ControlRecord, ControlRow, Controller};
pub use esspc::{Esspc, EsspcTuning};
pub use filter::{AttitudeFilter, AttitudeReference, FilterKind};
pub use hinf::{HinfAttitude, HinfGains, HinfTuning};
pub use integrator::IntegralAction;
pub use limits::CommandLimits;

use crate::error::ControlError;
use crate::signals::{Diagnostics, Measurement, Reference};
use nalgebra::Vector3;

/// What a position controller commands at one outer update.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PositionCommand {
    /// Thrust U1 after the controller's own clamp \[N\] (S19 step 1).
    pub thrust: f64,
    /// Attitude command ηc = [φc, θc, ψc] \[rad\] (S19 steps 3–4).
    pub attitude: Vector3<f64>,
    /// The controller clamped U1 to its thrust limits.
    pub thrust_limited: bool,
    /// The controller scaled ū to the tilt limit.
    pub tilt_limited: bool,
}

/// Refuses a non-finite measurement or path sample: a position controller never computes on a
/// NaN (the simulator ends the run `controller_error`).
pub(crate) fn check_position_inputs(
    controller: &'static str,
    m: &Measurement,
    r: &Reference,
) -> Result<(), ControlError> {
    if !m.is_finite() {
        return Err(ControlError::NonFiniteInput {
            controller,
            what: "measurement",
        });
    }
    if !r.is_finite() {
        return Err(ControlError::NonFiniteInput {
            controller,
            what: "path sample",
        });
    }
    Ok(())
}

impl PositionCommand {
    /// Which of the x, y, z channels hit a limit at this update (x and y: the tilt limit;
    /// z: the thrust limit), for the anti-windup of the position integrals.
    pub fn limited_axes(&self) -> [bool; 3] {
        [self.tilt_limited, self.tilt_limited, self.thrust_limited]
    }
}

/// An outer-loop controller: (measurement, reference) → (U1, ηc), at Δt.
pub trait PositionController: Send {
    /// Zeroes the integrators.
    fn reset(&mut self);
    /// One update: the command for this instant, then the integrators advanced by Δt.
    ///
    /// # Errors
    /// A [`ControlError`] when the measurement or the path sample is not finite
    /// ([`ControlError::NonFiniteInput`]), or a computed value is not finite or a matrix cannot
    /// be factorised; the simulator then ends the run `controller_error`.
    fn update(
        &mut self,
        measurement: &Measurement,
        reference: &Reference,
    ) -> Result<PositionCommand, ControlError>;

    /// Its statistics since the last reset (the E-SSPC with `constraints = "qp"`: its
    /// [`esspc::QpStats`], (S30)–(S32)); none otherwise.
    fn diagnostics(&self) -> Diagnostics {
        Diagnostics::none()
    }
}

/// What an attitude controller receives at one inner update.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttitudeInput {
    /// Measured η \[rad\].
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
    /// it (the simulator ends the run `controller_error`).
    ///
    /// # Errors
    /// [`ControlError::NonFiniteInput`] naming `controller` and the first non-finite input:
    /// `eta`, `eta_dot`, `eta_r`, `eta_r_dot` or `eta_r_ddot`.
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
    ///
    /// # Errors
    /// A [`ControlError`] when an input is not finite (see [`AttitudeInput::check_finite`]) or
    /// the computed torque is not; the simulator then ends the run `controller_error`.
    fn update(&mut self, input: &AttitudeInput) -> Result<Vector3<f64>, ControlError>;
}
