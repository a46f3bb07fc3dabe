//! One single-input error model of the E-SSPC and its receding-horizon solve (S13–S17).
//!
//! Every loop of the E-SSPC is made of such axes: the height loop is one (input U1 − U1r), the
//! x–y loop is two that share their structure (inputs ux − uxr, uy − uyr). The model of an axis is
//!
//! ```text
//! x = [x̃, x̃̇, σ]  (or [x̃, x̃̇] without integral action),   x(k+1) = A x(k) + β(k) b u(k)
//! A = [[1, Δt, 0], [0, 1, 0], [Δt, 0, 1]],   b = b₂ e₂
//! ```
//!
//! where b is B at hover and β(k) scales it to the measured operating point: β = cθcφ for
//! height (b₂ = Δt/m), β = U1/(m g) for x–y (b₂ = Δt g). Because B(k) = β b, the prediction
//! matrix is G(k) = β G₀ with G₀ built once from b, and the minimiser (S17)
//!
//! ```text
//! Ũ* = −(Gᵀ Q̄ G + R̄)⁻¹ Gᵀ Q̄ F x = −(β² H₀ + r I)⁻¹ β L₀ x,   H₀ = G₀ᵀ Q̄ G₀,  L₀ = G₀ᵀ Q̄ F
//! ```
//!
//! costs one Nu×Nu assembly and one Cholesky solve per update, in a workspace allocated here.
//! The terminal weight P of Q̄ = blockdiag(Q, …, Q, Q + P) is computed for b (S18).

use super::dare::{solve_dare, DareError};
use super::prediction::prediction_matrices;
use crate::error::{check, ControlError, ParamError, Rule};
use crate::qp::QpProblem;
use nalgebra::{Cholesky, DMatrix, DVector};

/// `controller.esspc.terminal`: the terminal weight P of (S16).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Terminal {
    /// The stabilising DARE solution for (A, B_hover, Q, R) (S18).
    #[default]
    Dare,
    /// P = 0 (literally paper (40)).
    None,
}
crate::error::word_enum!(Terminal {
    Dare = "dare",
    None = "none",
});

/// Largest horizon accepted (the prediction matrices grow as N2 · Nu).
pub const MAX_HORIZON: usize = 500;

/// The design of one axis.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisDesign {
    /// Δt \[s\].
    pub step: f64,
    /// Keep the integral state σ (3 states) or not (2 states).
    pub integral: bool,
    /// b₂, the second entry of B at hover.
    pub b_hover: f64,
    /// Diagonal of Q, length 3 (the integral weight is dropped without integral action).
    pub q: [f64; 3],
    /// R (> 0).
    pub r: f64,
    /// N2 ≥ 1.
    pub horizon: usize,
    /// 1 ≤ Nu ≤ N2.
    pub control_horizon: usize,
    /// Terminal weight.
    pub terminal: Terminal,
}

/// One axis: the precomputed matrices and the solve workspace (scratch, not state).
#[derive(Debug, Clone, PartialEq)]
pub struct AxisMpc {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    q: DMatrix<f64>,
    r: f64,
    p: DMatrix<f64>,
    f: DMatrix<f64>,
    g0: DMatrix<f64>,
    h0: DMatrix<f64>,
    l0: DMatrix<f64>,
    /// Workspace for β² H₀ + r I and its Cholesky factor.
    work: DMatrix<f64>,
    /// Workspace for the right-hand sides (Nu × 2: up to two axes share a factorisation).
    rhs: DMatrix<f64>,
}

impl AxisMpc {
    /// Builds the axis: A, b, Q, P (DARE or 0), F, G₀, H₀, L₀.
    ///
    /// # Errors
    /// `horizon` outside [1, [`MAX_HORIZON`]], `control_horizon` outside [1, horizon], `step`,
    /// `b_hover` or `r` not finite and > 0, a `q[i]` not finite and ≥ 0, a DARE without a
    /// stabilising solution (parameter `terminal`), or weights whose prediction matrices
    /// overflow (parameter `b_hover`).
    pub fn new(d: &AxisDesign) -> Result<Self, ParamError> {
        check::count_in(
            "horizon",
            d.horizon,
            1,
            MAX_HORIZON,
            "the largest supported horizon",
        )?;
        check::count_in(
            "control_horizon",
            d.control_horizon,
            1,
            d.horizon,
            "horizon",
        )?;
        check::positive("step", d.step)?;
        check::positive("b_hover", d.b_hover)?;
        check::non_negative_all("q", &d.q)?;
        check::positive("r", d.r)?;
        let n = if d.integral { 3 } else { 2 };
        let dt = d.step;
        let a = if d.integral {
            DMatrix::from_row_slice(3, 3, &[1.0, dt, 0.0, 0.0, 1.0, 0.0, dt, 0.0, 1.0])
        } else {
            DMatrix::from_row_slice(2, 2, &[1.0, dt, 0.0, 1.0])
        };
        let mut b = DMatrix::zeros(n, 1);
        b[(1, 0)] = d.b_hover;
        let q = DMatrix::from_diagonal(&DVector::from_column_slice(&d.q[..n]));
        let r = d.r;
        let p = match d.terminal {
            Terminal::None => DMatrix::zeros(n, n),
            Terminal::Dare => {
                solve_dare(&a, &b, &q, &DMatrix::from_element(1, 1, r)).map_err(|e| {
                    let why = match e {
                        DareError::NoConvergence => "did not converge".to_string(),
                        DareError::Singular => "met a singular matrix".to_string(),
                        DareError::NotStabilising { spectral_radius } => format!(
                            "gave no stabilising solution (closed-loop spectral radius \
                             {spectral_radius:.6})"
                        ),
                    };
                    ParamError::new(
                        "terminal",
                        Rule::Other(format!(
                            "the DARE {why} for q = {:?}, r = {r} and the model's \
                             B = {} (from the vehicle and the position step); check the \
                             weights (position and velocity > 0) and the vehicle's parameters, \
                             or use terminal = \"none\"",
                            &d.q[..n],
                            crate::error::show(&d.b_hover)
                        )),
                    )
                })?
            }
        };
        let (f, g0) = prediction_matrices(&a, &b, d.horizon, d.control_horizon);
        // Q̄ = blockdiag(Q, …, Q, Q + P) applied block-wise without forming it.
        let mut qbar_g = DMatrix::zeros(g0.nrows(), g0.ncols());
        let mut qbar_f = DMatrix::zeros(f.nrows(), f.ncols());
        for j in 0..d.horizon {
            let w = if j + 1 == d.horizon {
                &q + &p
            } else {
                q.clone()
            };
            let rows = j * n;
            qbar_g
                .view_mut((rows, 0), (n, g0.ncols()))
                .copy_from(&(&w * g0.view((rows, 0), (n, g0.ncols()))));
            qbar_f
                .view_mut((rows, 0), (n, n))
                .copy_from(&(&w * f.view((rows, 0), (n, n))));
        }
        let h0 = g0.transpose() * &qbar_g;
        let l0 = g0.transpose() * &qbar_f;
        // Finite weights can still overflow the products (q = 1e300, a huge b): refuse them.
        if ![&f, &g0, &p, &h0, &l0]
            .iter()
            .all(|m| m.iter().all(|v| v.is_finite()))
        {
            return Err(ParamError::new(
                "b_hover",
                Rule::Other(format!(
                    "the prediction matrices of q = {:?}, r = {r} and B = {} (from the vehicle \
                     and the position step) overflow",
                    &d.q[..n],
                    crate::error::show(&d.b_hover)
                )),
            ));
        }
        let nu = d.control_horizon;
        Ok(Self {
            a,
            b,
            q,
            r,
            p,
            f,
            g0,
            h0: (&h0 + h0.transpose()) * 0.5,
            l0,
            work: DMatrix::zeros(nu, nu),
            rhs: DMatrix::zeros(nu, 2),
        })
    }

    /// Nu, the number of free moves.
    pub fn control_horizon(&self) -> usize {
        self.h0.nrows()
    }

    /// Writes this axis's part of the condensed QP (S30) into `problem`: the block
    /// β² H₀ + r I of H at rows and columns `offset…offset + Nu`, and β L₀ x into f there. This
    /// is (S30)'s H = 2 (GᵀQ̄G + R̄) and f = 2 GᵀQ̄F x halved, which changes no minimiser: with no
    /// active row the QP gives exactly the moves of [`Self::first_moves`].
    pub fn fill_qp(&self, beta: f64, x: &[f64], problem: &mut QpProblem, offset: usize) {
        let n = self.states();
        let nu = self.h0.nrows();
        let beta2 = beta * beta;
        for j in 0..nu {
            for i in j..nu {
                let mut v = beta2 * self.h0[(i, j)];
                if i == j {
                    v += self.r;
                }
                problem.set_hessian(offset + i, offset + j, v);
            }
        }
        let f = problem.linear_mut();
        for (i, fi) in f[offset..offset + nu].iter_mut().enumerate() {
            let acc: f64 = x[..n]
                .iter()
                .enumerate()
                .map(|(c, xc)| self.l0[(i, c)] * xc)
                .sum();
            *fi = beta * acc;
        }
    }

    /// Number of states n (3 with integral action, 2 without).
    pub fn states(&self) -> usize {
        self.a.nrows()
    }

    /// A.
    pub fn a(&self) -> &DMatrix<f64> {
        &self.a
    }

    /// B at hover (β = 1).
    pub fn b(&self) -> &DMatrix<f64> {
        &self.b
    }

    /// Q.
    pub fn q(&self) -> &DMatrix<f64> {
        &self.q
    }

    /// R.
    pub fn r(&self) -> f64 {
        self.r
    }

    /// The terminal weight P.
    pub fn terminal_weight(&self) -> &DMatrix<f64> {
        &self.p
    }

    /// F of (S15).
    pub fn f(&self) -> &DMatrix<f64> {
        &self.f
    }

    /// G₀ = G at β = 1 (S15).
    pub fn g0(&self) -> &DMatrix<f64> {
        &self.g0
    }

    /// The first-move gain at hover (β = 1): ũ(0) = −K x.
    pub fn hover_gain(&self) -> DVector<f64> {
        let h = &self.h0 + DMatrix::identity(self.h0.nrows(), self.h0.ncols()) * self.r;
        match h.cholesky() {
            Some(c) => c.solve(&self.l0).row(0).transpose(),
            None => DVector::from_element(self.states(), f64::NAN),
        }
    }

    /// The whole optimal sequence Ũ* (S17) for scale β and state x (allocates; for analysis
    /// and tests — the control step uses [`Self::first_moves`]).
    pub fn optimal_sequence(&self, beta: f64, x: &[f64]) -> DVector<f64> {
        let h =
            &self.h0 * (beta * beta) + DMatrix::identity(self.h0.nrows(), self.h0.ncols()) * self.r;
        let rhs = &self.l0 * DVector::from_column_slice(x) * beta;
        -h.cholesky().map_or_else(
            || DVector::from_element(rhs.len(), f64::NAN),
            |c| c.solve(&rhs),
        )
    }

    /// The first optimal move ũ*(0) for each state in `states` (1 or 2 axes sharing this model
    /// and β), by one factorisation of β² H₀ + r I in the workspace. Allocates nothing.
    ///
    /// # Errors
    /// [`ControlError::NotPositiveDefinite`] when β² H₀ + r I cannot be factorised,
    /// [`ControlError::NonFiniteOutput`] when a move is not finite (e.g. a huge state); both
    /// name `controller`.
    pub fn first_moves<const AXES: usize>(
        &mut self,
        beta: f64,
        states: [&[f64]; AXES],
        controller: &'static str,
    ) -> Result<[f64; AXES], ControlError> {
        debug_assert!(AXES <= self.rhs.ncols());
        let n = self.states();
        let nu = self.h0.nrows();
        let beta2 = beta * beta;
        for j in 0..nu {
            for i in 0..nu {
                self.work[(i, j)] = beta2 * self.h0[(i, j)];
            }
            self.work[(j, j)] += self.r;
        }
        for (axis, x) in states.iter().enumerate() {
            for i in 0..nu {
                let mut acc = 0.0;
                for c in 0..n {
                    acc += self.l0[(i, c)] * x[c];
                }
                self.rhs[(i, axis)] = beta * acc;
            }
        }
        // Cholesky in place: the workspace is moved into the factorisation and taken back.
        let chol = Cholesky::new_unchecked(std::mem::replace(&mut self.work, DMatrix::zeros(0, 0)));
        chol.solve_mut(&mut self.rhs);
        self.work = chol.unpack_dirty();
        // A non-positive pivot leaves a NaN (sqrt of a negative) or 0 on the factor's diagonal.
        if !(0..nu).all(|i| self.work[(i, i)] > 0.0) {
            return Err(ControlError::NotPositiveDefinite {
                controller,
                what: "beta^2 H0 + R",
            });
        }
        let mut moves = [0.0; AXES];
        for (axis, m) in moves.iter_mut().enumerate() {
            *m = -self.rhs[(0, axis)];
            // Guard: an overflowed move (a huge state) is an error, never a command.
            if !m.is_finite() {
                return Err(ControlError::NonFiniteOutput {
                    controller,
                    what: "optimal move",
                });
            }
        }
        Ok(moves)
    }
}
