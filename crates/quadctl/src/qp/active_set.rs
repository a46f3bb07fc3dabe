//! The dense dual active-set method of Goldfarb & Idnani (*Math. Programming* 27 (1983) 1–33)
//! for `minimise ½ xᵀHx + fᵀx s.t. Cx ≤ d`, H ≻ 0 (S32).
//!
//! The method keeps a *dual-feasible* pair: x minimises the cost with the rows of the active set
//! A held as equalities, and their multipliers u ≥ 0. Each iteration picks the most violated row
//! p and moves (x, u) along the direction that raises row p's slack, dropping a row of A whose
//! multiplier reaches 0 on the way (a *partial* step) or adding p when its slack reaches 0 (a
//! *full* step). The cost rises monotonically; when no row is violated, (x, u) satisfies the KKT
//! conditions. No step length at all means the set is empty ([`QpStatus::Infeasible`]).
//!
//! Factorisations, after the original paper and Di Gaspero's `eiquadprog`:
//!
//! ```text
//! H = L Lᵀ (once per solve),   L⁻¹ N_A = Q [R; 0],   J = L⁻ᵀ Q = [J₁ J₂]
//! ```
//!
//! with N_A = −C_Aᵀ the normals of the active rows, R upper triangular. A row enters or leaves A
//! by Givens rotations of J and R (O(n²)), never by a new factorisation.
//!
//! **Warm start.** The guessed rows enter A one by one as long as their normal is independent of
//! those already in (`‖J₂ᵀ n‖ > ε ‖Jᵀ n‖`; a dependent row is left out). Then x and u are the
//! equality-constrained minimiser and its multipliers on A,
//!
//! ```text
//! w₁ = R⁻ᵀ b_A,   x = J₁ w₁ − J₂ J₂ᵀ f,   u = R⁻¹ (w₁ + J₁ᵀ f),     b_A = −d_A,
//! ```
//!
//! and while some uᵢ < 0 the row with the most negative multiplier is dropped and (x, u)
//! recomputed: the start is a dual-feasible pair, as the method needs, whatever the guess was.
//! The cold start is the same with A empty: x = −H⁻¹ f.
//!
//! **Iteration cap.** At the cap the solver stops with [`QpStatus::IterationLimit`] and the last
//! iterate: dual-feasible and satisfying every row of A, but — in a dual method, a primal-feasible
//! iterate *is* the optimum — it may violate other rows; the caller keeps its own last guard.

use super::problem::{QpProblem, QpSolution};
use super::{QpError, QpSolver, QpStatus};

/// A row is violated when its slack dᵢ − Cᵢx < −`FEASIBILITY` (1 + |dᵢ|): a little above the
/// rounding of a slack of a few dozen terms of order 1, well below the 1e-9 KKT target.
const FEASIBILITY: f64 = 1e-11;
/// A normal n is taken as dependent on the active ones when ‖J₂ᵀ n‖ ≤ `DEPENDENCE` ‖Jᵀ n‖.
const DEPENDENCE: f64 = 1e-10;
/// A warm-start multiplier below −`DUAL` (1 + max |u|) is negative (the row is dropped); above
/// it, a negative rounding residue is set to 0.
const DUAL: f64 = 1e-12;

/// The Goldfarb–Idnani solver and its workspace, allocated once for problems of up to n_max
/// variables and m_max rows; a solve allocates nothing.
#[derive(Debug, Clone, PartialEq)]
pub struct ActiveSetSolver {
    n_max: usize,
    m_max: usize,
    max_iterations: usize,
    /// Cholesky factor L of H (lower, column-major, leading dimension n_max).
    l: Vec<f64>,
    /// J = L⁻ᵀ Q (column-major, leading dimension n_max).
    j: Vec<f64>,
    /// R (upper triangular, column-major, leading dimension n_max).
    r: Vec<f64>,
    /// The rows in A, in the order they entered; `in_active` flags them by row.
    active: Vec<usize>,
    in_active: Vec<bool>,
    iq: usize,
    /// Multipliers of the active rows; u[iq] is the one of the row being added.
    u: Vec<f64>,
    x: Vec<f64>,
    /// Scratch: d = Jᵀ n, z = J₂ d₂, step r = R⁻¹ d₁, the normal n, Jᵀ f, w₁.
    dv: Vec<f64>,
    z: Vec<f64>,
    rv: Vec<f64>,
    np: Vec<f64>,
    g: Vec<f64>,
    w: Vec<f64>,
    solution: QpSolution,
}

impl ActiveSetSolver {
    /// A solver for up to `n_max` variables and `m_max` rows, stopping after `max_iterations`
    /// (≥ 1) constraint additions and removals.
    ///
    /// # Errors
    /// [`QpError::Empty`] for `n_max` = 0 or `max_iterations` = 0.
    pub fn new(n_max: usize, m_max: usize, max_iterations: usize) -> Result<Self, QpError> {
        if n_max == 0 || max_iterations == 0 {
            return Err(QpError::Empty);
        }
        let sq = n_max * n_max;
        Ok(Self {
            n_max,
            m_max,
            max_iterations,
            l: vec![0.0; sq],
            j: vec![0.0; sq],
            r: vec![0.0; sq],
            active: vec![0; n_max],
            in_active: vec![false; m_max],
            iq: 0,
            u: vec![0.0; n_max + 1],
            x: vec![0.0; n_max],
            dv: vec![0.0; n_max],
            z: vec![0.0; n_max],
            rv: vec![0.0; n_max + 1],
            np: vec![0.0; n_max],
            g: vec![0.0; n_max],
            w: vec![0.0; n_max],
            solution: QpSolution::new(n_max, m_max),
        })
    }

    /// The iteration cap.
    pub fn max_iterations(&self) -> usize {
        self.max_iterations
    }

    /// The last solution.
    pub fn solution(&self) -> &QpSolution {
        &self.solution
    }

    #[inline]
    fn at(&self, i: usize, j: usize) -> usize {
        i + j * self.n_max
    }

    /// H = L Lᵀ, then J = L⁻ᵀ (upper triangular).
    fn factorise(&mut self, p: &QpProblem, n: usize) -> Result<(), QpError> {
        for c in 0..n {
            let mut s = p.hessian(c, c);
            for k in 0..c {
                let v = self.l[self.at(c, k)];
                s -= v * v;
            }
            // `s > 0.0` is false for a NaN too.
            if s.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                return Err(QpError::NotPositiveDefinite);
            }
            let diag = s.sqrt();
            let cc = self.at(c, c);
            self.l[cc] = diag;
            for i in c + 1..n {
                let mut s = p.hessian(i, c);
                for k in 0..c {
                    s -= self.l[self.at(i, k)] * self.l[self.at(c, k)];
                }
                let ic = self.at(i, c);
                self.l[ic] = s / diag;
            }
        }
        // Lᵀ J = I column by column (J upper triangular).
        for c in 0..n {
            for i in (0..n).rev() {
                let ic = self.at(i, c);
                if i > c {
                    self.j[ic] = 0.0;
                    continue;
                }
                let mut s = if i == c { 1.0 } else { 0.0 };
                for k in i + 1..=c {
                    s -= self.l[self.at(k, i)] * self.j[self.at(k, c)];
                }
                self.j[ic] = s / self.l[self.at(i, i)];
            }
        }
        Ok(())
    }

    /// np = −C_row (the normal of row `row` in the form npᵀx ≥ −d), dv = Jᵀ np; returns
    /// (‖d₂‖², ‖d‖²) with d₂ the entries from iq on.
    fn load_normal(&mut self, p: &QpProblem, n: usize, row: usize) -> (f64, f64) {
        for (dst, c) in self.np[..n].iter_mut().zip(p.row(row)) {
            *dst = -c;
        }
        let (mut d2, mut all) = (0.0, 0.0);
        for i in 0..n {
            let col = &self.j[i * self.n_max..i * self.n_max + n];
            let v: f64 = col.iter().zip(&self.np[..n]).map(|(a, b)| a * b).sum();
            self.dv[i] = v;
            all += v * v;
            if i >= self.iq {
                d2 += v * v;
            }
        }
        (d2, all)
    }

    /// Adds the row whose d = Jᵀ n is in `dv` (independent of A): rotates J's columns iq…n−1 so
    /// that d has zeros below iq, and appends d[..=iq] to R.
    fn add_constraint(&mut self, n: usize, row: usize) {
        let iq = self.iq;
        for jc in (iq + 1..n).rev() {
            let (mut cc, mut ss) = (self.dv[jc - 1], self.dv[jc]);
            let h = cc.hypot(ss);
            if h == 0.0 {
                continue;
            }
            self.dv[jc] = 0.0;
            cc /= h;
            ss /= h;
            if cc < 0.0 {
                cc = -cc;
                ss = -ss;
                self.dv[jc - 1] = -h;
            } else {
                self.dv[jc - 1] = h;
            }
            let xny = ss / (1.0 + cc);
            for k in 0..n {
                let (a, b) = (self.at(k, jc - 1), self.at(k, jc));
                let (t1, t2) = (self.j[a], self.j[b]);
                self.j[a] = t1 * cc + t2 * ss;
                self.j[b] = xny * (t1 + self.j[a]) - t2;
            }
        }
        for i in 0..=iq {
            let ri = self.at(i, iq);
            self.r[ri] = self.dv[i];
        }
        self.active[iq] = row;
        self.in_active[row] = true;
        self.iq += 1;
    }

    /// Removes the active row at position `pos`: shifts A, u and R's columns, then restores R's
    /// triangle (and rotates J alike) by Givens rotations.
    fn delete_constraint(&mut self, n: usize, pos: usize) {
        let iq = self.iq;
        self.in_active[self.active[pos]] = false;
        for i in pos..iq - 1 {
            self.active[i] = self.active[i + 1];
        }
        for i in pos..iq {
            self.u[i] = self.u[i + 1];
        }
        self.u[iq] = 0.0;
        for c in pos..iq - 1 {
            for i in 0..=c + 1 {
                let (dst, src) = (self.at(i, c), self.at(i, c + 1));
                self.r[dst] = self.r[src];
            }
        }
        let new_iq = iq - 1;
        for jc in pos..new_iq {
            let (a, b) = (self.at(jc, jc), self.at(jc + 1, jc));
            let (mut cc, mut ss) = (self.r[a], self.r[b]);
            let h = cc.hypot(ss);
            if h == 0.0 {
                continue;
            }
            cc /= h;
            ss /= h;
            self.r[b] = 0.0;
            if cc < 0.0 {
                self.r[a] = -h;
                cc = -cc;
                ss = -ss;
            } else {
                self.r[a] = h;
            }
            let xny = ss / (1.0 + cc);
            for k in jc + 1..new_iq {
                let (p, q) = (self.at(jc, k), self.at(jc + 1, k));
                let (t1, t2) = (self.r[p], self.r[q]);
                self.r[p] = t1 * cc + t2 * ss;
                self.r[q] = xny * (t1 + self.r[p]) - t2;
            }
            for k in 0..n {
                let (p, q) = (self.at(k, jc), self.at(k, jc + 1));
                let (t1, t2) = (self.j[p], self.j[q]);
                self.j[p] = t1 * cc + t2 * ss;
                self.j[q] = xny * (self.j[p] + t1) - t2;
            }
        }
        self.iq = new_iq;
    }

    /// x and u of the equality-constrained minimiser on A (see the module documentation).
    fn minimise_on_active(&mut self, p: &QpProblem, n: usize) {
        let iq = self.iq;
        let f = p.linear();
        for i in 0..n {
            let col = &self.j[i * self.n_max..i * self.n_max + n];
            self.g[i] = col.iter().zip(f).map(|(a, b)| a * b).sum();
        }
        // w₁ = R⁻ᵀ b, b = −d_A (forward substitution on Rᵀ).
        for i in 0..iq {
            let mut s = -p.bound()[self.active[i]];
            for k in 0..i {
                s -= self.r[self.at(k, i)] * self.w[k];
            }
            self.w[i] = s / self.r[self.at(i, i)];
        }
        for k in 0..n {
            let mut s = 0.0;
            for i in 0..iq {
                s += self.j[self.at(k, i)] * self.w[i];
            }
            for i in iq..n {
                s -= self.j[self.at(k, i)] * self.g[i];
            }
            self.x[k] = s;
        }
        // u = R⁻¹ (w₁ + g₁) (back substitution).
        for i in (0..iq).rev() {
            let mut s = self.w[i] + self.g[i];
            for k in i + 1..iq {
                s -= self.r[self.at(i, k)] * self.u[k];
            }
            self.u[i] = s / self.r[self.at(i, i)];
        }
    }

    /// z = J₂ d₂ and the dual step r = R⁻¹ d₁ from `dv`.
    fn step_directions(&mut self, n: usize) {
        let iq = self.iq;
        for k in 0..n {
            let mut s = 0.0;
            for i in iq..n {
                s += self.j[self.at(k, i)] * self.dv[i];
            }
            self.z[k] = s;
        }
        for i in (0..iq).rev() {
            let mut s = self.dv[i];
            for k in i + 1..iq {
                s -= self.r[self.at(i, k)] * self.rv[k];
            }
            self.rv[i] = s / self.r[self.at(i, i)];
        }
    }

    /// Slack dᵢ − Cᵢ x of row i.
    #[inline]
    fn slack(&self, p: &QpProblem, n: usize, i: usize) -> f64 {
        p.bound()[i]
            - p.row(i)
                .iter()
                .zip(&self.x[..n])
                .map(|(a, b)| a * b)
                .sum::<f64>()
    }

    /// The warm start: guessed rows in while independent, then dual-infeasible rows out.
    fn warm_start(&mut self, p: &QpProblem, n: usize, guess: &[usize]) -> usize {
        let mut dropped = 0;
        for &row in guess {
            if self.iq == n {
                break;
            }
            if row >= p.m() || self.in_active[row] {
                continue;
            }
            let (d2, all) = self.load_normal(p, n, row);
            if d2 > DEPENDENCE * DEPENDENCE * all && all > 0.0 {
                self.add_constraint(n, row);
            }
        }
        loop {
            self.minimise_on_active(p, n);
            let iq = self.iq;
            let scale = 1.0 + self.u[..iq].iter().fold(0.0_f64, |a, v| a.max(v.abs()));
            let mut worst = None;
            let mut worst_u = -DUAL * scale;
            for (k, &uk) in self.u[..iq].iter().enumerate() {
                if uk < worst_u {
                    worst_u = uk;
                    worst = Some(k);
                }
            }
            match worst {
                Some(k) => {
                    self.delete_constraint(n, k);
                    dropped += 1;
                }
                None => {
                    for v in &mut self.u[..iq] {
                        *v = v.max(0.0);
                    }
                    return dropped;
                }
            }
        }
    }

    /// The main loop of the dual method from the current dual-feasible pair.
    fn iterate(&mut self, p: &QpProblem, n: usize, mut iterations: usize) -> (QpStatus, usize) {
        let m = p.m();
        loop {
            // Step 1: the most violated row.
            let mut choice = None;
            let mut most = 0.0;
            for i in 0..m {
                if self.in_active[i] {
                    continue;
                }
                let s = self.slack(p, n, i);
                if s < -FEASIBILITY * (1.0 + p.bound()[i].abs()) && s < most {
                    most = s;
                    choice = Some(i);
                }
            }
            let Some(row) = choice else {
                return (QpStatus::Optimal, iterations);
            };
            if iterations >= self.max_iterations {
                return (QpStatus::IterationLimit, iterations);
            }
            self.u[self.iq] = 0.0;
            // Step 2: move towards row `row` until it is satisfied.
            loop {
                let (d2, all) = self.load_normal(p, n, row);
                self.step_directions(n);
                let iq = self.iq;
                // Partial step: the first active multiplier to reach 0.
                let mut t1 = f64::INFINITY;
                let mut leave = 0;
                for k in 0..iq {
                    if self.rv[k] > 0.0 {
                        let t = self.u[k] / self.rv[k];
                        if t < t1 {
                            t1 = t;
                            leave = k;
                        }
                    }
                }
                // Full step: row `row` becomes an equality (none when its normal is dependent).
                let dependent = !(d2 > DEPENDENCE * DEPENDENCE * all && all > 0.0);
                let t2 = if dependent {
                    f64::INFINITY
                } else {
                    let zn: f64 = self.z[..n]
                        .iter()
                        .zip(&self.np[..n])
                        .map(|(a, b)| a * b)
                        .sum();
                    -self.slack(p, n, row) / zn
                };
                let t = t1.min(t2);
                if !t.is_finite() {
                    return (QpStatus::Infeasible, iterations);
                }
                if iterations >= self.max_iterations {
                    return (QpStatus::IterationLimit, iterations);
                }
                iterations += 1;
                for k in 0..iq {
                    self.u[k] -= t * self.rv[k];
                }
                self.u[iq] += t;
                if t2.is_finite() {
                    for k in 0..n {
                        self.x[k] += t * self.z[k];
                    }
                }
                if t2 <= t1 {
                    // load_normal left d = Jᵀ n in dv.
                    self.add_constraint(n, row);
                    break;
                }
                self.u[leave] = 0.0;
                self.delete_constraint(n, leave);
            }
        }
    }
}

impl QpSolver for ActiveSetSolver {
    fn solve(&mut self, problem: &QpProblem, warm_start: &[usize]) -> Result<&QpSolution, QpError> {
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
        self.factorise(problem, n)?;
        self.iq = 0;
        self.in_active[..m].iter_mut().for_each(|a| *a = false);
        let dropped = self.warm_start(problem, n, warm_start);
        let (status, iterations) = self.iterate(problem, n, dropped);
        if !self.x[..n].iter().all(|v| v.is_finite()) {
            return Err(QpError::NonFinite("solution"));
        }
        let s = &mut self.solution;
        s.n = n;
        s.m = m;
        s.x[..n].copy_from_slice(&self.x[..n]);
        s.lambda[..m].iter_mut().for_each(|v| *v = 0.0);
        for k in 0..self.iq {
            s.lambda[self.active[k]] = self.u[k];
            s.active[k] = self.active[k];
        }
        s.active_len = self.iq;
        s.status = status;
        s.iterations = iterations;
        Ok(&self.solution)
    }

    fn solution(&self) -> &QpSolution {
        &self.solution
    }
}
