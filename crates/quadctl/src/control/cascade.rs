//! The cascade of the paper's Fig. 2: a position controller at Δt, the attitude-reference filter
//! (S20) and an attitude controller at h_att. The simulator decides *when* each runs; the
//! cascade only holds the parts and the commands in force.

use super::{
    AttitudeController, AttitudeFilter, AttitudeInput, AttitudeReference, Controller,
    PositionCommand, PositionController,
};
use crate::error::ControlError;
use crate::model::Measurement;
use crate::path::PathSample;
use nalgebra::Vector3;

/// Position controller + filter + attitude controller.
pub struct Cascade {
    position: Box<dyn PositionController>,
    filter: AttitudeFilter,
    attitude: Box<dyn AttitudeController>,
}

impl std::fmt::Debug for Cascade {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Cascade")
            .field("filter", &self.filter)
            .finish_non_exhaustive()
    }
}

impl Cascade {
    /// Composes the three parts.
    pub fn new(
        position: Box<dyn PositionController>,
        filter: AttitudeFilter,
        attitude: Box<dyn AttitudeController>,
    ) -> Self {
        Self {
            position,
            filter,
            attitude,
        }
    }
}

impl Controller for Cascade {
    /// Zeroes every integrator and starts the filter at the measured attitude.
    fn reset(&mut self, eta: &Vector3<f64>) {
        self.position.reset();
        self.attitude.reset();
        self.filter.reset(eta);
    }

    fn position_update(
        &mut self,
        measurement: &Measurement,
        reference: &PathSample,
    ) -> Result<PositionCommand, ControlError> {
        self.position.update(measurement, reference)
    }

    /// The filter's reference at this instant is used, then the filter advances (S20).
    fn attitude_update(
        &mut self,
        measurement: &Measurement,
        eta_c: &Vector3<f64>,
        torque_saturated: [bool; 3],
    ) -> (AttitudeReference, Result<Vector3<f64>, ControlError>) {
        let reference = self.filter.update(eta_c);
        let input = AttitudeInput {
            eta: measurement.eta,
            eta_dot: measurement.eta_dot,
            reference,
            torque_saturated,
        };
        (reference, self.attitude.update(&input))
    }

    /// The filter's current state.
    fn attitude_reference(&self) -> AttitudeReference {
        self.filter.current()
    }

    /// The position controller's.
    fn qp_stats(&self) -> Option<super::esspc::QpStats> {
        self.position.qp_stats()
    }
}
