//! The multi-rate loop of docs/simulation.md. One plant step k (t_k = k h), k = 0 … N − 1:
//!
//! 1. measure p, v, η (from q), η̇ = W⁻¹ ω;
//! 2. if k is a multiple of Δt/h: the position controller, with the path at t_k → U1, ηc;
//! 3. if k is a multiple of h_att/h: the attitude controller with the filter's state at t_k,
//!    then the filter advances (S20) → τηa;
//! 4. a controller error stops the run `controller_error` at t_k, a non-finite command
//!    `non_finite`; otherwise the actuator (S9) maps and clamps it — on the rotor plant the
//!    allocation (S27) turns it into rotor-speed commands —, held until the next update;
//! 5. RK4 from t_k to t_k+1 with the disturbances and the wind (S28) held at their value at t_k;
//!    q renormalised;
//! 6. the validity check (S11) on the new state; on failure the run stops at t_k+1.
//!
//! Nothing is allocated inside the loop: the trace and the timing buffers are reserved before it
//! (only a divergence formats its one-line explanation).

use super::sink::RowSink;
use super::termination::{DivergenceReason, Termination, ValidityLimits};
use super::timing::Timing;
use super::trace::{RotorRow, Trace, TraceRow};
use crate::control::esspc::QpStats;
use crate::control::{AttitudeReference, Controller, PositionCommand};
use crate::error::ControlError;
use crate::model::allocation::AllocationMode;
use crate::model::kinematics::wrap_angle;
use crate::model::{
    Actuation, AppliedInput, Disturbances, Measurement, PlantModel, PlantState, VehicleState,
};
use crate::path::{Path, PathSample};
use crate::wind::WindField;
use nalgebra::{Vector3, Vector4};
use std::time::Instant;

/// Every position update is timed, and every n-th attitude update: two clock reads cost
/// ≈ 50 ns, a tenth of a whole plant step, so timing all 40 000 inner updates of a circle run
/// would slow it by ~12 %; one in 8 still gives 5 000 samples for the median and p99 of
/// docs/metrics.md.
pub const ATTITUDE_TIMING_EVERY: u64 = 8;

/// Everything a run needs, built from a scenario or by hand.
#[derive(Debug)]
pub struct Simulation {
    /// Rates and duration.
    pub timing: Timing,
    /// The plant: ideal (S7–S9) or rotor-level (S24–S27).
    pub plant: PlantModel,
    /// Disturbances (S10).
    pub disturbances: Disturbances,
    /// The wind (S28–S29), sampled once per plant step (only the rotor plant feels it).
    pub wind: WindField,
    /// The reference path.
    pub path: Box<dyn Path>,
    /// The controller (any [`Controller`]; the scenario builds a [`crate::control::Cascade`]).
    pub controller: Box<dyn Controller>,
    /// The initial plant state (on the rotor plant with its rotor speeds, see
    /// [`PlantModel::initial_state`]; a [`PlantState`] converts with zero rotor speeds).
    pub initial: VehicleState,
    /// The validity set (S11).
    pub limits: ValidityLimits,
    /// Measure the wall time of the controller updates (docs/metrics.md "control time"): every
    /// position update and every [`ATTITUDE_TIMING_EVERY`]-th attitude update.
    pub measure_control_time: bool,
}

/// Wall times of the controller updates [µs].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ControlTimes {
    /// One entry per position update.
    pub position_us: Vec<f64>,
    /// One entry per timed attitude update (every [`ATTITUDE_TIMING_EVERY`]-th).
    pub attitude_us: Vec<f64>,
}

/// What a run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutput {
    /// Every row, k = 0 … N (up to the first bad row if the run diverged).
    pub trace: Trace,
    /// How it ended.
    pub termination: Termination,
    /// Measured controller update times (empty if not measured).
    pub control_times: ControlTimes,
    /// The rates the run used.
    pub timing: Timing,
    /// The controller's QP statistics (S30)–(S32), `None` unless it solves QPs
    /// ([`crate::control::Controller::qp_stats`]).
    pub qp_stats: Option<QpStats>,
    /// The allocation mode when the run flew the rotor plant (`None` on the ideal plant).
    pub allocation: Option<AllocationMode>,
}

/// How a run without a kept trace ended ([`Simulation::run_with`]).
#[derive(Debug, Clone, PartialEq)]
pub struct RunEnd {
    /// How it ended.
    pub termination: Termination,
    /// Measured controller update times (empty if not measured).
    pub control_times: ControlTimes,
    /// The rates the run used.
    pub timing: Timing,
    /// The controller's QP statistics, as [`RunOutput::qp_stats`].
    pub qp_stats: Option<QpStats>,
    /// The rotor plant's allocation mode, as [`RunOutput::allocation`].
    pub allocation: Option<AllocationMode>,
}

impl RunOutput {
    /// The output of a run whose rows a sink kept as `trace` ([`Simulation::run_with`]).
    pub fn new(trace: Trace, end: RunEnd) -> Self {
        Self {
            trace,
            termination: end.termination,
            control_times: end.control_times,
            timing: end.timing,
            qp_stats: end.qp_stats,
            allocation: end.allocation,
        }
    }
}

/// The commands in force.
#[derive(Clone, Copy)]
struct Held {
    position: PositionCommand,
    torque: Vector3<f64>,
    reference: AttitudeReference,
    actuation: Actuation,
    /// The wind held over the step [m/s, inertial].
    wind: Vector3<f64>,
}

impl Simulation {
    /// Runs the scenario from its initial state (controllers reset). Repeating a run gives a
    /// bit-identical trace.
    pub fn run(&mut self) -> RunOutput {
        // Reserve the whole trace up front so the loop never reallocates; if the allocator
        // refuses (a very long run), grow as needed instead of aborting.
        let mut rows = Vec::new();
        let _ = rows.try_reserve_exact(self.timing.steps() as usize + 1);
        let end = self.run_with(&mut rows);
        let trace = Trace {
            rows,
            plant_step: self.timing.plant_step(),
        };
        RunOutput::new(trace, end)
    }

    /// The rotor plant's allocation mode (`None` on the ideal plant): what a
    /// [`crate::metrics::MetricsAccumulator`] of this run needs to know.
    pub fn allocation(&self) -> Option<AllocationMode> {
        match &self.plant {
            PlantModel::Ideal { .. } => None,
            PlantModel::Rotors(r) => Some(r.allocator.mode()),
        }
    }

    /// Runs the scenario as [`Simulation::run`] does, handing each row to `sink` as it is
    /// produced instead of keeping a trace (rows k = 0 … N, or up to the first bad row): with
    /// a [`crate::metrics::MetricsAccumulator`] as the sink a run holds no trace at all. The
    /// rows are those of [`Simulation::run`], bit for bit.
    pub fn run_with(&mut self, sink: &mut impl RowSink) -> RunEnd {
        let timing = self.timing;
        let h = timing.plant_step();
        let n = timing.steps();
        let mut times = ControlTimes::default();
        if self.measure_control_time {
            times
                .position_us
                .reserve(((n / timing.position_every()) + 1) as usize);
            times
                .attitude_us
                .reserve(((n / timing.attitude_every()) + 1) as usize);
        }

        let mut state = self.initial;
        self.wind.reset();
        // The measurement of the current state, computed once per step (it also serves the
        // validity check of the step before).
        let (mut m, mut trig) = state.body.measure_with_trig();
        self.controller.reset(&m.eta);
        let mut held = Held {
            position: PositionCommand {
                thrust: 0.0,
                attitude: m.eta,
                thrust_limited: false,
                tilt_limited: false,
            },
            torque: Vector3::zeros(),
            reference: self.controller.attitude_reference(),
            actuation: Actuation {
                applied: AppliedInput::zero(),
                rotor_speed_commands: Vector4::zeros(),
                rotor_saturated: false,
                yaw_dropped: false,
            },
            wind: Vector3::zeros(),
        };
        let mut sample = self.path.sample(0.0);
        if let Some((reason, detail)) = self.check(&state, &m, &sample) {
            sink.push(&row(0, 0.0, &state, m.eta, &sample, &held, false));
            return self.finish(times, diverged(reason, 0.0, detail));
        }

        for k in 0..n {
            let t = timing.time(k);
            let position_update = k % timing.position_every() == 0;
            let mut failure: Option<ControlError> = None;
            if position_update {
                let start = self.measure_control_time.then(Instant::now);
                match self.controller.position_update(&m, &sample) {
                    Ok(c) => held.position = c,
                    Err(e) => {
                        held.position.thrust = f64::NAN;
                        held.position.attitude = Vector3::repeat(f64::NAN);
                        failure = Some(e);
                    }
                }
                if let Some(s) = start {
                    times.position_us.push(s.elapsed().as_secs_f64() * 1e6);
                }
            }
            let attitude_update = k % timing.attitude_every() == 0;
            if failure.is_none() && attitude_update {
                let timed = self.measure_control_time
                    && (k / timing.attitude_every()).is_multiple_of(ATTITUDE_TIMING_EVERY);
                let start = timed.then(Instant::now);
                let (reference, result) = self.controller.attitude_update(
                    &m,
                    &held.position.attitude,
                    held.actuation.applied.saturation.torque,
                );
                held.reference = reference;
                match result {
                    Ok(tau) => held.torque = tau,
                    Err(e) => {
                        held.torque = Vector3::repeat(f64::NAN);
                        failure = Some(e);
                    }
                }
                if let Some(s) = start {
                    times.attitude_us.push(s.elapsed().as_secs_f64() * 1e6);
                }
            }
            // Step 4: the commands must be finite before they reach the actuator.
            let finite = held.position.thrust.is_finite()
                && held.position.attitude.iter().all(|v| v.is_finite())
                && held.torque.iter().all(|v| v.is_finite());
            // (S9): mapped with the W of this step's η and clamped at an inner update, then held
            // (zero-order hold) until the next one. Every position update is also an inner
            // update (Δt is a multiple of h_att), so a new U1 is applied at once.
            if attitude_update || failure.is_some() {
                held.actuation = self
                    .plant
                    .actuate(&trig, held.position.thrust, &held.torque);
            }
            held.wind = self.wind.sample(k, t);
            sink.push(&row(k, t, &state, m.eta, &sample, &held, position_update));
            if let Some(cause) = failure {
                return self.finish(times, Termination::ControllerError { t, cause });
            }
            if !finite {
                let detail = format!(
                    "non-finite command (U1 = {}, ηc = {:?}, τηa = {:?})",
                    held.position.thrust,
                    held.position.attitude.as_slice(),
                    held.torque.as_slice()
                );
                return self.finish(times, diverged(DivergenceReason::NonFinite, t, detail));
            }

            let wrench = self.disturbances.wrench(k, t);
            state = self
                .plant
                .step(&state, &held.actuation, &held.wind, &wrench, h);
            let t_next = timing.time(k + 1);
            sample = self.path.sample(t_next);
            (m, trig) = state.body.measure_with_trig();
            if let Some((reason, detail)) = self.check(&state, &m, &sample) {
                held.reference = self.controller.attitude_reference();
                sink.push(&row(k + 1, t_next, &state, m.eta, &sample, &held, false));
                return self.finish(times, diverged(reason, t_next, detail));
            }
        }
        // Row N: the final state, the path at T, the filter's state as advanced by step N − 1,
        // the commands held from step N − 1; no controller runs at T.
        held.reference = self.controller.attitude_reference();
        sink.push(&row(
            n,
            timing.time(n),
            &state,
            m.eta,
            &sample,
            &held,
            false,
        ));
        self.finish(times, Termination::Completed)
    }

    fn finish(&self, control_times: ControlTimes, termination: Termination) -> RunEnd {
        RunEnd {
            termination,
            control_times,
            timing: self.timing,
            qp_stats: self.controller.qp_stats(),
            allocation: self.allocation(),
        }
    }

    /// (S11): finite, |φ|, |θ| < π/2 − 0.05, ‖p − p_ref‖ ≤ the limit.
    fn check(
        &self,
        state: &VehicleState,
        m: &Measurement,
        sample: &PathSample,
    ) -> Option<(DivergenceReason, String)> {
        if !state.is_finite() {
            return Some((
                DivergenceReason::NonFinite,
                "the plant state is not finite".to_string(),
            ));
        }
        let eta = m.eta;
        for (i, name) in [(0, "φ"), (1, "θ")] {
            if eta[i].abs() >= self.limits.max_tilt() {
                return Some((
                    DivergenceReason::Tilt,
                    format!(
                        "|{name}| = {:.4} rad reached the limit π/2 − 0.05 = {:.4} rad",
                        eta[i].abs(),
                        self.limits.max_tilt()
                    ),
                ));
            }
        }
        let d = state.body.position - sample.position;
        // Fast path: ‖d‖² well inside the limit (the 1 % margin is far above the rounding of
        // either form of ‖d‖), so the scaled norm below would not exceed it either.
        let n2 = d.norm_squared();
        let inside = 0.99 * self.limits.max_position_error();
        if n2 < inside * inside {
            return None;
        }
        // ‖d‖ scaled by its largest entry, so that a 1e200 m error does not overflow to ∞.
        let scale = d.amax();
        let error = if scale > 0.0 && scale.is_finite() {
            scale * (d / scale).norm()
        } else {
            scale
        };
        if error > self.limits.max_position_error() {
            return Some((
                DivergenceReason::Position,
                format!(
                    "position error {} m exceeds termination.max_position_error_m = {} m",
                    crate::error::show(&((error * 1e3).round() / 1e3)),
                    self.limits.max_position_error()
                ),
            ));
        }
        None
    }
}

fn diverged(reason: DivergenceReason, t: f64, detail: String) -> Termination {
    Termination::Diverged { reason, t, detail }
}

fn row(
    k: u64,
    t: f64,
    state: &VehicleState,
    eta: Vector3<f64>,
    sample: &PathSample,
    held: &Held,
    position_update: bool,
) -> TraceRow {
    // Logged ψ references are wrapped to (−π, π] (docs/simulation.md).
    let mut eta_ref = held.reference.eta;
    eta_ref[2] = wrap_angle(eta_ref[2]);
    let mut eta_cmd = held.position.attitude;
    eta_cmd[2] = wrap_angle(eta_cmd[2]);
    let body: &PlantState = &state.body;
    let a = &held.actuation;
    TraceRow {
        step: k,
        t,
        position: body.position,
        velocity: body.velocity,
        eta,
        body_rate: body.body_rate,
        position_ref: sample.position,
        velocity_ref: sample.velocity,
        eta_ref,
        thrust_cmd: held.position.thrust,
        torque_cmd: held.torque,
        thrust: a.applied.thrust,
        torque_body: a.applied.torque_body,
        eta_cmd,
        actuator_saturated: a.applied.saturation.any(),
        position_update,
        thrust_limited: position_update && held.position.thrust_limited,
        tilt_limited: position_update && held.position.tilt_limited,
        rotors: RotorRow {
            speeds: state.rotor_speeds,
            speed_commands: a.rotor_speed_commands,
            wind: held.wind,
            saturated: a.rotor_saturated,
            yaw_dropped: a.yaw_dropped,
        },
    }
}
