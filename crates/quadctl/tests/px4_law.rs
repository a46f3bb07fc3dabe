//! The PX4 cascade (docs/px4.md, S35–S38): the torque authority that converts PX4's normalised
//! gains to N·m, the hover poles of its attitude and rate loops against a linearisation, the
//! limits it keeps, the rate integrator's rules and the anti-windup after saturation.

use nalgebra::{Matrix5, UnitQuaternion, Vector3, Vector5};
use quadctl::control::px4::attitude::{rate_setpoint, AttitudeGains};
use quadctl::control::px4::rate::{Px4Rate, RateGains};
use quadctl::control::px4::torque_authority;
use quadctl::model::presets::VehiclePreset;
use quadctl::scenario::Scenario;
use quadctl::signals::Limit;
use quadctl::sim::{RunOutput, Termination};

#[test]
fn the_torque_authority_is_pxs_normalisation_of_the_rotors() {
    // The paper's vehicle: plus layout, l = 0.21 m, T_max,i = k_η Ω_max² = 5 N.
    let paper = VehiclePreset::Paper.rotors();
    let t = paper.k_eta * paper.speed_max.powi(2);
    assert!((t - 5.0).abs() < 1e-4);
    let s = torque_authority(&paper);
    let l = 0.21;
    assert!((s.x - 2f64.sqrt() * t * l).abs() < 1e-12, "{s}");
    assert!((s.y - s.x).abs() < 1e-12);
    assert!((s.z - 4.0 * t * paper.k_m / paper.k_eta).abs() < 1e-12);
    // The Hummingbird: x layout at 0.17 m, 2 T l on roll and pitch (notes: 4.26 N·m at
    // l_xy = 0.1202 m, i.e. 2√2 T l_xy).
    let hb = VehiclePreset::Hummingbird.rotors();
    let t = hb.k_eta * hb.speed_max.powi(2);
    let s = torque_authority(&hb);
    assert!((s.x - 2.0 * t * 0.17).abs() < 1e-9, "{s}");
    assert!((s.x - 4.26).abs() < 0.01);
    assert!((s.z - 1.224).abs() < 0.001, "{s}");
}

/// PX4's default attitude and rate gains on the paper vehicle's roll axis (J = 0.004 kg·m²).
fn roll_loops() -> (AttitudeGains, RateGains, f64) {
    let s = torque_authority(&VehiclePreset::Paper.rotors());
    let deg = std::f64::consts::PI / 180.0;
    let att = AttitudeGains {
        p: Vector3::new(4.0, 4.0, 2.8),
        yaw_weight: 0.4,
        rate_max: Vector3::new(220.0 * deg, 220.0 * deg, 200.0 * deg),
    };
    let rate = RateGains {
        p: Vector3::new(0.15, 0.15, 0.2),
        i: Vector3::new(0.2, 0.2, 0.1),
        d: Vector3::new(0.003, 0.003, 0.0),
        ff: Vector3::zeros(),
        int_limit: 0.3,
        authority: s,
    };
    (att, rate, 0.004)
}

/// The linearisation at hover of the roll axis: x = [φ, φ̇, I, z1, z2] with
/// e = −K_att φ − φ̇, İ = K_I e, the derivative filter (20 Hz Butterworth) z on φ̈,
/// τ = S (K_P e + I − K_D z1), φ̈ = τ/J.
fn linearisation() -> Matrix5<f64> {
    let (att, rate, j) = roll_loops();
    let (ka, kp, ki, kd, s) = (att.p.x, rate.p.x, rate.i.x, rate.d.x, rate.authority.x);
    let wc = 2.0 * std::f64::consts::PI * 20.0;
    // φ̈ = (S/J)(K_P(−K_a φ − φ̇) + I − K_D z1)
    let acc = [-s * kp * ka / j, -s * kp / j, s / j, -s * kd / j, 0.0];
    let mut a = Matrix5::zeros();
    a[(0, 1)] = 1.0;
    for c in 0..5 {
        a[(1, c)] = acc[c];
    }
    a[(2, 0)] = -ki * ka;
    a[(2, 1)] = -ki;
    a[(3, 4)] = 1.0;
    for c in 0..5 {
        a[(4, c)] = wc * wc * acc[c];
    }
    a[(4, 3)] -= wc * wc;
    a[(4, 4)] -= 2f64.sqrt() * wc;
    a
}

#[test]
fn hover_poles_match_the_linearisation() {
    let a = linearisation();
    let poles = a.complex_eigenvalues();
    assert!(poles.iter().all(|p| p.re < 0.0), "unstable: {poles:?}");
    // The discrete loops (1 kHz, backward-difference derivative, bilinear Butterworth, the
    // command held over the step) flown on the rigid roll axis from φ = 0.05 rad…
    let (att, gains, j) = roll_loops();
    let h = 0.001;
    let mut rate = Px4Rate::new(gains, 20.0, h).unwrap();
    let (mut phi, mut dphi) = (0.05_f64, 0.0_f64);
    let mut flown = Vec::new();
    for _ in 0..1500 {
        flown.push(phi);
        let q = UnitQuaternion::from_euler_angles(phi, 0.0, 0.0);
        let w_sp = rate_setpoint(&att, &q, &UnitQuaternion::identity(), 0.0);
        let tau = rate.update(&w_sp, &Vector3::new(dphi, 0.0, 0.0), [Limit::Free; 3]);
        let acc = tau.x / j;
        phi += dphi * h + 0.5 * acc * h * h;
        dphi += acc * h;
    }
    // …follow the linear model's response, x(t) = e^{At} x0, to 2 % of the start.
    let x0 = Vector5::new(0.05, 0.0, 0.0, 0.0, 0.0);
    let mut worst: f64 = 0.0;
    for (k, phi) in flown.iter().enumerate().step_by(10) {
        let predicted = ((a * (k as f64 * h)).exp() * x0)[0];
        worst = worst.max((phi - predicted).abs());
    }
    assert!(worst < 0.02 * 0.05, "worst {worst}");
    // The response is not the loops' open-loop one: the poles are those of the closed loop.
    eprintln!("hover poles of PX4's roll loops (paper vehicle): {poles:?}");
    assert!(flown[1499].abs() < 0.1 * 0.05);
}

#[test]
fn the_rate_integrator_keeps_its_rules() {
    let (_, gains, _) = roll_loops();
    let mut rate = Px4Rate::new(gains, 20.0, 0.001).unwrap();
    // A sustained error winds it up to its clamp, no further.
    for _ in 0..20_000 {
        rate.update(
            &Vector3::new(1.0, -1.0, 0.5),
            &Vector3::zeros(),
            [Limit::Free; 3],
        );
    }
    let i = rate.integral();
    assert_eq!((i.x, i.y, i.z), (0.3, -0.3, 0.3));
    // Frozen in the direction of a saturated axis, free the other way.
    rate.reset();
    for _ in 0..100 {
        rate.update(
            &Vector3::new(1.0, -1.0, 0.0),
            &Vector3::zeros(),
            [Limit::Upper, Limit::Upper, Limit::Free],
        );
    }
    let i = rate.integral();
    assert_eq!(i.x, 0.0);
    assert!(i.y < 0.0);
    // No integration at errors of 400°/s and beyond.
    rate.reset();
    rate.update(
        &Vector3::new(7.0, 0.0, 0.0),
        &Vector3::zeros(),
        [Limit::Free; 3],
    );
    assert_eq!(rate.integral().x, 0.0);
}

fn px4(path: &str, extra: &str, duration: f64) -> RunOutput {
    let text = format!(
        r#"name = "px4"
duration_s = {duration}
[termination]
max_position_error_m = 200.0
[plant]
kind = "ideal"
cross_inertia_kg_m2 = [0.0, 0.0, 0.0]
[initial]
position_m = [0.0, 0.0, 1.0]
[path]
kind = "pieces"
start_m = [0.0, 0.0, 1.0]
{path}
[controller]
kind = "px4"
{extra}
"#
    );
    let s: Scenario = toml::from_str(&text).unwrap_or_else(|e| panic!("{e}"));
    let out = s.build().unwrap().run();
    assert_eq!(out.termination, Termination::Completed);
    out
}

#[test]
fn every_limit_is_kept_on_a_long_jump() {
    // 40 m across and 15 m up at once: the speed, tilt and thrust limits all bind.
    let out = px4(
        "[[path.piece]]\nkind = \"step\"\nduration_s = 25.0\nto_m = [40.0, -10.0, 16.0]\n",
        "thrust_max_n = 14.0\nthrust_min_n = 1.0\n",
        25.0,
    );
    let rows = &out.trace.rows[1..];
    let max =
        |f: &dyn Fn(&quadctl::sim::TraceRow) -> f64| rows.iter().map(f).fold(f64::MIN, f64::max);
    let min =
        |f: &dyn Fn(&quadctl::sim::TraceRow) -> f64| rows.iter().map(f).fold(f64::MAX, f64::min);
    let (lo, hi) = (min(&|r| r.thrust_cmd), max(&|r| r.thrust_cmd));
    assert!(hi <= 14.0 && lo >= 1.0, "{lo} {hi}");
    assert!(
        max(&|r| r.thrust_cmd) > 13.9,
        "the thrust limit should bind"
    );
    // The attitude set-point's tilt stays within 45°.
    let tilt = |r: &quadctl::sim::TraceRow| {
        let q = UnitQuaternion::from_euler_angles(r.eta_ref.x, r.eta_ref.y, r.eta_ref.z);
        (q * Vector3::z()).z.clamp(-1.0, 1.0).acos()
    };
    assert!(max(&tilt) <= 45f64.to_radians() + 1e-9, "{}", max(&tilt));
    // The speeds follow set-points limited to 12 m/s across, 3 m/s up (the set-points
    // themselves: `set_points_keep_their_limits`), overshooting them by a few per cent.
    assert!(max(&|r| r.velocity.xy().norm()) < 12.0 * 1.1);
    assert!(
        max(&|r| r.velocity.xy().norm()) > 11.0,
        "the speed limit should be reached"
    );
    assert!(
        max(&|r| r.velocity.z) < 3.0 * 1.3,
        "{}",
        max(&|r| r.velocity.z)
    );
    assert!(max(&|r| r.velocity.z) > 2.8);
    // The body rates stay near their 220°/s and 200°/s set-point limits.
    assert!(max(&|r| r.body_rate.x.abs().max(r.body_rate.y.abs())) < 220f64.to_radians() * 1.1);
    // And it gets there.
    let last = rows.last().unwrap();
    assert!(
        last.position_error().norm() < 0.05,
        "{}",
        last.position_error().norm()
    );
}

/// The height overshoot above a 6 m climb with the thrust limited to 1.25 m g.
fn climb_overshoot(anti_windup: bool) -> f64 {
    let weight = 0.74 * 9.81;
    let out = px4(
        "[[path.piece]]\nkind = \"step\"\nduration_s = 15.0\nto_m = [0.0, 0.0, 7.0]\n",
        &format!(
            "thrust_max_n = {}\n[controller.px4]\nanti_windup = {anti_windup}\nvel_max_up_m_s = 6.0\n",
            1.25 * weight
        ),
        15.0,
    );
    out.trace
        .rows
        .iter()
        .map(|r| r.position.z - 7.0)
        .fold(0.0, f64::max)
}

#[test]
fn the_anti_windup_bounds_the_overshoot_after_saturation() {
    let with = climb_overshoot(true);
    let without = climb_overshoot(false);
    eprintln!("overshoot above a 6 m climb at T_max = 1.25 m g: {with:.3} m with PX4's anti-windup, {without:.3} m without");
    assert!(without > 0.2, "{without}");
    assert!(with < 0.5 * without, "{with} vs {without}");
}

#[test]
fn set_points_keep_their_limits() {
    use quadctl::control::px4::{Px4Control, Px4Gains, Px4Settings};
    use quadctl::control::Controller;
    use quadctl::model::{ActuatorLimits, PlantParams, PlantState, VehicleParams};
    use quadctl::plant::{Environment, IdealPlant, Plant};
    use quadctl::signals::{Measurement, Reference};
    let vehicle = VehicleParams::paper();
    let settings = Px4Settings::default();
    let authority = torque_authority(&VehiclePreset::Paper.rotors());
    let gains = Px4Gains::new(&settings, 1.0, 14.0, authority.into()).unwrap();
    let h = 0.001;
    let mut c = Px4Control::new(gains, vehicle.mass(), vehicle.gravity(), h, None).unwrap();
    let mut plant = IdealPlant::new(
        PlantParams::nominal(&vehicle).unwrap(),
        ActuatorLimits::default(),
    );
    let start = PlantState::from_euler(
        Vector3::new(0.0, 0.0, 1.0),
        Vector3::zeros(),
        Vector3::zeros(),
        Vector3::zeros(),
    );
    plant.reset(&start);
    let target = Reference::hold(Vector3::new(40.0, -10.0, 16.0), 1.0);
    let mut feedback = Default::default();
    let environment = Environment {
        wind: Vector3::zeros(),
        disturbance: Default::default(),
    };
    let (mut fastest_xy, mut fastest_up, mut most_tilt): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for k in 0..20_000 {
        let m = Measurement::exact(k as f64 * h, plant.state(), feedback);
        if k == 0 {
            c.reset(&m);
        }
        let a = c.update(k as f64 * h, &m, &target).unwrap();
        let sp = *c.setpoint().unwrap();
        assert!(sp.velocity.xy().norm() <= 12.0 + 1e-9);
        assert!(sp.velocity.z <= 3.0 + 1e-12 && sp.velocity.z >= -1.5 - 1e-12);
        assert!(sp.thrust >= 1.0 && sp.thrust <= 14.0);
        let tilt = (sp.attitude * Vector3::z()).z.clamp(-1.0, 1.0).acos();
        assert!(tilt <= 45f64.to_radians() + 1e-9);
        assert!(c.velocity_integral().z.abs() <= vehicle.gravity());
        assert!(c.rate_integral().amax() <= 0.3);
        fastest_xy = fastest_xy.max(sp.velocity.xy().norm());
        fastest_up = fastest_up.max(sp.velocity.z);
        most_tilt = most_tilt.max(tilt);
        feedback = plant.command(&a);
        plant.step(&environment, h);
    }
    // The limits bind (so the checks above are not vacuous).
    assert!(
        fastest_xy > 11.99 && fastest_up > 2.99 && most_tilt > 0.5,
        "{fastest_xy} {fastest_up} {most_tilt}"
    );
    assert!((plant.state().body.position - target.position).norm() < 0.5);
}

/// One position update (S35–S36) against the equations worked by hand: from v = (0.5, 0, 0) at
/// the origin towards p_r = (1, 2, 0.5), ṗ_r = (0.1, 0, 0), p̈_r = (0.2, 0, 0), ψ_r = 0.3 on the
/// paper vehicle (m = 0.74 kg, g = 9.81): v_sp = ṗ_r − K_pos e_p = (1.05, 1.9, 0.5), ε_v =
/// (0.55, 1.9, 0.5), a_sp = p̈_r + K_vP ε_v = (1.19, 3.42, 2.0) (no integral, no derivative yet);
/// F = m (g + a_z) (a_x, a_y, g)/g, unlimited below 20 N; then the vertical
/// priority cuts F_z to √(T_max² − r²), r = 0.3 T_max, and F_xy to √(T_max² − F_z²), with
/// T_max = 8 N.
#[test]
fn a_position_update_is_the_equations_worked_by_hand() {
    use quadctl::control::px4::position::Px4Position;
    use quadctl::control::px4::{Px4Gains, Px4Settings};
    use quadctl::model::PlantState;
    use quadctl::signals::{ActuatorFeedback, Measurement, Reference, TrueState};
    let (m, g) = (0.74, 9.81);
    let state = PlantState::from_euler(
        Vector3::zeros(),
        Vector3::new(0.5, 0.0, 0.0),
        Vector3::zeros(),
        Vector3::zeros(),
    );
    let meas = Measurement::exact(
        0.0,
        &TrueState::new(state, None),
        ActuatorFeedback::default(),
    );
    let mut r = Reference::hold(Vector3::new(1.0, 2.0, 0.5), 0.3);
    r.velocity = Vector3::new(0.1, 0.0, 0.0);
    r.acceleration = Vector3::new(0.2, 0.0, 0.0);
    let update = |t_max: f64| {
        let gains = Px4Gains::new(&Px4Settings::default(), 0.0, t_max, [1.0; 3]).unwrap();
        let mut p = Px4Position::new(gains, m, g, 0.01).unwrap();
        let sp = p.update(&meas, &r, Limit::Free);
        (sp, p.integral())
    };
    let (sp, integral) = update(20.0);
    let close = |a: Vector3<f64>, b: Vector3<f64>| (a - b).amax() < 1e-12;
    assert!(
        close(sp.velocity, Vector3::new(1.05, 1.9, 0.5)),
        "{}",
        sp.velocity
    );
    assert!(
        close(sp.acceleration, Vector3::new(1.19, 3.42, 2.0)),
        "{}",
        sp.acceleration
    );
    let f = Vector3::new(1.19, 3.42, g) * (m * (g + 2.0) / g);
    assert!(close(sp.thrust_vector, f), "{} vs {f}", sp.thrust_vector);
    assert!((sp.thrust - f.norm()).abs() < 1e-12 && !sp.thrust_limited && !sp.tilt_limited);
    // The attitude set-point: thrust axis along F, x axis ⊥ y_C = (−sin ψ, cos ψ, 0).
    let rot = sp.attitude.to_rotation_matrix();
    assert!(close(rot * Vector3::z(), f.normalize()));
    assert!(
        (rot * Vector3::x())
            .dot(&Vector3::new(-0.3f64.sin(), 0.3f64.cos(), 0.0))
            .abs()
            < 1e-12
    );
    // I_v += K_vI ⊙ ε_v Δ (no anti-windup correction: the thrust produces what is asked).
    assert!(
        close(
            integral,
            Vector3::new(0.4 * 0.55, 0.4 * 1.9, 2.0 * 0.5) * 0.01
        ),
        "{integral}"
    );
    // Vertical priority at T_max = 8 N.
    let (sp, integral) = update(8.0);
    let reserve: f64 = 0.3 * 8.0;
    let fz = (64.0 - reserve * reserve).sqrt();
    let fxy = (64.0 - fz * fz).sqrt();
    assert!(
        (sp.thrust_vector.z - fz).abs() < 1e-12,
        "{}",
        sp.thrust_vector
    );
    assert!((sp.thrust_vector.xy().norm() - fxy).abs() < 1e-12);
    assert!((sp.thrust_vector.xy().normalize() - f.xy().normalize()).amax() < 1e-12);
    assert!(sp.thrust == 8.0 && sp.thrust_limited);
    // The z integrator is frozen at the upper limit (ε_v,z > 0); x–y integrate the error less
    // the tracking correction (2/K_vP) (a_sp,xy − F_xy/m), the cut thrust producing less than
    // asked (‖F_xy/m‖ = 2.4/0.74 < ‖a_sp,xy‖ = 3.62).
    assert!(sp.thrust_vector.xy().norm() / m < Vector3::new(1.19, 3.42, 0.0).norm());
    assert_eq!(integral.z, 0.0);
    let arw = (Vector3::new(1.19, 3.42, 0.0)
        - Vector3::new(sp.thrust_vector.x, sp.thrust_vector.y, 0.0) / m)
        * (2.0 / 1.8);
    let expected =
        (Vector3::new(0.55, 1.9, 0.0) - arw).component_mul(&Vector3::new(0.4, 0.4, 0.0)) * 0.01;
    assert!(
        close(Vector3::new(integral.x, integral.y, 0.0), expected),
        "{integral} vs {expected}"
    );
}
