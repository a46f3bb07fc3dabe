//! The plants a run can fly, behind one trait (docs/extending.md §3): the `ideal` plant
//! ([`ideal::IdealPlant`], S7–S9) and the rotor plant ([`rotors::RotorVehicle`], S24–S27).
//!
//! A plant owns its state. The simulator calls [`Plant::command`] when the controller has
//! produced a new [`Actuation`] (held until the next one; the plant clamps or allocates it and
//! says what it applied, the [`ActuatorFeedback`]), then [`Plant::step`] once per plant step
//! with the [`Environment`] held over the step. The simulator and the metrics know no plant by
//! name: a plant reports its own trace columns ([`Plant::columns`]) and statistics
//! ([`Plant::diagnostics`]).

pub mod ideal;
pub mod rotors;

pub use ideal::IdealPlant;
pub use rotors::RotorVehicle;

use crate::model::{PlantState, Wrench};
use crate::signals::{Actuation, ActuationLevel, ActuatorFeedback, TrueState};
use nalgebra::{Vector3, Vector4};

/// What acts on the vehicle from outside over one plant step, held constant over it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Environment {
    /// Wind velocity \[m/s, inertial\] (S28).
    pub wind: Vector3<f64>,
    /// Disturbance wrench (S10).
    pub disturbance: Wrench,
}

/// The plant's part of a trace row: the actuator-level values a plant with rotors has (zero on
/// a plant without). A new plant with other values adds its own fields here and its columns in
/// [`PlantColumns`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlantRow {
    /// Rotor speeds Ω_i at t_k \[rad/s\].
    pub speeds: Vector4<f64>,
    /// Rotor-speed commands Ω_cmd,i held over the step \[rad/s\].
    pub speed_commands: Vector4<f64>,
    /// Wind w held over the step \[m/s, inertial\] (S28).
    pub wind: Vector3<f64>,
    /// Some rotor thrust of the request was out of range at the last command (S27).
    pub saturated: bool,
    /// `prioritized` gave up yaw torque at the last command.
    pub yaw_dropped: bool,
}

/// A plant's own trace columns: their names and how a row's plant part fills them.
#[derive(Clone, Copy)]
pub struct PlantColumns {
    /// Column names, in order.
    pub names: &'static [&'static str],
    /// Writes the values of `row` into `out` (`names.len()` entries).
    pub fill: fn(&PlantRow, &mut [f64]),
}

impl std::fmt::Debug for PlantColumns {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PlantColumns")
            .field("names", &self.names)
            .finish_non_exhaustive()
    }
}

/// A plant's statistics of a run, over the plant steps taken since the last reset (each step
/// counted with the command held over it; docs/vehicle.md §7).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PlantDiagnostics {
    /// Share of plant steps with some rotor thrust of the request out of range (rotor plant).
    pub rotor_saturation_fraction: Option<f64>,
    /// Share of plant steps on which `prioritized` allocation gave up yaw torque (rotor plant
    /// with that mode).
    pub allocation_yaw_dropped_fraction: Option<f64>,
}

/// A simulated vehicle.
pub trait Plant: Send + std::fmt::Debug {
    /// The `plant.kind` word of this plant (named in errors).
    fn kind(&self) -> &'static str;

    /// Whether it takes an actuation of this level.
    fn accepts(&self, level: ActuationLevel) -> bool;

    /// Whether the wind acts on it (S28).
    fn feels_wind(&self) -> bool;

    /// Puts it at `body` with its own start for the rest (rotor speeds), nothing commanded,
    /// its statistics zeroed.
    fn reset(&mut self, body: &PlantState);

    /// Its state now.
    fn state(&self) -> &TrueState;

    /// Takes a new command, held until the next one, and says what it applies. An actuation of
    /// a level it does not accept, or a non-finite one, is applied as NaN (the simulator refuses
    /// incompatible pairs when it is built and stops on a non-finite command).
    fn command(&mut self, actuation: &Actuation) -> ActuatorFeedback;

    /// One step of `h` \[s\] with the command held and `environment` held over the step.
    fn step(&mut self, environment: &Environment, h: f64);

    /// Its part of the trace row now (the commands held, its flags); the simulator adds the
    /// wind.
    fn row(&self) -> PlantRow;

    /// Its own trace columns, after the columns every run has (none for the ideal plant).
    fn columns(&self) -> Option<PlantColumns>;

    /// Its statistics since the last reset.
    fn diagnostics(&self) -> PlantDiagnostics;
}

/// The mean rates of a step: (x_{k+1} − x_k)/h.
#[inline]
pub(crate) fn mean_rate(before: &Vector3<f64>, after: &Vector3<f64>, h: f64) -> Vector3<f64> {
    (after - before) / h
}
