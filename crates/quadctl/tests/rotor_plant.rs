//! The rotor plant (S24–S26): the wrench against values computed outside quadctl
//! (`tools/rotor_wrench_reference.py` → `tests/data/rotor_wrench.json`), hover equilibrium, the
//! ideal plant recovered with aero off and no motor lag, the motor lag, and bad input.

use nalgebra::{Quaternion, UnitQuaternion, Vector3, Vector4};
use quadctl::model::allocation::{AllocationMode, Allocator};
use quadctl::model::presets::VehiclePreset;
use quadctl::model::rotor_geometry::RotorGeometry;
use quadctl::model::rotors::{RotorParams, RotorPlant, RotorState};
use quadctl::model::{AppliedInput, PlantParams, PlantState, RigidBody, Saturation, Wrench};
use serde_json::Value;

fn vec3(v: &Value) -> Vector3<f64> {
    Vector3::new(
        v[0].as_f64().unwrap(),
        v[1].as_f64().unwrap(),
        v[2].as_f64().unwrap(),
    )
}

fn vec4(v: &Value) -> Vector4<f64> {
    Vector4::from_fn(|i, _| v[i].as_f64().unwrap())
}

#[test]
fn wrench_matches_independent_reference_values() {
    let text = include_str!("data/rotor_wrench.json");
    let data: Value = serde_json::from_str(text).unwrap();
    let cases = data["cases"].as_array().unwrap();
    assert!(cases.len() >= 12);
    for c in cases {
        let p = &c["params"];
        let f = |k: &str| p[k].as_f64().unwrap();
        let positions: [Vector3<f64>; 4] = std::array::from_fn(|i| vec3(&p["positions"][i]));
        let spins: [f64; 4] = std::array::from_fn(|i| p["spins"][i].as_f64().unwrap());
        let rotors = RotorParams {
            geometry: RotorGeometry::explicit(positions, spins).unwrap(),
            k_eta: f("k_eta"),
            k_m: f("k_m"),
            speed_min: 0.0,
            speed_max: 2000.0,
            motor_tau: 0.005,
            rotor_inertia: f("rotor_inertia"),
            k_d: f("k_d"),
            k_z: f("k_z"),
            k_h: f("k_h"),
            k_flap: f("k_flap"),
            drag: vec3(&p["drag"]),
        };
        let body = PlantParams::nominal(&VehiclePreset::Hummingbird.vehicle()).unwrap();
        let plant = RotorPlant::new(body, &rotors, 1.0, c["aero"].as_bool().unwrap()).unwrap();
        let q = &c["q_wxyz"];
        let attitude = UnitQuaternion::new_normalize(Quaternion::new(
            q[0].as_f64().unwrap(),
            q[1].as_f64().unwrap(),
            q[2].as_f64().unwrap(),
            q[3].as_f64().unwrap(),
        ));
        let w = plant.wrench(
            &attitude,
            &vec3(&c["velocity"]),
            &vec3(&c["body_rate"]),
            &vec4(&c["rotor_speeds"]),
            &vec3(&c["wind"]),
        );
        let (fe, me) = (vec3(&c["force_b"]), vec3(&c["torque_b"]));
        // 1e-12 relative to the size of the wrench (entries up to ~25 N, 0.1 N·m).
        assert!(
            (w.force_b - fe).amax() <= 1e-12 * fe.amax().max(1.0),
            "{}: F_b {:?} vs {:?}",
            c["name"],
            w.force_b.as_slice(),
            fe.as_slice()
        );
        assert!(
            (w.torque_b - me).amax() <= 1e-12 * me.amax().max(1e-2),
            "{}: M_b {:?} vs {:?}",
            c["name"],
            w.torque_b.as_slice(),
            me.as_slice()
        );
    }
}

fn plant_of(preset: VehiclePreset, aero: bool, motor_tau: Option<f64>) -> RotorPlant {
    let mut rotors = preset.rotors();
    if let Some(t) = motor_tau {
        rotors.motor_tau = t;
    }
    let body = PlantParams::new(&preset.vehicle(), 1.0, 1.0, [2e-4, 4e-4, 3e-4])
        .or_else(|_| PlantParams::nominal(&preset.vehicle()))
        .unwrap();
    RotorPlant::new(body, &rotors, 1.0, aero).unwrap()
}

#[test]
fn hover_speed_with_aero_off_is_an_equilibrium_for_10_s() {
    for preset in VehiclePreset::ALL {
        let plant = plant_of(preset, false, None);
        let omega = plant
            .rotors()
            .hover_speed(plant.body().mass() * plant.body().gravity());
        let start = RotorState {
            body: PlantState::from_euler(
                Vector3::new(1.0, -2.0, 3.0),
                Vector3::zeros(),
                Vector3::zeros(),
                Vector3::zeros(),
            ),
            rotor_speeds: Vector4::repeat(omega),
        };
        let commands = Vector4::repeat(omega);
        let mut s = start;
        for _ in 0..10_000 {
            s = plant.step(&s, &commands, &Vector3::zeros(), &Wrench::default(), 1e-3);
        }
        let dp = (s.body.position - start.body.position).amax();
        let dv = s.body.velocity.amax();
        let dq = (s.body.attitude.coords - start.body.attitude.coords).amax();
        let dw = s.body.body_rate.amax();
        let domega = (s.rotor_speeds - start.rotor_speeds).amax();
        assert!(
            dp.max(dv).max(dq).max(dw).max(domega / omega) < 1e-12,
            "{}: dp {dp:e}, dv {dv:e}, dq {dq:e}, dω {dw:e}, dΩ {domega:e}",
            preset.name()
        );
    }
}

#[test]
fn aero_off_without_motor_lag_reproduces_the_ideal_plant_for_2_s() {
    // GIVEN the paper vehicle with cross inertia and +20 % mass on both plants, aero off,
    // τ_m = 0; WHEN both are fed the same feasible (U1, τ_b) every 1 ms (the ideal plant
    // directly, the rotor plant through the allocation); THEN the trajectories agree to 1e-9.
    let preset = VehiclePreset::Paper;
    let body = PlantParams::new(&preset.vehicle(), 1.2, 0.9, [2e-4, 4e-4, 3e-4]).unwrap();
    let rotors = RotorParams {
        motor_tau: 0.0,
        ..preset.rotors()
    };
    let rotor_plant = RotorPlant::new(body, &rotors, 1.0, false).unwrap();
    let ideal = RigidBody::new(body);
    let allocator = Allocator::new(
        &rotors.geometry,
        rotors.k_eta,
        rotors.k_m,
        rotors.speed_min,
        rotors.speed_max,
        AllocationMode::Clip,
    )
    .unwrap();
    let start = PlantState::from_euler(
        Vector3::new(0.0, 0.0, 1.0),
        Vector3::new(0.3, -0.2, 0.1),
        Vector3::new(0.05, -0.03, 0.4),
        Vector3::new(0.1, 0.2, -0.1),
    );
    let mut a = start;
    let mut b = RotorState {
        body: start,
        rotor_speeds: Vector4::zeros(),
    };
    let h = 1e-3;
    let mut worst: f64 = 0.0;
    for k in 0..2000 {
        let t = k as f64 * h;
        let thrust = 8.7 + 1.5 * (2.0 * t).sin();
        let torque = Vector3::new(
            0.02 * (3.0 * t).sin(),
            -0.015 * (2.0 * t).cos(),
            0.01 * (1.0 + t).sin(),
        );
        let alloc = allocator.allocate(thrust, &torque);
        assert!(!alloc.saturated, "request must be feasible at t = {t}");
        let input = AppliedInput {
            thrust,
            torque_body: torque,
            saturation: Saturation::default(),
        };
        a = ideal.step(&a, &input, &Wrench::default(), h);
        b = rotor_plant.step(
            &b,
            &alloc.rotor_speed_commands,
            &Vector3::new(5.0, 0.0, 0.0),
            &Wrench::default(),
            h,
        );
        let d = (a.position - b.body.position)
            .amax()
            .max((a.velocity - b.body.velocity).amax())
            .max((a.attitude.coords - b.body.attitude.coords).amax())
            .max((a.body_rate - b.body.body_rate).amax());
        worst = worst.max(d);
    }
    println!("largest difference rotor vs ideal plant over 2 s: {worst:e}");
    assert!(worst < 1e-9, "largest difference {worst:e}");
    // And the vehicle did move: the comparison is not between two resting states.
    assert!((a.position - start.position).norm() > 0.5);
}

#[test]
fn motor_step_reaches_one_minus_inverse_e_at_tau() {
    for preset in [VehiclePreset::Hummingbird, VehiclePreset::Crazyflie] {
        let plant = plant_of(preset, true, None);
        let tau = plant.rotors().motor_tau;
        let h = tau / 500.0;
        let (from, to) = (400.0, 900.0);
        let mut s = RotorState {
            body: PlantState::from_euler(
                Vector3::zeros(),
                Vector3::zeros(),
                Vector3::zeros(),
                Vector3::zeros(),
            ),
            rotor_speeds: Vector4::repeat(from),
        };
        for _ in 0..500 {
            s = plant.step(
                &s,
                &Vector4::repeat(to),
                &Vector3::zeros(),
                &Wrench::default(),
                h,
            );
        }
        let fraction = (s.rotor_speeds[0] - from) / (to - from);
        let expected = 1.0 - (-1f64).exp();
        assert!(
            ((fraction - expected) / expected).abs() < 0.01,
            "{}: {fraction}",
            preset.name()
        );
    }
}

#[test]
fn commands_are_clipped_to_the_speed_range() {
    let plant = plant_of(VehiclePreset::Paper, false, Some(0.0));
    let clipped = plant.clip_commands(&Vector4::new(-5.0, 3000.0, 700.0, f64::NAN));
    assert_eq!(clipped[0], 0.0);
    assert_eq!(clipped[1], 1500.0);
    assert_eq!(clipped[2], 700.0);
    assert!(clipped[3].is_nan());
    // With τ_m = 0 the speeds are the clipped commands at once.
    let s = RotorState {
        body: PlantState::from_euler(
            Vector3::zeros(),
            Vector3::zeros(),
            Vector3::zeros(),
            Vector3::zeros(),
        ),
        rotor_speeds: Vector4::zeros(),
    };
    let next = plant.step(
        &s,
        &Vector4::new(2000.0, 100.0, 100.0, 100.0),
        &Vector3::zeros(),
        &Wrench::default(),
        1e-3,
    );
    assert_eq!(next.rotor_speeds, Vector4::new(1500.0, 100.0, 100.0, 100.0));
}

#[test]
fn coefficient_scale_scales_thrust_and_reaction_torque_of_the_plant() {
    let preset = VehiclePreset::Hummingbird;
    let body = PlantParams::nominal(&preset.vehicle()).unwrap();
    let nominal = RotorPlant::new(body, &preset.rotors(), 1.0, false).unwrap();
    let scaled = RotorPlant::new(body, &preset.rotors(), 0.8, false).unwrap();
    let speeds = Vector4::new(500.0, 400.0, 450.0, 420.0);
    let q = UnitQuaternion::identity();
    let z = Vector3::zeros();
    let a = nominal.wrench(&q, &z, &z, &speeds, &z);
    let b = scaled.wrench(&q, &z, &z, &speeds, &z);
    assert!((b.force_b - a.force_b * 0.8).amax() < 1e-12);
    assert!((b.torque_b - a.torque_b * 0.8).amax() < 1e-15);
    assert!((a.force_b.z - 5.57e-6 * speeds.map(|w| w * w).sum()).abs() < 1e-12);
}

#[test]
fn bad_rotor_parameters_are_refused_with_their_keys() {
    let base = VehiclePreset::Paper.rotors();
    let key = |r: RotorParams| r.validate().unwrap_err().key;
    assert_eq!(
        key(RotorParams {
            motor_tau: -0.01,
            ..base
        }),
        "vehicle.motor_tau_s"
    );
    assert_eq!(
        key(RotorParams {
            speed_min: 1500.0,
            ..base
        }),
        "vehicle.rotor_speed_min_rad_s"
    );
    assert_eq!(
        key(RotorParams {
            k_eta: f64::NAN,
            ..base
        }),
        "vehicle.k_eta_n_s2"
    );
    assert_eq!(
        key(RotorParams {
            k_h: f64::INFINITY,
            ..base
        }),
        "vehicle.k_h"
    );
    assert_eq!(
        key(RotorParams {
            drag: Vector3::new(0.0, -1.0, 0.0),
            ..base
        }),
        "vehicle.drag_coefficients[1]"
    );
    let body = PlantParams::nominal(&VehiclePreset::Paper.vehicle()).unwrap();
    assert_eq!(
        RotorPlant::new(body, &base, 0.0, true).unwrap_err().key,
        "plant.coefficient_scale"
    );
}

#[test]
fn with_aero_off_the_wind_has_no_effect() {
    let plant = plant_of(VehiclePreset::Hummingbird, false, None);
    let q = UnitQuaternion::from_euler_angles(0.2, -0.1, 0.7);
    let (v, w) = (Vector3::new(3.0, -1.0, 0.5), Vector3::new(0.4, 0.3, -0.2));
    let speeds = Vector4::new(500.0, 480.0, 520.0, 470.0);
    let calm = plant.wrench(&q, &v, &w, &speeds, &Vector3::zeros());
    let windy = plant.wrench(&q, &v, &w, &speeds, &Vector3::new(15.0, -7.0, 3.0));
    assert_eq!(calm, windy);
    // With aero on the same wind changes the wrench.
    let aero = plant_of(VehiclePreset::Hummingbird, true, None);
    assert_ne!(
        aero.wrench(&q, &v, &w, &speeds, &Vector3::zeros()),
        aero.wrench(&q, &v, &w, &speeds, &Vector3::new(15.0, -7.0, 3.0))
    );
}

mod properties {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        /// GIVEN a random bounded state, commands and wind on the Hummingbird with aero on,
        /// WHEN one step is taken, THEN the state is finite, ‖q‖ = 1 and every rotor speed
        /// stays between its start and the clipped command (first-order lag, no overshoot).
        #[test]
        fn one_step_is_finite_unit_quaternion_and_monotone_motors(
            euler in prop::array::uniform3(-0.6..0.6f64),
            v in prop::array::uniform3(-8.0..8.0f64),
            w in prop::array::uniform3(-3.0..3.0f64),
            speeds in prop::array::uniform4(0.0..1500.0f64),
            commands in prop::array::uniform4(-200.0..1800.0f64),
            wind in prop::array::uniform3(-10.0..10.0f64),
        ) {
            let plant = plant_of(VehiclePreset::Hummingbird, true, None);
            let s = RotorState {
                body: PlantState::from_euler(
                    Vector3::zeros(), Vector3::from(v), Vector3::from(euler), Vector3::from(w),
                ),
                rotor_speeds: Vector4::from(speeds),
            };
            let cmd = Vector4::from(commands);
            let next = plant.step(&s, &cmd, &Vector3::from(wind), &Wrench::default(), 1e-3);
            prop_assert!(next.is_finite());
            prop_assert!((next.body.attitude.coords.norm() - 1.0).abs() < 1e-15);
            let clipped = plant.clip_commands(&cmd);
            for i in 0..4 {
                let (lo, hi) = if speeds[i] <= clipped[i] {
                    (speeds[i], clipped[i])
                } else {
                    (clipped[i], speeds[i])
                };
                prop_assert!(next.rotor_speeds[i] >= lo - 1e-9 && next.rotor_speeds[i] <= hi + 1e-9);
            }
        }
    }
}
