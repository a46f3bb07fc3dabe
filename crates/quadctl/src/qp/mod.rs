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
pub trait QpSolver {
    /// Solves `problem`.
    ///
    /// # Errors
    /// [`QpError`] for bad data (size, non-finite entries, H not positive definite). A solve
    /// that stops early returns `Ok` with [`QpStatus::IterationLimit`] or
    /// [`QpStatus::Infeasible`] in the solution.
    fn solve(&mut self, problem: &QpProblem, warm_start: &[usize]) -> Result<&QpSolution, QpError>;
}
