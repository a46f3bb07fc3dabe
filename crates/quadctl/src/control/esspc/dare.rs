//! The discrete algebraic Riccati equation of the terminal weight (S18):
//!
//! ```text
//! P = Aᵀ P A − Aᵀ P B (R + Bᵀ P B)⁻¹ Bᵀ P A + Q
//! ```
//!
//! solved once, when a controller is built, by the structure-preserving doubling algorithm
//! (SDA; Chu, Fan & Lin, *Linear Algebra Appl.* 396 (2005)): with A₀ = A, G₀ = B R⁻¹ Bᵀ, H₀ = Q,
//!
//! ```text
//! Wₖ = I + Gₖ Hₖ,  Aₖ₊₁ = Aₖ Wₖ⁻¹ Aₖ,  Gₖ₊₁ = Gₖ + Aₖ Wₖ⁻¹ Gₖ Aₖᵀ,  Hₖ₊₁ = Hₖ + Aₖᵀ Hₖ Wₖ⁻¹ Aₖ
//! ```
//!
//! Hₖ converges quadratically to the stabilising solution P, so even a slow loop (poles near 1
//! at small Δt) takes a few dozen iterations, where the plain Riccati recursion takes thousands.
//! The result is accepted only if its residual is small and A − B K is Schur stable.

use nalgebra::{DMatrix, Schur};

/// Why the DARE could not be solved.
#[derive(Debug, Clone, PartialEq)]
pub enum DareError {
    /// The doubling iteration did not converge (no stabilising solution).
    NoConvergence,
    /// A matrix that must be invertible was singular.
    Singular,
    /// A solution was found but its residual or closed loop is not acceptable.
    NotStabilising {
        /// Spectral radius of A − B K.
        spectral_radius: f64,
    },
}

/// Iteration cap of the doubling algorithm (it converges quadratically).
const MAX_ITERATIONS: usize = 200;
/// Iteration cap of the Schur decomposition of A − B K (a 3 × 3 converges in a handful).
const MAX_SCHUR_ITERATIONS: usize = 10_000;
/// Relative change of Hₖ at which the iteration stops.
const CONVERGENCE: f64 = 1e-14;

/// The stabilising solution P of the DARE for (A, B, Q, R); R must be positive definite.
///
/// # Errors
/// [`DareError::Singular`] when R is not positive definite or a matrix of the iteration cannot
/// be inverted; [`DareError::NoConvergence`] when the doubling does not converge in its
/// iteration cap or leaves the finite range; [`DareError::NotStabilising`] when the limit leaves
/// A − B K not Schur stable or its residual is not small.
pub fn solve_dare(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<DMatrix<f64>, DareError> {
    let n = a.nrows();
    let r_inv = r.clone().cholesky().ok_or(DareError::Singular)?.inverse();
    let mut ak = a.clone();
    let mut gk = b * &r_inv * b.transpose();
    let mut hk = q.clone();
    let identity = DMatrix::<f64>::identity(n, n);
    for _ in 0..MAX_ITERATIONS {
        let w = &identity + &gk * &hk;
        let w_inv = w.lu().try_inverse().ok_or(DareError::Singular)?;
        let a_next = &ak * &w_inv * &ak;
        let g_next = &gk + &ak * &w_inv * &gk * ak.transpose();
        let h_next = &hk + ak.transpose() * &hk * &w_inv * &ak;
        if !h_next.iter().all(|v| v.is_finite()) {
            return Err(DareError::NoConvergence);
        }
        let change = (&h_next - &hk).amax();
        let scale = h_next.amax().max(1e-300);
        ak = a_next;
        gk = g_next;
        hk = h_next;
        if change <= CONVERGENCE * scale {
            let p = (&hk + hk.transpose()) * 0.5;
            let radius = closed_loop_radius(a, b, r, &p)?;
            if radius >= 1.0 || dare_residual(a, b, q, r, &p) > 1e-8 * p.amax().max(1.0) {
                return Err(DareError::NotStabilising {
                    spectral_radius: radius,
                });
            }
            return Ok(p);
        }
    }
    Err(DareError::NoConvergence)
}

/// The feedback K = (R + Bᵀ P B)⁻¹ Bᵀ P A of the infinite-horizon LQR (u = −K x).
pub fn lqr_gain(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    r: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> Option<DMatrix<f64>> {
    let s = r + b.transpose() * p * b;
    Some(s.cholesky()?.solve(&(b.transpose() * p * a)))
}

/// max |entry| of Aᵀ P A − Aᵀ P B (R + Bᵀ P B)⁻¹ Bᵀ P A + Q − P.
pub fn dare_residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> f64 {
    let k = match lqr_gain(a, b, r, p) {
        Some(k) => k,
        None => return f64::INFINITY,
    };
    let pa = p * a;
    let res = a.transpose() * &pa - a.transpose() * p * b * k + q - p;
    res.amax()
}

/// The spectral radius of A − B K (eigenvalues by the real Schur form).
fn closed_loop_radius(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    r: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> Result<f64, DareError> {
    let k = lqr_gain(a, b, r, p).ok_or(DareError::Singular)?;
    let closed = a - b * k;
    // The QR iteration of an unbounded Schur decomposition need not end on a matrix with NaN
    // or extreme entries: refuse those, and cap the iterations.
    if !closed.iter().all(|v| v.is_finite()) {
        return Err(DareError::NoConvergence);
    }
    let schur = Schur::try_new(closed, f64::EPSILON, MAX_SCHUR_ITERATIONS)
        .ok_or(DareError::NoConvergence)?;
    Ok(schur
        .complex_eigenvalues()
        .iter()
        .map(|l| l.norm())
        .fold(0.0, f64::max))
}
