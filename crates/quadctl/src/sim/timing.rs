//! The rates of the multi-rate loop (docs/simulation.md), as integer step counts.

use crate::error::{check, ConfigError, Rule};
use crate::grid;

/// Most plant steps in one run: the trace (≈ 300 B a row) stays within a few GB.
pub const MAX_STEPS: u64 = 10_000_000;

/// h, h_att = attitude_every · h, Δt = position_every · h, T = steps · h. Valid by
/// construction ([`Timing::new`]): h finite and > 0, 1 ≤ attitude_every, position_every a
/// multiple of attitude_every, 1 ≤ steps ≤ [`MAX_STEPS`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Plant step h [s].
    h: f64,
    /// h_att / h.
    attitude_every: u64,
    /// Δt / h (a multiple of `attitude_every`).
    position_every: u64,
    /// N = T / h.
    steps: u64,
}

impl Timing {
    /// Validates the `[timing]` table and `duration_s`: h > 0, h_att a multiple of h, Δt a
    /// multiple of h_att, T > 0 a multiple of h.
    ///
    /// # Errors
    /// A [`ConfigError`] at the `timing.*` key or `duration_s` of the first value that is not
    /// finite and > 0, not on its grid ([`Rule::NotOnGrid`]), shorter than one plant step, or
    /// too long for the step counter ([`Rule::TooManySteps`]).
    pub fn new(
        plant_step_s: f64,
        attitude_step_s: f64,
        position_step_s: f64,
        duration_s: f64,
    ) -> Result<Self, ConfigError> {
        let h = check::positive("timing.plant_step_s", plant_step_s)?;
        check::positive("timing.attitude_step_s", attitude_step_s)?;
        check::positive("timing.position_step_s", position_step_s)?;
        check::positive("duration_s", duration_s)?;
        let attitude_every = grid::steps(
            "timing.attitude_step_s",
            attitude_step_s,
            h,
            "timing.plant_step_s",
        )?;
        let position_every = grid::steps(
            "timing.position_step_s",
            position_step_s,
            h,
            "timing.plant_step_s",
        )?;
        if attitude_every == 0 {
            return Err(ConfigError::new(
                "timing.attitude_step_s",
                Rule::Other(format!(
                    "must be at least timing.plant_step_s = {h} s, got {attitude_step_s}"
                )),
            ));
        }
        if position_every == 0 || position_every % attitude_every != 0 {
            return Err(ConfigError::new(
                "timing.position_step_s",
                Rule::NotOnGrid {
                    value: position_step_s,
                    step: attitude_step_s,
                    step_name: "timing.attitude_step_s".into(),
                },
            ));
        }
        let steps = grid::steps("duration_s", duration_s, h, "timing.plant_step_s")?;
        if steps == 0 {
            return Err(ConfigError::new(
                "duration_s",
                Rule::Other(format!("must be at least one plant step ({h} s)")),
            ));
        }
        if steps > MAX_STEPS {
            return Err(ConfigError::new(
                "duration_s",
                Rule::Other(format!(
                    "{duration_s} s at a plant step of {h} s is {steps} steps; the limit is \
                     {MAX_STEPS} (the trace is kept in memory, about 300 bytes per step)"
                )),
            ));
        }
        Ok(Self {
            h,
            attitude_every,
            position_every,
            steps,
        })
    }

    /// Plant step h \[s\].
    pub fn plant_step(&self) -> f64 {
        self.h
    }

    /// h_att / h (≥ 1).
    #[inline]
    pub fn attitude_every(&self) -> u64 {
        self.attitude_every
    }

    /// Δt / h (a multiple of [`Timing::attitude_every`]).
    #[inline]
    pub fn position_every(&self) -> u64 {
        self.position_every
    }

    /// N = T / h (in 1..=[`MAX_STEPS`]).
    #[inline]
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Attitude step h_att \[s\].
    pub fn attitude_step(&self) -> f64 {
        self.attitude_every as f64 * self.plant_step()
    }

    /// Position step Δt \[s\].
    pub fn position_step(&self) -> f64 {
        self.position_every as f64 * self.plant_step()
    }

    /// Duration T \[s\].
    pub fn duration(&self) -> f64 {
        self.time(self.steps)
    }

    /// t_k = (k as f64) · h \[s\], never a running float sum.
    #[inline]
    pub fn time(&self, k: u64) -> f64 {
        k as f64 * self.plant_step()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_rates_give_integer_counts() {
        let t = Timing::new(0.001, 0.001, 0.05, 40.0).unwrap();
        assert_eq!(
            (t.attitude_every(), t.position_every(), t.steps()),
            (1, 50, 40_000)
        );
        assert_eq!(t.time(40_000), 40.0);
    }

    #[test]
    fn rates_that_do_not_divide_are_rejected() {
        assert_eq!(
            Timing::new(0.001, 0.002, 0.005, 1.0).unwrap_err().key,
            "timing.position_step_s"
        );
        assert_eq!(
            Timing::new(0.001, 0.0015, 0.03, 1.0).unwrap_err().key,
            "timing.attitude_step_s"
        );
        assert_eq!(
            Timing::new(0.001, 0.001, 0.05, 1.0005).unwrap_err().key,
            "duration_s"
        );
        assert_eq!(
            Timing::new(0.0, 0.001, 0.05, 1.0).unwrap_err().key,
            "timing.plant_step_s"
        );
    }
}
