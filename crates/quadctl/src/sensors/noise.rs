//! The random streams of the sensing stage (docs/sensing.md §1): one ChaCha8 stream per sensor
//! and axis, derived from `sensors.seed` the way the Dryden turbulence derives its per-axis
//! streams (`ChaCha8Rng::seed_from_u64(seed)`, then `set_stream(id)`), so a run repeats bit for
//! bit and another seed draws other numbers. The ids start at [`FIRST_STREAM`], away from the
//! turbulence's 0, 1, 2, so a sensor seed equal to the turbulence seed still draws other numbers.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// The first stream id of the sensors.
pub const FIRST_STREAM: u64 = 100;

/// The gyroscope's axis `i` (its white noise, then its bias walk, per sample).
pub const GYRO: u64 = FIRST_STREAM;
/// The accelerometer's axis `i`.
pub const ACCEL: u64 = FIRST_STREAM + 3;
/// The motion capture's position axis `i`.
pub const MOCAP_POSITION: u64 = FIRST_STREAM + 6;
/// The motion capture's velocity axis `i`.
pub const MOCAP_VELOCITY: u64 = FIRST_STREAM + 9;
/// The motion capture's attitude axis `i` (the right perturbation δθ).
pub const MOCAP_ATTITUDE: u64 = FIRST_STREAM + 12;
/// The motion capture's dropouts.
pub const MOCAP_DROPOUT: u64 = FIRST_STREAM + 15;

/// Stream `id` of `seed`, at its start.
pub fn stream(seed: u64, id: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(id);
    rng
}

/// Three streams `first`, `first + 1`, `first + 2` of `seed` (one per axis).
pub fn axes(seed: u64, first: u64) -> [ChaCha8Rng; 3] {
    [
        stream(seed, first),
        stream(seed, first + 1),
        stream(seed, first + 2),
    ]
}

/// A standard normal draw.
#[inline]
pub fn normal(rng: &mut ChaCha8Rng) -> f64 {
    rng.sample(StandardNormal)
}

/// A uniform draw in [0, 1).
#[inline]
pub fn uniform(rng: &mut ChaCha8Rng) -> f64 {
    rng.random::<f64>()
}

/// exp(θ) of a rotation vector θ \[rad\]: the unit quaternion (cos(|θ|/2), sin(|θ|/2) θ/|θ|).
/// For |θ| < 0.01 rad (the per-step rotations of the filters) by its Taylor series,
/// w = 1 − |θ|²/8 + |θ|⁴/384, v = θ/2 (1 − |θ|²/24 + |θ|⁴/1920), whose truncation error is
/// below 1e-16, without a sine, a cosine or a square root; exp(0) is the identity exactly.
#[inline]
pub fn rotation_exp(theta: &Vector3<f64>) -> UnitQuaternion<f64> {
    let a2 = theta.norm_squared();
    if a2 < 1e-4 {
        let w = 1.0 - a2 / 8.0 + a2 * a2 / 384.0;
        let s = 0.5 * (1.0 - a2 / 24.0 + a2 * a2 / 1920.0);
        UnitQuaternion::new_unchecked(Quaternion::new(w, s * theta.x, s * theta.y, s * theta.z))
    } else {
        UnitQuaternion::from_scaled_axis(*theta)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_series_exponential_matches_the_closed_form() {
        assert_eq!(rotation_exp(&Vector3::zeros()), UnitQuaternion::identity());
        for v in [
            Vector3::new(1e-3, -2e-3, 5e-4),
            Vector3::new(0.0099, 0.0, 0.0),
            Vector3::new(0.004, 0.006, -0.0075),
            Vector3::new(0.3, -0.2, 0.1),
        ] {
            let (a, b) = (rotation_exp(&v), UnitQuaternion::from_scaled_axis(v));
            assert!((a.coords - b.coords).amax() < 1e-16, "{v}");
        }
    }

    #[test]
    fn streams_repeat_and_differ_by_seed_and_id() {
        let draw = |seed, id| {
            let mut r = stream(seed, id);
            (0..4).map(|_| normal(&mut r)).collect::<Vec<_>>()
        };
        assert_eq!(draw(3, GYRO), draw(3, GYRO));
        assert_ne!(draw(3, GYRO), draw(4, GYRO));
        assert_ne!(draw(3, GYRO), draw(3, GYRO + 1));
        // Not the turbulence's streams of the same seed.
        assert_ne!(draw(3, GYRO), draw(3, 0));
    }
}
