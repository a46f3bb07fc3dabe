//! `[path]` read as the union of its kinds' keys, then converted to its kind's variant (the
//! pattern of `scenario::raw`): a key of another kind, a missing required key, a `center_m` of
//! the wrong length, and an ellipse or lemniscate sized by an incomplete or mixed set of keys
//! are refused, naming the key.

use super::{
    CircleConfig, EllipseSize, LemniscateSize, PathConfig, PathKind, PiecesConfig, PlanarConfig,
};
use crate::kind_keys::{KindError, KindKeys};
use crate::path::{PieceConfig, Plane, YawMode};
use serde::Deserialize;

/// `[path]` as the union of its kinds' keys.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PathRaw {
    kind: PathKind,
    /// Two values on a circle, three on an ellipse or lemniscate.
    center_m: Option<Vec<f64>>,
    radius_m: Option<f64>,
    z_mean_m: Option<f64>,
    z_amplitude_m: Option<f64>,
    period_s: Option<f64>,
    yaw_rad: Option<f64>,
    start_m: Option<[f64; 3]>,
    start_yaw_rad: Option<f64>,
    piece: Option<Vec<PieceConfig>>,
    plane: Option<Plane>,
    a_m: Option<f64>,
    b_m: Option<f64>,
    v_max_m_s: Option<f64>,
    a_max_m_s2: Option<f64>,
    ellipticity: Option<f64>,
    yaw: Option<YawMode>,
    ramp_s: Option<f64>,
}

/// A `[path]` table that does not fit its kind.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PathRawError {
    /// A key of another kind, or a required key missing.
    #[error(transparent)]
    Kind(#[from] KindError),
    /// `center_m` with the wrong number of values.
    #[error("`center_m` takes {want} values on a path of kind \"{kind}\", got {got}")]
    Length {
        /// The path's kind.
        kind: &'static str,
        /// The number of values it takes.
        want: usize,
        /// The number given.
        got: usize,
    },
    /// Keys of both size sets.
    #[error(
        "`{key}` cannot be given with `{with}`: a path of kind \"{kind}\" is sized either by {} \
         or by {}",
        keys(.sets[0]),
        keys(.sets[1])
    )]
    Mixed {
        /// The key of the second set.
        key: &'static str,
        /// The key of the first set it is given with.
        with: &'static str,
        /// The path's kind.
        kind: &'static str,
        /// The two sets.
        sets: [&'static [&'static str]; 2],
    },
    /// A size set begun and not completed.
    #[error("`{key}` is required for a path of kind \"{kind}\" given `{given}` (its keys: {})", keys(.set))]
    Incomplete {
        /// The missing key.
        key: &'static str,
        /// A key of the set that is given.
        given: &'static str,
        /// The path's kind.
        kind: &'static str,
        /// The set.
        set: &'static [&'static str],
    },
    /// Neither size set.
    #[error("a path of kind \"{kind}\" needs either {} or {}", keys(.sets[0]), keys(.sets[1]))]
    Unsized {
        /// The path's kind.
        kind: &'static str,
        /// The two sets.
        sets: [&'static [&'static str]; 2],
    },
}

/// `` `a`, `b`, `c` ``.
fn keys(set: &[&str]) -> String {
    set.iter()
        .map(|k| format!("`{k}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

const ELLIPSE_SETS: [&[&str]; 2] = [
    &["a_m", "b_m", "period_s"],
    &["v_max_m_s", "a_max_m_s2", "ellipticity"],
];
const LEMNISCATE_SETS: [&[&str]; 2] = [&["a_m", "period_s"], &["v_max_m_s", "a_max_m_s2"]];

impl PathRaw {
    /// Whether the key `key` is given.
    fn given(&self, key: &str) -> bool {
        match key {
            "a_m" => self.a_m.is_some(),
            "b_m" => self.b_m.is_some(),
            "period_s" => self.period_s.is_some(),
            "v_max_m_s" => self.v_max_m_s.is_some(),
            "a_max_m_s2" => self.a_max_m_s2.is_some(),
            "ellipticity" => self.ellipticity.is_some(),
            _ => false,
        }
    }

    /// Which of the two size `sets` of `kind` the table gives, every key of it and none of the
    /// other's.
    fn size_set(
        &self,
        kind: &'static str,
        sets: [&'static [&'static str]; 2],
    ) -> Result<usize, PathRawError> {
        let first = |set: &[&'static str]| set.iter().copied().find(|k| self.given(k));
        let (i, given) = match (first(sets[0]), first(sets[1])) {
            (Some(with), Some(key)) => {
                return Err(PathRawError::Mixed {
                    key,
                    with,
                    kind,
                    sets,
                })
            }
            (None, None) => return Err(PathRawError::Unsized { kind, sets }),
            (Some(g), None) => (0, g),
            (None, Some(g)) => (1, g),
        };
        match sets[i].iter().copied().find(|k| !self.given(k)) {
            Some(key) => Err(PathRawError::Incomplete {
                key,
                given,
                kind,
                set: sets[i],
            }),
            None => Ok(i),
        }
    }

    /// `center_m` with the `N` values `kind` takes.
    fn center<const N: usize>(&self, kind: &'static str) -> Result<Option<[f64; N]>, PathRawError> {
        self.center_m
            .as_deref()
            .map(|c| {
                <[f64; N]>::try_from(c).map_err(|_| PathRawError::Length {
                    kind,
                    want: N,
                    got: c.len(),
                })
            })
            .transpose()
    }

    /// The keys a planar path of `kind` shares, around its `size`.
    fn planar<S>(&self, k: &KindKeys, size: S) -> Result<PlanarConfig<S>, PathRawError> {
        let center = self.center::<3>(k.kind)?;
        Ok(PlanarConfig {
            center_m: k.required("center_m", center)?,
            plane: self.plane.unwrap_or_default(),
            size,
            yaw: self.yaw.unwrap_or_default(),
            yaw_rad: self.yaw_rad.unwrap_or(0.0),
            ramp_s: self.ramp_s.unwrap_or(0.0),
        })
    }
}

impl TryFrom<PathRaw> for PathConfig {
    type Error = PathRawError;

    fn try_from(r: PathRaw) -> Result<Self, PathRawError> {
        let present = [
            ("center_m", r.center_m.is_some()),
            ("radius_m", r.radius_m.is_some()),
            ("z_mean_m", r.z_mean_m.is_some()),
            ("z_amplitude_m", r.z_amplitude_m.is_some()),
            ("period_s", r.period_s.is_some()),
            ("yaw_rad", r.yaw_rad.is_some()),
            ("start_m", r.start_m.is_some()),
            ("start_yaw_rad", r.start_yaw_rad.is_some()),
            ("piece", r.piece.is_some()),
            ("plane", r.plane.is_some()),
            ("a_m", r.a_m.is_some()),
            ("b_m", r.b_m.is_some()),
            ("v_max_m_s", r.v_max_m_s.is_some()),
            ("a_max_m_s2", r.a_max_m_s2.is_some()),
            ("ellipticity", r.ellipticity.is_some()),
            ("yaw", r.yaw.is_some()),
            ("ramp_s", r.ramp_s.is_some()),
        ];
        const PLANAR: &[&str] = &[
            "kind",
            "center_m",
            "plane",
            "a_m",
            "b_m",
            "period_s",
            "v_max_m_s",
            "a_max_m_s2",
            "ellipticity",
            "yaw",
            "yaw_rad",
            "ramp_s",
        ];
        let ramp_s = r.ramp_s.unwrap_or(0.0);
        Ok(match r.kind {
            PathKind::Circle => {
                KindKeys::new(
                    "a path",
                    "circle",
                    &[
                        "kind",
                        "center_m",
                        "radius_m",
                        "z_mean_m",
                        "z_amplitude_m",
                        "period_s",
                        "yaw",
                        "yaw_rad",
                        "ramp_s",
                    ],
                )
                .only(&present)?;
                let d = CircleConfig::default();
                PathConfig::Circle(CircleConfig {
                    center_m: r.center::<2>("circle")?.unwrap_or(d.center_m),
                    radius_m: r.radius_m.unwrap_or(d.radius_m),
                    z_mean_m: r.z_mean_m.unwrap_or(d.z_mean_m),
                    z_amplitude_m: r.z_amplitude_m.unwrap_or(d.z_amplitude_m),
                    period_s: r.period_s.unwrap_or(d.period_s),
                    yaw_rad: r.yaw_rad.unwrap_or(d.yaw_rad),
                    yaw: r.yaw.unwrap_or_default(),
                    ramp_s,
                })
            }
            PathKind::Pieces => {
                let kind = KindKeys::new(
                    "a path",
                    "pieces",
                    &["kind", "start_m", "start_yaw_rad", "ramp_s", "piece"],
                );
                kind.only(&present)?;
                PathConfig::Pieces(PiecesConfig {
                    start_m: kind.required("start_m", r.start_m)?,
                    start_yaw_rad: r.start_yaw_rad.unwrap_or(0.0),
                    ramp_s,
                    piece: r.piece.unwrap_or_default(),
                })
            }
            PathKind::Ellipse => {
                let kind = KindKeys::new("a path", "ellipse", PLANAR);
                kind.only(&present)?;
                let size = match r.size_set("ellipse", ELLIPSE_SETS)? {
                    0 => EllipseSize::Axes {
                        a_m: r.a_m.unwrap_or_default(),
                        b_m: r.b_m.unwrap_or_default(),
                        period_s: r.period_s.unwrap_or_default(),
                    },
                    _ => EllipseSize::Limits {
                        v_max_m_s: r.v_max_m_s.unwrap_or_default(),
                        a_max_m_s2: r.a_max_m_s2.unwrap_or_default(),
                        ellipticity: r.ellipticity.unwrap_or_default(),
                    },
                };
                PathConfig::Ellipse(r.planar(&kind, size)?)
            }
            PathKind::Lemniscate => {
                const KEYS: &[&str] = &[
                    "kind",
                    "center_m",
                    "plane",
                    "a_m",
                    "period_s",
                    "v_max_m_s",
                    "a_max_m_s2",
                    "yaw",
                    "yaw_rad",
                    "ramp_s",
                ];
                let kind = KindKeys::new("a path", "lemniscate", KEYS);
                kind.only(&present)?;
                let size = match r.size_set("lemniscate", LEMNISCATE_SETS)? {
                    0 => LemniscateSize::Axes {
                        a_m: r.a_m.unwrap_or_default(),
                        period_s: r.period_s.unwrap_or_default(),
                    },
                    _ => LemniscateSize::Limits {
                        v_max_m_s: r.v_max_m_s.unwrap_or_default(),
                        a_max_m_s2: r.a_max_m_s2.unwrap_or_default(),
                    },
                };
                PathConfig::Lemniscate(r.planar(&kind, size)?)
            }
        })
    }
}
