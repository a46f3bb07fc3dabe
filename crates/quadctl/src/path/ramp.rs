//! The start ramp of every path (S42, docs/scenario-file.md §2 `path.ramp_s`): a time warp τ(t)
//! whose rate rises from 0 to 1 over the ramp duration R by the degree-7 smoothstep
//!
//! ```text
//! τ̇ = s(x) = 35x⁴ − 84x⁵ + 70x⁶ − 20x⁷,   x = t/R ∈ [0, 1],
//! τ  = R (7x⁵ − 14x⁶ + 10x⁷ − 5x⁸/2)   (τ(R) = R/2; τ = t − R/2 after the ramp, τ = 0 before 0),
//! ```
//!
//! the smoothstep whose first three derivatives vanish at both ends (s'(x) = 140 x³(1 − x)³).
//! A ramped path is the path at τ(t), its derivatives by the chain rule (Faà di Bruno):
//!
//! ```text
//! ṗ = p' τ̇,   p̈ = p'' τ̇² + p' τ̈,   p⁽³⁾ = p''' τ̇³ + 3 p'' τ̇ τ̈ + p' τ⁽³⁾,
//! p⁽⁴⁾ = p⁗ τ̇⁴ + 6 p''' τ̇² τ̈ + p'' (3 τ̈² + 4 τ̇ τ⁽³⁾) + p' τ⁽⁴⁾,
//! ψ̇ = ψ' τ̇,   ψ̈ = ψ'' τ̇² + ψ' τ̈,
//! ```
//!
//! with p', p'', … the path's own derivatives at τ. At t = 0 every derivative of the reference is
//! zero (it starts at rest); τ̇ … τ⁽⁴⁾ are continuous at 0 and at R, so the jerk and snap are too.
//! After the ramp the reference is the path's own, R/2 late.

use super::Path;
use crate::error::{check, ParamError};
use crate::signals::Reference;

/// A path started by the ramp (built by [`Ramp::new`]).
#[derive(Debug)]
pub struct Ramp {
    path: Box<dyn Path>,
    /// Ramp duration R \[s\], > 0.
    duration: f64,
}

impl Ramp {
    /// `path` started over `ramp_s` > 0 \[s\].
    ///
    /// # Errors
    /// `ramp_s` not finite or not > 0 (a ramp of 0 is the path itself: do not wrap it).
    pub fn new(path: Box<dyn Path>, ramp_s: f64) -> Result<Self, ParamError> {
        Ok(Self {
            duration: check::positive("ramp_s", ramp_s)?,
            path,
        })
    }

    /// Ramp duration R \[s\].
    pub fn duration(&self) -> f64 {
        self.duration
    }
}

/// τ and its first four derivatives at `t` \[s\] for a ramp of `r` > 0 \[s\]: [τ, τ̇, τ̈, τ⁽³⁾, τ⁽⁴⁾].
pub fn warp(t: f64, r: f64) -> [f64; 5] {
    if t >= r {
        return [t - 0.5 * r, 1.0, 0.0, 0.0, 0.0];
    }
    let x = (t / r).max(0.0);
    let (x2, x3) = (x * x, x * x * x);
    let x4 = x2 * x2;
    let tau = r * x4 * x * (7.0 + x * (-14.0 + x * (10.0 - 2.5 * x)));
    let s = x4 * (35.0 + x * (-84.0 + x * (70.0 - 20.0 * x)));
    let u = 1.0 - x;
    let s1 = 140.0 * x3 * u * u * u;
    let s2 = 420.0 * x2 * u * u * (1.0 - 2.0 * x);
    let s3 = 840.0 * x * u * (1.0 - 5.0 * x + 5.0 * x2);
    [tau, s, s1 / r, s2 / (r * r), s3 / (r * r * r)]
}

impl Path for Ramp {
    fn sample(&self, t: f64) -> Reference {
        let [tau, w1, w2, w3, w4] = warp(t, self.duration);
        let p = self.path.sample(tau);
        let (v, a, j, s) = (p.velocity, p.acceleration, p.jerk, p.snap);
        let w11 = w1 * w1;
        Reference {
            position: p.position,
            velocity: v * w1,
            acceleration: a * w11 + v * w2,
            jerk: j * (w11 * w1) + a * (3.0 * w1 * w2) + v * w3,
            snap: s * (w11 * w11)
                + j * (6.0 * w11 * w2)
                + a * (3.0 * w2 * w2 + 4.0 * w1 * w3)
                + v * w4,
            yaw: p.yaw,
            yaw_rate: p.yaw_rate * w1,
            yaw_acceleration: p.yaw_acceleration * w11 + p.yaw_rate * w2,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// s(x) and its derivatives, from the monomials (independent of the factored forms above).
    fn smoothstep(x: f64) -> [f64; 4] {
        [
            35.0 * x.powi(4) - 84.0 * x.powi(5) + 70.0 * x.powi(6) - 20.0 * x.powi(7),
            140.0 * x.powi(3) - 420.0 * x.powi(4) + 420.0 * x.powi(5) - 140.0 * x.powi(6),
            420.0 * x.powi(2) - 1680.0 * x.powi(3) + 2100.0 * x.powi(4) - 840.0 * x.powi(5),
            840.0 * x - 5040.0 * x.powi(2) + 8400.0 * x.powi(3) - 4200.0 * x.powi(4),
        ]
    }

    #[test]
    fn the_warp_is_the_integral_of_the_smoothstep_and_its_derivatives() {
        let r = 2.0;
        for i in 0..=40 {
            let t = r * f64::from(i) / 40.0;
            let w = warp(t, r);
            let s = smoothstep(t / r);
            for k in 0..4 {
                let want = s[k] / r.powi(k as i32);
                assert!((w[k + 1] - want).abs() < 1e-12, "t = {t}, order {k}");
            }
            // τ = ∫₀ᵗ s(t'/R) dt' by Simpson's rule on 2000 intervals.
            let n = 2000;
            let dt = t / f64::from(n);
            let f = |k: i32| smoothstep(f64::from(k) * dt / r)[0];
            let simpson: f64 = (0..=n)
                .map(|k| {
                    f(k) * if k == 0 || k == n {
                        1.0
                    } else if k % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    }
                })
                .sum::<f64>()
                * dt
                / 3.0;
            assert!(
                (w[0] - simpson).abs() < 1e-12,
                "t = {t}: {} vs {simpson}",
                w[0]
            );
        }
        // The ends: at rest at 0 (every derivative 0), unit rate and no higher derivative at R;
        // before 0 at rest, after R the clock shifted by R/2.
        assert_eq!(warp(0.0, r), [0.0; 5]);
        assert_eq!(warp(-1.0, r), [0.0; 5]);
        let end = warp(r * (1.0 - 1e-12), r);
        assert!((end[1] - 1.0).abs() < 1e-9 && end[2..].iter().all(|d| d.abs() < 1e-9));
        assert_eq!(warp(r, r), [1.0, 1.0, 0.0, 0.0, 0.0]);
        assert_eq!(warp(5.0, r), [4.0, 1.0, 0.0, 0.0, 0.0]);
    }

    #[test]
    fn a_ramp_must_last() {
        let p = Box::new(crate::path::Circle::paper());
        assert_eq!(Ramp::new(p.clone(), 0.0).unwrap_err().name, "ramp_s");
        assert_eq!(Ramp::new(p.clone(), f64::NAN).unwrap_err().name, "ramp_s");
        assert_eq!(Ramp::new(p, 1.5).unwrap().duration(), 1.5);
    }
}
