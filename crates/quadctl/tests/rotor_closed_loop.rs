//! A first closed loop on the rotor plant: the paper's controllers (default `mpc-hinf`, integral
//! action) fly the `circle` path on the `paper` vehicle's rotors with `prioritized` allocation,
//! aero on, mean wind [2, 0, 0] m/s, light Dryden turbulence at 10 m, and the paper's gust
//! schedule scaled to what the rotors can resist (forces 0.5 N, roll/pitch torques 0.2 N·m, yaw
//! torque 0.05 N·m), for δm = δJ ∈ {−0.3, 0, +0.3}.
//!
//! The simulator does not hold a [`PlantModel`] yet, so this test drives the cascade with the
//! same multi-rate schedule as the simulation loop (`docs/simulation.md` steps 1–6). When the loop and
//! the `circle-rotors` scenario hold the rotor plant, this test is replaced by theirs.
//! Release mode only (`cargo test --release --test rotor_closed_loop -- --nocapture`); a debug
//! build ignores it.

mod common;

use nalgebra::Vector3;
use quadctl::model::allocation::{AllocationMode, Allocator};
use quadctl::model::presets::VehiclePreset;
use quadctl::model::rotors::RotorPlant;
use quadctl::model::{Channel, PlantModel, RotorVehicle};
use quadctl::scenario::ProfileConfig;
use quadctl::sim::Simulation;
use quadctl::wind::{dryden::W20_LIGHT, DrydenParams, WindField, WindSpec};

/// The bound on the position-error RMS over [10, 40] s [m].
const RMS_BOUND: f64 = 0.15;

struct Flight {
    rms: f64,
    /// The same scenario on the ideal plant (the wind does not act on it).
    ideal_rms: f64,
    completed: bool,
    saturated_fraction: f64,
    yaw_dropped_fraction: f64,
}

fn timing_end(sim: &Simulation) -> f64 {
    sim.timing.duration()
}

fn fly(delta: f64, seed: u64) -> Flight {
    let mut scenario = common::builtin("circle");
    scenario.plant.mass_scale = 1.0 + delta;
    scenario.plant.inertia_scale = 1.0 + delta;
    for d in scenario.disturbance.iter_mut() {
        let scaled = match d.channel {
            Channel::ForceX | Channel::ForceY | Channel::ForceZ => 0.5,
            Channel::TorqueX | Channel::TorqueY => 0.2,
            Channel::TorqueZ => 0.05,
        };
        match &mut d.profile {
            ProfileConfig::Step { value } | ProfileConfig::Pulse { value, .. } => *value = scaled,
            ProfileConfig::Sine { amplitude, .. } => *amplitude = scaled,
        }
    }
    let mut sim: Simulation = scenario.build().unwrap();
    let ideal = sim.run();
    let (sum2, count) = ideal
        .trace
        .rows
        .iter()
        .filter(|r| r.t >= 10.0 && r.t < timing_end(&sim))
        .fold((0.0, 0usize), |(s, c), r| {
            (s + r.position_error().norm_squared(), c + 1)
        });
    let ideal_rms = (sum2 / count as f64).sqrt();
    let rotors = VehiclePreset::Paper.rotors();
    let model = PlantModel::Rotors(RotorVehicle {
        plant: RotorPlant::new(*sim.plant.params(), &rotors, 1.0, true).unwrap(),
        allocator: Allocator::from_rotors(&rotors, AllocationMode::Prioritized).unwrap(),
    });
    let timing = sim.timing;
    let h = timing.plant_step();
    let mut wind = WindField::new(
        &WindSpec {
            mean: Vector3::new(2.0, 0.0, 0.0),
            gusts: Vec::new(),
            turbulence: Some(DrydenParams::new(10.0, W20_LIGHT, seed)),
        },
        h,
    )
    .unwrap();
    let mut state = model.initial_state(sim.initial, VehiclePreset::Paper.vehicle().hover_thrust());
    let (mut m, mut trig) = state.body.measure_with_trig();
    sim.controller.reset(&m.eta);
    let mut command = None;
    let mut actuation = model.actuate(&trig, 0.0, &Vector3::zeros());
    let (mut sum2, mut count) = (0.0, 0usize);
    let (mut saturated, mut yaw_dropped, mut updates) = (0usize, 0usize, 0usize);
    for k in 0..timing.steps {
        let t = timing.time(k);
        let sample = sim.path.sample(t);
        if t >= 10.0 {
            sum2 += (m.position - sample.position).norm_squared();
            count += 1;
        }
        if k % timing.position_every == 0 {
            command = Some(sim.controller.position_update(&m, &sample).unwrap());
        }
        let c = command.unwrap();
        if k % timing.attitude_every == 0 {
            let (_, tau) = sim.controller.attitude_update(
                &m,
                &c.attitude,
                actuation.applied.saturation.torque,
            );
            actuation = model.actuate(&trig, c.thrust, &tau.unwrap());
            updates += 1;
            saturated += usize::from(actuation.rotor_saturated);
            yaw_dropped += usize::from(actuation.yaw_dropped);
        }
        let w = wind.sample(k, t);
        let disturbance = sim.disturbances.wrench(k, t);
        state = model.step(&state, &actuation, &w, &disturbance, h);
        (m, trig) = state.body.measure_with_trig();
        let tilt_ok = m.eta[0].abs() < std::f64::consts::FRAC_PI_2 - 0.05
            && m.eta[1].abs() < std::f64::consts::FRAC_PI_2 - 0.05;
        if !state.is_finite() || !tilt_ok {
            return Flight {
                rms: f64::INFINITY,
                ideal_rms,
                completed: false,
                saturated_fraction: saturated as f64 / updates as f64,
                yaw_dropped_fraction: yaw_dropped as f64 / updates as f64,
            };
        }
    }
    Flight {
        rms: (sum2 / count as f64).sqrt(),
        ideal_rms,
        completed: true,
        saturated_fraction: saturated as f64 / updates as f64,
        yaw_dropped_fraction: yaw_dropped as f64 / updates as f64,
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "six 40 s runs, ~40 s in a debug build: run with --release"
)]
fn paper_vehicle_on_rotors_flies_the_circle_in_light_turbulence() {
    for delta in [-0.3, 0.0, 0.3] {
        let f = fly(delta, 7);
        println!(
            "δm = δJ = {delta:+.1}: completed {}, position RMS over [10, 40] s = {:.4} m \
             (ideal plant {:.4} m), rotor saturation {:.3}, yaw dropped {:.3}",
            f.completed, f.rms, f.ideal_rms, f.saturated_fraction, f.yaw_dropped_fraction
        );
        assert!(f.completed, "δ = {delta}: diverged");
        assert!(f.rms < RMS_BOUND, "δ = {delta}: RMS {} m", f.rms);
    }
}
