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

// ---- The agile paths (S41) and the start ramp (S42) ----

use quadctl::path::{Ellipse, Lemniscate, Placement, Plane, Ramp, YawMode};

/// The mild ellipse of the closed-loop test: v_max 2 m/s, a_max 1 m/s², n = 2, at (0, 0, 3).
fn ellipse(yaw: YawMode) -> Ellipse {
    let p = Placement {
        yaw,
        ..Placement::at([0.0, 0.0, 3.0])
    };
    Ellipse::from_limits(&p, 2.0, 1.0, 2.0).unwrap()
}

fn lemniscate(yaw: YawMode) -> Lemniscate {
    let p = Placement {
        yaw,
        yaw_rad: 0.3,
        ..Placement::at([1.0, -2.0, 2.0])
    };
    Lemniscate::from_limits(&p, 3.0, 2.0).unwrap()
}

/// Makes one path.
type MakePath = fn() -> Box<dyn Path>;

/// Every kind of path, with and without a yaw along the tangent where it has one, each
/// unramped and ramped over `ramp` seconds.
fn every_path() -> Vec<(String, Box<dyn Path>)> {
    let vertical = Placement {
        plane: Plane::Xz,
        yaw_rad: -1.0,
        ..Placement::at([0.5, 0.5, 4.0])
    };
    let plain: Vec<(&str, MakePath)> = vec![
        ("circle", || Box::new(Circle::paper())),
        ("circle velocity", || {
            Box::new(Circle::paper().with_yaw_along_velocity())
        }),
        ("pieces", || Box::new(stretches())),
        ("ellipse constant", || Box::new(ellipse(YawMode::Constant))),
        ("ellipse velocity", || Box::new(ellipse(YawMode::Velocity))),
        ("lemniscate constant", || {
            Box::new(lemniscate(YawMode::Constant))
        }),
        ("lemniscate velocity", || {
            Box::new(lemniscate(YawMode::Velocity))
        }),
    ];
    let mut all: Vec<(String, Box<dyn Path>)> = Vec::new();
    for (name, make) in plain {
        all.push((name.into(), make()));
        all.push((
            format!("{name}, ramp 2 s"),
            Box::new(Ramp::new(make(), 2.0).unwrap()),
        ));
    }
    let e = Ellipse::new(&vertical, 1.5, 0.5, 7.0).unwrap();
    all.push(("ellipse xz".into(), Box::new(e)));
    all.push((
        "ellipse xz, ramp 2.7 s".into(),
        Box::new(Ramp::new(Box::new(e), 2.7).unwrap()),
    ));
    let l = Lemniscate::new(&vertical, 2.0, 9.0).unwrap();
    all.push((
        "lemniscate xz, ramp 0.5 s".into(),
        Box::new(Ramp::new(Box::new(l), 0.5).unwrap()),
    ));
    all
}

#[test]
fn every_path_gives_its_flat_outputs_to_the_snap() {
    // Inside the ramps (0 < t < R), after them, and the stretches' pieces shifted by the
    // ramp's R/2 = 1 s; away from t = R and from the pieces' joins, where a derivative above
    // the snap (or, for the pieces, the path itself) jumps.
    let times = [
        0.05,
        0.31,
        0.77,
        1.2,
        1.64,
        1.93,
        2.0 + 0.41,
        3.0,
        6.6,
        10.9,
        14.0,
        23.4,
        28.0,
        32.5,
        42.2,
        46.0,
        48.0,
        56.0,
    ];
    for (name, path) in every_path() {
        eprintln!("{name}");
        check_derivatives(path.as_ref(), &times);
    }
}

#[test]
fn a_ramp_starts_at_rest_and_then_is_the_path_late_by_half_the_ramp() {
    for (name, path) in every_path() {
        let Some((_, plain)) = every_path().into_iter().find(|(n, _)| {
            name.ends_with(", ramp 2 s") && n == name.trim_end_matches(", ramp 2 s")
        }) else {
            continue;
        };
        let start = path.sample(0.0);
        let zero = Vector3::zeros();
        assert_eq!(start.position, plain.sample(0.0).position, "{name}");
        assert_eq!(start.yaw, plain.sample(0.0).yaw, "{name}");
        assert_eq!(
            [start.velocity, start.acceleration, start.jerk, start.snap],
            [zero; 4],
            "{name}"
        );
        assert_eq!(
            (start.yaw_rate, start.yaw_acceleration),
            (0.0, 0.0),
            "{name}"
        );
        // From t = R on, exactly the path at t − R/2.
        for t in [2.0, 2.5, 9.0, 17.3, 58.0] {
            assert_eq!(path.sample(t), plain.sample(t - 1.0), "{name} t = {t}");
        }
        // Jerk and snap continuous across t = R (the smoothstep's s', s'', s''' vanish there).
        let (before, after) = (path.sample(2.0 - 1e-9), path.sample(2.0 + 1e-9));
        assert!((before.jerk - after.jerk).amax() < 1e-7, "{name}");
        assert!((before.snap - after.snap).amax() < 1e-7, "{name}");
    }
}

/// Largest |v| and |a| over one period sampled at `n` points.
fn peaks(path: &dyn Path, period: f64, n: u32) -> (f64, f64) {
    (0..n).fold((0.0_f64, 0.0_f64), |(v, a), i| {
        let s = path.sample(period * f64::from(i) / f64::from(n));
        (v.max(s.velocity.norm()), a.max(s.acceleration.norm()))
    })
}

#[test]
fn the_limits_are_the_peaks_of_speed_and_acceleration() {
    for (v_max, a_max, n) in [(2.0, 1.0, 2.0), (5.0, 8.0, 1.0), (1.3, 0.4, 4.5)] {
        let e = Ellipse::from_limits(&Placement::at([0.0; 3]), v_max, a_max, n).unwrap();
        let (v, a) = peaks(&e, e.period(), 200_000);
        assert!((v - v_max).abs() < 1e-6 * v_max, "ellipse {v} vs {v_max}");
        assert!((a - a_max).abs() < 1e-6 * a_max, "ellipse {a} vs {a_max}");
        let l = Lemniscate::from_limits(&Placement::at([0.0; 3]), v_max, a_max).unwrap();
        let (v, a) = peaks(&l, l.period(), 200_000);
        assert!(
            (v - v_max).abs() < 1e-6 * v_max,
            "lemniscate {v} vs {v_max}"
        );
        assert!(
            (a - a_max).abs() < 1e-6 * a_max,
            "lemniscate {a} vs {a_max}"
        );
    }
}

#[test]
fn the_yaw_along_the_tangent_points_the_nose_along_the_velocity_and_never_jumps() {
    let e = ellipse(YawMode::Velocity);
    let l = lemniscate(YawMode::Velocity);
    for (name, path, offset, turns) in [
        ("ellipse", &e as &dyn Path, 0.0, 1.0),
        ("lemniscate", &l as &dyn Path, 0.3, 0.0),
    ] {
        let period = match name {
            "ellipse" => e.period(),
            _ => l.period(),
        };
        let n = 20_000;
        let dt = 3.0 * period / f64::from(n);
        let mut last = path.sample(0.0).yaw;
        for i in 0..=n {
            let s = path.sample(f64::from(i) * dt);
            let heading = s.yaw - offset;
            let along = Vector3::new(heading.cos(), heading.sin(), 0.0);
            assert!(
                (along - s.velocity.normalize()).amax() < 1e-12,
                "{name} t = {}",
                f64::from(i) * dt
            );
            // Continuous: no 2π jump between neighbouring samples.
            assert!((s.yaw - last).abs() < 0.05, "{name}: {last} → {}", s.yaw);
            last = s.yaw;
        }
        // After one period: a full turn more on the ellipse, back where it was on the eight.
        let turned = path.sample(period).yaw - path.sample(0.0).yaw;
        assert!(
            (turned - turns * std::f64::consts::TAU).abs() < 1e-9,
            "{name}: {turned}"
        );
    }
    // The circle: the nose along the horizontal velocity (its height oscillates), a full turn
    // a lap, the yaw rate ω; the constant-yaw circle is the paper's, bit for bit.
    let c = Circle::new([0.5, -0.5], 1.5, 3.0, 1.0, 8.0, 0.2)
        .unwrap()
        .with_yaw_along_velocity();
    for i in 0..=400 {
        let s = c.sample(f64::from(i) * 0.05);
        let heading = s.yaw - 0.2;
        let along = Vector3::new(heading.cos(), heading.sin(), 0.0);
        let horizontal = Vector3::new(s.velocity.x, s.velocity.y, 0.0).normalize();
        assert!(
            (along - horizontal).amax() < 1e-12,
            "circle t = {}",
            f64::from(i) * 0.05
        );
        assert_eq!(s.yaw_rate, std::f64::consts::TAU / 8.0);
    }
    assert!((c.sample(8.0).yaw - c.sample(0.0).yaw - std::f64::consts::TAU).abs() < 1e-12);
    let paper = Circle::paper();
    for t in [0.0, 1.234, 39.999] {
        assert_eq!(paper.sample(t).yaw, 0.0);
        assert_eq!(paper.sample(t).yaw_rate, 0.0);
    }
    // Defined at rest: a ramped ellipse starts with the nose along the tangent at φ = 0, +y.
    let ramped = Ramp::new(Box::new(e), 2.0).unwrap();
    assert!((ramped.sample(0.0).yaw - PI / 2.0).abs() < 1e-15);
    assert_eq!(ramped.sample(0.0).velocity, Vector3::zeros());
}
