//! The constrained E-SSPC (S30–S32): at each outer sample the height and the x–y moves are the
//! minimisers of the condensed QP (S30) built from the same F, G, Q̄, R̄ as the unconstrained
//! solve (S17), subject to the limits of (S31) on the **absolute** inputs, with the reference
//! inputs of (S12) held at their value at k over the horizon:
//!
//! ```text
//! height (Nu_z variables ũ_z(j)):   U1_min ≤ U1r + ũ_z(j) ≤ U1_max
//!                                   |U1(j) − U1(j−1)| ≤ Δt · thrust_rate_max_n_s      (optional)
//! x–y (2 Nu_xy variables, all ũ_x(j) then all ũ_y(j)):
//!                                   a_mᵀ (ū_r + ũ_xy(j)) ≤ sin(tilt_max) cos(π/n),
//!                                   a_m = (cos 2πm/n, sin 2πm/n), m = 0 … n − 1 (n = tilt_faces)
//!                                   |ū_i(j) − ū_i(j−1)| ≤ Δt · tilt_rate_max_s        (optional)
//! ```
//!
//! with U1(−1), ū(−1) the commands sent at the previous sample (the rows of move 0 are void at the
//! first sample after a reset). Rows are laid out move by move, the rate rows after all the
//! magnitude rows, so that dropping the rate rows is dropping the trailing rows.
//!
//! If the set is empty, the rate rows are dropped and the QP re-solved with the magnitude rows
//! alone (never empty: ũ = −(reference) is inside), and the event is counted. The active set of
//! each solve, shifted one move (a row of move j becomes the same row of move j − 1; the last
//! move's rows are kept as well, since the input is held beyond Nu), is the next sample's warm
//! start. The solver's safeguards (S32) decide what of the guess is used.
//!
//! The (S19) clamp and tilt scaling stay as the last guard after the QP; with the inscribed
//! polygon and the thrust rows they act only at rounding level, or after a solve that hit the
//! iteration cap.

use super::axis::AxisMpc;
use crate::control::CommandLimits;
use crate::error::{check, ConfigError, ControlError, Rule};
use crate::qp::{
    ActiveSetSolver, ClarabelSolver, QpError, QpProblem, QpSolution, QpSolver, QpStatus,
};
use nalgebra::Vector2;
use std::time::Instant;

/// Default number of faces of the tilt polygon (S31).
pub const DEFAULT_TILT_FACES: usize = 8;
/// Fewest faces accepted (a square).
pub const MIN_TILT_FACES: usize = 4;
/// Most faces accepted.
pub const MAX_TILT_FACES: usize = 64;
/// Default iteration cap of the QP solver (S32).
pub const DEFAULT_QP_MAX_ITERATIONS: usize = 50;
/// Largest iteration cap accepted (bounds the statistics' histogram).
pub const MAX_QP_ITERATIONS: usize = 10_000;

/// `controller.esspc.constraints`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Constraints {
    /// The unconstrained minimiser (S17) and the clamp (S19) (the paper).
    #[default]
    None,
    /// The condensed QP (S30–S31).
    Qp,
}

crate::error::word_enum!(Constraints {
    None = "none",
    Qp = "qp",
});

/// `controller.esspc.qp_solver` (S32).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum QpSolverKind {
    /// The dense dual active-set method (Goldfarb–Idnani), warm-started.
    #[default]
    ActiveSet,
    /// The `clarabel` interior-point solver (the reference; allocates per solve).
    Clarabel,
}

crate::error::word_enum!(QpSolverKind {
    ActiveSet = "active-set",
    Clarabel = "clarabel",
});

/// The constraint settings of the E-SSPC (S30–S32), validated by [`Self::validate`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct ConstraintSettings {
    /// `none` (S17 + clamp) or `qp` (S30).
    pub constraints: Constraints,
    /// Which solver (S32).
    pub qp_solver: QpSolverKind,
    /// Faces of the tilt polygon, 4–64 (S31).
    pub tilt_faces: usize,
    /// Largest thrust rate |ΔU1|/Δt [N/s]; `None`: no rate rows.
    pub thrust_rate_max_n_s: Option<f64>,
    /// Largest rate of each component of ū, |Δū_i|/Δt [1/s]; `None`: no rate rows.
    pub tilt_rate_max_s: Option<f64>,
    /// Iteration cap of the solver, ≥ 1 (S32).
    pub qp_max_iterations: usize,
}

impl Default for ConstraintSettings {
    /// `none`, active-set, 8 faces, no rate limits, 50 iterations.
    fn default() -> Self {
        Self {
            constraints: Constraints::None,
            qp_solver: QpSolverKind::ActiveSet,
            tilt_faces: DEFAULT_TILT_FACES,
            thrust_rate_max_n_s: None,
            tilt_rate_max_s: None,
            qp_max_iterations: DEFAULT_QP_MAX_ITERATIONS,
        }
    }
}

impl ConstraintSettings {
    /// Checks every setting (keys `controller.esspc.*`).
    ///
    /// # Errors
    /// `tilt_faces` outside 4–64, a negative or non-finite rate limit, `qp_max_iterations`
    /// outside 1–10 000.
    pub fn validate(&self) -> Result<(), ConfigError> {
        check::count_in(
            "controller.esspc.tilt_faces",
            self.tilt_faces,
            MIN_TILT_FACES,
            MAX_TILT_FACES,
            "the most faces supported",
        )?;
        if let Some(v) = self.thrust_rate_max_n_s {
            check::non_negative("controller.esspc.thrust_rate_max_n_s", v)?;
        }
        if let Some(v) = self.tilt_rate_max_s {
            check::non_negative("controller.esspc.tilt_rate_max_s", v)?;
        }
        check::count_in(
            "controller.esspc.qp_max_iterations",
            self.qp_max_iterations,
            1,
            MAX_QP_ITERATIONS,
            "the largest cap supported",
        )?;
        Ok(())
    }
}

/// QP statistics of one loop since the last reset (`docs/constrained.md` §3).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct QpLoopStats {
    /// QPs solved (one per outer sample).
    pub samples: u64,
    /// Median solver iterations per sample (nearest rank; both solves when the rate rows were
    /// dropped).
    pub iterations_median: usize,
    /// 99th percentile of the iterations (nearest rank).
    pub iterations_p99: usize,
    /// Most iterations at one sample.
    pub iterations_max: usize,
    /// Mean iterations per sample.
    pub iterations_mean: f64,
    /// Median iterations over the samples whose solution has at least one active row (nearest
    /// rank; 0 if there is none): where warm starting can pay, since a sample with no active
    /// row and no guess takes 0 iterations either way.
    pub iterations_median_active: usize,
    /// Share of samples whose solution has at least one active row.
    pub active_fraction: f64,
    /// Samples whose full set was empty (rate rows dropped and re-solved).
    pub infeasible_count: u64,
    /// Samples whose solve stopped at the iteration cap.
    pub iteration_limit_count: u64,
    /// Wall-clock time of one sample's solve(s) [µs]: median and 99th percentile, to 1 %
    /// (geometric centre of a logarithmic bin); not reproducible from run to run.
    pub solve_time_us: SolveTime,
}

/// Median and 99th percentile of the measured solve times of one loop [µs].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SolveTime {
    /// Median [µs].
    pub median: f64,
    /// 99th percentile [µs].
    pub p99: f64,
}

/// QP statistics of both loops.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct QpStats {
    /// The height loop.
    pub height: QpLoopStats,
    /// The x–y loop.
    pub xy: QpLoopStats,
}

/// The iteration counts of one loop in `metrics.json` (`docs/constrained.md` §3).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct QpIterations {
    /// Median per sample (nearest rank).
    pub median: usize,
    /// 99th percentile (nearest rank).
    pub p99: usize,
    /// Most at one sample.
    pub max: usize,
    /// Median over the samples with an active row (0 if none).
    pub median_active: usize,
    /// Mean per sample.
    pub mean: f64,
}

/// One loop's entry of `qp` in `metrics.json` (`docs/constrained.md` §3): reproducible, no times.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct QpLoopMetrics {
    /// QPs solved.
    pub samples: u64,
    /// Iterations per sample.
    pub iterations: QpIterations,
    /// Share of samples with at least one active row.
    pub active_fraction: f64,
    /// Samples whose full set was empty (rate rows dropped).
    pub qp_infeasible_count: u64,
    /// Samples whose solve stopped at the iteration cap.
    pub qp_iteration_limit_count: u64,
}

/// `qp` in `metrics.json`: both loops.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct QpMetrics {
    /// The height loop.
    pub height: QpLoopMetrics,
    /// The x–y loop.
    pub xy: QpLoopMetrics,
}

/// `qp_solve_time_us` in `timing.json`: both loops' measured solve times [µs].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct QpSolveTimes {
    /// The height loop.
    pub height: SolveTime,
    /// The x–y loop.
    pub xy: SolveTime,
}

impl QpLoopStats {
    /// The reproducible part, as written to `metrics.json`.
    pub fn metrics(&self) -> QpLoopMetrics {
        QpLoopMetrics {
            samples: self.samples,
            iterations: QpIterations {
                median: self.iterations_median,
                p99: self.iterations_p99,
                max: self.iterations_max,
                median_active: self.iterations_median_active,
                mean: self.iterations_mean,
            },
            active_fraction: self.active_fraction,
            qp_infeasible_count: self.infeasible_count,
            qp_iteration_limit_count: self.iteration_limit_count,
        }
    }
}

impl QpStats {
    /// `qp` of `metrics.json` (reproducible bit for bit).
    pub fn metrics(&self) -> QpMetrics {
        QpMetrics {
            height: self.height.metrics(),
            xy: self.xy.metrics(),
        }
    }

    /// `qp_solve_time_us` of `timing.json` (wall clock, not reproducible).
    pub fn solve_times(&self) -> QpSolveTimes {
        QpSolveTimes {
            height: self.height.solve_time_us,
            xy: self.xy.solve_time_us,
        }
    }
}

/// What the QPs of the last sample commanded, before the (S19) guard.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QpCommand {
    /// U1r + ũ_z*(0) [N].
    pub thrust: f64,
    /// ū_r + ũ_xy*(0) [–].
    pub u_bar: Vector2<f64>,
}

/// One loop's QP as last solved, and the warm start prepared for the next sample (for
/// analysis, tests and benchmarks: the problem can be handed to any [`QpSolver`]).
#[derive(Debug, Clone, Copy)]
pub struct QpSnapshot<'a> {
    /// H, f, C, d of the last solve (the rows in use: rate rows dropped if they were).
    pub problem: &'a QpProblem,
    /// The last solution's active set shifted one move: the next sample's warm start.
    pub next_warm_start: &'a [usize],
}

/// The solver of a loop (boxed: the workspaces differ in size; built once, never per sample).
#[derive(Debug, Clone, PartialEq)]
enum Backend {
    ActiveSet(Box<ActiveSetSolver>),
    Clarabel(ClarabelSolver),
}

impl Backend {
    fn new(kind: QpSolverKind, n: usize, m: usize, cap: usize) -> Result<Self, QpError> {
        Ok(match kind {
            QpSolverKind::ActiveSet => Self::ActiveSet(Box::new(ActiveSetSolver::new(n, m, cap)?)),
            QpSolverKind::Clarabel => Self::Clarabel(ClarabelSolver::new(n, m, cap)?),
        })
    }

    fn solve(&mut self, p: &QpProblem, warm: &[usize]) -> Result<&QpSolution, QpError> {
        match self {
            Self::ActiveSet(s) => s.solve(p, warm),
            Self::Clarabel(s) => s.solve(p, warm),
        }
    }
}

/// Iteration counts and events of one loop, in storage allocated once.
#[derive(Debug, Clone, PartialEq)]
struct Tally {
    /// counts[i]: samples that took i iterations (the last bin collects the rest).
    counts: Vec<u64>,
    /// The same over the samples with an active row.
    active_counts: Vec<u64>,
    /// Solve times, in logarithmic bins ([`TIME_BIN_START_NS`], ratio [`TIME_BIN_RATIO`]).
    times: Vec<u64>,
    samples: u64,
    total: u64,
    active: u64,
    infeasible: u64,
    limit: u64,
    max: usize,
}

impl Tally {
    fn new(bins: usize) -> Self {
        Self {
            counts: vec![0; bins],
            active_counts: vec![0; bins],
            times: vec![0; TIME_BINS],
            samples: 0,
            total: 0,
            active: 0,
            infeasible: 0,
            limit: 0,
            max: 0,
        }
    }

    fn clear(&mut self) {
        for c in [&mut self.counts, &mut self.active_counts, &mut self.times] {
            c.iter_mut().for_each(|c| *c = 0);
        }
        (
            self.samples,
            self.active,
            self.infeasible,
            self.limit,
            self.max,
        ) = (0, 0, 0, 0, 0);
    }

    fn record(&mut self, iterations: usize, active: bool) {
        let bin = iterations.min(self.counts.len() - 1);
        self.counts[bin] += 1;
        if active {
            self.active_counts[bin] += 1;
        }
        self.samples += 1;
        self.total += iterations as u64;
        self.active += u64::from(active);
        self.max = self.max.max(iterations);
    }

    /// A solve time [s].
    fn record_time(&mut self, seconds: f64) {
        let bin = (seconds * 1e9 / TIME_BIN_START_NS).ln() / TIME_BIN_RATIO.ln();
        // Below the first bin (or NaN) → 0; beyond the last → the last.
        let bin = if bin >= 0.0 { bin as usize } else { 0 };
        self.times[bin.min(TIME_BINS - 1)] += 1;
    }

    /// Nearest-rank percentile of the iterations: the smallest count c with #(≤ c) ≥ ⌈q N⌉.
    fn percentile(&self, q: f64) -> usize {
        percentile_bin(&self.counts, q).map_or(0, |i| i.min(self.max))
    }

    /// The solve times' percentile [µs]: the geometric centre of the nearest-rank bin.
    fn time_percentile(&self, q: f64) -> f64 {
        percentile_bin(&self.times, q).map_or(0.0, |i| {
            TIME_BIN_START_NS * TIME_BIN_RATIO.powf(i as f64 + 0.5) * 1e-3
        })
    }

    fn stats(&self) -> QpLoopStats {
        QpLoopStats {
            samples: self.samples,
            iterations_median: self.percentile(0.5),
            iterations_p99: self.percentile(0.99),
            iterations_max: self.max,
            iterations_median_active: percentile_bin(&self.active_counts, 0.5)
                .map_or(0, |i| i.min(self.max)),
            iterations_mean: if self.samples == 0 {
                0.0
            } else {
                self.total as f64 / self.samples as f64
            },
            active_fraction: if self.samples == 0 {
                0.0
            } else {
                self.active as f64 / self.samples as f64
            },
            infeasible_count: self.infeasible,
            iteration_limit_count: self.limit,
            solve_time_us: SolveTime {
                median: self.time_percentile(0.5),
                p99: self.time_percentile(0.99),
            },
        }
    }
}

/// Lower edge of the first solve-time bin [ns].
const TIME_BIN_START_NS: f64 = 10.0;
/// Ratio of consecutive solve-time bin edges (a bin's centre is within 1 % of its contents).
const TIME_BIN_RATIO: f64 = 1.02;
/// Solve-time bins: 10 ns to about 1 s.
const TIME_BINS: usize = 932;

/// Nearest-rank percentile of a histogram: the first bin i with #(bins ≤ i) ≥ ⌈q N⌉; `None`
/// for an empty histogram.
fn percentile_bin(counts: &[u64], q: f64) -> Option<usize> {
    let n: u64 = counts.iter().sum();
    if n == 0 {
        return None;
    }
    let rank = ((q * n as f64).ceil() as u64).max(1);
    let mut seen = 0;
    counts.iter().position(|c| {
        seen += c;
        seen >= rank
    })
}

/// The QP of one loop: problem, solver, warm start and tally. Rows: `moves × per_move` magnitude
/// rows, then `moves × per_move_rate` rate rows.
#[derive(Debug, Clone, PartialEq)]
struct LoopQp {
    problem: QpProblem,
    solver: Backend,
    warm: Vec<usize>,
    moves: usize,
    per_move: usize,
    per_move_rate: usize,
    tally: Tally,
    /// Start from the shifted active set (true, S32) or cold (for study).
    warm_start: bool,
}

/// The first move(s) of a solve and whether a magnitude row of move 0 is active.
struct FirstMove {
    x: [f64; 2],
    at_limit: bool,
}

impl LoopQp {
    fn new(
        settings: &ConstraintSettings,
        n: usize,
        moves: usize,
        per_move: usize,
        per_move_rate: usize,
    ) -> Result<Self, QpError> {
        let m_max = moves * (per_move + per_move_rate);
        let cap = settings.qp_max_iterations;
        Ok(Self {
            problem: QpProblem::new(n, m_max)?,
            solver: Backend::new(settings.qp_solver, n, m_max, cap)?,
            warm: Vec::with_capacity(2 * m_max),
            moves,
            per_move,
            per_move_rate,
            // Iterations can exceed the cap by the warm-start rows dropped (≤ n) and a re-solve.
            tally: Tally::new(2 * (cap + n) + 2),
            warm_start: true,
        })
    }

    fn magnitude_rows(&self) -> usize {
        self.moves * self.per_move
    }

    /// A cleared row `i` to fill.
    fn row(&mut self, i: usize) -> &mut [f64] {
        let r = self.problem.row_mut(i);
        r.iter_mut().for_each(|v| *v = 0.0);
        r
    }

    /// Solves with the rows filled (the rate rows used if `rates`), handles an empty set,
    /// tallies and prepares the next warm start. `offsets` are the variable indices of move 0
    /// of each axis.
    fn solve(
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
        let solution = match &self.solver {
            Backend::ActiveSet(s) => s.solution(),
            Backend::Clarabel(s) => s.solution(),
        };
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

    fn reset(&mut self) {
        self.warm.clear();
        self.tally.clear();
    }
}

fn qp_error(e: QpError, controller: &'static str) -> ControlError {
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

/// The constrained part of an E-SSPC: both loops' QPs and the commands of the previous sample.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Constrained {
    settings: ConstraintSettings,
    step: f64,
    height: LoopQp,
    xy: LoopQp,
    /// (cos, sin) of the face normals a_m.
    faces: Vec<[f64; 2]>,
    /// The commands sent at the previous sample (U1 [N], ū), for the rate rows.
    previous: Option<(f64, Vector2<f64>)>,
    last: Option<QpCommand>,
}

impl Constrained {
    /// The QPs for a height axis of `nu_z` moves and an x–y loop of `nu_xy` moves per axis.
    pub(crate) fn new(
        settings: &ConstraintSettings,
        step: f64,
        nu_z: usize,
        nu_xy: usize,
    ) -> Result<Self, ConfigError> {
        settings.validate()?;
        let faces = settings.tilt_faces;
        let to_config = |e: QpError| {
            ConfigError::new("controller.esspc.constraints", Rule::Other(e.to_string()))
        };
        let height = LoopQp::new(settings, nu_z, nu_z, 2, 2).map_err(to_config)?;
        let xy = LoopQp::new(settings, 2 * nu_xy, nu_xy, faces, 4).map_err(to_config)?;
        let faces = (0..faces)
            .map(|m| {
                let a = 2.0 * std::f64::consts::PI * m as f64 / faces as f64;
                [a.cos(), a.sin()]
            })
            .collect();
        Ok(Self {
            settings: settings.clone(),
            step,
            height,
            xy,
            faces,
            previous: None,
            last: None,
        })
    }

    pub(crate) fn settings(&self) -> &ConstraintSettings {
        &self.settings
    }

    /// The height move ũ_z*(0) of the QP for scale β, state `x`, reference thrust `u1r` [N];
    /// and whether a thrust row of move 0 is active.
    pub(crate) fn height_move(
        &mut self,
        axis: &AxisMpc,
        beta: f64,
        x: &[f64],
        u1r: f64,
        limits: &CommandLimits,
        controller: &'static str,
    ) -> Result<(f64, bool), ControlError> {
        let q = &mut self.height;
        let nu = q.moves;
        q.problem
            .set_size(nu, q.magnitude_rows())
            .map_err(|e| qp_error(e, controller))?;
        axis.fill_qp(beta, x, &mut q.problem, 0);
        for j in 0..nu {
            q.row(2 * j)[j] = 1.0;
            q.problem.bound_mut()[2 * j] = limits.thrust_max() - u1r;
            q.row(2 * j + 1)[j] = -1.0;
            q.problem.bound_mut()[2 * j + 1] = u1r - limits.thrust_min();
        }
        let rate = self.settings.thrust_rate_max_n_s;
        if let Some(rate) = rate {
            let delta = self.step * rate;
            let base = q.magnitude_rows();
            q.problem
                .set_rows(base + 2 * nu)
                .map_err(|e| qp_error(e, controller))?;
            for j in 0..nu {
                let (up, down) = (base + 2 * j, base + 2 * j + 1);
                q.row(up)[j] = 1.0;
                q.row(down)[j] = -1.0;
                let d = q.problem.bound_mut();
                if j == 0 {
                    match self.previous {
                        Some((u1, _)) => {
                            d[up] = delta + u1 - u1r;
                            d[down] = delta - u1 + u1r;
                        }
                        None => void_rows(&mut q.problem, [up, down]),
                    }
                } else {
                    d[up] = delta;
                    d[down] = delta;
                    q.problem.row_mut(up)[j - 1] = -1.0;
                    q.problem.row_mut(down)[j - 1] = 1.0;
                }
            }
        }
        let first = q.solve(rate.is_some(), [0, 0], controller)?;
        Ok((first.x[0], first.at_limit))
    }

    /// The x–y moves [ũx*(0), ũy*(0)] of the QP for scale β, axis states `sx`, `sy`, reference
    /// ū_r; and whether a polygon row of move 0 is active. `y_axis` is `x_axis` when shared.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn xy_moves(
        &mut self,
        x_axis: &AxisMpc,
        y_axis: &AxisMpc,
        beta: f64,
        sx: &[f64],
        sy: &[f64],
        u_ref: Vector2<f64>,
        limits: &CommandLimits,
        controller: &'static str,
    ) -> Result<([f64; 2], bool), ControlError> {
        let q = &mut self.xy;
        let nu = q.moves;
        let per = q.per_move;
        q.problem
            .set_size(2 * nu, q.magnitude_rows())
            .map_err(|e| qp_error(e, controller))?;
        x_axis.fill_qp(beta, sx, &mut q.problem, 0);
        y_axis.fill_qp(beta, sy, &mut q.problem, nu);
        let radius = limits.tilt_max().sin() * (std::f64::consts::PI / per as f64).cos();
        for j in 0..nu {
            for (m, a) in self.faces.iter().enumerate() {
                let i = j * per + m;
                let row = q.row(i);
                row[j] = a[0];
                row[nu + j] = a[1];
                q.problem.bound_mut()[i] = radius - a[0] * u_ref.x - a[1] * u_ref.y;
            }
        }
        let rate = self.settings.tilt_rate_max_s;
        if let Some(rate) = rate {
            let delta = self.step * rate;
            let base = q.magnitude_rows();
            q.problem
                .set_rows(base + 4 * nu)
                .map_err(|e| qp_error(e, controller))?;
            for j in 0..nu {
                for axis in 0..2 {
                    let v = axis * nu + j;
                    let (up, down) = (base + 4 * j + 2 * axis, base + 4 * j + 2 * axis + 1);
                    q.row(up)[v] = 1.0;
                    q.row(down)[v] = -1.0;
                    let d = q.problem.bound_mut();
                    if j == 0 {
                        match self.previous {
                            Some((_, u_prev)) => {
                                let change = u_ref[axis] - u_prev[axis];
                                d[up] = delta - change;
                                d[down] = delta + change;
                            }
                            None => void_rows(&mut q.problem, [up, down]),
                        }
                    } else {
                        d[up] = delta;
                        d[down] = delta;
                        q.problem.row_mut(up)[v - 1] = -1.0;
                        q.problem.row_mut(down)[v - 1] = 1.0;
                    }
                }
            }
        }
        let first = q.solve(rate.is_some(), [0, nu], controller)?;
        Ok((first.x, first.at_limit))
    }

    /// Records what the QPs gave (`qp`) and what was sent after the (S19) guard: U1 [N] and ū
    /// scaled to the tilt limit as (S19) step 2 does.
    pub(crate) fn record(&mut self, qp: QpCommand, thrust_sent: f64, tilt_max: f64) {
        let limit = tilt_max.sin();
        let norm = qp.u_bar.norm();
        let sent = if norm > limit {
            qp.u_bar * (limit / norm)
        } else {
            qp.u_bar
        };
        self.previous = Some((thrust_sent, sent));
        self.last = Some(qp);
    }

    pub(crate) fn set_warm_start(&mut self, on: bool) {
        self.height.warm_start = on;
        self.xy.warm_start = on;
        self.height.warm.clear();
        self.xy.warm.clear();
    }

    pub(crate) fn set_previous(&mut self, thrust: f64, u_bar: Vector2<f64>) {
        self.previous = Some((thrust, u_bar));
    }

    pub(crate) fn last(&self) -> Option<QpCommand> {
        self.last
    }

    pub(crate) fn snapshots(&self) -> [QpSnapshot<'_>; 2] {
        [&self.height, &self.xy].map(|q| QpSnapshot {
            problem: &q.problem,
            next_warm_start: &q.warm,
        })
    }

    pub(crate) fn stats(&self) -> QpStats {
        QpStats {
            height: self.height.tally.stats(),
            xy: self.xy.tally.stats(),
        }
    }

    pub(crate) fn reset(&mut self) {
        self.height.reset();
        self.xy.reset();
        self.previous = None;
        self.last = None;
    }
}

/// Rows that hold always (0 ≤ 1): the rate rows of move 0 when no command was sent yet.
fn void_rows(p: &mut QpProblem, rows: [usize; 2]) {
    for r in rows {
        p.row_mut(r).iter_mut().for_each(|v| *v = 0.0);
        p.bound_mut()[r] = 1.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_are_nearest_rank() {
        let mut t = Tally::new(10);
        // 1, 2, 2, 3, 9 (9 goes to the last bin, 9): median 2 (rank 3), p99 9 (rank 5).
        for (i, a) in [(1, false), (2, true), (2, true), (3, false), (9, true)] {
            t.record(i, a);
        }
        let s = t.stats();
        assert_eq!(
            (s.iterations_median, s.iterations_p99, s.iterations_max),
            (2, 9, 9)
        );
        assert!((s.active_fraction - 0.6).abs() < 1e-15);
        assert!((s.iterations_mean - 17.0 / 5.0).abs() < 1e-15);
        // Active samples: 2, 2, 9 → median 2.
        assert_eq!(s.iterations_median_active, 2);
        t.record(40, false);
        assert_eq!(t.stats().iterations_max, 40);
        assert_eq!(
            t.stats().iterations_p99,
            9,
            "the last bin collects the rest"
        );
        t.clear();
        assert_eq!(t.stats(), QpLoopStats::default());
    }

    #[test]
    fn solve_time_percentiles_are_within_one_percent() {
        let mut t = Tally::new(4);
        // 98 solves of 3 µs, one of 10 µs, one of 2 ms: median 3 µs, p99 (rank 99) 10 µs.
        for _ in 0..98 {
            t.record_time(3e-6);
        }
        t.record_time(10e-6);
        t.record_time(2e-3);
        let s = t.stats().solve_time_us;
        assert!((s.median / 3.0 - 1.0).abs() < 0.01, "{s:?}");
        assert!((s.p99 / 10.0 - 1.0).abs() < 0.01, "{s:?}");
        // Out of range either way lands in the end bins, never out of bounds.
        t.record_time(0.0);
        t.record_time(f64::NAN);
        t.record_time(100.0);
        assert_eq!(t.times[0], 2);
        assert_eq!(t.times[TIME_BINS - 1], 1);
        assert!(TIME_BIN_START_NS * TIME_BIN_RATIO.powi(TIME_BINS as i32) > 1e9);
    }

    #[test]
    fn settings_are_validated_with_their_keys() {
        let ok = ConstraintSettings::default();
        assert!(ok.validate().is_ok());
        let key = |s: ConstraintSettings| s.validate().unwrap_err().key;
        for faces in [3, 65] {
            let s = ConstraintSettings {
                tilt_faces: faces,
                ..ok.clone()
            };
            assert_eq!(key(s), "controller.esspc.tilt_faces");
        }
        for bad in [-1.0, f64::NAN, f64::INFINITY] {
            let s = ConstraintSettings {
                thrust_rate_max_n_s: Some(bad),
                ..ok.clone()
            };
            assert_eq!(key(s), "controller.esspc.thrust_rate_max_n_s");
            let s = ConstraintSettings {
                tilt_rate_max_s: Some(bad),
                ..ok.clone()
            };
            assert_eq!(key(s), "controller.esspc.tilt_rate_max_s");
        }
        let s = ConstraintSettings {
            qp_max_iterations: 0,
            ..ok.clone()
        };
        assert_eq!(key(s), "controller.esspc.qp_max_iterations");
        for faces in [4, 64] {
            let s = ConstraintSettings {
                tilt_faces: faces,
                ..ok.clone()
            };
            assert!(s.validate().is_ok());
        }
    }
}
