//! The simulated plant (S7): quaternion Newton–Euler with a full inertia tensor.
//!
//! | code | paper / spec | meaning | unit |
//! | --- | --- | --- | --- |
//! | `position` | p = ξ | position, inertial frame | m |
//! | `velocity` | v = ξ̇ | velocity, inertial frame | m/s |
//! | `attitude` | q | unit quaternion body → inertial (Hamilton) | – |
//! | `body_rate` | ω = [p q r]ᵀ | angular velocity, body frame | rad/s |
//!
//! ```text
//! ṗ = v,   m_p v̇ = U1 R(q) e3 − m_p g e3 + F_d,   q̇ = ½ q ⊗ [0, ω],   J_p ω̇ = τ_b − ω × J_p ω + τ_d
//! ```

use super::actuator::AppliedInput;
use super::disturbance::Wrench;
use super::kinematics::{
    euler_and_trig_from_quaternion, euler_from_quaternion, quaternion_from_euler, EulerTrig,
};
use super::params::PlantParams;
use crate::integrate::{rk4_step, Rates};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use std::ops::{Add, Mul};

/// The plant state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantState {
    /// Position p, inertial frame \[m\].
    pub position: Vector3<f64>,
    /// Velocity v, inertial frame [m/s].
    pub velocity: Vector3<f64>,
    /// Attitude q, body → inertial.
    pub attitude: UnitQuaternion<f64>,
    /// Body rate ω [rad/s].
    pub body_rate: Vector3<f64>,
}

impl PlantState {
    /// A state from position \[m\], velocity [m/s], Euler angles \[rad\] and body rate [rad/s].
    pub fn from_euler(
        position: Vector3<f64>,
        velocity: Vector3<f64>,
        eta: Vector3<f64>,
        body_rate: Vector3<f64>,
    ) -> Self {
        Self {
            position,
            velocity,
            attitude: quaternion_from_euler(&eta),
            body_rate,
        }
    }

    /// Euler angles of the attitude \[rad\].
    pub fn euler(&self) -> Vector3<f64> {
        euler_from_quaternion(&self.attitude)
    }

    /// η from q, η̇ = W⁻¹ ω \[rad, rad/s\] and the sines and cosines of η (S1–S2), computed once
    /// per step and shared by the measurement and the validity check.
    #[inline]
    pub fn euler_with_trig(&self) -> (Vector3<f64>, Vector3<f64>, EulerTrig) {
        let (eta, trig) = euler_and_trig_from_quaternion(&self.attitude);
        let eta_dot = trig.euler_rate_matrix_inverse() * self.body_rate;
        (eta, eta_dot, trig)
    }

    /// Every component finite.
    pub fn is_finite(&self) -> bool {
        self.position.iter().all(|v| v.is_finite())
            && self.velocity.iter().all(|v| v.is_finite())
            && self.attitude.coords.iter().all(|v| v.is_finite())
            && self.body_rate.iter().all(|v| v.is_finite())
    }
}

/// The rigid-body state as a vector-space element for RK4 (the quaternion as a plain 4-vector;
/// it is renormalised once after the step). Shared by the ideal plant (S7) and the rotor plant
/// (S26), which adds its rotor speeds beside it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Flat {
    pub(crate) p: Vector3<f64>,
    pub(crate) v: Vector3<f64>,
    pub(crate) q: Quaternion<f64>,
    pub(crate) w: Vector3<f64>,
}

impl Flat {
    /// The flat form of a state.
    #[inline]
    pub(crate) fn from_state(state: &PlantState) -> Self {
        Self {
            p: state.position,
            v: state.velocity,
            q: *state.attitude.quaternion(),
            w: state.body_rate,
        }
    }

    /// An RK4 stage as a state, its attitude normalised.
    #[inline]
    pub(crate) fn stage_state(&self) -> PlantState {
        PlantState {
            position: self.p,
            velocity: self.v,
            attitude: UnitQuaternion::new_normalize(self.q),
            body_rate: self.w,
        }
    }

    /// The state after a step, q renormalised (once per step, here). A NaN quaternion stays NaN
    /// and is caught by the divergence check (S11).
    #[inline]
    pub(crate) fn into_state(self) -> PlantState {
        PlantState {
            position: self.p,
            velocity: self.v,
            attitude: UnitQuaternion::new_unchecked(self.q / self.q.norm()),
            body_rate: self.w,
        }
    }
}

/// The rigid-body right-hand side shared by (S7) and (S26): ṗ = v,
/// m_p v̇ = `force_w` − m_p g e3 + F_d, q̇ = ½ q ⊗ [0, ω], J_p ω̇ = `torque_b` − ω × J_p ω + τ_d,
/// with the applied force `force_w` [N, inertial] and torque `torque_b` [N·m, body].
#[inline(always)]
pub(crate) fn rigid_body_rates(
    params: &PlantParams,
    x: &Flat,
    force_w: &Vector3<f64>,
    torque_b: &Vector3<f64>,
    wrench: &Wrench,
) -> Flat {
    let m = params.mass();
    let acc = (force_w - m * params.gravity() * Vector3::z() + wrench.force_w) / m;
    let q_dot = x.q * Quaternion::from_imag(x.w) * 0.5;
    let j_w = params.inertia() * x.w;
    let w_dot = params.inertia_inverse() * (torque_b - x.w.cross(&j_w) + wrench.torque_b);
    Flat {
        p: x.v,
        v: acc,
        q: q_dot,
        w: w_dot,
    }
}

impl Add for Flat {
    type Output = Flat;
    #[inline]
    fn add(self, o: Flat) -> Flat {
        Flat {
            p: self.p + o.p,
            v: self.v + o.v,
            q: self.q + o.q,
            w: self.w + o.w,
        }
    }
}

impl Mul<f64> for Flat {
    type Output = Flat;
    #[inline]
    fn mul(self, s: f64) -> Flat {
        Flat {
            p: self.p * s,
            v: self.v * s,
            q: self.q * s,
            w: self.w * s,
        }
    }
}

/// The ideal plant's rigid body: parameters and the right-hand side of (S7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBody {
    params: PlantParams,
}

impl RigidBody {
    /// A plant with these parameters.
    pub fn new(params: PlantParams) -> Self {
        Self { params }
    }

    /// Its parameters.
    pub fn params(&self) -> &PlantParams {
        &self.params
    }

    /// (S7) at a flat state. R(q) e3 is computed as q e3 q* / ‖q‖², correct for the
    /// non-unit intermediate quaternions of the RK4 stages.
    #[inline(always)]
    fn derivative(&self, x: &Flat, input: &AppliedInput, wrench: &Wrench) -> Flat {
        let (w, i, j, k) = (x.q.w, x.q.i, x.q.j, x.q.k);
        let norm2 = w * w + i * i + j * j + k * k;
        let thrust_dir = Vector3::new(
            2.0 * (i * k + w * j),
            2.0 * (j * k - w * i),
            w * w - i * i - j * j + k * k,
        ) / norm2;
        rigid_body_rates(
            &self.params,
            x,
            &(input.thrust * thrust_dir),
            &input.torque_body,
            wrench,
        )
    }

    /// One RK4 step of length `h` \[s\] with the input and the wrench held (zero-order hold,
    /// docs/simulation.md §2 step 5), then q renormalised.
    #[inline(always)]
    pub fn step(
        &self,
        state: &PlantState,
        input: &AppliedInput,
        wrench: &Wrench,
        h: f64,
    ) -> PlantState {
        let held = HeldInput {
            plant: self,
            input,
            wrench,
        };
        rk4_step(&Flat::from_state(state), 0.0, h, held).into_state()
    }

    /// One RK4 step from time `t` \[s\] where the input and the wrench may depend on the stage
    /// time and state (`inputs(t_stage, state_stage)`, the stage attitude normalised). Used to
    /// apply a generalised torque continuously, τ_b = W(η)⁻ᵀ τ_η(t), when comparing with the
    /// design model; the simulator holds them constant ([`RigidBody::step`]).
    #[inline]
    pub fn step_with<F>(&self, state: &PlantState, t: f64, h: f64, inputs: F) -> PlantState
    where
        F: Fn(f64, &PlantState) -> (AppliedInput, Wrench),
    {
        let x = Flat::from_state(state);
        let y = rk4_step(&x, t, h, |ts, s: &Flat| {
            let (input, wrench) = inputs(ts, &s.stage_state());
            self.derivative(s, &input, &wrench)
        });
        y.into_state()
    }
}

/// (S7) with the input and the wrench held over the step ([`RigidBody::step`]): the same
/// operations as [`RigidBody::step_with`] with constant inputs, always inlined into the RK4 stages.
struct HeldInput<'a> {
    plant: &'a RigidBody,
    input: &'a AppliedInput,
    wrench: &'a Wrench,
}

impl Rates<Flat> for HeldInput<'_> {
    #[inline(always)]
    fn rates(&self, _t: f64, x: &Flat) -> Flat {
        self.plant.derivative(x, self.input, self.wrench)
    }
}
