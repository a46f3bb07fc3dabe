//! The time grid (docs/simulation.md): every time of a scenario is an integer number of plant steps.
//!
//! A time t is on the grid of step h when |t/h − round(t/h)| ≤ 1e-9 · max(1, t/h); it then counts
//! as round(t/h) steps. At run time t_k = (k as f64) · h and events compare integers.
//!
//! Because float multiplication by h > 0 is monotonic, for integers k and n,
//! `k ≥ n ⇔ (k as f64) * h ≥ (n as f64) * h`: a boundary stored as `n as f64 * h` and compared with
//! t_k = `k as f64 * h` decides exactly as the integer comparison would. Paths use this to take a
//! plain time argument.

use crate::error::{check, ConfigError, Rule};

/// Relative tolerance of the grid test (docs/simulation.md).
pub const GRID_TOLERANCE: f64 = 1e-9;

/// Largest step count of any time (beyond it t/h is no longer decided to 1e-9 anyway).
pub const MAX_GRID_STEPS: f64 = 1e15;

/// The number of steps of length `step` \[s\] in `t` \[s\], or an error naming `key` if `t` is not
/// finite, negative, or not an integer multiple of `step` (called `step_name` in the message).
///
/// # Errors
/// At `key`: [`Rule::NotFinite`] or [`Rule::Negative`] for a bad `t`, [`Rule::TooManySteps`]
/// when t / step ≥ [`MAX_GRID_STEPS`], [`Rule::NotOnGrid`] when t / step is not an integer
/// (to a relative [`GRID_TOLERANCE`]).
pub fn steps(key: &str, t: f64, step: f64, step_name: &str) -> Result<u64, ConfigError> {
    check::non_negative(key, t)?;
    let ratio = t / step;
    let n = ratio.round();
    if ratio >= MAX_GRID_STEPS {
        return Err(ConfigError::new(
            key,
            Rule::TooManySteps {
                value: t,
                step,
                step_name: step_name.to_string(),
                max_steps: MAX_GRID_STEPS,
            },
        ));
    }
    if (ratio - n).abs() <= GRID_TOLERANCE * ratio.max(1.0) {
        Ok(n as u64)
    } else {
        Err(ConfigError::new(
            key,
            Rule::NotOnGrid {
                value: t,
                step,
                step_name: step_name.to_string(),
            },
        ))
    }
}

/// The fraction `count / total` of steps, or 0 when there are none (the saturation fractions
/// of docs/metrics.md and docs/vehicle.md §7).
pub fn share(count: u64, total: u64) -> f64 {
    if total > 0 {
        count as f64 / total as f64
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn on_grid_times_count_as_rounded_steps() {
        assert_eq!(steps("t", 0.05, 0.001, "h").unwrap(), 50);
        assert_eq!(steps("t", 40.0, 0.001, "h").unwrap(), 40_000);
        assert_eq!(steps("t", 0.3, 0.1, "h").unwrap(), 3); // 0.3/0.1 = 2.9999999999999996
        assert_eq!(steps("t", 0.0, 0.001, "h").unwrap(), 0);
    }

    #[test]
    fn off_grid_and_bad_times_are_rejected_with_the_key() {
        let e = steps(
            "disturbance[0].start_s",
            5.0005,
            0.001,
            "timing.plant_step_s",
        )
        .unwrap_err();
        assert_eq!(e.key, "disturbance[0].start_s");
        assert!(e
            .to_string()
            .contains("not an integer multiple of timing.plant_step_s"));
        assert!(steps("t", -1.0, 0.001, "h").is_err());
        assert!(steps("t", f64::NAN, 0.001, "h").is_err());
        let e = steps("t", 1e300, 0.001, "h").unwrap_err();
        assert!(e.to_string().contains("1e300 s is too long"), "{e}");
    }
}
