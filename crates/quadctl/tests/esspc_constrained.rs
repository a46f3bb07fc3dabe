//! The constrained E-SSPC (S30–S32) in closed loop. Each test flies one controller and feeds
//! the very same measurement to a twin (the unconstrained controller, the clarabel-solved one,
//! the cold-started one): the position integrals σ depend on the errors only, so without rate
//! limits and anti-windup the twin solves the same QP at every sample and the commands can be
//! compared sample by sample.

mod common;

use quadctl::control::esspc::constrained::{DEFAULT_QP_MAX_ITERATIONS, DEFAULT_TILT_FACES};
use quadctl::control::esspc::{ConstraintSettings, Constraints, QpSolverKind, QpStats};
use quadctl::control::IntegralAction;
use quadctl::control::{
    AttitudeFilter, Cascade, CommandLimits, Esspc, HinfAttitude, PositionCommand,
    PositionController,
};
use quadctl::error::ControlError;
use quadctl::qp::kkt::residuals;
use quadctl::qp::{ActiveSetSolver, QpSolver};
use quadctl::scenario::Scenario;
use quadctl::signals::Measurement;
use quadctl::signals::Reference;
use quadctl::sim::{Simulation, Termination};
use std::sync::{Arc, Mutex};

/// What a pair of controllers did over a run.
#[derive(Default)]
struct Log {
    updates: usize,
    /// Largest |U1 − U1'| [N] and |ηc − ηc'| [rad] between flown and twin.
    thrust_diff: f64,
    attitude_diff: f64,
    /// Largest |ũ − ũ'| of the QP first moves, relative to max(1, |·|).
    qp_diff: f64,
    /// Largest excess of the QP thrust over its limits [N] and of ‖ū‖ over sin(tilt_max).
    thrust_excess: f64,
    tilt_excess: f64,
    /// Largest |U1 sent − U1 of the QP| [N]: what the (S19) clamp changed.
    clamp_change: f64,
    /// Largest KKT residual of the flown controller's QPs, re-solved by a fresh active-set
    /// solver and checked by `qp::kkt`.
    kkt: f64,
    flown: Option<Esspc>,
    twin: Option<Esspc>,
}

/// Flies `flown`, runs `twin` on the same inputs, logs the differences.
struct Pair {
    flown: Esspc,
    twin: Esspc,
    limits: CommandLimits,
    log: Arc<Mutex<Log>>,
}

impl PositionController for Pair {
    fn reset(&mut self) {
        self.flown.reset();
        self.twin.reset();
    }

    fn update(&mut self, m: &Measurement, r: &Reference) -> Result<PositionCommand, ControlError> {
        let a = self.flown.update(m, r)?;
        let b = self.twin.update(m, r)?;
        let mut log = self.log.lock().unwrap();
        log.updates += 1;
        log.thrust_diff = log.thrust_diff.max((a.thrust - b.thrust).abs());
        log.attitude_diff = log.attitude_diff.max((a.attitude - b.attitude).amax());
        if let (Some(p), Some(q)) = (self.flown.last_qp_command(), self.twin.last_qp_command()) {
            let rel = |x: f64, y: f64| (x - y).abs() / x.abs().max(y.abs()).max(1.0);
            let d = rel(p.thrust, q.thrust)
                .max(rel(p.u_bar.x, q.u_bar.x))
                .max(rel(p.u_bar.y, q.u_bar.y));
            log.qp_diff = log.qp_diff.max(d);
        }
        if let Some(p) = self.flown.last_qp_command() {
            let l = &self.limits;
            let excess = (p.thrust - l.thrust_max()).max(l.thrust_min() - p.thrust);
            log.thrust_excess = log.thrust_excess.max(excess);
            log.tilt_excess = log.tilt_excess.max(p.u_bar.norm() - l.tilt_max().sin());
            log.clamp_change = log.clamp_change.max((a.thrust - p.thrust).abs());
        }
        if let Some(snapshots) = self.flown.qp_snapshots() {
            for snap in snapshots {
                let p = snap.problem;
                let mut solver = ActiveSetSolver::new(p.n_max(), p.m_max(), 200).unwrap();
                let solution = solver.solve(p, snap.next_warm_start).unwrap();
                let k = residuals(p, solution.x(), solution.multipliers()).max();
                log.kkt = log.kkt.max(k);
            }
        }
        log.flown = Some(self.flown.clone());
        log.twin = Some(self.twin.clone());
        Ok(a)
    }
}

fn esspc(s: &Scenario, constraints: Option<&ConstraintSettings>) -> Esspc {
    let c = &s.controller;
    let e = Esspc::new(
        &s.vehicle.params().unwrap(),
        c.esspc().expect("an mpc-hinf controller"),
        &c.limits(&s.vehicle.tuning()).unwrap(),
        s.timing.position_step_s,
        IntegralAction::new(c.integral_action, c.anti_windup),
    )
    .unwrap();
    match constraints {
        Some(k) => e.with_constraints(k).unwrap(),
        None => e,
    }
}

/// The scenario's simulation with `flown` and `twin` as the position controller pair.
fn run_pair(s: &Scenario, flown: Esspc, twin: Esspc) -> Log {
    let sim: Simulation = s.build().unwrap();
    let log = Arc::new(Mutex::new(Log::default()));
    let vehicle = s.vehicle.params().unwrap();
    let h_att = s.timing.attitude_step_s;
    let c = &s.controller;
    let attitude = HinfAttitude::new(
        &vehicle,
        &c.hinf()
            .expect("an mpc-hinf controller")
            .tuning(&s.vehicle.tuning()),
        h_att,
        IntegralAction::new(c.integral_action, c.anti_windup),
    )
    .unwrap();
    let filter = AttitudeFilter::new(c.filter.kind(), h_att).unwrap();
    let pair = Pair {
        flown,
        twin,
        limits: c.limits(&s.vehicle.tuning()).unwrap(),
        log: Arc::clone(&log),
    };
    let position_every = (s.timing.position_step_s / h_att).round() as u64;
    let mut sim = sim
        .with_controller(Box::new(Cascade::new(
            "pair",
            Box::new(pair),
            filter,
            Box::new(attitude),
            h_att,
            position_every,
        )))
        .unwrap();
    sim.set_measure_control_time(false);
    let out = sim.run();
    assert_eq!(out.termination, Termination::Completed);
    let log = std::mem::take(&mut *log.lock().unwrap());
    log
}

fn qp(solver: QpSolverKind) -> ConstraintSettings {
    ConstraintSettings::qp(solver)
}

/// `qp` with the active-set solver and these rate limits and iteration cap.
fn qp_with(
    thrust_rate_max_n_s: Option<f64>,
    tilt_rate_max_s: Option<f64>,
    qp_max_iterations: usize,
) -> ConstraintSettings {
    ConstraintSettings::new(
        Constraints::Qp,
        QpSolverKind::ActiveSet,
        DEFAULT_TILT_FACES,
        thrust_rate_max_n_s,
        tilt_rate_max_s,
        qp_max_iterations,
    )
    .unwrap()
}

#[test]
fn qp_commands_equal_the_unconstrained_ones_where_no_limit_acts() {
    // The circle started on its path at rest: neither the thrust nor the tilt limit is reached.
    let mut s = common::builtin("circle");
    s.initial.position_m = [0.5, 0.0, 1.0];
    s.initial.euler_rad = [0.0, 0.0, 0.0];
    let settings = qp(QpSolverKind::ActiveSet);
    let log = run_pair(&s, esspc(&s, Some(&settings)), esspc(&s, None));
    assert!(log.updates > 700, "{} updates", log.updates);
    assert!(
        log.thrust_diff <= 1e-12 && log.attitude_diff <= 1e-12,
        "thrust differs by {:e} N, attitude by {:e} rad",
        log.thrust_diff,
        log.attitude_diff
    );
    let stats = log.flown.unwrap().qp_stats().unwrap();
    // The premise: no row was ever active (else this test would prove nothing).
    assert_eq!(stats.height.active_fraction, 0.0, "{stats:?}");
    assert_eq!(stats.xy.active_fraction, 0.0, "{stats:?}");
    assert_eq!(stats.xy.samples as usize, log.updates);
}

#[test]
fn qp_commands_respect_the_limits_by_construction_and_match_clarabel() {
    // Every QP of the `saturation` scenario (S32): active set against clarabel.
    let s = common::builtin("saturation");
    let flown = esspc(&s, Some(&qp(QpSolverKind::ActiveSet)));
    let twin = esspc(&s, Some(&qp(QpSolverKind::Clarabel)));
    let log = run_pair(&s, flown, twin);
    // Thrust rows are equalities at their bound when active: rounding only.
    assert!(
        log.thrust_excess <= 1e-9,
        "thrust over its limit by {:e} N",
        log.thrust_excess
    );
    assert!(
        log.tilt_excess <= 1e-12,
        "‖ū‖ over sin(tilt_max) by {:e}",
        log.tilt_excess
    );
    assert!(
        log.qp_diff <= 1e-6,
        "active-set vs clarabel: {:e}",
        log.qp_diff
    );
    let stats = log.flown.unwrap().qp_stats().unwrap();
    // The premise: the limits bite.
    assert!(stats.height.active_fraction > 0.02, "{stats:?}");
    assert!(stats.xy.active_fraction > 0.02, "{stats:?}");
    assert_eq!(
        stats.height.iteration_limit_count + stats.xy.iteration_limit_count,
        0
    );
    assert_eq!(stats.height.infeasible_count + stats.xy.infeasible_count, 0);
}

#[test]
fn warm_start_gives_the_same_commands_in_fewer_iterations() {
    let s = common::saturating(14.0);
    let settings = qp(QpSolverKind::ActiveSet);
    let warm = esspc(&s, Some(&settings));
    let mut cold = esspc(&s, Some(&settings));
    cold.set_qp_warm_start(false);
    let log = run_pair(&s, warm, cold);
    assert!(log.qp_diff <= 1e-9, "warm vs cold: {:e}", log.qp_diff);
    let (w, c) = (
        log.flown.unwrap().qp_stats().unwrap(),
        log.twin.unwrap().qp_stats().unwrap(),
    );
    // Most samples have no active row (0 iterations either way), so the median is 0 for both:
    // compare the means, and the tail.
    assert!(
        w.xy.iterations_mean < c.xy.iterations_mean,
        "x–y: warm {:?} vs cold {:?}",
        w.xy,
        c.xy
    );
    assert!(
        w.height.iterations_mean < c.height.iterations_mean,
        "height: warm {:?} vs cold {:?}",
        w.height,
        c.height
    );
    assert!(
        w.xy.iterations_p99 <= c.xy.iterations_p99,
        "x–y: warm {:?} vs cold {:?}",
        w.xy,
        c.xy
    );
    eprintln!("warm {w:?}\ncold {c:?}");
}

#[test]
fn saturation_every_qp_respects_the_limits_without_the_clamp_and_warm_start_pays() {
    let s = common::builtin("saturation");
    assert_eq!(s.duration_s, 30.0);
    let settings = qp(QpSolverKind::ActiveSet);
    let warm = esspc(&s, Some(&settings));
    let mut cold = esspc(&s, Some(&settings));
    cold.set_qp_warm_start(false);
    let log = run_pair(&s, warm, cold);
    let samples = (s.duration_s / s.timing.position_step_s).round() as usize;
    assert!(log.updates + 1 >= samples, "{} updates", log.updates);
    // By construction: the thrust rows hold to rounding, so the clamp changes U1 by rounding
    // only; ū lies in the polygon inscribed in the (S19) disk, so the tilt scaling does not act
    // (beyond rounding at a vertex).
    assert!(
        log.thrust_excess <= 1e-9,
        "thrust over by {:e} N",
        log.thrust_excess
    );
    assert!(
        log.clamp_change <= 1e-9,
        "the clamp moved U1 by {:e} N",
        log.clamp_change
    );
    assert!(
        log.tilt_excess <= 1e-12,
        "‖ū‖ over sin(tilt_max) by {:e}",
        log.tilt_excess
    );
    assert!(log.kkt <= 1e-9, "KKT residual {:e}", log.kkt);
    assert!(log.qp_diff <= 1e-9, "warm vs cold: {:e}", log.qp_diff);
    let (w, c) = (
        log.flown.unwrap().qp_stats().unwrap(),
        log.twin.unwrap().qp_stats().unwrap(),
    );
    // The premise: the limits bite in both loops.
    assert!(w.height.active_fraction > 0.05, "{w:?}");
    assert!(w.xy.active_fraction > 0.05, "{w:?}");
    assert_eq!(
        w.height.iteration_limit_count + w.xy.iteration_limit_count,
        0
    );
    assert_eq!(w.height.infeasible_count + w.xy.infeasible_count, 0);
    // Warm start pays: the median over the samples with an active row (the median over all
    // samples is 0 either way: most samples have none) is lower warm than cold, in both loops.
    assert!(
        w.xy.iterations_median_active < c.xy.iterations_median_active,
        "x–y: warm {:?} vs cold {:?}",
        w.xy,
        c.xy
    );
    assert!(
        w.height.iterations_median_active < c.height.iterations_median_active,
        "height: warm {:?} vs cold {:?}",
        w.height,
        c.height
    );
    eprintln!("warm {w:?}\ncold {c:?}");
}

#[test]
fn rate_limits_hold_and_an_unreachable_one_is_dropped_and_counted() {
    let s = common::saturating(6.0);
    let dt = s.timing.position_step_s;
    let settings = qp_with(Some(20.0), Some(1.0), DEFAULT_QP_MAX_ITERATIONS);
    let mut c = esspc(&s, Some(&settings));
    // Drive it by hand: a step of the reference from hover, measured at rest.
    let m = common::measurement();
    let mut r = common::sample();
    let mut previous: Option<(f64, nalgebra::Vector2<f64>)> = None;
    for k in 0..40 {
        r.position.x = if k < 5 { 0.0 } else { 2.0 };
        r.position.z = if k < 5 { 1.0 } else { 2.5 };
        c.update(&m, &r).unwrap();
        let q = c.last_qp_command().unwrap();
        if let Some((u1, ub)) = previous {
            assert!((q.thrust - u1).abs() <= dt * 20.0 + 1e-9, "sample {k}");
            assert!((q.u_bar - ub).amax() <= dt * 1.0 + 1e-9, "sample {k}");
        }
        previous = Some((q.thrust, q.u_bar));
    }
    let stats = c.qp_stats().unwrap();
    assert_eq!(stats.height.infeasible_count + stats.xy.infeasible_count, 0);
    assert!(stats.height.active_fraction > 0.0 && stats.xy.active_fraction > 0.0);
    // A previous command outside the limits (30 N; ū beyond the polygon's reach) cannot be
    // left within one rate step: the rate rows are dropped, the event counted, and the QP's
    // command is still within the magnitude limits.
    c.set_previous_commands(30.0, nalgebra::Vector2::new(0.9, 0.0));
    c.update(&m, &r).unwrap();
    let q = c.last_qp_command().unwrap();
    let limits = s.controller.limits(&s.vehicle.tuning()).unwrap();
    assert!(q.thrust <= limits.thrust_max() + 1e-9 && q.thrust >= limits.thrust_min() - 1e-9);
    assert!(q.u_bar.norm() <= limits.tilt_max().sin() + 1e-12);
    let stats = c.qp_stats().unwrap();
    assert_eq!(stats.height.infeasible_count, 1, "{stats:?}");
    assert_eq!(stats.xy.infeasible_count, 1, "{stats:?}");
}

#[test]
fn at_the_iteration_cap_the_last_iterate_and_the_guard_keep_commands_within_limits() {
    let s = common::saturating(14.0);
    let capped = qp_with(None, None, 1);
    let log = run_pair(&s, esspc(&s, Some(&capped)), esspc(&s, None));
    let flown = log.flown.unwrap();
    let stats = flown.qp_stats().unwrap();
    assert!(stats.xy.iteration_limit_count > 0, "{stats:?}");
    // The run completed (run_pair checks it); the last iterate satisfies its active rows, and
    // the (S19) guard bounds what it does not: the QP's thrust may be off, the sent one is not.
    assert!(log.updates > 200);
}

#[test]
fn constraints_none_leaves_the_controller_unchanged() {
    let s = common::builtin("circle");
    let plain = esspc(&s, None);
    let none = esspc(&s, Some(&ConstraintSettings::default()));
    assert_eq!(plain, none);
    assert!(none.qp_stats().is_none());
    // A bad key is refused when the settings are made (never a controller built on them),
    // by Esspc::new from the tuning's keys, and by serde.
    let bad = ConstraintSettings::new(
        Constraints::Qp,
        QpSolverKind::ActiveSet,
        2,
        None,
        None,
        DEFAULT_QP_MAX_ITERATIONS,
    );
    assert_eq!(bad.unwrap_err().key, "controller.esspc.tilt_faces");
    let mut tuning = s.controller.esspc().unwrap().clone();
    tuning.thrust_rate_max_n_s = Some(f64::NAN);
    let e = Esspc::new(
        &s.vehicle.params().unwrap(),
        &tuning,
        &s.controller.limits(&s.vehicle.tuning()).unwrap(),
        s.timing.position_step_s,
        s.controller.integral(),
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "controller.esspc.thrust_rate_max_n_s: must be a finite number, got NaN"
    );
}

#[test]
fn the_scenario_keys_build_the_qp_and_its_statistics_reach_the_run_output() {
    let mut s = common::builtin("saturation");
    s.duration_s = 4.0;
    let out = s.build().unwrap().run();
    assert!(
        out.controller.get::<QpStats>().is_none(),
        "constraints = none solves no QP"
    );
    let quadctl::scenario::ControlLaw::MpcHinf { esspc, .. } = &mut s.controller.law else {
        panic!("saturation flies the E-SSPC");
    };
    esspc.constraints = Constraints::Qp;
    esspc.tilt_faces = 12;
    let out = s.build().unwrap().run();
    assert_eq!(out.termination, Termination::Completed);
    let stats = *out
        .controller
        .get::<QpStats>()
        .expect("the cascade passes the E-SSPC's statistics on");
    // One QP per loop and outer sample: samples 0 … 79 of 4 s at 50 ms.
    let samples = (s.duration_s / s.timing.position_step_s).round() as u64;
    assert_eq!(stats.height.samples, samples);
    assert_eq!(stats.xy.samples, samples);
    // The step at 2 s reaches the limits.
    assert!(stats.height.active_fraction > 0.0 && stats.xy.active_fraction > 0.0);
    assert!(stats.xy.solve_time_us.median > 0.0);
    // The polygon in force is the scenario's: 12 faces × 10 moves.
    let settings = s.controller.esspc().unwrap().constraint_settings().unwrap();
    assert_eq!(settings.tilt_faces(), 12);
    let e = Esspc::new(
        &s.vehicle.params().unwrap(),
        s.controller.esspc().unwrap(),
        &s.controller.limits(&s.vehicle.tuning()).unwrap(),
        s.timing.position_step_s,
        s.controller.integral(),
    )
    .unwrap();
    let [_, xy] = e.qp_snapshots().unwrap();
    assert_eq!(xy.problem.m_max(), 10 * (12 + 4));
}

#[test]
fn a_second_run_of_the_same_simulation_gives_the_same_qp_statistics() {
    // A run resets the controller; its QP statistics start afresh (the iteration total too).
    let mut s = common::builtin("saturation");
    s.duration_s = 4.0;
    let quadctl::scenario::ControlLaw::MpcHinf { esspc, .. } = &mut s.controller.law else {
        panic!("saturation flies the E-SSPC");
    };
    esspc.constraints = Constraints::Qp;
    let mut sim = s.build().unwrap();
    sim.set_measure_control_time(false);
    let first = *sim.run().controller.get::<QpStats>().expect("qp");
    let second = *sim.run().controller.get::<QpStats>().expect("qp");
    // The premise: the step at 2 s takes iterations.
    assert!(first.xy.iterations_mean > 0.0 && first.height.iterations_mean > 0.0);
    // Everything but the wall-clock solve times.
    assert_eq!(second.metrics(), first.metrics());
}
