//! What the controller gets to know (docs/extending.md §4): a [`Sensors`] stage turns the
//! plant's [`TrueState`] into the [`Measurement`] the controller reads. `ideal` ([`Ideal`]) is
//! the identity: the controller sees the true state at the current step, bit for bit.
//! `mocap-imu` ([`MocapImu`], docs/sensing.md) is an IMU ([`imu`], S43) and a motion capture
//! ([`mocap`], S44) with an estimator ([`estimator`], S45–S46); [`latency::Delayed`] delays any
//! stage's measurements (S47).

pub mod estimator;
pub mod imu;
pub mod latency;
pub mod mocap;
pub mod mocap_imu;
pub mod noise;
pub mod ring;
pub mod row;

pub use estimator::{EstimatorKind, EstimatorParams};
pub use imu::{Imu, ImuParams};
pub use latency::Delayed;
pub use mocap::{Mocap, MocapParams, MocapSample};
pub use mocap_imu::{MocapImu, MocapImuParams};
pub use row::{SensingRow, SENSING_COLUMN_NAMES};

use crate::signals::{Measurement, TrueState};

/// A sensing (and estimation) stage, called once per plant step.
pub trait Sensors: Send + std::fmt::Debug {
    /// The `sensors.kind` word of this stage.
    fn kind(&self) -> &'static str;

    /// Forgets everything measured so far (before a run).
    fn reset(&mut self) {}

    /// The measurement at `t` \[s\] of `state`; `exact` is that state as ideal sensors report
    /// it (with the actuator feedback of the last plant step), for a model to start from.
    fn measure(&mut self, t: f64, state: &TrueState, exact: &Measurement) -> Measurement;

    /// Whether every measurement is `exact` itself (the simulator then hands the controller the
    /// exact measurement without calling [`Sensors::measure`] or copying it). False by default.
    fn is_exact(&self) -> bool {
        false
    }
}

/// `sensors.kind = "ideal"`: the exact measurement.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Ideal;

impl Sensors for Ideal {
    fn kind(&self) -> &'static str {
        "ideal"
    }

    #[inline]
    fn measure(&mut self, _t: f64, _state: &TrueState, exact: &Measurement) -> Measurement {
        *exact
    }

    fn is_exact(&self) -> bool {
        true
    }
}
