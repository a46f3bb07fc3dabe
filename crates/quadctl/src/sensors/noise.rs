//! The random streams of the sensing stage (docs/sensing.md §1): one ChaCha8 stream per sensor
//! and axis, derived from `sensors.seed` the way the Dryden turbulence derives its per-axis
//! streams (`ChaCha8Rng::seed_from_u64(seed)`, then `set_stream(id)`), so a run repeats bit for
//! bit and another seed draws other numbers. The ids start at [`FIRST_STREAM`], away from the
//! turbulence's 0, 1, 2, so a sensor seed equal to the turbulence seed still draws other numbers.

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

#[cfg(test)]
mod tests {
    use super::*;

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
