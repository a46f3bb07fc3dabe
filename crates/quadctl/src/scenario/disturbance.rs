//! `[[disturbance]]` tables (S10): which keys each kind takes, their defaults, and the
//! conversion of their times to plant steps.

use crate::error::check::{self, KindKeys};
use crate::error::{ConfigError, Rule};
use crate::grid;
use crate::model::{Channel, Disturbance, Profile};

/// `disturbance[i].kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum DisturbanceKind {
    /// `value` from `start_s` on, for ever.
    Step,
    /// `value` on [`start_s`, `end_s`).
    Pulse,
    /// `amplitude` · sin(2π `frequency_hz` t + `phase_rad`), t ≥ `start_s` (and < `end_s`).
    Sine,
}

/// One `[[disturbance]]` table.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct DisturbanceConfig {
    /// Where it acts.
    pub channel: Channel,
    /// Its time profile.
    pub kind: DisturbanceKind,
    /// step, pulse: the value [N or N·m].
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub value: Option<f64>,
    /// Onset [s] (default 0).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub start_s: Option<f64>,
    /// pulse (required), sine (optional): end [s], > start_s.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub end_s: Option<f64>,
    /// sine: amplitude [N or N·m].
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub amplitude: Option<f64>,
    /// sine: frequency [Hz], ≥ 0.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub frequency_hz: Option<f64>,
    /// sine: phase [rad] (default 0).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub phase_rad: Option<f64>,
}

impl DisturbanceConfig {
    /// A persistent step of `value` on `channel` from `start_s` [s] on (the paper's gusts).
    pub fn step(channel: Channel, value: f64, start_s: f64) -> Self {
        Self {
            channel,
            kind: DisturbanceKind::Step,
            value: Some(value),
            start_s: Some(start_s),
            end_s: None,
            amplitude: None,
            frequency_hz: None,
            phase_rad: None,
        }
    }

    /// The same table with its defaults written out.
    pub fn resolved(&self) -> Self {
        let mut r = self.clone();
        r.start_s.get_or_insert(0.0);
        if self.kind == DisturbanceKind::Sine {
            r.phase_rad.get_or_insert(0.0);
        }
        r
    }

    /// Validates the table (it is `disturbance[index]`) against the plant step `h` [s].
    pub fn build(&self, index: usize, h: f64) -> Result<Disturbance, ConfigError> {
        let kind = format!("{:?}", self.kind).to_lowercase();
        let keys = KindKeys::new(&format!("disturbance[{index}]"), "a disturbance", &kind);
        let key = |k: &str| keys.key(k);
        let start = grid::steps(
            &key("start_s"),
            self.start_s.unwrap_or(0.0),
            h,
            "timing.plant_step_s",
        )?;
        let end = |value: f64| -> Result<u64, ConfigError> {
            let e = grid::steps(&key("end_s"), value, h, "timing.plant_step_s")?;
            if e <= start {
                return Err(ConfigError::new(
                    key("end_s"),
                    Rule::Other(format!(
                        "must be > start_s = {}, got {value}",
                        self.start_s.unwrap_or(0.0)
                    )),
                ));
            }
            Ok(e)
        };
        let profile = match self.kind {
            DisturbanceKind::Step | DisturbanceKind::Pulse => {
                keys.forbid("amplitude", self.amplitude.is_some())?;
                keys.forbid("frequency_hz", self.frequency_hz.is_some())?;
                keys.forbid("phase_rad", self.phase_rad.is_some())?;
                let value = keys.require_finite("value", self.value)?;
                if self.kind == DisturbanceKind::Step {
                    keys.forbid("end_s", self.end_s.is_some())?;
                    Profile::Step { value, start }
                } else {
                    Profile::Pulse {
                        value,
                        start,
                        end: end(keys.require_finite("end_s", self.end_s)?)?,
                    }
                }
            }
            DisturbanceKind::Sine => {
                keys.forbid("value", self.value.is_some())?;
                let frequency_hz = keys.require_finite("frequency_hz", self.frequency_hz)?;
                check::non_negative(&key("frequency_hz"), frequency_hz)?;
                Profile::Sine {
                    amplitude: keys.require_finite("amplitude", self.amplitude)?,
                    frequency_hz,
                    phase_rad: check::finite(&key("phase_rad"), self.phase_rad.unwrap_or(0.0))?,
                    start,
                    end: self.end_s.map(end).transpose()?,
                }
            }
        };
        Ok(Disturbance {
            channel: self.channel,
            profile,
        })
    }
}
