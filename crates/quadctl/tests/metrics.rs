//! The indexes of `docs/metrics.md` against values worked out by hand on a small synthetic trace.

use nalgebra::Vector3;
use quadctl::metrics::{compute, control_time, percentiles};
use quadctl::sim::{ControlTimes, Trace, TraceRow};

fn row(k: u64, t: f64, ex: f64, ephi: f64, u1: f64, tau_phi: f64) -> TraceRow {
    TraceRow {
        step: k,
        t,
        position: Vector3::new(1.0 + ex, 2.0, 3.0),
        velocity: Vector3::zeros(),
        eta: Vector3::new(ephi, 0.0, 3.1),
        body_rate: Vector3::zeros(),
        position_ref: Vector3::new(1.0, 2.0, 3.0),
        velocity_ref: Vector3::zeros(),
        // ψ error wraps: 3.1 − (−3.1) = 6.2 → 6.2 − 2π = −0.0832.
        eta_ref: Vector3::new(0.0, 0.0, -3.1),
        thrust_cmd: u1,
        torque_cmd: Vector3::new(tau_phi, 0.0, 0.0),
        thrust: u1,
        torque_body: Vector3::zeros(),
        eta_cmd: Vector3::zeros(),
        actuator_saturated: k == 1,
        position_update: k.is_multiple_of(2),
        thrust_limited: k == 2,
        tilt_limited: false,
        rotors: Default::default(),
        control: Default::default(),
        sensing: Default::default(),
    }
}

#[test]
fn metrics_equal_hand_computed_values() {
    // Rows at t = 0, 1, 2, 3, 4.5 s (uneven spacing on purpose): plant step 0.5 s, rows at
    // steps 0, 2, 4, 6, 9.
    let ts = [0.0, 1.0, 2.0, 3.0, 4.5];
    let steps = [0, 2, 4, 6, 9];
    let ex = [0.0, 1.0, -1.0, 2.0, 0.0];
    let ephi = [0.1, 0.1, 0.1, 0.1, 0.1];
    let u1 = [7.0, 7.0, 8.0, 6.0, 6.0];
    let tau = [0.0, 0.5, 0.5, -0.5, 0.0];
    let rows = (0..5)
        .map(|k| {
            let mut r = row(k as u64, ts[k], ex[k], ephi[k], u1[k], tau[k]);
            r.step = steps[k];
            r
        })
        .collect();
    let trace = Trace {
        rows,
        plant_step: 0.5,
    };
    let times = ControlTimes {
        position_us: vec![3.0, 1.0, 2.0],
        attitude_us: vec![0.5; 10],
    };
    let m = compute(&trace);
    // ISE x: ½·1·(0+1) + ½·1·(1+1) + ½·1·(1+4) + ½·1.5·(4+0) = 0.5 + 1 + 2.5 + 3 = 7.
    assert!((m.ise.x - 7.0).abs() < 1e-15, "{}", m.ise.x);
    // IAE x: ½(0+1) + ½(1+1) + ½(1+2) + ¾(2+0) = 0.5 + 1 + 1.5 + 1.5 = 4.5.
    assert!((m.iae.x - 4.5).abs() < 1e-15);
    // φ constant 0.1: ISE = 0.01 · 4.5, RMSE = 0.1.
    assert!((m.ise.phi - 0.045).abs() < 1e-15);
    assert!((m.rmse.phi - 0.1).abs() < 1e-15);
    assert!((m.rmse.x - (7.0f64 / 4.5).sqrt()).abs() < 1e-15);
    // ψ error −0.0832 wrapped, constant.
    let epsi = 6.2 - 2.0 * std::f64::consts::PI;
    assert!((m.ise.psi - epsi * epsi * 4.5).abs() < 1e-14);
    assert_eq!(m.ise.y, 0.0);
    // Final window [0.5, 4.5]: max |ex| = 2 (t = 3), the t = 0 row is outside.
    assert_eq!(m.final_max_error.x, 2.0);
    // IADU U1: |0| + |1| + |−2| + |0| = 3; τφ: 0.5 + 0 + 1 + 0.5 = 2.
    assert_eq!(m.iadu.thrust, 3.0);
    assert_eq!(m.iadu.tau_phi, 2.0);
    // Saturation: 1 of 4 plant steps (rows 0–3); thrust limit: 1 of 3 position updates.
    assert_eq!(m.actuator_saturation_fraction, 0.25);
    assert!((m.thrust_limit_fraction - 1.0 / 3.0).abs() < 1e-15);
    assert_eq!(m.duration_s, 4.5);
    let c = control_time(&times);
    assert_eq!(c.position.median, 2.0);
    assert_eq!(c.attitude.p99, 0.5);
    assert_eq!(control_time(&ControlTimes::default()).position.p99, 0.0);
}

#[test]
fn a_diverged_trace_uses_the_rows_before_its_first_non_finite_value() {
    let mut rows: Vec<TraceRow> = (0..4)
        .map(|k| row(k, k as f64, 1.0, 0.0, 7.0, 0.0))
        .collect();
    rows[3].torque_cmd.x = f64::NAN;
    let m = compute(&Trace {
        rows,
        plant_step: 1.0,
    });
    // Rows 0–2 used: T = 2 s, ISE x = 2.
    assert_eq!(m.duration_s, 2.0);
    assert_eq!(m.ise.x, 2.0);
    // All three rows used were integrated (the cut row is the fourth): 1 saturated of 3.
    assert!((m.actuator_saturation_fraction - 1.0 / 3.0).abs() < 1e-15);
    assert!(m.iadu.tau_phi.is_finite());
}

#[test]
fn percentiles_use_nearest_rank() {
    let v: Vec<f64> = (1..=100).map(f64::from).collect();
    let p = percentiles(&v);
    assert_eq!((p.median, p.p99), (50.0, 99.0));
    assert_eq!(percentiles(&[]).median, 0.0);
}
