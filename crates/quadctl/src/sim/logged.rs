//! A run as `quadctl run` and Python's `quadctl.run` make it: only the rows a trace file holds
//! are kept (every `log_every`-th step and the last, [`ThinnedRows`]), the metrics accumulated
//! online from every row ([`MetricsAccumulator`]), so memory grows with the rows written, not
//! with the duration. The metrics are those of the whole trace, bit for bit.

use super::runner::{RunOutput, Simulation};
use super::sink::ThinnedRows;
use super::trace::Trace;
use crate::metrics::{Metrics, MetricsAccumulator};

impl Simulation {
    /// Runs the simulation keeping every `log_every`-th row (0 counts as 1) and the last; the
    /// metrics of every row.
    pub fn run_logged(&mut self, log_every: u64) -> (RunOutput, Metrics) {
        let h = self.timing.plant_step();
        let mut sink = (
            MetricsAccumulator::new(h).with_allocation(self.allocation()),
            ThinnedRows::new(log_every, self.timing.steps()),
        );
        let end = self.run_with(&mut sink);
        let (acc, rows) = sink;
        let trace = Trace {
            rows: rows.into_rows(),
            plant_step: h,
        };
        let run = RunOutput::new(trace, end);
        (run, acc.finish())
    }
}

#[cfg(all(test, feature = "serde"))]
mod tests {
    use crate::scenario::Scenario;

    #[test]
    fn the_logged_run_has_the_logged_rows_and_the_metrics_of_every_row() {
        let mut s: Scenario =
            toml::from_str(include_str!("../../../../scenarios/circle.toml")).unwrap();
        s.duration_s = 0.5;
        let full = s.build().unwrap().run();
        let (logged, metrics) = s.build().unwrap().run_logged(7);
        assert_eq!(metrics, crate::metrics::compute(&full.trace));
        let want: Vec<_> = full.trace.logged_rows(7).copied().collect();
        assert_eq!(logged.trace.rows, want);
        assert_eq!(logged.termination, full.termination);
    }
}
