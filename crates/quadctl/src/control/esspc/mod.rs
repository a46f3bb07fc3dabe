//! E-SSPC: state-space predictive control on the linearised error model (paper §5, S13–S19).
//!
//! | code | paper | meaning | unit |
//! | --- | --- | --- | --- |
//! | `sigma` | σx, σy, σz | integrals of the position errors | m·s |
//! | `height` | height E-SSPC, paper (35) | x_z = [z̃, ż̃, σz], ũ_z = U1 − U1r | –, N |
//! | `x_axis`, `y_axis` | x–y E-SSPC, paper (36)–(37) | x_xy = [x̃, ẋ̃, σx, ỹ, ẏ̃, σy], ũ = ū − ūr | – |
//! | `thrust` | U1 | commanded thrust, clamped by the controller | N |
//! | `u_bar` | ū = [ūx, ūy] | desired horizontal thrust direction | – |
//!
//! One outer sample (S19), in order: the height move gives U1 = clamp(U1r + ũ_z*, limits); the
//! x–y moves, with B_xy evaluated at that U1, give ū = ūr + ũ_xy*; ū is tilt-limited and
//! inverted with the measured ψ to (φc, θc); ψc = ψr. Then each σ ← σ + Δt · (its error).
//!
//! The x–y model is block-diagonal and Q, R are diagonal, so the 6-state problem splits exactly
//! into two 3-state axes; with equal tunings (the default) both axes share one factorisation.

pub mod axis;
pub mod constrained;
pub mod dare;
pub mod prediction;

pub use axis::{AxisDesign, AxisMpc, Terminal};
pub use constrained::{
    ConstraintSettings, Constraints, QpCommand, QpIterations, QpLoopMetrics, QpLoopStats,
    QpMetrics, QpSnapshot, QpSolveTimes, QpSolverKind, QpStats, SolveTime,
};

use constrained::Constrained;

use super::integrator::{IntegralAction, Integrator};
use super::inversion::position_command;
use super::reference::{reference_inputs, ReferenceThrust};
use super::{check_position_inputs, CommandLimits, PositionCommand, PositionController};
use crate::error::{check, ConfigError, ControlError, ParamError};
use crate::model::VehicleParams;
use crate::signals::{Measurement, Reference};
use nalgebra::{Vector2, Vector3};

const NAME: &str = "E-SSPC position";

/// `[controller.esspc.height]`.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct HeightTuning {
    /// N2z.
    pub horizon: usize,
    /// Nuz.
    pub control_horizon: usize,
    /// diag(Qz) for [z̃, ż̃, σz].
    pub q: [f64; 3],
    /// Rz.
    pub r: f64,
}

impl Default for HeightTuning {
    /// N2z = Nuz = 3, Qz = diag(1, 0.8, 10), Rz = 0.05 (paper §6).
    fn default() -> Self {
        Self {
            horizon: 3,
            control_horizon: 3,
            q: [1.0, 0.8, 10.0],
            r: 0.05,
        }
    }
}

/// `[controller.esspc.xy]`.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct XyTuning {
    /// N2xy.
    pub horizon: usize,
    /// Nuxy.
    pub control_horizon: usize,
    /// diag(Qxy) for [x̃, ẋ̃, σx, ỹ, ẏ̃, σy].
    pub q: [f64; 6],
    /// diag(Rxy).
    pub r: [f64; 2],
}

impl Default for XyTuning {
    /// N2xy = Nuxy = 10, Qxy = diag(26, 35, 20, 26, 35, 20), Rxy = diag(75, 75) (paper §6).
    fn default() -> Self {
        Self {
            horizon: 10,
            control_horizon: 10,
            q: [26.0, 35.0, 20.0, 26.0, 35.0, 20.0],
            r: [75.0, 75.0],
        }
    }
}

/// `[controller.esspc]`.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct EsspcTuning {
    /// Terminal weight P (S18).
    pub terminal: Terminal,
    /// Which U1r the trajectory generator gives (S12).
    pub reference_thrust: ReferenceThrust,
    /// The height loop.
    pub height: HeightTuning,
    /// The x–y loop.
    pub xy: XyTuning,
    /// `none` ((S17) and the (S19) clamp) or `qp` (the condensed QP (S30)).
    pub constraints: Constraints,
    /// The QP solver (S32).
    pub qp_solver: QpSolverKind,
    /// Faces of the tilt polygon (S31), 4–64.
    pub tilt_faces: usize,
    /// Largest thrust rate [N/s] (S31); unset: no rate rows.
    pub thrust_rate_max_n_s: Option<f64>,
    /// Largest rate of each component of ū [1/s] (S31); unset: no rate rows.
    pub tilt_rate_max_s: Option<f64>,
    /// Iteration cap of the QP solver (S32), ≥ 1.
    pub qp_max_iterations: usize,
}

impl Default for EsspcTuning {
    /// The paper's tuning (§6), DARE terminal weight, `paper` reference thrust, no constraints
    /// in the optimisation (the defaults of [`ConstraintSettings`]).
    fn default() -> Self {
        let k = ConstraintSettings::default();
        Self {
            terminal: Terminal::default(),
            reference_thrust: ReferenceThrust::default(),
            height: HeightTuning::default(),
            xy: XyTuning::default(),
            constraints: k.constraints(),
            qp_solver: k.qp_solver(),
            tilt_faces: k.tilt_faces(),
            thrust_rate_max_n_s: k.thrust_rate_max_n_s(),
            tilt_rate_max_s: k.tilt_rate_max_s(),
            qp_max_iterations: k.qp_max_iterations(),
        }
    }
}

impl EsspcTuning {
    /// The constraint keys of the tuning as checked [`ConstraintSettings`] (S30–S32).
    ///
    /// # Errors
    /// A bad constraint key, named in full (`controller.esspc.tilt_faces`), as
    /// [`ConstraintSettings::new`] refuses it.
    pub fn constraint_settings(&self) -> Result<ConstraintSettings, ConfigError> {
        ConstraintSettings::new(
            self.constraints,
            self.qp_solver,
            self.tilt_faces,
            self.thrust_rate_max_n_s,
            self.tilt_rate_max_s,
            self.qp_max_iterations,
        )
    }
}

/// The E-SSPC position controller (height + x–y), with its integrals.
#[derive(Debug, Clone, PartialEq)]
pub struct Esspc {
    vehicle: VehicleParams,
    reference_thrust: ReferenceThrust,
    limits: CommandLimits,
    height: AxisMpc,
    x_axis: AxisMpc,
    /// `None`: the y axis shares the x axis's model (equal tunings).
    y_axis: Option<AxisMpc>,
    /// [σx, σy, σz] [m·s], integrated at Δt.
    sigma: Integrator,
    /// Δt [s].
    step: f64,
    /// The QPs of `constraints = "qp"` (S30–S32); `None`: (S17) + the (S19) clamp.
    constrained: Option<Box<Constrained>>,
}

impl Esspc {
    /// The controller for the design `vehicle`, updated every `step` = Δt \[s\].
    ///
    /// # Errors
    /// The first bad parameter, named in the tuning's terms (`height.horizon`, `xy.q[1]`,
    /// `terminal`, `step`); a bad constraint setting with its full key (`controller.esspc.tilt_faces`, (S31)–(S32)).
    pub fn new(
        vehicle: &VehicleParams,
        tuning: &EsspcTuning,
        limits: &CommandLimits,
        step: f64,
        integral: IntegralAction,
    ) -> Result<Self, ParamError> {
        let step = check::positive("step", step)?;
        let h = &tuning.height;
        check::non_negative_all("height.q", &h.q)?;
        check::positive("height.r", h.r)?;
        let xy = &tuning.xy;
        check::non_negative_all("xy.q", &xy.q)?;
        check::positive_all("xy.r", &xy.r)?;
        // A horizon is a key of its loop; the terminal weight is one key for both loops.
        let within = |prefix: &'static str| {
            move |e: ParamError| {
                if e.name == "terminal" {
                    e
                } else {
                    e.within(prefix)
                }
            }
        };
        let height = AxisMpc::new(&AxisDesign {
            step,
            integral: integral.enabled(),
            b_hover: step / vehicle.mass(),
            q: h.q,
            r: h.r,
            horizon: h.horizon,
            control_horizon: h.control_horizon,
            terminal: tuning.terminal,
        })
        .map_err(within("height"))?;
        let axis = |q: [f64; 3], r: f64| {
            AxisMpc::new(&AxisDesign {
                step,
                integral: integral.enabled(),
                b_hover: step * vehicle.gravity(),
                q,
                r,
                horizon: xy.horizon,
                control_horizon: xy.control_horizon,
                terminal: tuning.terminal,
            })
            .map_err(within("xy"))
        };
        let q_x = [xy.q[0], xy.q[1], xy.q[2]];
        let q_y = [xy.q[3], xy.q[4], xy.q[5]];
        let x_axis = axis(q_x, xy.r[0])?;
        let y_axis = if q_x == q_y && xy.r[0] == xy.r[1] {
            None
        } else {
            Some(axis(q_y, xy.r[1])?)
        };
        let unconstrained = Self {
            vehicle: *vehicle,
            reference_thrust: tuning.reference_thrust,
            limits: *limits,
            height,
            x_axis,
            y_axis,
            sigma: Integrator::new(step, integral)?,
            step,
            constrained: None,
        };
        // The constraint keys are named in full (`controller.esspc.tilt_faces`).
        Ok(unconstrained.with_constraints(&tuning.constraint_settings()?)?)
    }

    /// The same controller with the constraint settings of (S30–S32): with
    /// `constraints = "qp"` each loop's moves are the minimisers of its condensed QP under the
    /// limits of (S31), solved by `qp_solver`; with `"none"` the controller is unchanged.
    ///
    /// With `qp`, the `thrust_limited` / `tilt_limited` flags of a command (and so the
    /// anti-windup) also report a thrust row / tilt-polygon row of the first move that is
    /// active in the QP solution.
    ///
    /// # Errors
    /// A QP workspace that cannot be made for these horizons (key
    /// `controller.esspc.constraints`); the settings themselves are valid by construction.
    pub fn with_constraints(mut self, settings: &ConstraintSettings) -> Result<Self, ConfigError> {
        self.constrained = match settings.constraints() {
            Constraints::None => None,
            Constraints::Qp => Some(Box::new(Constrained::new(
                settings,
                self.step,
                self.height.control_horizon(),
                self.x_axis.control_horizon(),
            )?)),
        };
        Ok(self)
    }

    /// The constraint settings in force (`None` for `constraints = "none"`).
    pub fn constraint_settings(&self) -> Option<&ConstraintSettings> {
        self.constrained.as_ref().map(|c| c.settings())
    }

    /// Warm-starts each QP from the previous sample's active set, shifted one move (`true`, the
    /// default of (S32)), or starts it cold (`false`; for study: the solution is the same, the
    /// iterations are not). No effect without `qp`.
    pub fn set_qp_warm_start(&mut self, on: bool) {
        if let Some(c) = &mut self.constrained {
            c.set_warm_start(on);
        }
    }

    /// Sets the commands taken as sent at the previous sample — U1 \[N\] and ū — for the rate rows
    /// of (S31) (for tests, and for a controller taking over from another one). No effect
    /// without `qp`; a reset forgets them.
    pub fn set_previous_commands(&mut self, thrust: f64, u_bar: Vector2<f64>) {
        if let Some(c) = &mut self.constrained {
            c.set_previous(thrust, u_bar);
        }
    }

    /// The QP statistics of both loops since the last reset (`None` without `qp`).
    pub fn qp_stats(&self) -> Option<QpStats> {
        self.constrained.as_ref().map(|c| c.stats())
    }

    /// The QPs of the last update, `[height, x–y]`, with the warm starts prepared for the next
    /// one (`None` without `qp`). The x–y variables are all ũx moves, then all ũy moves.
    pub fn qp_snapshots(&self) -> Option<[QpSnapshot<'_>; 2]> {
        self.constrained.as_ref().map(|c| c.snapshots())
    }

    /// What the QPs of the last update commanded, before the (S19) guard (`None` without `qp`
    /// or before the first update).
    pub fn last_qp_command(&self) -> Option<QpCommand> {
        self.constrained.as_ref().and_then(|c| c.last())
    }

    /// The height axis.
    pub fn height(&self) -> &AxisMpc {
        &self.height
    }

    /// The x axis (and the y axis when they share a tuning).
    pub fn x_axis(&self) -> &AxisMpc {
        &self.x_axis
    }

    /// The y axis.
    pub fn y_axis(&self) -> &AxisMpc {
        self.y_axis.as_ref().unwrap_or(&self.x_axis)
    }

    /// [σx, σy, σz] [m·s].
    pub fn integral(&self) -> &Vector3<f64> {
        self.sigma.value()
    }

    /// Sets [σx, σy, σz] [m·s] (for tests and warm starts).
    pub fn set_integral(&mut self, sigma: Vector3<f64>) {
        self.sigma.set(sigma);
    }

    /// The x–y moves for scale β and the two axis states.
    fn xy_moves(&mut self, beta: f64, sx: &[f64], sy: &[f64]) -> Result<[f64; 2], ControlError> {
        match &mut self.y_axis {
            None => self.x_axis.first_moves(beta, [sx, sy], NAME),
            Some(y) => {
                let [ux] = self.x_axis.first_moves(beta, [sx], NAME)?;
                let [uy] = y.first_moves(beta, [sy], NAME)?;
                Ok([ux, uy])
            }
        }
    }
}

impl PositionController for Esspc {
    /// The QP statistics of both loops ([`QpStats`]) with `constraints = "qp"`.
    fn diagnostics(&self) -> crate::signals::Diagnostics {
        match self.qp_stats() {
            Some(stats) => crate::signals::Diagnostics::of(stats),
            None => crate::signals::Diagnostics::none(),
        }
    }

    fn reset(&mut self) {
        self.sigma.reset();
        if let Some(c) = &mut self.constrained {
            c.reset();
        }
    }

    fn update(&mut self, m: &Measurement, r: &Reference) -> Result<PositionCommand, ControlError> {
        check_position_inputs(NAME, m, r)?;
        let refs = reference_inputs(r, &self.vehicle, self.reference_thrust);
        let e = m.position - r.position;
        let e_dot = m.velocity - r.velocity;
        let n = self.height.states();
        let s = *self.sigma.value();

        // 1. Height: B_z = Δt cθcφ / m e2 → β = cθcφ of the measured attitude.
        let cos_tilt = m.eta[0].cos() * m.eta[1].cos();
        let x_z = &[e.z, e_dot.z, s.z][..n];
        let (u_z, thrust_at_qp_limit) = match &mut self.constrained {
            None => (self.height.first_moves(cos_tilt, [x_z], NAME)?[0], false),
            Some(c) => {
                c.height_move(&self.height, cos_tilt, x_z, refs.thrust, &self.limits, NAME)?
            }
        };
        let (thrust, clamped) = self.limits.clamp_thrust(refs.thrust + u_z);
        let thrust_limited = clamped || thrust_at_qp_limit;

        // 2. x–y: B_xy = Δt U1/m [e2 e5] → β = U1 / (m g), with the clamped U1.
        let beta = thrust / self.vehicle.hover_thrust();
        let (sx, sy) = (&[e.x, e_dot.x, s.x][..n], &[e.y, e_dot.y, s.y][..n]);
        let u_ref = Vector2::new(refs.ux, refs.uy);
        let ([u_x, u_y], tilt_at_qp_limit) = match &mut self.constrained {
            None => (self.xy_moves(beta, sx, sy)?, false),
            Some(c) => {
                let y_axis = self.y_axis.as_ref().unwrap_or(&self.x_axis);
                c.xy_moves(
                    &self.x_axis,
                    y_axis,
                    beta,
                    sx,
                    sy,
                    u_ref,
                    &self.limits,
                    NAME,
                )?
            }
        };
        let u_bar = Vector2::new(refs.ux + u_x, refs.uy + u_y);

        // 3–4. Tilt limit, inversion with the measured ψ; ψc from the path.
        let mut command = position_command(
            NAME,
            thrust,
            thrust_limited,
            u_bar,
            m.eta[2],
            r.yaw,
            self.limits.tilt_max(),
        )?;
        if let Some(c) = &mut self.constrained {
            command.tilt_limited |= tilt_at_qp_limit;
            let qp = QpCommand {
                thrust: refs.thrust + u_z,
                u_bar,
            };
            c.record(qp, thrust, self.limits.tilt_max());
        }
        // σ after the control of this sample (S13); anti-windup freezes σz at the thrust limit
        // and σx, σy at the tilt limit (docs/control.md §2).
        self.sigma.advance(&e, command.limited_axes());
        Ok(command)
    }
}
