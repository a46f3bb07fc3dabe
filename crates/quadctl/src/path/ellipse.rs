//! The ellipse (S41, docs/scenario-file.md §2 `[path]`, `kind = "ellipse"`):
//!
//! ```text
//! p = c + a cos φ u + b sin φ w,   φ = φ̇ t,
//! ```
//!
//! given either by its semi-axes and period (φ̇ = 2π/period) or, as Sun et al. parametrise their
//! references, by a top speed v_max, a top acceleration a_max and an ellipticity n = a/b ≥ 1:
//!
//! ```text
//! φ̇ = a_max/v_max,   a = v_max²/a_max,   b = a/n.
//! ```
//!
//! With a ≥ b, |ṗ| = φ̇ √(a² sin²φ + b² cos²φ) peaks at a φ̇ = v_max (crossing the minor axis) and
//! |p̈| = φ̇² √(a² cos²φ + b² sin²φ) at a φ̇² = a_max (at the ends of the major axis). The path
//! starts at φ = 0, at c + a u, and runs counter-clockwise from u towards w.

use super::planar::{Placement, Planar};
use super::Path;
use crate::error::{check, ParamError, Rule};
use crate::signals::Reference;
use std::f64::consts::{FRAC_PI_2, TAU};

/// A validated ellipse (built by [`Ellipse::new`] or [`Ellipse::from_limits`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipse {
    /// Semi-axis a along u \[m\].
    a: f64,
    /// Semi-axis b along w \[m\].
    b: f64,
    planar: Planar,
}

impl Ellipse {
    /// The ellipse of semi-axes `a_m` (along u), `b_m` (along w) \[m\], both > 0, traced once in
    /// `period_s` > 0 \[s\].
    ///
    /// # Errors
    /// The first bad value, named by its key in `[path]`: `a_m`, `b_m`, `period_s`,
    /// `center_m[i]`, `yaw_rad`, `yaw` (along the tangent on a vertical plane).
    pub fn new(
        placement: &Placement,
        a_m: f64,
        b_m: f64,
        period_s: f64,
    ) -> Result<Self, ParamError> {
        let a = check::positive("a_m", a_m)?;
        let b = check::positive("b_m", b_m)?;
        let period = check::positive("period_s", period_s)?;
        Ok(Self {
            a,
            b,
            planar: Planar::new(placement, (TAU / period, "period_s"))?,
        })
    }

    /// The ellipse of top speed `v_max_m_s` \[m/s\], top acceleration `a_max_m_s2` \[m/s²\]
    /// (both > 0) and ellipticity n = a/b ≥ 1 (S41): φ̇ = a_max/v_max, a = v_max²/a_max,
    /// b = a/n.
    ///
    /// # Errors
    /// The first bad value, named by its key: `v_max_m_s`, `a_max_m_s2`, `ellipticity` (below 1),
    /// and the keys of [`Ellipse::new`]'s placement; limits whose ellipse overflows or
    /// underflows (a, b or φ̇ not a positive finite number) are blamed on `v_max_m_s`.
    pub fn from_limits(
        placement: &Placement,
        v_max_m_s: f64,
        a_max_m_s2: f64,
        ellipticity: f64,
    ) -> Result<Self, ParamError> {
        let v = check::positive("v_max_m_s", v_max_m_s)?;
        let acc = check::positive("a_max_m_s2", a_max_m_s2)?;
        let n = check::finite("ellipticity", ellipticity)?;
        if n < 1.0 {
            return Err(ParamError::new(
                "ellipticity",
                Rule::OutOfRange {
                    value: n,
                    range: "[1, inf) (n = a/b, the major axis along u)".into(),
                },
            ));
        }
        let (rate, a) = (acc / v, v * v / acc);
        let b = a / n;
        for derived in [rate, a, b] {
            if !(derived.is_finite() && derived > 0.0) {
                return Err(ParamError::new(
                    "v_max_m_s",
                    Rule::Other(format!(
                        "with a_max_m_s2 = {acc} and ellipticity = {n} gives an ellipse out of \
                         range (a = {a} m, b = {b} m, phase rate {rate} rad/s)"
                    )),
                ));
            }
        }
        Ok(Self {
            a,
            b,
            planar: Planar::new(placement, (rate, "v_max_m_s"))?,
        })
    }

    /// Semi-axes (a, b) \[m\].
    pub fn semi_axes(&self) -> (f64, f64) {
        (self.a, self.b)
    }

    /// Phase rate φ̇ \[rad/s\].
    pub fn rate(&self) -> f64 {
        self.planar.rate()
    }

    /// Period 2π/φ̇ \[s\].
    pub fn period(&self) -> f64 {
        TAU / self.planar.rate()
    }

    /// Centre, plane and yaw.
    pub fn placement(&self) -> &Placement {
        self.planar.placement()
    }
}

impl Path for Ellipse {
    fn sample(&self, t: f64) -> Reference {
        let phi = self.planar.rate() * t;
        let (s, c) = phi.sin_cos();
        let (a, b) = (self.a, self.b);
        // X = a cos φ, Y = b sin φ and their derivatives in φ; the heading stays within π/2
        // of φ + π/2 (the tangent (−a sin φ, b cos φ) has the signs of (−sin φ, cos φ)).
        self.planar.reference(
            [a * c, -a * s, -a * c, a * s, a * c],
            [b * s, b * c, -b * s, -b * c, b * s],
            phi + FRAC_PI_2,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_give_the_semi_axes_and_rate_of_s41() {
        let e = Ellipse::from_limits(&Placement::at([0.0, 0.0, 3.0]), 2.0, 1.0, 2.0).unwrap();
        // a = v²/a_max = 4 m, b = a/n = 2 m, φ̇ = a_max/v = 0.5 rad/s.
        assert_eq!(e.semi_axes(), (4.0, 2.0));
        assert_eq!(e.rate(), 0.5);
        let start = e.sample(0.0);
        assert_eq!(start.position, nalgebra::Vector3::new(4.0, 0.0, 3.0));
        // At φ = 0: velocity b φ̇ w, acceleration −a φ̇² u.
        assert!((start.velocity - nalgebra::Vector3::new(0.0, 1.0, 0.0)).amax() < 1e-15);
        assert!((start.acceleration - nalgebra::Vector3::new(-1.0, 0.0, 0.0)).amax() < 1e-15);
    }

    #[test]
    fn bad_values_are_named_by_their_keys() {
        let p = Placement::at([0.0; 3]);
        let name = |r: Result<Ellipse, ParamError>| r.unwrap_err().name;
        assert_eq!(name(Ellipse::new(&p, 0.0, 1.0, 1.0)), "a_m");
        assert_eq!(name(Ellipse::new(&p, 1.0, -1.0, 1.0)), "b_m");
        assert_eq!(name(Ellipse::new(&p, 1.0, 1.0, 0.0)), "period_s");
        assert_eq!(name(Ellipse::new(&p, 1.0, 1.0, f64::NAN)), "period_s");
        assert_eq!(name(Ellipse::from_limits(&p, 0.0, 1.0, 1.0)), "v_max_m_s");
        assert_eq!(
            name(Ellipse::from_limits(&p, 1.0, f64::INFINITY, 1.0)),
            "a_max_m_s2"
        );
        let e = Ellipse::from_limits(&p, 1.0, 1.0, 0.99).unwrap_err();
        assert_eq!(e.name, "ellipticity");
        assert!(e.to_string().contains("[1, inf)"), "{e}");
        assert_eq!(
            name(Ellipse::from_limits(&p, 1e200, 1e-200, 1.0)),
            "v_max_m_s"
        );
        assert!(Ellipse::from_limits(&p, 1.0, 1.0, 1.0).is_ok());
    }
}
