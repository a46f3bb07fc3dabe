//! Arbitrary inputs for the no-panic property tests (`no_panic.rs`, `no_panic_baselines.rs`):
//! special `f64` values mixed with plausible ones, and the values built from them.
#![allow(dead_code)]

use nalgebra::Vector3;
use proptest::prelude::*;
use quadctl::model::VehicleParams;
use quadctl::signals::{Measurement, Reference};

/// Values that break naive code, and the extremes of `f64`.
pub const SPECIAL: [f64; 18] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -0.0,
    1.0,
    -1.0,
    f64::MIN_POSITIVE,
    5e-324,
    -5e-324,
    f64::EPSILON,
    f64::MAX,
    f64::MIN,
    1e300,
    -1e300,
    1e-300,
    1e154,
    1e-154,
];

/// An arbitrary `f64`: a special value, any bit pattern, or a plausible magnitude (so that the
/// `Ok` paths are exercised too).
pub fn num() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => prop::sample::select(SPECIAL.to_vec()),
        2 => any::<f64>(),
        3 => -100.0..100.0f64,
        2 => 0.0..2.0f64,
    ]
}

pub fn vec3() -> impl Strategy<Value = Vector3<f64>> {
    [num(), num(), num()].prop_map(Vector3::from)
}

pub fn finite(v: f64) -> bool {
    v.is_finite()
}

pub fn all_finite<'a>(values: impl IntoIterator<Item = &'a f64>) -> bool {
    values.into_iter().all(|v| v.is_finite())
}

pub fn vehicle() -> impl Strategy<Value = Result<VehicleParams, quadctl::ConfigError>> {
    (num(), num(), num(), vec3()).prop_map(|(m, l, g, j)| VehicleParams::new(m, l, g, j))
}

/// A vehicle that is valid (arbitrary numbers within the rules).
pub fn valid_vehicle() -> impl Strategy<Value = VehicleParams> {
    vehicle().prop_map(|v| v.unwrap_or_else(|_| VehicleParams::paper()))
}

pub fn measurement() -> impl Strategy<Value = Measurement> {
    (vec3(), vec3(), vec3(), vec3()).prop_map(|(position, velocity, eta, eta_dot)| {
        Measurement::from_euler(position, velocity, eta, eta_dot)
    })
}

pub fn path_sample() -> impl Strategy<Value = Reference> {
    (vec3(), vec3(), vec3(), num()).prop_map(|(position, velocity, acceleration, yaw)| Reference {
        velocity,
        acceleration,
        ..Reference::hold(position, yaw)
    })
}
