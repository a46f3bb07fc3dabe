//! One update of each baseline controller (docs/se3.md, docs/px4.md, docs/indi.md). Run with
//! `cargo bench -p quadctl --bench baselines`; divan prints the median per update.
//!
//! - `se3_update`: RotorPy's SE(3) law (S33);
//! - `se3_flatness_update`: with the flatness feed-forward (S34);
//! - `se3_indi_update`: with INDI on measured rotor speeds (S39–S40);
//! - `px4_update`: the PX4 cascade with its position loop at every update (S35–S38), and
//!   `px4_attitude_update` on PX4's default schedule (the position loop one update in ten);
//! - `px4_indi_update`: PX4 with INDI as its rate loop.

use divan::{black_box, Bencher};
use nalgebra::{Matrix3, Vector3, Vector4};
use quadctl::control::indi::Indi;
use quadctl::control::px4::{torque_authority, Px4Control, Px4Gains, Px4Settings, RateLaw};
use quadctl::control::se3::{Feedforward, Se3Control, Se3Gains, Se3Vehicle};
use quadctl::control::Controller;
use quadctl::model::allocation::allocation_matrix;
use quadctl::model::presets::VehiclePreset;
use quadctl::model::VehicleParams;
use quadctl::signals::{Measurement, Reference};

#[path = "../tests/common/mod.rs"]
mod common;
use common::{measurement, sample};

fn main() {
    divan::main();
}

const H: f64 = 0.001;

fn inertia() -> Matrix3<f64> {
    Matrix3::from_diagonal(&VehicleParams::paper().inertia())
}

fn indi() -> Indi {
    let r = VehiclePreset::Paper.rotors();
    let a = allocation_matrix(&r.geometry, r.k_m / r.k_eta) * r.k_eta;
    Indi::new(8.0, H, inertia(), Some(a.fixed_rows::<3>(1).into_owned())).unwrap()
}

fn se3(feedforward: Feedforward, indi: Option<Indi>) -> Se3Control {
    let v = VehicleParams::paper();
    let vehicle = Se3Vehicle {
        mass: v.mass(),
        gravity: v.gravity(),
        inertia: inertia(),
    };
    Se3Control::new(Se3Gains::ROTORPY, feedforward, vehicle, indi, H).unwrap()
}

/// PX4 with its position loop every `position_period` \[s\].
fn px4(rate: RateLaw, position_period: f64) -> Px4Control {
    let v = VehicleParams::paper();
    let settings = Px4Settings {
        rate,
        position_period_s: position_period,
        ..Px4Settings::default()
    };
    let s = torque_authority(&VehiclePreset::Paper.rotors());
    let gains = Px4Gains::new(&settings, 0.0, 20.0, s.into()).unwrap();
    let inner = (rate == RateLaw::Indi).then(indi);
    Px4Control::new(gains, v.mass(), v.gravity(), H, inner).unwrap()
}

/// A measurement on the rotor plant (rotor speeds measured) and a reference with every flat
/// output non-zero.
fn inputs() -> (Measurement, Reference) {
    let mut m = measurement();
    m.rotor_speeds = Some(Vector4::new(1100.0, 1050.0, 1120.0, 1080.0));
    let mut r = sample();
    r.jerk = Vector3::new(0.1, -0.2, 0.05);
    r.snap = Vector3::new(-0.3, 0.1, 0.2);
    r.yaw_rate = 0.1;
    r.yaw_acceleration = -0.05;
    (m, r)
}

fn run(b: Bencher, mut c: impl Controller) {
    let (m, r) = inputs();
    c.reset(&m);
    b.bench_local(|| black_box(c.update(0.0, black_box(&m), black_box(&r))));
}

#[divan::bench]
fn se3_update(b: Bencher) {
    run(b, se3(Feedforward::None, None));
}

#[divan::bench]
fn se3_flatness_update(b: Bencher) {
    run(b, se3(Feedforward::Flatness, None));
}

#[divan::bench]
fn se3_indi_update(b: Bencher) {
    run(b, se3(Feedforward::None, Some(indi())));
}

/// The position loop at every update (the worst case: position, attitude and rate loops).
#[divan::bench]
fn px4_update(b: Bencher) {
    run(b, px4(RateLaw::Pid, H));
}

/// PX4's default schedule: the position loop at one update in ten.
#[divan::bench]
fn px4_attitude_update(b: Bencher) {
    run(b, px4(RateLaw::Pid, 10.0 * H));
}

#[divan::bench]
fn px4_indi_update(b: Bencher) {
    run(b, px4(RateLaw::Indi, H));
}
