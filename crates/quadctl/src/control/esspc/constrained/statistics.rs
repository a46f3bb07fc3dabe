//! What the constrained E-SSPC's QPs did (`docs/constrained.md` §3): iteration counts, active
//! samples, infeasible and capped solves, solve times — tallied per loop in storage allocated
//! once (`Tally`), reported as [`QpStats`] and written as the reproducible [`QpMetrics`]
//! (`metrics.json`) and the measured [`QpSolveTimes`] (`timing.json`).

/// QP statistics of one loop since the last reset (`docs/constrained.md` §3).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct QpLoopStats {
    /// QPs solved (one per outer sample).
    pub samples: u64,
    /// Median solver iterations per sample (nearest rank; both solves when the rate rows were
    /// dropped).
    pub iterations_median: usize,
    /// 99th percentile of the iterations (nearest rank).
    pub iterations_p99: usize,
    /// Most iterations at one sample.
    pub iterations_max: usize,
    /// Mean iterations per sample.
    pub iterations_mean: f64,
    /// Median iterations over the samples whose solution has at least one active row (nearest
    /// rank; 0 if there is none): where warm starting can pay, since a sample with no active
    /// row and no guess takes 0 iterations either way.
    pub iterations_median_active: usize,
    /// Share of samples whose solution has at least one active row.
    pub active_fraction: f64,
    /// Samples whose full set was empty (rate rows dropped and re-solved).
    pub infeasible_count: u64,
    /// Samples whose solve stopped at the iteration cap.
    pub iteration_limit_count: u64,
    /// Wall-clock time of one sample's solve(s) \[µs\]: median and 99th percentile, to 1 %
    /// (geometric centre of a logarithmic bin); not reproducible from run to run.
    pub solve_time_us: SolveTime,
}

/// Median and 99th percentile of the measured solve times of one loop \[µs\].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SolveTime {
    /// Median \[µs\].
    pub median: f64,
    /// 99th percentile \[µs\].
    pub p99: f64,
}

/// QP statistics of both loops.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct QpStats {
    /// The height loop.
    pub height: QpLoopStats,
    /// The x–y loop.
    pub xy: QpLoopStats,
}

/// The iteration counts of one loop in `metrics.json` (`docs/constrained.md` §3).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct QpIterations {
    /// Median per sample (nearest rank).
    pub median: usize,
    /// 99th percentile (nearest rank).
    pub p99: usize,
    /// Most at one sample.
    pub max: usize,
    /// Median over the samples with an active row (0 if none).
    pub median_active: usize,
    /// Mean per sample.
    pub mean: f64,
}

/// One loop's entry of `qp` in `metrics.json` (`docs/constrained.md` §3): reproducible, no times.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct QpLoopMetrics {
    /// QPs solved.
    pub samples: u64,
    /// Iterations per sample.
    pub iterations: QpIterations,
    /// Share of samples with at least one active row.
    pub active_fraction: f64,
    /// Samples whose full set was empty (rate rows dropped).
    pub qp_infeasible_count: u64,
    /// Samples whose solve stopped at the iteration cap.
    pub qp_iteration_limit_count: u64,
}

/// `qp` in `metrics.json`: both loops.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct QpMetrics {
    /// The height loop.
    pub height: QpLoopMetrics,
    /// The x–y loop.
    pub xy: QpLoopMetrics,
}

/// `qp_solve_time_us` in `timing.json`: both loops' measured solve times \[µs\].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct QpSolveTimes {
    /// The height loop.
    pub height: SolveTime,
    /// The x–y loop.
    pub xy: SolveTime,
}

impl QpLoopStats {
    /// The reproducible part, as written to `metrics.json`.
    pub fn metrics(&self) -> QpLoopMetrics {
        QpLoopMetrics {
            samples: self.samples,
            iterations: QpIterations {
                median: self.iterations_median,
                p99: self.iterations_p99,
                max: self.iterations_max,
                median_active: self.iterations_median_active,
                mean: self.iterations_mean,
            },
            active_fraction: self.active_fraction,
            qp_infeasible_count: self.infeasible_count,
            qp_iteration_limit_count: self.iteration_limit_count,
        }
    }
}

impl QpStats {
    /// `qp` of `metrics.json` (reproducible bit for bit).
    pub fn metrics(&self) -> QpMetrics {
        QpMetrics {
            height: self.height.metrics(),
            xy: self.xy.metrics(),
        }
    }

    /// `qp_solve_time_us` of `timing.json` (wall clock, not reproducible).
    pub fn solve_times(&self) -> QpSolveTimes {
        QpSolveTimes {
            height: self.height.solve_time_us,
            xy: self.xy.solve_time_us,
        }
    }
}

/// Iteration counts and events of one loop, in storage allocated once.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Tally {
    /// counts[i]: samples that took i iterations (the last bin collects the rest).
    counts: Vec<u64>,
    /// The same over the samples with an active row.
    active_counts: Vec<u64>,
    /// Solve times, in logarithmic bins ([`TIME_BIN_START_NS`], ratio [`TIME_BIN_RATIO`]).
    times: Vec<u64>,
    samples: u64,
    total: u64,
    active: u64,
    /// Samples whose full set was empty.
    pub(super) infeasible: u64,
    /// Samples whose solve stopped at the iteration cap.
    pub(super) limit: u64,
    max: usize,
}

impl Tally {
    /// Empty, with `bins` iteration bins (the last collects the rest).
    pub(super) fn new(bins: usize) -> Self {
        Self {
            counts: vec![0; bins],
            active_counts: vec![0; bins],
            times: vec![0; TIME_BINS],
            samples: 0,
            total: 0,
            active: 0,
            infeasible: 0,
            limit: 0,
            max: 0,
        }
    }

    /// Back to empty, keeping the storage.
    pub(super) fn clear(&mut self) {
        // Every field by name, so that none is forgotten (the iteration total once was).
        let Self {
            counts,
            active_counts,
            times,
            samples,
            total,
            active,
            infeasible,
            limit,
            max,
        } = self;
        for c in [counts, active_counts, times] {
            c.fill(0);
        }
        (*samples, *total, *active, *infeasible, *limit) = (0, 0, 0, 0, 0);
        *max = 0;
    }

    /// A sample of `iterations`, with (`active`) or without an active row.
    pub(super) fn record(&mut self, iterations: usize, active: bool) {
        let bin = iterations.min(self.counts.len() - 1);
        self.counts[bin] += 1;
        if active {
            self.active_counts[bin] += 1;
        }
        self.samples += 1;
        self.total += iterations as u64;
        self.active += u64::from(active);
        self.max = self.max.max(iterations);
    }

    /// A solve time [s].
    pub(super) fn record_time(&mut self, seconds: f64) {
        let bin = (seconds * 1e9 / TIME_BIN_START_NS).ln() / TIME_BIN_RATIO.ln();
        // Below the first bin (or NaN) → 0; beyond the last → the last.
        let bin = if bin >= 0.0 { bin as usize } else { 0 };
        self.times[bin.min(TIME_BINS - 1)] += 1;
    }

    /// Nearest-rank percentile of the iterations: the smallest count c with #(≤ c) ≥ ⌈q N⌉.
    fn percentile(&self, q: f64) -> usize {
        percentile_bin(&self.counts, q).map_or(0, |i| i.min(self.max))
    }

    /// The solve times' percentile [µs]: the geometric centre of the nearest-rank bin.
    fn time_percentile(&self, q: f64) -> f64 {
        percentile_bin(&self.times, q).map_or(0.0, |i| {
            TIME_BIN_START_NS * TIME_BIN_RATIO.powf(i as f64 + 0.5) * 1e-3
        })
    }

    /// The statistics so far.
    pub(super) fn stats(&self) -> QpLoopStats {
        QpLoopStats {
            samples: self.samples,
            iterations_median: self.percentile(0.5),
            iterations_p99: self.percentile(0.99),
            iterations_max: self.max,
            iterations_median_active: percentile_bin(&self.active_counts, 0.5)
                .map_or(0, |i| i.min(self.max)),
            iterations_mean: if self.samples == 0 {
                0.0
            } else {
                self.total as f64 / self.samples as f64
            },
            active_fraction: if self.samples == 0 {
                0.0
            } else {
                self.active as f64 / self.samples as f64
            },
            infeasible_count: self.infeasible,
            iteration_limit_count: self.limit,
            solve_time_us: SolveTime {
                median: self.time_percentile(0.5),
                p99: self.time_percentile(0.99),
            },
        }
    }
}

/// Lower edge of the first solve-time bin [ns].
const TIME_BIN_START_NS: f64 = 10.0;
/// Ratio of consecutive solve-time bin edges (a bin's centre is within 1 % of its contents).
const TIME_BIN_RATIO: f64 = 1.02;
/// Solve-time bins: 10 ns to about 1 s.
const TIME_BINS: usize = 932;

/// Nearest-rank percentile of a histogram: the first bin i with #(bins ≤ i) ≥ ⌈q N⌉; `None`
/// for an empty histogram.
fn percentile_bin(counts: &[u64], q: f64) -> Option<usize> {
    let n: u64 = counts.iter().sum();
    if n == 0 {
        return None;
    }
    let rank = ((q * n as f64).ceil() as u64).max(1);
    let mut seen = 0;
    counts.iter().position(|c| {
        seen += c;
        seen >= rank
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_are_nearest_rank() {
        let mut t = Tally::new(10);
        // 1, 2, 2, 3, 9 (9 goes to the last bin, 9): median 2 (rank 3), p99 9 (rank 5).
        for (i, a) in [(1, false), (2, true), (2, true), (3, false), (9, true)] {
            t.record(i, a);
        }
        let s = t.stats();
        assert_eq!(
            (s.iterations_median, s.iterations_p99, s.iterations_max),
            (2, 9, 9)
        );
        assert!((s.active_fraction - 0.6).abs() < 1e-15);
        assert!((s.iterations_mean - 17.0 / 5.0).abs() < 1e-15);
        // Active samples: 2, 2, 9 → median 2.
        assert_eq!(s.iterations_median_active, 2);
        t.record(40, false);
        assert_eq!(t.stats().iterations_max, 40);
        assert_eq!(
            t.stats().iterations_p99,
            9,
            "the last bin collects the rest"
        );
        t.clear();
        assert_eq!(t.stats(), QpLoopStats::default());
    }

    #[test]
    fn solve_time_percentiles_are_within_one_percent() {
        let mut t = Tally::new(4);
        // 98 solves of 3 µs, one of 10 µs, one of 2 ms: median 3 µs, p99 (rank 99) 10 µs.
        for _ in 0..98 {
            t.record_time(3e-6);
        }
        t.record_time(10e-6);
        t.record_time(2e-3);
        let s = t.stats().solve_time_us;
        assert!((s.median / 3.0 - 1.0).abs() < 0.01, "{s:?}");
        assert!((s.p99 / 10.0 - 1.0).abs() < 0.01, "{s:?}");
        // Out of range either way lands in the end bins, never out of bounds.
        t.record_time(0.0);
        t.record_time(f64::NAN);
        t.record_time(100.0);
        assert_eq!(t.times[0], 2);
        assert_eq!(t.times[TIME_BINS - 1], 1);
        assert!(TIME_BIN_START_NS * TIME_BIN_RATIO.powi(TIME_BINS as i32) > 1e9);
    }

    #[test]
    fn clear_forgets_everything_and_the_mean_starts_afresh() {
        let mut t = Tally::new(10);
        for i in [4, 6, 8] {
            t.record(i, true);
        }
        t.infeasible += 1;
        t.limit += 1;
        t.record_time(5e-6);
        let first = t.stats();
        t.clear();
        assert!(
            t == Tally::new(10),
            "left over: {} samples, {} iterations",
            t.samples,
            t.total
        );
        for i in [4, 6, 8] {
            t.record(i, true);
        }
        t.infeasible += 1;
        t.limit += 1;
        t.record_time(5e-6);
        assert_eq!(t.stats(), first);
        assert_eq!(first.iterations_mean, 6.0);
    }
}
