//! The `ideal` plant (S7–S9): the rigid body of (S7) with the thrust and body torque the
//! actuator (S9) applies inside its box.

use super::{mean_rate, Environment, Plant, PlantColumns, PlantDiagnostics, PlantRow};
use crate::model::actuator::{ActuatorLimits, AppliedInput};
use crate::model::{PlantParams, PlantState, RigidBody};
use crate::signals::{Actuation, ActuationLevel, ActuatorFeedback, Limit, TrueState};
use nalgebra::Vector3;

/// The ideal plant: rigid body, actuator limits, its state and the input held.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IdealPlant {
    body: RigidBody,
    actuator: ActuatorLimits,
    state: TrueState,
    held: AppliedInput,
}

impl IdealPlant {
    /// The plant of these parameters (S8) and actuator limits (S9), at rest at the origin.
    pub fn new(params: PlantParams, actuator: ActuatorLimits) -> Self {
        let at_rest = PlantState::from_euler(
            Vector3::zeros(),
            Vector3::zeros(),
            Vector3::zeros(),
            Vector3::zeros(),
        );
        Self {
            body: RigidBody::new(params),
            actuator,
            state: TrueState::new(at_rest, None),
            held: AppliedInput::zero(),
        }
    }

    /// The rigid body.
    pub fn body(&self) -> &RigidBody {
        &self.body
    }

    /// The actuator limits.
    pub fn actuator(&self) -> &ActuatorLimits {
        &self.actuator
    }
}

/// The limit a clamped channel hit: the lower one when the command was below `low`.
#[inline]
fn side(hit: bool, command: f64, low: f64) -> Limit {
    match (hit, command < low) {
        (false, _) => Limit::Free,
        (true, true) => Limit::Lower,
        (true, false) => Limit::Upper,
    }
}

impl Plant for IdealPlant {
    fn kind(&self) -> &'static str {
        "ideal"
    }

    fn accepts(&self, level: ActuationLevel) -> bool {
        level == ActuationLevel::Wrench
    }

    fn feels_wind(&self) -> bool {
        false
    }

    fn reset(&mut self, body: &PlantState) {
        self.state = TrueState::new(*body, None);
        self.held = AppliedInput::zero();
    }

    #[inline]
    fn state(&self) -> &TrueState {
        &self.state
    }

    fn command(&mut self, actuation: &Actuation) -> ActuatorFeedback {
        let (thrust, torque) = match actuation {
            Actuation::Wrench { thrust, torque } => (*thrust, *torque),
            Actuation::RotorSpeeds(_) => (f64::NAN, Vector3::repeat(f64::NAN)),
        };
        self.held = self.actuator.apply_body(thrust, &torque);
        let s = &self.held.saturation;
        ActuatorFeedback {
            thrust: self.held.thrust,
            torque_body: self.held.torque_body,
            wrench: [
                side(s.thrust, thrust, self.actuator.thrust_min()),
                side(s.torque[0], torque.x, 0.0),
                side(s.torque[1], torque.y, 0.0),
                side(s.torque[2], torque.z, 0.0),
            ],
            rotors: [Limit::Free; 4],
        }
    }

    // `always`: see `RigidBody::step` (the RK4 stages inline into this step).
    #[inline(always)]
    fn step(&mut self, environment: &Environment, h: f64) {
        let before = self.state.body;
        let after = self
            .body
            .step(&before, &self.held, &environment.disturbance, h);
        // Field by field (no temporary of the whole state to copy).
        self.state.acceleration = mean_rate(&before.velocity, &after.velocity, h);
        self.state.angular_acceleration = mean_rate(&before.body_rate, &after.body_rate, h);
        self.state.body = after;
    }

    fn row(&self) -> PlantRow {
        PlantRow::default()
    }

    fn columns(&self) -> Option<PlantColumns> {
        None
    }

    fn diagnostics(&self) -> PlantDiagnostics {
        PlantDiagnostics::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::kinematics::EulerTrig;
    use crate::model::{VehicleParams, Wrench};

    #[test]
    fn it_steps_like_its_rigid_body_with_the_clamped_input() {
        let body = PlantParams::nominal(&VehicleParams::paper()).unwrap();
        let mut plant = IdealPlant::new(body, ActuatorLimits::default());
        let eta = Vector3::new(0.1, -0.05, 0.3);
        let s0 = PlantState::from_euler(Vector3::zeros(), Vector3::zeros(), eta, Vector3::zeros());
        plant.reset(&s0);
        let trig = EulerTrig::new(&eta);
        let tau_eta = Vector3::new(0.01, 0.02, -0.01);
        let tau_b = crate::model::design::body_from_generalized_torque(&trig, &tau_eta);
        let f = plant.command(&Actuation::Wrench {
            thrust: 25.0,
            torque: tau_b,
        });
        assert_eq!(f.wrench[0], Limit::Upper);
        assert_eq!(f.thrust, 20.0);
        plant.step(&Environment::default(), 1e-3);
        let direct = RigidBody::new(body).step(
            &s0,
            &ActuatorLimits::default().apply(&trig, 25.0, &tau_eta),
            &Wrench::default(),
            1e-3,
        );
        assert_eq!(plant.state().body, direct);
        let a = (direct.velocity - s0.velocity) / 1e-3;
        assert_eq!(plant.state().acceleration, a);
        assert!(!plant.accepts(ActuationLevel::RotorSpeeds));
        // A negative torque beyond its limit hits the lower one.
        let f = plant.command(&Actuation::Wrench {
            thrust: 7.0,
            torque: Vector3::new(-3.0, 0.0, 0.0),
        });
        assert_eq!(
            f.wrench,
            [Limit::Free, Limit::Lower, Limit::Free, Limit::Free]
        );
    }
}
