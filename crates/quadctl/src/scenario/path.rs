//! The `[path]` table (docs/scenario-file.md §2–3): one variant per `path.kind`, and its
//! validation into a [`Path`] of [`crate::path`].

use crate::error::ConfigError;
use crate::path::{Circle, Path, PieceConfig, Pieces};
use nalgebra::Vector3;

/// `path.kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PathKind {
    /// The parametric circle.
    Circle,
    /// A sequence of pieces.
    Pieces,
}
crate::error::word_enum!(PathKind {
    Circle = "circle",
    Pieces = "pieces",
});

/// The `[path]` table: one variant per `kind`, each with only its own keys (a key of the other
/// kind is refused when the file is read).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(
        tag = "kind",
        rename_all = "lowercase",
        try_from = "super::raw::PathRaw"
    )
)]
pub enum PathConfig {
    /// `kind = "circle"`.
    Circle(CircleConfig),
    /// `kind = "pieces"`.
    Pieces(PiecesConfig),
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
    /// Constant ψr \[rad\] (default 0).
    pub yaw_rad: f64,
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
    /// The `[[path.piece]]` tables, in order.
    pub piece: Vec<PieceConfig>,
}

impl PathConfig {
    /// Which kind of path.
    pub fn kind(&self) -> PathKind {
        match self {
            PathConfig::Circle(_) => PathKind::Circle,
            PathConfig::Pieces(_) => PathKind::Pieces,
        }
    }

    /// Validates the table and builds the path; times are checked against the plant step `h`.
    ///
    /// # Errors
    /// The first value that breaks a rule, with its dotted key (`path.radius_m`,
    /// `path.piece[2].duration_s`).
    pub fn build(&self, h: f64) -> Result<Box<dyn Path>, ConfigError> {
        match self {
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
                Ok(Box::new(circle))
            }
            PathConfig::Pieces(p) => Ok(Box::new(
                Pieces::new(Vector3::from(p.start_m), p.start_yaw_rad, &p.piece, h)
                    .map_err(|e| e.at(|n| format!("path.{n}")))?,
            )),
        }
    }
}
