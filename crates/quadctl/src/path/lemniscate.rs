//! The lemniscate of Gerono, a figure of eight (S41, docs/scenario-file.md §2 `[path]`,
//! `kind = "lemniscate"`):
//!
//! ```text
//! p = c + A cos φ u + (A/2) sin 2φ w,   φ = φ̇ t,
//! ```
//!
//! given either by A and its period (φ̇ = 2π/period) or by a top speed v_max and a top
//! acceleration a_max:
//!
//! ```text
//! A = 17 v_max²/(16 a_max),   φ̇ = 8√2 a_max/(17 v_max).
//! ```
//!
//! Why: |ṗ|² = A²φ̇² (sin²φ + cos²2φ) = A²φ̇² (4s² − 3s + 1) with s = sin²φ ∈ [0, 1] peaks at
//! s = 1 (the crossing at c), |ṗ| = √2 A φ̇; |p̈|² = A²φ̇⁴ (cos²φ + 4 sin²2φ) = A²φ̇⁴ (17k − 16k²)
//! with k = cos²φ peaks at k = 17/32, |p̈| = (17/8) A φ̇². Solving √2 A φ̇ = v_max and
//! (17/8) A φ̇² = a_max gives the two formulas. The path starts at φ = 0, at the lobe tip c + A u.

use super::planar::{Placement, Planar};
use super::Path;
use crate::error::{check, ParamError, Rule};
use crate::signals::Reference;
use std::f64::consts::{FRAC_PI_2, SQRT_2, TAU};

/// A validated lemniscate of Gerono (built by [`Lemniscate::new`] or
/// [`Lemniscate::from_limits`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lemniscate {
    /// Half-width A along u \[m\].
    a: f64,
    planar: Planar,
}

impl Lemniscate {
    /// The lemniscate of half-width `a_m` = A > 0 \[m\] traced once in `period_s` > 0 \[s\].
    ///
    /// # Errors
    /// The first bad value, named by its key in `[path]`: `a_m`, `period_s`, `center_m[i]`,
    /// `yaw_rad`, `yaw` (along the tangent on a vertical plane).
    pub fn new(placement: &Placement, a_m: f64, period_s: f64) -> Result<Self, ParamError> {
        let a = check::positive("a_m", a_m)?;
        let period = check::positive("period_s", period_s)?;
        Ok(Self {
            a,
            planar: Planar::new(placement, (TAU / period, "period_s"))?,
        })
    }

    /// The lemniscate of top speed `v_max_m_s` \[m/s\] and top acceleration `a_max_m_s2`
    /// \[m/s²\], both > 0 (S41).
    ///
    /// # Errors
    /// `v_max_m_s`, `a_max_m_s2` (not finite or not > 0; limits whose A or φ̇ overflow or
    /// underflow are blamed on `v_max_m_s`) and the placement's keys.
    pub fn from_limits(
        placement: &Placement,
        v_max_m_s: f64,
        a_max_m_s2: f64,
    ) -> Result<Self, ParamError> {
        let v = check::positive("v_max_m_s", v_max_m_s)?;
        let acc = check::positive("a_max_m_s2", a_max_m_s2)?;
        let a = 17.0 * v * v / (16.0 * acc);
        let rate = 8.0 * SQRT_2 * acc / (17.0 * v);
        if !(a.is_finite() && a > 0.0 && rate.is_finite() && rate > 0.0) {
            return Err(ParamError::new(
                "v_max_m_s",
                Rule::Other(format!(
                    "with a_max_m_s2 = {acc} gives a lemniscate out of range (A = {a} m, phase \
                     rate {rate} rad/s)"
                )),
            ));
        }
        Ok(Self {
            a,
            planar: Planar::new(placement, (rate, "v_max_m_s"))?,
        })
    }

    /// Half-width A \[m\].
    pub fn half_width(&self) -> f64 {
        self.a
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

impl Path for Lemniscate {
    fn sample(&self, t: f64) -> Reference {
        let phi = self.planar.rate() * t;
        let (s, c) = phi.sin_cos();
        let (s2, c2) = (2.0 * phi).sin_cos();
        let a = self.a;
        let h = 0.5 * a;
        // X = A cos φ, Y = (A/2) sin 2φ and their derivatives in φ. The tangent
        // (−A sin φ, A cos 2φ) never vanishes and never points along −w (sin φ = 0 gives
        // cos 2φ = 1), so its heading lies in (−π/2, 3π/2): within π of π/2.
        self.planar.reference(
            [a * c, -a * s, -a * c, a * s, a * c],
            [h * s2, a * c2, -2.0 * a * s2, -4.0 * a * c2, 8.0 * a * s2],
            FRAC_PI_2,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_give_the_half_width_and_rate_of_s41() {
        let l = Lemniscate::from_limits(&Placement::at([0.0; 3]), 4.0, 2.0).unwrap();
        // A = 17·16/(16·2) = 8.5 m, φ̇ = 8√2·2/(17·4) = 4√2/17 rad/s.
        assert!((l.half_width() - 8.5).abs() < 1e-15);
        assert!((l.rate() - 4.0 * SQRT_2 / 17.0).abs() < 1e-15);
        // At the crossing (φ = π/2) the speed is √2 A φ̇ = v_max.
        let crossing = l.sample(FRAC_PI_2 / l.rate());
        assert!(crossing.position.norm() < 1e-12);
        assert!((crossing.velocity.norm() - 4.0).abs() < 1e-12);
    }

    #[test]
    fn bad_values_are_named_by_their_keys() {
        let p = Placement::at([0.0; 3]);
        let name = |r: Result<Lemniscate, ParamError>| r.unwrap_err().name;
        assert_eq!(name(Lemniscate::new(&p, 0.0, 1.0)), "a_m");
        assert_eq!(name(Lemniscate::new(&p, 1.0, -2.0)), "period_s");
        assert_eq!(
            name(Lemniscate::from_limits(&p, f64::NAN, 1.0)),
            "v_max_m_s"
        );
        assert_eq!(name(Lemniscate::from_limits(&p, 1.0, 0.0)), "a_max_m_s2");
        assert_eq!(
            name(Lemniscate::from_limits(&p, 1e-200, 1e200)),
            "v_max_m_s"
        );
    }
}
