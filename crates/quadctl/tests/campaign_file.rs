//! The built-in campaign `campaigns/paper-mc.toml` read by the campaign types, and its supports
//! checked against the plant and the two base scenarios it varies.

use quadctl::campaign::draws::{End, Support};
use quadctl::campaign::{CampaignSpec, Source, Value};
use quadctl::model::{PlantParams, VehicleParams};
use quadctl::scenario::{ProfileConfig, Scenario};

const PAPER_MC: &str = include_str!("../../../campaigns/paper-mc.toml");
const CIRCLE: &str = include_str!("../../../scenarios/circle.toml");
const STRETCHES: &str = include_str!("../../../scenarios/stretches.toml");

fn paper_mc() -> CampaignSpec {
    CampaignSpec::from_toml(PAPER_MC).unwrap_or_else(|e| panic!("paper-mc.toml: {e}"))
}

/// The closed real interval of a support (every paper-mc key has one).
fn interval(support: &Support) -> Option<(f64, f64)> {
    match support {
        Support::Real {
            low: End::Closed(l),
            high: End::Closed(h),
        } => Some((*l, *h)),
        _ => None,
    }
}

#[test]
fn paper_mc_is_the_issue_campaign() {
    let c = paper_mc();
    assert_eq!(c.name, "paper-mc");
    assert_eq!(c.bases, ["circle", "stretches"]);
    assert_eq!(c.runs, 1000);
    let labels: Vec<_> = c.controllers.iter().map(|r| r.label.as_str()).collect();
    assert_eq!(labels, ["mpc-hinf", "backstepping"]);
    let keys: Vec<_> = c.plan.varied().iter().map(|v| v.key.as_str()).collect();
    assert_eq!(keys.len(), 5 + 12);
    assert_eq!(keys[0], "plant.mass_scale");
    assert_eq!(keys[1], "plant.inertia_scale");
    // Independent draws: no same_as.
    assert!(c
        .plan
        .varied()
        .iter()
        .all(|v| matches!(v.source, Source::Drawn { .. })));
}

#[test]
fn every_corner_of_the_plant_box_is_a_valid_plant() {
    let c = paper_mc();
    let box_of = |i: usize| interval(&c.plan.support(i).unwrap()).unwrap();
    let (m, j) = (box_of(0), box_of(1));
    assert_eq!((m, j), ((0.7, 1.3), (0.7, 1.3)));
    let cross: Vec<(f64, f64)> = (2..5).map(box_of).collect();
    // ±100 % of the defaults [2, 4, 3]·1e-4 kg·m².
    let defaults =
        quadctl::scenario::vehicle::preset_tuning(quadctl::model::presets::VehiclePreset::Paper)
            .cross_inertia_kg_m2;
    for (k, (l, h)) in cross.iter().enumerate() {
        assert_eq!(*l, 0.0);
        assert!((h - 2.0 * defaults[k]).abs() < 1e-18, "{k}: {h}");
    }
    let vehicle = VehicleParams::paper();
    for corner in 0..32u32 {
        let pick = |bit: u32, (l, h): (f64, f64)| if corner & (1 << bit) == 0 { l } else { h };
        let params = PlantParams::new(
            &vehicle,
            pick(0, m),
            pick(1, j),
            [pick(2, cross[0]), pick(3, cross[1]), pick(4, cross[2])],
        );
        assert!(params.is_ok(), "corner {corner:05b}: {params:?}");
    }
}

#[test]
fn the_gusts_varied_are_the_same_in_both_bases() {
    let c = paper_mc();
    for (name, text) in [("circle", CIRCLE), ("stretches", STRETCHES)] {
        let scenario: Scenario = toml::from_str(text).unwrap();
        for g in 0..6 {
            let d = &scenario.disturbance[g];
            let value = 2 + 3 + 2 * g;
            let Some(Source::Drawn {
                dist: quadctl::campaign::Distribution::Normal { mean, .. },
                ..
            }) = c.plan.varied().get(value).map(|v| &v.source)
            else {
                panic!("{name}: vary {value} is not a normal")
            };
            assert_eq!(
                c.plan.varied()[value].key,
                format!("disturbance[{g}].value")
            );
            let gust = match d.profile {
                ProfileConfig::Step { value } | ProfileConfig::Pulse { value, .. } => Some(value),
                ProfileConfig::Sine { .. } => None,
            };
            assert_eq!(Some(*mean), gust, "{name}: gust {g}");
            let (l, h) = interval(&c.plan.support(value + 1).unwrap()).unwrap();
            let start = d.start_s;
            assert_eq!((l + h) / 2.0, start, "{name}: gust {g} onset");
            assert!(l >= 0.0 && h < scenario.duration_s, "{name}: gust {g}");
        }
    }
}

#[test]
fn paper_mc_onsets_are_drawn_on_the_time_grid() {
    let c = paper_mc();
    for i in 0..200 {
        let draw = c.plan.draw(i);
        for (key, value) in &draw.values {
            if key.ends_with("start_s") {
                let Value::Float(t) = value else {
                    panic!("{key}: {value:?}")
                };
                quadctl::grid::steps(key, *t, 0.001, "timing.plant_step_s")
                    .unwrap_or_else(|e| panic!("draw {i}: {e}"));
            }
        }
    }
}

#[test]
fn the_campaign_file_writes_back_as_it_reads() {
    let file = quadctl::campaign::CampaignFile::from_toml(PAPER_MC).unwrap();
    let text = toml::to_string(&file).unwrap();
    let again = quadctl::campaign::CampaignFile::from_toml(&text).unwrap();
    assert_eq!(file, again, "{text}");
    assert_eq!(again.validate().unwrap(), paper_mc());
}
