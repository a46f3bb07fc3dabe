//! The simulator: the multi-rate loop ([`runner`]), its rates ([`timing`]), how a run ends
//! ([`termination`]), what it records ([`trace`]) and the columns of the trace as written
//! ([`columns`]).

pub mod columns;
pub mod runner;
pub mod termination;
pub mod timing;
pub mod trace;

pub use columns::{ColumnGroup, TraceColumns, BASE_COLUMNS, TRACE_COLUMNS};
pub use runner::{ControlTimes, RunOutput, Simulation, ATTITUDE_TIMING_EVERY};
pub use termination::{DivergenceReason, Termination, ValidityLimits};
pub use timing::Timing;
pub use trace::{Trace, TraceRow};
