//! The flight-controller trait the simulator flies (docs/extending.md §2): any law that turns a
//! [`Measurement`] and a [`Reference`] into an [`Actuation`] on its own period.

use crate::error::ControlError;
use crate::signals::{Actuation, ActuationLevel, Diagnostics, Measurement, Reference};
use nalgebra::Vector3;

/// What an update leaves for the trace: the controller's columns of the trace layout
/// (docs/simulation.md §3), the same for every controller so that runs compare column by
/// column.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlRecord {
    /// The attitude the attitude loop tracks, η_r \[rad\] (the cascade: the filter's output).
    pub attitude_ref: Vector3<f64>,
    /// The attitude the outer loop commands, η_c \[rad\] (before any filter).
    pub attitude_cmd: Vector3<f64>,
    /// Commanded thrust U1 \[N\].
    pub thrust_cmd: f64,
    /// Commanded torque \[N·m\] in the controller's own coordinates (the paper's laws: the
    /// generalised torque τ_ηa; others: the body torque). The IADU indexes are on these.
    pub torque_cmd: Vector3<f64>,
    /// The update ran the outer (position) loop.
    pub outer_update: bool,
    /// At that outer update the controller clamped U1 to its limits.
    pub thrust_limited: bool,
    /// At that outer update the controller limited the tilt.
    pub tilt_limited: bool,
}

impl ControlRecord {
    /// Nothing commanded yet, the attitude references at `eta` \[rad\].
    pub fn at_rest(eta: Vector3<f64>) -> Self {
        Self {
            attitude_ref: eta,
            attitude_cmd: eta,
            thrust_cmd: 0.0,
            torque_cmd: Vector3::zeros(),
            outer_update: false,
            thrust_limited: false,
            tilt_limited: false,
        }
    }
}

/// A whole flight controller as the simulator drives it.
///
/// The simulator calls [`Controller::update`] every [`Controller::period`] (a multiple of the
/// plant step, checked when the simulation is built) with the latest measurement and the
/// reference at that instant, and holds the [`Actuation`] until the next update. A controller
/// that runs several loops (the cascade: position every Δt, attitude every h_att) counts them
/// inside.
pub trait Controller: Send + std::fmt::Debug {
    /// The `controller.kind` word of this controller (named in errors and outputs).
    fn name(&self) -> &str;

    /// The time between updates \[s\].
    fn period(&self) -> f64;

    /// Which kind of actuation it commands (the plant must accept it).
    fn level(&self) -> ActuationLevel {
        ActuationLevel::Wrench
    }

    /// Zeroes its state before a run, from the first measurement.
    fn reset(&mut self, measurement: &Measurement);

    /// One update at `t` \[s\]: the command for this instant, then the controller's state
    /// advanced by one period.
    ///
    /// # Errors
    /// A [`ControlError`] when an input or a computed value is not finite, or a matrix cannot
    /// be factorised; the simulator then ends the run `controller_error`.
    fn update(
        &mut self,
        t: f64,
        measurement: &Measurement,
        reference: &Reference,
    ) -> Result<Actuation, ControlError>;

    /// The trace values of the last update (the values in force until the next one).
    fn record(&self) -> ControlRecord;

    /// The trace values on a row where the controller did not run although its state moved on
    /// since its last update (the last row of a run): the cascade shows its filter's next
    /// reference. By default, [`Controller::record`].
    fn record_between(&self) -> ControlRecord {
        self.record()
    }

    /// Its own statistics of the run so far (the E-SSPC's QP statistics, S30–S32), read back
    /// by type ([`Diagnostics::get`]); none by default.
    fn diagnostics(&self) -> Diagnostics {
        Diagnostics::none()
    }
}
