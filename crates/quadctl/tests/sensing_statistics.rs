//! The sensor models against (S43)–(S44) by statistics, and the Kalman filter of (S46) against
//! its own covariance (NEES), all seeded. Tolerances are stated at each test, each several
//! standard errors of the estimate it bounds.

use nalgebra::{UnitQuaternion, Vector3};
use quadctl::model::PlantState;
use quadctl::sensors::estimator::{EstimatorKind, EstimatorParams};
use quadctl::sensors::{Imu, ImuParams, Mocap, MocapImu, MocapImuParams, MocapParams, Sensors};
use quadctl::signals::{ActuatorFeedback, Measurement, TrueState};

const G: f64 = 9.81;

fn hover() -> TrueState {
    TrueState::new(
        PlantState::from_euler(
            Vector3::new(0.5, -0.2, 2.0),
            Vector3::zeros(),
            Vector3::new(0.02, -0.01, 0.3),
            Vector3::zeros(),
        ),
        None,
    )
}

fn mean_std(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, var.sqrt())
}

/// White noise: per-sample σ = N √f_s (S43). 20 000 samples per axis give a relative standard
/// error of the sample σ of 1/√(2n) = 0.5 %; the tolerance is 3 % (6 standard errors), and the
/// mean within 4 σ/√n of zero; four seeds, two rates.
#[test]
fn imu_white_noise_has_the_sigma_of_its_density() {
    let state = hover();
    let f_true = state
        .body
        .attitude
        .inverse_transform_vector(&Vector3::new(0.0, 0.0, G));
    for (seed, rate) in [(1, 1000.0), (2, 1000.0), (3, 200.0), (4, 200.0)] {
        let mut p = ImuParams::typical(rate);
        p.gyro_bias_walk = 0.0;
        p.accel_bias_walk = 0.0;
        let (sg, sa) = p.sigmas();
        assert!((sg - 1.0e-4 * f64::sqrt(rate)).abs() < 1e-18);
        let mut imu = Imu::new(&p, G, seed).unwrap();
        let n = 20_000;
        let mut gyro: Vec<Vec<f64>> = (0..3).map(|_| Vec::with_capacity(n)).collect();
        let mut acc: Vec<Vec<f64>> = (0..3).map(|_| Vec::with_capacity(n)).collect();
        for _ in 0..n {
            let s = imu.sample(0.0, &state);
            for i in 0..3 {
                gyro[i].push(s.angular_rate[i]);
                acc[i].push(s.specific_force[i] - f_true[i]);
            }
        }
        for i in 0..3 {
            for (x, sigma, what) in [(&gyro[i], sg, "gyro"), (&acc[i], sa, "accel")] {
                let (mean, std) = mean_std(x);
                assert!(
                    (std / sigma - 1.0).abs() < 0.03,
                    "{what}[{i}] seed {seed}: σ {std} vs {sigma}"
                );
                assert!(
                    mean.abs() < 4.0 * sigma / (n as f64).sqrt(),
                    "{what}[{i}] mean {mean}"
                );
            }
        }
    }
}

/// Bias random walk: Var(b(t) − b₀) = B² t, so its standard deviation grows as √t (S43). Over
/// 200 seeds × 3 axes = 600 walks per sensor the sample variance has a relative standard error
/// of √(2/600) = 5.8 %; the tolerance is 20 % (3.5 standard errors) at t = 1, 4 and 16 s.
#[test]
fn imu_bias_walk_grows_as_the_root_of_time() {
    let rate = 100.0;
    let times = [1.0, 4.0, 16.0];
    let mut g_var = [0.0; 3];
    let mut a_var = [0.0; 3];
    let seeds = 200;
    for seed in 0..seeds {
        let mut p = ImuParams::typical(rate);
        p.gyro_noise_density = 0.0;
        p.accel_noise_density = 0.0;
        p.gyro_bias_rad_s = Vector3::new(1e-3, -2e-3, 0.0);
        let mut imu = Imu::new(&p, G, 1000 + seed).unwrap();
        let mut k = 0;
        for (j, t) in times.iter().enumerate() {
            while (k as f64) < t * rate - 0.5 {
                imu.sample(0.0, &hover());
                k += 1;
            }
            let (bg, ba) = imu.bias();
            g_var[j] += (bg - p.gyro_bias_rad_s).norm_squared();
            a_var[j] += ba.norm_squared();
        }
    }
    let n = (3 * seeds) as f64;
    for (j, t) in times.iter().enumerate() {
        let (g, a) = (g_var[j] / n, a_var[j] / n);
        let (g_want, a_want) = (1e-5f64.powi(2) * t, 1e-4f64.powi(2) * t);
        assert!(
            (g / g_want - 1.0).abs() < 0.2,
            "gyro walk at {t} s: {g} vs {g_want}"
        );
        assert!(
            (a / a_want - 1.0).abs() < 0.2,
            "accel walk at {t} s: {a} vs {a_want}"
        );
    }
}

/// Motion capture (S44): per-sample σ of position, velocity and the right attitude perturbation
/// (δθ = log(q⁻¹ q_m)), 20 000 samples: 3 % on σ (6 standard errors); dropouts at p = 0.2 within
/// 4 binomial standard errors (0.011).
#[test]
fn motion_capture_noise_and_dropouts_follow_their_parameters() {
    let state = hover();
    let params = MocapParams {
        position_sigma_m: 1e-3,
        velocity_sigma_m_s: 4e-3,
        attitude_sigma_rad: 2e-3,
        dropout_prob: 0.2,
    };
    let mut m = Mocap::new(&params, 9).unwrap();
    let n = 20_000;
    let mut lost = 0;
    let mut d = vec![Vec::new(); 9];
    for k in 0..n {
        match m.capture(k, &state) {
            None => lost += 1,
            Some(s) => {
                let dtheta = (state.body.attitude.inverse() * s.attitude).scaled_axis();
                for i in 0..3 {
                    d[i].push(s.position[i] - state.body.position[i]);
                    d[3 + i].push(s.velocity[i]);
                    d[6 + i].push(dtheta[i]);
                }
            }
        }
    }
    let frac = lost as f64 / n as f64;
    assert!((frac - 0.2).abs() < 0.011, "dropout fraction {frac}");
    for (i, x) in d.iter().enumerate() {
        let sigma = [1e-3, 4e-3, 2e-3][i / 3];
        let (_, std) = mean_std(x);
        assert!(
            (std / sigma - 1.0).abs() < 0.03,
            "component {i}: σ {std} vs {sigma}"
        );
    }
}

fn stage(seed: u64, latency_s: f64, compensate: bool) -> MocapImu {
    MocapImu::new(&MocapImuParams {
        imu: ImuParams::typical(1000.0),
        mocap_rate_hz: 100.0,
        mocap: MocapParams::default(),
        mocap_latency_s: latency_s,
        estimator: EstimatorParams {
            kind: EstimatorKind::Complementary,
            delay_compensation: compensate,
            ..EstimatorParams::default()
        },
        seed,
        plant_step: 0.001,
        gravity: G,
    })
    .unwrap()
}

/// The NEES of the position–velocity filter over a 60 s hover, 20 seeds: at each whole second
/// from 5 s on, the seeds' mean NEES of the six states (three axes × p, v) must lie in the 95 %
/// interval of χ²(6·20)/20, [4.58, 7.61] (Wilson–Hilferty), at 90 % of the 56 instants at least
/// (95 % expected), and its mean over the instants within 6 ± 10 %. With and without a 20 ms
/// latency compensated by the fixed-lag buffer.
#[test]
fn kalman_filter_nees_lies_in_its_chi_square_interval_over_a_long_hover() {
    let state = hover();
    let exact = Measurement::exact(0.0, &state, ActuatorFeedback::default());
    let (seeds, seconds) = (20u64, 60usize);
    let (lo, hi) = chi_square_mean_interval(6.0 * seeds as f64, seeds as f64);
    assert!(
        (lo - 4.58).abs() < 0.01 && (hi - 7.61).abs() < 0.01,
        "{lo} {hi}"
    );
    for (latency, compensate) in [(0.0, false), (0.02, true)] {
        let mut sums = vec![0.0; seconds + 1];
        for seed in 0..seeds {
            let mut s = stage(seed, latency, compensate);
            for k in 0..=(seconds * 1000) as u64 {
                s.measure(k as f64 * 1e-3, &state, &exact);
                if k % 1000 == 0 {
                    let c = s.estimator().complementary().unwrap();
                    let nees: f64 = (0..3)
                        .map(|i| c.axis(i).nees(state.body.position[i], 0.0))
                        .sum();
                    sums[(k / 1000) as usize] += nees;
                }
            }
        }
        let means: Vec<f64> = sums[5..].iter().map(|s| s / seeds as f64).collect();
        let inside = means.iter().filter(|m| (lo..=hi).contains(*m)).count();
        let average = means.iter().sum::<f64>() / means.len() as f64;
        eprintln!(
            "latency {latency} s: ANEES mean {average:.3}, {inside}/{} instants in [{lo:.2}, {hi:.2}]",
            means.len()
        );
        assert!(inside as f64 >= 0.9 * means.len() as f64, "{means:?}");
        assert!((average / 6.0 - 1.0).abs() < 0.1, "ANEES {average}");
    }
}

/// The (lower, upper) 95 % bounds of χ²(k)/m by the Wilson–Hilferty approximation.
fn chi_square_mean_interval(k: f64, m: f64) -> (f64, f64) {
    let c = 2.0 / (9.0 * k);
    let q = |z: f64| k * (1.0 - c + z * c.sqrt()).powi(3) / m;
    (q(-1.959964), q(1.959964))
}

/// Delay compensation (S46) undoes a motion-capture latency: flying at 1 m/s, 30 ms late samples
/// corrected as they arrive leave the estimate behind; corrected at their own time they do not.
#[test]
fn delay_compensation_undoes_a_measurement_latency() {
    let rms = |compensate: bool| {
        let mut s = stage(3, 0.03, compensate);
        let mut sum = 0.0;
        let mut n = 0;
        for k in 0..5000u64 {
            let t = k as f64 * 1e-3;
            let mut st = hover();
            st.body.velocity = Vector3::new(1.0, 0.0, 0.0);
            st.body.position.x += t;
            let m = s.measure(
                t,
                &st,
                &Measurement::exact(t, &st, ActuatorFeedback::default()),
            );
            if k >= 1000 {
                sum += (m.position - st.body.position).norm_squared();
                n += 1;
            }
        }
        (sum / n as f64).sqrt()
    };
    let (late, compensated) = (rms(false), rms(true));
    eprintln!(
        "position RMS at 1 m/s with 30 ms latency: {late:.2e} m, compensated {compensated:.2e} m"
    );
    assert!(compensated < 0.3 * late, "{compensated} vs {late}");
    assert!(compensated < 1e-3);
    let _ = UnitQuaternion::<f64>::identity();
}
