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

mod controller;
mod loop_qp;
mod settings;
mod statistics;

pub(crate) use controller::Constrained;
pub use controller::{QpCommand, QpSnapshot};
pub use settings::{
    ConstraintSettings, Constraints, QpSolverKind, DEFAULT_QP_MAX_ITERATIONS, DEFAULT_TILT_FACES,
    MAX_QP_ITERATIONS, MAX_TILT_FACES, MIN_TILT_FACES,
};
pub use statistics::{
    QpIterations, QpLoopMetrics, QpLoopStats, QpMetrics, QpSolveTimes, QpStats, SolveTime,
};
