//! The attitude-reference filter (S20): a critically damped third-order filter per axis that
//! turns the outer loop's piecewise-constant command ηc into a smooth reference (ηr, η̇r, η̈r).
//!
//! ```text
//! ηf⃛ = ωf³ (ηc − ηf) − 3 ωf² η̇f − 3 ωf η̈f,    ηr = ηf, η̇r = η̇f, η̈r = η̈f
//! ```
//!
//! Exact zero-order-hold discretisation over h_att. With A the companion matrix of (s + ωf)³,
//! N = A + ωf I is nilpotent (Cayley–Hamilton: N³ = 0), so
//! Φ = e^{A h} = e^{−ωf h} (I + N h + N² h²/2) exactly, and, because [ηc, 0, 0] is the
//! equilibrium for a held ηc, Γ = (I − Φ) e1.
//!
//! Order within an inner update: **use, then advance** — the controller receives the state at
//! t_k, then the filter is advanced to t_k + h_att with ηc(t_k) held.

use crate::error::{check, ParamError, Rule};
use crate::model::kinematics::wrap_angle;
use nalgebra::{Matrix3, Vector3};

/// The reference the attitude loop tracks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttitudeReference {
    /// ηr \[rad\].
    pub eta: Vector3<f64>,
    /// η̇r [rad/s].
    pub eta_dot: Vector3<f64>,
    /// η̈r [rad/s²].
    pub eta_ddot: Vector3<f64>,
}

impl AttitudeReference {
    /// A constant reference at `eta` \[rad\].
    pub fn constant(eta: Vector3<f64>) -> Self {
        Self {
            eta,
            eta_dot: Vector3::zeros(),
            eta_ddot: Vector3::zeros(),
        }
    }
}

/// Which filter (`controller.filter.kind`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FilterKind {
    /// (S20) with bandwidth ωf [rad/s].
    ThirdOrder {
        /// ωf [rad/s].
        omega: f64,
    },
    /// ηr = ηc, zero derivatives.
    None,
}

/// The filter of the three axes.
#[derive(Debug, Clone, PartialEq)]
pub struct AttitudeFilter {
    kind: FilterKind,
    /// Transition matrix Φ of one axis over h_att.
    transition: Matrix3<f64>,
    /// Input vector Γ of one axis over h_att.
    input: Vector3<f64>,
    /// Rows ηf, η̇f, η̈f; one column per axis (φ, θ, ψ).
    state: Matrix3<f64>,
    /// Per axis, the bit patterns of the last advanced column with a subnormal derivative and
    /// its command, and the column they produced: an axis at a fixed point (e.g. a held yaw whose η̇f, η̈f have decayed to a
    /// subnormal fixed point, where every multiply costs a microcode assist) reuses the result
    /// instead of recomputing it — the same IEEE operations on the same inputs, so bit-identical.
    memo: [Option<([u64; 4], Vector3<f64>)>; 3],
}

impl AttitudeFilter {
    /// A filter of `kind` updated every `h_att` \[s\]. Starts at rest at η = 0; call
    /// [`AttitudeFilter::reset`] with the measured attitude before a run.
    ///
    /// # Errors
    /// `h_att` (parameter `step`) or ωf (`omega`) not finite and > 0, or ωf h_att so large that
    /// Φ of (S20) overflows (`omega`).
    pub fn new(kind: FilterKind, h_att: f64) -> Result<Self, ParamError> {
        check::positive("step", h_att)?;
        let (transition, input) = match kind {
            FilterKind::ThirdOrder { omega } => {
                check::positive("omega", omega)?;
                let (phi, gamma) = Self::discretise(omega, h_att);
                // ωf h so large that the polynomial of Φ overflows before e^{−ωf h} reaches 0.
                if !phi.iter().chain(gamma.iter()).all(|v| v.is_finite()) {
                    return Err(ParamError::new(
                        "omega",
                        Rule::Other(format!(
                            "omega = {} rad/s at a step of {} s overflows the discretisation \
                             of (S20)",
                            crate::error::show(&omega),
                            crate::error::show(&h_att)
                        )),
                    ));
                }
                (phi, gamma)
            }
            FilterKind::None => (Matrix3::zeros(), Vector3::zeros()),
        };
        Ok(Self {
            kind,
            transition,
            input,
            state: Matrix3::zeros(),
            memo: [None; 3],
        })
    }

    /// Φ and Γ of (S20) for bandwidth `omega` [rad/s] and step `h` \[s\], in closed form.
    pub fn discretise(omega: f64, h: f64) -> (Matrix3<f64>, Vector3<f64>) {
        let w = omega;
        let companion = Matrix3::new(
            0.0,
            1.0,
            0.0,
            0.0,
            0.0,
            1.0,
            -w * w * w,
            -3.0 * w * w,
            -3.0 * w,
        );
        let n = companion + Matrix3::identity() * w;
        let phi = ((-w * h).exp()) * (Matrix3::identity() + n * h + n * n * (0.5 * h * h));
        let gamma = (Matrix3::identity() - phi).column(0).into_owned();
        (phi, gamma)
    }

    /// Φ of one axis.
    pub fn transition(&self) -> &Matrix3<f64> {
        &self.transition
    }

    /// Γ of one axis.
    pub fn input(&self) -> &Vector3<f64> {
        &self.input
    }

    /// ηf = `eta` (the measured attitude), η̇f = η̈f = 0.
    pub fn reset(&mut self, eta: &Vector3<f64>) {
        self.memo = [None; 3];
        self.state = Matrix3::zeros();
        self.state.set_row(0, &eta.transpose());
    }

    /// The current state (ηr, η̇r, η̈r).
    pub fn current(&self) -> AttitudeReference {
        AttitudeReference {
            eta: self.state.row(0).transpose(),
            eta_dot: self.state.row(1).transpose(),
            eta_ddot: self.state.row(2).transpose(),
        }
    }

    /// One inner update with the held command `eta_c` \[rad\]: returns the reference at t_k, then
    /// advances to t_k + h_att (use, then advance). ψc is first unwrapped to within π of ψf,
    /// so a command crossing ±π does not send the filter the long way round. With
    /// [`FilterKind::None`] the command itself is returned, with zero derivatives.
    pub fn update(&mut self, eta_c: &Vector3<f64>) -> AttitudeReference {
        match self.kind {
            FilterKind::None => {
                self.state = Matrix3::zeros();
                self.state.set_row(0, &eta_c.transpose());
                self.current()
            }
            FilterKind::ThirdOrder { .. } => {
                let used = self.current();
                let mut command = *eta_c;
                command[2] = self.state[(0, 2)] + wrap_angle(eta_c[2] - self.state[(0, 2)]);
                // Column j of Φ S + Γ cᵀ is Φ S·j + Γ c_j (the same products and sums per entry
                // as the matrix form).
                for (j, memo) in self.memo.iter_mut().enumerate() {
                    let column: Vector3<f64> = self.state.column(j).into_owned();
                    let advance =
                        |column: &Vector3<f64>| self.transition * column + self.input * command[j];
                    // Only a column with a subnormal derivative is looked up (and remembered):
                    // the comparison would cost more than the update of a normal column.
                    let next = if column[1].is_subnormal() || column[2].is_subnormal() {
                        let key = [
                            column[0].to_bits(),
                            column[1].to_bits(),
                            column[2].to_bits(),
                            command[j].to_bits(),
                        ];
                        match memo {
                            Some((k, out)) if *k == key => *out,
                            _ => {
                                let out = advance(&column);
                                *memo = Some((key, out));
                                out
                            }
                        }
                    } else {
                        advance(&column)
                    };
                    self.state.set_column(j, &next);
                }
                used
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reused_columns_are_bit_identical_to_the_matrix_update() {
        // A held command long enough for the decaying derivatives to reach their subnormal
        // fixed point (the case the per-axis reuse serves), compared bit for bit with
        // Φ S + Γ cᵀ computed as a whole matrix.
        let (w, h) = (30.0, 0.001);
        let mut f = AttitudeFilter::new(FilterKind::ThirdOrder { omega: w }, h).unwrap();
        let (phi, gamma) = AttitudeFilter::discretise(w, h);
        let start = Vector3::new(0.1, -0.2, 0.3);
        f.reset(&start);
        let mut s = Matrix3::zeros();
        s.set_row(0, &start.transpose());
        let mut subnormal_seen = false;
        for k in 0..60_000 {
            let c = if k < 30_000 {
                Vector3::new(0.2 * (k as f64 * 1e-3).sin(), -0.1, 0.0)
            } else {
                Vector3::new(0.05, -0.1, 0.0)
            };
            f.update(&c);
            let mut cmd = c;
            cmd[2] = s[(0, 2)] + wrap_angle(c[2] - s[(0, 2)]);
            s = phi * s + gamma * nalgebra::RowVector3::new(cmd[0], cmd[1], cmd[2]);
            subnormal_seen |= s.iter().any(|v| v.is_subnormal());
            let same = f
                .state
                .iter()
                .zip(s.iter())
                .all(|(a, b)| a.to_bits() == b.to_bits());
            assert!(same, "step {k}: {:?} vs {:?}", f.state, s);
        }
        assert!(
            subnormal_seen,
            "the held axes never reached subnormal values"
        );
    }

    #[test]
    fn discretisation_matches_matrix_exponential_series() {
        // Independent check: Taylor series of e^{A h} to 30 terms (h small, converges fast).
        let (w, h) = (30.0, 0.004);
        let a = Matrix3::new(
            0.0,
            1.0,
            0.0,
            0.0,
            0.0,
            1.0,
            -w * w * w,
            -3.0 * w * w,
            -3.0 * w,
        );
        let mut term = Matrix3::identity();
        let mut sum = Matrix3::identity();
        for k in 1..30 {
            term = term * a * h / k as f64;
            sum += term;
        }
        let (phi, _) = AttitudeFilter::discretise(w, h);
        assert!((phi - sum).amax() < 1e-10, "{}", phi - sum);
    }

    #[test]
    fn step_peak_acceleration_is_0_2306_omega_squared() {
        // docs/control.md §3: a step Δ gives a peak η̈r of 0.2306 ωf² Δ (continuous time; at 1 ms the
        // sampled peak is within 0.1 %).
        let mut f = AttitudeFilter::new(FilterKind::ThirdOrder { omega: 30.0 }, 1e-4).unwrap();
        f.reset(&Vector3::zeros());
        let mut peak: f64 = 0.0;
        for _ in 0..20_000 {
            peak = peak.max(f.update(&Vector3::new(1.0, 0.0, 0.0)).eta_ddot[0]);
        }
        assert!((peak / 900.0 - 0.2306).abs() < 2e-4, "{}", peak / 900.0);
        assert!((f.current().eta[0] - 1.0).abs() < 1e-9);
    }

    #[test]
    fn yaw_command_is_unwrapped_towards_the_filter_state() {
        let mut f = AttitudeFilter::new(FilterKind::ThirdOrder { omega: 30.0 }, 1e-3).unwrap();
        f.reset(&Vector3::new(0.0, 0.0, 3.1));
        for _ in 0..2000 {
            f.update(&Vector3::new(0.0, 0.0, -3.1));
        }
        // −3.1 is 0.083 rad from 3.1 the short way: the filter settles at 2π − 3.1.
        let psi = f.current().eta[2];
        assert!(
            (psi - (2.0 * std::f64::consts::PI - 3.1)).abs() < 1e-9,
            "{psi}"
        );
    }
}
