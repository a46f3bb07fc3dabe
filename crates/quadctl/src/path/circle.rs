//! The parametric circle of paper §6 (docs/scenario-file.md §3, `circle`):
//!
//! ```text
//! x = cx + r cos ωt,   y = cy + r sin ωt,   z = z_mean − z_amplitude cos ωt,   ψ = yaw,   ω = 2π/period
//! ```
//!
//! The paper's: cx = cy = 0, r = 0.5 m, z = 3 − 2 cos(πt/20) m, ψ = 0.

use super::{Path, PathSample};
use crate::error::{check, ConfigError};
use nalgebra::Vector3;

/// A circle in x–y with a sinusoidal height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    /// Centre [cx, cy] [m].
    pub center: [f64; 2],
    /// Radius r [m].
    pub radius: f64,
    /// Mean height [m].
    pub z_mean: f64,
    /// Height amplitude [m].
    pub z_amplitude: f64,
    /// Period [s].
    pub period: f64,
    /// Constant yaw ψr [rad].
    pub yaw: f64,
}

impl Circle {
    /// The circle of paper §6.
    pub fn paper() -> Self {
        Self {
            center: [0.0, 0.0],
            radius: 0.5,
            z_mean: 3.0,
            z_amplitude: 2.0,
            period: 40.0,
            yaw: 0.0,
        }
    }

    /// Checks the keys of a `circle` path.
    pub fn validate(&self) -> Result<(), ConfigError> {
        check::finite_all("path.center_m", &self.center)?;
        check::non_negative("path.radius_m", self.radius)?;
        check::finite("path.z_mean_m", self.z_mean)?;
        check::finite("path.z_amplitude_m", self.z_amplitude)?;
        check::positive("path.period_s", self.period)?;
        check::finite("path.yaw_rad", self.yaw).map(|_| ())
    }
}

impl Path for Circle {
    fn sample(&self, t: f64) -> PathSample {
        let w = 2.0 * std::f64::consts::PI / self.period;
        let (s, c) = (w * t).sin_cos();
        let (r, a) = (self.radius, self.z_amplitude);
        PathSample {
            position: Vector3::new(
                self.center[0] + r * c,
                self.center[1] + r * s,
                self.z_mean - a * c,
            ),
            velocity: Vector3::new(-r * w * s, r * w * c, a * w * s),
            acceleration: Vector3::new(-r * w * w * c, -r * w * w * s, a * w * w * c),
            yaw: self.yaw,
        }
    }
}
