//! The geometric SE(3) controller (docs/se3.md): RotorPy's law to round-off against values
//! worked out independently (`tools/se3_reference.py`, tests/data/se3.json), the flatness
//! feed-forward's O(h) tracking on the design model (S34), and INDI's rejection of a torque
//! disturbance and robustness to the inertia (S39–S40).

mod common;
use common::{f, mat3, vec3, vectors};
use nalgebra::{Matrix3, Quaternion, UnitQuaternion};
use quadctl::control::flatness::flat_attitude;
use quadctl::control::se3::{Feedforward, Se3Control, Se3Gains, Se3Vehicle};
use quadctl::control::Controller;
use quadctl::model::PlantState;
use quadctl::path::Path;
use quadctl::scenario::Scenario;
use quadctl::signals::{Actuation, ActuatorFeedback, Measurement, Reference, TrueState};
use quadctl::sim::{RunOutput, Termination};

fn measurement(state: &serde_json::Value) -> Measurement {
    let q = state["q"].as_array().unwrap();
    let q =
        UnitQuaternion::from_quaternion(Quaternion::new(f(&q[3]), f(&q[0]), f(&q[1]), f(&q[2])));
    let body = PlantState {
        position: vec3(&state["x"]),
        velocity: vec3(&state["v"]),
        attitude: q,
        body_rate: vec3(&state["w"]),
    };
    Measurement::exact(
        0.0,
        &TrueState::new(body, None),
        ActuatorFeedback::default(),
    )
}

#[test]
fn the_law_is_rotorpys_to_round_off_on_every_state() {
    let data = vectors("se3.json");
    let v = &data["vehicle"];
    let vehicle = Se3Vehicle {
        mass: f(&v["mass_kg"]),
        gravity: f(&v["gravity_m_s2"]),
        inertia: Matrix3::from_diagonal(&vec3(&v["inertia_kg_m2"])),
    };
    let cases = data["cases"].as_array().unwrap();
    assert!(cases.len() >= 6);
    for case in cases {
        let mut c =
            Se3Control::new(Se3Gains::ROTORPY, Feedforward::None, vehicle, None, 0.001).unwrap();
        let m = measurement(&case["state"]);
        let flat = &case["flat"];
        let mut r = Reference::hold(vec3(&flat["x"]), f(&flat["yaw"]));
        r.velocity = vec3(&flat["x_dot"]);
        r.acceleration = vec3(&flat["x_ddot"]);
        r.yaw_rate = f(&flat["yaw_dot"]);
        c.reset(&m);
        let Actuation::Wrench { thrust, torque } = c.update(0.0, &m, &r).unwrap() else {
            panic!("a wrench")
        };
        let name = case["name"].as_str().unwrap();
        let u1 = f(&case["thrust_n"]);
        let tau = vec3(&case["moment_n_m"]);
        assert!(
            (thrust - u1).abs() < 1e-12 * u1.abs().max(1.0),
            "{name}: {thrust} vs {u1}"
        );
        assert!((torque - tau).norm() < 1e-12, "{name}: {torque} vs {tau}");
        // The logged set-point is R_des as Euler angles.
        let r_des = mat3(&case["r_des"]);
        let eta = c.record().attitude_ref;
        let back = UnitQuaternion::from_euler_angles(eta.x, eta.y, eta.z).to_rotation_matrix();
        assert!((back.matrix() - r_des).norm() < 1e-12, "{name}");
    }
}

/// A fast circle (period 6 s, radius 2 m, ±1 m in height, heading 0.3 rad) flown by `se3` on
/// the ideal plant equal to the design model (no cross inertia, a box that never binds), started
/// on the path: position, velocity, attitude and body rate of its flat outputs.
fn on_path(h: f64, feedforward: &str) -> RunOutput {
    let text = format!(
        r#"name = "ff"
duration_s = 6.0
[timing]
plant_step_s = {h}
attitude_step_s = {h}
position_step_s = 0.05
[plant]
kind = "ideal"
cross_inertia_kg_m2 = [0.0, 0.0, 0.0]
thrust_max_n = 100.0
torque_max_n_m = [10.0, 10.0, 10.0]
[path]
kind = "circle"
radius_m = 2.0
z_mean_m = 3.0
z_amplitude_m = 1.0
period_s = 6.0
yaw_rad = 0.3
[controller]
kind = "se3"
[controller.se3]
feedforward = "{feedforward}"
"#
    );
    let mut s: Scenario = toml::from_str(&text).unwrap();
    let path = quadctl::path::Circle::new([0.0, 0.0], 2.0, 3.0, 1.0, 6.0, 0.3).unwrap();
    let r = path.sample(0.0);
    let flat = flat_attitude(&r, 9.81).unwrap();
    let q = UnitQuaternion::from_matrix(&flat.rotation);
    let (roll, pitch, yaw) = q.euler_angles();
    s.initial.position_m = r.position.into();
    s.initial.velocity_m_s = r.velocity.into();
    s.initial.euler_rad = [roll, pitch, yaw];
    s.initial.body_rate_rad_s = flat.body_rate.into();
    s.build().unwrap().run()
}

fn max_error(out: &RunOutput) -> f64 {
    assert_eq!(out.termination, Termination::Completed);
    out.trace
        .rows
        .iter()
        .map(|r| r.position_error().norm())
        .fold(0.0, f64::max)
}

#[test]
fn flatness_feedforward_tracks_to_order_h_and_far_better_than_none() {
    let coarse = max_error(&on_path(0.002, "flatness"));
    let fine = max_error(&on_path(0.001, "flatness"));
    let none = max_error(&on_path(0.001, "none"));
    // O(h): halving the step halves the error (the zero-order hold of the command).
    let ratio = coarse / fine;
    assert!((1.7..2.3).contains(&ratio), "{coarse} / {fine} = {ratio}");
    assert!(fine < 1e-3, "{fine}");
    assert!(none > 20.0 * fine, "none {none} vs flatness {fine}");
}

/// `se3` with `inner` holding 2 m on the ideal plant (design model, a box that never binds)
/// for `duration` s, its INDI filter at `cutoff` Hz, with `extra` keys after `[plant]`'s (the
/// `[initial]` table among them).
fn hover(inner: &str, extra: &str, duration: f64, cutoff: f64) -> RunOutput {
    let text = format!(
        r#"name = "indi"
duration_s = {duration}
[plant]
kind = "ideal"
cross_inertia_kg_m2 = [0.0, 0.0, 0.0]
thrust_max_n = 100.0
torque_max_n_m = [10.0, 10.0, 10.0]
{extra}
[path]
kind = "pieces"
start_m = [0.0, 0.0, 2.0]
[[path.piece]]
kind = "hold"
duration_s = {duration}
[controller]
kind = "se3"
[controller.se3]
inner = "{inner}"
[controller.se3.indi]
cutoff_hz = {cutoff}
"#
    );
    let s: Scenario = toml::from_str(&text).unwrap();
    let out = s.build().unwrap().run();
    assert_eq!(out.termination, Termination::Completed, "{inner} {extra}");
    out
}

/// The roll error φ − φ_d at the end of a run with a constant body-torque disturbance.
fn steady_roll_error(inner: &str) -> f64 {
    let extra = "[initial]\nposition_m = [0.0, 0.0, 2.0]\n[[disturbance]]\nchannel = \"torque_x\"\nkind = \"step\"\nvalue = 0.05\nstart_s = 1.0\n";
    let out = hover(inner, extra, 8.0, 8.0);
    let last = out.trace.rows.last().unwrap();
    last.attitude_error().x
}

#[test]
fn indi_rejects_a_constant_torque_without_an_integrator() {
    // The PD law settles where k_R J e_R balances the disturbance: e ≈ 0.05/(544 · 0.004).
    let pd = steady_roll_error("pd");
    let expected = 0.05 / (544.0 * 0.004);
    assert!(
        (pd.abs() - expected).abs() < 0.15 * expected,
        "{pd} vs {expected}"
    );
    // INDI measures the torque it produces and the acceleration it gets: no offset.
    let indi = steady_roll_error("indi");
    assert!(indi.abs() < 0.01 * pd.abs(), "indi {indi}, pd {pd}");
}

/// The roll response from 0.3 rad at hover, φ(t) on [0, 1.5] s, with the plant's inertia
/// scaled by `scale` (the design inertia stays nominal).
fn roll_response(inner: &str, scale: f64, cutoff: f64) -> Vec<f64> {
    let extra = format!(
        "inertia_scale = {scale}\n[initial]\neuler_rad = [0.3, 0.0, 0.0]\nposition_m = [0.0, 0.0, 2.0]"
    );
    let out = hover(inner, &extra, 1.5, cutoff);
    out.trace.rows.iter().map(|r| r.eta.x).collect()
}

/// max_t |φ_scaled(t) − φ_nominal(t)| / φ(0) over inertia scales 0.7 and 1.3.
fn inertia_sensitivity(inner: &str, cutoff: f64) -> f64 {
    let nominal = roll_response(inner, 1.0, cutoff);
    [0.7, 1.3]
        .iter()
        .map(|&s| {
            roll_response(inner, s, cutoff)
                .iter()
                .zip(&nominal)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
                / 0.3
        })
        .fold(0.0, f64::max)
}

#[test]
fn with_the_inertia_off_by_30_percent_indi_changes_the_attitude_response_far_less() {
    // Measured (docs/se3.md §4): PD 0.046 of the 0.3 rad start; INDI 0.029 at its default
    // 8 Hz filter, 0.015 at 20 Hz, 0.007 at 50 Hz — the filter's delay is what INDI's
    // increment loop still feels of the inertia.
    let pd = inertia_sensitivity("pd", 8.0);
    assert!(pd > 0.02, "the PD law should feel the inertia: {pd}");
    let mut last = pd;
    for (cutoff, bound) in [(8.0, 0.75), (20.0, 0.4), (50.0, 0.2)] {
        let indi = inertia_sensitivity("indi", cutoff);
        eprintln!("roll response change at J ±30 %: PD {pd:.4}, INDI at {cutoff} Hz {indi:.4}");
        assert!(indi < bound * pd, "INDI at {cutoff} Hz: {indi} vs PD {pd}");
        assert!(indi < last);
        last = indi;
    }
}
