//! The whole cascade on the paper's circle (the built-in `circle`), and hover.
//!
//! Paper §6: "null steady-state error"; we ask for the tolerances of
//! [`analysis::SteadyError::is_null`] (5 mm and 2 mrad) over the last 4 s, once the last gust
//! (30 s) has settled.

mod common;

use quadctl::analysis::{self, Signal, SteadyError, Window, LOST_POSITION_M};
use quadctl::scenario::ControllerKind;
use quadctl::scenario::{CircleConfig, PathConfig};
use quadctl::sim::RunOutput;

fn circle(scale: f64, integral: bool, kind: ControllerKind) -> RunOutput {
    let mut s = common::builtin("circle");
    s.plant.mass_scale = scale;
    s.plant.inertia_scale = scale;
    s.controller.integral_action = integral;
    s.controller.set_kind(kind);
    let out = s.build().unwrap().run();
    assert!(out.termination.is_completed(), "{}", out.termination);
    out
}

/// Largest |position error| and |attitude error| over the last 4 s (t ∈ [36, 40] s).
fn steady_errors(out: &RunOutput) -> SteadyError {
    analysis::steady_error(&out.trace, Window::Last(4.0))
}

#[test]
fn circle_with_integral_action_has_null_steady_error_for_every_parameter_set() {
    for scale in [0.7, 1.0, 1.3] {
        let e = steady_errors(&circle(scale, true, ControllerKind::MpcHinf));
        assert!(e.is_null(), "scale {scale}: {e:?}");
    }
}

#[test]
fn circle_without_integral_action_never_returns_to_the_path() {
    let out = circle(1.0, false, ControllerKind::MpcHinf);
    // On the path before the first gust (5 s) …
    let before = analysis::distance(
        &out.trace,
        Window::Between {
            from_s: 4.0,
            to_s: 5.0,
        },
    )
    .unwrap()
    .max_m;
    assert!(
        before < LOST_POSITION_M,
        "distance {before} m before the first gust"
    );
    // … and it stays off it through the end of the run.
    let d = analysis::distance(&out.trace, Window::Last(4.0))
        .unwrap()
        .min_m;
    assert!(
        d > LOST_POSITION_M,
        "smallest distance {d} m: the vehicle should stay off the path"
    );
}

#[test]
fn backstepping_tracks_the_circle_with_null_steady_error() {
    let e = steady_errors(&circle(1.0, true, ControllerKind::Backstepping));
    assert!(e.is_null(), "{e:?}");
}

/// The built-in circle turned into a hover at (0, 0, 1) m, started there, level: a circle of
/// radius 0 with no height change is a hover reference.
fn hover(kind: ControllerKind) -> quadctl::scenario::Scenario {
    let mut s = common::builtin("circle");
    s.path = PathConfig::Circle(CircleConfig {
        radius_m: 0.0,
        z_amplitude_m: 0.0,
        z_mean_m: 1.0,
        ..CircleConfig::default()
    });
    s.initial.position_m = [0.0, 0.0, 1.0];
    s.initial.euler_rad = [0.0, 0.0, 0.0];
    s.controller.set_kind(kind);
    s
}

#[test]
fn hover_holds_with_both_controllers() {
    for kind in [ControllerKind::MpcHinf, ControllerKind::Backstepping] {
        let mut s = hover(kind);
        s.plant.cross_inertia_kg_m2 = Some([0.0; 3]);
        s.disturbance.clear();
        s.duration_s = 5.0;
        let out = s.build().unwrap().run();
        assert!(out.termination.is_completed());
        for r in &out.trace.rows {
            assert!(
                r.position_error().amax() < 1e-12,
                "{kind:?} t = {}: {}",
                r.t,
                r.position_error()
            );
            assert!(r.eta.amax() < 1e-12);
        }
    }
}

#[test]
fn hover_holds_under_the_papers_gusts_with_uncertain_mass_and_cross_inertia() {
    for kind in [ControllerKind::MpcHinf, ControllerKind::Backstepping] {
        let mut s = hover(kind);
        s.plant.mass_scale = 1.3;
        s.plant.inertia_scale = 0.7;
        let out = s.build().unwrap().run();
        assert!(out.termination.is_completed());
        // The gusts push it off (1 N is 14 % of its weight) …
        let worst = analysis::max_error(&out.trace, Window::All, Signal::Position);
        assert!(
            worst > 0.01,
            "{kind:?}: the gusts should move it ({worst} m)"
        );
        // … and the integral action brings it back to the hover point.
        let e = steady_errors(&out);
        assert!(e.is_null(), "{kind:?}: {e:?}");
    }
}

#[test]
fn a_run_is_bit_identical_when_repeated() {
    let s = common::builtin("circle");
    let mut sim = s.build().unwrap();
    let a = sim.run();
    let b = sim.run();
    let c = s.build().unwrap().run();
    assert_eq!(a.trace, b.trace);
    assert_eq!(a.trace, c.trace);
}
