//! The `[path]` table (docs/scenario-file.md §2–3): one variant per `path.kind`, and its
//! validation into a [`Path`] of [`crate::path`]; `ramp_s`, on every kind, wraps the path in
//! the start ramp of S42 ([`Ramp`]).

#[cfg(feature = "serde")]
#[doc(hidden)]
pub mod raw;

use crate::error::{check, ConfigError, ParamError};
use crate::path::{
    Circle, Ellipse, Lemniscate, Path, PieceConfig, Pieces, Placement, Plane, Ramp, YawMode,
};
use nalgebra::Vector3;

/// `path.kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PathKind {
    /// The parametric circle.
    Circle,
    /// A sequence of pieces.
    Pieces,
    /// An ellipse in a plane (S41).
    Ellipse,
    /// The lemniscate of Gerono in a plane (S41).
    Lemniscate,
}
crate::error::word_enum!(PathKind {
    Circle = "circle",
    Pieces = "pieces",
    Ellipse = "ellipse",
    Lemniscate = "lemniscate",
});

/// The `[path]` table: one variant per `kind`, each with only its own keys (a key of another
/// kind is refused when the file is read).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(tag = "kind", rename_all = "lowercase", try_from = "raw::PathRaw")
)]
pub enum PathConfig {
    /// `kind = "circle"`.
    Circle(CircleConfig),
    /// `kind = "pieces"`.
    Pieces(PiecesConfig),
    /// `kind = "ellipse"`.
    Ellipse(EllipseConfig),
    /// `kind = "lemniscate"`.
    Lemniscate(LemniscateConfig),
}

/// `ramp_s` is written out only when it ramps (a resolved `scenario.toml` of a path without a
/// ramp is the same as before the key existed).
#[cfg(feature = "serde")]
fn no_ramp(ramp_s: &f64) -> bool {
    *ramp_s == 0.0
}

/// The keys of a `circle` path; every key has the paper's value as default.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct CircleConfig {
    /// Centre [cx, cy] \[m\] (default [0, 0]).
    pub center_m: [f64; 2],
    /// Radius r \[m\] (default 0.5).
    pub radius_m: f64,
    /// Mean height \[m\] (default 3).
    pub z_mean_m: f64,
    /// Height amplitude \[m\] (default 2): z = z_mean − z_amplitude cos ωt.
    pub z_amplitude_m: f64,
    /// Period \[s\] (default 40), ω = 2π/period.
    pub period_s: f64,
    /// Constant ψr \[rad\] (default 0); with `yaw = "velocity"`, the offset from the heading.
    pub yaw_rad: f64,
    /// `constant` (the paper's) or `velocity` (S41: the heading of the horizontal tangent).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "constant_yaw"))]
    pub yaw: YawMode,
    /// Start ramp \[s\] (S42; default 0, none).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "no_ramp"))]
    pub ramp_s: f64,
}

/// `yaw` is written out only when it is not the paper's constant.
#[cfg(feature = "serde")]
fn constant_yaw(yaw: &YawMode) -> bool {
    *yaw == YawMode::Constant
}

impl Default for CircleConfig {
    /// The circle of paper §6.
    fn default() -> Self {
        let c = Circle::paper();
        Self {
            center_m: c.center(),
            radius_m: c.radius(),
            z_mean_m: c.z_mean(),
            z_amplitude_m: c.z_amplitude(),
            period_s: c.period(),
            yaw_rad: c.yaw(),
            yaw: YawMode::Constant,
            ramp_s: 0.0,
        }
    }
}

/// The keys of a `pieces` path.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PiecesConfig {
    /// Start point \[m\] (required).
    pub start_m: [f64; 3],
    /// Initial ψr \[rad\] (default 0).
    pub start_yaw_rad: f64,
    /// Start ramp \[s\] (S42; default 0, none).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "no_ramp"))]
    pub ramp_s: f64,
    /// The `[[path.piece]]` tables, in order.
    pub piece: Vec<PieceConfig>,
}

/// How an ellipse is sized (S41): one of two sets of keys.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(untagged))]
pub enum EllipseSize {
    /// Semi-axes and period.
    Axes {
        /// Semi-axis along u \[m\], > 0.
        a_m: f64,
        /// Semi-axis along w \[m\], > 0.
        b_m: f64,
        /// Period \[s\], > 0.
        period_s: f64,
    },
    /// Sun et al.'s: φ̇ = a_max/v_max, a = v_max²/a_max, b = a/n.
    Limits {
        /// Top speed \[m/s\], > 0.
        v_max_m_s: f64,
        /// Top acceleration \[m/s²\], > 0.
        a_max_m_s2: f64,
        /// n = a/b ≥ 1.
        ellipticity: f64,
    },
}

/// How a lemniscate is sized (S41): one of two sets of keys.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(untagged))]
pub enum LemniscateSize {
    /// Half-width A and period.
    Axes {
        /// A \[m\], > 0.
        a_m: f64,
        /// Period \[s\], > 0.
        period_s: f64,
    },
    /// A = 17 v_max²/(16 a_max), φ̇ = 8√2 a_max/(17 v_max).
    Limits {
        /// Top speed \[m/s\], > 0.
        v_max_m_s: f64,
        /// Top acceleration \[m/s²\], > 0.
        a_max_m_s2: f64,
    },
}

/// The keys of a planar path of kind `S` (`ellipse`, `lemniscate`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PlanarConfig<S> {
    /// Centre \[m\] (required).
    pub center_m: [f64; 3],
    /// `"xy"` (default) or `"xz"`.
    pub plane: Plane,
    /// The size keys.
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub size: S,
    /// `"constant"` (default) or `"velocity"` (along the tangent; `"xy"` only).
    pub yaw: YawMode,
    /// ψr, or its offset from the tangent's heading \[rad\] (default 0).
    pub yaw_rad: f64,
    /// Start ramp \[s\] (S42; default 0, none).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "no_ramp"))]
    pub ramp_s: f64,
}

/// The keys of an `ellipse` path.
pub type EllipseConfig = PlanarConfig<EllipseSize>;
/// The keys of a `lemniscate` path.
pub type LemniscateConfig = PlanarConfig<LemniscateSize>;

impl<S> PlanarConfig<S> {
    /// Of `size`, centred at `center_m` \[m\] in the horizontal plane, ψr = 0, no ramp.
    pub fn new(center_m: [f64; 3], size: S) -> Self {
        Self {
            center_m,
            plane: Plane::Xy,
            size,
            yaw: YawMode::Constant,
            yaw_rad: 0.0,
            ramp_s: 0.0,
        }
    }

    fn placement(&self) -> Placement {
        Placement {
            center_m: self.center_m,
            plane: self.plane,
            yaw: self.yaw,
            yaw_rad: self.yaw_rad,
        }
    }
}

/// A library constructor's parameter name (the file's key) → `path.<key>`.
fn at_path(e: ParamError) -> ConfigError {
    e.at(|n| format!("path.{n}"))
}

impl PathConfig {
    /// Which kind of path.
    pub fn kind(&self) -> PathKind {
        match self {
            PathConfig::Circle(_) => PathKind::Circle,
            PathConfig::Pieces(_) => PathKind::Pieces,
            PathConfig::Ellipse(_) => PathKind::Ellipse,
            PathConfig::Lemniscate(_) => PathKind::Lemniscate,
        }
    }

    /// `ramp_s` \[s\] of whichever kind.
    pub fn ramp_s(&self) -> f64 {
        match self {
            PathConfig::Circle(c) => c.ramp_s,
            PathConfig::Pieces(p) => p.ramp_s,
            PathConfig::Ellipse(e) => e.ramp_s,
            PathConfig::Lemniscate(l) => l.ramp_s,
        }
    }

    /// Validates the table and builds the path; times are checked against the plant step `h`.
    /// With `ramp_s` = 0 the path is the kind's own, unwrapped (bit for bit the path without
    /// the key); with `ramp_s` > 0 it is started by the ramp of S42.
    ///
    /// # Errors
    /// The first value that breaks a rule, with its dotted key (`path.radius_m`,
    /// `path.piece[2].duration_s`, `path.ramp_s`).
    pub fn build(&self, h: f64) -> Result<Box<dyn Path>, ConfigError> {
        let ramp = check::non_negative("path.ramp_s", self.ramp_s())?;
        let path = self.build_unramped(h)?;
        if ramp == 0.0 {
            return Ok(path);
        }
        Ok(Box::new(Ramp::new(path, ramp).map_err(at_path)?))
    }

    fn build_unramped(&self, h: f64) -> Result<Box<dyn Path>, ConfigError> {
        Ok(match self {
            PathConfig::Circle(c) => {
                let circle = Circle::new(
                    c.center_m,
                    c.radius_m,
                    c.z_mean_m,
                    c.z_amplitude_m,
                    c.period_s,
                    c.yaw_rad,
                )
                .map_err(|e| {
                    e.at(|n| {
                        // `center[1]` → `path.center_m[1]`: the file's keys carry their unit.
                        let (base, index) = n.split_at(n.find('[').unwrap_or(n.len()));
                        let key = match base {
                            "center" | "radius" | "z_mean" | "z_amplitude" => format!("{base}_m"),
                            "period" => "period_s".into(),
                            _ => "yaw_rad".into(),
                        };
                        format!("path.{key}{index}")
                    })
                })?;
                match c.yaw {
                    YawMode::Constant => Box::new(circle),
                    YawMode::Velocity => Box::new(circle.with_yaw_along_velocity()),
                }
            }
            PathConfig::Pieces(p) => Box::new(
                Pieces::new(Vector3::from(p.start_m), p.start_yaw_rad, &p.piece, h)
                    .map_err(at_path)?,
            ),
            PathConfig::Ellipse(e) => {
                let placement = e.placement();
                Box::new(
                    match e.size {
                        EllipseSize::Axes { a_m, b_m, period_s } => {
                            Ellipse::new(&placement, a_m, b_m, period_s)
                        }
                        EllipseSize::Limits {
                            v_max_m_s,
                            a_max_m_s2,
                            ellipticity,
                        } => Ellipse::from_limits(&placement, v_max_m_s, a_max_m_s2, ellipticity),
                    }
                    .map_err(at_path)?,
                )
            }
            PathConfig::Lemniscate(l) => {
                let placement = l.placement();
                Box::new(
                    match l.size {
                        LemniscateSize::Axes { a_m, period_s } => {
                            Lemniscate::new(&placement, a_m, period_s)
                        }
                        LemniscateSize::Limits {
                            v_max_m_s,
                            a_max_m_s2,
                        } => Lemniscate::from_limits(&placement, v_max_m_s, a_max_m_s2),
                    }
                    .map_err(at_path)?,
                )
            }
        })
    }
}
