//! `[wind]`, `[wind.turbulence]` and `[[wind.gust]]` (S28–S29, docs/vehicle.md §5): the wind the
//! rotor plant flies in. The ideal plant does not feel the wind (S7); on it the tables are
//! validated and otherwise ignored.

use super::disturbance::{DisturbanceConfig, ProfileConfig};
use crate::error::{check, ConfigError};
use crate::model::Channel;
use crate::wind::dryden::{DEFAULT_ALTITUDE, DEFAULT_MIN_AIRSPEED, W20_LIGHT};
use crate::wind::{DrydenParams, WindAxis, WindGust, WindSpec};
use nalgebra::Vector3;

/// `wind.turbulence.model`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum TurbulenceModel {
    /// No turbulence.
    #[default]
    None,
    /// Dryden, MIL-F-8785C low altitude (S29).
    Dryden,
}

/// `[wind.turbulence]`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct TurbulenceConfig {
    /// `none` (default) or `dryden`.
    pub model: TurbulenceModel,
    /// Altitude h \[m\], 3–300 (default 10).
    pub altitude_m: f64,
    /// Wind speed at 6 m, W20 [m/s] ≥ 0 (default 7.7, light; moderate 15.4, severe 23.1).
    pub w20_m_s: f64,
    /// Seed of the random streams (default 0).
    pub seed: u64,
    /// Floor V_min of the frozen-turbulence speed [m/s] > 0 (default 1).
    pub min_airspeed_m_s: f64,
}

impl Default for TurbulenceConfig {
    fn default() -> Self {
        Self {
            model: TurbulenceModel::None,
            altitude_m: DEFAULT_ALTITUDE,
            w20_m_s: W20_LIGHT,
            seed: 0,
            min_airspeed_m_s: DEFAULT_MIN_AIRSPEED,
        }
    }
}

/// One `[[wind.gust]]` table: the keys of a `[[disturbance]]` (S10) on a wind channel `x`,
/// `y` or `z` (inertial), values in m/s.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(try_from = "crate::scenario::raw::DisturbanceRaw<WindAxis>")
)]
pub struct WindGustConfig {
    /// `x`, `y` or `z` (inertial).
    pub channel: WindAxis,
    /// Onset \[s\] (default 0).
    pub start_s: f64,
    /// Its time profile (`kind` and its keys), values in m/s.
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub profile: ProfileConfig,
}

impl WindGustConfig {
    /// Validates the table (it is `wind.gust[index]`) against the plant step `h` \[s\], by the
    /// rules of a disturbance (S10).
    ///
    /// # Errors
    /// The first value that breaks a rule, with its key (`wind.gust[1].end_s`).
    pub fn build(&self, index: usize, h: f64) -> Result<WindGust, ConfigError> {
        let as_disturbance = DisturbanceConfig {
            channel: Channel::ForceX,
            start_s: self.start_s,
            profile: self.profile,
        };
        let d = as_disturbance.build(0, h).map_err(|mut e| {
            e.key = e
                .key
                .replacen("disturbance[0]", &format!("wind.gust[{index}]"), 1);
            e
        })?;
        Ok(WindGust {
            axis: self.channel,
            profile: d.profile,
        })
    }
}

/// `[wind]`.
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct WindConfig {
    /// Mean wind w̄ [m/s], inertial (default 0).
    pub mean_m_s: [f64; 3],
    /// `[wind.turbulence]`.
    pub turbulence: TurbulenceConfig,
    /// `[[wind.gust]]`.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Vec::is_empty"))]
    pub gust: Vec<WindGustConfig>,
}

impl WindConfig {
    /// The validated wind description for the plant step `h` \[s\].
    ///
    /// # Errors
    /// A non-finite mean wind, a bad gust table, or turbulence parameters out of range
    /// (altitude outside 3–300 m, W20 < 0, V_min ≤ 0), with the key.
    pub fn spec(&self, h: f64) -> Result<WindSpec, ConfigError> {
        check::finite_all("wind.mean_m_s", &self.mean_m_s)?;
        let gusts = self
            .gust
            .iter()
            .enumerate()
            .map(|(i, g)| g.build(i, h))
            .collect::<Result<_, _>>()?;
        let t = &self.turbulence;
        let params = DrydenParams {
            altitude: t.altitude_m,
            w20: t.w20_m_s,
            min_airspeed: t.min_airspeed_m_s,
            seed: t.seed,
        };
        // Checked whichever the model, so that a file never holds a bad value unnoticed.
        params.validate()?;
        Ok(WindSpec {
            mean: Vector3::from(self.mean_m_s),
            gusts,
            turbulence: (t.model == TurbulenceModel::Dryden).then_some(params),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Profile;

    #[test]
    fn gusts_follow_the_disturbance_rules_under_their_own_key() {
        let mut w = WindConfig {
            mean_m_s: [2.0, 0.0, 0.0],
            gust: vec![WindGustConfig {
                channel: WindAxis::Y,
                start_s: 1.0,
                profile: ProfileConfig::Pulse {
                    value: 1.0,
                    end_s: 2.0,
                },
            }],
            ..WindConfig::default()
        };
        let s = w.spec(0.01).unwrap();
        assert_eq!(
            s.gusts[0].profile,
            Profile::Pulse {
                value: 1.0,
                start: 100,
                end: 200
            }
        );
        assert!(s.turbulence.is_none());
        w.gust[0].profile = ProfileConfig::Pulse {
            value: 1.0,
            end_s: 0.5,
        };
        assert_eq!(w.spec(0.01).unwrap_err().key, "wind.gust[0].end_s");
        w.gust[0].profile = ProfileConfig::Step { value: f64::NAN };
        assert_eq!(w.spec(0.01).unwrap_err().key, "wind.gust[0].value");
    }

    #[test]
    fn turbulence_out_of_range_is_refused() {
        let mut w = WindConfig::default();
        w.turbulence.model = TurbulenceModel::Dryden;
        assert!(w.spec(0.001).unwrap().turbulence.is_some());
        w.turbulence.altitude_m = 301.0;
        assert_eq!(w.spec(0.001).unwrap_err().key, "wind.turbulence.altitude_m");
        w.turbulence.altitude_m = 2.9;
        assert_eq!(w.spec(0.001).unwrap_err().key, "wind.turbulence.altitude_m");
        w.turbulence.altitude_m = 10.0;
        w.turbulence.w20_m_s = -1.0;
        assert_eq!(w.spec(0.001).unwrap_err().key, "wind.turbulence.w20_m_s");
        w.turbulence.w20_m_s = 7.7;
        w.mean_m_s[1] = f64::INFINITY;
        assert_eq!(w.spec(0.001).unwrap_err().key, "wind.mean_m_s[1]");
    }
}
