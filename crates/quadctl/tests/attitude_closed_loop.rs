//! The H∞ attitude loop (S20–S21) closed around the plant (S7–S9) by the real simulator, with
//! a position loop replaced by a fixed command: steps, persistent torques with and without
//! integral action, inertia uncertainty, actuator clamps.

use nalgebra::Vector3;
use quadctl::analysis::{self, Signal, Window};
use quadctl::control::IntegralAction;
use quadctl::control::{
    AttitudeFilter, Cascade, FilterKind, HinfAttitude, HinfTuning, PositionCommand,
    PositionController,
};
use quadctl::model::{
    ActuatorLimits, Channel, Disturbance, Disturbances, PlantParams, Profile, VehicleParams,
};
use quadctl::path::Path;
use quadctl::plant::IdealPlant;
use quadctl::signals::{Measurement, Reference};
use quadctl::sim::{RunOutput, Simulation, Timing, ValidityLimits};
use quadctl::ControlError;

/// The position loop replaced by a constant command (a test double).
struct FixedCommand(PositionCommand);

impl PositionController for FixedCommand {
    fn reset(&mut self) {}
    fn update(&mut self, _: &Measurement, _: &Reference) -> Result<PositionCommand, ControlError> {
        Ok(self.0)
    }
}

#[derive(Debug)]
struct Stay;

impl Path for Stay {
    fn sample(&self, _: f64) -> Reference {
        Reference {
            velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
            ..Reference::hold(Vector3::zeros(), 0.0)
        }
    }
}

struct Case {
    eta_c: Vector3<f64>,
    torque_body: Option<(Channel, f64)>,
    integral_action: bool,
    inertia_scale: f64,
    duration: f64,
}

impl Default for Case {
    fn default() -> Self {
        Self {
            eta_c: Vector3::zeros(),
            torque_body: None,
            integral_action: true,
            inertia_scale: 1.0,
            duration: 4.0,
        }
    }
}

fn fly(case: Case) -> RunOutput {
    let vehicle = VehicleParams::paper();
    let h = 0.001;
    let plant = PlantParams::new(&vehicle, 1.0, case.inertia_scale, [2e-4, 4e-4, 3e-4]).unwrap();
    let attitude = HinfAttitude::new(
        &vehicle,
        &HinfTuning::default(),
        h,
        IntegralAction::new(case.integral_action, false),
    )
    .unwrap();
    let command = PositionCommand {
        thrust: vehicle.hover_thrust(),
        attitude: case.eta_c,
        thrust_limited: false,
        tilt_limited: false,
    };
    let disturbances = Disturbances::new(
        case.torque_body
            .map(|(channel, value)| Disturbance {
                channel,
                profile: Profile::Step { value, start: 0 },
            })
            .into_iter()
            .collect(),
    );
    let controller = Cascade::new(
        "fixed-hinf",
        Box::new(FixedCommand(command)),
        AttitudeFilter::new(FilterKind::ThirdOrder { omega: 30.0 }, h).unwrap(),
        Box::new(attitude),
        h,
        50,
    );
    let mut sim = Simulation::builder(
        Timing::new(h, h, 0.05, case.duration).unwrap(),
        Box::new(IdealPlant::new(plant, ActuatorLimits::default())),
        Box::new(controller),
        Box::new(Stay),
    )
    .disturbances(disturbances)
    .limits(ValidityLimits::new(1e6).unwrap())
    .measure_control_time(false)
    .build()
    .unwrap();
    let out = sim.run();
    assert!(out.termination.is_completed(), "{}", out.termination);
    out
}

/// Largest |η − ηc| and |η − ηr| over the rows with t ≥ `from`.
fn worst_error_after(out: &RunOutput, from: f64) -> f64 {
    let w = Window::From(from);
    analysis::max_error(&out.trace, w, Signal::Attitude).max(analysis::max_error(
        &out.trace,
        w,
        Signal::AttitudeToCommand,
    ))
}

#[test]
fn hinf_settles_after_a_0_3_rad_step_in_each_angle() {
    for axis in 0..3 {
        let mut eta_c = Vector3::zeros();
        eta_c[axis] = 0.3;
        let out = fly(Case {
            eta_c,
            ..Case::default()
        });
        let e = worst_error_after(&out, 3.0);
        assert!(e < 1e-3, "axis {axis}: |e| = {e:e} rad after 3 s");
        // Settled to 1 mrad of the command within 3 s, and not at once.
        let settle =
            analysis::settle_time(&out.trace, Window::All, Signal::AttitudeToCommand, 1e-3)
                .unwrap();
        assert!(
            settle > 0.1 && settle < 3.0,
            "axis {axis}: settles at {settle} s"
        );
        // It really moved: the step was not trivially satisfied.
        let last = out.trace.rows.last().unwrap();
        assert!((last.eta[axis] - 0.3).abs() < 1e-3);
    }
}

#[test]
fn hinf_with_integral_action_removes_a_persistent_torque_error() {
    for channel in [Channel::TorqueX, Channel::TorqueY, Channel::TorqueZ] {
        let out = fly(Case {
            torque_body: Some((channel, 1.0)),
            duration: 10.0,
            ..Case::default()
        });
        let e = worst_error_after(&out, 8.0);
        assert!(
            e < 1e-4,
            "{channel:?}: steady error {e:e} rad with integral action"
        );
    }
}

#[test]
fn hinf_without_integral_action_keeps_the_predicted_steady_error() {
    // (S21)–(S22) in `docs/control.md`: ωu² d / a = 2.25 · 1 / 30 = 0.075 rad for a 1 N·m roll torque.
    let out = fly(Case {
        torque_body: Some((Channel::TorqueX, 1.0)),
        integral_action: false,
        duration: 10.0,
        ..Case::default()
    });
    let last = out.trace.rows.last().unwrap();
    let roll_error = last.attitude_error()[0];
    assert!(
        (roll_error - 0.075).abs() < 0.075 * 0.02,
        "steady roll error {roll_error} rad, want ≈ 0.075"
    );
    // The other axes, where the torque was not applied, are not where the error is.
    for other in [Channel::TorqueY, Channel::TorqueZ] {
        let out = fly(Case {
            torque_body: Some((other, 1.0)),
            integral_action: false,
            duration: 10.0,
            ..Case::default()
        });
        let e = out.trace.rows.last().unwrap().attitude_error().amax();
        assert!(
            e > 0.05,
            "{other:?}: without integral action the error stays ({e})"
        );
    }
}

#[test]
fn hinf_stays_stable_with_30_percent_inertia_error_and_cross_inertia() {
    for inertia_scale in [0.7, 1.3] {
        let out = fly(Case {
            eta_c: Vector3::new(0.3, -0.3, 0.3),
            torque_body: Some((Channel::TorqueY, 0.5)),
            inertia_scale,
            duration: 6.0,
            ..Case::default()
        });
        let e = worst_error_after(&out, 4.0);
        assert!(e < 1e-3, "δJ = {}: |e| = {e:e}", inertia_scale - 1.0);
    }
}

#[test]
fn actuator_clamps_are_honoured_and_logged_as_applied() {
    // A 1.2 rad yaw step asks for more than 2 N·m at first.
    let out = fly(Case {
        eta_c: Vector3::new(0.0, 0.0, 1.2),
        duration: 3.0,
        ..Case::default()
    });
    let limits = ActuatorLimits::default();
    let mut saturated_rows = 0;
    for r in &out.trace.rows {
        for i in 0..3 {
            assert!(r.torque_body[i].abs() <= limits.torque_max()[i]);
        }
        if r.actuator_saturated {
            saturated_rows += 1;
            assert!(
                r.torque_body.amax() == 2.0,
                "a saturated row applies the limit"
            );
        }
    }
    assert!(saturated_rows > 0, "the step should saturate the actuator");
    let peak_cmd = out
        .trace
        .rows
        .iter()
        .map(|r| r.torque_cmd[2].abs())
        .fold(0.0, f64::max);
    assert!(
        peak_cmd > 2.0,
        "commanded torque {peak_cmd} is logged unclamped"
    );
    assert!(worst_error_after(&out, 2.5) < 1e-3);
}
