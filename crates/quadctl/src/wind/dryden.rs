//! Dryden turbulence, MIL-F-8785C low-altitude form (S29), discretised exactly.
//!
//! | code | spec (S29) | meaning | unit |
//! | --- | --- | --- | --- |
//! | `altitude` | h | height above ground | m |
//! | `w20` | W20 | wind speed at 6 m (20 ft) | m/s |
//! | `sigma` | σ_u, σ_v, σ_w | turbulence intensities | m/s |
//! | `length` | L_u, L_v, L_w | scale lengths | m |
//! | `airspeed` | V = max(‖w̄‖, V_min) | frozen-turbulence advection speed | m/s |
//!
//! ```text
//! σ_w = 0.1 W20,  σ_u = σ_v = σ_w / (0.177 + 0.000823 h_ft)^0.4,  h_ft = h / 0.3048
//! L_w = h,        L_u = L_v = h / (0.177 + 0.000823 h_ft)^1.2
//! u:    σ_u √(2 L_u / (π V)) / (1 + T_u s)                       T = L / V
//! v, w: σ √(L / (π V)) (1 + √3 T s) / (1 + T s)²
//! ```
//!
//! The filters are driven here by **unit-intensity** white noise with the π dropped from their
//! gains, which is the same as the printed gains driven by noise of intensity π: the stationary
//! variance of each output is σ² exactly (S29's warning). In state space (ξ unit white noise):
//!
//! ```text
//! u:    ẋ = (−x + ξ) / T,                          y = σ √(2T) x
//! v, w: ẋ₁ = x₂,  ẋ₂ = −x₁/T² − 2x₂/T + ξ,          y = σ √T (x₁/T² + √3 x₂/T)
//! ```
//!
//! Each filter is propagated over a plant step h with its exact transition Φ = e^{A h} and a
//! Gaussian increment of covariance Q = ∫₀ʰ e^{A s} B Bᵀ e^{Aᵀ s} ds, both from one matrix
//! exponential (Van Loan 1978), computed once at construction. Then P = Φ P Φᵀ + Q holds for the
//! stationary covariance P of the continuous filter (A P + P Aᵀ + B Bᵀ = 0), so the discrete
//! sequence has variance σ² for any h. Each filter starts at a draw from N(0, P). The draws
//! come from ChaCha8 seeded with the scenario's seed, one stream per axis (u: 0, v: 1, w: 2), and
//! `rand_distr::StandardNormal`: a run is bit-for-bit repeatable on every platform.
//!
//! ## Example
//!
//! Moderate turbulence at 10 m in a 5 m/s mean wind along x, sampled every millisecond: the same
//! seed gives the same numbers, bit for bit; another seed other numbers.
//!
//! ```
//! use nalgebra::Vector3;
//! use quadctl::wind::dryden::{DrydenParams, DrydenTurbulence, W20_MODERATE};
//!
//! let params = DrydenParams::new(10.0, W20_MODERATE, 42);
//! let mean = Vector3::new(5.0, 0.0, 0.0); // w̄ [m/s]
//! let mut first = DrydenTurbulence::new(&params, &mean, 0.001)?;
//! let mut second = DrydenTurbulence::new(&params, &mean, 0.001)?;
//! let a: Vec<Vector3<f64>> = (0..100).map(|_| first.next_velocity()).collect();
//! let b: Vec<Vector3<f64>> = (0..100).map(|_| second.next_velocity()).collect();
//! assert_eq!(a, b);
//! assert!(a.iter().all(|w| w.iter().all(|v| v.is_finite())));
//! first.reset();
//! assert_eq!(first.next_velocity(), a[0]);
//!
//! let mut other = DrydenTurbulence::new(&DrydenParams { seed: 43, ..params }, &mean, 0.001)?;
//! assert_ne!(other.next_velocity(), a[0]);
//! assert!((first.scales().sigma.z - 0.1 * W20_MODERATE).abs() < 1e-12); // σ_w = 0.1 W20
//! assert_eq!(first.airspeed(), 5.0); // V = max(‖w̄‖, V_min)
//! # Ok::<(), quadctl::ConfigError>(())
//! ```

use crate::error::{check, ConfigError, Rule};
use nalgebra::{DMatrix, SMatrix, SVector, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// Metres per foot (the altitude enters the MIL-F-8785C formulas in feet).
const FOOT_M: f64 = 0.3048;

/// W20 of light turbulence (15 kt) [m/s].
pub const W20_LIGHT: f64 = 7.7;
/// W20 of moderate turbulence (30 kt) [m/s].
pub const W20_MODERATE: f64 = 15.4;
/// W20 of severe turbulence (45 kt) [m/s].
pub const W20_SEVERE: f64 = 23.1;
/// Default floor of the frozen-turbulence speed V_min [m/s] (S29).
pub const DEFAULT_MIN_AIRSPEED: f64 = 1.0;
/// Default altitude \[m\] (S29).
pub const DEFAULT_ALTITUDE: f64 = 10.0;
/// Valid altitude range of the low-altitude model \[m\] (S29: 3–300 m, inclusive).
pub const ALTITUDE_RANGE: (f64, f64) = (3.0, 300.0);

/// Inputs of the Dryden model (keys of `[wind.turbulence]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrydenParams {
    /// Altitude h \[m\], 3–300 m (`altitude_m`, default 10).
    pub altitude: f64,
    /// Wind speed at 6 m, W20 [m/s] ≥ 0 (`w20_m_s`; light 7.7, moderate 15.4, severe 23.1).
    pub w20: f64,
    /// Floor V_min of the advection speed [m/s] > 0 (`min_airspeed_m_s`, default 1).
    pub min_airspeed: f64,
    /// Seed of the random streams (`seed`).
    pub seed: u64,
}

impl DrydenParams {
    /// At `altitude` \[m\] with `w20` [m/s] and `seed`, V_min = 1 m/s.
    pub fn new(altitude: f64, w20: f64, seed: u64) -> Self {
        Self {
            altitude,
            w20,
            min_airspeed: DEFAULT_MIN_AIRSPEED,
            seed,
        }
    }

    /// Checks every field (keys of `[wind.turbulence]`).
    ///
    /// # Errors
    /// A non-finite value, an altitude outside 3–300 m, W20 < 0 or V_min ≤ 0, with its key.
    pub fn validate(&self) -> Result<(), ConfigError> {
        check::finite("wind.turbulence.altitude_m", self.altitude)?;
        let (lo, hi) = ALTITUDE_RANGE;
        if !(lo..=hi).contains(&self.altitude) {
            return Err(ConfigError::new(
                "wind.turbulence.altitude_m",
                Rule::OutOfRange {
                    value: self.altitude,
                    range: "[3, 300] m (MIL-F-8785C low altitude)".to_string(),
                },
            ));
        }
        check::non_negative("wind.turbulence.w20_m_s", self.w20)?;
        check::positive("wind.turbulence.min_airspeed_m_s", self.min_airspeed)?;
        Ok(())
    }

    /// The intensities and scale lengths of (S29) at this altitude and W20.
    pub fn scales(&self) -> DrydenScales {
        let h_ft = self.altitude / FOOT_M;
        let base = 0.177 + 0.000823 * h_ft;
        let sigma_w = 0.1 * self.w20;
        let sigma_uv = sigma_w / base.powf(0.4);
        let length_uv = self.altitude / base.powf(1.2);
        DrydenScales {
            sigma: Vector3::new(sigma_uv, sigma_uv, sigma_w),
            length: Vector3::new(length_uv, length_uv, self.altitude),
        }
    }
}

/// σ and L of the three axes (u along the mean wind, v across it, w vertical).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrydenScales {
    /// [σ_u, σ_v, σ_w] [m/s].
    pub sigma: Vector3<f64>,
    /// [L_u, L_v, L_w] \[m\].
    pub length: Vector3<f64>,
}

/// The frozen-turbulence speed V = max(‖w̄‖, V_min) [m/s] (S29).
pub fn advection_speed(mean_wind: &Vector3<f64>, min_airspeed: f64) -> f64 {
    mean_wind.norm().max(min_airspeed)
}

/// The unit vectors of the turbulence axes in the inertial frame: u along the horizontal part of
/// the mean wind (world x if it is zero), v = e3 × u horizontal across it, w = e3.
pub fn turbulence_axes(mean_wind: &Vector3<f64>) -> [Vector3<f64>; 3] {
    let horizontal = Vector3::new(mean_wind.x, mean_wind.y, 0.0);
    let n = horizontal.norm();
    let u = if n > 0.0 {
        horizontal / n
    } else {
        Vector3::x()
    };
    [u, Vector3::new(-u.y, u.x, 0.0), Vector3::z()]
}

/// The largest |entry| of the block matrix [`ContinuousFilter::discretise`] exponentiates:
/// its tenth power, which the exponential's error estimate forms, stays finite.
pub const MAX_EXPONENT_ENTRY: f64 = 1e30;

/// A shaping filter in state space, ẋ = A x + B ξ, y = C x (ξ unit white noise).
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuousFilter {
    /// A (n × n).
    pub a: DMatrix<f64>,
    /// B (n × 1).
    pub b: DMatrix<f64>,
    /// C (1 × n).
    pub c: DMatrix<f64>,
}

impl ContinuousFilter {
    /// The u filter σ √(2T) / (1 + T s), T = L/V \[s\].
    pub fn first_order(sigma: f64, time_constant: f64) -> Self {
        let t = time_constant;
        Self {
            a: DMatrix::from_element(1, 1, -1.0 / t),
            b: DMatrix::from_element(1, 1, 1.0 / t),
            c: DMatrix::from_element(1, 1, sigma * (2.0 * t).sqrt()),
        }
    }

    /// The v and w filter σ √T (1 + √3 T s) / (1 + T s)², T = L/V \[s\] (controllable form).
    pub fn second_order(sigma: f64, time_constant: f64) -> Self {
        let t = time_constant;
        let k = sigma * t.sqrt();
        Self {
            a: DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0 / (t * t), -2.0 / t]),
            b: DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
            c: DMatrix::from_row_slice(1, 2, &[k / (t * t), 3f64.sqrt() * k / t]),
        }
    }

    /// The stationary state covariance P: A P + P Aᵀ + B Bᵀ = 0 (solved as a Kronecker system),
    /// or `None` if A is not stable enough to have one.
    pub fn stationary_covariance(&self) -> Option<DMatrix<f64>> {
        let n = self.a.nrows();
        let eye = DMatrix::<f64>::identity(n, n);
        let kron = eye.kronecker(&self.a) + self.a.kronecker(&eye);
        let bbt = &self.b * self.b.transpose();
        let rhs = -DMatrix::from_column_slice(n * n, 1, bbt.as_slice());
        let vec_p = kron.lu().solve(&rhs)?;
        let p = DMatrix::from_column_slice(n, n, vec_p.as_slice());
        Some((&p + p.transpose()) * 0.5)
    }

    /// Van Loan's exact discretisation over a step `h` \[s\]: (Φ, Q) with Φ = e^{A h} and
    /// Q = ∫₀ʰ e^{A s} B Bᵀ e^{Aᵀ s} ds, from exp([[−A, B Bᵀ], [0, Aᵀ]] h) = [[·, Φ⁻¹Q], [0, Φᵀ]].
    /// NaN matrices when an entry of that block matrix is not finite or beyond
    /// [`MAX_EXPONENT_ENTRY`] (its matrix exponential would overflow, and the scaling and
    /// squaring would not end).
    pub fn discretise(&self, h: f64) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.a.nrows();
        let mut m = DMatrix::<f64>::zeros(2 * n, 2 * n);
        m.view_mut((0, 0), (n, n)).copy_from(&(-&self.a * h));
        m.view_mut((0, n), (n, n))
            .copy_from(&(&self.b * self.b.transpose() * h));
        m.view_mut((n, n), (n, n))
            .copy_from(&(self.a.transpose() * h));
        if !m.iter().all(|v| v.abs() <= MAX_EXPONENT_ENTRY) {
            let nan = DMatrix::from_element(n, n, f64::NAN);
            return (nan.clone(), nan);
        }
        let e = m.exp();
        let phi = e.view((n, n), (n, n)).transpose();
        let q = &phi * e.view((0, n), (n, n));
        let q = (&q + q.transpose()) * 0.5;
        (phi, q)
    }
}

/// One axis: the exact discrete recursion x ← Φ x + L_Q z, z ~ N(0, I), y = C x.
#[derive(Debug, Clone)]
struct AxisFilter<const N: usize> {
    phi: SMatrix<f64, N, N>,
    /// Lower Cholesky factor of Q.
    increment: SMatrix<f64, N, N>,
    /// Lower Cholesky factor of P (the stationary start).
    stationary: SMatrix<f64, N, N>,
    c: SVector<f64, N>,
    x: SVector<f64, N>,
    rng: ChaCha8Rng,
    seed: u64,
    stream: u64,
}

/// The lower Cholesky factor of a symmetric positive-definite N × N matrix.
fn cholesky_lower<const N: usize>(m: &DMatrix<f64>) -> Option<SMatrix<f64, N, N>> {
    let l = m.clone().cholesky()?.l();
    Some(SMatrix::from_fn(|i, j| l[(i, j)]))
}

impl<const N: usize> AxisFilter<N> {
    fn new(filter: &ContinuousFilter, h: f64, seed: u64, stream: u64) -> Option<Self> {
        let (phi, q) = filter.discretise(h);
        let p = filter.stationary_covariance()?;
        let finite = |m: &DMatrix<f64>| m.iter().all(|v| v.is_finite());
        if !(finite(&phi) && finite(&q) && finite(&p) && finite(&filter.c)) {
            return None;
        }
        let mut axis = Self {
            phi: SMatrix::from_fn(|i, j| phi[(i, j)]),
            increment: cholesky_lower(&q)?,
            stationary: cholesky_lower(&p)?,
            c: SVector::from_fn(|i, _| filter.c[(0, i)]),
            x: SVector::zeros(),
            rng: ChaCha8Rng::seed_from_u64(seed),
            seed,
            stream,
        };
        axis.reset();
        Some(axis)
    }

    fn normal(rng: &mut ChaCha8Rng) -> SVector<f64, N> {
        SVector::from_fn(|_, _| rng.sample(StandardNormal))
    }

    /// Back to the stream's start and a fresh stationary draw (the same one every time).
    fn reset(&mut self) {
        self.rng = ChaCha8Rng::seed_from_u64(self.seed);
        self.rng.set_stream(self.stream);
        let z = Self::normal(&mut self.rng);
        self.x = self.stationary * z;
    }

    /// The output now, then one step on.
    #[inline]
    fn next(&mut self) -> f64 {
        let y = self.c.dot(&self.x);
        let z = Self::normal(&mut self.rng);
        self.x = self.phi * self.x + self.increment * z;
        y
    }
}

/// The Dryden turbulence generator: three shaping filters sampled once per plant step.
#[derive(Debug, Clone)]
pub struct DrydenTurbulence {
    u: AxisFilter<1>,
    v: AxisFilter<2>,
    w: AxisFilter<2>,
    axes: [Vector3<f64>; 3],
    scales: DrydenScales,
    airspeed: f64,
}

impl DrydenTurbulence {
    /// The generator for `params`, advected by `mean_wind` [m/s, inertial], sampled every `h` \[s\].
    ///
    /// # Errors
    /// Invalid `params` (see [`DrydenParams::validate`]), a non-finite mean wind
    /// (`wind.mean_m_s`), or `h` not finite and > 0 (`timing.plant_step_s`).
    pub fn new(
        params: &DrydenParams,
        mean_wind: &Vector3<f64>,
        h: f64,
    ) -> Result<Self, ConfigError> {
        params.validate()?;
        check::finite_all("wind.mean_m_s", mean_wind.as_slice())?;
        check::positive("timing.plant_step_s", h)?;
        let scales = params.scales();
        let airspeed = advection_speed(mean_wind, params.min_airspeed);
        let t = scales.length / airspeed;
        let fail = || {
            ConfigError::new(
                "wind.turbulence",
                Rule::Other(format!(
                    "the Dryden filters cannot be discretised at h = {h} s \
                     (time constants {:?} s)",
                    t.as_slice()
                )),
            )
        };
        // W20 = 0 gives σ = 0: the filters still run (their gain C is 0), so the random streams
        // stay aligned with those of any other W20.
        let u = ContinuousFilter::first_order(scales.sigma.x, t.x);
        let v = ContinuousFilter::second_order(scales.sigma.y, t.y);
        let w = ContinuousFilter::second_order(scales.sigma.z, t.z);
        Ok(Self {
            u: AxisFilter::new(&u, h, params.seed, 0).ok_or_else(fail)?,
            v: AxisFilter::new(&v, h, params.seed, 1).ok_or_else(fail)?,
            w: AxisFilter::new(&w, h, params.seed, 2).ok_or_else(fail)?,
            axes: turbulence_axes(mean_wind),
            scales,
            airspeed,
        })
    }

    /// σ and L in use.
    pub fn scales(&self) -> &DrydenScales {
        &self.scales
    }

    /// The advection speed V [m/s].
    pub fn airspeed(&self) -> f64 {
        self.airspeed
    }

    /// The inertial unit vectors of the u, v, w axes.
    pub fn axes(&self) -> &[Vector3<f64>; 3] {
        &self.axes
    }

    /// Restarts the sequence: the next [`DrydenTurbulence::next_components`] gives the first
    /// sample again.
    pub fn reset(&mut self) {
        self.u.reset();
        self.v.reset();
        self.w.reset();
    }

    /// The turbulence components [u, v, w] [m/s] at this step, then one step on. Call once per
    /// plant step, in order.
    #[inline]
    pub fn next_components(&mut self) -> Vector3<f64> {
        Vector3::new(self.u.next(), self.v.next(), self.w.next())
    }

    /// The turbulence velocity in the inertial frame [m/s] at this step, then one step on.
    #[inline]
    pub fn next_velocity(&mut self) -> Vector3<f64> {
        let c = self.next_components();
        self.axes[0] * c.x + self.axes[1] * c.y + self.axes[2] * c.z
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scales_match_hand_values_at_10_m() {
        // h = 10 m: h_ft = 32.8084; base = 0.177 + 0.000823 · 32.8084 = 0.2040013,
        // base^0.4 = 0.5294844, base^1.2 = 0.1484429 (evaluated outside quadctl, Python).
        let s = DrydenParams::new(10.0, 15.4, 0).scales();
        assert!((s.sigma.z - 1.54).abs() < 1e-12);
        assert!((s.sigma.x - 2.9084897).abs() < 1e-6, "{}", s.sigma.x);
        assert!((s.length.x - 67.365951).abs() < 1e-5, "{}", s.length.x);
        assert_eq!(s.length.z, 10.0);
        assert_eq!(s.sigma.x, s.sigma.y);
    }

    #[test]
    fn van_loan_matches_closed_form_of_first_order() {
        // u: Φ = e^{−h/T}, Q = (1/(2T)) (1 − Φ²) for ẋ = (−x + ξ)/T.
        let t = 2.3;
        let f = ContinuousFilter::first_order(1.0, t);
        for h in [1e-4, 1e-3, 1e-2, 0.5, 5.0] {
            let (phi, q) = f.discretise(h);
            let phi_exact = (-h / t).exp();
            let q_exact = (1.0 - phi_exact * phi_exact) / (2.0 * t);
            assert!((phi[(0, 0)] - phi_exact).abs() < 1e-14);
            assert!(((q[(0, 0)] - q_exact) / q_exact).abs() < 1e-10, "h = {h}");
        }
    }

    #[test]
    fn discrete_second_order_keeps_stationary_covariance_for_any_step() {
        let f = ContinuousFilter::second_order(1.3, 0.3);
        let p = f.stationary_covariance().unwrap();
        // Output variance C P Cᵀ = σ² (S29).
        let var = (&f.c * &p * f.c.transpose())[(0, 0)];
        assert!((var - 1.69).abs() < 1e-12, "{var}");
        for h in [1e-4, 1e-3, 1e-2, 0.1, 1.0] {
            let (phi, q) = f.discretise(h);
            let residual = &phi * &p * phi.transpose() + &q - &p;
            assert!(residual.amax() < 1e-12 * p.amax(), "h = {h}: {residual}");
        }
    }

    #[test]
    fn validation_names_the_keys() {
        let bad = |p: DrydenParams| p.validate().unwrap_err().key;
        assert_eq!(
            bad(DrydenParams::new(2.9, 7.7, 0)),
            "wind.turbulence.altitude_m"
        );
        assert_eq!(
            bad(DrydenParams::new(300.5, 7.7, 0)),
            "wind.turbulence.altitude_m"
        );
        assert_eq!(
            bad(DrydenParams::new(f64::NAN, 7.7, 0)),
            "wind.turbulence.altitude_m"
        );
        assert_eq!(
            bad(DrydenParams::new(10.0, -0.1, 0)),
            "wind.turbulence.w20_m_s"
        );
        assert_eq!(
            bad(DrydenParams::new(10.0, f64::INFINITY, 0)),
            "wind.turbulence.w20_m_s"
        );
        let mut p = DrydenParams::new(10.0, 7.7, 0);
        p.min_airspeed = 0.0;
        assert_eq!(bad(p), "wind.turbulence.min_airspeed_m_s");
        assert!(DrydenParams::new(3.0, 0.0, 0).validate().is_ok());
        assert!(DrydenParams::new(300.0, 23.1, 0).validate().is_ok());
    }

    #[test]
    fn calm_air_gives_zero_turbulence_and_the_same_streams() {
        let mut calm =
            DrydenTurbulence::new(&DrydenParams::new(10.0, 0.0, 5), &Vector3::zeros(), 1e-3)
                .unwrap();
        for _ in 0..100 {
            assert_eq!(calm.next_velocity(), Vector3::zeros());
        }
        // Turbulence scales linearly with W20 for one seed (σ ∝ W20, the same draws).
        let mut a =
            DrydenTurbulence::new(&DrydenParams::new(10.0, 7.7, 5), &Vector3::zeros(), 1e-3)
                .unwrap();
        let mut b =
            DrydenTurbulence::new(&DrydenParams::new(10.0, 15.4, 5), &Vector3::zeros(), 1e-3)
                .unwrap();
        for _ in 0..100 {
            let (x, y) = (a.next_components(), b.next_components());
            assert!((y - 2.0 * x).amax() < 1e-12 * y.amax().max(1.0));
        }
    }

    #[test]
    fn axes_follow_the_mean_wind() {
        let [u, v, w] = turbulence_axes(&Vector3::new(0.0, 3.0, 1.0));
        assert_eq!(u, Vector3::y());
        assert_eq!(v, -Vector3::x());
        assert_eq!(w, Vector3::z());
        assert_eq!(
            turbulence_axes(&Vector3::new(0.0, 0.0, 2.0))[0],
            Vector3::x()
        );
        assert_eq!(advection_speed(&Vector3::new(0.0, 0.3, 0.4), 1.0), 1.0);
        assert_eq!(advection_speed(&Vector3::new(0.0, 3.0, 4.0), 1.0), 5.0);
    }
}
