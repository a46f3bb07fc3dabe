//! The draws of a campaign (docs/campaign.md "The campaign file", "Determinism"): the
//! distributions a `[[vary]]` table can name, the support each can reach, and the per-draw
//! random streams.
//!
//! **Counter-based streams.** Draw i uses its own generator: ChaCha8 seeded from the campaign
//! seed (`seed_from_u64`) with its stream set to i (`set_stream(i)`). The varied keys take their
//! values in file order from that stream alone, so draw i depends only on (seed, i): not on the
//! number of threads, on which draws were computed before it, or on a shard or a resume. ChaCha8
//! and the sampling below are portable: the same seed gives the same numbers on every platform
//! (the transcendental functions come from `libm`, not from the platform's C library).
//!
//! **Sampling.** uniform: low + (high − low)·u with u uniform on [0, 1); normal: mean + std·z with
//! z standard normal (ziggurat of `rand_distr`); a truncated normal (bounds given) by **rejection**:
//! z is drawn again until the value lies in [low, high], and a truncation that keeps less than
//! [`MIN_TRUNCATED_MASS`] of the normal's mass is refused at load (at most ~1000 tries expected);
//! lognormal(median, sigma): median·exp(sigma·z); choice: an index uniform, or by the weights'
//! cumulative sums; integer: uniform on low..=high; seed: the top 63 bits of one 64-bit word, so
//! that every seed is a TOML integer (≥ 0, ≤ 2⁶³ − 1) and reads back from `campaign.toml` and
//! `--set`. `round_to` rounds a continuous value to the nearest multiple of the step.

use super::value::Value;
use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use std::collections::HashMap;
use thiserror::Error;

/// Smallest probability a truncated normal may keep of its untruncated distribution.
pub const MIN_TRUNCATED_MASS: f64 = 1e-3;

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

fn positive(name: &'static str, value: f64) -> Result<f64, DistributionRule> {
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
    fn sample(&self, rng: &mut ChaCha8Rng) -> Value {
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

/// Where a varied key's value comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    /// Drawn from a distribution, rounded to `round_to` if given.
    Drawn {
        /// The distribution.
        dist: Distribution,
        /// Rounding step (> 0), continuous distributions only.
        round_to: Option<f64>,
    },
    /// The value drawn for another key.
    SameAs(String),
}

/// One `[[vary]]` table.
#[derive(Debug, Clone, PartialEq)]
pub struct Varied {
    /// The scenario key (`plant.mass_scale`, `disturbance[2].value`).
    pub key: String,
    /// Where its value comes from.
    pub source: Source,
}

/// The validated `[[vary]]` list with the campaign seed: draws by index.
#[derive(Debug, Clone, PartialEq)]
pub struct DrawPlan {
    seed: u64,
    varied: Vec<Varied>,
    /// For each key, the index of the drawn key whose value it takes (itself if drawn).
    root: Vec<usize>,
}

/// The values of one draw, one per varied key in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct Draw {
    /// The draw index i.
    pub index: u64,
    /// (key, value) in the order of the `[[vary]]` tables.
    pub values: Vec<(String, Value)>,
}

impl DrawPlan {
    /// Validates `varied` (parameters, `round_to`, duplicate keys, `same_as` targets and cycles).
    ///
    /// # Errors
    /// The first [`VaryError`], naming the key.
    pub fn new(seed: u64, varied: Vec<Varied>) -> Result<Self, VaryError> {
        let mut index = HashMap::new();
        for (i, v) in varied.iter().enumerate() {
            if index.insert(v.key.as_str(), i).is_some() {
                return Err(VaryError::Duplicate { key: v.key.clone() });
            }
            if let Source::Drawn { dist, round_to } = &v.source {
                let bad = |rule| VaryError::Distribution {
                    key: v.key.clone(),
                    rule,
                };
                dist.validate().map_err(bad)?;
                if let Some(step) = round_to {
                    if !dist.is_continuous() {
                        return Err(bad(DistributionRule::RoundingDiscrete));
                    }
                    positive("round_to", *step).map_err(bad)?;
                }
            }
        }
        let mut root = Vec::with_capacity(varied.len());
        for (i, v) in varied.iter().enumerate() {
            let mut here = i;
            let mut chain = vec![v.key.clone()];
            while let Source::SameAs(target) = &varied[here].source {
                let &next = index
                    .get(target.as_str())
                    .ok_or_else(|| VaryError::UnknownSameAs {
                        key: varied[here].key.clone(),
                        target: target.clone(),
                    })?;
                chain.push(target.clone());
                if next == i || chain.len() > varied.len() + 1 {
                    return Err(VaryError::SameAsCycle {
                        key: v.key.clone(),
                        cycle: chain,
                    });
                }
                here = next;
            }
            root.push(here);
        }
        Ok(Self { seed, varied, root })
    }

    /// The campaign seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The varied keys in file order.
    pub fn varied(&self) -> &[Varied] {
        &self.varied
    }

    /// The support of the values key number `i` can take (a `same_as` key: its source's).
    pub fn support(&self, i: usize) -> Option<Support> {
        match &self.varied.get(*self.root.get(i)?)?.source {
            Source::Drawn { dist, round_to } => Some(dist.support(*round_to)),
            Source::SameAs(_) => None,
        }
    }

    /// The generator of draw `index`: ChaCha8 from the campaign seed, stream `index`.
    pub fn stream(seed: u64, index: u64) -> ChaCha8Rng {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(index);
        rng
    }

    /// Draw number `index`: depends only on (seed, index).
    pub fn draw(&self, index: u64) -> Draw {
        let mut rng = Self::stream(self.seed, index);
        let mut drawn: Vec<Option<Value>> = vec![None; self.varied.len()];
        for (slot, v) in drawn.iter_mut().zip(&self.varied) {
            if let Source::Drawn { dist, round_to } = &v.source {
                let value = match (dist.sample(&mut rng), round_to) {
                    (Value::Float(x), Some(step)) => Value::Float(round_to_step(x, *step)),
                    (value, _) => value,
                };
                *slot = Some(value);
            }
        }
        let values = self
            .varied
            .iter()
            .zip(&self.root)
            .map(|(v, &r)| {
                // Every root is a drawn key (checked in `new`), so its slot is filled.
                let value = drawn[r].clone().unwrap_or(Value::Bool(false));
                (v.key.clone(), value)
            })
            .collect();
        Draw { index, values }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn drawn(key: &str, dist: Distribution) -> Varied {
        Varied {
            key: key.into(),
            source: Source::Drawn {
                dist,
                round_to: None,
            },
        }
    }

    fn same(key: &str, target: &str) -> Varied {
        Varied {
            key: key.into(),
            source: Source::SameAs(target.into()),
        }
    }

    #[test]
    fn same_as_follows_chains_and_refuses_cycles_and_unknown_keys() {
        let u = Distribution::Uniform {
            low: 0.7,
            high: 1.3,
        };
        let plan = DrawPlan::new(
            1,
            vec![same("c", "b"), same("b", "a"), drawn("a", u.clone())],
        )
        .unwrap();
        let d = plan.draw(3);
        assert_eq!(d.values[0].1, d.values[2].1);
        assert_eq!(d.values[1].1, d.values[2].1);
        let e = DrawPlan::new(1, vec![same("a", "b"), same("b", "a")]).unwrap_err();
        assert!(
            matches!(e, VaryError::SameAsCycle { ref key, .. } if key == "a"),
            "{e}"
        );
        assert_eq!(
            e.to_string(),
            "vary `a`: same_as makes a cycle (a -> b -> a)"
        );
        let e = DrawPlan::new(1, vec![same("a", "a")]).unwrap_err();
        assert!(matches!(e, VaryError::SameAsCycle { .. }));
        let e = DrawPlan::new(1, vec![drawn("a", u.clone()), same("b", "x")]).unwrap_err();
        assert_eq!(
            e,
            VaryError::UnknownSameAs {
                key: "b".into(),
                target: "x".into()
            }
        );
        let e = DrawPlan::new(1, vec![drawn("a", u.clone()), drawn("a", u)]).unwrap_err();
        assert_eq!(e, VaryError::Duplicate { key: "a".into() });
    }

    #[test]
    fn bad_parameters_are_refused_with_the_key() {
        let cases = [
            Distribution::Uniform {
                low: 1.0,
                high: 1.0,
            },
            Distribution::Normal {
                mean: 0.0,
                std: -1.0,
                low: None,
                high: None,
            },
            Distribution::Normal {
                mean: 0.0,
                std: 1.0,
                low: Some(10.0),
                high: Some(11.0),
            },
            Distribution::Lognormal {
                median: 0.0,
                sigma: 1.0,
            },
            Distribution::Choice {
                values: vec![],
                weights: None,
            },
            Distribution::Choice {
                values: vec![Value::Integer(1)],
                weights: Some(vec![1.0, 2.0]),
            },
            Distribution::Choice {
                values: vec![Value::Integer(1)],
                weights: Some(vec![0.0]),
            },
            Distribution::Integer { low: 3, high: 2 },
        ];
        for dist in cases {
            let e = DrawPlan::new(0, vec![drawn("plant.mass_scale", dist.clone())]).unwrap_err();
            assert!(
                e.to_string().starts_with("vary `plant.mass_scale`: "),
                "{dist:?}: {e}"
            );
        }
        let e = DrawPlan::new(
            0,
            vec![Varied {
                key: "k".into(),
                source: Source::Drawn {
                    dist: Distribution::Seed,
                    round_to: Some(1.0),
                },
            }],
        )
        .unwrap_err();
        assert!(matches!(
            e,
            VaryError::Distribution {
                rule: DistributionRule::RoundingDiscrete,
                ..
            }
        ));
    }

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

    #[test]
    fn draws_stay_in_their_support() {
        let plan = DrawPlan::new(
            42,
            vec![
                drawn(
                    "u",
                    Distribution::Uniform {
                        low: -1.0,
                        high: 1.0,
                    },
                ),
                drawn(
                    "n",
                    Distribution::Normal {
                        mean: 0.0,
                        std: 1.0,
                        low: Some(0.5),
                        high: Some(0.6),
                    },
                ),
                drawn(
                    "l",
                    Distribution::Lognormal {
                        median: 2.0,
                        sigma: 0.5,
                    },
                ),
                drawn("i", Distribution::Integer { low: -2, high: 2 }),
                drawn(
                    "c",
                    Distribution::Choice {
                        values: vec![Value::String("a".into()), Value::String("b".into())],
                        weights: Some(vec![0.0, 1.0]),
                    },
                ),
                drawn("s", Distribution::Seed),
            ],
        )
        .unwrap();
        let mut integers = [0usize; 5];
        for i in 0..2000 {
            let d = plan.draw(i);
            let get = |k: usize| d.values[k].1.clone();
            let u = get(0).as_f64().unwrap();
            assert!((-1.0..=1.0).contains(&u));
            let n = get(1).as_f64().unwrap();
            assert!((0.5..=0.6).contains(&n), "{n}");
            assert!(get(2).as_f64().unwrap() > 0.0);
            let Value::Integer(k) = get(3) else { panic!() };
            integers[(k + 2) as usize] += 1;
            assert_eq!(get(4), Value::String("b".into()));
            let Value::Integer(s) = get(5) else { panic!() };
            assert!(s >= 0);
        }
        // Both ends of the integers are reached, each about 400 times.
        assert!(
            integers.iter().all(|&c| (300..500).contains(&c)),
            "{integers:?}"
        );
    }

    #[test]
    fn rounding_puts_values_on_the_step() {
        let plan = DrawPlan::new(
            5,
            vec![Varied {
                key: "disturbance[0].start_s".into(),
                source: Source::Drawn {
                    dist: Distribution::Uniform {
                        low: 4.0,
                        high: 6.0,
                    },
                    round_to: Some(0.001),
                },
            }],
        )
        .unwrap();
        for i in 0..200 {
            let x = plan.draw(i).values[0].1.as_f64().unwrap();
            let k = x / 0.001;
            assert!((k - k.round()).abs() < 1e-9 * k, "{x}");
        }
    }
}
