//! Dense strictly convex quadratic programs with linear inequality constraints,
//!
//! ```text
//! minimise  ½ xᵀ H x + fᵀ x   subject to  C x ≤ d,     H = Hᵀ ≻ 0,
//! ```
//!
//! and two solvers behind one interface ([`QpSolver`]): the dense dual active-set method of
//! Goldfarb & Idnani ([`ActiveSetSolver`], (S32), written for a few dozen variables and a
//! hundred or so rows, allocation-free per solve, warm-started from a guessed active set) and the
//! interior-point solver of the `clarabel` crate ([`ClarabelSolver`], the reference). The module
//! knows nothing of quadrotors: H, f, C, d in; x, multipliers, active set and a status out.
//!
//! The multipliers λ ≥ 0 are those of the Lagrangian ½ xᵀHx + fᵀx + λᵀ(Cx − d): at a solution
//! H x + f + Cᵀ λ = 0, C x ≤ d, λ ≥ 0 and λᵢ (dᵢ − Cᵢ x) = 0 ([`kkt::residuals`]).
//!
//! A solve that stops early is not an error but a [`QpStatus`] (after Clarabel's status values);
//! errors ([`QpError`]) are reserved for bad data: a size beyond the workspace, a non-finite
//! entry, an H that is not positive definite.
//!
//! ## Example
//!
//! minimise ½ (x₁² + x₂²) − x₁ − x₂ subject to x₁ + x₂ ≤ 1: the unconstrained minimum (1, 1)
//! breaks the row, so the solution is its projection (½, ½) with multiplier λ = ½
//! (H x + f + Cᵀ λ = ½ − 1 + ½ = 0).
//!
//! ```
//! use quadctl::qp::{ActiveSetSolver, QpProblem, QpSolver, QpStatus};
//!
//! let mut problem = QpProblem::new(2, 1)?;
//! problem.set_hessian(0, 0, 1.0);
//! problem.set_hessian(1, 1, 1.0);
//! problem.linear_mut().copy_from_slice(&[-1.0, -1.0]);
//! problem.set_row(0, &[1.0, 1.0], 1.0);
//!
//! let mut solver = ActiveSetSolver::new(2, 1, 10)?;
//! let solution = solver.solve(&problem, &[])?;
//! assert_eq!(solution.status(), QpStatus::Optimal);
//! assert!((solution.x()[0] - 0.5).abs() < 1e-12 && (solution.x()[1] - 0.5).abs() < 1e-12);
//! assert!((solution.multipliers()[0] - 0.5).abs() < 1e-12);
//! assert_eq!(solution.active(), &[0]);
//! # Ok::<(), quadctl::qp::QpError>(())
//! ```

pub mod active_set;
pub mod clarabel;
pub mod kkt;
mod problem;

pub use active_set::ActiveSetSolver;
pub use clarabel::ClarabelSolver;
pub use problem::{QpProblem, QpSolution};

use thiserror::Error;

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum QpStatus {
    /// The KKT conditions hold (to the solver's tolerances).
    #[default]
    Optimal,
    /// The iteration cap was reached; the solution holds the solver's last iterate.
    IterationLimit,
    /// The constraint set is empty (a certificate was found); the solution holds the last
    /// iterate and must not be used as a command.
    Infeasible,
}

/// Bad data handed to a solver (never a solve that merely stopped early: see [`QpStatus`]).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum QpError {
    /// A problem larger than the workspace it was given to.
    #[error(
        "QP of {n} variables and {m} rows exceeds the workspace ({n_max} variables, {m_max} rows)"
    )]
    TooLarge {
        /// Variables asked for.
        n: usize,
        /// Rows asked for.
        m: usize,
        /// Variables the workspace holds.
        n_max: usize,
        /// Rows the workspace holds.
        m_max: usize,
    },
    /// A problem without variables.
    #[error("QP without variables")]
    Empty,
    /// H, f, C or d holds a NaN or an infinity.
    #[error("non-finite entry in the QP's {0}")]
    NonFinite(&'static str),
    /// The Cholesky factorisation of H met a non-positive pivot.
    #[error("the QP's Hessian is not positive definite")]
    NotPositiveDefinite,
    /// The reference solver failed for a reason other than infeasibility or its iteration cap.
    #[error("the reference QP solver failed: {0}")]
    Reference(String),
}

/// A QP solver: solves the problem held in a [`QpProblem`], starting from the guessed active
/// set `warm_start` (row indices; may be empty, may hold rows that are not active at the
/// solution, dependent rows, duplicates or indices ≥ m: each solver decides what it uses).
///
/// A solver can be held as a `Box<dyn QpSolver>` (chosen at run time, as the constrained
/// E-SSPC's `qp_solver` does); such a box can be cloned, and compared with
/// [`SolverObject::equals`] (every `Clone + PartialEq` solver has both).
pub trait QpSolver: SolverObject + std::fmt::Debug + Send {
    /// Solves `problem`.
    ///
    /// # Errors
    /// [`QpError`] for bad data (size, non-finite entries, H not positive definite). A solve
    /// that stops early returns `Ok` with [`QpStatus::IterationLimit`] or
    /// [`QpStatus::Infeasible`] in the solution.
    fn solve(&mut self, problem: &QpProblem, warm_start: &[usize]) -> Result<&QpSolution, QpError>;

    /// The solution of the last solve (no variables and no rows before the first).
    fn solution(&self) -> &QpSolution;
}

/// Copies and comparisons of a solver behind `dyn QpSolver`; implemented for every solver that
/// is `Clone + PartialEq` (there is nothing to write by hand).
pub trait SolverObject {
    /// A boxed copy.
    fn clone_boxed(&self) -> Box<dyn QpSolver>;
    /// The solver as [`Any`](std::any::Any), to compare it with one of the same type.
    fn as_any(&self) -> &dyn std::any::Any;
    /// Whether `other` is a solver of the same type, equal to this one.
    fn equals(&self, other: &dyn QpSolver) -> bool;
}

impl<T: QpSolver + Clone + PartialEq + 'static> SolverObject for T {
    fn clone_boxed(&self) -> Box<dyn QpSolver> {
        Box::new(self.clone())
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }

    fn equals(&self, other: &dyn QpSolver) -> bool {
        other.as_any().downcast_ref::<T>() == Some(self)
    }
}

impl Clone for Box<dyn QpSolver> {
    fn clone(&self) -> Self {
        self.clone_boxed()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boxed_solvers_clone_and_compare_by_type_and_state() {
        let mut p = QpProblem::new(2, 1).unwrap();
        p.set_hessian(0, 0, 1.0);
        p.set_hessian(1, 1, 1.0);
        p.linear_mut().copy_from_slice(&[-1.0, -1.0]);
        p.set_row(0, &[1.0, 1.0], 1.0);
        let fresh: Box<dyn QpSolver> = Box::new(ActiveSetSolver::new(2, 1, 10).unwrap());
        let mut solved = fresh.clone();
        assert!(solved.equals(fresh.as_ref()));
        let x = solved.solve(&p, &[]).unwrap().x().to_vec();
        assert!(!solved.equals(fresh.as_ref()), "a solve changes the state");
        assert_eq!(solved.solution().x(), &x[..]);
        assert_eq!(solved.solution().active(), &[0]);
        let copy = solved.clone();
        assert!(copy.equals(solved.as_ref()) && copy.solution() == solved.solution());
        // Another type is never equal, even with the same sizes and nothing solved.
        let other: Box<dyn QpSolver> = Box::new(ClarabelSolver::new(2, 1, 10).unwrap());
        assert!(!other.equals(fresh.as_ref()) && !fresh.equals(other.as_ref()));
        let mut other = other;
        other.solve(&p, &[]).unwrap();
        assert!((other.solution().x()[0] - x[0]).abs() < 1e-6);
    }
}
