//! The KKT conditions of `minimise ½ xᵀHx + fᵀx s.t. Cx ≤ d` at a point (x, λ), as residuals
//! (max-norms), to check any solver's answer (allocates; not for the control path):
//!
//! ```text
//! stationarity     ‖H x + f + Cᵀ λ‖∞
//! primal           max(0, maxᵢ (Cᵢ x − dᵢ))
//! dual             max(0, maxᵢ (−λᵢ))
//! complementarity  maxᵢ |λᵢ (dᵢ − Cᵢ x)|
//! ```

use super::QpProblem;

/// The four KKT residuals of (x, λ) (all ≥ 0; all 0 at an exact solution).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct KktResiduals {
    /// ‖H x + f + Cᵀ λ‖∞.
    pub stationarity: f64,
    /// Largest violation of C x ≤ d.
    pub primal: f64,
    /// Largest negative multiplier, as a positive number.
    pub dual: f64,
    /// Largest |λᵢ · slackᵢ|.
    pub complementarity: f64,
}

impl KktResiduals {
    /// The largest of the four.
    pub fn max(&self) -> f64 {
        self.stationarity
            .max(self.primal)
            .max(self.dual)
            .max(self.complementarity)
    }
}

/// The residuals of `x` (length n) and `lambda` (length m) for `problem`. Slices shorter than
/// the problem's sizes make every residual infinite.
pub fn residuals(problem: &QpProblem, x: &[f64], lambda: &[f64]) -> KktResiduals {
    let (n, m) = (problem.n(), problem.m());
    if x.len() < n || lambda.len() < m {
        return KktResiduals {
            stationarity: f64::INFINITY,
            primal: f64::INFINITY,
            dual: f64::INFINITY,
            complementarity: f64::INFINITY,
        };
    }
    let mut out = KktResiduals::default();
    // A check, not a control step: it may allocate.
    let mut grad = vec![0.0; n];
    for (i, g) in grad.iter_mut().enumerate() {
        *g = problem.linear()[i]
            + x[..n]
                .iter()
                .enumerate()
                .map(|(j, xj)| problem.hessian(i, j) * xj)
                .sum::<f64>();
    }
    for (r, &l) in lambda[..m].iter().enumerate() {
        let row = problem.row(r);
        let slack = problem.bound()[r] - row.iter().zip(x).map(|(a, b)| a * b).sum::<f64>();
        out.primal = out.primal.max(-slack);
        out.dual = out.dual.max(-l);
        out.complementarity = out.complementarity.max((l * slack).abs());
        for (g, c) in grad.iter_mut().zip(row) {
            *g += c * l;
        }
    }
    out.stationarity = grad.iter().fold(0.0, |a, g| a.max(g.abs()));
    out
}
