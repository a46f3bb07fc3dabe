//! Shared helpers of the integration tests: loading the reference vectors of
//! `tests/data/` (written by `tools/reference_vectors.py`; see `tests/data/README.md`).
#![allow(dead_code)]

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use quadctl::scenario::Scenario;
use quadctl::signals::{Measurement, Reference};
use serde_json::Value;

/// The built-in scenario `scenarios/<name>.toml` (the same files the CLI embeds).
pub fn builtin(name: &str) -> Scenario {
    let path = format!("{}/../../scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    toml::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The parsed `tests/data/<name>`.
pub fn vectors(name: &str) -> Value {
    let path = format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

pub fn f(v: &Value) -> f64 {
    v.as_f64().expect("number")
}

pub fn vec3(v: &Value) -> Vector3<f64> {
    let a = v.as_array().expect("array");
    assert_eq!(a.len(), 3);
    Vector3::new(f(&a[0]), f(&a[1]), f(&a[2]))
}

pub fn mat3(v: &Value) -> Matrix3<f64> {
    let rows = v.as_array().expect("rows");
    assert_eq!(rows.len(), 3);
    Matrix3::from_fn(|i, j| f(&rows[i][j]))
}

pub fn dvec(v: &Value) -> DVector<f64> {
    DVector::from_iterator(
        v.as_array().expect("array").len(),
        v.as_array().unwrap().iter().map(f),
    )
}

pub fn dmat(v: &Value) -> DMatrix<f64> {
    let rows = v.as_array().expect("rows");
    let n = rows.len();
    let m = rows[0].as_array().expect("row").len();
    DMatrix::from_fn(n, m, |i, j| f(&rows[i][j]))
}

/// Largest absolute entry of a − b.
pub fn max_abs_diff<'a>(
    a: impl IntoIterator<Item = &'a f64>,
    b: impl IntoIterator<Item = &'a f64>,
) -> f64 {
    a.into_iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Largest relative entry difference |a − b| / max(|b|, floor).
pub fn max_rel_diff<'a>(
    a: impl IntoIterator<Item = &'a f64>,
    b: impl IntoIterator<Item = &'a f64>,
    floor: f64,
) -> f64 {
    a.into_iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / y.abs().max(floor))
        .fold(0.0, f64::max)
}

/// A measurement near the start of the circle (slightly tilted, moving).
pub fn measurement() -> Measurement {
    Measurement::from_euler(
        Vector3::new(0.1, 0.45, 0.9),
        Vector3::new(0.05, -0.1, 0.2),
        Vector3::new(0.05, -0.08, 0.4),
        Vector3::new(0.1, 0.2, -0.05),
    )
}

/// A path sample of the circle near t = 0.
pub fn sample() -> Reference {
    Reference {
        velocity: Vector3::new(0.0, 0.078, 0.0),
        acceleration: Vector3::new(-0.012, 0.0, 0.049),
        ..Reference::hold(Vector3::new(0.5, 0.0, 1.0), 0.0)
    }
}

/// A vehicle that meets its limits (after the `saturation` scenario of `docs/constrained.md` §4): mass
/// +30 % (hover 9.44 N), thrust ≤ 13 N, tilt ≤ 0.35 rad, a 2 m / 1.5 m step at 2 s and back at
/// 12 s, half gusts; `duration` seconds.
pub fn saturating(duration: f64) -> Scenario {
    let text = format!(
        r#"
name = "saturating"
duration_s = {duration}
[initial]
position_m = [0.0, 0.0, 1.0]
[plant]
mass_scale = 1.3
thrust_max_n = 13.0
[controller]
kind = "mpc-hinf"
thrust_max_n = 13.0
tilt_max_rad = 0.35
[path]
kind = "pieces"
start_m = [0.0, 0.0, 1.0]
[[path.piece]]
kind = "hold"
duration_s = 2.0
[[path.piece]]
kind = "step"
duration_s = 10.0
to_m = [2.0, 0.0, 2.5]
[[path.piece]]
kind = "step"
duration_s = 18.0
to_m = [0.0, 0.0, 1.0]
[[disturbance]]
channel = "force_x"
kind = "step"
value = 0.5
start_s = 5.0
[[disturbance]]
channel = "torque_x"
kind = "step"
value = 0.5
start_s = 10.0
"#
    );
    toml::from_str(&text).unwrap()
}
