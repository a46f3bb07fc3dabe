//! `estimator.kind = "none"` (S45): the controller gets the latest motion-capture sample for
//! position, velocity and attitude, and the latest gyro sample for the body rate.

use super::Estimate;
use crate::sensors::mocap::MocapSample;
use crate::signals::ImuSample;

/// The latest samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Latest {
    estimate: Estimate,
}

impl Latest {
    /// Starting from `start` (the state the vehicle knows it starts in).
    pub fn new(start: Estimate) -> Self {
        Self { estimate: start }
    }

    /// The gyro's rate becomes the body rate.
    #[inline]
    pub fn imu(&mut self, sample: &ImuSample) {
        self.estimate.body_rate = sample.angular_rate;
    }

    /// The motion capture's position, velocity and attitude become the estimate's.
    #[inline]
    pub fn mocap(&mut self, sample: &MocapSample) {
        self.estimate.position = sample.position;
        self.estimate.velocity = sample.velocity;
        self.estimate.attitude = sample.attitude;
    }

    /// The estimate now.
    #[inline]
    pub fn estimate(&self) -> Estimate {
        self.estimate
    }
}
