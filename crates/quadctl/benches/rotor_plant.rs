//! Benchmarks of the rotor-level vehicle's per-step parts (S24–S29). Run with
//! `cargo bench -p quadctl --bench rotor_plant`; divan prints median and mean per iteration.
//!
//! - `ideal_plant_step`: one RK4 step of the ideal plant (S7), for comparison;
//! - `rotor_plant_step`: one RK4 step of the rotor plant, aero on, motor lag, in wind;
//! - `allocation_prioritized`: one (S27) allocation of an infeasible request;
//! - `dryden_sample`: one wind sample with mean, turbulence and a gust;
//! - `circle_40s_ideal` / `circle_40s_rotors_dryden`: a whole 40 s run of the built-in
//!   `circle-rotors` (MPC + H∞) on the ideal plant and on the rotor plant with Dryden turbulence
//!   (the bound: the rotor run ≤ 2× the ideal one).

use divan::{black_box, Bencher};
use nalgebra::{Vector3, Vector4};
use quadctl::model::allocation::{AllocationMode, Allocator};
use quadctl::model::presets::VehiclePreset;
use quadctl::model::rotors::{RotorPlant, RotorState};
use quadctl::model::{
    AppliedInput, PlantParams, PlantState, Profile, RigidBody, Saturation, Wrench,
};
use quadctl::wind::{DrydenParams, WindAxis, WindField, WindGust, WindSpec};

fn main() {
    divan::main();
}

fn body() -> PlantParams {
    PlantParams::new(
        &VehiclePreset::Paper.vehicle(),
        1.1,
        0.9,
        [2e-4, 4e-4, 3e-4],
    )
    .unwrap()
}

fn state() -> PlantState {
    PlantState::from_euler(
        Vector3::new(0.1, 0.2, 3.0),
        Vector3::new(0.5, -0.2, 0.1),
        Vector3::new(0.05, -0.04, 0.3),
        Vector3::new(0.1, -0.2, 0.05),
    )
}

#[divan::bench]
fn ideal_plant_step(b: Bencher) {
    let plant = RigidBody::new(body());
    let input = AppliedInput {
        thrust: 7.5,
        torque_body: Vector3::new(0.01, -0.02, 0.005),
        saturation: Saturation::default(),
    };
    let s = state();
    b.bench(|| black_box(plant.step(black_box(&s), &input, &Wrench::default(), 1e-3)));
}

#[divan::bench]
fn rotor_plant_step(b: Bencher) {
    let plant = RotorPlant::new(body(), &VehiclePreset::Paper.rotors(), 1.0, true).unwrap();
    let s = RotorState {
        body: state(),
        rotor_speeds: Vector4::new(910.0, 905.0, 915.0, 900.0),
    };
    let commands = Vector4::new(930.0, 890.0, 920.0, 905.0);
    let wind = Vector3::new(2.0, 0.5, -0.1);
    b.bench(|| black_box(plant.step(black_box(&s), &commands, &wind, &Wrench::default(), 1e-3)));
}

#[divan::bench]
fn allocation_prioritized(b: Bencher) {
    let a = Allocator::from_rotors(&VehiclePreset::Paper.rotors(), AllocationMode::Prioritized)
        .unwrap();
    let torque = Vector3::new(0.3, -0.2, 0.5);
    b.bench(|| black_box(a.allocate(black_box(7.3), black_box(&torque))));
}

#[divan::bench]
fn dryden_sample(b: Bencher) {
    let spec = WindSpec {
        mean: Vector3::new(2.0, 0.0, 0.0),
        gusts: vec![WindGust {
            axis: WindAxis::Y,
            profile: Profile::Step {
                value: 1.0,
                start: 100,
            },
        }],
        turbulence: Some(DrydenParams::new(10.0, 7.7, 1)),
    };
    let mut wind = WindField::new(&spec, 1e-3).unwrap();
    let mut k = 0u64;
    b.bench_local(|| {
        k += 1;
        black_box(wind.sample(k, k as f64 * 1e-3))
    });
}

/// The built-in `circle-rotors`, on its rotor plant or on the ideal plant.
fn circle_rotors(rotors: bool) -> quadctl::scenario::Scenario {
    let text = include_str!("../../../scenarios/circle-rotors.toml");
    let mut s: quadctl::scenario::Scenario = toml::from_str(text).unwrap();
    if !rotors {
        s.plant.model = quadctl::scenario::PlantModelConfig::ideal();
        s.vehicle = s.vehicle.without_rotor_keys();
    }
    s
}

#[divan::bench(sample_count = 10, sample_size = 1)]
fn circle_40s_ideal(b: Bencher) {
    let mut sim = circle_rotors(false).build().unwrap();
    b.bench_local(|| black_box(sim.run()));
}

#[divan::bench(sample_count = 10, sample_size = 1)]
fn circle_40s_rotors_dryden(b: Bencher) {
    let mut sim = circle_rotors(true).build().unwrap();
    b.bench_local(|| black_box(sim.run()));
}
