//! The Wilcoxon signed-rank test of paired differences, two-sided, with the defaults of
//! `scipy.stats.wilcoxon` (scipy 1.17): `zero_method = "wilcox"` (zero differences are dropped
//! before ranking), `correction = False`, `method = "auto"`.
//!
//! With n differences (zeros included), scipy's `"auto"` chooses:
//! - n > 50: the **normal approximation**;
//! - n ≤ 50 without ties or zeros: the **exact** null distribution of R⁺;
//! - n ≤ 50 with ties or zeros and n ≤ 13: a **permutation** test, which for 2ⁿ ≤ 9999 sign
//!   patterns enumerates them all, so it is exact given the tied ranks;
//! - 13 < n ≤ 50 with ties or zeros: the normal approximation.
//!
//! Ranks are average ranks of |d| over the m non-zero differences; R⁺ (R⁻) is the sum of the
//! ranks of the positive (negative) ones and the statistic is min(R⁺, R⁻). The normal
//! approximation is z = (R⁺ − m(m+1)/4)/σ with the tie-corrected
//! σ² = (m(m+1)(2m+1) − Σ(t³ − t)/2)/24 over the tie groups of size t, and p = 2 Φ(−|z|).
//! The exact p-value is 2 min(P(R⁺ ≤ r), P(R⁺ ≥ r)), clipped to 1.
//!
//! Departure from scipy: where every difference is zero scipy returns p = 1 (n ≤ 13) or NaN;
//! here that is the error [`StatsError::AllZero`].

use super::statistics::{check_finite, StatsError};

/// Above this many differences scipy's `"auto"` always uses the normal approximation.
pub const EXACT_MAX_N: usize = 50;

/// At most this many differences with ties or zeros are tested by enumerating every sign pattern
/// (scipy: 2ⁿ below its 9999 default resamples).
pub const PERMUTATION_MAX_N: usize = 13;

/// How the p-value was computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WilcoxonMethod {
    /// Exact null distribution of R⁺ (no ties, no zeros).
    Exact,
    /// Every sign pattern of the non-zero differences enumerated (ties or zeros, n ≤ 13).
    Permutation,
    /// Normal approximation with the tie-corrected variance, no continuity correction.
    Asymptotic,
}

impl WilcoxonMethod {
    /// scipy's name of the method.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Exact => "exact",
            Self::Permutation => "permutation",
            Self::Asymptotic => "asymptotic",
        }
    }
}

/// The result of the test, as `scipy.stats.wilcoxon` returns it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wilcoxon {
    /// min(R⁺, R⁻).
    pub statistic: f64,
    /// Two-sided p-value.
    pub p_value: f64,
    /// How the p-value was computed.
    pub method: WilcoxonMethod,
    /// Number of non-zero differences ranked.
    pub nonzero: usize,
}

/// Average ranks (1-based) of `values` and the sizes of their tie groups.
fn average_ranks(values: &[f64]) -> (Vec<f64>, Vec<usize>) {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
    let mut ranks = vec![0.0; values.len()];
    let mut groups = Vec::new();
    let mut start = 0;
    while start < order.len() {
        let mut end = start + 1;
        while end < order.len() && values[order[end]] == values[order[start]] {
            end += 1;
        }
        // Positions start..end hold ranks start+1 ..= end: their mean.
        let rank = (start + 1 + end) as f64 / 2.0;
        for &i in &order[start..end] {
            ranks[i] = rank;
        }
        groups.push(end - start);
        start = end;
    }
    (ranks, groups)
}

/// The standard normal upper tail Φ(−|z|)·2 = erfc(|z|/√2).
fn two_sided_normal(z: f64) -> f64 {
    libm::erfc(z.abs() / std::f64::consts::SQRT_2)
}

/// Probabilities of R⁺ = 0, 1, …, m(m+1)/2 without ties (each sign ½ independently).
fn exact_pmf(m: usize) -> Vec<f64> {
    let mut c = vec![1.0];
    for k in 1..=m {
        let mut next = vec![0.0; k * (k + 1) / 2 + 1];
        let len = c.len();
        for (j, &p) in c.iter().enumerate() {
            next[j] += 0.5 * p;
            next[j + k] += 0.5 * p;
        }
        debug_assert_eq!(next.len(), len + k);
        c = next;
    }
    c
}

/// The two-sided Wilcoxon signed-rank test of the paired differences `d` (for example
/// `first − second` from [`super::statistics::paired_differences`]).
///
/// # Errors
/// [`StatsError::Empty`] for no differences, [`StatsError::NotFinite`], and
/// [`StatsError::AllZero`] when every difference is zero.
pub fn wilcoxon(d: &[f64]) -> Result<Wilcoxon, StatsError> {
    if d.is_empty() {
        return Err(StatsError::Empty);
    }
    check_finite(d)?;
    let n = d.len();
    let nonzero: Vec<f64> = d.iter().copied().filter(|&x| x != 0.0).collect();
    let m = nonzero.len();
    if m == 0 {
        return Err(StatsError::AllZero);
    }
    let magnitudes: Vec<f64> = nonzero.iter().map(|x| x.abs()).collect();
    let (ranks, groups) = average_ranks(&magnitudes);
    let r_plus: f64 = nonzero
        .iter()
        .zip(&ranks)
        .filter(|(x, _)| **x > 0.0)
        .map(|(_, r)| r)
        .sum();
    let r_minus: f64 = nonzero
        .iter()
        .zip(&ranks)
        .filter(|(x, _)| **x < 0.0)
        .map(|(_, r)| r)
        .sum();
    let has_ties = groups.iter().any(|&t| t > 1);
    let has_zeros = m < n;
    let method = if n > EXACT_MAX_N {
        WilcoxonMethod::Asymptotic
    } else if !(has_ties || has_zeros) {
        WilcoxonMethod::Exact
    } else if n <= PERMUTATION_MAX_N {
        WilcoxonMethod::Permutation
    } else {
        WilcoxonMethod::Asymptotic
    };
    let p_value = match method {
        WilcoxonMethod::Asymptotic => {
            let mf = m as f64;
            let tie_correction: f64 = groups
                .iter()
                .map(|&t| {
                    let t = t as f64;
                    t * t * t - t
                })
                .sum();
            let variance = (mf * (mf + 1.0) * (2.0 * mf + 1.0) - tie_correction / 2.0) / 24.0;
            let z = (r_plus - mf * (mf + 1.0) / 4.0) / variance.sqrt();
            two_sided_normal(z)
        }
        WilcoxonMethod::Exact => {
            let pmf = exact_pmf(m);
            // No ties: R⁺ is an integer.
            let r = r_plus.round() as usize;
            let mean = (m * (m + 1)) as f64 / 4.0;
            // As scipy: sum the tail on the side of the mean that holds r, complement otherwise.
            let cdf = |k: usize| -> f64 {
                if (k as f64) <= mean {
                    pmf[..=k].iter().sum()
                } else {
                    1.0 - pmf[k + 1..].iter().sum::<f64>()
                }
            };
            let sf = |k: usize| -> f64 {
                if (k as f64) <= mean {
                    pmf[k..].iter().sum()
                } else {
                    1.0 - pmf[..k].iter().sum::<f64>()
                }
            };
            (2.0 * sf(r).min(cdf(r))).clamp(0.0, 1.0)
        }
        WilcoxonMethod::Permutation => {
            // Every sign pattern of the m non-zero |d| is equally likely under H0; the zeros
            // multiply each count by the same 2^(n−m) and cancel.
            let patterns = 1u32 << m;
            let tolerance = (f64::EPSILON * 100.0 * r_plus).abs();
            let (mut at_most, mut at_least) = (0u32, 0u32);
            for signs in 0..patterns {
                let sum: f64 = (0..m)
                    .filter(|&i| signs & (1 << i) != 0)
                    .map(|i| ranks[i])
                    .sum();
                if sum <= r_plus + tolerance {
                    at_most += 1;
                }
                if sum >= r_plus - tolerance {
                    at_least += 1;
                }
            }
            let total = f64::from(patterns);
            (2.0 * (f64::from(at_most) / total).min(f64::from(at_least) / total)).clamp(0.0, 1.0)
        }
    };
    Ok(Wilcoxon {
        statistic: r_plus.min(r_minus),
        p_value,
        method,
        nonzero: m,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranks_average_over_ties() {
        let (r, g) = average_ranks(&[3.0, 1.0, 2.0, 2.0]);
        assert_eq!(r, vec![4.0, 1.0, 2.5, 2.5]);
        assert_eq!(g, vec![1, 2, 1]);
    }

    #[test]
    fn exact_distribution_sums_to_one_and_is_symmetric() {
        let p = exact_pmf(10);
        assert_eq!(p.len(), 56);
        assert!((p.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        for k in 0..p.len() {
            assert_eq!(p[k], p[p.len() - 1 - k]);
        }
        // All four signs positive with m = 4: p = 2 · 2⁻⁴.
        let w = wilcoxon(&[1.0, 2.0, 3.0, 4.0]).unwrap();
        assert_eq!(w.method, WilcoxonMethod::Exact);
        assert_eq!(w.statistic, 0.0);
        assert_eq!(w.p_value, 0.125);
    }

    #[test]
    fn flipping_every_sign_changes_nothing() {
        // One case per method: exact (n = 20), permutation (ties, n = 9), asymptotic (n = 60).
        let cases: [Vec<f64>; 3] = [
            (1..=20)
                .map(|i| f64::from(i) * if i % 3 == 0 { -1.0 } else { 1.0 })
                .collect(),
            vec![1.0, 1.0, -2.0, 3.0, 0.0, 4.0, 4.0, 5.0, -6.0],
            (1..=60).map(|i| f64::from(i % 7) - 2.0).collect(),
        ];
        for (d, method) in cases.iter().zip([
            WilcoxonMethod::Exact,
            WilcoxonMethod::Permutation,
            WilcoxonMethod::Asymptotic,
        ]) {
            let flipped: Vec<f64> = d.iter().map(|x| -x).collect();
            let (a, b) = (wilcoxon(d).unwrap(), wilcoxon(&flipped).unwrap());
            assert_eq!(a.method, method);
            assert_eq!(a.statistic, b.statistic);
            assert!(
                (a.p_value - b.p_value).abs() <= 1e-15 * a.p_value,
                "{a:?} {b:?}"
            );
        }
    }

    #[test]
    fn bad_input_is_an_error() {
        assert_eq!(wilcoxon(&[]), Err(StatsError::Empty));
        assert_eq!(wilcoxon(&[0.0, 0.0]), Err(StatsError::AllZero));
        assert!(wilcoxon(&[1.0, f64::INFINITY]).is_err());
    }
}
