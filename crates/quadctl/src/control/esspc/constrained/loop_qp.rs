//! The QP of one loop (S30–S32): its problem, its solver, the warm start and the tally. The
//! controller (`Constrained`) fills the rows; `LoopQp::solve` solves, handles an
//! empty set (rate rows dropped, re-solved), counts, and shifts the active set one move for the
//! next sample.

use super::settings::ConstraintSettings;
use super::statistics::Tally;
use crate::error::ControlError;
use crate::qp::{QpError, QpProblem, QpSolver, QpStatus};
use std::time::Instant;

/// The QP of one loop: problem, solver, warm start and tally. Rows: `moves × per_move` magnitude
/// rows, then `moves × per_move_rate` rate rows.
#[derive(Debug, Clone)]
pub(super) struct LoopQp {
    /// H, f, C, d of the sample (the controller fills them).
    pub(super) problem: QpProblem,
    /// Built once for the loop's sizes (S32); never per sample.
    solver: Box<dyn QpSolver>,
    /// The next sample's warm start.
    pub(super) warm: Vec<usize>,
    /// Moves Nu of the loop.
    pub(super) moves: usize,
    /// Magnitude rows per move.
    pub(super) per_move: usize,
    per_move_rate: usize,
    /// Iterations and events since the last reset.
    pub(super) tally: Tally,
    /// Start from the shifted active set (true, S32) or cold (for study).
    pub(super) warm_start: bool,
}

impl PartialEq for LoopQp {
    fn eq(&self, o: &Self) -> bool {
        // Every field, so that a new one cannot be forgotten.
        let Self {
            problem,
            solver,
            warm,
            moves,
            per_move,
            per_move_rate,
            tally,
            warm_start,
        } = self;
        solver.equals(o.solver.as_ref())
            && (
                problem,
                warm,
                moves,
                per_move,
                per_move_rate,
                tally,
                warm_start,
            ) == (
                &o.problem,
                &o.warm,
                &o.moves,
                &o.per_move,
                &o.per_move_rate,
                &o.tally,
                &o.warm_start,
            )
    }
}

/// The first move(s) of a solve and whether a magnitude row of move 0 is active.
pub(super) struct FirstMove {
    /// ũ of move 0 of each axis.
    pub(super) x: [f64; 2],
    /// A magnitude row of move 0 is active.
    pub(super) at_limit: bool,
}

impl LoopQp {
    /// The QP of a loop of `n` variables over `moves` moves, with `per_move` magnitude and
    /// `per_move_rate` rate rows per move, and its solver.
    pub(super) fn new(
        settings: &ConstraintSettings,
        n: usize,
        moves: usize,
        per_move: usize,
        per_move_rate: usize,
    ) -> Result<Self, QpError> {
        let m_max = moves * (per_move + per_move_rate);
        let cap = settings.qp_max_iterations();
        Ok(Self {
            problem: QpProblem::new(n, m_max)?,
            solver: settings.qp_solver().solver(n, m_max, cap)?,
            warm: Vec::with_capacity(2 * m_max),
            moves,
            per_move,
            per_move_rate,
            // Iterations can exceed the cap by the warm-start rows dropped (≤ n) and a re-solve.
            tally: Tally::new(2 * (cap + n) + 2),
            warm_start: true,
        })
    }

    /// Rows of the magnitude limits (the rate rows follow them).
    pub(super) fn magnitude_rows(&self) -> usize {
        self.moves * self.per_move
    }

    /// A cleared row `i` to fill.
    pub(super) fn row(&mut self, i: usize) -> &mut [f64] {
        let r = self.problem.row_mut(i);
        r.iter_mut().for_each(|v| *v = 0.0);
        r
    }

    /// Solves with the rows filled (the rate rows used if `rates`), handles an empty set,
    /// tallies and prepares the next warm start. `offsets` are the variable indices of move 0
    /// of each axis.
    pub(super) fn solve(
        &mut self,
        rates: bool,
        offsets: [usize; 2],
        controller: &'static str,
    ) -> Result<FirstMove, ControlError> {
        let magnitude = self.magnitude_rows();
        let all = if rates {
            magnitude + self.moves * self.per_move_rate
        } else {
            magnitude
        };
        self.problem
            .set_rows(all)
            .map_err(|e| qp_error(e, controller))?;
        let started = Instant::now();
        let first = self
            .solver
            .solve(&self.problem, &self.warm)
            .map_err(|e| qp_error(e, controller))?;
        let (mut status, mut iterations) = (first.status(), first.iterations());
        if status == QpStatus::Infeasible && rates {
            self.tally.infeasible += 1;
            self.problem
                .set_rows(magnitude)
                .map_err(|e| qp_error(e, controller))?;
            let again = self
                .solver
                .solve(&self.problem, &self.warm)
                .map_err(|e| qp_error(e, controller))?;
            status = again.status();
            iterations += again.iterations();
        }
        self.tally.record_time(started.elapsed().as_secs_f64());
        match status {
            QpStatus::Optimal => {}
            QpStatus::IterationLimit => self.tally.limit += 1,
            // The magnitude rows alone always admit ũ = −(reference input) (thrust: any U1 in
            // the range; tilt: ū = 0); count it should rounding ever say otherwise, and let the
            // (S19) guard act on the finite last iterate.
            QpStatus::Infeasible => self.tally.infeasible += 1,
        }
        let solution = self.solver.solution();
        let active = solution.active();
        self.tally.record(iterations, !active.is_empty());
        let at_limit = active.iter().any(|&r| r < self.per_move);
        // The next warm start: this active set shifted one move.
        self.warm.clear();
        let guess = if self.warm_start { active } else { &[] };
        for &r in guess {
            let (base, per, local) = if r < magnitude {
                (0, self.per_move, r)
            } else {
                (magnitude, self.per_move_rate, r - magnitude)
            };
            let (j, k) = (local / per, local % per);
            if j >= 1 {
                self.warm.push(base + (j - 1) * per + k);
            }
            if j + 1 == self.moves {
                self.warm.push(base + j * per + k);
            }
        }
        let x = solution.x();
        Ok(FirstMove {
            x: [x[offsets[0]], x[offsets[1]]],
            at_limit,
        })
    }

    /// Forgets the warm start and the tally.
    pub(super) fn reset(&mut self) {
        self.warm.clear();
        self.tally.clear();
    }
}

/// A solver error as the controller's error.
pub(super) fn qp_error(e: QpError, controller: &'static str) -> ControlError {
    match e {
        QpError::NotPositiveDefinite => ControlError::NotPositiveDefinite {
            controller,
            what: "QP Hessian",
        },
        QpError::NonFinite(_) => ControlError::NonFiniteOutput {
            controller,
            what: "QP data or solution",
        },
        _ => ControlError::NonFiniteOutput {
            controller,
            what: "QP solve",
        },
    }
}

/// Rows that hold always (0 ≤ 1): the rate rows of move 0 when no command was sent yet.
pub(super) fn void_rows(p: &mut QpProblem, rows: [usize; 2]) {
    for r in rows {
        p.row_mut(r).iter_mut().for_each(|v| *v = 0.0);
        p.bound_mut()[r] = 1.0;
    }
}
