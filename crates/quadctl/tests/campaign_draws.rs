//! The per-draw streams (docs/campaign.md "Determinism"): draw i depends only on (seed, i), and
//! each distribution draws what it says.

use quadctl::campaign::draws::{Distribution, DrawPlan, Source, Varied};
use quadctl::campaign::Value;

fn drawn(key: &str, dist: Distribution, round_to: Option<f64>) -> Varied {
    Varied {
        key: key.into(),
        source: Source::Drawn { dist, round_to },
    }
}

fn plan(seed: u64) -> DrawPlan {
    DrawPlan::new(
        seed,
        vec![
            drawn(
                "plant.mass_scale",
                Distribution::Uniform {
                    low: 0.7,
                    high: 1.3,
                },
                None,
            ),
            Varied {
                key: "plant.inertia_scale".into(),
                source: Source::SameAs("plant.mass_scale".into()),
            },
            drawn(
                "disturbance[0].value",
                Distribution::Normal {
                    mean: 1.0,
                    std: 0.3,
                    low: Some(0.7),
                    high: Some(2.0),
                },
                None,
            ),
            drawn(
                "disturbance[0].start_s",
                Distribution::Uniform {
                    low: 4.0,
                    high: 6.0,
                },
                Some(0.001),
            ),
            drawn(
                "vehicle.mass_kg",
                Distribution::Lognormal {
                    median: 2.0,
                    sigma: 0.5,
                },
                None,
            ),
            drawn(
                "controller.kind",
                Distribution::Choice {
                    values: vec![
                        Value::String("a".into()),
                        Value::String("b".into()),
                        Value::String("c".into()),
                    ],
                    weights: Some(vec![1.0, 0.0, 3.0]),
                },
                None,
            ),
            drawn(
                "simulation.log_every",
                Distribution::Integer { low: 1, high: 6 },
                None,
            ),
            drawn("vehicle.turbulence_seed", Distribution::Seed, None),
        ],
    )
    .unwrap()
}

#[test]
fn draw_i_is_the_same_whatever_else_is_drawn_and_in_whatever_order() {
    let p = plan(7);
    let forward: Vec<_> = (0..300).map(|i| p.draw(i)).collect();
    let backward: Vec<_> = (0..300).rev().map(|i| p.draw(i)).collect();
    for (i, d) in forward.iter().enumerate() {
        assert_eq!(d.index, i as u64);
        assert_eq!(*d, backward[299 - i]);
        // Alone, from a plan built afresh, after unrelated draws of another seed.
        let other = plan(8);
        let _ = other.draw(i as u64);
        assert_eq!(*d, plan(7).draw(i as u64));
    }
    // Sparse indices (a shard, a resume) give the same draws as the full sequence.
    for i in (3..300).step_by(7) {
        assert_eq!(p.draw(i), forward[i as usize]);
    }
    assert_eq!(p.draw(u64::MAX), p.draw(u64::MAX));
}

#[test]
fn draws_differ_between_indices_and_seeds() {
    let (a, b) = (plan(7), plan(8));
    assert_ne!(a.draw(0), a.draw(1));
    assert_ne!(a.draw(0).values, b.draw(0).values);
    // The streams are ChaCha8 with the stream set to the index.
    assert_eq!(DrawPlan::stream(7, 5).get_stream(), 5);
}

/// Moments over 20 000 draws against the distributions' values (scipy.stats:
/// truncnorm(a=-1, b=10/3, loc=1, scale=0.3).mean() = 1.085773799776112, .std() =
/// 0.23705576761629635; lognorm(s=0.5, scale=2).mean() = 2.2662969061336526).
#[test]
fn each_distribution_draws_what_it_says() {
    let p = plan(11);
    let n = 20_000;
    let draws: Vec<_> = (0..n).map(|i| p.draw(i)).collect();
    let column = |k: usize| -> Vec<f64> {
        draws
            .iter()
            .map(|d| match &d.values[k].1 {
                Value::Float(x) => *x,
                Value::Integer(i) => *i as f64,
                other => panic!("{other:?}"),
            })
            .collect()
    };
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let std = |v: &[f64]| {
        let m = mean(v);
        (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64).sqrt()
    };
    // Standard errors: uniform 0.17/√n ≈ 0.0012, truncated normal 0.24/√n ≈ 0.0017.
    let mass = column(0);
    assert!((mean(&mass) - 1.0).abs() < 0.005);
    assert!((std(&mass) - 0.6 / 12f64.sqrt()).abs() < 0.004);
    assert!(mass.iter().all(|x| (0.7..=1.3).contains(x)));
    assert_eq!(mass, column(1), "same_as");
    let gust = column(2);
    assert!(
        (mean(&gust) - 1.085773799776112).abs() < 0.007,
        "{}",
        mean(&gust)
    );
    assert!((std(&gust) - 0.23705576761629635).abs() < 0.006);
    let onset = column(3);
    assert!((mean(&onset) - 5.0).abs() < 0.02);
    let lognormal = column(4);
    assert!((mean(&lognormal) - 2.2662969061336526).abs() < 0.03);
    let below_median = lognormal.iter().filter(|x| **x < 2.0).count() as f64 / n as f64;
    assert!((below_median - 0.5).abs() < 0.015);
    let choices: Vec<_> = draws.iter().map(|d| d.values[5].1.clone()).collect();
    let share =
        |s: &str| choices.iter().filter(|v| v.as_str() == Some(s)).count() as f64 / n as f64;
    assert_eq!(share("b"), 0.0);
    assert!((share("c") - 0.75).abs() < 0.015);
    let integers = column(6);
    for k in 1..=6 {
        let count = integers.iter().filter(|x| **x == k as f64).count() as f64 / n as f64;
        assert!((count - 1.0 / 6.0).abs() < 0.015, "{k}: {count}");
    }
    let seeds = column(7);
    assert!(seeds.iter().all(|s| *s >= 0.0));
    assert!((mean(&seeds) / (i64::MAX as f64) - 0.5).abs() < 0.02);
}
