//! The simulator: the multi-rate loop ([`runner`]), its rates ([`timing`]), how a run ends
//! ([`termination`]) and what it records ([`trace`]).

pub mod runner;
pub mod termination;
pub mod timing;
pub mod trace;

pub use runner::{ControlTimes, RunOutput, Simulation, ATTITUDE_TIMING_EVERY};
pub use termination::{DivergenceReason, Termination, ValidityLimits};
pub use timing::Timing;
pub use trace::{RotorRow, Trace, TraceRow};
