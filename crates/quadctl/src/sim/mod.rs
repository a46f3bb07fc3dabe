//! The simulator: the multi-rate loop ([`runner`]), its rates ([`timing`]), how a run ends
//! ([`termination`]), what it records ([`trace`]; [`sink`]: where the rows go as they are
//! produced, so that a run need not keep its trace; [`table`]: straight into a column-major table)
//! and the columns of the trace as written ([`columns`]); [`logged`]: a run keeping only the rows a trace file holds.

pub mod columns;
pub mod logged;
pub mod runner;
pub mod sink;
pub mod table;
pub mod termination;
pub mod timing;
pub mod trace;

pub use columns::{
    ColumnGroup, TraceColumns, BASE_COLUMNS, ROTOR_COLUMNS, ROTOR_GROUP, TRACE_COLUMNS,
};
pub use runner::{ControlTimes, RunEnd, RunOutput, Simulation, ATTITUDE_TIMING_EVERY};
pub use sink::{RowSink, ThinnedRows};
pub use table::{ColumnWriter, TableSizeError};
pub use termination::{DivergenceReason, Termination, ValidityLimits};
pub use timing::Timing;
pub use trace::{RotorRow, Trace, TraceRow};
