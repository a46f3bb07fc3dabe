//! What the ellipse and the lemniscate share (S41, docs/scenario-file.md §2 `[path]`): a curve
//! in a horizontal or vertical plane,
//!
//! ```text
//! p(t) = c + X(φ) u + Y(φ) w,   φ = φ̇ t,   (u, w) = (e_x, e_y) on "xy", (e_x, e_z) on "xz",
//! ```
//!
//! traced at a constant phase rate φ̇, so that p⁽ᵏ⁾(t) = φ̇ᵏ (X⁽ᵏ⁾ u + Y⁽ᵏ⁾ w) with the
//! derivatives taken in φ; and its yaw, constant or along the tangent.
//!
//! The yaw along the tangent (`yaw = "velocity"`, horizontal planes only) is the heading of
//! dp/dφ, not of dp/dt, so it is defined where the reference is at rest (a ramp's start, S42):
//!
//! ```text
//! θ = atan2(Y', X'),   θ' = (X'Y'' − Y'X'')/D,   θ'' = ((X'Y''' − Y'X''') D − (X'Y'' − Y'X'') D')/D²,
//! D = X'² + Y'²,   D' = 2 (X'X'' + Y'Y''),   ψr = yaw_rad + θ,   ψ̇r = φ̇ θ',   ψ̈r = φ̇² θ''.
//! ```
//!
//! ψr is continuous (not wrapped to (−π, π]): each curve names a continuous angle, its branch,
//! within π of the true heading, and θ is the value of atan2 + 2πk nearest it (the ellipse's
//! heading is within π/2 of φ + π/2, the lemniscate's within π of π/2).

use crate::error::{check, ParamError, Rule};
use crate::signals::Reference;
use nalgebra::Vector3;
use std::f64::consts::TAU;

/// `path.plane`: the plane a planar path lies in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Plane {
    /// Horizontal: u = e_x, w = e_y.
    #[default]
    Xy,
    /// Vertical: u = e_x, w = e_z.
    Xz,
}
crate::error::word_enum!(Plane { Xy = "xy", Xz = "xz" });

/// `path.yaw`: how a planar path sets ψr.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum YawMode {
    /// ψr = `yaw_rad`.
    #[default]
    Constant,
    /// ψr = `yaw_rad` + the heading of the tangent dp/dφ (horizontal planes only).
    Velocity,
}
crate::error::word_enum!(YawMode {
    Constant = "constant",
    Velocity = "velocity",
});

/// Where a planar path lies and how it sets ψr: the keys the ellipse and the lemniscate share.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    /// Centre c \[m\].
    pub center_m: [f64; 3],
    /// The plane (u, w).
    pub plane: Plane,
    /// Constant ψr, or along the tangent.
    pub yaw: YawMode,
    /// ψr (constant) or the offset added to the tangent's heading \[rad\].
    pub yaw_rad: f64,
}

impl Placement {
    /// Centred at `center_m` \[m\] in the horizontal plane, ψr = 0.
    pub fn at(center_m: [f64; 3]) -> Self {
        Self {
            center_m,
            plane: Plane::Xy,
            yaw: YawMode::Constant,
            yaw_rad: 0.0,
        }
    }
}

/// A validated placement and phase rate: the shared half of [`super::Ellipse`] and
/// [`super::Lemniscate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Planar {
    /// Centre c \[m\].
    center: Vector3<f64>,
    placement: Placement,
    /// Phase rate φ̇ \[rad/s\], > 0.
    rate: f64,
}

impl Planar {
    /// Checks the centre (`center_m`), the phase rate `rate` \[rad/s\] (finite, > 0, blamed on
    /// `rate_key`, the key it comes from), the yaw offset (`yaw_rad`) and that a yaw along the
    /// tangent is on a horizontal plane (`yaw`).
    pub(crate) fn new(
        placement: &Placement,
        (rate, rate_key): (f64, &str),
    ) -> Result<Self, ParamError> {
        let p = *placement;
        check::finite_all("center_m", &p.center_m)?;
        check::finite("yaw_rad", p.yaw_rad)?;
        if p.yaw == YawMode::Velocity && p.plane != Plane::Xy {
            return Err(ParamError::new(
                "yaw",
                Rule::Other(format!(
                    "\"velocity\" needs a horizontal path (plane = \"xy\"), the plane is \"{}\"",
                    p.plane.name()
                )),
            ));
        }
        Ok(Self {
            center: Vector3::from(p.center_m),
            placement: p,
            rate: check::positive(rate_key, rate)?,
        })
    }

    /// Phase rate φ̇ \[rad/s\].
    pub(crate) fn rate(&self) -> f64 {
        self.rate
    }

    /// The placement.
    pub(crate) fn placement(&self) -> &Placement {
        &self.placement
    }

    /// The point X u + Y w.
    fn embed(&self, x: f64, y: f64) -> Vector3<f64> {
        match self.placement.plane {
            Plane::Xy => Vector3::new(x, y, 0.0),
            Plane::Xz => Vector3::new(x, 0.0, y),
        }
    }

    /// The reference from the curve's coordinates and their φ-derivatives `x` = [X, X', …, X⁗],
    /// `y` likewise, at the phase whose heading branch is `branch` \[rad\].
    pub(crate) fn reference(&self, x: [f64; 5], y: [f64; 5], branch: f64) -> Reference {
        let r = self.rate;
        let (r2, r3) = (r * r, r * r * r);
        let r4 = r2 * r2;
        let yaw0 = self.placement.yaw_rad;
        let (yaw, yaw_rate, yaw_acceleration) = match self.placement.yaw {
            YawMode::Constant => (yaw0, 0.0, 0.0),
            YawMode::Velocity => {
                let [t, t1, t2] = heading([x[1], x[2], x[3]], [y[1], y[2], y[3]], branch);
                (yaw0 + t, r * t1, r2 * t2)
            }
        };
        Reference {
            position: self.center + self.embed(x[0], y[0]),
            velocity: self.embed(r * x[1], r * y[1]),
            acceleration: self.embed(r2 * x[2], r2 * y[2]),
            jerk: self.embed(r3 * x[3], r3 * y[3]),
            snap: self.embed(r4 * x[4], r4 * y[4]),
            yaw,
            yaw_rate,
            yaw_acceleration,
        }
    }
}

/// The heading θ of the tangent (X', Y') and its first two derivatives in φ, from
/// `x` = [X', X'', X'''] and `y` likewise (module docs); θ is the branch of atan2 nearest
/// `branch` \[rad\]. The tangent must not vanish (both curves are regular).
pub(crate) fn heading(x: [f64; 3], y: [f64; 3], branch: f64) -> [f64; 3] {
    let d = x[0] * x[0] + y[0] * y[0];
    let n = x[0] * y[1] - y[0] * x[1];
    let n1 = x[0] * y[2] - y[0] * x[2];
    let d1 = 2.0 * (x[0] * x[1] + y[0] * y[1]);
    let off = y[0].atan2(x[0]) - branch;
    let theta = branch + off - TAU * (off / TAU).round();
    [theta, n / d, (n1 * d - n * d1) / (d * d)]
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn the_heading_of_a_unit_circle_is_its_phase_plus_a_quarter_turn() {
        // X = cos φ, Y = sin φ: θ = φ + π/2, θ' = 1, θ'' = 0, on the branch given, unwrapped.
        for phi in [0.0, 1.0, 3.0, 7.5, 40.0] {
            let (s, c) = f64::sin_cos(phi);
            let [t, t1, t2] = heading([-s, -c, s], [c, -s, -c], phi + PI / 2.0);
            assert!((t - (phi + PI / 2.0)).abs() < 1e-12, "{phi}: {t}");
            assert!((t1 - 1.0).abs() < 1e-15 && t2.abs() < 1e-15);
        }
    }

    #[test]
    fn a_yaw_along_the_tangent_needs_a_horizontal_plane() {
        let rate = (1.0, "period_s");
        let vertical = Placement {
            plane: Plane::Xz,
            yaw: YawMode::Velocity,
            ..Placement::at([0.0; 3])
        };
        let e = Planar::new(&vertical, rate).unwrap_err();
        assert_eq!(e.name, "yaw");
        assert!(e.to_string().contains("plane = \"xy\""), "{e}");
        let constant = Placement {
            yaw: YawMode::Constant,
            ..vertical
        };
        assert!(Planar::new(&constant, rate).is_ok());
        let e = Planar::new(&Placement::at([0.0, f64::NAN, 0.0]), rate);
        assert_eq!(e.unwrap_err().name, "center_m[1]");
        let spun = Placement {
            yaw_rad: f64::INFINITY,
            ..Placement::at([0.0; 3])
        };
        assert_eq!(Planar::new(&spun, rate).unwrap_err().name, "yaw_rad");
        let e = Planar::new(&Placement::at([0.0; 3]), (0.0, "period_s"));
        assert_eq!(e.unwrap_err().name, "period_s");
    }
}
