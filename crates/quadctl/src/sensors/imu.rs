//! The inertial measurement unit of (S43): a gyroscope and an accelerometer sampled at their own
//! rate f_s, with white noise of density N and a bias random walk of density B, per axis:
//!
//! ```text
//! gyro  = ω + b_g + n_g                   accel = Rᵀ(v̇ + g e₃) + b_a + n_a   (specific force)
//! n ~ N(0, σ²), σ = N √f_s                 b_{k+1} = b_k + B √(1/f_s) w_k,  w_k ~ N(0, 1)
//! ```
//!
//! v̇ is the plant's mean acceleration over its last step ([`TrueState::acceleration`]), so at
//! hover the accelerometer reads +g on its z axis. Sample k uses the bias b_k, then the walk
//! advances once. Each axis draws from its own stream ([`super::noise`]): its white noise, then
//! its walk.

use super::noise::{self, ACCEL, GYRO};
use crate::error::{check, ParamError};
use crate::signals::{ImuSample, TrueState};
use nalgebra::Vector3;
use rand_chacha::ChaCha8Rng;

/// Gyroscope noise density N_g by default \[rad/s/√Hz\] (a typical MEMS IMU).
pub const GYRO_NOISE_DENSITY: f64 = 1.0e-4;
/// Accelerometer noise density N_a by default \[m/s²/√Hz\].
pub const ACCEL_NOISE_DENSITY: f64 = 1.5e-3;
/// Gyroscope bias walk B_g by default \[rad/s²/√Hz\].
pub const GYRO_BIAS_WALK: f64 = 1.0e-5;
/// Accelerometer bias walk B_a by default \[m/s³/√Hz\].
pub const ACCEL_BIAS_WALK: f64 = 1.0e-4;

/// The IMU's parameters (S43), named as the keys of `[sensors.imu]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuParams {
    /// Sampling rate f_s \[Hz\].
    pub rate_hz: f64,
    /// N_g \[rad/s/√Hz\].
    pub gyro_noise_density: f64,
    /// N_a \[m/s²/√Hz\].
    pub accel_noise_density: f64,
    /// B_g \[rad/s²/√Hz\].
    pub gyro_bias_walk: f64,
    /// B_a \[m/s³/√Hz\].
    pub accel_bias_walk: f64,
    /// Initial gyro bias b_g,0 \[rad/s\].
    pub gyro_bias_rad_s: Vector3<f64>,
    /// Initial accelerometer bias b_a,0 \[m/s²\].
    pub accel_bias_m_s2: Vector3<f64>,
}

impl ImuParams {
    /// The defaults of (S43) at `rate_hz`.
    pub fn typical(rate_hz: f64) -> Self {
        Self {
            rate_hz,
            gyro_noise_density: GYRO_NOISE_DENSITY,
            accel_noise_density: ACCEL_NOISE_DENSITY,
            gyro_bias_walk: GYRO_BIAS_WALK,
            accel_bias_walk: ACCEL_BIAS_WALK,
            gyro_bias_rad_s: Vector3::zeros(),
            accel_bias_m_s2: Vector3::zeros(),
        }
    }

    /// No noise, no walk, no bias: the IMU reads ω and the specific force exactly.
    pub fn exact(rate_hz: f64) -> Self {
        Self {
            gyro_noise_density: 0.0,
            accel_noise_density: 0.0,
            gyro_bias_walk: 0.0,
            accel_bias_walk: 0.0,
            ..Self::typical(rate_hz)
        }
    }

    /// Every value finite, the rate > 0, the densities ≥ 0.
    ///
    /// # Errors
    /// A [`ParamError`] naming the parameter.
    pub fn validate(&self) -> Result<(), ParamError> {
        check::positive("rate_hz", self.rate_hz)?;
        check::non_negative("gyro_noise_density", self.gyro_noise_density)?;
        check::non_negative("accel_noise_density", self.accel_noise_density)?;
        check::non_negative("gyro_bias_walk", self.gyro_bias_walk)?;
        check::non_negative("accel_bias_walk", self.accel_bias_walk)?;
        check::finite_all("gyro_bias_rad_s", self.gyro_bias_rad_s.as_slice())?;
        check::finite_all("accel_bias_m_s2", self.accel_bias_m_s2.as_slice())?;
        Ok(())
    }

    /// Per-sample white-noise standard deviations (σ_g \[rad/s\], σ_a \[m/s²\]) = N √f_s.
    pub fn sigmas(&self) -> (f64, f64) {
        let root = self.rate_hz.sqrt();
        (
            self.gyro_noise_density * root,
            self.accel_noise_density * root,
        )
    }
}

/// The IMU of (S43) with its biases and streams.
#[derive(Debug, Clone)]
pub struct Imu {
    params: ImuParams,
    gravity: f64,
    seed: u64,
    sigma_g: f64,
    sigma_a: f64,
    /// B √(1/f_s) for the gyro and the accelerometer.
    walk_g: f64,
    walk_a: f64,
    bias_g: Vector3<f64>,
    bias_a: Vector3<f64>,
    gyro_rng: [ChaCha8Rng; 3],
    accel_rng: [ChaCha8Rng; 3],
}

impl Imu {
    /// An IMU of `params` under gravity `gravity` \[m/s²\], drawing from `seed`'s streams.
    ///
    /// # Errors
    /// A [`ParamError`] naming the parameter ([`ImuParams::validate`]; `gravity` > 0).
    pub fn new(params: &ImuParams, gravity: f64, seed: u64) -> Result<Self, ParamError> {
        params.validate()?;
        check::positive("gravity", gravity)?;
        let (sigma_g, sigma_a) = params.sigmas();
        let root_dt = (1.0 / params.rate_hz).sqrt();
        Ok(Self {
            params: *params,
            gravity,
            seed,
            sigma_g,
            sigma_a,
            walk_g: params.gyro_bias_walk * root_dt,
            walk_a: params.accel_bias_walk * root_dt,
            bias_g: params.gyro_bias_rad_s,
            bias_a: params.accel_bias_m_s2,
            gyro_rng: noise::axes(seed, GYRO),
            accel_rng: noise::axes(seed, ACCEL),
        })
    }

    /// Its parameters.
    pub fn params(&self) -> &ImuParams {
        &self.params
    }

    /// Back to the initial biases and the streams' starts.
    pub fn reset(&mut self) {
        *self = Self {
            params: self.params,
            bias_g: self.params.gyro_bias_rad_s,
            bias_a: self.params.accel_bias_m_s2,
            gyro_rng: noise::axes(self.seed, GYRO),
            accel_rng: noise::axes(self.seed, ACCEL),
            ..self.clone()
        };
    }

    /// The biases the next sample will carry (b_g \[rad/s\], b_a \[m/s²\]).
    pub fn bias(&self) -> (Vector3<f64>, Vector3<f64>) {
        (self.bias_g, self.bias_a)
    }

    /// The sample at `t` \[s\] of `state` (S43), then one step of the bias walks.
    #[inline]
    pub fn sample(&mut self, t: f64, state: &TrueState) -> ImuSample {
        let body = &state.body;
        let mut force = state.acceleration;
        force.z += self.gravity;
        let force = body.attitude.inverse_transform_vector(&force);
        let mut gyro = Vector3::zeros();
        let mut accel = Vector3::zeros();
        for i in 0..3 {
            let g = &mut self.gyro_rng[i];
            gyro[i] = body.body_rate[i] + self.bias_g[i] + self.sigma_g * noise::normal(g);
            self.bias_g[i] += self.walk_g * noise::normal(g);
            let a = &mut self.accel_rng[i];
            accel[i] = force[i] + self.bias_a[i] + self.sigma_a * noise::normal(a);
            self.bias_a[i] += self.walk_a * noise::normal(a);
        }
        ImuSample {
            t,
            specific_force: accel,
            angular_rate: gyro,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::PlantState;

    fn hover(yaw: f64) -> TrueState {
        let z = Vector3::zeros();
        TrueState::new(
            PlantState::from_euler(
                z,
                z,
                Vector3::new(0.0, 0.0, yaw),
                Vector3::new(0.1, -0.2, 0.3),
            ),
            None,
        )
    }

    #[test]
    fn an_exact_imu_reads_the_rate_and_plus_g_at_hover() {
        let mut imu = Imu::new(&ImuParams::exact(500.0), 9.81, 1).unwrap();
        let s = imu.sample(0.25, &hover(0.7));
        assert_eq!(s.angular_rate, Vector3::new(0.1, -0.2, 0.3));
        assert!((s.specific_force - Vector3::new(0.0, 0.0, 9.81)).amax() < 1e-12);
        assert_eq!(s.t, 0.25);
        // Rolled by 0.3 rad, accelerating along x: the specific force is Rᵀ(v̇ + g e₃).
        let mut st = hover(0.0);
        st.body.attitude = nalgebra::UnitQuaternion::from_euler_angles(0.3, 0.0, 0.0);
        st.acceleration = Vector3::new(1.0, 0.0, 0.0);
        let f = imu.sample(0.0, &st).specific_force;
        let expected = st.body.attitude.inverse() * Vector3::new(1.0, 0.0, 9.81);
        assert!((f - expected).amax() < 1e-12);
    }

    #[test]
    fn bad_parameters_are_named() {
        let mut p = ImuParams::typical(100.0);
        p.gyro_noise_density = -1.0;
        assert_eq!(
            Imu::new(&p, 9.81, 0).unwrap_err().name,
            "gyro_noise_density"
        );
        let mut p = ImuParams::typical(100.0);
        p.accel_bias_walk = f64::NAN;
        assert_eq!(Imu::new(&p, 9.81, 0).unwrap_err().name, "accel_bias_walk");
        assert_eq!(
            Imu::new(&ImuParams::typical(0.0), 9.81, 0)
                .unwrap_err()
                .name,
            "rate_hz"
        );
    }

    #[test]
    fn reset_repeats_the_draws() {
        let mut imu = Imu::new(&ImuParams::typical(1000.0), 9.81, 5).unwrap();
        let a: Vec<_> = (0..10).map(|_| imu.sample(0.0, &hover(0.0))).collect();
        imu.reset();
        let b: Vec<_> = (0..10).map(|_| imu.sample(0.0, &hover(0.0))).collect();
        assert_eq!(a, b);
    }
}
