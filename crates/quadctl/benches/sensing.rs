//! The cost of sensing (docs/sensing.md §7): one whole `circle-rotors` run (40 s, 40 000 plant
//! steps, metrics accumulated, no trace kept) with ideal sensing and with `mocap-imu` + the
//! complementary estimator (`circle-rotors-sensed`: IMU at 1 kHz, motion capture at 100 Hz,
//! 10 ms latency with delay compensation). The target: at most 30 % on top.
//! Run with `cargo bench -p quadctl --bench sensing`.
//!
//! Measured on the development VM (2 shared cores, loaded): fastest 36.4 ms (ideal) and
//! 48.0 ms (sensed), medians 59.3 ms and 50.0 ms (the load dominates them); by instruction count
//! (callgrind) +37 % (docs/sensing.md §7).

use divan::{black_box, Bencher};
use quadctl::metrics::{run_scored, Keep};
use quadctl::scenario::Scenario;

fn main() {
    divan::main();
}

fn fly(b: Bencher, name: &str) {
    let scenario = Scenario::builtin(name).unwrap();
    let mut sim = scenario.build().unwrap();
    sim.set_measure_control_time(false);
    b.bench_local(|| black_box(run_scored(&mut sim, Keep::Nothing).1));
}

/// `circle-rotors`, ideal sensing.
#[divan::bench(sample_count = 12, sample_size = 1)]
fn circle_rotors_ideal(b: Bencher) {
    fly(b, "circle-rotors");
}

/// `circle-rotors-sensed`: mocap-imu + complementary with delay compensation.
#[divan::bench(sample_count = 12, sample_size = 1)]
fn circle_rotors_sensed(b: Bencher) {
    fly(b, "circle-rotors-sensed");
}
