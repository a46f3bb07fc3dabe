//! One classical Runge–Kutta step (docs/model.md S7: "classical RK4 at step h").
//!
//! The state type is any vector-space element (`Add` + `Mul<f64>`); the derivative has the same
//! type. The plant renormalises its quaternion after the step, in one place
//! ([`crate::model::plant::Plant::step`]); this function knows nothing of quaternions.

use std::ops::{Add, Mul};

/// The right-hand side ẋ = f(t, x) of [`rk4_step`]: any `Fn(f64, &S) -> S`, or a type of
/// its own whose `rates` is always inlined (the plant's step with its input held, so that the
/// four stages are inlined into the simulator's loop and their states stay in registers).
pub trait Rates<S> {
    /// ẋ at (t, x).
    fn rates(&self, t: f64, x: &S) -> S;
}

impl<S, F: Fn(f64, &S) -> S> Rates<S> for F {
    #[inline(always)]
    fn rates(&self, t: f64, x: &S) -> S {
        self(t, x)
    }
}

/// x(t + h) by RK4 for ẋ = f(t, x). `f` must be pure: it is called four times per step, at
/// t, t + h/2 (twice) and t + h.
// `always`: inlined into the plant step, and that into the simulator loop (bit-identical:
// inlining changes no IEEE operation).
#[inline(always)]
pub fn rk4_step<S, F>(x: &S, t: f64, h: f64, f: F) -> S
where
    S: Copy + Add<Output = S> + Mul<f64, Output = S>,
    F: Rates<S>,
{
    let k1 = f.rates(t, x);
    let k2 = f.rates(t + 0.5 * h, &(*x + k1 * (0.5 * h)));
    let k3 = f.rates(t + 0.5 * h, &(*x + k2 * (0.5 * h)));
    let k4 = f.rates(t + h, &(*x + k3 * h));
    *x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn rk4_is_fourth_order_on_harmonic_oscillator() {
        // ẍ = −x from (1, 0): exact x(t) = cos t. The global error of RK4 scales as h⁴.
        let f = |_t: f64, s: &Vector2<f64>| Vector2::new(s[1], -s[0]);
        let error = |h: f64| {
            let n = (1.0 / h).round() as usize;
            let mut s = Vector2::new(1.0, 0.0);
            for _ in 0..n {
                s = rk4_step(&s, 0.0, h, f);
            }
            (s[0] - 1.0f64.cos()).abs()
        };
        let ratio = error(0.02) / error(0.01);
        assert!((ratio - 16.0).abs() < 0.5, "error ratio {ratio}, want ≈ 16");
        assert!(error(0.01) < 1e-9);
    }
}
