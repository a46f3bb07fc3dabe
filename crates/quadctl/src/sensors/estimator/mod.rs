//! The estimators of the sensing stage (docs/sensing.md §2): what turns the IMU's and the motion
//! capture's samples into the state a controller reads. `none` ([`none::Latest`], S45) hands
//! over the latest samples; `complementary` ([`complementary::Complementary`], S46) fuses them.

pub mod complementary;
pub mod kalman;
pub mod none;

pub use complementary::{Complementary, ComplementaryParams};
pub use kalman::AxisKalman;
pub use none::Latest;

use crate::error::{check, ParamError};
use crate::sensors::mocap::MocapSample;
use crate::signals::ImuSample;
use nalgebra::{UnitQuaternion, Vector3};

/// `estimator.kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum EstimatorKind {
    /// The latest samples (S45), the default.
    #[default]
    None,
    /// The complementary and Kalman filters (S46).
    Complementary,
}
crate::error::word_enum!(EstimatorKind {
    None = "none",
    Complementary = "complementary",
});

/// k_P by default \[rad/s\].
pub const K_P: f64 = 1.0;
/// k_I by default \[1/s²\].
pub const K_I: f64 = 0.05;

/// The estimator's settings, named as the keys of `[estimator]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimatorParams {
    /// Which estimator.
    pub kind: EstimatorKind,
    /// k_P \[rad/s\] (complementary).
    pub k_p_rad_s: f64,
    /// k_I \[1/s²\] (complementary).
    pub k_i: f64,
    /// Correct a late motion-capture sample at its own time (complementary).
    pub delay_compensation: bool,
}

impl Default for EstimatorParams {
    /// `none`, with the complementary filter's default gains.
    fn default() -> Self {
        Self {
            kind: EstimatorKind::None,
            k_p_rad_s: K_P,
            k_i: K_I,
            delay_compensation: false,
        }
    }
}

impl EstimatorParams {
    /// Gains finite and ≥ 0.
    ///
    /// # Errors
    /// A [`ParamError`] naming the gain.
    pub fn validate(&self) -> Result<(), ParamError> {
        check::non_negative("k_p_rad_s", self.k_p_rad_s)?;
        check::non_negative("k_i", self.k_i)?;
        Ok(())
    }
}

/// The state a controller is handed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Position \[m\].
    pub position: Vector3<f64>,
    /// Velocity \[m/s\].
    pub velocity: Vector3<f64>,
    /// Attitude, body → inertial.
    pub attitude: UnitQuaternion<f64>,
    /// Body rate \[rad/s\].
    pub body_rate: Vector3<f64>,
}

/// One of the estimators.
#[derive(Debug, Clone)]
pub enum Estimator {
    /// (S45).
    None(Latest),
    /// (S46).
    Complementary(Box<Complementary>),
}

impl Estimator {
    /// Back to `start`.
    pub fn reset(&mut self, start: Estimate) {
        match self {
            Estimator::None(l) => *l = Latest::new(start),
            Estimator::Complementary(c) => c.reset(start),
        }
    }

    /// The IMU sample of plant step `step`.
    #[inline]
    pub fn imu(&mut self, step: u64, sample: &ImuSample) {
        match self {
            Estimator::None(l) => l.imu(sample),
            Estimator::Complementary(c) => c.imu(step, sample),
        }
    }

    /// A motion-capture sample arriving now.
    #[inline]
    pub fn mocap(&mut self, sample: &MocapSample) {
        match self {
            Estimator::None(l) => l.mocap(sample),
            Estimator::Complementary(c) => c.mocap(sample),
        }
    }

    /// The estimate now.
    #[inline]
    pub fn estimate(&self) -> Estimate {
        match self {
            Estimator::None(l) => l.estimate(),
            Estimator::Complementary(c) => c.estimate(),
        }
    }

    /// The complementary filter, if it is one.
    pub fn complementary(&self) -> Option<&Complementary> {
        match self {
            Estimator::Complementary(c) => Some(c),
            Estimator::None(_) => None,
        }
    }
}
