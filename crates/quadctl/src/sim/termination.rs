//! How a run ends (docs/simulation.md §6, S11).

use crate::error::{check, ConfigError, ControlError};
use std::fmt;

/// Why a run stopped early.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DivergenceReason {
    /// |φ| or |θ| ≥ π/2 − 0.05 rad.
    Tilt,
    /// ‖p − p_ref(t)‖ beyond `termination.max_position_error_m`.
    Position,
    /// A NaN or ∞ in the state or in a command (a controller that *reports* one ends the run
    /// [`Termination::ControllerError`] instead).
    NonFinite,
}

impl DivergenceReason {
    /// The word used in `metrics.json`.
    pub fn name(self) -> &'static str {
        match self {
            DivergenceReason::Tilt => "tilt",
            DivergenceReason::Position => "position",
            DivergenceReason::NonFinite => "non_finite",
        }
    }
}

/// The end of a run.
#[derive(Debug, Clone, PartialEq)]
pub enum Termination {
    /// Ran to T.
    Completed,
    /// Stopped at `t` \[s\] because of `reason`; `detail` says what was seen.
    Diverged {
        /// Why.
        reason: DivergenceReason,
        /// When \[s\] (the time of the first bad row).
        t: f64,
        /// What, in words (e.g. `|θ| = 1.53 rad`).
        detail: String,
    },
    /// Stopped at `t` \[s\] because the controller returned an error (a non-finite input or
    /// value, a matrix it could not factorise): the row at `t` holds NaN commands.
    ControllerError {
        /// When \[s\].
        t: f64,
        /// What the controller reported.
        cause: ControlError,
    },
}

impl Termination {
    /// The word used in `metrics.json` (`completed`, `diverged`, `controller_error`).
    pub fn kind(&self) -> &'static str {
        match self {
            Termination::Completed => "completed",
            Termination::Diverged { .. } => "diverged",
            Termination::ControllerError { .. } => "controller_error",
        }
    }

    /// True for [`Termination::Completed`].
    pub fn is_completed(&self) -> bool {
        matches!(self, Termination::Completed)
    }
}

impl fmt::Display for Termination {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Termination::Completed => write!(f, "completed"),
            Termination::Diverged { reason, t, detail } => {
                // t = k h carries float noise (0.23900000000000002): shown to the nanosecond.
                let t = (t * 1e9).round() / 1e9;
                write!(f, "diverged ({}) at t = {t} s: {detail}", reason.name())
            }
            Termination::ControllerError { t, cause } => {
                let t = (t * 1e9).round() / 1e9;
                write!(f, "controller_error at t = {t} s: {cause}")
            }
        }
    }
}

/// |φ|, |θ| must stay below this \[rad\] (S11): π/2 − 0.05.
pub const MAX_TILT: f64 = std::f64::consts::FRAC_PI_2 - 0.05;

/// The plant's validity set (S11). Valid by construction ([`ValidityLimits::new`]): the tilt
/// bound is (S11)'s, the position bound finite and > 0 (a NaN bound, which would silently
/// disable the check, is refused).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValidityLimits {
    /// |φ|, |θ| must stay below this \[rad\] (π/2 − 0.05).
    max_tilt: f64,
    /// ‖p − p_ref‖ must stay at or below this \[m\] (default 50).
    max_position_error: f64,
}

impl ValidityLimits {
    /// The set of (S11) with ‖p − p_ref‖ ≤ `max_position_error` \[m\]
    /// (`termination.max_position_error_m`).
    ///
    /// # Errors
    /// A [`ConfigError`] at `termination.max_position_error_m` when it is not finite and > 0.
    pub fn new(max_position_error: f64) -> Result<Self, ConfigError> {
        Ok(Self {
            max_tilt: MAX_TILT,
            max_position_error: check::positive(
                "termination.max_position_error_m",
                max_position_error,
            )?,
        })
    }

    /// |φ|, |θ| must stay below this \[rad\] ([`MAX_TILT`]).
    #[inline]
    pub fn max_tilt(&self) -> f64 {
        self.max_tilt
    }

    /// ‖p − p_ref‖ must stay at or below this \[m\].
    #[inline]
    pub fn max_position_error(&self) -> f64 {
        self.max_position_error
    }
}

impl Default for ValidityLimits {
    /// The tilt of (S11), ‖p − p_ref‖ ≤ 50 m.
    fn default() -> Self {
        Self {
            max_tilt: MAX_TILT,
            max_position_error: 50.0,
        }
    }
}
