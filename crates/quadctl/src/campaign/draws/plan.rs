//! The validated `[[vary]]` list and its counter-based per-draw streams (see [`super`]).

use super::rules::positive;
use super::{round_to_step, Distribution, DistributionRule, Support, VaryError};
use crate::campaign::value::Value;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::collections::HashMap;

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
