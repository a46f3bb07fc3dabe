//! The position controller's own command limits (S19 step 1 and the tilt limit of step 2).

use crate::error::{check, ConfigError, Rule};

/// The position controller's own limits (`[controller]`: `thrust_min_n`, `thrust_max_n`,
/// `tilt_max_rad`). A controller never reads the plant's actuator settings. Valid by
/// construction ([`CommandLimits::new`]): finite thrust bounds with thrust_min < thrust_max and
/// a tilt in (0, π/2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommandLimits {
    /// Lowest commanded thrust \[N\].
    thrust_min: f64,
    /// Highest commanded thrust \[N\].
    thrust_max: f64,
    /// Largest total tilt acos(cθ cφ) commanded \[rad\], in (0, π/2).
    tilt_max: f64,
}

impl Default for CommandLimits {
    /// U1 ∈ [0, 20] N, tilt ≤ 0.5 rad.
    fn default() -> Self {
        Self {
            thrust_min: 0.0,
            thrust_max: 20.0,
            tilt_max: 0.5,
        }
    }
}

impl CommandLimits {
    /// The limits U1 ∈ \[thrust_min, thrust_max\] \[N\] and a total tilt ≤ tilt_max \[rad\].
    ///
    /// # Errors
    /// A [`ConfigError`] at `controller.thrust_min_n` / `controller.thrust_max_n` for a
    /// non-finite bound or thrust_min ≥ thrust_max, at `controller.tilt_max_rad` for a tilt
    /// outside (0, π/2).
    pub fn new(thrust_min: f64, thrust_max: f64, tilt_max: f64) -> Result<Self, ConfigError> {
        check::finite("controller.thrust_min_n", thrust_min)?;
        check::finite("controller.thrust_max_n", thrust_max)?;
        if thrust_min >= thrust_max {
            return Err(ConfigError::new(
                "controller.thrust_min_n",
                Rule::Other(format!(
                    "must be < controller.thrust_max_n = {thrust_max}, got {thrust_min}"
                )),
            ));
        }
        check::open_interval(
            "controller.tilt_max_rad",
            tilt_max,
            0.0,
            std::f64::consts::FRAC_PI_2,
            "(0, pi/2)",
        )?;
        Ok(Self {
            thrust_min,
            thrust_max,
            tilt_max,
        })
    }

    /// Lowest commanded thrust \[N\].
    #[inline]
    pub fn thrust_min(&self) -> f64 {
        self.thrust_min
    }

    /// Highest commanded thrust \[N\].
    #[inline]
    pub fn thrust_max(&self) -> f64 {
        self.thrust_max
    }

    /// Largest total tilt acos(cθ cφ) commanded \[rad\], in (0, π/2).
    #[inline]
    pub fn tilt_max(&self) -> f64 {
        self.tilt_max
    }

    /// U1 clamped to the limits, and whether the clamp was active (S19 step 1). A non-finite
    /// thrust becomes NaN, never a limit value (`f64::clamp` would turn +∞ into the maximum),
    /// so it reaches the finiteness guard of (S19) (a `controller_error`).
    #[inline]
    pub fn clamp_thrust(&self, thrust: f64) -> (f64, bool) {
        if !thrust.is_finite() {
            return (f64::NAN, false);
        }
        (
            thrust.clamp(self.thrust_min, self.thrust_max),
            thrust < self.thrust_min || thrust > self.thrust_max,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_limits_are_refused_with_their_key() {
        let key = |r: Result<CommandLimits, ConfigError>| r.unwrap_err().key;
        assert_eq!(
            key(CommandLimits::new(f64::NAN, 20.0, 0.5)),
            "controller.thrust_min_n"
        );
        assert_eq!(
            key(CommandLimits::new(0.0, f64::NAN, 0.5)),
            "controller.thrust_max_n"
        );
        assert_eq!(
            key(CommandLimits::new(30.0, 20.0, 0.5)),
            "controller.thrust_min_n"
        );
        assert_eq!(
            key(CommandLimits::new(0.0, 20.0, f64::NAN)),
            "controller.tilt_max_rad"
        );
        assert_eq!(
            key(CommandLimits::new(0.0, 20.0, 1.6)),
            "controller.tilt_max_rad"
        );
        let l = CommandLimits::new(1.0, 12.0, 0.3).unwrap();
        assert_eq!(
            (l.thrust_min(), l.thrust_max(), l.tilt_max()),
            (1.0, 12.0, 0.3)
        );
        assert_eq!(l.clamp_thrust(15.0), (12.0, true));
        assert_eq!(
            CommandLimits::default(),
            CommandLimits::new(0.0, 20.0, 0.5).unwrap()
        );
    }
}
