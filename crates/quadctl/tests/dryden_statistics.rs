//! Statistical tests of the Dryden generator (S29), on the generator alone. Conditions as the
//! spec advises: altitude 3 m and mean wind 10 m/s, so L_u/V ≈ 2.27 s, L_w/V = 0.3 s, and
//! 8 seeds × 3000 s = 24 000 s ≈ 10 600 correlation times of u. With ~2000 or more a correct
//! generator meets ±5 % in σ with a margin of about 3 standard errors (the sample variance of a
//! first-order process over a record of length T_rec has a relative standard error
//! √(2 T / T_rec)). The statistical tests run in release mode only (`cargo test --release --test
//! dryden_statistics`); a debug build ignores them (they draw ~10⁸ numbers).

use nalgebra::Vector3;
use quadctl::wind::{DrydenParams, DrydenTurbulence};
use std::f64::consts::PI;

const ALTITUDE: f64 = 3.0;
const W20: f64 = 15.4;
const SEEDS: [u64; 8] = [1, 2, 3, 4, 5, 6, 7, 8];
const RECORD_S: f64 = 3000.0;

fn mean_wind() -> Vector3<f64> {
    Vector3::new(10.0, 0.0, 0.0)
}

fn generator(seed: u64, h: f64) -> DrydenTurbulence {
    DrydenTurbulence::new(&DrydenParams::new(ALTITUDE, W20, seed), &mean_wind(), h).unwrap()
}

/// One record per seed of the [u, v, w] components.
fn records(h: f64) -> Vec<Vec<Vector3<f64>>> {
    let n = (RECORD_S / h).round() as usize;
    SEEDS
        .iter()
        .map(|&seed| {
            let mut g = generator(seed, h);
            (0..n).map(|_| g.next_components()).collect()
        })
        .collect()
}

fn check_sigma(h: f64) {
    let recs = records(h);
    let sigma = generator(0, h).scales().sigma;
    for axis in 0..3 {
        let (sum2, count) = recs
            .iter()
            .flatten()
            .fold((0.0, 0usize), |(s, c), x| (s + x[axis] * x[axis], c + 1));
        let measured = (sum2 / count as f64).sqrt();
        let ratio = measured / sigma[axis];
        println!(
            "h = {h} s, axis {axis}: sample σ = {measured:.5} m/s, σ = {:.5} m/s, ratio {ratio:.4}",
            sigma[axis]
        );
        assert!((ratio - 1.0).abs() < 0.05, "axis {axis}: ratio {ratio}");
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "statistical: ~10^8 normal draws, run with --release"
)]
fn dryden_sample_sigma_within_5_percent_at_1_ms() {
    check_sigma(1e-3);
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "statistical: ~10^8 normal draws, run with --release"
)]
fn dryden_sample_sigma_within_5_percent_at_10_ms() {
    check_sigma(1e-2);
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "statistical: ~10^8 normal draws, run with --release"
)]
fn dryden_autocorrelation_of_u_at_its_time_constant_is_inverse_e() {
    let h = 1e-2;
    let g = generator(0, h);
    let t_u = g.scales().length.x / g.airspeed();
    let lag = (t_u / h).round() as usize;
    let (mut num, mut den) = (0.0, 0.0);
    for rec in records(h) {
        let u: Vec<f64> = rec.iter().map(|x| x.x).collect();
        let n = u.len() - lag;
        num += (0..n).map(|k| u[k] * u[k + lag]).sum::<f64>();
        den += (0..n).map(|k| u[k] * u[k]).sum::<f64>();
    }
    let rho = num / den;
    println!(
        "lag {lag} steps ({:.3} s, L_u/V = {t_u:.4} s): ρ = {rho:.4}, e⁻¹ = {:.4}",
        lag as f64 * h,
        (-1f64).exp()
    );
    assert!((rho - (-1f64).exp()).abs() < 0.05, "ρ = {rho}");
}

/// In-place iterative radix-2 FFT of (re, im); the length must be a power of two.
fn fft(re: &mut [f64], im: &mut [f64]) {
    let n = re.len();
    let mut j = 0;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            re.swap(i, j);
            im.swap(i, j);
        }
    }
    let mut len = 2;
    while len <= n {
        let ang = -2.0 * PI / len as f64;
        for start in (0..n).step_by(len) {
            for k in 0..len / 2 {
                let (s, c) = (ang * k as f64).sin_cos();
                let (a, b) = (start + k, start + k + len / 2);
                let tr = re[b] * c - im[b] * s;
                let ti = re[b] * s + im[b] * c;
                re[b] = re[a] - tr;
                im[b] = im[a] - ti;
                re[a] += tr;
                im[a] += ti;
            }
        }
        len <<= 1;
    }
}

#[test]
fn fft_matches_a_direct_dft() {
    let x: Vec<f64> = (0..16).map(|k| ((k * k) % 7) as f64 - 3.0).collect();
    let (mut re, mut im) = (x.clone(), vec![0.0; 16]);
    fft(&mut re, &mut im);
    for f in 0..16 {
        let (mut dr, mut di) = (0.0, 0.0);
        for (k, v) in x.iter().enumerate() {
            let a = -2.0 * PI * (f * k) as f64 / 16.0;
            dr += v * a.cos();
            di += v * a.sin();
        }
        assert!((re[f] - dr).abs() < 1e-12 && (im[f] - di).abs() < 1e-12);
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "statistical: ~10^8 normal draws, run with --release"
)]
fn dryden_welch_spectrum_of_u_within_25_percent_over_0_05_to_2_hz() {
    // Welch: Hann-windowed segments of 8192 samples (81.92 s at 10 ms, bins of 0.0122 Hz),
    // 50 % overlap, one-sided density in (m/s)²/Hz. Φ_u(ω) is one-sided per rad/s, so the
    // density per Hz is 2π Φ_u(2π f).
    let h = 1e-2;
    let seg = 8192;
    let g = generator(0, h);
    let (sigma_u, t_u) = (g.scales().sigma.x, g.scales().length.x / g.airspeed());
    let window: Vec<f64> = (0..seg)
        .map(|k| 0.5 - 0.5 * (2.0 * PI * k as f64 / seg as f64).cos())
        .collect();
    let w2: f64 = window.iter().map(|w| w * w).sum();
    let mut psd = vec![0.0; seg / 2 + 1];
    let mut segments = 0usize;
    for rec in records(h) {
        let u: Vec<f64> = rec.iter().map(|x| x.x).collect();
        let mut start = 0;
        while start + seg <= u.len() {
            let mut re: Vec<f64> = (0..seg).map(|k| u[start + k] * window[k]).collect();
            let mut im = vec![0.0; seg];
            fft(&mut re, &mut im);
            for (f, p) in psd.iter_mut().enumerate() {
                let one_sided = if f == 0 || f == seg / 2 { 1.0 } else { 2.0 };
                *p += one_sided * (re[f] * re[f] + im[f] * im[f]) * h / w2;
            }
            segments += 1;
            start += seg / 2;
        }
    }
    let df = 1.0 / (seg as f64 * h);
    let (mut worst, mut bins) = (0.0f64, 0);
    for (f, p) in psd.iter().enumerate() {
        let freq = f as f64 * df;
        if !(0.05..=2.0).contains(&freq) {
            continue;
        }
        let measured = p / segments as f64;
        let omega = 2.0 * PI * freq;
        let phi_u = sigma_u * sigma_u * 2.0 * t_u / PI / (1.0 + (t_u * omega).powi(2));
        let ratio = measured / (2.0 * PI * phi_u);
        worst = worst.max((ratio - 1.0).abs());
        bins += 1;
        assert!(
            (ratio - 1.0).abs() < 0.25,
            "f = {freq:.4} Hz: Welch / Φ_u = {ratio:.3}"
        );
    }
    println!("{segments} segments, {bins} bins in 0.05–2 Hz, worst |Welch/Φ_u − 1| = {worst:.3}");
}

#[test]
fn dryden_same_seed_same_wind_bit_for_bit_different_seed_different() {
    let run = |seed: u64| {
        let mut g = generator(seed, 1e-3);
        (0..5000).map(|_| g.next_velocity()).collect::<Vec<_>>()
    };
    let a = run(42);
    assert_eq!(a, run(42));
    let b = run(43);
    assert!(a.iter().zip(&b).all(|(x, y)| x != y));
    // reset() replays the sequence exactly.
    let mut g = generator(42, 1e-3);
    let first: Vec<_> = (0..100).map(|_| g.next_velocity()).collect();
    g.reset();
    let again: Vec<_> = (0..100).map(|_| g.next_velocity()).collect();
    assert_eq!(first, again);
    assert_eq!(first[..], a[..100]);
}
