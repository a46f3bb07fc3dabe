//! The rules a distribution's parameters keep ([`Distribution::validate`]) and the errors of a
//! `[[vary]]` list, each naming its key.

use super::Distribution;
use thiserror::Error;

/// Smallest probability a truncated normal may keep of its untruncated distribution.
pub const MIN_TRUNCATED_MASS: f64 = 1e-3;

/// A rule a distribution's parameters break.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DistributionRule {
    /// A parameter is NaN or infinite.
    #[error("`{name}` must be a finite number, got {value}")]
    NotFinite {
        /// Parameter.
        name: &'static str,
        /// Value.
        value: f64,
    },
    /// A parameter that must be > 0 is not.
    #[error("`{name}` must be > 0, got {value}")]
    NotPositive {
        /// Parameter.
        name: &'static str,
        /// Value.
        value: f64,
    },
    /// low ≥ high.
    #[error("`low` must be < `high`, got low = {low}, high = {high}")]
    LowNotBelowHigh {
        /// low.
        low: f64,
        /// high.
        high: f64,
    },
    /// A truncation that keeps almost none of the normal.
    #[error("[low, high] keeps only {mass:e} of the normal's probability (at least {MIN_TRUNCATED_MASS} is needed)")]
    TruncationTooNarrow {
        /// Probability of [low, high] under the untruncated normal.
        mass: f64,
    },
    /// `choice` without values.
    #[error("`values` must hold at least one value")]
    NoValues,
    /// `weights` of another length than `values`.
    #[error("`weights` has {weights} entries but `values` has {values}")]
    WeightsLength {
        /// Number of values.
        values: usize,
        /// Number of weights.
        weights: usize,
    },
    /// A negative or non-finite weight.
    #[error("`weights[{index}]` must be a finite number >= 0, got {value}")]
    BadWeight {
        /// Position.
        index: usize,
        /// Value.
        value: f64,
    },
    /// All weights zero.
    #[error("`weights` must not all be 0")]
    ZeroWeights,
    /// `round_to` on a distribution that is not continuous.
    #[error("`round_to` applies to uniform, normal and lognormal only")]
    RoundingDiscrete,
    /// A bound of `integer` that is not an integer.
    #[error("`{name}` must be an integer, got {value}")]
    NotInteger {
        /// Parameter.
        name: &'static str,
        /// Value.
        value: f64,
    },
}

/// A `[[vary]]` list that cannot be drawn from; every variant names the key.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum VaryError {
    /// A distribution with bad parameters.
    #[error("vary `{key}`: {rule}")]
    Distribution {
        /// The varied key.
        key: String,
        /// The rule broken.
        rule: DistributionRule,
    },
    /// The same key varied twice.
    #[error("vary `{key}`: the key is varied twice")]
    Duplicate {
        /// The key.
        key: String,
    },
    /// `same_as` names a key that is not varied.
    #[error("vary `{key}`: same_as = `{target}` is not a varied key")]
    UnknownSameAs {
        /// The key.
        key: String,
        /// The key it names.
        target: String,
    },
    /// `same_as` keys that name each other in a ring.
    #[error("vary `{key}`: same_as makes a cycle ({})", cycle.join(" -> "))]
    SameAsCycle {
        /// The key.
        key: String,
        /// The ring, starting and ending at `key`.
        cycle: Vec<String>,
    },
}

fn finite(name: &'static str, value: f64) -> Result<f64, DistributionRule> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(DistributionRule::NotFinite { name, value })
    }
}

pub(super) fn positive(name: &'static str, value: f64) -> Result<f64, DistributionRule> {
    if finite(name, value)? > 0.0 {
        Ok(value)
    } else {
        Err(DistributionRule::NotPositive { name, value })
    }
}

fn below(low: f64, high: f64) -> Result<(), DistributionRule> {
    if low < high {
        Ok(())
    } else {
        Err(DistributionRule::LowNotBelowHigh { low, high })
    }
}

/// Φ(x), the standard normal CDF.
fn normal_cdf(x: f64) -> f64 {
    0.5 * libm::erfc(-x / std::f64::consts::SQRT_2)
}

impl Distribution {
    /// Checks the parameters.
    ///
    /// # Errors
    /// The first [`DistributionRule`] broken.
    pub fn validate(&self) -> Result<(), DistributionRule> {
        match self {
            Self::Uniform { low, high } => {
                finite("low", *low)?;
                finite("high", *high)?;
                below(*low, *high)
            }
            Self::Normal {
                mean,
                std,
                low,
                high,
            } => {
                finite("mean", *mean)?;
                positive("std", *std)?;
                if let Some(l) = low {
                    finite("low", *l)?;
                }
                if let Some(h) = high {
                    finite("high", *h)?;
                }
                if let (Some(l), Some(h)) = (low, high) {
                    below(*l, *h)?;
                }
                let upper = high.map_or(1.0, |h| normal_cdf((h - mean) / std));
                let lower = low.map_or(0.0, |l| normal_cdf((l - mean) / std));
                let mass = upper - lower;
                if mass < MIN_TRUNCATED_MASS {
                    return Err(DistributionRule::TruncationTooNarrow { mass });
                }
                Ok(())
            }
            Self::Lognormal { median, sigma } => {
                positive("median", *median)?;
                positive("sigma", *sigma)?;
                Ok(())
            }
            Self::Choice { values, weights } => {
                if values.is_empty() {
                    return Err(DistributionRule::NoValues);
                }
                if let Some(w) = weights {
                    if w.len() != values.len() {
                        return Err(DistributionRule::WeightsLength {
                            values: values.len(),
                            weights: w.len(),
                        });
                    }
                    if let Some(index) = w.iter().position(|x| !(x.is_finite() && *x >= 0.0)) {
                        return Err(DistributionRule::BadWeight {
                            index,
                            value: w[index],
                        });
                    }
                    if w.iter().sum::<f64>() <= 0.0 {
                        return Err(DistributionRule::ZeroWeights);
                    }
                }
                Ok(())
            }
            Self::Integer { low, high } => {
                if low < high {
                    Ok(())
                } else {
                    Err(DistributionRule::LowNotBelowHigh {
                        low: *low as f64,
                        high: *high as f64,
                    })
                }
            }
            Self::Seed => Ok(()),
        }
    }
}
