//! The one way to run a simulation and score it: every front end (`quadctl run`, campaigns and
//! their kept traces, the `paper` report, Python) calls [`run_scored`] or [`run_scored_into`],
//! so that no index can be missing from one of them. The row indexes are accumulated online
//! from every row ([`MetricsAccumulator`]), the plant's own indexes come from its statistics
//! ([`crate::plant::Plant::diagnostics`]); they equal [`score`] of the whole run, bit for bit.

use super::{Metrics, MetricsAccumulator};
use crate::sim::{RowSink, RunEnd, RunOutput, Simulation, ThinnedRows, Trace};

/// Which rows a scored run keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Keep {
    /// None: the metrics alone (a campaign draw).
    Nothing,
    /// Every n-th step and the last (what `trace.csv` holds with `simulation.log_every = n`;
    /// 0 counts as 1).
    Logged(u64),
    /// Every row.
    All,
}

/// The metrics of a run kept whole: the indexes of its rows ([`super::compute`]) and the
/// plant's own.
pub fn score(run: &RunOutput) -> Metrics {
    super::compute(&run.trace).with_plant(&run.plant)
}

/// Runs `sim` keeping the rows `keep` says, and scores it from every row.
pub fn run_scored(sim: &mut Simulation, keep: Keep) -> (RunOutput, Metrics) {
    let h = sim.timing().plant_step();
    let steps = sim.timing().steps();
    let (rows, end, metrics) = match keep {
        Keep::Nothing => {
            let (end, metrics) = run_scored_into(sim, &mut Discard);
            (Vec::new(), end, metrics)
        }
        Keep::Logged(every) => {
            let mut thinned = ThinnedRows::new(every, steps);
            let (end, metrics) = run_scored_into(sim, &mut thinned);
            (thinned.into_rows(), end, metrics)
        }
        Keep::All => {
            // Reserved up front so the loop never reallocates; if the allocator refuses (a very
            // long run), the rows grow as needed instead.
            let mut rows = Vec::new();
            let _ = rows.try_reserve_exact(steps as usize + 1);
            let (end, metrics) = run_scored_into(sim, &mut rows);
            (rows, end, metrics)
        }
    };
    let trace = Trace {
        rows,
        plant_step: h,
    };
    (RunOutput::new(trace, end), metrics)
}

/// Runs `sim`, handing every row to `sink` as well (a file writer, a column table), and scores
/// it from every row.
pub fn run_scored_into(sim: &mut Simulation, sink: &mut impl RowSink) -> (RunEnd, Metrics) {
    let mut both = (MetricsAccumulator::new(sim.timing().plant_step()), sink);
    let end = sim.run_with(&mut both);
    let metrics = both.0.finish().with_plant(&end.plant);
    (end, metrics)
}

/// A sink that keeps nothing.
struct Discard;

impl RowSink for Discard {
    #[inline]
    fn push(&mut self, _row: &crate::sim::TraceRow) {}
}

#[cfg(all(test, feature = "serde"))]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    fn scenario(file: &str) -> Scenario {
        let mut s: Scenario = toml::from_str(file).unwrap();
        s.duration_s = 0.5;
        s
    }

    #[test]
    fn every_way_of_keeping_rows_scores_the_same_as_the_whole_run() {
        for file in [
            include_str!("../../../../scenarios/circle.toml"),
            include_str!("../../../../scenarios/circle-rotors.toml"),
        ] {
            let s = scenario(file);
            let full = s.build().unwrap().run();
            let whole = score(&full);
            let (logged, metrics) = run_scored(&mut s.build().unwrap(), Keep::Logged(7));
            assert_eq!(metrics, whole);
            let want: Vec<_> = full.trace.logged_rows(7).copied().collect();
            assert_eq!(logged.trace.rows, want);
            assert_eq!(logged.termination, full.termination);
            let (all, m_all) = run_scored(&mut s.build().unwrap(), Keep::All);
            assert_eq!((all.trace, m_all), (full.trace.clone(), whole.clone()));
            let (none, m_none) = run_scored(&mut s.build().unwrap(), Keep::Nothing);
            assert!(none.trace.rows.is_empty());
            assert_eq!(m_none, whole);
        }
    }

    #[test]
    fn a_rotor_run_scores_its_rotor_indexes() {
        let s = scenario(include_str!("../../../../scenarios/circle-rotors.toml"));
        let (_, m) = run_scored(&mut s.build().unwrap(), Keep::Nothing);
        assert!(m.rotor_saturation_fraction.is_some());
        let s = scenario(include_str!("../../../../scenarios/circle.toml"));
        let (_, m) = run_scored(&mut s.build().unwrap(), Keep::Nothing);
        assert!(m.rotor_saturation_fraction.is_none());
    }
}
