//! The sensing stage in the loop (docs/sensing.md): the identity when it measures exactly, the
//! latencies as exact shifts of k plant steps, reruns bit-identical per seed, bad keys named.

use quadctl::metrics::{run_scored, Keep};
use quadctl::scenario::Scenario;
use quadctl::sensors::{
    Delayed, EstimatorParams, ImuParams, MocapImu, MocapImuParams, MocapParams, Sensors,
};
use quadctl::signals::{ActuatorFeedback, Measurement, TrueState};
use quadctl::sim::{RunOutput, SENSING_COLUMNS};

fn scenario(name: &str, sets: &[&str]) -> Scenario {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Scenario::builtin(name)
        .unwrap()
        .with_values(&sets)
        .unwrap_or_else(|e| panic!("{sets:?}: {e}"))
}

fn run(s: &Scenario) -> RunOutput {
    s.build().unwrap().run()
}

/// Zero noise, zero latency, every sensor at the attitude rate: `mocap-imu` + `none` hands the
/// controller the same data by another path, so the trace is the ideal one (bit for bit here;
/// round-off would be allowed).
#[test]
fn exact_mocap_imu_with_no_estimator_reproduces_the_ideal_trace() {
    let exact = [
        "sensors.kind=mocap-imu",
        "sensors.imu.gyro_noise_density=0.0",
        "sensors.imu.accel_noise_density=0.0",
        "sensors.imu.gyro_bias_walk=0.0",
        "sensors.imu.accel_bias_walk=0.0",
        "sensors.mocap.position_sigma_m=0.0",
        "sensors.mocap.velocity_sigma_m_s=0.0",
        "sensors.mocap.attitude_sigma_rad=0.0",
    ];
    for (timing, rate, every) in [
        (vec!["duration_s=12.0"], "1000.0", 1),
        (
            vec!["duration_s=6.0", "timing.attitude_step_s=0.002"],
            "500.0",
            2,
        ),
    ] {
        let ideal = run(&scenario("circle-rotors", &timing));
        let mocap_rate = format!("sensors.mocap.rate_hz={rate}");
        let mut sets: Vec<&str> = timing.clone();
        sets.extend(exact);
        sets.push(&mocap_rate);
        let sensed = run(&scenario("circle-rotors", &sets));
        assert_eq!(ideal.termination, sensed.termination);
        assert_eq!(ideal.trace.rows.len(), sensed.trace.rows.len());
        let n = ideal.columns.len();
        assert_eq!(sensed.columns.len(), n + SENSING_COLUMNS.names().len());
        let mut worst = 0.0f64;
        for (a, b) in ideal.trace.rows.iter().zip(&sensed.trace.rows) {
            let (mut va, mut vb) = (Vec::new(), Vec::new());
            ideal.columns.extend_row(a, &mut va);
            sensed.columns.extend_row(b, &mut vb);
            for (x, y) in va.iter().zip(&vb[..n]) {
                worst = worst.max((x - y).abs() / x.abs().max(1.0));
            }
            // The controller's view is the true state at the sensors' samples.
            if b.step % every == 0 {
                assert_eq!(b.sensing.position, b.position);
                assert_eq!(b.sensing.eta, b.eta);
            }
        }
        assert!(worst <= 1e-12, "largest difference {worst}");
    }
}

/// (S47): with `latency.estimate_s` = 7 plant steps the controller sees at row k the state of
/// row k − 7 (row 0's before), exactly; the measured error of that view is in metrics.
#[test]
fn an_estimation_latency_of_k_steps_shifts_the_controllers_input_by_k_steps() {
    let s = scenario(
        "circle-rotors",
        &["duration_s=4.0", "latency.estimate_s=0.007"],
    );
    let (out, metrics) = run_scored(&mut s.build().unwrap(), Keep::All);
    let rows = &out.trace.rows;
    for k in 0..rows.len() {
        let j = k.saturating_sub(7);
        assert_eq!(rows[k].sensing.position, rows[j].position, "row {k}");
        assert_eq!(rows[k].sensing.velocity, rows[j].velocity);
        assert_eq!(rows[k].sensing.eta, rows[j].eta);
        assert_eq!(rows[k].sensing.body_rate, rows[j].body_rate);
    }
    assert!(metrics.estimation_error_rms.unwrap().position_m > 0.0);
}

/// (S47) on a noisy stage: the delayed stage's measurements are the undelayed one's, k steps late.
#[test]
fn a_delayed_stage_hands_on_its_inner_measurements_k_steps_late() {
    let params = MocapImuParams {
        imu: ImuParams::typical(500.0),
        mocap_rate_hz: 100.0,
        mocap: MocapParams::default(),
        mocap_latency_s: 0.01,
        estimator: EstimatorParams::default(),
        seed: 4,
        plant_step: 0.001,
        gravity: 9.81,
    };
    let mut plain = MocapImu::new(&params).unwrap();
    let mut delayed = Delayed::new(Box::new(MocapImu::new(&params).unwrap()), 13).unwrap();
    let mut seen = Vec::new();
    for k in 0..400u64 {
        let t = k as f64 * 1e-3;
        let z = nalgebra::Vector3::zeros();
        let body = quadctl::model::PlantState::from_euler(
            nalgebra::Vector3::new(t.sin(), t, 1.0),
            nalgebra::Vector3::new(t.cos(), 1.0, 0.0),
            nalgebra::Vector3::new(0.1 * t, 0.0, t),
            z,
        );
        let state = TrueState::new(body, None);
        let exact = Measurement::exact(t, &state, ActuatorFeedback::default());
        seen.push(plain.measure(t, &state, &exact));
        let d = delayed.measure(t, &state, &exact);
        assert_eq!(d, seen[(k as usize).saturating_sub(13)], "step {k}");
    }
}

/// (S47): with `latency.actuation_s` = 3 plant steps the ideal plant applies at row k the thrust
/// the controller commanded at row k − 3 (the first command before).
#[test]
fn an_actuation_latency_of_k_steps_delays_the_applied_command_by_k_steps() {
    let s = scenario("circle", &["duration_s=3.0", "latency.actuation_s=0.003"]);
    let out = run(&s);
    let rows = &out.trace.rows;
    let n = rows.len() - 1;
    for k in 0..n {
        let j = k.saturating_sub(3);
        assert_eq!(
            rows[k].thrust,
            rows[j].thrust_cmd.clamp(0.0, 20.0),
            "row {k}"
        );
    }
    // Without latency the same run applies each command at once.
    let zero = run(&scenario("circle", &["duration_s=3.0"]));
    assert!(zero.trace.rows[..n]
        .iter()
        .all(|r| r.thrust == r.thrust_cmd.clamp(0.0, 20.0)));
    assert_ne!(zero.trace.rows, out.trace.rows);
}

/// A rerun with the same seed is bit-identical; another seed draws other noise.
#[test]
fn the_same_seed_repeats_bit_for_bit_and_another_differs() {
    let short = ["duration_s=5.0"];
    let a = run(&scenario("circle-rotors-sensed", &short));
    let b = run(&scenario("circle-rotors-sensed", &short));
    assert_eq!(a.trace, b.trace);
    let c = run(&scenario(
        "circle-rotors-sensed",
        &["duration_s=5.0", "sensors.seed=2"],
    ));
    assert_ne!(a.trace, c.trace);
    assert_eq!(a.termination, quadctl::sim::Termination::Completed);
}

/// The built-in flies, with its estimation error in its metrics; an unsensed run has none.
#[test]
fn the_sensed_circle_flies_and_reports_its_estimation_error() {
    let s = scenario("circle-rotors-sensed", &[]);
    let (out, m) = run_scored(&mut s.build().unwrap(), Keep::Nothing);
    assert_eq!(out.termination, quadctl::sim::Termination::Completed);
    let e = m.estimation_error_rms.unwrap();
    assert!(
        e.position_m < 2e-3 && e.velocity_m_s < 2e-2 && e.attitude_rad < 2e-3,
        "{e:?}"
    );
    assert!(m.rmse.x < 0.2, "{:?}", m.rmse);
    let (_, ideal) = run_scored(
        &mut scenario("circle-rotors", &["duration_s=2.0"])
            .build()
            .unwrap(),
        Keep::Nothing,
    );
    assert!(ideal.estimation_error_rms.is_none());
}

/// Resolved, a sensed scenario writes every key of its kinds and reads back the same; an
/// unsensed one writes none of the new tables.
#[test]
fn resolved_scenarios_write_the_sensing_keys_only_where_used() {
    let s = scenario("circle-rotors-sensed", &[]).resolved();
    let text = toml::to_string(&s).unwrap();
    for key in [
        "[sensors.imu]",
        "rate_hz = 1000.0",
        "[sensors.mocap]",
        "[estimator]",
        "seed = 1",
    ] {
        assert!(text.contains(key), "{key} in {text}");
    }
    let back: Scenario = toml::from_str(&text).unwrap();
    assert_eq!(back, s);
    assert_eq!(back.resolved(), s);
    let plain = toml::to_string(&scenario("circle-rotors", &[]).resolved()).unwrap();
    for table in ["[sensors", "[estimator]", "[latency]"] {
        assert!(!plain.contains(table), "{table}");
    }
}

/// Bad keys are refused at build, naming the key (library side of the CLI's exit 2).
#[test]
fn bad_sensing_keys_are_refused_naming_them() {
    let base = "circle-rotors-sensed";
    for (set, key) in [
        (
            "sensors.imu.gyro_noise_density=-1.0",
            "sensors.imu.gyro_noise_density",
        ),
        (
            "sensors.imu.accel_bias_walk=-1e-4",
            "sensors.imu.accel_bias_walk",
        ),
        (
            "sensors.mocap.position_sigma_m=-0.001",
            "sensors.mocap.position_sigma_m",
        ),
        (
            "sensors.mocap.attitude_sigma_rad=-0.001",
            "sensors.mocap.attitude_sigma_rad",
        ),
        ("sensors.imu.rate_hz=300.0", "sensors.imu.rate_hz"),
        ("sensors.imu.rate_hz=2000.0", "sensors.imu.rate_hz"),
        ("sensors.mocap.rate_hz=0.0", "sensors.mocap.rate_hz"),
        ("sensors.mocap.rate_hz=70.0", "sensors.mocap.rate_hz"),
        ("sensors.mocap.latency_s=0.0105", "sensors.mocap.latency_s"),
        ("sensors.mocap.latency_s=41.0", "sensors.mocap.latency_s"),
        ("latency.estimate_s=0.0005", "latency.estimate_s"),
        ("latency.estimate_s=-0.01", "latency.estimate_s"),
        ("latency.actuation_s=40.5", "latency.actuation_s"),
        (
            "sensors.mocap.dropout_prob=1.0",
            "sensors.mocap.dropout_prob",
        ),
        (
            "sensors.mocap.dropout_prob=-0.1",
            "sensors.mocap.dropout_prob",
        ),
        ("estimator.k_p_rad_s=-1.0", "estimator.k_p_rad_s"),
        ("estimator.k_i=-0.05", "estimator.k_i"),
    ] {
        let e = Scenario::builtin(base)
            .unwrap()
            .with_values(&[set.to_string()])
            .unwrap_err();
        assert_eq!(e.key(), Some(key), "{set}: {e}");
    }
    for (sets, key) in [
        (vec!["sensors.imu.rate_hz=100.0"], "sensors.imu"),
        (vec!["sensors.seed=3"], "sensors.seed"),
        (vec!["estimator.kind=complementary"], "estimator.kind"),
        (
            vec!["sensors.kind=mocap-imu", "estimator.k_i=0.1"],
            "estimator.k_i",
        ),
    ] {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        let e = Scenario::builtin("circle")
            .unwrap()
            .with_values(&sets)
            .unwrap_err();
        assert_eq!(e.key(), Some(key), "{sets:?}: {e}");
    }
}
