//! Hardening: divergence ends a run with its reason and its data; controllers refuse
//! non-finite inputs with a typed error and never return a non-finite command; anti-windup
//! cuts the overshoot of the wound-up integrals on the 1 m step of `stretches`.

mod common;
use common::builtin;
use nalgebra::Vector3;
use proptest::prelude::*;
use quadctl::analysis::{self, Window};
use quadctl::control::backstepping::{
    BacksteppingAttitude, BacksteppingGains, BacksteppingPosition,
};
use quadctl::control::IntegralAction;
use quadctl::control::{
    AttitudeController, AttitudeFilter, AttitudeInput, AttitudeReference, Cascade, CommandLimits,
    ControlRecord, Esspc, EsspcTuning, FilterKind, HinfAttitude, HinfTuning, PositionCommand,
    PositionController,
};
use quadctl::metrics;
use quadctl::model::{Channel, VehicleParams};
use quadctl::scenario::{ControllerKind, DisturbanceConfig, Scenario};
use quadctl::signals::{Actuation, Measurement, Reference};
use quadctl::sim::{DivergenceReason, RunOutput, Termination};
use quadctl::ControlError;

fn run(s: &Scenario) -> RunOutput {
    s.build().unwrap().run()
}

fn diverged(out: &RunOutput) -> (DivergenceReason, f64) {
    match &out.termination {
        Termination::Diverged { reason, t, .. } => (*reason, *t),
        other => panic!("the run should diverge, got {other}"),
    }
}

/// The trace ends with the row of the first bad state, at the divergence time, and the metrics
/// of the rows before can be computed.
fn check_kept_data(out: &RunOutput, t: f64) {
    let last = out.trace.rows.last().unwrap();
    assert_eq!(last.t, t);
    assert!(out.trace.rows.len() > 1);
    let m = metrics::compute(&out.trace);
    assert!(m.duration_s > 0.0 && m.ise.x.is_finite());
}

#[test]
fn an_impossible_gust_ends_the_run_by_position() {
    let mut s = builtin("circle");
    // 100 N sideways: far beyond what a 0.5 rad tilt limit can oppose (≈ 4 N).
    s.disturbance = vec![DisturbanceConfig::step(Channel::ForceX, 100.0, 1.0)];
    let out = run(&s);
    let (reason, t) = diverged(&out);
    assert_eq!(reason, DivergenceReason::Position);
    assert!(t > 1.0 && t < 40.0);
    check_kept_data(&out, t);
    assert!(out.trace.rows.last().unwrap().position_error().norm() > 50.0);
}

#[test]
fn a_tilt_limit_near_half_pi_ends_the_run_by_tilt() {
    for kind in [ControllerKind::MpcHinf, ControllerKind::Backstepping] {
        let mut s = builtin("circle");
        s.controller.set_kind(kind);
        s.controller.tilt_max_rad = 1.55;
        // Far from the path: the position loop asks for the largest tilt it may.
        s.initial.position_m = [30.0, 0.0, 3.0];
        s.termination.max_position_error_m = 1000.0;
        let out = run(&s);
        let (reason, t) = diverged(&out);
        assert_eq!(reason, DivergenceReason::Tilt, "{kind:?}");
        check_kept_data(&out, t);
        let last = out.trace.rows.last().unwrap();
        assert!(last.eta[0].abs().max(last.eta[1].abs()) >= std::f64::consts::FRAC_PI_2 - 0.05);
    }
}

#[test]
fn a_tiny_thrust_limit_ends_the_run_by_position() {
    let mut s = builtin("circle");
    if let quadctl::scenario::PlantModelConfig::Ideal { thrust_max_n, .. } = &mut s.plant.model {
        *thrust_max_n = 0.5;
    }
    let out = run(&s);
    let (reason, t) = diverged(&out);
    assert_eq!(reason, DivergenceReason::Position);
    check_kept_data(&out, t);
    assert!(out.trace.rows.iter().all(|r| r.thrust <= 0.5));
}

#[test]
fn an_overflowing_disturbance_ends_the_run_non_finite() {
    let mut s = builtin("circle");
    s.disturbance = vec![DisturbanceConfig::step(Channel::TorqueZ, 1e308, 0.5)];
    let out = run(&s);
    let (reason, t) = diverged(&out);
    assert_eq!(reason, DivergenceReason::NonFinite);
    // The metrics use the rows before the first non-finite value.
    let m = metrics::compute(&out.trace);
    assert!(m.duration_s < t && m.ise.psi.is_finite());
}

/// A whole controller (not a cascade) that holds a level hover command and fails with a typed
/// error at its 3rd update (every 50 ms): it plugs into the simulator through the trait alone.
#[derive(Debug)]
struct FailingController {
    updates: u32,
    hover_thrust: f64,
    record: ControlRecord,
}

impl quadctl::control::Controller for FailingController {
    fn name(&self) -> &str {
        "failing"
    }
    fn period(&self) -> f64 {
        0.05
    }
    fn reset(&mut self, m: &Measurement) {
        self.updates = 0;
        self.record = ControlRecord::at_rest(m.eta);
    }
    fn update(
        &mut self,
        _t: f64,
        m: &Measurement,
        r: &Reference,
    ) -> Result<Actuation, ControlError> {
        self.updates += 1;
        if self.updates >= 3 {
            self.record.thrust_cmd = f64::NAN;
            return Err(ControlError::NotPositiveDefinite {
                controller: "test double",
                what: "H",
            });
        }
        // A plain PD on the Euler angles: enough to keep the vehicle up for 0.1 s.
        let eta_c = Vector3::new(0.0, 0.0, r.yaw);
        let tau = (eta_c - m.eta) * 0.05 - m.eta_dot * 0.01;
        self.record = ControlRecord {
            attitude_ref: eta_c,
            attitude_cmd: eta_c,
            thrust_cmd: self.hover_thrust,
            torque_cmd: tau,
            outer_update: true,
            thrust_limited: false,
            tilt_limited: false,
        };
        Ok(Actuation::Wrench {
            thrust: self.hover_thrust,
            torque: tau,
        })
    }
    fn record(&self) -> ControlRecord {
        self.record
    }
}

#[test]
fn a_controller_error_ends_the_run_controller_error_with_its_typed_cause() {
    let sim = builtin("circle").build().unwrap();
    let mut sim = sim
        .with_controller(Box::new(FailingController {
            updates: 0,
            hover_thrust: VehicleParams::paper().hover_thrust(),
            record: ControlRecord::at_rest(Vector3::zeros()),
        }))
        .unwrap();
    let out = sim.run();
    match &out.termination {
        Termination::ControllerError { t, cause } => {
            // The third position update is at step 100 (t = 0.1 s): stopped there.
            assert_eq!(*t, 0.1);
            assert_eq!(
                *cause,
                ControlError::NotPositiveDefinite {
                    controller: "test double",
                    what: "H"
                }
            );
        }
        other => panic!("expected controller_error, got {other}"),
    }
    assert_eq!(out.termination.kind(), "controller_error");
    assert!(out
        .termination
        .to_string()
        .starts_with("controller_error at t = 0.1 s: test double"));
    // Rows k = 0 … 100: the failing step is logged, with its NaN command.
    assert_eq!(out.trace.rows.len(), 101);
    assert!(out.trace.rows.last().unwrap().thrust_cmd.is_nan());
}

/// A position controller that returns NaN from its 3rd update on (a test double).
struct BrokenAfter(u32);

impl PositionController for BrokenAfter {
    fn reset(&mut self) {}
    fn update(&mut self, m: &Measurement, r: &Reference) -> Result<PositionCommand, ControlError> {
        self.0 += 1;
        let bad = self.0 >= 3;
        Ok(PositionCommand {
            thrust: if bad { f64::NAN } else { 7.26 },
            attitude: Vector3::new(0.0, 0.0, r.yaw) + m.eta * 0.0,
            thrust_limited: false,
            tilt_limited: false,
        })
    }
}

#[test]
fn a_nan_command_stops_the_run_non_finite_at_that_step_with_its_row() {
    let s = builtin("circle");
    let v = VehicleParams::paper();
    let mut sim = s
        .build()
        .unwrap()
        .with_controller(Box::new(Cascade::new(
            "broken",
            Box::new(BrokenAfter(0)),
            AttitudeFilter::new(FilterKind::ThirdOrder { omega: 30.0 }, 0.001).unwrap(),
            Box::new(
                HinfAttitude::new(&v, &HinfTuning::default(), 0.001, IntegralAction::On).unwrap(),
            ),
            0.001,
            50,
        )))
        .unwrap();
    let out = sim.run();
    let (reason, t) = diverged(&out);
    assert_eq!(reason, DivergenceReason::NonFinite);
    // The third position update is at step 100 (t = 0.1 s): stopped there, its row logged.
    assert_eq!(t, 0.1);
    let last = out.trace.rows.last().unwrap();
    assert_eq!(last.t, 0.1);
    assert!(last.thrust_cmd.is_nan());
    assert!(
        last.thrust.is_nan(),
        "no clamp turned the NaN into a number"
    );
    let m = metrics::compute(&out.trace);
    assert!((m.duration_s - 0.099).abs() < 1e-12);
}

fn measurement(x: &[f64; 12]) -> Measurement {
    Measurement::from_euler(
        Vector3::new(x[0], x[1], x[2]),
        Vector3::new(x[3], x[4], x[5]),
        Vector3::new(x[6], x[7], x[8]),
        Vector3::new(x[9], x[10], x[11]),
    )
}

fn hover_reference() -> Reference {
    Reference {
        velocity: Vector3::zeros(),
        acceleration: Vector3::zeros(),
        ..Reference::hold(Vector3::new(0.0, 0.0, 1.0), 0.0)
    }
}

struct Controllers {
    esspc: Esspc,
    hinf: HinfAttitude,
    bs_position: BacksteppingPosition,
    bs_attitude: BacksteppingAttitude,
}

fn controllers() -> Controllers {
    let v = VehicleParams::paper();
    let l = CommandLimits::default();
    let g = BacksteppingGains::default();
    Controllers {
        esspc: Esspc::new(
            &v,
            &EsspcTuning::default(),
            &l,
            0.05,
            IntegralAction::OnWithAntiWindup,
        )
        .unwrap(),
        hinf: HinfAttitude::new(
            &v,
            &HinfTuning::default(),
            0.001,
            IntegralAction::OnWithAntiWindup,
        )
        .unwrap(),
        bs_position: BacksteppingPosition::new(&v, &g, &l, 0.05, IntegralAction::OnWithAntiWindup)
            .unwrap(),
        bs_attitude: BacksteppingAttitude::new(&v, &g, 0.001, IntegralAction::OnWithAntiWindup)
            .unwrap(),
    }
}

#[test]
fn every_controller_refuses_a_non_finite_input_with_a_typed_error() {
    let mut c = controllers();
    let base = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    for i in 0..12 {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut x = base;
            x[i] = bad;
            let m = measurement(&x);
            let r = hover_reference();
            assert!(matches!(
                c.esspc.update(&m, &r),
                Err(ControlError::NonFiniteInput { .. })
            ));
            assert!(matches!(
                c.bs_position.update(&m, &r),
                Err(ControlError::NonFiniteInput { .. })
            ));
            if i >= 6 {
                let input = AttitudeInput {
                    eta: m.eta,
                    eta_dot: m.eta_dot,
                    reference: AttitudeReference::constant(Vector3::zeros()),
                    torque_saturated: [false; 3],
                };
                assert!(matches!(
                    c.hinf.update(&input),
                    Err(ControlError::NonFiniteInput { .. })
                ));
                assert!(matches!(
                    c.bs_attitude.update(&input),
                    Err(ControlError::NonFiniteInput { .. })
                ));
            }
        }
    }
    // A non-finite path sample is refused too.
    let mut r = hover_reference();
    r.acceleration.z = f64::NAN;
    assert!(c.esspc.update(&measurement(&base), &r).is_err());
    assert!(c.bs_position.update(&measurement(&base), &r).is_err());
    // Nothing was integrated from the refused updates.
    assert_eq!(*c.esspc.integral(), Vector3::zeros());
    assert_eq!(*c.hinf.integral(), Vector3::zeros());
}

proptest! {
    /// Near the Euler singularity (|θ| up to π/2 − 0.05, the edge of the plant's validity
    /// set) and with errors large enough to saturate every limit, the outputs stay finite and
    /// within the controllers' own limits.
    #[test]
    fn controller_outputs_stay_finite_near_singularity_and_under_saturation(
        p in proptest::array::uniform3(-100.0..100.0f64),
        v in proptest::array::uniform3(-50.0..50.0f64),
        phi in -1.52..1.52f64,
        theta in -1.52..1.52f64,
        psi in -std::f64::consts::PI..std::f64::consts::PI,
        rates in proptest::array::uniform3(-30.0..30.0f64),
        yaw_ref in -10.0..10.0f64,
        saturated in proptest::array::uniform3(proptest::bool::ANY),
    ) {
        let mut c = controllers();
        let m = Measurement::from_euler(Vector3::from(p), Vector3::from(v), Vector3::new(phi, theta, psi), Vector3::from(rates));
        let mut r = hover_reference();
        r.yaw = yaw_ref;
        let limits = CommandLimits::default();
        for _ in 0..3 {
            for out in [c.esspc.update(&m, &r).unwrap(), c.bs_position.update(&m, &r).unwrap()] {
                prop_assert!(out.thrust.is_finite() && out.attitude.iter().all(|a| a.is_finite()));
                prop_assert!(out.thrust >= limits.thrust_min() && out.thrust <= limits.thrust_max());
                let tilt = (out.attitude[0].cos() * out.attitude[1].cos()).acos();
                prop_assert!(tilt <= limits.tilt_max() + 1e-12);
            }
            let input = AttitudeInput {
                eta: m.eta,
                eta_dot: m.eta_dot,
                reference: AttitudeReference {
                    eta: Vector3::new(-phi * 0.5, theta * 0.3, yaw_ref),
                    eta_dot: Vector3::from(rates) * -0.5,
                    eta_ddot: Vector3::new(100.0, -100.0, 50.0),
                },
                torque_saturated: saturated,
            };
            for tau in [c.hinf.update(&input).unwrap(), c.bs_attitude.update(&input).unwrap()] {
                prop_assert!(tau.iter().all(|t| t.is_finite()), "{}", tau);
            }
        }
    }
}

/// Overshoot past the stepped reference after the 1 m x step of `stretches` at 32 s [m].
fn x_step_overshoot(out: &RunOutput) -> f64 {
    let window = Window::Between {
        from_s: 32.0,
        to_s: 40.0,
    };
    // The step leaves the vehicle behind the new reference: the error starts positive.
    assert!(window.rows(&out.trace)[0].position_error().x > 0.5);
    analysis::overshoot(&out.trace, window).x
}

#[test]
fn anti_windup_cuts_the_overshoot_after_the_1_m_step() {
    for kind in [ControllerKind::MpcHinf, ControllerKind::Backstepping] {
        let mut s = builtin("stretches");
        s.controller.set_kind(kind);
        let wound = run(&s);
        s.controller.anti_windup = true;
        let guarded = run(&s);
        assert!(wound.termination.is_completed() && guarded.termination.is_completed());
        let (a, b) = (x_step_overshoot(&wound), x_step_overshoot(&guarded));
        // Measured: 0.213 → 0.136 m (MPC + H∞), 0.213 → 0.148 m (backstepping).
        assert!(
            a > 0.15,
            "{kind:?}: the step does wind the integrals up ({a} m)"
        );
        assert!(
            b < 0.8 * a,
            "{kind:?}: overshoot {a} m without, {b} m with anti-windup"
        );
        // The tilt limit is what is active at the step.
        assert!(wound
            .trace
            .rows
            .iter()
            .any(|r| r.t >= 32.0 && r.t < 33.0 && r.tilt_limited));
    }
}

#[test]
fn anti_windup_is_off_by_default_so_the_paper_runs_stay_faithful() {
    assert!(!builtin("circle").controller.anti_windup);
    assert!(!builtin("stretches").controller.anti_windup);
}
