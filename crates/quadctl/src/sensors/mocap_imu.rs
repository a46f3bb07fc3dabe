//! `sensors.kind = "mocap-imu"` (docs/sensing.md): an IMU (S43) and a motion capture (S44),
//! each on its own rate, and an estimator (S45–S46) between them and the controller.
//!
//! Called once per plant step k (t_k = k h), in order: if k is a multiple of the IMU's period
//! the IMU samples the state and the estimator takes the sample; if k is a multiple of the
//! motion capture's period it captures the state (or loses the sample) and queues it; every
//! queued sample taken at or before k − latency reaches the estimator; the measurement is the
//! estimate with its derived Euler form (η from q̂, η̇ = W⁻¹ ω̂ as for the exact measurement),
//! the latest IMU sample, the rotor speeds and the actuator feedback passed through.
//!
//! Before anything has arrived the estimate is the start (a vehicle knows where it starts).

use super::estimator::{
    Complementary, ComplementaryParams, Estimate, Estimator, EstimatorKind, EstimatorParams, Latest,
};
use super::imu::{Imu, ImuParams};
use super::mocap::{Mocap, MocapParams, MocapSample};
use super::ring::Ring;
use super::Sensors;
use crate::error::{ParamError, Rule};
use crate::grid::GRID_TOLERANCE;
use crate::model::PlantState;
use crate::signals::{ImuSample, Measurement, TrueState};

/// Everything `mocap-imu` needs, named as the keys of `[sensors]` and `[estimator]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MocapImuParams {
    /// The IMU (S43).
    pub imu: ImuParams,
    /// The motion capture's rate \[Hz\].
    pub mocap_rate_hz: f64,
    /// Its noise and dropouts (S44).
    pub mocap: MocapParams,
    /// Its latency \[s\], a multiple of the plant step.
    pub mocap_latency_s: f64,
    /// The estimator (S45–S46).
    pub estimator: EstimatorParams,
    /// The seed of every stream.
    pub seed: u64,
    /// The plant step h \[s\].
    pub plant_step: f64,
    /// g \[m/s²\] (the accelerometer's specific force).
    pub gravity: f64,
}

/// How many plant steps of `h` one period of `rate_hz` is: the rate must divide 1/h.
///
/// # Errors
/// A [`ParamError`] at `name` when it does not.
pub fn period_steps(name: &str, rate_hz: f64, h: f64) -> Result<u64, ParamError> {
    crate::error::check::positive(name, rate_hz)?;
    let ratio = 1.0 / (h * rate_hz);
    let n = ratio.round();
    if n >= 1.0 && (ratio - n).abs() <= GRID_TOLERANCE * ratio && n < 1e15 {
        Ok(n as u64)
    } else {
        Err(ParamError::new(
            name,
            Rule::Other(format!(
                "{} Hz does not divide the plant rate 1/timing.plant_step_s = {} Hz",
                crate::error::show(&rate_hz),
                crate::error::show(&(1.0 / h))
            )),
        ))
    }
}

/// The sensing stage of `mocap-imu`.
#[derive(Debug, Clone)]
pub struct MocapImu {
    params: MocapImuParams,
    imu: Imu,
    mocap: Mocap,
    estimator: Estimator,
    imu_every: u64,
    mocap_every: u64,
    latency: u64,
    queue: Ring<MocapSample>,
    step: u64,
    last_imu: Option<ImuSample>,
}

impl MocapImu {
    /// The stage of `params`, its buffers allocated.
    ///
    /// # Errors
    /// A [`ParamError`] in the keys' names: `imu.<key>`, `mocap.<key>`, `mocap.rate_hz`,
    /// `mocap.latency_s`, `estimator.<key>`.
    pub fn new(params: &MocapImuParams) -> Result<Self, ParamError> {
        let h = params.plant_step;
        let imu =
            Imu::new(&params.imu, params.gravity, params.seed).map_err(|e| e.within("imu"))?;
        let mocap = Mocap::new(&params.mocap, params.seed).map_err(|e| e.within("mocap"))?;
        let imu_every = period_steps("imu.rate_hz", params.imu.rate_hz, h)?;
        let mocap_every = period_steps("mocap.rate_hz", params.mocap_rate_hz, h)?;
        let latency = crate::grid::steps(
            "mocap.latency_s",
            params.mocap_latency_s,
            h,
            "timing.plant_step_s",
        )
        .map_err(ParamError::from)?;
        params
            .estimator
            .validate()
            .map_err(|e| e.within("estimator"))?;
        let queue = Ring::new("mocap.latency_s", (latency / mocap_every) as usize + 2)?;
        let start = Estimate {
            position: nalgebra::Vector3::zeros(),
            velocity: nalgebra::Vector3::zeros(),
            attitude: nalgebra::UnitQuaternion::identity(),
            body_rate: nalgebra::Vector3::zeros(),
        };
        let estimator = match params.estimator.kind {
            EstimatorKind::None => Estimator::None(Latest::new(start)),
            EstimatorKind::Complementary => {
                let (_, accel_sigma) = params.imu.sigmas();
                let c = ComplementaryParams {
                    k_p: params.estimator.k_p_rad_s,
                    k_i: params.estimator.k_i,
                    delay_compensation: params.estimator.delay_compensation && latency > 0,
                    imu_dt: imu_every as f64 * h,
                    mocap_dt: mocap_every as f64 * h,
                    plant_step: h,
                    accel_sigma,
                    position_sigma: params.mocap.position_sigma_m,
                    velocity_sigma: params.mocap.velocity_sigma_m_s,
                    gravity: params.gravity,
                    lag_samples: (latency / imu_every) as usize + 2,
                };
                Estimator::Complementary(Box::new(
                    Complementary::new(&c, start).map_err(|e| e.within("mocap"))?,
                ))
            }
        };
        Ok(Self {
            params: *params,
            imu,
            mocap,
            estimator,
            imu_every,
            mocap_every,
            latency,
            queue,
            step: 0,
            last_imu: None,
        })
    }

    /// Its parameters.
    pub fn params(&self) -> &MocapImuParams {
        &self.params
    }

    /// The estimator.
    pub fn estimator(&self) -> &Estimator {
        &self.estimator
    }

    /// The IMU.
    pub fn imu(&self) -> &Imu {
        &self.imu
    }

    /// The IMU's and the motion capture's periods and the latency, in plant steps.
    pub fn steps(&self) -> (u64, u64, u64) {
        (self.imu_every, self.mocap_every, self.latency)
    }
}

impl Sensors for MocapImu {
    fn kind(&self) -> &'static str {
        "mocap-imu"
    }

    fn reset(&mut self) {
        self.imu.reset();
        self.mocap.reset();
        self.queue.clear();
        self.step = 0;
        self.last_imu = None;
    }

    fn measure(&mut self, t: f64, state: &TrueState, exact: &Measurement) -> Measurement {
        let k = self.step;
        self.step += 1;
        if k == 0 {
            let b = &state.body;
            self.estimator.reset(Estimate {
                position: b.position,
                velocity: b.velocity,
                attitude: b.attitude,
                body_rate: b.body_rate,
            });
        }
        if k.is_multiple_of(self.imu_every) {
            let sample = self.imu.sample(t, state);
            self.estimator.imu(k, &sample);
            self.last_imu = Some(sample);
        }
        if k.is_multiple_of(self.mocap_every) {
            if let Some(sample) = self.mocap.capture(k, state) {
                self.queue.push(sample);
            }
        }
        while let Some(front) = self.queue.front() {
            if front.step + self.latency > k {
                break;
            }
            let sample = *front;
            self.queue.pop();
            self.estimator.mocap(&sample);
        }
        let e = self.estimator.estimate();
        let body = PlantState {
            position: e.position,
            velocity: e.velocity,
            attitude: e.attitude,
            body_rate: e.body_rate,
        };
        let (eta, eta_dot, trig) = body.euler_with_trig();
        Measurement {
            t,
            position: e.position,
            velocity: e.velocity,
            attitude: e.attitude,
            body_rate: e.body_rate,
            eta,
            eta_dot,
            trig,
            rotor_speeds: exact.rotor_speeds,
            imu: self.last_imu,
            feedback: exact.feedback,
        }
    }
}
