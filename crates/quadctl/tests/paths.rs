//! Reference paths (docs/scenario-file.md §2–3): analytic derivatives against finite differences, and the
//! joins of the `stretches` pieces where docs/scenario-file.md §3 puts them.

use nalgebra::Vector3;
use quadctl::path::{Circle, Path, PieceConfig, PieceShape, Pieces};
use std::f64::consts::PI;

const H: f64 = 0.001;

fn piece(shape: PieceShape, duration_s: f64) -> PieceConfig {
    PieceConfig::new(shape, duration_s)
}

/// The `stretches` path of docs/scenario-file.md §3.
fn stretches() -> Pieces {
    let mut p = vec![
        piece(PieceShape::Hold, 5.0),
        piece(
            PieceShape::Line {
                to_m: [0.5, 0.0, 2.5],
            },
            7.0,
        ),
        piece(
            PieceShape::Line {
                to_m: [2.5, 1.0, 2.5],
            },
            10.0,
        ),
        piece(
            PieceShape::Arc {
                center_m: [2.5, 2.0],
                sweep_rad: PI,
            },
            10.0,
        ),
        piece(
            PieceShape::Step {
                to_m: [1.5, 3.0, 2.5],
            },
            8.0,
        ),
        PieceConfig {
            yaw_rad: Some(PI / 4.0),
            ..piece(
                PieceShape::Smooth {
                    to_m: [0.5, 1.0, 1.5],
                },
                10.0,
            )
        },
        piece(
            PieceShape::Step {
                to_m: [0.5, 1.0, 1.0],
            },
            10.0,
        ),
    ];
    p.shrink_to_fit();
    Pieces::new(Vector3::new(0.5, 0.0, 1.0), 0.0, &p, H).unwrap()
}

/// Checks each flat output's derivative against the central difference of the one below it
/// (velocity, acceleration, jerk, snap; yaw rate and yaw acceleration) at times where the path
/// is smooth.
fn check_derivatives(path: &dyn Path, times: &[f64]) {
    let d = 1e-5;
    for &t in times {
        let s = path.sample(t);
        let (a, b) = (path.sample(t + d), path.sample(t - d));
        let v_fd = (a.position - b.position) / (2.0 * d);
        let a_fd = (a.velocity - b.velocity) / (2.0 * d);
        assert!(
            (s.velocity - v_fd).amax() < 1e-8,
            "t = {t}: velocity {} vs {}",
            s.velocity,
            v_fd
        );
        assert!(
            (s.acceleration - a_fd).amax() < 1e-7,
            "t = {t}: acceleration {} vs {}",
            s.acceleration,
            a_fd
        );
        let j_fd = (a.acceleration - b.acceleration) / (2.0 * d);
        let s_fd = (a.jerk - b.jerk) / (2.0 * d);
        for (name, got, want) in [("jerk", s.jerk, j_fd), ("snap", s.snap, s_fd)] {
            assert!(
                (got - want).amax() < 1e-7 * (1.0 + want.amax()),
                "t = {t}: {name} {got} vs {want}"
            );
        }
        let yaw_rate_fd = (a.yaw - b.yaw) / (2.0 * d);
        let yaw_acceleration_fd = (a.yaw_rate - b.yaw_rate) / (2.0 * d);
        assert!((s.yaw_rate - yaw_rate_fd).abs() < 1e-8, "t = {t}: yaw rate");
        assert!(
            (s.yaw_acceleration - yaw_acceleration_fd).abs() < 1e-8,
            "t = {t}: yaw acceleration"
        );
    }
}

#[test]
fn circle_derivatives_match_finite_differences_and_the_paper() {
    let c = Circle::paper();
    let times: Vec<f64> = (0..40).map(|i| 0.37 + i as f64).collect();
    check_derivatives(&c, &times);
    // The jerk and snap are not zero (the differences above would pass a path that left them
    // out): at t = 0, snap = (r ω⁴, 0, −a ω⁴) with ω = π/20.
    let w4 = (PI / 20.0).powi(4);
    let snap = c.sample(0.0).snap;
    assert!((snap - Vector3::new(0.5 * w4, 0.0, -2.0 * w4)).amax() < 1e-18);
    // Paper §6: x = ½cos(πt/20), y = ½sin(πt/20), z = 3 − 2cos(πt/20), ψ = 0.
    for t in [0.0, 7.3, 20.0, 33.1] {
        let s = c.sample(t);
        let w = PI * t / 20.0;
        let want = Vector3::new(0.5 * w.cos(), 0.5 * w.sin(), 3.0 - 2.0 * w.cos());
        assert!((s.position - want).amax() < 1e-15);
        assert_eq!(s.yaw, 0.0);
    }
}

#[test]
fn piece_derivatives_match_finite_differences_inside_each_piece() {
    let p = stretches();
    // Interior times of every piece (away from the joins, where derivatives may jump).
    let times = [
        2.0, 6.1, 9.9, 13.0, 21.0, 23.4, 27.0, 31.5, 35.0, 41.2, 45.0, 49.0, 55.0,
    ];
    check_derivatives(&p, &times);
}

#[test]
fn stretches_pieces_join_where_the_spec_says() {
    let p = stretches();
    let at = |t: f64| p.sample(t).position;
    let close = |a: Vector3<f64>, b: [f64; 3]| (a - Vector3::from(b)).amax() < 1e-12;
    assert!(close(at(0.0), [0.5, 0.0, 1.0]));
    assert!(close(at(5.0), [0.5, 0.0, 1.0]));
    assert!(close(at(12.0), [0.5, 0.0, 2.5]));
    assert!(close(at(22.0), [2.5, 1.0, 2.5]));
    // hold → line → line → arc, and step → smooth, are continuous at their joins.
    for t in [5.0, 12.0, 22.0, 32.0 + 8.0] {
        assert!((at(t - 1e-7) - at(t)).amax() < 1e-6, "jump at t = {t}");
    }
    // The arc passes (3.5, 2.0) halfway and ends at (2.5, 3.0, 2.5).
    assert!(close(at(27.0), [3.5, 2.0, 2.5]));
    assert!((at(32.0 - H) - Vector3::new(2.5, 3.0, 2.5)).amax() < 1e-3);
    // The step jumps at 32 s and holds.
    assert!(close(at(32.0), [1.5, 3.0, 2.5]));
    assert!(close(at(39.999), [1.5, 3.0, 2.5]));
    assert_eq!(p.sample(35.0).velocity, Vector3::zeros());
    // The smooth move starts where the step holds, with zero velocity and acceleration, and
    // ends at rest at its target.
    let s40 = p.sample(40.0);
    assert!(close(s40.position, [1.5, 3.0, 2.5]));
    assert!(s40.velocity.amax() < 1e-12 && s40.acceleration.amax() < 1e-12);
    assert!((p.sample(50.0 - H).position - Vector3::new(0.5, 1.0, 1.5)).amax() < 1e-6);
    assert!(close(at(50.0), [0.5, 1.0, 1.0]));
    assert!(close(at(60.0), [0.5, 1.0, 1.0]));
    // Minimum-jerk midpoint: s(½) = ½.
    assert!(close(at(45.0), [1.0, 2.0, 2.0]));
    // Yaw: 0 until 40 s, then π/4 to the end.
    assert_eq!(p.sample(39.999).yaw, 0.0);
    assert_eq!(p.sample(40.0).yaw, PI / 4.0);
    assert_eq!(p.sample(60.0).yaw, PI / 4.0);
    // Line velocities: constant, (to − from)/duration.
    assert!((p.sample(8.0).velocity - Vector3::new(0.0, 0.0, 1.5 / 7.0)).amax() < 1e-15);
    assert!((p.sample(15.0).velocity - Vector3::new(0.2, 0.1, 0.0)).amax() < 1e-15);
    // The arc: radius 1, counter-clockwise at π/10 rad/s → speed π/10.
    assert!((p.sample(25.0).velocity.norm() - PI / 10.0).abs() < 1e-12);
    assert!(p.duration() == 60.0);
}

#[test]
fn the_path_holds_its_end_after_the_last_piece() {
    let p = Pieces::new(
        Vector3::zeros(),
        0.0,
        &[piece(
            PieceShape::Line {
                to_m: [1.0, 0.0, 0.0],
            },
            1.0,
        )],
        H,
    )
    .unwrap();
    // The last piece also covers its end instant: at t = 1 s the line's own velocity.
    assert_eq!(p.sample(1.0).velocity, Vector3::new(1.0, 0.0, 0.0));
    let after = p.sample(2.0);
    assert_eq!(after.position, Vector3::new(1.0, 0.0, 0.0));
    assert_eq!(after.velocity, Vector3::zeros());
}

#[test]
fn bad_pieces_are_rejected_with_their_keys() {
    let start = Vector3::new(0.5, 0.0, 1.0);
    let err = |pieces: &[PieceConfig]| Pieces::new(start, 0.0, pieces, H).unwrap_err().name;
    // A key missing or foreign to a piece's kind cannot be written here (the types hold only
    // the keys of their kind); reading a file refuses it (the CLI's tests).
    assert_eq!(
        err(&[piece(PieceShape::Hold, 1.0), piece(PieceShape::Hold, 0.0)]),
        "piece[1].duration_s"
    );
    assert_eq!(
        err(&[piece(PieceShape::Hold, 1.0005)]),
        "piece[0].duration_s"
    );
    assert_eq!(
        err(&[piece(
            PieceShape::Arc {
                center_m: [0.5, 0.0],
                sweep_rad: 1.0,
            },
            1.0,
        )]),
        "piece[0].center_m"
    );
    assert_eq!(
        err(&[piece(
            PieceShape::Step {
                to_m: [f64::NAN, 0.0, 0.0],
            },
            1.0,
        )]),
        "piece[0].to_m[0]"
    );
    assert_eq!(Pieces::new(start, 0.0, &[], H).unwrap_err().name, "piece");
}
