//! The controller tuning a vehicle preset carries (docs/vehicle.md §6).

use crate::model::presets::VehiclePreset;

/// The controller tuning a preset carries (docs/vehicle.md §6): the keys a file read with
/// this preset takes as defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PresetTuning {
    /// `controller.thrust_max_n` \[N\]: what the four rotors give at Ω_max (rounded down).
    pub thrust_max_n: f64,
    /// `plant.cross_inertia_kg_m2` [kg·m²]: the paper's structural uncertainty
    /// [2, 4, 3]·10⁻⁴ scaled by I_xx / 0.004 (the paper's values would make the Crazyflie's J_p
    /// indefinite).
    pub cross_inertia_kg_m2: [f64; 3],
    /// `controller.hinf.wu`: keeps the H∞ pole −1/(ωu² I_x) of (S22) at the paper's
    /// −1/(1.5² · 0.004) ≈ −111 rad/s, ωu = 1.5 √(0.004 / I_x), rounded — unless the motors
    /// are slower than that (Crazyflie).
    pub hinf_wu: f64,
}

/// The tuning of `preset`: the paper's for `paper`, scaled for the others.
pub fn preset_tuning(preset: VehiclePreset) -> PresetTuning {
    let ratio = preset.vehicle().inertia.x / VehiclePreset::Paper.vehicle().inertia.x;
    let cross_inertia_kg_m2 = [2.0e-4 * ratio, 4.0e-4 * ratio, 3.0e-4 * ratio];
    match preset {
        VehiclePreset::Paper => PresetTuning {
            thrust_max_n: 20.0,
            cross_inertia_kg_m2,
            hinf_wu: 1.5,
        },
        // 4 · 5.57e-6 · 1500² = 50.1 N; √(0.004 / 3.65e-3) · 1.5 = 1.57.
        VehiclePreset::Hummingbird => PresetTuning {
            thrust_max_n: 50.0,
            cross_inertia_kg_m2,
            hinf_wu: 1.6,
        },
        // 4 · 2.3e-8 · 2500² = 0.575 N. The pole rule would give ωu = 25, but the Crazyflie's
        // motors are slow (τ_m = 72 ms, a pole at −14 rad/s): the attitude loop must stay below
        // them, and ωu = 100 puts the H∞ pole at −1/(100² · 1.43e-5) ≈ −7 rad/s (with ωu ≤ 60
        // the rotor plant tips over within 1.3 s of the circle's start).
        VehiclePreset::Crazyflie => PresetTuning {
            thrust_max_n: 0.575,
            cross_inertia_kg_m2,
            hinf_wu: 100.0,
        },
    }
}

/// Writes the tuning of the file's `vehicle.preset` into the document wherever the file (or
/// `--set`) gives no value: `plant.cross_inertia_kg_m2`, `controller.thrust_max_n`, and
/// `controller.hinf.wu` when the controller is `mpc-hinf` (the default kind). A document without a preset, or whose
/// preset is not a known word, is left alone (deserialisation then reports the word).
#[cfg(feature = "toml")]
pub fn apply_preset_tuning(doc: &mut toml::Table) {
    let Some(preset) = doc
        .get("vehicle")
        .and_then(|v| v.get("preset"))
        .and_then(|p| p.as_str())
        .and_then(|p| p.parse::<VehiclePreset>().ok())
    else {
        return;
    };
    let tuning = preset_tuning(preset);
    if let Some(plant) = doc
        .entry("plant")
        .or_insert_with(|| toml::Value::Table(toml::Table::new()))
        .as_table_mut()
    {
        plant.entry("cross_inertia_kg_m2").or_insert_with(|| {
            toml::Value::Array(
                tuning
                    .cross_inertia_kg_m2
                    .iter()
                    .map(|v| toml::Value::Float(*v))
                    .collect(),
            )
        });
    }
    let Some(controller) = doc
        .entry("controller")
        .or_insert_with(|| toml::Value::Table(toml::Table::new()))
        .as_table_mut()
    else {
        return;
    };
    controller
        .entry("thrust_max_n")
        .or_insert(toml::Value::Float(tuning.thrust_max_n));
    let mpc_hinf = controller
        .get("kind")
        .is_none_or(|k| k.as_str() == Some("mpc-hinf"));
    if mpc_hinf {
        if let Some(hinf) = controller
            .entry("hinf")
            .or_insert_with(|| toml::Value::Table(toml::Table::new()))
            .as_table_mut()
        {
            hinf.entry("wu")
                .or_insert(toml::Value::Float(tuning.hinf_wu));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(feature = "toml")]
    #[test]
    fn a_preset_tuning_fills_only_missing_controller_keys() {
        let mut doc: toml::Table = "[vehicle]\npreset = \"crazyflie\"\n[controller.hinf]\nw1 = 0.2"
            .parse()
            .unwrap();
        apply_preset_tuning(&mut doc);
        assert_eq!(doc["controller"]["thrust_max_n"].as_float(), Some(0.575));
        assert_eq!(doc["controller"]["hinf"]["wu"].as_float(), Some(100.0));
        let cross = doc["plant"]["cross_inertia_kg_m2"].as_array().unwrap();
        assert!((cross[0].as_float().unwrap() - 2e-4 * 1.43e-5 / 0.004).abs() < 1e-15);
        let mut doc: toml::Table =
            "[vehicle]\npreset = \"crazyflie\"\n[controller]\nkind = \"backstepping\"\nthrust_max_n = 0.5"
                .parse()
                .unwrap();
        apply_preset_tuning(&mut doc);
        assert_eq!(doc["controller"]["thrust_max_n"].as_float(), Some(0.5));
        assert!(doc["controller"].get("hinf").is_none());
        let mut doc: toml::Table = "name = \"x\"".parse().unwrap();
        apply_preset_tuning(&mut doc);
        assert!(doc.get("controller").is_none());
    }
}
