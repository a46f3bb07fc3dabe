//! The agile paths (S41) and the start ramp (S42) as a scenario file gives them
//! (docs/scenario-file.md §2 `[path]`): the keys read, refused and written back, and an ellipse
//! flown in closed loop.

mod common;

use quadctl::error::ConfigError;
use quadctl::path::{Circle, Path, Plane, YawMode};
use quadctl::scenario::{EllipseSize, LemniscateSize, PathConfig, Scenario};

/// A scenario of 20 s on the ideal plant with the default controller, started at rest at
/// `start` (level), flying the `[path]` table `path`.
fn scenario(path: &str, start: [f64; 3]) -> Result<Scenario, toml::de::Error> {
    toml::from_str(&format!(
        "name = \"agile\"\nduration_s = 20.0\n[initial]\nposition_m = {start:?}\n[path]\n{path}"
    ))
}

const ELLIPSE: &str = "kind = \"ellipse\"\ncenter_m = [0.0, 0.0, 3.0]\nv_max_m_s = 2.0\n\
                       a_max_m_s2 = 1.0\nellipticity = 2.0\nramp_s = 2.0\n";

#[test]
fn an_ellipse_of_limits_is_read_and_flown_by_the_default_controller() {
    // a = v²/a_max = 4 m, b = 2 m: the path starts at (4, 0, 3), where the vehicle waits.
    let s = scenario(ELLIPSE, [4.0, 0.0, 3.0]).unwrap();
    let PathConfig::Ellipse(e) = &s.path else {
        panic!("{:?}", s.path)
    };
    assert_eq!(
        e.size,
        EllipseSize::Limits {
            v_max_m_s: 2.0,
            a_max_m_s2: 1.0,
            ellipticity: 2.0
        }
    );
    assert_eq!(
        (e.plane, e.yaw, e.yaw_rad, e.ramp_s),
        (Plane::Xy, YawMode::Constant, 0.0, 2.0)
    );
    let out = s.build().unwrap().run();
    assert!(out.termination.is_completed(), "{:?}", out.termination);
    let worst = out
        .trace
        .rows
        .iter()
        .map(|r| r.position_error().norm())
        .fold(0.0, f64::max);
    eprintln!("largest position error {worst} m");
    assert!(worst < 0.1, "largest position error {worst} m");
    // The reference flown: at rest at the start, at 2 m/s at most.
    let first = &out.trace.rows[0];
    assert_eq!(first.position_ref, nalgebra::Vector3::new(4.0, 0.0, 3.0));
    assert_eq!(first.velocity_ref, nalgebra::Vector3::zeros());
    let fastest = out
        .trace
        .rows
        .iter()
        .map(|r| r.velocity_ref.norm())
        .fold(0.0, f64::max);
    assert!(fastest <= 2.0 + 1e-12 && fastest > 1.99, "{fastest} m/s");
}

#[test]
fn a_lemniscate_with_the_yaw_along_its_tangent_is_read_and_flown() {
    let s = scenario(
        "kind = \"lemniscate\"\ncenter_m = [0.0, 0.0, 2.0]\na_m = 2.0\nperiod_s = 20.0\n\
         yaw = \"velocity\"\nramp_s = 3.0\n",
        [2.0, 0.0, 2.0],
    )
    .unwrap();
    let PathConfig::Lemniscate(l) = &s.path else {
        panic!("{:?}", s.path)
    };
    assert_eq!(
        l.size,
        LemniscateSize::Axes {
            a_m: 2.0,
            period_s: 20.0
        }
    );
    let out = s.build().unwrap().run();
    assert!(out.termination.is_completed(), "{:?}", out.termination);
    // The nose follows the velocity: the vehicle's yaw against the heading of the reference
    // velocity, wrapped, once the reference moves (measured: 0.124 rad at most, the cascade's
    // lag where the yaw turns fastest, at the lobes' ends; a yaw along −v would be π off).
    let mut worst = (0.0_f64, 0.0_f64);
    for r in out
        .trace
        .rows
        .iter()
        .filter(|r| r.velocity_ref.norm() > 0.1)
    {
        let heading = r.velocity_ref.y.atan2(r.velocity_ref.x);
        let d = r.eta.z - heading;
        let d = (d.sin()).atan2(d.cos()).abs();
        worst = if d > worst.0 { (d, r.t) } else { worst };
    }
    eprintln!(
        "largest yaw off the velocity {} rad at t = {} s",
        worst.0, worst.1
    );
    assert!(worst.0 < 0.2, "{worst:?}");
    let err = out
        .trace
        .rows
        .iter()
        .map(|r| r.position_error().norm())
        .fold(0.0, f64::max);
    eprintln!("largest position error {err} m");
    assert!(err < 0.1, "{err} m");
}

#[test]
fn no_ramp_is_the_path_itself_and_is_not_written_out() {
    let circle = common::builtin("circle");
    let text = toml::to_string(&circle.resolved()).unwrap();
    assert!(!text.contains("ramp_s"), "{text}");
    let stretches = common::builtin("stretches");
    assert!(!toml::to_string(&stretches.resolved())
        .unwrap()
        .contains("ramp_s"));
    // An explicit 0 builds the very same path, sample for sample.
    let mut zero = circle.clone();
    let with_ramp = |s: &mut Scenario, ramp_s: f64| match &mut s.path {
        PathConfig::Circle(c) => c.ramp_s = ramp_s,
        _ => unreachable!(),
    };
    with_ramp(&mut zero, 0.0);
    let built = zero.path.build(0.001).unwrap();
    let paper = Circle::paper();
    for k in 0..40_000 {
        let t = f64::from(k) * 0.001;
        assert_eq!(built.sample(t), paper.sample(t), "t = {t}");
    }
    // A ramp is written out and read back.
    with_ramp(&mut zero, 1.5);
    let text = toml::to_string(&zero).unwrap();
    assert!(text.contains("ramp_s = 1.5"), "{text}");
    assert_eq!(toml::from_str::<Scenario>(&text).unwrap(), zero);
}

#[test]
fn both_size_sets_are_written_back_as_given() {
    for path in [
        ELLIPSE.to_string(),
        "kind = \"ellipse\"\ncenter_m = [1.0, 2.0, 3.0]\nplane = \"xz\"\na_m = 1.0\nb_m = 2.0\n\
         period_s = 5.0\nyaw_rad = 0.5\n"
            .into(),
        "kind = \"lemniscate\"\ncenter_m = [1.0, 2.0, 3.0]\nv_max_m_s = 2.0\na_max_m_s2 = 3.0\n\
         yaw = \"velocity\"\n"
            .into(),
    ] {
        let s = scenario(&path, [0.0; 3]).unwrap();
        let text = toml::to_string(&s.resolved()).unwrap();
        assert_eq!(
            toml::from_str::<Scenario>(&text).unwrap(),
            s.resolved(),
            "{text}"
        );
        s.build().unwrap();
    }
}

/// The message of reading `path` (a TOML error) or of building it (a [`ConfigError`]).
fn refusal(path: &str) -> String {
    match scenario(path, [0.0; 3]) {
        Err(e) => e.message().to_string(),
        Ok(s) => match s.build() {
            Err(ConfigError { key, rule }) => format!("{key}: {rule}"),
            Ok(_) => panic!("accepted: {path}"),
        },
    }
}

#[test]
fn bad_agile_paths_are_refused_naming_the_key() {
    let e = "kind = \"ellipse\"\ncenter_m = [0.0, 0.0, 3.0]\n";
    let l = "kind = \"lemniscate\"\ncenter_m = [0.0, 0.0, 3.0]\n";
    let axes = "a_m = 2.0\nb_m = 1.0\nperiod_s = 10.0\n";
    for (path, want) in [
        (format!("{e}a_m = 0.0\nb_m = 1.0\nperiod_s = 10.0\n"), "path.a_m: must be > 0"),
        (format!("{e}a_m = 1.0\nb_m = -1.0\nperiod_s = 10.0\n"), "path.b_m: must be > 0"),
        (format!("{e}a_m = 1.0\nb_m = 1.0\nperiod_s = 0.0\n"), "path.period_s: must be > 0"),
        (
            format!("{e}v_max_m_s = 2.0\na_max_m_s2 = 1.0\nellipticity = 0.5\n"),
            "path.ellipticity: must be in [1, inf)",
        ),
        (
            format!("{e}v_max_m_s = -2.0\na_max_m_s2 = 1.0\nellipticity = 1.5\n"),
            "path.v_max_m_s: must be > 0",
        ),
        (
            format!("{e}v_max_m_s = 2.0\na_max_m_s2 = inf\nellipticity = 1.5\n"),
            "path.a_max_m_s2: must be a finite number",
        ),
        (
            format!("{l}v_max_m_s = 2.0\na_max_m_s2 = 0.0\n"),
            "path.a_max_m_s2: must be > 0",
        ),
        (format!("{l}a_m = nan\nperiod_s = 3.0\n"), "path.a_m: must be a finite number"),
        (format!("{e}{axes}ramp_s = -1.0\n"), "path.ramp_s: must be >= 0"),
        (format!("{e}{axes}ramp_s = nan\n"), "path.ramp_s: must be a finite number"),
        (
            format!("{e}{axes}plane = \"xz\"\nyaw = \"velocity\"\n"),
            "path.yaw: \"velocity\" needs a horizontal path",
        ),
        (
            format!("{l}a_m = 1.0\nperiod_s = 3.0\nplane = \"xz\"\nyaw = \"velocity\"\n"),
            "path.yaw: \"velocity\" needs a horizontal path",
        ),
        (format!("{e}{axes}plane = \"yz\"\n"), "unknown variant `yz`, expected `xy` or `xz`"),
        (format!("{e}{axes}yaw = \"north\"\n"), "unknown variant `north`"),
        (
            format!("{e}{axes}v_max_m_s = 1.0\n"),
            "`v_max_m_s` cannot be given with `a_m`",
        ),
        (
            format!("{e}a_m = 1.0\nperiod_s = 3.0\n"),
            "`b_m` is required for a path of kind \"ellipse\" given `a_m`",
        ),
        (
            format!("{e}v_max_m_s = 1.0\na_max_m_s2 = 1.0\n"),
            "`ellipticity` is required for a path of kind \"ellipse\" given `v_max_m_s`",
        ),
        (e.to_string(), "a path of kind \"ellipse\" needs either `a_m`, `b_m`, `period_s` or"),
        (
            format!("{l}a_m = 1.0\nperiod_s = 3.0\nb_m = 1.0\n"),
            "`b_m` is not a key of a path of kind \"lemniscate\"",
        ),
        (
            format!("{l}a_m = 1.0\na_max_m_s2 = 3.0\n"),
            "`a_max_m_s2` cannot be given with `a_m`",
        ),
        (
            "kind = \"ellipse\"\na_m = 1.0\nb_m = 1.0\nperiod_s = 3.0\n".into(),
            "`center_m` is required for a path of kind \"ellipse\"",
        ),
        (
            "kind = \"ellipse\"\ncenter_m = [0.0, 1.0]\na_m = 1.0\nb_m = 1.0\nperiod_s = 3.0\n"
                .into(),
            "`center_m` takes 3 values on a path of kind \"ellipse\", got 2",
        ),
        (
            "kind = \"circle\"\ncenter_m = [0.0, 1.0, 2.0]\n".into(),
            "`center_m` takes 2 values on a path of kind \"circle\", got 3",
        ),
        (
            "kind = \"pieces\"\nstart_m = [0.0, 0.0, 1.0]\nyaw = \"velocity\"\n".into(),
            "`yaw` is not a key of a path of kind \"pieces\"",
        ),
        (
            "kind = \"ellipse\"\ncenter_m = [0.0, nan, 1.0]\na_m = 1.0\nb_m = 1.0\nperiod_s = 3.0\n"
                .into(),
            "path.center_m[1]: must be a finite number",
        ),
    ] {
        let got = refusal(&path);
        assert!(got.contains(want), "{path}\n→ {got}\nwants {want}");
    }
}
