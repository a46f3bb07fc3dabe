//! The campaign statistics against references computed outside quadctl: the Wilcoxon
//! signed-rank test against scipy (`tools/wilcoxon_cases.py` writes `tests/data/wilcoxon.json`),
//! and the coverage of the bootstrap interval of a median on synthetic cases of known median.

use quadctl::campaign::statistics::{bootstrap_median, compare_paired, BOOTSTRAP_RESAMPLES};
use quadctl::campaign::wilcoxon::wilcoxon;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use serde::Deserialize;

#[derive(Deserialize)]
struct Case {
    name: String,
    d: Vec<f64>,
    statistic: f64,
    pvalue: f64,
    methods: Vec<String>,
}

#[derive(Deserialize)]
struct Cases {
    cases: Vec<Case>,
}

#[test]
fn wilcoxon_matches_scipy_on_the_committed_cases() {
    let text = include_str!("data/wilcoxon.json");
    let cases: Cases = serde_json::from_str(text).unwrap();
    assert!(cases.cases.len() >= 15);
    let mut methods_seen = std::collections::BTreeSet::new();
    let mut worst: f64 = 0.0;
    for c in &cases.cases {
        let w = wilcoxon(&c.d).unwrap_or_else(|e| panic!("{}: {e}", c.name));
        let relative = (w.p_value - c.pvalue).abs() / c.pvalue;
        assert!(
            relative < 1e-9,
            "{}: p = {:e}, scipy {:e} (relative {relative:e})",
            c.name,
            w.p_value,
            c.pvalue
        );
        assert_eq!(w.statistic, c.statistic, "{}", c.name);
        assert!(
            c.methods.iter().any(|m| m == w.method.name()),
            "{}: method {} but scipy's auto agrees with {:?}",
            c.name,
            w.method.name(),
            c.methods
        );
        methods_seen.insert(w.method.name());
        worst = worst.max(relative);
    }
    eprintln!("largest relative p-value difference from scipy: {worst:e}");
    // The cases reach every branch of scipy's "auto".
    assert_eq!(methods_seen.len(), 3, "{methods_seen:?}");
}

/// 500 synthetic paired samples of 200 pairs whose differences have median 0.2 (first = x + 0.2 + e − ln 2
/// with e exponential of rate 1, whose median is ln 2: skewed differences): the 95 % bootstrap
/// interval of the median difference must cover 0.2 in 93–97 % of them. (With 60 pairs it covered
/// 92.6 %: the percentile interval of a median undercovers a little at small n.)
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "statistical: run with --release (500 × 2000 resamples)"
)]
fn bootstrap_interval_covers_the_true_median_95_percent_of_the_time() {
    let true_median = 0.2;
    let n = 200;
    let cases = 500;
    let mut covered = 0;
    let mut rng = ChaCha8Rng::seed_from_u64(2026);
    for case in 0..cases {
        let second: Vec<f64> = (0..n)
            .map(|_| 5.0 + rng.sample::<f64, _>(StandardNormal))
            .collect();
        let first: Vec<f64> = second
            .iter()
            .map(|x| {
                let u: f64 = rng.random();
                let e = -(1.0 - u).ln();
                x + true_median + e - std::f64::consts::LN_2
            })
            .collect();
        let c = compare_paired(&first, &second, case).unwrap();
        assert_eq!(c.difference.resamples, BOOTSTRAP_RESAMPLES);
        if c.difference.low <= true_median && true_median <= c.difference.high {
            covered += 1;
        }
    }
    let share = covered as f64 / cases as f64;
    eprintln!("bootstrap coverage: {covered} of {cases} ({share})");
    assert!((0.93..=0.97).contains(&share), "coverage {share}");
}

#[test]
fn bootstrap_interval_narrows_with_more_samples() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut width = |n: usize| {
        let d: Vec<f64> = (0..n)
            .map(|_| rng.sample::<f64, _>(StandardNormal))
            .collect();
        let b = bootstrap_median(&d, 1, 400).unwrap();
        b.high - b.low
    };
    let (small, large) = (width(25), width(1600));
    // The width shrinks like 1/√n: a factor 8 from 25 to 1600 samples.
    assert!(large < small / 4.0, "{small} {large}");
}
