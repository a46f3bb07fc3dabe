//! The controller tuning a vehicle preset carries (docs/vehicle.md §6), applied to typed values.
//!
//! Three keys of a scenario are tuned by its `vehicle.preset`: `controller.thrust_max_n`,
//! `controller.hinf.wu` (`mpc-hinf`) and `plant.cross_inertia_kg_m2`. Each is an `Option` in
//! the typed scenario: a file (or `--set`, or code) that gives the key sets it, and that value
//! wins; left unset, it takes the preset's value ([`PresetTuning`], the `paper` preset's
//! without one) when the scenario is built ([`crate::scenario::Scenario::build`]) or resolved
//! ([`crate::scenario::Scenario::resolved`], what `scenario.toml` records). So a scenario
//! read from a file and one built in code with the same preset fly the same gains.

use crate::model::presets::VehiclePreset;

/// The controller tuning a preset carries (docs/vehicle.md §6): the values of the keys a
/// scenario with this preset leaves unset.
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
    /// `controller.se3.k_r` \[s⁻²\] and `k_omega` \[s⁻¹\]: RotorPy's attitude gains for the
    /// vehicle (544, 46.64 from its Hummingbird file; 310, 57 from its Crazyflie file).
    pub se3_attitude: (f64, f64),
}

/// The tuning of `preset`: the paper's for `paper`, scaled for the others.
pub fn preset_tuning(preset: VehiclePreset) -> PresetTuning {
    let ratio = preset.vehicle().inertia().x / VehiclePreset::Paper.vehicle().inertia().x;
    let cross_inertia_kg_m2 = [2.0e-4 * ratio, 4.0e-4 * ratio, 3.0e-4 * ratio];
    match preset {
        VehiclePreset::Paper => PresetTuning {
            thrust_max_n: 20.0,
            cross_inertia_kg_m2,
            hinf_wu: 1.5,
            se3_attitude: (544.0, 46.64),
        },
        // 4 · 5.57e-6 · 1500² = 50.1 N; √(0.004 / 3.65e-3) · 1.5 = 1.57.
        VehiclePreset::Hummingbird => PresetTuning {
            thrust_max_n: 50.0,
            cross_inertia_kg_m2,
            hinf_wu: 1.6,
            se3_attitude: (544.0, 46.64),
        },
        // 4 · 2.3e-8 · 2500² = 0.575 N. The pole rule would give ωu = 25, but the Crazyflie's
        // motors are slow (τ_m = 72 ms, a pole at −14 rad/s): the attitude loop must stay below
        // them, and ωu = 100 puts the H∞ pole at −1/(100² · 1.43e-5) ≈ −7 rad/s (with ωu ≤ 60
        // the rotor plant tips over within 1.3 s of the circle's start).
        VehiclePreset::Crazyflie => PresetTuning {
            thrust_max_n: 0.575,
            cross_inertia_kg_m2,
            hinf_wu: 100.0,
            se3_attitude: (310.0, 57.0),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{
        CircleConfig, PathConfig, PlantConfig, PlantModelConfig, Scenario, VehicleConfig,
    };

    /// The paper's circle on the rotors of `preset`, for `duration_s`, built in code (no TOML).
    fn in_code(preset: VehiclePreset, duration_s: f64) -> Scenario {
        Scenario {
            name: "in-code".into(),
            description: String::new(),
            duration_s,
            timing: Default::default(),
            vehicle: VehicleConfig {
                preset: Some(preset),
                ..VehicleConfig::default()
            },
            plant: PlantConfig {
                model: PlantModelConfig::rotors(),
                ..PlantConfig::default()
            },
            initial: Default::default(),
            path: PathConfig::Circle(CircleConfig::default()),
            disturbance: Vec::new(),
            simulation: Default::default(),
            controller: Default::default(),
            termination: Default::default(),
            wind: Default::default(),
            sensors: Default::default(),
            estimator: Default::default(),
            latency: Default::default(),
        }
    }

    /// Positions and commanded thrust of a run (the trace without its wall-clock times).
    fn flown(s: &Scenario) -> Vec<(nalgebra::Vector3<f64>, f64)> {
        let out = s.build().unwrap().run();
        out.trace
            .rows
            .iter()
            .map(|r| (r.position, r.thrust_cmd))
            .collect()
    }

    #[test]
    fn a_scenario_built_in_code_gets_its_presets_gains() {
        let s = in_code(VehiclePreset::Crazyflie, 0.5);
        let t = preset_tuning(VehiclePreset::Crazyflie);
        assert_eq!((t.thrust_max_n, t.hinf_wu), (0.575, 100.0));
        assert_eq!(s.vehicle.tuning(), t);
        let tuning = s.vehicle.tuning();
        assert_eq!(s.controller.limits(&tuning).unwrap().thrust_max(), 0.575);
        assert_eq!(s.controller.hinf().unwrap().tuning(&tuning).wu, t.hinf_wu);
        assert_eq!(s.plant.cross_inertia(&tuning), t.cross_inertia_kg_m2);
        // Resolved, every tuned key is written out with the preset's value.
        let r = s.resolved();
        assert_eq!(r.controller.thrust_max_n, Some(0.575));
        assert_eq!(r.controller.hinf().unwrap().wu, Some(100.0));
        assert_eq!(r.plant.cross_inertia_kg_m2, Some(t.cross_inertia_kg_m2));
        // `build` flies those gains: the same run as with them written out, and not the run
        // with the paper's (under which the Crazyflie's thrust is not limited to 0.575 N).
        let run = flown(&s);
        assert!(run.iter().all(|(_, thrust)| *thrust <= 0.575));
        assert_eq!(run, flown(&r));
        let mut paper = r.clone();
        paper.controller.thrust_max_n = Some(20.0);
        if let crate::scenario::ControlLaw::MpcHinf { hinf, .. } = &mut paper.controller.law {
            hinf.wu = Some(1.5);
        }
        assert_ne!(flown(&paper), run);
    }

    #[test]
    fn an_explicit_key_wins_over_the_preset() {
        let mut s = in_code(VehiclePreset::Crazyflie, 0.1);
        s.controller.thrust_max_n = Some(0.5);
        s.plant.cross_inertia_kg_m2 = Some([0.0; 3]);
        let r = s.resolved();
        assert_eq!(r.controller.thrust_max_n, Some(0.5));
        assert_eq!(r.controller.hinf().unwrap().wu, Some(100.0));
        assert_eq!(r.plant.cross_inertia_kg_m2, Some([0.0; 3]));
        // Without a preset, the paper's values (the defaults of every key before presets).
        let mut p = in_code(VehiclePreset::Paper, 0.1);
        p.vehicle.preset = None;
        let r = p.resolved();
        assert_eq!(r.controller.thrust_max_n, Some(20.0));
        assert_eq!(r.controller.hinf().unwrap().wu, Some(1.5));
        assert_eq!(r.plant.cross_inertia_kg_m2, Some([2.0e-4, 4.0e-4, 3.0e-4]));
        // A backstepping controller has no `hinf` to tune.
        p.controller
            .set_kind(crate::scenario::ControllerKind::Backstepping);
        assert!(p.resolved().controller.hinf().is_none());
    }

    #[cfg(feature = "toml")]
    #[test]
    fn a_file_and_code_with_the_same_preset_resolve_the_same() {
        use crate::scenario::load::{parse, Source};
        let text = "name = \"in-code\"\nduration_s = 0.5\n[vehicle]\npreset = \"crazyflie\"\n\
                    [plant]\nkind = \"rotors\"\n[path]\nkind = \"circle\"\n";
        let file = parse(
            &Source {
                name: "t".into(),
                text: text.into(),
            },
            &[],
        )
        .unwrap();
        let code = in_code(VehiclePreset::Crazyflie, 0.5);
        assert_eq!(file, code);
        assert_eq!(file.resolved(), code.resolved());
        // Explicit keys in the file win.
        let file = parse(
            &Source {
                name: "t".into(),
                text: format!(
                    "{text}[controller]\nthrust_max_n = 0.5\n[controller.hinf]\nw1 = 0.2\n"
                ),
            },
            &[],
        )
        .unwrap();
        let r = file.resolved();
        assert_eq!(r.controller.thrust_max_n, Some(0.5));
        assert_eq!(r.controller.hinf().unwrap().wu, Some(100.0));
        assert_eq!(r.controller.hinf().unwrap().w1, 0.2);
    }
}
