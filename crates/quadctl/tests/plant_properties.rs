//! The plant (S7–S8): agreement with the design model (S4, S6), equilibria and invariants.

use nalgebra::{Matrix3, SVector, UnitQuaternion, Vector3};
use quadctl::integrate::rk4_step;
use quadctl::model::design::{body_from_generalized_torque, translational_acceleration};
use quadctl::model::{
    AppliedInput, EulerTrig, PlantParams, PlantState, RigidBody, RotationalModel, Saturation,
    VehicleParams, Wrench,
};

const H: f64 = 0.001;

/// A smooth generalised-torque history [N·m] that tilts the vehicle by a few tenths of a radian
/// within 2 s.
fn torque_history(t: f64) -> Vector3<f64> {
    Vector3::new(
        0.004 * (3.0 * t).sin(),
        0.003 * (2.0 * t + 0.4).cos(),
        0.006 * (1.5 * t).sin(),
    )
}

fn plant_vs_design_model(inertia: Matrix3<f64>) -> f64 {
    let plant = RigidBody::new(PlantParams::from_inertia(0.74, 9.81, inertia).unwrap());
    let design = RotationalModel::new(inertia);
    let eta0 = Vector3::new(0.1, -0.2, 0.5);
    let eta_dot0 = Vector3::new(0.3, 0.1, -0.2);
    let omega0 = EulerTrig::new(&eta0).euler_rate_matrix() * eta_dot0;
    let mut state = PlantState::from_euler(Vector3::zeros(), Vector3::zeros(), eta0, omega0);
    // Design model state [η, η̇].
    let mut x = SVector::<f64, 6>::from_iterator(eta0.iter().chain(eta_dot0.iter()).copied());
    let f = |t: f64, x: &SVector<f64, 6>| {
        let eta = x.fixed_rows::<3>(0).into_owned();
        let eta_dot = x.fixed_rows::<3>(3).into_owned();
        let acc = design
            .euler_acceleration(&eta, &eta_dot, &torque_history(t))
            .unwrap();
        SVector::<f64, 6>::from_iterator(eta_dot.iter().chain(acc.iter()).copied())
    };
    let mut worst: f64 = 0.0;
    for k in 0..2000 {
        let t = k as f64 * H;
        state = plant.step_with(&state, t, H, |ts, s| {
            let trig = EulerTrig::new(&s.euler());
            let input = AppliedInput {
                thrust: 0.74 * 9.81,
                torque_body: body_from_generalized_torque(&trig, &torque_history(ts)),
                saturation: Saturation::default(),
            };
            (input, Wrench::default())
        });
        x = rk4_step(&x, t, H, f);
        let eta_plant = state.euler();
        for i in 0..3 {
            worst = worst.max((eta_plant[i] - x[i]).abs());
        }
    }
    let tilt = state.euler();
    assert!(
        tilt[0].abs() > 0.1 || tilt[1].abs() > 0.1,
        "history too gentle: {tilt}"
    );
    worst
}

#[test]
fn plant_and_design_model_agree_for_diagonal_inertia() {
    let d = plant_vs_design_model(Matrix3::from_diagonal(&Vector3::new(0.004, 0.004, 0.0084)));
    assert!(d <= 1e-8, "max |η_plant − η_design| = {d:e} rad");
}

#[test]
fn plant_and_design_model_agree_for_full_inertia() {
    let j = Matrix3::new(
        0.004, -2.0e-4, -4.0e-4, -2.0e-4, 0.004, -3.0e-4, -4.0e-4, -3.0e-4, 0.0084,
    );
    let d = plant_vs_design_model(j);
    assert!(d <= 1e-8, "max |η_plant − η_design| = {d:e} rad");
}

#[test]
fn hover_is_an_equilibrium_of_the_uncertain_plant() {
    let params = PlantParams::new(&VehicleParams::paper(), 1.3, 0.7, [2e-4, 4e-4, 3e-4]).unwrap();
    let plant = RigidBody::new(params);
    let start = PlantState::from_euler(
        Vector3::new(0.0, 0.5, 0.5),
        Vector3::zeros(),
        Vector3::new(0.0, 0.0, 0.5),
        Vector3::zeros(),
    );
    let input = AppliedInput {
        thrust: params.mass() * params.gravity(),
        torque_body: Vector3::zeros(),
        saturation: Saturation::default(),
    };
    let mut s = start;
    for _ in 0..10_000 {
        s = plant.step(&s, &input, &Wrench::default(), H);
    }
    assert!(
        (s.position - start.position).amax() <= 1e-12,
        "{}",
        s.position - start.position
    );
    assert!(s.velocity.amax() <= 1e-12);
    assert!((s.attitude.coords - start.attitude.coords).amax() <= 1e-12);
    assert!(s.body_rate.amax() <= 1e-12);
}

#[test]
fn torque_free_spin_conserves_momentum_energy_and_unit_quaternion() {
    let j = Matrix3::new(
        0.004, -2.0e-4, -4.0e-4, -2.0e-4, 0.005, -3.0e-4, -4.0e-4, -3.0e-4, 0.0084,
    );
    let plant = RigidBody::new(PlantParams::from_inertia(0.74, 9.81, j).unwrap());
    let mut s = PlantState::from_euler(
        Vector3::zeros(),
        Vector3::zeros(),
        Vector3::new(0.2, -0.1, 1.0),
        Vector3::new(3.0, -2.0, 5.0),
    );
    let momentum = |s: &PlantState| s.attitude * (j * s.body_rate);
    let energy = |s: &PlantState| 0.5 * s.body_rate.dot(&(j * s.body_rate));
    let (l0, e0) = (momentum(&s), energy(&s));
    let free = AppliedInput::zero();
    for _ in 0..10_000 {
        s = plant.step(&s, &free, &Wrench::default(), H);
        assert!((s.attitude.norm() - 1.0).abs() < 1e-15);
    }
    assert!(
        (momentum(&s) - l0).norm() / l0.norm() < 1e-9,
        "{}",
        momentum(&s) - l0
    );
    assert!((energy(&s) - e0).abs() / e0 < 1e-9);
    // The spin really tumbled (the test is not trivially satisfied by a frozen state).
    assert!(s.attitude.angle_to(&UnitQuaternion::identity()) > 0.1);
}

#[test]
fn free_fall_and_constant_force_follow_closed_forms() {
    let plant = RigidBody::new(PlantParams::nominal(&VehicleParams::paper()).unwrap());
    let mut s = PlantState::from_euler(
        Vector3::new(0.0, 0.0, 10.0),
        Vector3::zeros(),
        Vector3::zeros(),
        Vector3::zeros(),
    );
    let wrench = Wrench {
        force_w: Vector3::new(0.74, 0.0, 0.0),
        torque_b: Vector3::zeros(),
    };
    for _ in 0..1000 {
        s = plant.step(&s, &AppliedInput::zero(), &wrench, H);
    }
    // x = ½ (F/m) t², z = z0 − ½ g t² at t = 1 s.
    assert!((s.position.x - 0.5).abs() < 1e-12);
    assert!((s.position.z - (10.0 - 0.5 * 9.81)).abs() < 1e-12);
}

#[test]
fn plant_rejects_an_inertia_that_is_not_positive_definite() {
    let err = PlantParams::new(&VehicleParams::paper(), 1.0, 1.0, [0.005, 0.0, 0.0]).unwrap_err();
    assert_eq!(err.key, "plant.cross_inertia_kg_m2");
    let err = PlantParams::new(&VehicleParams::paper(), -1.0, 1.0, [0.0; 3]).unwrap_err();
    assert_eq!(err.key, "plant.mass_scale");
}

#[test]
fn design_translational_dynamics_equal_the_plants_acceleration() {
    // (S3) against the quaternion plant (S7): one very short step from rest gives v̇.
    let vehicle = VehicleParams::paper();
    let plant = RigidBody::new(PlantParams::nominal(&vehicle).unwrap());
    for eta in [
        Vector3::new(0.3, -0.2, 1.0),
        Vector3::new(-0.5, 0.4, -2.5),
        Vector3::zeros(),
    ] {
        let force = Vector3::new(0.7, -1.1, 0.4);
        let thrust = 8.5;
        let s = PlantState::from_euler(Vector3::zeros(), Vector3::zeros(), eta, Vector3::zeros());
        let input = AppliedInput {
            thrust,
            torque_body: Vector3::zeros(),
            saturation: Saturation::default(),
        };
        let wrench = Wrench {
            force_w: force,
            torque_b: Vector3::zeros(),
        };
        let h = 1e-6;
        let plant_acc = plant.step(&s, &input, &wrench, h).velocity / h;
        let design_acc = translational_acceleration(
            &EulerTrig::new(&eta),
            thrust,
            vehicle.mass(),
            vehicle.gravity(),
            &force,
        );
        assert!(
            (plant_acc - design_acc).amax() < 1e-8,
            "{plant_acc} vs {design_acc}"
        );
    }
}

#[test]
fn plant_inertia_is_scaled_diagonal_plus_cross_terms() {
    // (S8): J_p = (1 + δJ) J_diag + J_cross, with J_cross = −[[0, Ixy, Ixz], [Ixy, 0, Iyz], [Ixz, Iyz, 0]].
    let p = PlantParams::new(&VehicleParams::paper(), 1.3, 0.7, [2e-4, 4e-4, 3e-4]).unwrap();
    let want = Matrix3::new(
        0.7 * 0.004,
        -2e-4,
        -4e-4,
        -2e-4,
        0.7 * 0.004,
        -3e-4,
        -4e-4,
        -3e-4,
        0.7 * 0.0084,
    );
    assert!((p.inertia() - want).amax() < 1e-18);
    assert!((p.mass() - 1.3 * 0.74).abs() < 1e-15);
    assert!((p.inertia() * p.inertia_inverse() - Matrix3::identity()).amax() < 1e-12);
}
