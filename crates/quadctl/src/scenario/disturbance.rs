//! `[[disturbance]]` tables (S10): the keys of each kind, their defaults, and the conversion of
//! their times to plant steps.

use crate::error::{check, ConfigError, Rule};
use crate::grid;
use crate::model::{Channel, Disturbance, Profile};

/// `disturbance[i].kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DisturbanceKind {
    /// `value` from `start_s` on, for ever.
    Step,
    /// `value` on [`start_s`, `end_s`).
    Pulse,
    /// `amplitude` · sin(2π `frequency_hz` t + `phase_rad`), t ≥ `start_s` (and < `end_s`).
    Sine,
}
crate::error::word_enum!(DisturbanceKind {
    Step = "step",
    Pulse = "pulse",
    Sine = "sine",
});

/// The time profile of a disturbance, with the keys of its kind only.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(tag = "kind", rename_all = "lowercase"))]
pub enum ProfileConfig {
    /// `value` from `start_s` on, for ever.
    Step {
        /// The value [N or N·m].
        value: f64,
    },
    /// `value` on [`start_s`, `end_s`).
    Pulse {
        /// The value [N or N·m].
        value: f64,
        /// End \[s\], > start_s.
        end_s: f64,
    },
    /// `amplitude` · sin(2π `frequency_hz` t + `phase_rad`) for t ≥ `start_s` (and < `end_s`).
    Sine {
        /// Amplitude [N or N·m].
        amplitude: f64,
        /// Frequency \[Hz\], ≥ 0.
        frequency_hz: f64,
        /// Phase \[rad\] (default 0).
        phase_rad: f64,
        /// End \[s\], > start_s (default: none).
        #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
        end_s: Option<f64>,
    },
}

impl ProfileConfig {
    /// Which kind of profile.
    pub fn kind(&self) -> DisturbanceKind {
        match self {
            ProfileConfig::Step { .. } => DisturbanceKind::Step,
            ProfileConfig::Pulse { .. } => DisturbanceKind::Pulse,
            ProfileConfig::Sine { .. } => DisturbanceKind::Sine,
        }
    }
}

/// One `[[disturbance]]` table: the keys every kind takes, and its profile.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(try_from = "crate::scenario::raw::DisturbanceRaw")
)]
pub struct DisturbanceConfig {
    /// Where it acts.
    pub channel: Channel,
    /// Onset \[s\] (default 0).
    pub start_s: f64,
    /// Its time profile (`kind` and its keys).
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub profile: ProfileConfig,
}

impl DisturbanceConfig {
    /// A persistent step of `value` on `channel` from `start_s` \[s\] on (the paper's gusts).
    pub fn step(channel: Channel, value: f64, start_s: f64) -> Self {
        Self {
            channel,
            start_s,
            profile: ProfileConfig::Step { value },
        }
    }

    /// Validates the table (it is `disturbance[index]`) against the plant step `h` \[s\].
    ///
    /// # Errors
    /// The first value that breaks a rule, with its key (`disturbance[2].end_s`).
    pub fn build(&self, index: usize, h: f64) -> Result<Disturbance, ConfigError> {
        let key = |k: &str| format!("disturbance[{index}].{k}");
        let start = grid::steps(&key("start_s"), self.start_s, h, "timing.plant_step_s")?;
        let end = |value: f64| -> Result<u64, ConfigError> {
            let e = grid::steps(&key("end_s"), value, h, "timing.plant_step_s")?;
            if e <= start {
                return Err(ConfigError::new(
                    key("end_s"),
                    Rule::Other(format!("must be > start_s = {}, got {value}", self.start_s)),
                ));
            }
            Ok(e)
        };
        let profile = match self.profile {
            ProfileConfig::Step { value } => Profile::Step {
                value: check::finite(&key("value"), value)?,
                start,
            },
            ProfileConfig::Pulse { value, end_s } => Profile::Pulse {
                value: check::finite(&key("value"), value)?,
                start,
                end: end(check::finite(&key("end_s"), end_s)?)?,
            },
            ProfileConfig::Sine {
                amplitude,
                frequency_hz,
                phase_rad,
                end_s,
            } => Profile::Sine {
                amplitude: check::finite(&key("amplitude"), amplitude)?,
                frequency_hz: check::non_negative(&key("frequency_hz"), frequency_hz)?,
                phase_rad: check::finite(&key("phase_rad"), phase_rad)?,
                start,
                end: end_s.map(end).transpose()?,
            },
        };
        Ok(Disturbance {
            channel: self.channel,
            profile,
        })
    }
}
