//! The parametric circle of paper §6 (docs/scenario-file.md §3, `circle`):
//!
//! ```text
//! x = cx + r cos ωt,   y = cy + r sin ωt,   z = z_mean − z_amplitude cos ωt,   ψ = yaw,   ω = 2π/period
//! ```
//!
//! With the yaw along the velocity ([`Circle::with_yaw_along_velocity`], S41) the heading of the
//! horizontal tangent is added: ψ = yaw + ωt + π/2 (ψ̇ = ω, ψ̈ = 0), continuous (not wrapped).
//!
//! The paper's: cx = cy = 0, r = 0.5 m, z = 3 − 2 cos(πt/20) m, ψ = 0.

use super::Path;
use crate::error::{check, ParamError};
use crate::signals::Reference;
use nalgebra::Vector3;

/// A validated circle in x–y with a sinusoidal height (built by [`Circle::new`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    /// Centre [cx, cy] [m].
    center: [f64; 2],
    /// Radius r [m].
    radius: f64,
    /// Mean height [m].
    z_mean: f64,
    /// Height amplitude [m].
    z_amplitude: f64,
    /// Period [s].
    period: f64,
    /// Constant yaw ψr [rad] (the offset from the tangent's heading with `along_velocity`).
    yaw: f64,
    /// ψr follows the heading of the horizontal tangent (S41).
    along_velocity: bool,
    /// The products of r, a and ω that `sample` multiplies by sin and cos, formed once (in the
    /// order `sample` once formed them at every call, so the bits are the same).
    k: Products,
}

/// ω = 2π/period [rad/s] and its products with −r, r and a.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Products {
    w: f64,
    /// −r ω, r ω, a ω.
    nrw: f64,
    rw: f64,
    aw: f64,
    /// −r ω², a ω².
    nrww: f64,
    aww: f64,
    /// r ω³, a ω³, r ω⁴, a ω⁴.
    rw3: f64,
    aw3: f64,
    rw4: f64,
    aw4: f64,
}

impl Products {
    fn new(radius: f64, z_amplitude: f64, period: f64) -> Self {
        let w = 2.0 * std::f64::consts::PI / period;
        let (r, a) = (radius, z_amplitude);
        let (w3, w4) = (w * w * w, w * w * w * w);
        Self {
            w,
            nrw: -r * w,
            rw: r * w,
            aw: a * w,
            nrww: -r * w * w,
            aww: a * w * w,
            rw3: r * w3,
            aw3: a * w3,
            rw4: r * w4,
            aw4: a * w4,
        }
    }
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
            along_velocity: false,
            k: Products::new(0.5, 2.0, 40.0),
        }
    }

    /// The circle of centre `center` \[m\], radius `radius` ≥ 0 \[m\], mean height `z_mean` \[m\],
    /// height amplitude `z_amplitude` \[m\], period `period` > 0 \[s\] and yaw `yaw` \[rad\].
    ///
    /// # Errors
    /// A value that is not finite, a negative radius, a period not > 0; the parameter is named
    /// as here (`radius`, `center[1]`).
    pub fn new(
        center: [f64; 2],
        radius: f64,
        z_mean: f64,
        z_amplitude: f64,
        period: f64,
        yaw: f64,
    ) -> Result<Self, ParamError> {
        check::finite_all("center", &center)?;
        Ok(Self {
            center,
            radius: check::non_negative("radius", radius)?,
            z_mean: check::finite("z_mean", z_mean)?,
            z_amplitude: check::finite("z_amplitude", z_amplitude)?,
            period: check::positive("period", period)?,
            yaw: check::finite("yaw", yaw)?,
            along_velocity: false,
            k: Products::new(radius, z_amplitude, period),
        })
    }

    /// Centre [cx, cy] \[m\].
    pub fn center(&self) -> [f64; 2] {
        self.center
    }

    /// Radius r \[m\].
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Mean height \[m\].
    pub fn z_mean(&self) -> f64 {
        self.z_mean
    }

    /// Height amplitude \[m\].
    pub fn z_amplitude(&self) -> f64 {
        self.z_amplitude
    }

    /// Period \[s\].
    pub fn period(&self) -> f64 {
        self.period
    }

    /// Constant yaw ψr \[rad\].
    pub fn yaw(&self) -> f64 {
        self.yaw
    }

    /// The same circle with ψr = yaw + the heading of its horizontal tangent, ωt + π/2 (S41;
    /// the tangent of x = r cos ωt, y = r sin ωt points along (−sin ωt, cos ωt)).
    pub fn with_yaw_along_velocity(self) -> Self {
        Self {
            along_velocity: true,
            ..self
        }
    }
}

impl Path for Circle {
    fn sample(&self, t: f64) -> Reference {
        let k = &self.k;
        let (s, c) = (k.w * t).sin_cos();
        let (r, a) = (self.radius, self.z_amplitude);
        Reference {
            position: Vector3::new(
                self.center[0] + r * c,
                self.center[1] + r * s,
                self.z_mean - a * c,
            ),
            velocity: Vector3::new(k.nrw * s, k.rw * c, k.aw * s),
            acceleration: Vector3::new(k.nrww * c, k.nrww * s, k.aww * c),
            jerk: Vector3::new(k.rw3 * s, -k.rw3 * c, -k.aw3 * s),
            snap: Vector3::new(k.rw4 * c, k.rw4 * s, -k.aw4 * c),
            yaw: if self.along_velocity {
                self.yaw + k.w * t + std::f64::consts::FRAC_PI_2
            } else {
                self.yaw
            },
            yaw_rate: if self.along_velocity { k.w } else { 0.0 },
            yaw_acceleration: 0.0,
        }
    }
}
