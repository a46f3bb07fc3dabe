//! Where the rows of a run go as the simulator produces them ([`crate::sim::Simulation::run_with`]):
//! the whole trace (`Vec<TraceRow>`, what [`crate::sim::Simulation::run`] keeps), only the rows
//! a file will hold ([`ThinnedRows`]), the metrics accumulated online
//! ([`crate::metrics::MetricsAccumulator`]), or several at once (a pair of sinks).

use super::trace::TraceRow;

/// Receives the rows of a run, in time order, one per plant step. `push` must not allocate in
/// the steady state (the simulation loop allocates nothing).
pub trait RowSink {
    /// The next row.
    fn push(&mut self, row: &TraceRow);
}

/// The trace-building sink: every row kept.
impl RowSink for Vec<TraceRow> {
    fn push(&mut self, row: &TraceRow) {
        Vec::push(self, *row);
    }
}

/// A sink lent to another.
impl<S: RowSink + ?Sized> RowSink for &mut S {
    #[inline]
    fn push(&mut self, row: &TraceRow) {
        (**self).push(row);
    }
}

/// Both sinks get every row.
impl<A: RowSink, B: RowSink> RowSink for (A, B) {
    fn push(&mut self, row: &TraceRow) {
        self.0.push(row);
        self.1.push(row);
    }
}

/// Keeps the rows whose step is a multiple of `every` and the last row (what `trace.csv` holds
/// with `simulation.log_every = every`), so that a run's memory grows with the rows written,
/// not with its duration.
#[derive(Debug, Clone)]
pub struct ThinnedRows {
    every: u64,
    rows: Vec<TraceRow>,
    /// The last row pushed, if it is not kept already.
    pending: Option<TraceRow>,
}

impl ThinnedRows {
    /// Keeps every `every`-th step (0 is taken as 1), with room reserved for `steps` plant
    /// steps.
    pub fn new(every: u64, steps: u64) -> Self {
        let every = every.max(1);
        let mut rows = Vec::new();
        let _ = rows.try_reserve_exact((steps / every).saturating_add(2) as usize);
        Self {
            every,
            rows,
            pending: None,
        }
    }

    /// The rows kept, the last row included.
    pub fn into_rows(mut self) -> Vec<TraceRow> {
        if let Some(r) = self.pending.take() {
            self.rows.push(r);
        }
        self.rows
    }
}

impl RowSink for ThinnedRows {
    fn push(&mut self, row: &TraceRow) {
        if row.step.is_multiple_of(self.every) {
            self.rows.push(*row);
            self.pending = None;
        } else {
            self.pending = Some(*row);
        }
    }
}
