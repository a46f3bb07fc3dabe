//! The constrained part of an E-SSPC (S30–S31): fills both loops' QPs from the axis models,
//! the (S31) limits and the commands of the previous sample, and hands back the first moves.

use super::loop_qp::{qp_error, void_rows, LoopQp};
use super::settings::ConstraintSettings;
use super::statistics::QpStats;
use crate::control::esspc::axis::AxisMpc;
use crate::control::CommandLimits;
use crate::error::{ConfigError, ControlError, Rule};
use crate::qp::{QpError, QpProblem};
use nalgebra::Vector2;

/// What the QPs of the last sample commanded, before the (S19) guard.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QpCommand {
    /// U1r + ũ_z*(0) \[N\].
    pub thrust: f64,
    /// ū_r + ũ_xy*(0) [–].
    pub u_bar: Vector2<f64>,
}

/// One loop's QP as last solved, and the warm start prepared for the next sample (for
/// analysis, tests and benchmarks: the problem can be handed to any [`QpSolver`](crate::qp::QpSolver)).
#[derive(Debug, Clone, Copy)]
pub struct QpSnapshot<'a> {
    /// H, f, C, d of the last solve (the rows in use: rate rows dropped if they were).
    pub problem: &'a QpProblem,
    /// The last solution's active set shifted one move: the next sample's warm start.
    pub next_warm_start: &'a [usize],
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
        let faces = settings.tilt_faces();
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
        let rate = self.settings.thrust_rate_max_n_s();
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
        let rate = self.settings.tilt_rate_max_s();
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
