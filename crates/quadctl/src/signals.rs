//! The values that flow between the stages of a run (docs/extending.md §1):
//!
//! ```text
//! Path ─Reference─► Controller ─Actuation─► Plant ─TrueState─► Sensors ─Measurement─► Controller
//! ```
//!
//! - [`Reference`]: the path's flat outputs at one instant, position to snap and yaw to its
//!   second derivative; every path gives all of them, each controller reads what it needs;
//! - [`Actuation`]: what a controller commands, a collective thrust and body torque
//!   ([`Actuation::Wrench`]) or rotor speeds ([`Actuation::RotorSpeeds`]);
//! - [`TrueState`]: the plant's state, what the metrics judge;
//! - [`Measurement`]: what a flight computer knows, with the actuator feedback of the last plant
//!   step; with ideal sensing it is the true state, bit for bit.
//!
//! None of these types knows a particular controller, plant or sensor.

use crate::model::kinematics::EulerTrig;
use crate::model::PlantState;
use nalgebra::{UnitQuaternion, Vector3, Vector4};
use std::any::Any;
use std::sync::Arc;

/// The reference at one instant: the flat outputs of a quadrotor (position and yaw) with their
/// derivatives (docs/extending.md §1). Every [`crate::path::Path`] fills every field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    /// Position ξr \[m\], inertial frame.
    pub position: Vector3<f64>,
    /// Velocity ξ̇r \[m/s\].
    pub velocity: Vector3<f64>,
    /// Acceleration ξ̈r \[m/s²\].
    pub acceleration: Vector3<f64>,
    /// Jerk ξr⁽³⁾ \[m/s³\].
    pub jerk: Vector3<f64>,
    /// Snap ξr⁽⁴⁾ \[m/s⁴\].
    pub snap: Vector3<f64>,
    /// Yaw ψr \[rad\] (not wrapped; the logs wrap it).
    pub yaw: f64,
    /// Yaw rate ψ̇r \[rad/s\].
    pub yaw_rate: f64,
    /// Yaw acceleration ψ̈r \[rad/s²\].
    pub yaw_acceleration: f64,
}

impl Reference {
    /// Holding `position` \[m\] with yaw `yaw` \[rad\]: every derivative zero.
    pub fn hold(position: Vector3<f64>, yaw: f64) -> Self {
        Self {
            position,
            velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
            jerk: Vector3::zeros(),
            snap: Vector3::zeros(),
            yaw,
            yaw_rate: 0.0,
            yaw_acceleration: 0.0,
        }
    }

    /// Every field finite.
    pub fn is_finite(&self) -> bool {
        let f = |v: &Vector3<f64>| v.iter().all(|x| x.is_finite());
        f(&self.position)
            && f(&self.velocity)
            && f(&self.acceleration)
            && f(&self.jerk)
            && f(&self.snap)
            && self.yaw.is_finite()
            && self.yaw_rate.is_finite()
            && self.yaw_acceleration.is_finite()
    }
}

/// Which kind of [`Actuation`] a controller commands and a plant accepts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ActuationLevel {
    /// Collective thrust and body torque.
    Wrench,
    /// One speed per rotor.
    RotorSpeeds,
}

impl ActuationLevel {
    /// The word used in error messages.
    pub fn word(self) -> &'static str {
        match self {
            ActuationLevel::Wrench => "a thrust and body torque",
            ActuationLevel::RotorSpeeds => "rotor speeds",
        }
    }
}

/// What a controller commands, held by the plant until the next update.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Actuation {
    /// Collective thrust along the body z axis and body torque.
    Wrench {
        /// Thrust U1 \[N\].
        thrust: f64,
        /// Body torque τ_b \[N·m\].
        torque: Vector3<f64>,
    },
    /// Rotor-speed commands Ω_cmd,i \[rad/s\] (only a rotor plant accepts them).
    RotorSpeeds(Vector4<f64>),
}

impl Actuation {
    /// Which level it is.
    pub fn level(&self) -> ActuationLevel {
        match self {
            Actuation::Wrench { .. } => ActuationLevel::Wrench,
            Actuation::RotorSpeeds(_) => ActuationLevel::RotorSpeeds,
        }
    }

    /// Every number finite.
    pub fn is_finite(&self) -> bool {
        match self {
            Actuation::Wrench { thrust, torque } => {
                thrust.is_finite() && torque.iter().all(|v| v.is_finite())
            }
            Actuation::RotorSpeeds(w) => w.iter().all(|v| v.is_finite()),
        }
    }

    /// A wrench of NaN: what the simulator commands when a controller fails.
    pub fn nan() -> Self {
        Actuation::Wrench {
            thrust: f64::NAN,
            torque: Vector3::repeat(f64::NAN),
        }
    }
}

/// Whether an actuator channel hit a limit, and which one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Limit {
    /// Within its range.
    #[default]
    Free,
    /// At its lower limit (the command asked for less).
    Lower,
    /// At its upper limit (the command asked for more).
    Upper,
}

impl Limit {
    /// At either limit.
    #[inline]
    pub fn hit(self) -> bool {
        self != Limit::Free
    }
}

/// What the plant did with the last command (the actuator feedback anti-windup and INDI read):
/// the wrench it applied and, per channel, whether the command hit a limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorFeedback {
    /// Applied (ideal plant) or achieved (rotor plant) thrust \[N\].
    pub thrust: f64,
    /// Applied or achieved body torque \[N·m\].
    pub torque_body: Vector3<f64>,
    /// Limits hit by the thrust and the three body torques, in that order.
    pub wrench: [Limit; 4],
    /// Limits hit by each rotor's speed command (all free on a plant without rotors).
    pub rotors: [Limit; 4],
}

impl Default for ActuatorFeedback {
    /// No thrust, no torque, nothing limited.
    fn default() -> Self {
        Self {
            thrust: 0.0,
            torque_body: Vector3::zeros(),
            wrench: [Limit::Free; 4],
            rotors: [Limit::Free; 4],
        }
    }
}

impl ActuatorFeedback {
    /// Which body torques hit a limit.
    #[inline]
    pub fn torque_saturated(&self) -> [bool; 3] {
        [
            self.wrench[1].hit(),
            self.wrench[2].hit(),
            self.wrench[3].hit(),
        ]
    }

    /// Some channel of the wrench hit a limit.
    #[inline]
    pub fn any(&self) -> bool {
        self.wrench.iter().any(|l| l.hit())
    }
}

/// The plant's state: what the metrics judge and what ideal sensors report.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrueState {
    /// Position, velocity, attitude (body → inertial) and body rate.
    pub body: PlantState,
    /// Mean acceleration v̇ over the last plant step \[m/s², inertial\] (zero before the first).
    pub acceleration: Vector3<f64>,
    /// Mean angular acceleration ω̇ over the last plant step \[rad/s², body\].
    pub angular_acceleration: Vector3<f64>,
    /// Rotor speeds Ω_i \[rad/s\], on a plant that has rotors.
    pub rotor_speeds: Option<Vector4<f64>>,
}

impl TrueState {
    /// A state at rest in its derivatives (no last step yet).
    pub fn new(body: PlantState, rotor_speeds: Option<Vector4<f64>>) -> Self {
        Self {
            body,
            acceleration: Vector3::zeros(),
            angular_acceleration: Vector3::zeros(),
            rotor_speeds,
        }
    }

    /// Every component finite.
    pub fn is_finite(&self) -> bool {
        self.body.is_finite()
            && self
                .rotor_speeds
                .is_none_or(|w| w.iter().all(|v| v.is_finite()))
    }
}

/// An IMU sample: specific force and angular rate in the body frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuSample {
    /// When it was taken \[s\].
    pub t: f64,
    /// Specific force \[m/s², body\].
    pub specific_force: Vector3<f64>,
    /// Angular rate \[rad/s, body\].
    pub angular_rate: Vector3<f64>,
}

/// What a controller receives: what a flight computer would have (docs/extending.md §1).
///
/// The Euler angles, their rates and their sines and cosines are derived from `attitude` and
/// `body_rate` (η from q, η̇ = W⁻¹ ω, S1–S2) for the paper's laws, which are written in them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// When the state was sampled \[s\].
    pub t: f64,
    /// Position \[m\].
    pub position: Vector3<f64>,
    /// Velocity \[m/s\].
    pub velocity: Vector3<f64>,
    /// Attitude q, body → inertial.
    pub attitude: UnitQuaternion<f64>,
    /// Body rate ω \[rad/s\].
    pub body_rate: Vector3<f64>,
    /// Euler angles η = [φ θ ψ] \[rad\], ψ in (−π, π].
    pub eta: Vector3<f64>,
    /// Euler rates η̇ \[rad/s\].
    pub eta_dot: Vector3<f64>,
    /// Sines and cosines of η, with the bits the conversion from q gives.
    pub trig: EulerTrig,
    /// Measured rotor speeds \[rad/s\], where the plant has rotors and they are measured.
    pub rotor_speeds: Option<Vector4<f64>>,
    /// The latest IMU sample, where the vehicle has an IMU.
    pub imu: Option<ImuSample>,
    /// What the plant did with the last command.
    pub feedback: ActuatorFeedback,
}

impl Measurement {
    /// The exact measurement of `state` at `t` \[s\] (what ideal sensors report), with the
    /// actuator `feedback` of the last plant step.
    #[inline]
    pub fn exact(t: f64, state: &TrueState, feedback: ActuatorFeedback) -> Self {
        let (eta, eta_dot, trig) = state.body.euler_with_trig();
        Self {
            t,
            position: state.body.position,
            velocity: state.body.velocity,
            attitude: state.body.attitude,
            body_rate: state.body.body_rate,
            eta,
            eta_dot,
            trig,
            rotor_speeds: state.rotor_speeds,
            imu: None,
            feedback,
        }
    }

    /// [`Measurement::exact`] written into `self` field by field (the simulator's per-step update:
    /// no temporary of the whole struct to copy). The other fields (IMU) are left as they are.
    #[inline]
    pub fn refresh_exact(&mut self, t: f64, state: &TrueState, feedback: ActuatorFeedback) {
        let (eta, eta_dot, trig) = state.body.euler_with_trig();
        self.t = t;
        self.position = state.body.position;
        self.velocity = state.body.velocity;
        self.attitude = state.body.attitude;
        self.body_rate = state.body.body_rate;
        self.eta = eta;
        self.eta_dot = eta_dot;
        self.trig = trig;
        self.rotor_speeds = state.rotor_speeds;
        self.feedback = feedback;
    }

    /// A measurement from position \[m\], velocity \[m/s\], Euler angles \[rad\] and Euler rates
    /// \[rad/s\] (for driving a controller by hand): q from η, ω = W η̇, no feedback.
    pub fn from_euler(
        position: Vector3<f64>,
        velocity: Vector3<f64>,
        eta: Vector3<f64>,
        eta_dot: Vector3<f64>,
    ) -> Self {
        let trig = EulerTrig::new(&eta);
        let body_rate = trig.euler_rate_matrix() * eta_dot;
        Self {
            t: 0.0,
            position,
            velocity,
            attitude: crate::model::kinematics::quaternion_from_euler(&eta),
            body_rate,
            eta,
            eta_dot,
            trig,
            rotor_speeds: None,
            imu: None,
            feedback: ActuatorFeedback::default(),
        }
    }

    /// Position, velocity, attitude, body rate, η and η̇ finite (what every controller reads).
    pub fn is_finite(&self) -> bool {
        let f = |v: &Vector3<f64>| v.iter().all(|x| x.is_finite());
        f(&self.position)
            && f(&self.velocity)
            && self.attitude.coords.iter().all(|x| x.is_finite())
            && f(&self.body_rate)
            && f(&self.eta)
            && f(&self.eta_dot)
    }
}

/// A stage's own statistics of a run (a controller's QP statistics, say), carried by the run's
/// output without the simulator knowing their type: read back with [`Diagnostics::get`].
#[derive(Clone, Default)]
pub struct Diagnostics(Option<Arc<dyn Any + Send + Sync>>);

impl Diagnostics {
    /// No statistics.
    pub fn none() -> Self {
        Self(None)
    }

    /// `value` as a stage's statistics.
    pub fn of<T: Any + Send + Sync>(value: T) -> Self {
        Self(Some(Arc::new(value)))
    }

    /// The statistics, if they are a `T`.
    pub fn get<T: Any>(&self) -> Option<&T> {
        self.0.as_deref().and_then(|v| v.downcast_ref::<T>())
    }

    /// No statistics held.
    pub fn is_none(&self) -> bool {
        self.0.is_none()
    }
}

impl std::fmt::Debug for Diagnostics {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.0 {
            None => f.write_str("Diagnostics(none)"),
            Some(_) => f.write_str("Diagnostics(..)"),
        }
    }
}

impl PartialEq for Diagnostics {
    /// The same statistics object, or both none.
    fn eq(&self, other: &Self) -> bool {
        match (&self.0, &other.0) {
            (None, None) => true,
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            _ => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_exact_measurement_is_the_true_state_with_its_euler_form() {
        let eta = Vector3::new(0.1, -0.2, 0.3);
        let body = PlantState::from_euler(
            Vector3::new(1.0, 2.0, 3.0),
            Vector3::new(0.1, 0.2, 0.3),
            eta,
            Vector3::new(0.01, -0.02, 0.03),
        );
        let m = Measurement::exact(
            0.5,
            &TrueState::new(body, None),
            ActuatorFeedback::default(),
        );
        let (eta_q, eta_dot_q, _) = body.euler_with_trig();
        assert_eq!((m.position, m.velocity), (body.position, body.velocity));
        assert_eq!((m.eta, m.eta_dot), (eta_q, eta_dot_q));
        assert!((m.eta - eta).amax() < 1e-12);
        // ω = W η̇ round trip.
        let back = Measurement::from_euler(m.position, m.velocity, m.eta, m.eta_dot);
        assert!((back.body_rate - body.body_rate).amax() < 1e-12);
        assert!(m.is_finite() && back.is_finite());
    }

    #[test]
    fn refreshing_in_place_gives_the_exact_measurement() {
        let body = PlantState::from_euler(
            Vector3::new(1.0, 2.0, 3.0),
            Vector3::new(0.1, 0.2, 0.3),
            Vector3::new(0.1, -0.2, 0.3),
            Vector3::new(0.01, -0.02, 0.03),
        );
        let state = TrueState::new(body, Some(Vector4::repeat(400.0)));
        let mut f = ActuatorFeedback::default();
        f.wrench[0] = Limit::Upper;
        let z = Vector3::zeros();
        let mut m = Measurement::from_euler(z, z, z, z);
        m.refresh_exact(0.25, &state, f);
        assert_eq!(m, Measurement::exact(0.25, &state, f));
    }

    #[test]
    fn feedback_flags_read_per_channel() {
        let mut f = ActuatorFeedback::default();
        assert!(!f.any());
        f.wrench[2] = Limit::Lower;
        assert_eq!(f.torque_saturated(), [false, true, false]);
        assert!(f.any());
    }

    #[test]
    fn diagnostics_give_back_their_type_only() {
        let d = Diagnostics::of(42_u32);
        assert_eq!(d.get::<u32>(), Some(&42));
        assert_eq!(d.get::<f64>(), None);
        assert!(Diagnostics::none().is_none());
        assert_eq!(d.clone(), d);
        assert_ne!(d, Diagnostics::of(42_u32));
    }
}
