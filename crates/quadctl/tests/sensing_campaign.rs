//! Campaigns vary the sensing keys like any other (docs/sensing.md §1): the sensors' seed, the
//! noise levels and the latencies; a draw's value reaches its run, and a distribution that can
//! produce a bad latency is refused at load, naming the key.

use quadctl::campaign::Campaign;

const FILE: &str = r#"
[campaign]
name = "sensing"
base = ["circle-rotors-sensed"]
runs = 4
seed = 5
controllers = ["mpc-hinf"]
set = { "duration_s" = 1.0 }

[[vary]]
key = "sensors.seed"
dist = "seed"

[[vary]]
key = "sensors.imu.gyro_noise_density"
dist = "uniform"
low = 0.5e-4
high = 2.0e-4

[[vary]]
key = "sensors.mocap.latency_s"
dist = "choice"
values = [0.0, 0.01, 0.02]

[[vary]]
key = "latency.estimate_s"
dist = "choice"
values = [0.0, 0.002]
"#;

#[test]
fn a_campaign_varies_the_seed_the_noise_and_the_latencies() {
    let c = Campaign::from_text("sensing.toml", FILE).unwrap();
    assert_eq!(
        &c.columns()[3..7],
        [
            "sensors.seed",
            "sensors.imu.gyro_noise_density",
            "sensors.mocap.latency_s",
            "latency.estimate_s"
        ]
    );
    let rows = c.run_range(0..4, 2, &|_| {}).unwrap();
    assert_eq!(rows.len(), 4);
    assert!(
        rows.iter().all(|r| r.termination == "completed"),
        "{:?}",
        rows.iter().map(|r| &r.reason).collect::<Vec<_>>()
    );
    // Other seeds and noise: other metrics on every draw.
    for (i, a) in rows.iter().enumerate() {
        for b in &rows[i + 1..] {
            assert_ne!(a.values[0], b.values[0]);
            assert_ne!(a.metrics, b.metrics);
        }
    }
    // Reruns repeat bit for bit, whatever the threads.
    let again = c.run_range(0..4, 1, &|_| {}).unwrap();
    assert_eq!(rows, again);
}

#[test]
fn a_latency_off_the_grid_is_refused_at_load_naming_the_key() {
    let bad = FILE.replace("values = [0.0, 0.01, 0.02]", "values = [0.0, 0.0105]");
    match Campaign::from_text("sensing.toml", &bad) {
        Err(e) => assert!(e.to_string().contains("sensors.mocap.latency_s"), "{e}"),
        Ok(_) => panic!("accepted an off-grid latency"),
    }
}
