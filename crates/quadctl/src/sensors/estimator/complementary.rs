//! `estimator.kind = "complementary"` (S46): the attitude by a complementary (Mahony) filter
//! with gyro-bias estimation, position and velocity by a per-axis Kalman filter
//! ([`super::kalman`]) driven by the IMU and corrected by the motion capture.
//!
//! At each IMU sample (interval Δt): q̂ ← q̂ ⊗ exp((ω_gyro − b̂_g) Δt), then each axis predicts
//! with a = R(q̂) f − g e₃ (f the specific force). At each motion-capture sample that arrives
//! (taken Δt_m after the previous one): with δq = q̂⁻¹ ⊗ q_mocap and e = 2 sgn(δq_w) δq_xyz (from
//! the estimate towards the measurement), q̂ ← q̂ ⊗ exp(k_P e Δt_m), b̂_g ← b̂_g − k_I e Δt_m,
//! and each axis corrects with the sample's position: the discrete form of
//! q̂̇ = ½ q̂ ⊗ (ω_gyro − b̂_g + k_P e), b̂̇_g = −k_I e.
//!
//! With `delay_compensation` a sample taken at step s that arrives later corrects the filter as
//! it was at s (the newest IMU sample at or before s) and the filter predicts again to now
//! through the IMU samples stored since: a fixed-lag buffer of (IMU sample, filter state) pairs,
//! allocated once. Without it a late sample corrects the filter as it is now.

use super::kalman::AxisKalman;
use super::Estimate;
use crate::error::ParamError;
use crate::sensors::mocap::MocapSample;
use crate::sensors::noise::rotation_exp;
use crate::sensors::ring::Ring;
use crate::signals::ImuSample;
use nalgebra::{UnitQuaternion, Vector3};

/// The filter's settings, with the sensors' noise it weighs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComplementaryParams {
    /// k_P \[rad/s\] ≥ 0.
    pub k_p: f64,
    /// k_I \[1/s²\] ≥ 0 (0: no bias estimation).
    pub k_i: f64,
    /// Correct a late motion-capture sample at its own time.
    pub delay_compensation: bool,
    /// The IMU interval Δt \[s\].
    pub imu_dt: f64,
    /// The motion capture's interval \[s\] (the first sample's Δt_m).
    pub mocap_dt: f64,
    /// The plant step h \[s\] (the sample's step counts are in it).
    pub plant_step: f64,
    /// The accelerometer's per-sample standard deviation σ_a \[m/s²\].
    pub accel_sigma: f64,
    /// The motion capture's position standard deviation σ_p \[m\].
    pub position_sigma: f64,
    /// Its velocity standard deviation \[m/s\] (the initial velocity variance).
    pub velocity_sigma: f64,
    /// g \[m/s²\].
    pub gravity: f64,
    /// The IMU samples the fixed-lag buffer must hold (the latency over the IMU interval, + 2).
    pub lag_samples: usize,
}

/// Everything the filter holds at one IMU sample.
#[derive(Debug, Clone, Copy, PartialEq)]
struct FilterState {
    q: UnitQuaternion<f64>,
    bias: Vector3<f64>,
    axes: [AxisKalman; 3],
}

/// An IMU sample and the filter state after it (the fixed-lag buffer's entry).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Lagged {
    step: u64,
    gyro: Vector3<f64>,
    force: Vector3<f64>,
    state: FilterState,
}

/// The complementary filter and the Kalman filters of (S46).
#[derive(Debug, Clone)]
pub struct Complementary {
    params: ComplementaryParams,
    state: FilterState,
    gyro: Vector3<f64>,
    last_capture: Option<u64>,
    lag: Ring<Lagged>,
}

impl Complementary {
    /// The filter at `start` with the variances of the motion capture, fixed-lag buffer
    /// allocated.
    ///
    /// # Errors
    /// A [`ParamError`] at `latency_s` when the buffer would be too long.
    pub fn new(params: &ComplementaryParams, start: Estimate) -> Result<Self, ParamError> {
        let lag = Ring::new(
            "latency_s",
            if params.delay_compensation {
                params.lag_samples
            } else {
                1
            },
        )?;
        let mut f = Self {
            params: *params,
            state: Self::start_state(params, &start),
            gyro: start.body_rate,
            last_capture: None,
            lag,
        };
        f.reset(start);
        Ok(f)
    }

    fn start_state(params: &ComplementaryParams, start: &Estimate) -> FilterState {
        let (var_p, var_v) = (params.position_sigma.powi(2), params.velocity_sigma.powi(2));
        let axis = |i: usize| AxisKalman::new(start.position[i], start.velocity[i], var_p, var_v);
        FilterState {
            q: start.attitude,
            bias: Vector3::zeros(),
            axes: [axis(0), axis(1), axis(2)],
        }
    }

    /// Back to `start`, the bias estimate zero, the buffer empty.
    pub fn reset(&mut self, start: Estimate) {
        self.state = Self::start_state(&self.params, &start);
        self.gyro = start.body_rate;
        self.last_capture = None;
        self.lag.clear();
    }

    /// The IMU sample of plant step `step`: attitude and position/velocity predicted over
    /// the IMU interval (the sample of step 0 only starts the buffer).
    #[inline]
    pub fn imu(&mut self, step: u64, sample: &ImuSample) {
        self.gyro = sample.angular_rate;
        if step > 0 {
            self.state = self.predict(&self.state, &sample.angular_rate, &sample.specific_force);
        }
        if self.params.delay_compensation {
            self.lag.push(Lagged {
                step,
                gyro: sample.angular_rate,
                force: sample.specific_force,
                state: self.state,
            });
        }
    }

    #[inline]
    fn predict(&self, s: &FilterState, gyro: &Vector3<f64>, force: &Vector3<f64>) -> FilterState {
        let p = &self.params;
        let dt = p.imu_dt;
        let mut q = s.q * rotation_exp(&((gyro - s.bias) * dt));
        q.renormalize_fast();
        let mut a = q.transform_vector(force);
        a.z -= p.gravity;
        let var_a = p.accel_sigma * p.accel_sigma;
        let mut axes = s.axes;
        for (i, axis) in axes.iter_mut().enumerate() {
            axis.predict(a[i], dt, var_a);
        }
        FilterState {
            q,
            bias: s.bias,
            axes,
        }
    }

    #[inline]
    fn correct(&self, s: &FilterState, sample: &MocapSample, dt_m: f64) -> FilterState {
        let p = &self.params;
        let dq = s.q.inverse() * sample.attitude;
        let sign = if dq.w < 0.0 { -1.0 } else { 1.0 };
        let e = Vector3::new(dq.i, dq.j, dq.k) * (2.0 * sign);
        let mut q = s.q * rotation_exp(&(e * (p.k_p * dt_m)));
        q.renormalize_fast();
        let bias = s.bias - e * (p.k_i * dt_m);
        let var_z = p.position_sigma * p.position_sigma;
        let mut axes = s.axes;
        for (i, axis) in axes.iter_mut().enumerate() {
            axis.correct(sample.position[i], var_z);
        }
        FilterState { q, bias, axes }
    }

    /// A motion-capture sample arriving now.
    #[inline]
    pub fn mocap(&mut self, sample: &MocapSample) {
        let dt_m = match self.last_capture {
            Some(prev) => (sample.step - prev) as f64 * self.params.plant_step,
            None => self.params.mocap_dt,
        };
        self.last_capture = Some(sample.step);
        if !self.params.delay_compensation {
            self.state = self.correct(&self.state, sample, dt_m);
            return;
        }
        // The newest stored IMU sample at or before the sample's step (the oldest if none).
        let n = self.lag.len();
        let mut at = 0;
        for i in (0..n).rev() {
            if self.lag.get(i).is_some_and(|l| l.step <= sample.step) {
                at = i;
                break;
            }
        }
        let Some(entry) = self.lag.get(at).copied() else {
            self.state = self.correct(&self.state, sample, dt_m);
            return;
        };
        let mut state = self.correct(&entry.state, sample, dt_m);
        if let Some(e) = self.lag.get_mut(at) {
            e.state = state;
        }
        for i in at + 1..n {
            let Some(e) = self.lag.get(i).copied() else {
                break;
            };
            state = self.predict(&state, &e.gyro, &e.force);
            if let Some(slot) = self.lag.get_mut(i) {
                slot.state = state;
            }
        }
        self.state = state;
    }

    /// The estimate now: q̂, the Kalman filters' p and v, the gyro less its bias estimate.
    #[inline]
    pub fn estimate(&self) -> Estimate {
        let a = &self.state.axes;
        Estimate {
            position: Vector3::new(a[0].p, a[1].p, a[2].p),
            velocity: Vector3::new(a[0].v, a[1].v, a[2].v),
            attitude: self.state.q,
            body_rate: self.gyro - self.state.bias,
        }
    }

    /// The Kalman filter of inertial axis `i` (0, 1, 2).
    pub fn axis(&self, i: usize) -> &AxisKalman {
        &self.state.axes[i.min(2)]
    }

    /// The gyro-bias estimate b̂_g \[rad/s\].
    pub fn gyro_bias(&self) -> Vector3<f64> {
        self.state.bias
    }
}
