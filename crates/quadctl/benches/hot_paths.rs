//! Benchmarks of the hot paths (issue: hardening and speed). Run with
//! `cargo bench -p quadctl --bench hot_paths`; divan prints median and mean per iteration.
//!
//! - `esspc_height_update`: the height move (S17, N2 = Nu = 3) for given β and state;
//! - `esspc_xy_update`: the x–y moves of both axes (S17, N2 = Nu = 10, one shared
//!   factorisation) for given β and states;
//! - `esspc_position_update`: a whole E-SSPC update (reference inputs, height, x–y, tilt
//!   limit, inversion, integrals);
//! - one nonlinear H∞ update;
//! - one plant RK4 step;
//! - one whole `circle` run (40 s, 40 000 plant steps) without file output.

use divan::{black_box, Bencher};
use nalgebra::Vector3;
use quadctl::control::IntegralAction;
use quadctl::control::{
    AttitudeController, AttitudeInput, AttitudeReference, CommandLimits, Esspc, EsspcTuning,
    HinfAttitude, HinfTuning, PositionController,
};
use quadctl::model::{
    AppliedInput, PlantParams, PlantState, RigidBody, Saturation, VehicleParams, Wrench,
};

#[path = "../tests/common/mod.rs"]
mod common;
use common::{measurement, sample};

fn main() {
    divan::main();
}

fn esspc() -> Esspc {
    Esspc::new(
        &VehicleParams::paper(),
        &EsspcTuning::default(),
        &CommandLimits::default(),
        0.05,
        IntegralAction::On,
    )
    .unwrap()
}

/// One whole E-SSPC position update: height + x–y + inversion + integrals.
#[divan::bench]
fn esspc_position_update(b: Bencher) {
    let mut c = esspc();
    let (m, r) = (measurement(), sample());
    b.bench_local(|| black_box(c.update(black_box(&m), black_box(&r))));
}

/// One E-SSPC height update (N2 = Nu = 3): assembly and Cholesky solve of the move.
#[divan::bench]
fn esspc_height_update(b: Bencher) {
    let mut axis = esspc().height().clone();
    let x = [0.1, -0.2, 0.05];
    b.bench_local(|| black_box(axis.first_moves(black_box(0.98), [black_box(&x[..])], "bench")));
}

/// One E-SSPC x–y update (N2 = Nu = 10, both axes, one shared factorisation).
#[divan::bench]
fn esspc_xy_update(b: Bencher) {
    let mut axis = esspc().x_axis().clone();
    let (sx, sy) = ([0.1, -0.2, 0.05], [-0.3, 0.1, 0.02]);
    b.bench_local(|| {
        black_box(axis.first_moves(
            black_box(1.02),
            [black_box(&sx[..]), black_box(&sy[..])],
            "bench",
        ))
    });
}

/// One nonlinear H∞ update (S21) with its integral.
#[divan::bench]
fn hinf_update(b: Bencher) {
    let mut c = HinfAttitude::new(
        &VehicleParams::paper(),
        &HinfTuning::default(),
        0.001,
        IntegralAction::On,
    )
    .unwrap();
    let input = AttitudeInput {
        eta: Vector3::new(0.05, -0.08, 0.4),
        eta_dot: Vector3::new(0.1, 0.2, -0.05),
        reference: AttitudeReference {
            eta: Vector3::new(0.06, -0.07, 0.0),
            eta_dot: Vector3::new(0.0, 0.1, 0.0),
            eta_ddot: Vector3::new(1.0, -2.0, 0.0),
        },
        torque_saturated: [false; 3],
    };
    b.bench_local(|| black_box(c.update(black_box(&input))));
}

/// One RK4 step of the plant (S7) with cross inertia.
#[divan::bench]
fn plant_rk4_step(b: Bencher) {
    let params = PlantParams::new(&VehicleParams::paper(), 1.0, 1.0, [2e-4, 4e-4, 3e-4]).unwrap();
    let plant = RigidBody::new(params);
    let state = PlantState::from_euler(
        Vector3::new(0.0, 0.5, 0.5),
        Vector3::new(0.1, 0.0, 0.2),
        Vector3::new(0.05, -0.08, 0.4),
        Vector3::new(0.1, 0.2, -0.05),
    );
    let input = AppliedInput {
        thrust: 7.3,
        torque_body: Vector3::new(0.01, -0.02, 0.005),
        saturation: Saturation::default(),
    };
    let wrench = Wrench {
        force_w: Vector3::new(1.0, 0.0, 0.0),
        torque_b: Vector3::zeros(),
    };
    b.bench_local(|| black_box(plant.step(black_box(&state), &input, &wrench, 0.001)));
}

/// One whole `circle` run (40 000 plant steps, trace in memory, no files), without and with
/// the per-update wall-clock measurement of docs/metrics.md.
#[divan::bench(args = [false, true], sample_count = 20)]
fn circle_run(b: Bencher, measure_control_time: bool) {
    let mut sim = common::builtin("circle").build().unwrap();
    sim.set_measure_control_time(measure_control_time);
    b.bench_local(|| black_box(sim.run()));
}
