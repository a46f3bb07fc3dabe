//! The distributions a `[[vary]]` table can name, the support each can reach and how each is
//! sampled (see [`super`] for the sampling rules).

use crate::campaign::value::Value;
use rand::{Rng, RngExt};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// One distribution of a `[[vary]]` table.
#[derive(Debug, Clone, PartialEq)]
pub enum Distribution {
    /// Uniform on [low, high].
    Uniform {
        /// Lower end.
        low: f64,
        /// Upper end, > low.
        high: f64,
    },
    /// Normal N(mean, std²), truncated to [low, high] when bounds are given (either or both).
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation, > 0.
        std: f64,
        /// Lower truncation bound.
        low: Option<f64>,
        /// Upper truncation bound.
        high: Option<f64>,
    },
    /// exp(N(ln median, sigma²)).
    Lognormal {
        /// Median, > 0.
        median: f64,
        /// Standard deviation of the logarithm, > 0.
        sigma: f64,
    },
    /// One of `values`, uniformly or with `weights`.
    Choice {
        /// The values (at least one).
        values: Vec<Value>,
        /// One non-negative weight per value (not all zero), or None for equal weights.
        weights: Option<Vec<f64>>,
    },
    /// Uniform on the integers low..=high.
    Integer {
        /// Lowest value.
        low: i64,
        /// Highest value, > low.
        high: i64,
    },
    /// A fresh seed per draw (0 ..= 2⁶³ − 1), e.g. for the Dryden turbulence (S29).
    Seed,
}

/// The name of each distribution, as `dist = "…"` spells it.
pub const DISTRIBUTION_NAMES: [&str; 6] = [
    "uniform",
    "normal",
    "lognormal",
    "choice",
    "integer",
    "seed",
];

/// One end of a real interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum End {
    /// The end can be reached.
    Closed(f64),
    /// Values come arbitrarily close to the end but never reach it.
    Open(f64),
    /// No end on this side.
    Unbounded,
}

/// Every value a varied key can take, so that a campaign can refuse at load a distribution that
/// reaches an invalid scenario value.
#[derive(Debug, Clone, PartialEq)]
pub enum Support {
    /// A real interval (continuous distributions, after `round_to`).
    Real {
        /// Lower end.
        low: End,
        /// Upper end.
        high: End,
    },
    /// The integers low..=high.
    Integers {
        /// Lowest.
        low: i64,
        /// Highest.
        high: i64,
    },
    /// These values exactly (a choice; values of weight 0 left out).
    Values(Vec<Value>),
    /// Every seed 0 ..= 2⁶³ − 1.
    Seeds,
}

impl Support {
    /// The values to validate a key with, so that a campaign can refuse at load a distribution
    /// that reaches an invalid scenario value: a key whose valid values form an interval (every
    /// range rule of a scenario key does) accepts the whole support if and only if it accepts
    /// these. A closed end is itself; an open end is the nearest float inside it; an unbounded
    /// side is ±`f64::MAX` (refused by any bounded rule, accepted by "any finite number");
    /// integers their ends; a choice every value; seeds 0 and 2⁶³ − 1.
    pub fn extremes(&self) -> Vec<Value> {
        match self {
            Self::Real { low, high } => {
                let low = match low {
                    End::Closed(x) => *x,
                    End::Open(x) => x.next_up(),
                    End::Unbounded => f64::MIN,
                };
                let high = match high {
                    End::Closed(x) => *x,
                    End::Open(x) => x.next_down(),
                    End::Unbounded => f64::MAX,
                };
                vec![Value::Float(low), Value::Float(high)]
            }
            Self::Integers { low, high } => vec![Value::Integer(*low), Value::Integer(*high)],
            Self::Values(values) => values.clone(),
            Self::Seeds => vec![Value::Integer(0), Value::Integer(i64::MAX)],
        }
    }
}

/// x rounded to the nearest multiple of `step` (ties away from zero).
pub fn round_to_step(x: f64, step: f64) -> f64 {
    (x / step).round() * step
}

impl Distribution {
    /// The name `dist = "…"` gives it.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Uniform { .. } => "uniform",
            Self::Normal { .. } => "normal",
            Self::Lognormal { .. } => "lognormal",
            Self::Choice { .. } => "choice",
            Self::Integer { .. } => "integer",
            Self::Seed => "seed",
        }
    }

    /// Whether it draws real numbers (and `round_to` applies).
    pub fn is_continuous(&self) -> bool {
        matches!(
            self,
            Self::Uniform { .. } | Self::Normal { .. } | Self::Lognormal { .. }
        )
    }

    /// Every value it can produce, after rounding to `round_to` if given (a rounded end is
    /// reached: lognormal rounded to 0.01 can give 0).
    pub fn support(&self, round_to: Option<f64>) -> Support {
        let round = |end: End| match (end, round_to) {
            (End::Closed(x) | End::Open(x), Some(step)) => End::Closed(round_to_step(x, step)),
            (e, _) => e,
        };
        let real = |low: End, high: End| Support::Real {
            low: round(low),
            high: round(high),
        };
        let end = |x: Option<f64>| x.map_or(End::Unbounded, End::Closed);
        match self {
            // u ∈ [0, 1) but low + (high − low)·u may round up to high.
            Self::Uniform { low, high } => real(End::Closed(*low), End::Closed(*high)),
            Self::Normal { low, high, .. } => real(end(*low), end(*high)),
            Self::Lognormal { .. } => real(End::Open(0.0), End::Unbounded),
            Self::Choice { values, weights } => Support::Values(match weights {
                None => values.clone(),
                Some(w) => values
                    .iter()
                    .zip(w)
                    .filter(|(_, w)| **w > 0.0)
                    .map(|(v, _)| v.clone())
                    .collect(),
            }),
            Self::Integer { low, high } => Support::Integers {
                low: *low,
                high: *high,
            },
            Self::Seed => Support::Seeds,
        }
    }

    /// One value from `rng` (parameters validated).
    pub(super) fn sample(&self, rng: &mut ChaCha8Rng) -> Value {
        match self {
            Self::Uniform { low, high } => {
                let u: f64 = rng.random();
                Value::Float(low + (high - low) * u)
            }
            Self::Normal {
                mean,
                std,
                low,
                high,
            } => loop {
                // Rejection; validate() guarantees an acceptance probability ≥ 1e-3.
                let z: f64 = rng.sample(StandardNormal);
                let x = mean + std * z;
                if low.is_none_or(|l| x >= l) && high.is_none_or(|h| x <= h) {
                    break Value::Float(x);
                }
            },
            Self::Lognormal { median, sigma } => {
                let z: f64 = rng.sample(StandardNormal);
                Value::Float(median * libm::exp(sigma * z))
            }
            Self::Choice { values, weights } => {
                let index = match weights {
                    None => rng.random_range(0..values.len()),
                    Some(w) => {
                        let total: f64 = w.iter().sum();
                        let target = rng.random::<f64>() * total;
                        let mut cumulative = 0.0;
                        // The last value of positive weight catches a target at the top edge.
                        let last = w.iter().rposition(|x| *x > 0.0).unwrap_or(0);
                        w.iter()
                            .position(|x| {
                                cumulative += x;
                                *x > 0.0 && target < cumulative
                            })
                            .unwrap_or(last)
                    }
                };
                values[index].clone()
            }
            Self::Integer { low, high } => Value::Integer(rng.random_range(*low..=*high)),
            Self::Seed => Value::Integer((rng.next_u64() >> 1) as i64),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn supports_include_rounded_ends() {
        let ln = Distribution::Lognormal {
            median: 1.0,
            sigma: 0.3,
        };
        assert_eq!(
            ln.support(None),
            Support::Real {
                low: End::Open(0.0),
                high: End::Unbounded
            }
        );
        assert_eq!(
            ln.support(Some(0.01)),
            Support::Real {
                low: End::Closed(0.0),
                high: End::Unbounded
            }
        );
        let n = Distribution::Normal {
            mean: 1.0,
            std: 0.3,
            low: Some(0.52),
            high: None,
        };
        assert_eq!(
            n.support(Some(0.1)),
            Support::Real {
                low: End::Closed(round_to_step(0.52, 0.1)),
                high: End::Unbounded
            }
        );
        let c = Distribution::Choice {
            values: vec![Value::Integer(1), Value::Integer(2)],
            weights: Some(vec![0.0, 1.0]),
        };
        assert_eq!(c.support(None), Support::Values(vec![Value::Integer(2)]));
        // An untruncated normal reaches every real: its extremes are the largest floats.
        let n = Distribution::Normal {
            mean: 1.0,
            std: 0.3,
            low: None,
            high: None,
        };
        assert_eq!(
            n.support(None).extremes(),
            vec![Value::Float(f64::MIN), Value::Float(f64::MAX)]
        );
        assert_eq!(
            ln.support(None).extremes()[0],
            Value::Float(f64::from_bits(1))
        );
        assert_eq!(
            Distribution::Integer { low: -1, high: 4 }
                .support(None)
                .extremes(),
            vec![Value::Integer(-1), Value::Integer(4)]
        );
    }
}
