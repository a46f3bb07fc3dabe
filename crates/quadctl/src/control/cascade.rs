//! The cascade of the paper's Fig. 2: a position controller every Δt, the attitude-reference
//! filter (S20) and an attitude controller every h_att, whose generalised torque τ_ηa becomes
//! the body torque τ_b = W(η)⁻ᵀ τ_ηa (S6, S9) of the [`Actuation`] (the plant clamps it).

use super::controller::{ControlRecord, Controller};
use super::{
    AttitudeController, AttitudeFilter, AttitudeInput, PositionCommand, PositionController,
};
use crate::error::ControlError;
use crate::model::design::body_from_generalized_torque;
use crate::signals::{Actuation, Diagnostics, Measurement, Reference};
use nalgebra::Vector3;

/// Position controller + filter + attitude controller, on the attitude loop's period.
pub struct Cascade {
    name: &'static str,
    position: Box<dyn PositionController>,
    filter: AttitudeFilter,
    attitude: Box<dyn AttitudeController>,
    /// h_att \[s\].
    attitude_step: f64,
    /// Δt / h_att: the position loop runs on every n-th update.
    position_every: u64,
    /// Updates since the reset.
    updates: u64,
    /// The position command in force.
    command: PositionCommand,
    /// The filter's reference used by the last attitude update.
    reference: Vector3<f64>,
    /// The generalised torque τ_ηa of the last attitude update \[N·m\].
    torque: Vector3<f64>,
    /// The last update ran the position loop.
    outer: bool,
}

impl std::fmt::Debug for Cascade {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Cascade")
            .field("name", &self.name)
            .field("filter", &self.filter)
            .finish_non_exhaustive()
    }
}

impl Cascade {
    /// Composes the three parts under the name `name` (`controller.kind`): the attitude loop
    /// every `attitude_step` \[s\], the position loop every `position_every` of its updates
    /// (Δt / h_att, at least 1).
    pub fn new(
        name: &'static str,
        position: Box<dyn PositionController>,
        filter: AttitudeFilter,
        attitude: Box<dyn AttitudeController>,
        attitude_step: f64,
        position_every: u64,
    ) -> Self {
        Self {
            name,
            position,
            filter,
            attitude,
            attitude_step,
            position_every: position_every.max(1),
            updates: 0,
            command: PositionCommand {
                thrust: 0.0,
                attitude: Vector3::zeros(),
                thrust_limited: false,
                tilt_limited: false,
            },
            reference: Vector3::zeros(),
            torque: Vector3::zeros(),
            outer: false,
        }
    }
}

impl Controller for Cascade {
    fn name(&self) -> &str {
        self.name
    }

    fn period(&self) -> f64 {
        self.attitude_step
    }

    /// Zeroes every integrator and starts the filter at the measured attitude.
    fn reset(&mut self, m: &Measurement) {
        self.position.reset();
        self.attitude.reset();
        self.filter.reset(&m.eta);
        self.updates = 0;
        self.command = PositionCommand {
            thrust: 0.0,
            attitude: m.eta,
            thrust_limited: false,
            tilt_limited: false,
        };
        self.reference = self.filter.current().eta;
        self.torque = Vector3::zeros();
        self.outer = false;
    }

    /// The position loop (on every `position_every`-th update), then the filter's reference at
    /// this instant for the attitude loop, then the filter advances (S20).
    fn update(
        &mut self,
        _t: f64,
        m: &Measurement,
        r: &Reference,
    ) -> Result<Actuation, ControlError> {
        self.outer = self.updates.is_multiple_of(self.position_every);
        self.updates += 1;
        if self.outer {
            match self.position.update(m, r) {
                Ok(c) => self.command = c,
                Err(e) => {
                    self.command.thrust = f64::NAN;
                    self.command.attitude = Vector3::repeat(f64::NAN);
                    return Err(e);
                }
            }
        }
        let reference = self.filter.update(&self.command.attitude);
        self.reference = reference.eta;
        let input = AttitudeInput {
            eta: m.eta,
            eta_dot: m.eta_dot,
            reference,
            torque_saturated: m.feedback.torque_saturated(),
        };
        match self.attitude.update(&input) {
            Ok(tau) => self.torque = tau,
            Err(e) => {
                self.torque = Vector3::repeat(f64::NAN);
                return Err(e);
            }
        }
        Ok(Actuation::Wrench {
            thrust: self.command.thrust,
            torque: body_from_generalized_torque(&m.trig, &self.torque),
        })
    }

    fn record(&self) -> ControlRecord {
        ControlRecord {
            attitude_ref: self.reference,
            attitude_cmd: self.command.attitude,
            thrust_cmd: self.command.thrust,
            torque_cmd: self.torque,
            outer_update: self.outer,
            thrust_limited: self.command.thrust_limited,
            tilt_limited: self.command.tilt_limited,
        }
    }

    /// The filter has advanced past its last update: its current state.
    fn record_between(&self) -> ControlRecord {
        ControlRecord {
            attitude_ref: self.filter.current().eta,
            ..self.record()
        }
    }

    /// The position controller's (the E-SSPC's QP statistics with `constraints = "qp"`).
    fn diagnostics(&self) -> Diagnostics {
        self.position.diagnostics()
    }
}
