//! Reference paths (docs/scenario-file.md §2–3): a path gives ξr(t), ξ̇r(t), ξ̈r(t) and ψr(t), with analytic
//! derivatives.
//!
//! - [`circle::Circle`]: the paper's parametric circle (paper §6, first simulation);
//! - [`pieces::Pieces`]: a sequence of `hold`, `line`, `arc`, `step` and `smooth` pieces (our
//!   published `stretches`).
//!
//! [`PathConfig`] is the `[path]` table of a scenario file; [`PathConfig::build`] validates it.

pub mod circle;
pub mod pieces;

pub use circle::Circle;
pub use pieces::{PieceConfig, PieceKind, Pieces};

use crate::error::check::KindKeys;
use crate::error::ConfigError;
use nalgebra::Vector3;

/// The reference at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathSample {
    /// ξr [m], inertial frame.
    pub position: Vector3<f64>,
    /// ξ̇r [m/s].
    pub velocity: Vector3<f64>,
    /// ξ̈r [m/s²].
    pub acceleration: Vector3<f64>,
    /// ψr [rad] (not wrapped; the logs wrap it).
    pub yaw: f64,
}

/// A reference path. `sample` is pure.
pub trait Path: Send + Sync + std::fmt::Debug {
    /// The reference at time `t` [s].
    fn sample(&self, t: f64) -> PathSample;
}

/// `path.kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum PathKind {
    /// The parametric circle.
    Circle,
    /// A sequence of pieces.
    Pieces,
}

/// The `[path]` table. Keys of the kind not chosen must be absent.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct PathConfig {
    /// `circle` or `pieces`.
    pub kind: PathKind,
    /// circle: centre [cx, cy] [m] (default [0, 0]).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub center_m: Option<[f64; 2]>,
    /// circle: radius r [m] (default 0.5).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub radius_m: Option<f64>,
    /// circle: mean height [m] (default 3).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub z_mean_m: Option<f64>,
    /// circle: height amplitude [m] (default 2): z = z_mean − z_amplitude cos ωt.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub z_amplitude_m: Option<f64>,
    /// circle: period [s] (default 40), ω = 2π/period.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub period_s: Option<f64>,
    /// circle: constant ψr [rad] (default 0).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub yaw_rad: Option<f64>,
    /// pieces: start point [m] (required).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub start_m: Option<[f64; 3]>,
    /// pieces: initial ψr [rad] (default 0).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub start_yaw_rad: Option<f64>,
    /// pieces: the `[[path.piece]]` tables, in order.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Vec::is_empty")
    )]
    pub piece: Vec<PieceConfig>,
}

impl PathConfig {
    /// The same configuration with every default of its kind filled in (what `scenario.toml`
    /// writes back).
    pub fn resolved(&self) -> Self {
        let mut r = self.clone();
        match self.kind {
            PathKind::Circle => {
                let c = Circle::paper();
                r.center_m.get_or_insert(c.center);
                r.radius_m.get_or_insert(c.radius);
                r.z_mean_m.get_or_insert(c.z_mean);
                r.z_amplitude_m.get_or_insert(c.z_amplitude);
                r.period_s.get_or_insert(c.period);
                r.yaw_rad.get_or_insert(c.yaw);
            }
            PathKind::Pieces => {
                r.start_yaw_rad.get_or_insert(0.0);
            }
        }
        r
    }

    /// Validates the table and builds the path; times are checked against the plant step `h`.
    pub fn build(&self, h: f64) -> Result<Box<dyn Path>, ConfigError> {
        match self.kind {
            PathKind::Circle => {
                let keys = KindKeys::new("path", "a path", "circle");
                keys.forbid("start_m", self.start_m.is_some())?;
                keys.forbid("start_yaw_rad", self.start_yaw_rad.is_some())?;
                keys.forbid("piece", !self.piece.is_empty())?;
                let r = self.resolved();
                let circle = Circle {
                    center: r.center_m.unwrap_or_default(),
                    radius: r.radius_m.unwrap_or_default(),
                    z_mean: r.z_mean_m.unwrap_or_default(),
                    z_amplitude: r.z_amplitude_m.unwrap_or_default(),
                    period: r.period_s.unwrap_or_default(),
                    yaw: r.yaw_rad.unwrap_or_default(),
                };
                circle.validate()?;
                Ok(Box::new(circle))
            }
            PathKind::Pieces => {
                let keys = KindKeys::new("path", "a path", "pieces");
                for (key, present) in [
                    ("center_m", self.center_m.is_some()),
                    ("radius_m", self.radius_m.is_some()),
                    ("z_mean_m", self.z_mean_m.is_some()),
                    ("z_amplitude_m", self.z_amplitude_m.is_some()),
                    ("period_s", self.period_s.is_some()),
                    ("yaw_rad", self.yaw_rad.is_some()),
                ] {
                    keys.forbid(key, present)?;
                }
                let start = keys.require("start_m", self.start_m)?;
                Ok(Box::new(Pieces::new(
                    Vector3::from(start),
                    self.start_yaw_rad.unwrap_or(0.0),
                    &self.piece,
                    h,
                )?))
            }
        }
    }
}
