//! The closed loop on the rotor plant: the built-in `circle-rotors` scenario (the paper's
//! controllers with integral action fly the paper's circle on the `paper` vehicle's rotors with
//! `prioritized` allocation, aero on, mean wind [2, 0, 0] m/s, light Dryden turbulence at 10 m,
//! the paper's gusts scaled to the rotors) completes for δm = δJ ∈ {−0.3, 0, +0.3}, with a
//! position-error RMS over [10, 40] s below 0.15 m. The same runs on the ideal plant are printed
//! beside them. Release mode only (`cargo test --release --test rotor_closed_loop --
//! --nocapture`); a debug build ignores it.

mod common;

use quadctl::analysis::{rms_error, Signal, Window};
use quadctl::metrics;
use quadctl::scenario::{PlantModelConfig, Scenario};
use quadctl::sim::Termination;

/// The bound on the position-error RMS over [10, 40] s [m].
const RMS_BOUND: f64 = 0.15;

fn with_delta(delta: f64) -> Scenario {
    let mut s = common::builtin("circle-rotors");
    s.plant.mass_scale = 1.0 + delta;
    s.plant.inertia_scale = 1.0 + delta;
    s
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "six 40 s runs, ~40 s in a debug build: run with --release"
)]
fn circle_rotors_completes_within_the_rms_bound_for_three_parameter_sets() {
    for delta in [-0.3, 0.0, 0.3] {
        let s = with_delta(delta);
        let out = s.build().unwrap().run();
        let rms = rms_error(&out.trace, Window::From(10.0), Signal::Position);
        let m = metrics::score(&out);
        let mut ideal = s.clone();
        ideal.plant.model = PlantModelConfig::ideal();
        ideal.vehicle = s.vehicle.without_rotor_keys();
        let ideal_out = ideal.build().unwrap().run();
        let ideal_rms = rms_error(&ideal_out.trace, Window::From(10.0), Signal::Position);
        println!(
            "δm = δJ = {delta:+.1}: {}, position RMS over [10, 40] s = {rms:.4} m (ideal plant \
             {ideal_rms:.4} m), rotor saturation {:.3}, yaw dropped {:.3}",
            out.termination,
            m.rotor_saturation_fraction.unwrap(),
            m.allocation_yaw_dropped_fraction.unwrap()
        );
        assert_eq!(out.termination, Termination::Completed, "δ = {delta}");
        assert!(rms < RMS_BOUND, "δ = {delta}: RMS {rms} m");
        // The trace carries the rotor plant's columns: rotors spinning, wind blowing.
        let last = out.trace.rows.last().unwrap();
        assert!(last.rotors.speeds.iter().all(|w| *w > 100.0));
        assert!(out
            .trace
            .rows
            .iter()
            .any(|r| (r.rotors.wind.x - 2.0).abs() > 0.1));
        assert!(ideal_out.trace.rows.iter().all(|r| r.rotors.wind.x == 0.0));
    }
}

/// Each preset with its tuning (docs/vehicle.md §6) flies the paper's circle, without gusts, on
/// its own rotors (default `clip` allocation, aero on, calm air): it completes, and the position
/// error over the final 4 s is below 1 cm.
#[test]
#[cfg_attr(debug_assertions, ignore = "three 40 s runs: run with --release")]
fn presets_fly_the_circle_on_rotors_with_their_tuning() {
    use quadctl::analysis::max_error;
    use quadctl::scenario::load::{parse, Source};
    for preset in ["paper", "hummingbird", "crazyflie"] {
        let text = format!(
            "name = \"{preset}-circle\"\nduration_s = 40.0\n[vehicle]\npreset = \"{preset}\"\n\
             [plant]\nkind = \"rotors\"\n[initial]\nposition_m = [0.0, 0.5, 0.5]\n\
             euler_rad = [0.0, 0.0, 0.5]\n[path]\nkind = \"circle\"\ncenter_m = [0.0, 0.0]\n\
             radius_m = 0.5\nz_mean_m = 3.0\nz_amplitude_m = 2.0\nperiod_s = 40.0\n"
        );
        let s = parse(
            &Source {
                name: preset.into(),
                text,
            },
            &[],
        )
        .unwrap();
        let out = s.build().unwrap().run();
        let last = max_error(&out.trace, Window::Last(4.0), Signal::Position);
        println!(
            "{preset}: {}, final 4 s max position error {last:.5} m",
            out.termination
        );
        assert_eq!(out.termination, Termination::Completed, "{preset}");
        assert!(last < 0.01, "{preset}: {last} m");
    }
}

/// The built-in `hover-gusty` (the Hummingbird holding 2 m for 60 s in moderate Dryden
/// turbulence on its rotors, `prioritized` allocation): it completes, the turbulence blows
/// (the wind speed varies by more than 1 m/s over the run), and the hover holds — position-error
/// RMS below 0.08 m and never more than 0.2 m off.
#[test]
#[cfg_attr(debug_assertions, ignore = "one 60 s rotor run: run with --release")]
fn hover_gusty_holds_its_hover_in_moderate_turbulence() {
    use quadctl::analysis::max_error;
    let out = common::builtin("hover-gusty").build().unwrap().run();
    assert_eq!(out.termination, Termination::Completed);
    let rms = rms_error(&out.trace, Window::All, Signal::Position);
    let max = max_error(&out.trace, Window::All, Signal::Position);
    let speeds: Vec<f64> = out
        .trace
        .rows
        .iter()
        .map(|r| r.rotors.wind.norm())
        .collect();
    let (lo, hi) = speeds
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)));
    let m = metrics::score(&out);
    println!(
        "hover-gusty: position RMS {rms:.4} m, max {max:.4} m, wind speed {lo:.2}–{hi:.2} m/s, \
         rotor saturation {:.3}",
        m.rotor_saturation_fraction.unwrap()
    );
    assert!(hi - lo > 1.0, "wind speed {lo}–{hi} m/s");
    assert!(rms < 0.08, "RMS {rms} m");
    assert!(max < 0.2, "max {max} m");
}
