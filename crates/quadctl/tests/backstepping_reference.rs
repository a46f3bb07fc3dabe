//! The integral backstepping baseline (S23): reference vectors, the gain matching of
//! docs/control.md §5, and equality of its hover feedback with the cascade's.

mod common;
use common::*;
use nalgebra::Vector3;
use quadctl::control::backstepping::{
    gain_match, AxisGains, BacksteppingAttitude, BacksteppingGains, BacksteppingPosition,
};
use quadctl::control::IntegralAction;
use quadctl::control::{
    AttitudeController, AttitudeInput, AttitudeReference, CommandLimits, Esspc, EsspcTuning,
    HinfAttitude, HinfGains, HinfTuning, PositionController,
};
use quadctl::model::{EulerTrig, VehicleParams};
use quadctl::signals::Measurement;
use quadctl::signals::Reference;

#[test]
fn attitude_law_matches_reference_vectors() {
    let data = vectors("control.json");
    let b = &data["backstepping_attitude"];
    let g = |k: &str| {
        let a = b["gains"][k].as_array().unwrap();
        [f(&a[0]), f(&a[1]), f(&a[2])]
    };
    let gains = BacksteppingGains {
        phi: g("phi"),
        theta: g("theta"),
        psi: g("psi"),
        ..BacksteppingGains::default()
    };
    let cases = b["cases"].as_array().unwrap();
    assert!(!cases.is_empty());
    for (n, c) in cases.iter().enumerate() {
        let mut ctl =
            BacksteppingAttitude::new(&VehicleParams::paper(), &gains, 0.001, IntegralAction::On)
                .unwrap();
        ctl.set_integral(vec3(&c["chi"]));
        let tau = ctl
            .update(&AttitudeInput {
                eta: vec3(&c["eta"]),
                eta_dot: vec3(&c["eta_dot"]),
                reference: AttitudeReference {
                    eta: vec3(&c["eta_d"]),
                    eta_dot: vec3(&c["eta_d_dot"]),
                    eta_ddot: vec3(&c["eta_d_ddot"]),
                },
                torque_saturated: [false; 3],
            })
            .unwrap();
        let d = max_rel_diff(tau.as_slice(), vec3(&c["tau_eta"]).as_slice(), 1e-3);
        assert!(d < 1e-9, "case {n}: tau differs by {d:e}");
    }
}

/// The cascade's hover feedback per axis: attitude (K_P, K_D, K_I) of (S22); x, y: g · K_xy;
/// z: K_z / m (docs/control.md §5).
fn cascade_feedback() -> [[f64; 3]; 6] {
    let v = VehicleParams::paper();
    let esspc = Esspc::new(
        &v,
        &EsspcTuning::default(),
        &CommandLimits::default(),
        0.05,
        IntegralAction::On,
    )
    .unwrap();
    let kxy = esspc.x_axis().hover_gain();
    let kz = esspc.height().hover_gain();
    let terms = v
        .rotational_model()
        .terms(&EulerTrig::new(&Vector3::zeros()), &Vector3::zeros());
    let k = HinfGains::new(&HinfTuning::default(), IntegralAction::On)
        .unwrap()
        .feedback_matrices(&terms)
        .unwrap();
    let xy = [
        v.gravity() * kxy[0],
        v.gravity() * kxy[1],
        v.gravity() * kxy[2],
    ];
    let z = [kz[0] / v.mass(), kz[1] / v.mass(), kz[2] / v.mass()];
    let att = |i: usize| [k.k_p[(i, i)], k.k_d[(i, i)], k.k_i[(i, i)]];
    [xy, xy, z, att(0), att(1), att(2)]
}

#[test]
fn gain_matching_reproduces_the_tabled_defaults() {
    let table = BacksteppingGains::default();
    let tabled = [table.x, table.y, table.z, table.phi, table.theta, table.psi];
    for (axis, (target, row)) in cascade_feedback().iter().zip(tabled).enumerate() {
        let g = gain_match(target[0], target[1], target[2]).unwrap();
        // The table prints 4 decimals, and was computed from the E-SSPC gains as printed in
        // docs/control.md (5 decimals): together a few 1e-5 relative.
        for (got, want) in [g.c1, g.c2, g.lambda].iter().zip(row) {
            assert!(
                (got - want).abs() < 3e-5 * want.abs().max(1.0),
                "axis {axis}: {got} vs {want}"
            );
        }
        // The matched gains give the feedback exactly; the tabled ones to their rounding.
        let exact = g.feedback();
        let rounded = AxisGains {
            c1: row[0],
            c2: row[1],
            lambda: row[2],
        }
        .feedback();
        for i in 0..3 {
            assert!((exact[i] - target[i]).abs() < 1e-9 * target[i].abs());
            assert!(
                (rounded[i] - target[i]).abs() < 2e-3 * target[i].abs(),
                "axis {axis} k{i}"
            );
        }
    }
}

/// Relative agreement the tabled (4-decimal) gains allow.
const MATCH_TOL: f64 = 2e-3;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= MATCH_TOL * b.abs().max(1e-12)
}

#[test]
fn backstepping_position_feedback_equals_the_e_sspc_at_hover_term_by_term() {
    let v = VehicleParams::paper();
    let limits = CommandLimits::default();
    let hover = Reference {
        velocity: Vector3::zeros(),
        acceleration: Vector3::zeros(),
        ..Reference::hold(Vector3::new(0.0, 0.0, 1.0), 0.0)
    };
    let level = Measurement::from_euler(
        hover.position,
        Vector3::zeros(),
        Vector3::zeros(),
        Vector3::zeros(),
    );
    let d = 1e-4;
    // Each term of the feedback alone: a position error, a velocity error, an integral, on each
    // axis. E-SSPC errors are actual − reference, σ = ∫(actual − reference); backstepping's
    // e1 = reference − actual, χ = ∫e1 = −σ.
    for axis in 0..3 {
        for term in 0..3 {
            let mut bs = BacksteppingPosition::new(
                &v,
                &BacksteppingGains::default(),
                &limits,
                0.05,
                IntegralAction::On,
            )
            .unwrap();
            let mut mpc = Esspc::new(
                &v,
                &EsspcTuning::default(),
                &limits,
                0.05,
                IntegralAction::On,
            )
            .unwrap();
            let mut m = level;
            let mut sigma = Vector3::zeros();
            match term {
                0 => m.position[axis] += d,
                1 => m.velocity[axis] = d,
                _ => sigma[axis] = d,
            }
            mpc.set_integral(sigma);
            bs.set_integral(-sigma);
            let (a, b) = (
                bs.update(&m, &hover).unwrap(),
                mpc.update(&m, &hover).unwrap(),
            );
            if axis == 2 {
                let (ua, ub) = (a.thrust - v.hover_thrust(), b.thrust - v.hover_thrust());
                assert!(close(ua, ub), "z term {term}: ΔU1 {ua} vs {ub}");
            } else {
                // x moves pitch (θc ≈ ūx), y moves roll (φc ≈ −ūy).
                let i = if axis == 0 { 1 } else { 0 };
                assert!(
                    close(a.attitude[i], b.attitude[i]),
                    "axis {axis} term {term}: {} vs {}",
                    a.attitude[i],
                    b.attitude[i]
                );
                assert!(
                    b.attitude[i].abs() > 1e-7,
                    "the perturbation moves the command"
                );
            }
        }
    }
}

#[test]
fn backstepping_attitude_feedback_equals_the_hinf_law_at_hover_term_by_term() {
    let v = VehicleParams::paper();
    let d = 1e-3;
    for axis in 0..3 {
        for term in 0..3 {
            let mut bs = BacksteppingAttitude::new(
                &v,
                &BacksteppingGains::default(),
                0.001,
                IntegralAction::On,
            )
            .unwrap();
            let mut hinf =
                HinfAttitude::new(&v, &HinfTuning::default(), 0.001, IntegralAction::On).unwrap();
            // η̇ = 0 (no Coriolis or coupling terms): the rate error comes from the reference.
            let mut reference = AttitudeReference::constant(Vector3::zeros());
            let mut chi = Vector3::zeros();
            match term {
                0 => reference.eta[axis] = d,
                1 => reference.eta_dot[axis] = d,
                _ => chi[axis] = d,
            }
            bs.set_integral(chi);
            hinf.set_integral(-chi);
            let input = AttitudeInput {
                eta: Vector3::zeros(),
                eta_dot: Vector3::zeros(),
                reference,
                torque_saturated: [false; 3],
            };
            let (a, b) = (bs.update(&input).unwrap(), hinf.update(&input).unwrap());
            assert!(
                close(a[axis], b[axis]),
                "axis {axis} term {term}: τ {} vs {}",
                a[axis],
                b[axis]
            );
            for other in (0..3).filter(|&o| o != axis) {
                assert!(a[other].abs() < 1e-15 && b[other].abs() < 1e-15);
            }
        }
    }
}

#[test]
fn integral_action_off_sets_lambda_to_zero_and_bad_gains_are_rejected() {
    let v = VehicleParams::paper();
    let mut att = BacksteppingAttitude::new(
        &v,
        &BacksteppingGains::default(),
        0.001,
        IntegralAction::Off,
    )
    .unwrap();
    let input = AttitudeInput {
        eta: Vector3::new(0.1, 0.0, 0.0),
        eta_dot: Vector3::zeros(),
        reference: AttitudeReference::constant(Vector3::zeros()),
        torque_saturated: [false; 3],
    };
    att.update(&input).unwrap();
    assert_eq!(*att.integral(), Vector3::zeros());
    let bad = BacksteppingGains {
        theta: [0.0, 1.0, 1.0],
        ..BacksteppingGains::default()
    };
    let e = BacksteppingAttitude::new(&v, &bad, 0.001, IntegralAction::On).unwrap_err();
    assert_eq!(e.name, "theta[0]");
}
