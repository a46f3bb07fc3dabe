//! Reading the tagged tables of a scenario file (`[[path.piece]]`, `[[disturbance]]`,
//! `[controller]`, `[controller.filter]`; `[path]` itself in `scenario::path::raw`).
//!
//! Each of these tables is a Rust enum whose variants hold only the keys of their `kind`. serde's
//! own internally tagged enums buffer the table before they read `kind`, which loses the key
//! path of every error inside it, has no default variant when `kind` is missing, and cannot be
//! combined with `flatten` and `deny_unknown_fields`. So each table is read first as the union
//! of its kinds' keys (derived, `deny_unknown_fields`: an unknown key, a bad type or a bad word is
//! reported at its exact key), then converted to its variant, which refuses a key of another kind
//! and a key the kind requires that is missing, naming the key:
//!
//! ```text
//! path: `radius_m` is not a key of a path of kind "pieces" (it takes `kind`, `start_m`, …)
//! path.piece[0]: `center_m` is required for a piece of kind "arc"
//! ```
//!
//! A missing `kind` is the default kind where there is one (`controller.kind = "mpc-hinf"`,
//! `controller.filter.kind = "third-order"`), and required otherwise.

use super::disturbance::{DisturbanceConfig, DisturbanceKind, ProfileConfig};
use super::tables::{
    ControlLaw, ControllerConfig, ControllerKind, FilterConfig, FilterKindName, HinfConfig,
};
use crate::control::backstepping::BacksteppingGains;
use crate::control::EsspcTuning;
use crate::kind_keys::{KindError, KindKeys};
use crate::model::Channel;
use crate::path::{PieceConfig, PieceKind, PieceShape};
use crate::scenario::wind::WindGustConfig;
use crate::wind::WindAxis;
use serde::Deserialize;

/// `[[path.piece]]` as the union of its kinds' keys.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PieceRaw {
    kind: PieceKind,
    duration_s: f64,
    yaw_rad: Option<f64>,
    to_m: Option<[f64; 3]>,
    center_m: Option<[f64; 2]>,
    sweep_rad: Option<f64>,
}

/// A `[[path.piece]]` table is read as its union of keys, then checked against its kind.
impl<'de> Deserialize<'de> for PieceConfig {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        PieceRaw::deserialize(d)?
            .try_into()
            .map_err(serde::de::Error::custom)
    }
}

impl TryFrom<PieceRaw> for PieceConfig {
    type Error = KindError;

    fn try_from(r: PieceRaw) -> Result<Self, KindError> {
        let present = [
            ("to_m", r.to_m.is_some()),
            ("center_m", r.center_m.is_some()),
            ("sweep_rad", r.sweep_rad.is_some()),
        ];
        let kind = |name, keys| KindKeys::new("a piece", name, keys);
        const TO: &[&str] = &["kind", "duration_s", "yaw_rad", "to_m"];
        let shape = match r.kind {
            PieceKind::Hold => {
                kind("hold", &["kind", "duration_s", "yaw_rad"]).only(&present)?;
                PieceShape::Hold
            }
            PieceKind::Line | PieceKind::Step | PieceKind::Smooth => {
                let k = kind(r.kind.name(), TO);
                k.only(&present)?;
                let to_m = k.required("to_m", r.to_m)?;
                match r.kind {
                    PieceKind::Line => PieceShape::Line { to_m },
                    PieceKind::Step => PieceShape::Step { to_m },
                    _ => PieceShape::Smooth { to_m },
                }
            }
            PieceKind::Arc => {
                let k = kind(
                    "arc",
                    &["kind", "duration_s", "yaw_rad", "center_m", "sweep_rad"],
                );
                k.only(&present)?;
                PieceShape::Arc {
                    center_m: k.required("center_m", r.center_m)?,
                    sweep_rad: k.required("sweep_rad", r.sweep_rad)?,
                }
            }
        };
        Ok(PieceConfig {
            shape,
            duration_s: r.duration_s,
            yaw_rad: r.yaw_rad,
        })
    }
}

/// `[[disturbance]]` as the union of its kinds' keys.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DisturbanceRaw<C = Channel> {
    channel: C,
    kind: DisturbanceKind,
    start_s: Option<f64>,
    value: Option<f64>,
    end_s: Option<f64>,
    amplitude: Option<f64>,
    frequency_hz: Option<f64>,
    phase_rad: Option<f64>,
}

impl TryFrom<DisturbanceRaw> for DisturbanceConfig {
    type Error = KindError;

    fn try_from(r: DisturbanceRaw) -> Result<Self, KindError> {
        Ok(DisturbanceConfig {
            profile: r.profile()?,
            channel: r.channel,
            start_s: r.start_s.unwrap_or(0.0),
        })
    }
}

/// A `[[wind.gust]]` table: a disturbance profile on a wind channel (S28).
impl TryFrom<DisturbanceRaw<WindAxis>> for WindGustConfig {
    type Error = KindError;

    fn try_from(r: DisturbanceRaw<WindAxis>) -> Result<Self, KindError> {
        Ok(WindGustConfig {
            profile: r.profile()?,
            channel: r.channel,
            start_s: r.start_s.unwrap_or(0.0),
        })
    }
}

impl<C> DisturbanceRaw<C> {
    /// The profile of the table's kind, refusing a key of another kind.
    fn profile(&self) -> Result<ProfileConfig, KindError> {
        let r = self;
        let present = [
            ("value", r.value.is_some()),
            ("end_s", r.end_s.is_some()),
            ("amplitude", r.amplitude.is_some()),
            ("frequency_hz", r.frequency_hz.is_some()),
            ("phase_rad", r.phase_rad.is_some()),
        ];
        let kind = |keys| KindKeys::new("a disturbance", r.kind.name(), keys);
        let profile = match r.kind {
            DisturbanceKind::Step => {
                let k = kind(&["channel", "kind", "start_s", "value"]);
                k.only(&present)?;
                ProfileConfig::Step {
                    value: k.required("value", r.value)?,
                }
            }
            DisturbanceKind::Pulse => {
                let k = kind(&["channel", "kind", "start_s", "value", "end_s"]);
                k.only(&present)?;
                ProfileConfig::Pulse {
                    value: k.required("value", r.value)?,
                    end_s: k.required("end_s", r.end_s)?,
                }
            }
            DisturbanceKind::Sine => {
                let k = kind(&[
                    "channel",
                    "kind",
                    "start_s",
                    "amplitude",
                    "frequency_hz",
                    "phase_rad",
                    "end_s",
                ]);
                k.only(&present)?;
                ProfileConfig::Sine {
                    amplitude: k.required("amplitude", r.amplitude)?,
                    frequency_hz: k.required("frequency_hz", r.frequency_hz)?,
                    phase_rad: r.phase_rad.unwrap_or(0.0),
                    end_s: r.end_s,
                }
            }
        };
        Ok(profile)
    }
}

/// `[controller.filter]` as the union of its kinds' keys.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FilterRaw {
    kind: Option<FilterKindName>,
    omega_rad_s: Option<f64>,
}

impl TryFrom<FilterRaw> for FilterConfig {
    type Error = KindError;

    fn try_from(r: FilterRaw) -> Result<Self, KindError> {
        let present = [("omega_rad_s", r.omega_rad_s.is_some())];
        Ok(match r.kind.unwrap_or_default() {
            FilterKindName::ThirdOrder => FilterConfig::ThirdOrder {
                omega_rad_s: r.omega_rad_s.unwrap_or(30.0),
            },
            FilterKindName::None => {
                KindKeys::new("a filter", "none", &["kind"]).only(&present)?;
                FilterConfig::None
            }
        })
    }
}

/// `[controller]` as the union of its kinds' keys.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerRaw {
    #[serde(default, deserialize_with = "controller_word")]
    kind: Option<String>,
    integral_action: Option<bool>,
    tilt_max_rad: Option<f64>,
    thrust_min_n: Option<f64>,
    thrust_max_n: Option<f64>,
    anti_windup: Option<bool>,
    filter: Option<FilterConfig>,
    esspc: Option<EsspcTuning>,
    hinf: Option<HinfConfig>,
    backstepping: Option<BacksteppingGains>,
    se3: Option<crate::control::se3::Se3Settings>,
    px4: Option<crate::control::px4::Px4Settings>,
    period_s: Option<f64>,
    custom: Option<serde_json::Map<String, serde_json::Value>>,
}

/// `controller.kind`: a word of the controller registry.
fn controller_word<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<String>, D::Error> {
    super::kinds::deserialize_kind(d, super::registry::controllers()).map(Some)
}

impl TryFrom<ControllerRaw> for ControllerConfig {
    type Error = KindError;

    fn try_from(mut r: ControllerRaw) -> Result<Self, KindError> {
        let present = [
            ("esspc", r.esspc.is_some()),
            ("hinf", r.hinf.is_some()),
            ("backstepping", r.backstepping.is_some()),
            ("se3", r.se3.is_some()),
            ("px4", r.px4.is_some()),
            ("period_s", r.period_s.is_some()),
            ("custom", r.custom.is_some()),
        ];
        let word = r
            .kind
            .take()
            .unwrap_or_else(|| ControllerKind::default().name().into());
        let law = match ControllerKind::from_name(&word) {
            // A registered kind: the common keys and its own `custom` table.
            None => {
                const KEYS: &[&str] = &[
                    "kind",
                    "integral_action",
                    "tilt_max_rad",
                    "thrust_min_n",
                    "thrust_max_n",
                    "anti_windup",
                    "filter",
                    "custom",
                ];
                KindKeys::new("a controller", "registered", KEYS).only(&present)?;
                ControlLaw::Registered(super::KindTable {
                    kind: word,
                    custom: r.custom.take().unwrap_or_default(),
                })
            }
            Some(kind) => Self::builtin_law(kind, &present, &r)?,
        };
        let d = ControllerConfig::default();
        Ok(ControllerConfig {
            integral_action: r.integral_action.unwrap_or(d.integral_action),
            tilt_max_rad: r.tilt_max_rad.unwrap_or(d.tilt_max_rad),
            thrust_min_n: r.thrust_min_n.unwrap_or(d.thrust_min_n),
            thrust_max_n: r.thrust_max_n,
            anti_windup: r.anti_windup.unwrap_or(d.anti_windup),
            period_s: r.period_s,
            filter: r.filter.unwrap_or_default(),
            law,
        })
    }
}

impl ControllerConfig {
    /// The law of a built-in `kind` from the union of keys, refusing a key of another kind.
    fn builtin_law(
        kind: ControllerKind,
        present: &[(&'static str, bool)],
        r: &ControllerRaw,
    ) -> Result<ControlLaw, KindError> {
        let law = match kind {
            ControllerKind::MpcHinf => {
                const KEYS: &[&str] = &[
                    "kind",
                    "integral_action",
                    "tilt_max_rad",
                    "thrust_min_n",
                    "thrust_max_n",
                    "anti_windup",
                    "filter",
                    "esspc",
                    "hinf",
                ];
                KindKeys::new("a controller", kind.name(), KEYS).only(present)?;
                ControlLaw::MpcHinf {
                    esspc: r.esspc.clone().unwrap_or_default(),
                    hinf: r.hinf.unwrap_or_default(),
                }
            }
            ControllerKind::Backstepping => {
                const KEYS: &[&str] = &[
                    "kind",
                    "integral_action",
                    "tilt_max_rad",
                    "thrust_min_n",
                    "thrust_max_n",
                    "anti_windup",
                    "filter",
                    "backstepping",
                ];
                KindKeys::new("a controller", kind.name(), KEYS).only(present)?;
                ControlLaw::Backstepping {
                    backstepping: r.backstepping.clone().unwrap_or_default(),
                }
            }
            // The baselines: the keys every kind takes, `period_s` and their own table.
            ControllerKind::Se3 => {
                const KEYS: &[&str] = &[
                    "kind",
                    "integral_action",
                    "tilt_max_rad",
                    "thrust_min_n",
                    "thrust_max_n",
                    "anti_windup",
                    "filter",
                    "period_s",
                    "se3",
                ];
                KindKeys::new("a controller", kind.name(), KEYS).only(present)?;
                ControlLaw::Se3 {
                    se3: r.se3.unwrap_or_default(),
                }
            }
            ControllerKind::Px4 => {
                const KEYS: &[&str] = &[
                    "kind",
                    "integral_action",
                    "tilt_max_rad",
                    "thrust_min_n",
                    "thrust_max_n",
                    "anti_windup",
                    "filter",
                    "period_s",
                    "px4",
                ];
                KindKeys::new("a controller", kind.name(), KEYS).only(present)?;
                ControlLaw::Px4 {
                    px4: r.px4.unwrap_or_default(),
                }
            }
        };
        Ok(law)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    fn scenario(extra: &str) -> Result<Scenario, toml::de::Error> {
        toml::from_str(&format!(
            "name = \"x\"\nduration_s = 1.0\n[path]\nkind = \"circle\"\n{extra}"
        ))
    }

    #[test]
    fn a_missing_kind_is_the_default_kind_where_there_is_one() {
        let s =
            scenario("[controller]\ntilt_max_rad = 0.4\n[controller.filter]\nomega_rad_s = 20.0\n")
                .unwrap();
        assert_eq!(s.controller.kind(), Some(ControllerKind::MpcHinf));
        assert_eq!(s.controller.tilt_max_rad, 0.4);
        assert_eq!(
            s.controller.filter,
            FilterConfig::ThirdOrder { omega_rad_s: 20.0 }
        );
        // No [controller] at all: the defaults.
        assert_eq!(
            scenario("").unwrap().controller,
            ControllerConfig::default()
        );
        // The tuning of the kind given is read.
        let s = scenario("[controller]\nkind = \"backstepping\"\n[controller.backstepping]\nz = [1.0, 2.0, 3.0]\n")
            .unwrap();
        assert_eq!(s.controller.backstepping().unwrap().z, [1.0, 2.0, 3.0]);
        assert!(s.controller.esspc().is_none());
    }

    #[test]
    fn a_missing_kind_is_required_where_there_is_no_default() {
        let e =
            toml::from_str::<Scenario>("name = \"x\"\nduration_s = 1.0\n[path]\nradius_m = 1.0\n")
                .unwrap_err();
        assert!(e.message().contains("missing field `kind`"), "{e}");
    }

    #[test]
    fn plant_kind_and_the_old_actuator_key_are_both_accepted() {
        let s = scenario("[plant]\nkind = \"ideal\"\nactuator = \"ideal\"\n").unwrap();
        assert_eq!(s.plant.kind(), crate::scenario::PlantKind::Ideal);
        let e = scenario("[plant]\nkind = \"rotor\"\n").unwrap_err();
        assert!(e.message().contains("unknown variant `rotor`"), "{e}");
    }

    #[test]
    fn a_key_of_another_kind_is_refused_naming_it() {
        for (extra, key) in [
            ("radius_m = 1.0\nstart_m = [0.0, 0.0, 1.0]\n", "start_m"),
            ("[controller]\n[controller.backstepping]\n", "backstepping"),
            ("[controller]\nkind = \"backstepping\"\n[controller.hinf]\n", "hinf"),
            ("[controller.filter]\nkind = \"none\"\nomega_rad_s = 3.0\n", "omega_rad_s"),
            (
                "[[disturbance]]\nchannel = \"force_x\"\nkind = \"step\"\nvalue = 1.0\nfrequency_hz = 2.0\n",
                "frequency_hz",
            ),
        ] {
            let e = scenario(extra).unwrap_err();
            assert!(
                e.message().starts_with(&format!("`{key}` is not a key of")),
                "{extra}: {e}"
            );
        }
    }

    #[test]
    fn tables_written_back_read_back_the_same() {
        let s = scenario(
            "[[path.piece]]\n[controller.filter]\nkind = \"none\"\n[[disturbance]]\nchannel = \"torque_z\"\nkind = \"sine\"\namplitude = 1.0\nfrequency_hz = 0.5\n",
        );
        // A circle with pieces is refused; the rest is checked on a valid file below.
        assert!(s.is_err());
        let s = scenario(
            "[controller]\nkind = \"backstepping\"\n[controller.filter]\nkind = \"none\"\n[[disturbance]]\nchannel = \"torque_z\"\nkind = \"sine\"\namplitude = 1.0\nfrequency_hz = 0.5\n",
        )
        .unwrap();
        let text = toml::to_string(&s).unwrap();
        assert_eq!(toml::from_str::<Scenario>(&text).unwrap(), s, "{text}");
    }
}
