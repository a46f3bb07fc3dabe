//! The reference solver (S32, `qp_solver = "clarabel"`): the same QP through the interior-point
//! solver of the `clarabel` crate, in its form
//!
//! ```text
//! minimise ½ xᵀ P x + qᵀ x   s.t.   A x + s = b,  s ∈ NonnegativeCone(m)
//! ```
//!
//! with P = H (its upper triangle, compressed sparse columns), q = f, A = C, b = d. Clarabel's
//! dual variable z ≥ 0 is the multiplier λ of [`super`]'s Lagrangian. It has no warm start: the
//! guessed active set is ignored. Each solve builds clarabel's solver anew, so it allocates; it
//! is the reference the active-set solver is tested against, not a control-path solver.

use super::problem::{QpProblem, QpSolution};
use super::{QpError, QpSolver, QpStatus};
use ::clarabel::algebra::CscMatrix;
use ::clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

/// Termination tolerances handed to clarabel (gap and feasibility, absolute and relative):
/// four orders tighter than its defaults (1e-8), so that its x is a reference to 1e-6.
const TOLERANCE: f64 = 1e-12;

/// The clarabel wrapper: settings and the last solution.
#[derive(Debug, Clone, PartialEq)]
pub struct ClarabelSolver {
    n_max: usize,
    m_max: usize,
    max_iterations: usize,
    solution: QpSolution,
}

impl ClarabelSolver {
    /// A solver for up to `n_max` variables and `m_max` rows, with at most `max_iterations`
    /// (≥ 1) interior-point iterations.
    ///
    /// # Errors
    /// [`QpError::Empty`] for `n_max` = 0 or `max_iterations` = 0.
    pub fn new(n_max: usize, m_max: usize, max_iterations: usize) -> Result<Self, QpError> {
        if n_max == 0 || max_iterations == 0 {
            return Err(QpError::Empty);
        }
        Ok(Self {
            n_max,
            m_max,
            max_iterations,
            solution: QpSolution::new(n_max, m_max),
        })
    }

    /// The last solution.
    pub fn solution(&self) -> &QpSolution {
        &self.solution
    }
}

/// The upper triangle of H (n × n) in compressed sparse columns, zeros left out.
fn upper_triangle(p: &QpProblem) -> CscMatrix<f64> {
    let n = p.n();
    let (mut colptr, mut rowval, mut nzval) = (Vec::with_capacity(n + 1), Vec::new(), Vec::new());
    colptr.push(0);
    for j in 0..n {
        for i in 0..=j {
            let v = p.hessian(i, j);
            if v != 0.0 {
                rowval.push(i);
                nzval.push(v);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(n, n, colptr, rowval, nzval)
}

/// C (m × n) in compressed sparse columns, zeros left out.
fn constraint_matrix(p: &QpProblem) -> CscMatrix<f64> {
    let (n, m) = (p.n(), p.m());
    let (mut colptr, mut rowval, mut nzval) = (Vec::with_capacity(n + 1), Vec::new(), Vec::new());
    colptr.push(0);
    for j in 0..n {
        for i in 0..m {
            let v = p.row(i)[j];
            if v != 0.0 {
                rowval.push(i);
                nzval.push(v);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(m, n, colptr, rowval, nzval)
}

impl QpSolver for ClarabelSolver {
    fn solve(
        &mut self,
        problem: &QpProblem,
        _warm_start: &[usize],
    ) -> Result<&QpSolution, QpError> {
        let (n, m) = (problem.n(), problem.m());
        if n > self.n_max || m > self.m_max {
            return Err(QpError::TooLarge {
                n,
                m,
                n_max: self.n_max,
                m_max: self.m_max,
            });
        }
        problem.check_finite()?;
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(u32::try_from(self.max_iterations).unwrap_or(u32::MAX))
            .tol_gap_abs(TOLERANCE)
            .tol_gap_rel(TOLERANCE)
            .tol_feas(TOLERANCE)
            .build()
            .map_err(|e| QpError::Reference(e.to_string()))?;
        let cones = [SupportedConeT::NonnegativeConeT(m)];
        let mut solver = DefaultSolver::new(
            &upper_triangle(problem),
            problem.linear(),
            &constraint_matrix(problem),
            problem.bound(),
            &cones,
            settings,
        )
        .map_err(|e| QpError::Reference(e.to_string()))?;
        solver.solve();
        let out = &solver.solution;
        let status = match out.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => QpStatus::Optimal,
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                QpStatus::Infeasible
            }
            SolverStatus::MaxIterations | SolverStatus::MaxTime => QpStatus::IterationLimit,
            other => return Err(QpError::Reference(format!("{other:?}"))),
        };
        if status == QpStatus::Optimal && !out.x.iter().all(|v| v.is_finite()) {
            return Err(QpError::NonFinite("solution"));
        }
        let s = &mut self.solution;
        s.n = n;
        s.m = m;
        // A certificate of infeasibility is no point: report x = 0 then, never a non-finite one.
        for (dst, v) in s.x[..n].iter_mut().zip(&out.x) {
            *dst = if v.is_finite() && status != QpStatus::Infeasible {
                *v
            } else {
                0.0
            };
        }
        s.active_len = 0;
        for i in 0..m {
            let (z, slack) = (out.z[i], out.s[i]);
            s.lambda[i] = if z.is_finite() { z.max(0.0) } else { 0.0 };
            // At an interior-point solution an active row has z ≫ s, an inactive one s ≫ z.
            if z > slack && s.active_len < s.active.len() {
                s.active[s.active_len] = i;
                s.active_len += 1;
            }
        }
        s.status = status;
        s.iterations = out.iterations as usize;
        Ok(&self.solution)
    }

    fn solution(&self) -> &QpSolution {
        &self.solution
    }
}
