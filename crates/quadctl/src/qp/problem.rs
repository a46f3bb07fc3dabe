//! The data of one QP and of its solution, in storage allocated once for the largest sizes.

use super::{QpError, QpStatus};

/// H, f, C, d of `minimise ½ xᵀHx + fᵀx s.t. Cx ≤ d` with n ≤ n_max variables and m ≤ m_max
/// rows. H is stored in full (both triangles, kept symmetric by [`Self::set_hessian`]); C row by
/// row. Changing the sizes never allocates.
#[derive(Debug, Clone, PartialEq)]
pub struct QpProblem {
    n_max: usize,
    m_max: usize,
    n: usize,
    m: usize,
    /// H, column-major with leading dimension n_max.
    h: Vec<f64>,
    f: Vec<f64>,
    /// C, row i at `i * n_max`.
    c: Vec<f64>,
    d: Vec<f64>,
}

impl QpProblem {
    /// An all-zero problem of n_max variables and m_max rows (sizes set to the maxima).
    ///
    /// # Errors
    /// [`QpError::Empty`] if `n_max` is 0.
    pub fn new(n_max: usize, m_max: usize) -> Result<Self, QpError> {
        if n_max == 0 {
            return Err(QpError::Empty);
        }
        Ok(Self {
            n_max,
            m_max,
            n: n_max,
            m: m_max,
            h: vec![0.0; n_max * n_max],
            f: vec![0.0; n_max],
            c: vec![0.0; m_max * n_max],
            d: vec![0.0; m_max],
        })
    }

    /// Sets the sizes (entries beyond them keep their values but are not used).
    ///
    /// # Errors
    /// [`QpError::TooLarge`] beyond the workspace, [`QpError::Empty`] for n = 0.
    pub fn set_size(&mut self, n: usize, m: usize) -> Result<(), QpError> {
        if n == 0 {
            return Err(QpError::Empty);
        }
        if n > self.n_max || m > self.m_max {
            return Err(QpError::TooLarge {
                n,
                m,
                n_max: self.n_max,
                m_max: self.m_max,
            });
        }
        self.n = n;
        self.m = m;
        Ok(())
    }

    /// Sets only the number of rows (e.g. to drop trailing rows and re-solve).
    ///
    /// # Errors
    /// [`QpError::TooLarge`] beyond the workspace.
    pub fn set_rows(&mut self, m: usize) -> Result<(), QpError> {
        self.set_size(self.n, m)
    }

    /// Number of variables n.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Number of rows m.
    pub fn m(&self) -> usize {
        self.m
    }

    /// Largest n of this workspace.
    pub fn n_max(&self) -> usize {
        self.n_max
    }

    /// Largest m of this workspace.
    pub fn m_max(&self) -> usize {
        self.m_max
    }

    /// H_ij.
    #[inline]
    pub fn hessian(&self, i: usize, j: usize) -> f64 {
        self.h[i + j * self.n_max]
    }

    /// Sets H_ij = H_ji = `value`.
    #[inline]
    pub fn set_hessian(&mut self, i: usize, j: usize, value: f64) {
        self.h[i + j * self.n_max] = value;
        self.h[j + i * self.n_max] = value;
    }

    /// Sets the leading n × n block of H to zero.
    pub fn clear_hessian(&mut self) {
        self.h.iter_mut().for_each(|v| *v = 0.0);
    }

    /// f (length n).
    pub fn linear(&self) -> &[f64] {
        &self.f[..self.n]
    }

    /// f (length n), to fill.
    pub fn linear_mut(&mut self) -> &mut [f64] {
        &mut self.f[..self.n]
    }

    /// Row i of C (length n).
    #[inline]
    pub fn row(&self, i: usize) -> &[f64] {
        &self.c[i * self.n_max..i * self.n_max + self.n]
    }

    /// Row i of C (length n), to fill.
    #[inline]
    pub fn row_mut(&mut self, i: usize) -> &mut [f64] {
        let n_max = self.n_max;
        &mut self.c[i * n_max..i * n_max + self.n]
    }

    /// d (length m).
    pub fn bound(&self) -> &[f64] {
        &self.d[..self.m]
    }

    /// d (length m), to fill.
    pub fn bound_mut(&mut self) -> &mut [f64] {
        &mut self.d[..self.m]
    }

    /// Sets row i: C_i = `row` (length n), d_i = `bound`.
    pub fn set_row(&mut self, i: usize, row: &[f64], bound: f64) {
        self.row_mut(i).copy_from_slice(row);
        self.d[i] = bound;
    }

    /// Whether every entry in use is finite; names the first part that is not.
    pub(crate) fn check_finite(&self) -> Result<(), QpError> {
        let (n, m) = (self.n, self.m);
        for j in 0..n {
            if !self.h[j * self.n_max..j * self.n_max + n]
                .iter()
                .all(|v| v.is_finite())
            {
                return Err(QpError::NonFinite("Hessian H"));
            }
        }
        if !self.linear().iter().all(|v| v.is_finite()) {
            return Err(QpError::NonFinite("linear term f"));
        }
        for i in 0..m {
            if !self.row(i).iter().all(|v| v.is_finite()) {
                return Err(QpError::NonFinite("constraint matrix C"));
            }
        }
        if !self.bound().iter().all(|v| v.is_finite()) {
            return Err(QpError::NonFinite("bound d"));
        }
        Ok(())
    }
}

/// The result of a solve: x, the multipliers λ of every row (0 on inactive rows), the active
/// set (rows held as equalities at the end), the status and the iteration count.
#[derive(Debug, Clone, PartialEq)]
pub struct QpSolution {
    pub(crate) n: usize,
    pub(crate) m: usize,
    pub(crate) x: Vec<f64>,
    pub(crate) lambda: Vec<f64>,
    pub(crate) active: Vec<usize>,
    pub(crate) active_len: usize,
    pub(crate) status: QpStatus,
    pub(crate) iterations: usize,
}

impl QpSolution {
    /// Storage for problems of up to n_max variables and m_max rows.
    pub fn new(n_max: usize, m_max: usize) -> Self {
        Self {
            n: 0,
            m: 0,
            x: vec![0.0; n_max],
            lambda: vec![0.0; m_max],
            active: vec![0; n_max.min(m_max)],
            active_len: 0,
            status: QpStatus::Optimal,
            iterations: 0,
        }
    }

    /// x (length n).
    pub fn x(&self) -> &[f64] {
        &self.x[..self.n]
    }

    /// λ (length m), λ ≥ 0, zero on inactive rows.
    pub fn multipliers(&self) -> &[f64] {
        &self.lambda[..self.m]
    }

    /// The rows in the active set at the end (in the order they entered).
    pub fn active(&self) -> &[usize] {
        &self.active[..self.active_len]
    }

    /// How the solve ended.
    pub fn status(&self) -> QpStatus {
        self.status
    }

    /// Iterations: for the active-set solver, constraints added and dropped (including the
    /// rows of a warm start found dual-infeasible and dropped); for clarabel, its
    /// interior-point iterations.
    pub fn iterations(&self) -> usize {
        self.iterations
    }
}
