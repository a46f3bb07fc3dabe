//! `summary.json` from the rows of a campaign (docs/campaign.md §4): per base and controller
//! the completion rate with its Wilson 95 % interval and, for each metric, mean, median, p5, p95
//! and max over the completed runs; per base and pair of controllers, on the draws both
//! completed, the median paired difference (first − second) with its seeded 95 % bootstrap
//! interval, the share of draws the first wins (a smaller value), and the Wilcoxon signed-rank
//! p-value; the draws on which exactly one controller diverged.
//!
//! A function of the rows alone (sorted by draw first): a campaign run at once, sharded and
//! merged, or resumed gives the same summary.

use super::runner::{metric_columns, Campaign, RunRow};
use super::statistics::{compare_paired, summarize, wilson, BOOTSTRAP_RESAMPLES};
use serde::Serialize;
use std::collections::BTreeMap;

/// The metrics compared pairwise: position ISE, then each ISE and each IADU.
pub const PAIRED_METRICS: [&str; 11] = [
    "position_ise",
    "ise_x",
    "ise_y",
    "ise_z",
    "ise_phi",
    "ise_theta",
    "ise_psi",
    "iadu_thrust",
    "iadu_tau_phi",
    "iadu_tau_theta",
    "iadu_tau_psi",
];

/// The whole `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Campaign name.
    pub campaign: String,
    /// The campaign seed.
    pub seed: u64,
    /// Draws (`campaign.runs`).
    pub draws: u64,
    /// Rows summarised.
    pub rows: usize,
    /// Bootstrap resamples of each interval.
    pub bootstrap_resamples: usize,
    /// One entry per base, in file order.
    pub bases: Vec<BaseSummary>,
}

/// The summary of one base.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BaseSummary {
    /// Base name.
    pub base: String,
    /// Per controller, in file order.
    pub controllers: Vec<ControllerSummary>,
    /// Per pair of controllers (i < j in file order).
    pub pairs: Vec<PairSummary>,
    /// The draws on which exactly one controller did not complete.
    pub one_diverged: Vec<OneDiverged>,
}

/// A completion rate with its Wilson 95 % interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Rate {
    /// Completed runs.
    pub completed: u64,
    /// Runs.
    pub runs: u64,
    /// completed / runs.
    pub rate: f64,
    /// Wilson interval, lower end.
    pub low: f64,
    /// Wilson interval, upper end.
    pub high: f64,
}

/// Statistics of one metric over the completed runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MetricStats {
    /// The metric (a `runs.csv` column, or `position_ise`).
    pub metric: String,
    /// Mean.
    pub mean: f64,
    /// Median.
    pub median: f64,
    /// 5th percentile.
    pub p5: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Maximum.
    pub max: f64,
}

/// One controller on one base.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ControllerSummary {
    /// Label.
    pub controller: String,
    /// Completion rate.
    pub completion: Rate,
    /// Runs that did not complete, by reason (`tilt`, `position`, …, or the refused key of an
    /// invalid draw).
    pub not_completed: BTreeMap<String, u64>,
    /// Each metric (and `position_ise`) over the completed runs, in column order; empty if none
    /// completed.
    pub metrics: Vec<MetricStats>,
}

/// One metric of a pair.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairedMetric {
    /// The metric.
    pub metric: String,
    /// Median of first − second.
    pub median_difference: f64,
    /// Bootstrap 95 % interval, lower end.
    pub low: f64,
    /// Bootstrap 95 % interval, upper end.
    pub high: f64,
    /// Share of draws where first < second.
    pub first_wins: f64,
    /// Draws where first < second.
    pub wins: usize,
    /// Draws with equal values.
    pub ties: usize,
    /// Draws where first > second.
    pub losses: usize,
    /// Wilcoxon signed-rank two-sided p-value (`None` if every difference is zero).
    pub wilcoxon_p: Option<f64>,
}

/// A pair of controllers on one base.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairSummary {
    /// First controller.
    pub first: String,
    /// Second controller.
    pub second: String,
    /// Draws both completed.
    pub paired_draws: usize,
    /// Per metric of [`PAIRED_METRICS`] (empty if no draw was completed by both).
    pub metrics: Vec<PairedMetric>,
}

/// A draw on which exactly one controller did not complete.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OneDiverged {
    /// Draw index.
    pub draw: u64,
    /// The controller that did not complete.
    pub controller: String,
    /// Its termination (`diverged`, `invalid`).
    pub termination: String,
    /// Its reason.
    pub reason: String,
}

/// A row's value of a metric column or of `position_ise`.
fn value(row: &RunRow, index: Option<usize>) -> f64 {
    match index {
        Some(i) => row.metrics[i],
        None => row.position_ise(),
    }
}

/// The bootstrap seed of (base, pair, metric): the campaign seed mixed by splitmix64.
fn seed_of(seed: u64, base: usize, pair: usize, metric: usize) -> u64 {
    let mut z = seed
        ^ ((base as u64) << 40)
        ^ ((pair as u64) << 20)
        ^ (metric as u64).wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Summary {
    /// The summary of `rows` (any order; rows of names not in the campaign are ignored).
    pub fn from_rows(campaign: &Campaign, rows: &[RunRow]) -> Self {
        let spec = campaign.spec();
        let columns = metric_columns();
        let mut names: Vec<(String, Option<usize>)> = columns
            .iter()
            .enumerate()
            .map(|(i, c)| (c.clone(), Some(i)))
            .collect();
        names.push(("position_ise".into(), None));
        let paired: Vec<(String, Option<usize>)> = PAIRED_METRICS
            .iter()
            .map(|m| (m.to_string(), columns.iter().position(|c| c == m)))
            .collect();
        let nc = spec.controllers.len();
        let mut bases = Vec::with_capacity(spec.bases.len());
        for (b, base) in spec.bases.iter().enumerate() {
            // by_draw[draw] = the row of each controller.
            let mut by_draw: BTreeMap<u64, Vec<Option<&RunRow>>> = BTreeMap::new();
            for r in rows {
                if let Some((rb, rc)) = campaign.position_of(r) {
                    if rb == b {
                        by_draw.entry(r.draw).or_insert_with(|| vec![None; nc])[rc] = Some(r);
                    }
                }
            }
            let controllers = spec
                .controllers
                .iter()
                .enumerate()
                .map(|(c, label)| {
                    let runs: Vec<&RunRow> = by_draw.values().filter_map(|v| v[c]).collect();
                    let completed: Vec<&RunRow> =
                        runs.iter().copied().filter(|r| r.is_completed()).collect();
                    let mut not_completed = BTreeMap::new();
                    for r in runs.iter().filter(|r| !r.is_completed()) {
                        *not_completed.entry(r.reason.clone()).or_insert(0) += 1;
                    }
                    let completion = match wilson(completed.len() as u64, runs.len() as u64) {
                        Ok(p) => Rate {
                            completed: p.successes,
                            runs: p.trials,
                            rate: p.estimate,
                            low: p.low,
                            high: p.high,
                        },
                        Err(_) => Rate {
                            completed: 0,
                            runs: 0,
                            rate: f64::NAN,
                            low: f64::NAN,
                            high: f64::NAN,
                        },
                    };
                    let metrics = names
                        .iter()
                        .filter_map(|(name, index)| {
                            let v: Vec<f64> = completed.iter().map(|r| value(r, *index)).collect();
                            let s = summarize(&v).ok()?;
                            Some(MetricStats {
                                metric: name.clone(),
                                mean: s.mean,
                                median: s.median,
                                p5: s.p5,
                                p95: s.p95,
                                max: s.max,
                            })
                        })
                        .collect();
                    ControllerSummary {
                        controller: label.label.clone(),
                        completion,
                        not_completed,
                        metrics,
                    }
                })
                .collect();
            let mut pairs = Vec::new();
            for i in 0..nc {
                for j in i + 1..nc {
                    let both: Vec<(&RunRow, &RunRow)> = by_draw
                        .values()
                        .filter_map(|v| match (v[i], v[j]) {
                            (Some(a), Some(b)) if a.is_completed() && b.is_completed() => {
                                Some((a, b))
                            }
                            _ => None,
                        })
                        .collect();
                    let pair_index = pairs.len();
                    let metrics = paired
                        .iter()
                        .enumerate()
                        .filter_map(|(k, (name, index))| {
                            let first: Vec<f64> =
                                both.iter().map(|(a, _)| value(a, *index)).collect();
                            let second: Vec<f64> =
                                both.iter().map(|(_, s)| value(s, *index)).collect();
                            let c = compare_paired(
                                &first,
                                &second,
                                seed_of(spec.plan.seed(), b, pair_index, k),
                            )
                            .ok()?;
                            Some(PairedMetric {
                                metric: name.clone(),
                                median_difference: c.difference.median,
                                low: c.difference.low,
                                high: c.difference.high,
                                first_wins: c.wins.share(),
                                wins: c.wins.wins,
                                ties: c.wins.ties,
                                losses: c.wins.losses,
                                wilcoxon_p: c.wilcoxon.map(|w| w.p_value),
                            })
                        })
                        .collect();
                    pairs.push(PairSummary {
                        first: spec.controllers[i].label.clone(),
                        second: spec.controllers[j].label.clone(),
                        paired_draws: both.len(),
                        metrics,
                    });
                }
            }
            let one_diverged = by_draw
                .iter()
                .filter_map(|(&draw, v)| {
                    if v.iter().any(Option::is_none) || nc < 2 {
                        return None;
                    }
                    let failed: Vec<&RunRow> = v
                        .iter()
                        .flatten()
                        .copied()
                        .filter(|r| !r.is_completed())
                        .collect();
                    match failed.as_slice() {
                        [r] => Some(OneDiverged {
                            draw,
                            controller: r.controller.clone(),
                            termination: r.termination.clone(),
                            reason: r.reason.clone(),
                        }),
                        _ => None,
                    }
                })
                .collect();
            bases.push(BaseSummary {
                base: base.clone(),
                controllers,
                pairs,
                one_diverged,
            });
        }
        Summary {
            campaign: spec.name.clone(),
            seed: spec.plan.seed(),
            draws: spec.runs,
            rows: rows.len(),
            bootstrap_resamples: BOOTSTRAP_RESAMPLES,
            bases,
        }
    }
}
