//! Either plant behind one step interface, for the simulator: the `ideal` plant (S7–S9) or the
//! rotor plant (S24–S27).
//!
//! A run calls [`PlantModel::actuate`] at every inner (attitude) update with the controller's
//! request (U1, τηa) — the ideal actuator clamps it (S9), the rotor plant allocates it to
//! rotor-speed commands (S27) — holds the [`Actuation`] until the next update, and calls
//! [`PlantModel::step`] once per plant step with the wind and the disturbance wrench held over
//! the step. The [`Actuation`] and the [`VehicleState`] carry what the trace needs: the
//! achieved (U1, τ_b), rotor speeds and their commands, the allocation flags.

use super::actuator::{ActuatorLimits, AppliedInput, Saturation};
use super::allocation::Allocator;
use super::design::body_from_generalized_torque;
use super::disturbance::Wrench;
use super::kinematics::EulerTrig;
use super::plant::{Plant, PlantState};
use super::rotors::{RotorPlant, RotorState};
use nalgebra::{Vector3, Vector4};

/// `plant.kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum PlantKind {
    /// Thrust and body torque applied inside a box (S7–S9).
    #[default]
    Ideal,
    /// Four rotors with motors and aerodynamics (S24–S27).
    Rotors,
}

/// The rotor plant with the allocation that feeds it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorVehicle {
    /// The plant (S24–S26), with its own (perturbed) coefficients.
    pub plant: RotorPlant,
    /// The allocation (S27), from the nominal coefficients.
    pub allocator: Allocator,
}

/// One of the two plants. The rotor variant is the larger (its coefficients and A, A⁻¹); the
/// simulator holds one value for a whole run and never moves it in the loop, so it is not boxed
/// (a box would add an indirection to every plant step).
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PlantModel {
    /// The ideal plant and its actuator limits.
    Ideal {
        /// The plant (S7–S8).
        plant: Plant,
        /// The actuator (S9).
        actuator: ActuatorLimits,
    },
    /// The rotor plant and its allocation.
    Rotors(RotorVehicle),
}

/// The state of either plant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleState {
    /// p, v, q, ω.
    pub body: PlantState,
    /// Rotor speeds Ω_i \[rad/s\] (zero on the ideal plant).
    pub rotor_speeds: Vector4<f64>,
}

impl VehicleState {
    /// Every component finite.
    pub fn is_finite(&self) -> bool {
        self.body.is_finite() && self.rotor_speeds.iter().all(|v| v.is_finite())
    }
}

impl From<PlantState> for VehicleState {
    /// The body state with the rotors at rest (all the ideal plant needs).
    fn from(body: PlantState) -> Self {
        Self {
            body,
            rotor_speeds: Vector4::zeros(),
        }
    }
}

/// What the plant applies until the next inner update.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuation {
    /// The applied (ideal) or achieved A f (rotors) U1 \[N\] and τ_b [N·m], with the channels
    /// that differ from the request flagged (the controllers' anti-windup reads them).
    pub applied: AppliedInput,
    /// Rotor-speed commands Ω_cmd \[rad/s\] (zero on the ideal plant).
    pub rotor_speed_commands: Vector4<f64>,
    /// Some rotor thrust of the request was out of range (rotors only).
    pub rotor_saturated: bool,
    /// `prioritized` gave up yaw torque (rotors only).
    pub yaw_dropped: bool,
}

/// A channel of the achieved wrench counts as saturated when it differs from the request by
/// more than this, relative to 1 + |request|: far above the rounding of A A⁻¹ (~1e-15), far
/// below any allocation change that matters.
const ACHIEVED_TOLERANCE: f64 = 1e-9;

impl PlantModel {
    /// Which kind.
    pub fn kind(&self) -> PlantKind {
        match self {
            PlantModel::Ideal { .. } => PlantKind::Ideal,
            PlantModel::Rotors(_) => PlantKind::Rotors,
        }
    }

    /// The state to start from: `body` and, on the rotor plant, every rotor at the command
    /// that allocates `thrust` \[N\] with no torque (e.g. the nominal hover thrust m g).
    pub fn initial_state(&self, body: PlantState, thrust: f64) -> VehicleState {
        let rotor_speeds = match self {
            PlantModel::Ideal { .. } => Vector4::zeros(),
            PlantModel::Rotors(r) => r.plant.clip_commands(
                &r.allocator
                    .allocate(thrust, &Vector3::zeros())
                    .rotor_speed_commands,
            ),
        };
        VehicleState { body, rotor_speeds }
    }

    /// The controller's request U1 \[N\], τηa [N·m] at an inner update, with `trig` of this
    /// step's measured η: τ_b = W⁻ᵀ τηa (S6), then clamped (S9) or allocated (S27).
    pub fn actuate(&self, trig: &EulerTrig, thrust: f64, torque_eta: &Vector3<f64>) -> Actuation {
        match self {
            PlantModel::Ideal { actuator, .. } => Actuation {
                applied: actuator.apply(trig, thrust, torque_eta),
                rotor_speed_commands: Vector4::zeros(),
                rotor_saturated: false,
                yaw_dropped: false,
            },
            PlantModel::Rotors(r) => {
                let torque_body = body_from_generalized_torque(trig, torque_eta);
                let a = r.allocator.allocate(thrust, &torque_body);
                let differs = |achieved: f64, requested: f64| {
                    // A NaN difference counts as saturated.
                    let d = (achieved - requested).abs();
                    d.is_nan() || d > ACHIEVED_TOLERANCE * (1.0 + requested.abs())
                };
                Actuation {
                    applied: AppliedInput {
                        thrust: a.thrust,
                        torque_body: a.torque_body,
                        saturation: Saturation {
                            thrust: differs(a.thrust, thrust),
                            torque: std::array::from_fn(|i| {
                                differs(a.torque_body[i], torque_body[i])
                            }),
                        },
                    },
                    rotor_speed_commands: a.rotor_speed_commands,
                    rotor_saturated: a.saturated,
                    yaw_dropped: a.yaw_dropped,
                }
            }
        }
    }

    /// One plant step of `h` \[s\] with the actuation, the wind `wind_w` [m/s, inertial] and the
    /// disturbance wrench held (the ideal plant ignores the wind, S7).
    // `always`: the simulator's loop is instantiated inside this crate, where the inliner left
    // this step (and the RK4 stages below it) as calls; inlined, a campaign run is ~20 % faster
    // (bit-identical: inlining does not change the IEEE operations).
    #[inline(always)]
    pub fn step(
        &self,
        state: &VehicleState,
        actuation: &Actuation,
        wind_w: &Vector3<f64>,
        disturbance: &Wrench,
        h: f64,
    ) -> VehicleState {
        match self {
            PlantModel::Ideal { plant, .. } => VehicleState {
                body: plant.step(&state.body, &actuation.applied, disturbance, h),
                rotor_speeds: state.rotor_speeds,
            },
            PlantModel::Rotors(r) => {
                let next = r.plant.step(
                    &RotorState {
                        body: state.body,
                        rotor_speeds: state.rotor_speeds,
                    },
                    &actuation.rotor_speed_commands,
                    wind_w,
                    disturbance,
                    h,
                );
                VehicleState {
                    body: next.body,
                    rotor_speeds: next.rotor_speeds,
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::allocation::AllocationMode;
    use crate::model::presets::VehiclePreset;
    use crate::model::PlantParams;

    fn rotors(mode: AllocationMode) -> PlantModel {
        let p = VehiclePreset::Paper;
        let r = p.rotors();
        let body = PlantParams::nominal(&p.vehicle()).unwrap();
        PlantModel::Rotors(RotorVehicle {
            plant: RotorPlant::new(body, &r, 1.0, true).unwrap(),
            allocator: Allocator::from_rotors(&r, mode).unwrap(),
        })
    }

    #[test]
    fn both_kinds_step_like_their_plants() {
        let v = VehiclePreset::Paper.vehicle();
        let body = PlantParams::nominal(&v).unwrap();
        let ideal = PlantModel::Ideal {
            plant: Plant::new(body),
            actuator: ActuatorLimits::default(),
        };
        let eta = Vector3::new(0.1, -0.05, 0.3);
        let trig = EulerTrig::new(&eta);
        let s0 = PlantState::from_euler(Vector3::zeros(), Vector3::zeros(), eta, Vector3::zeros());
        let tau = Vector3::new(0.01, 0.02, -0.01);
        let a = ideal.actuate(&trig, 7.0, &tau);
        let s = ideal.initial_state(s0, v.hover_thrust());
        let next = ideal.step(
            &s,
            &a,
            &Vector3::new(9.0, 0.0, 0.0),
            &Wrench::default(),
            1e-3,
        );
        let direct = Plant::new(body).step(
            &s0,
            &ActuatorLimits::default().apply(&trig, 7.0, &tau),
            &Wrench::default(),
            1e-3,
        );
        assert_eq!(next.body, direct);
        assert_eq!(ideal.kind(), PlantKind::Ideal);

        let rotor = rotors(AllocationMode::Prioritized);
        let s = rotor.initial_state(s0, v.hover_thrust());
        let omega = (v.hover_thrust() / 4.0 / 2.2222e-6f64).sqrt();
        assert!((s.rotor_speeds - Vector4::repeat(omega)).amax() < 1e-9);
        let a = rotor.actuate(&trig, 7.0, &tau);
        // A feasible request is achieved (as a body torque W⁻ᵀ τηa), no flag raised.
        let tau_b = body_from_generalized_torque(&trig, &tau);
        assert!((a.applied.torque_body - tau_b).amax() < 1e-12);
        assert!(!a.applied.saturation.any() && !a.rotor_saturated);
        let next = rotor.step(&s, &a, &Vector3::zeros(), &Wrench::default(), 1e-3);
        assert!(next.rotor_speeds.iter().all(|w| *w > 0.0) && next.is_finite());
    }

    #[test]
    fn an_unreachable_yaw_request_is_flagged() {
        let rotor = rotors(AllocationMode::Prioritized);
        let trig = EulerTrig::new(&Vector3::zeros());
        let a = rotor.actuate(&trig, 7.0, &Vector3::new(0.0, 0.0, 1.0));
        assert!(a.rotor_saturated && a.yaw_dropped);
        assert_eq!(a.applied.saturation.torque, [false, false, true]);
        assert!(!a.applied.saturation.thrust);
    }
}
