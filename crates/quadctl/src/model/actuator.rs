//! The `ideal` actuator (S9): generalised torques to body torques, then clamps; held between
//! inner updates by the simulator (zero-order hold).
//!
//! | code | paper / spec | meaning | unit |
//! | --- | --- | --- | --- |
//! | `thrust` | U1 | collective thrust | N |
//! | `torque_eta` | τ_ηa | commanded generalised torque | N·m |
//! | `torque_body` | τ_b = W⁻ᵀ τ_ηa, clamped | applied body torque | N·m |

use super::design::body_from_generalized_torque;
use super::kinematics::EulerTrig;
use crate::error::{check, ConfigError, Rule};
use nalgebra::Vector3;

/// Limits of the `ideal` actuator. Valid by construction ([`ActuatorLimits::new`]): finite
/// thrust bounds with U1,min < U1,max, torque bounds finite and > 0, so the clamps of (S9)
/// never meet an empty or NaN interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorLimits {
    /// Lowest thrust U1 \[N\].
    thrust_min: f64,
    /// Highest thrust U1 \[N\].
    thrust_max: f64,
    /// |τ_b,i| ≤ torque_max\[i\] [N·m], body axes.
    torque_max: Vector3<f64>,
}

impl Default for ActuatorLimits {
    /// U1 ∈ [0, 20] N, |τ_b,i| ≤ 2 N·m (S9).
    fn default() -> Self {
        Self {
            thrust_min: 0.0,
            thrust_max: 20.0,
            torque_max: Vector3::new(2.0, 2.0, 2.0),
        }
    }
}

/// Which channels a clamp changed.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Saturation {
    /// The thrust was clamped.
    pub thrust: bool,
    /// Body torque i was clamped.
    pub torque: [bool; 3],
}

impl Saturation {
    /// Any channel clamped.
    pub fn any(&self) -> bool {
        self.thrust || self.torque.iter().any(|&t| t)
    }
}

/// What the actuator applies to the plant over one hold interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AppliedInput {
    /// Applied thrust U1 \[N\].
    pub thrust: f64,
    /// Applied body torque τ_b [N·m].
    pub torque_body: Vector3<f64>,
    /// The clamps that were active.
    pub saturation: Saturation,
}

impl AppliedInput {
    /// No thrust, no torque.
    pub fn zero() -> Self {
        Self {
            thrust: 0.0,
            torque_body: Vector3::zeros(),
            saturation: Saturation::default(),
        }
    }
}

impl ActuatorLimits {
    /// The limits U1 ∈ \[thrust_min, thrust_max\] \[N\] and |τ_b,i| ≤ torque_max\[i\] [N·m]
    /// (keys of the `[plant]` table).
    ///
    /// # Errors
    /// A [`ConfigError`] at `plant.thrust_min_n` / `plant.thrust_max_n` for a non-finite bound
    /// or U1,min ≥ U1,max, at `plant.torque_max_n_m[i]` for a bound that is not finite and > 0.
    pub fn new(
        thrust_min: f64,
        thrust_max: f64,
        torque_max: Vector3<f64>,
    ) -> Result<Self, ConfigError> {
        check::finite("plant.thrust_min_n", thrust_min)?;
        check::finite("plant.thrust_max_n", thrust_max)?;
        if thrust_min >= thrust_max {
            return Err(ConfigError::new(
                "plant.thrust_min_n",
                Rule::Other(format!(
                    "must be < plant.thrust_max_n = {thrust_max}, got {thrust_min}"
                )),
            ));
        }
        check::positive_all("plant.torque_max_n_m", torque_max.as_slice())?;
        Ok(Self {
            thrust_min,
            thrust_max,
            torque_max,
        })
    }

    /// Lowest thrust U1 \[N\].
    #[inline]
    pub fn thrust_min(&self) -> f64 {
        self.thrust_min
    }

    /// Highest thrust U1 \[N\].
    #[inline]
    pub fn thrust_max(&self) -> f64 {
        self.thrust_max
    }

    /// Body torque bounds [N·m]: |τ_b,i| ≤ torque_max\[i\].
    #[inline]
    pub fn torque_max(&self) -> Vector3<f64> {
        self.torque_max
    }

    /// (S9): τ_b,cmd = W(η)⁻ᵀ τ_ηa, then U1 and each τ_b,i clamped ([`ActuatorLimits::apply_body`]).
    /// `trig` is of the measured η of this step.
    pub fn apply(&self, trig: &EulerTrig, thrust: f64, torque_eta: &Vector3<f64>) -> AppliedInput {
        self.apply_body(thrust, &body_from_generalized_torque(trig, torque_eta))
    }

    /// (S9) for a body torque: U1 \[N\] and each τ_b,i \[N·m\] clamped. A non-finite command is
    /// applied as NaN, never as a limit value (`f64::clamp` keeps NaN but would turn ±∞ into a
    /// limit), so it reaches the simulator's non-finite check.
    pub fn apply_body(&self, thrust: f64, torque_body: &Vector3<f64>) -> AppliedInput {
        let finite_or_nan = |v: f64| if v.is_finite() { v } else { f64::NAN };
        let thrust = finite_or_nan(thrust);
        let torque_cmd = torque_body.map(finite_or_nan);
        let mut saturation = Saturation {
            thrust: thrust < self.thrust_min || thrust > self.thrust_max,
            torque: [false; 3],
        };
        let mut torque_body = torque_cmd;
        for i in 0..3 {
            let limit = self.torque_max[i];
            saturation.torque[i] = torque_cmd[i].abs() > limit;
            torque_body[i] = torque_cmd[i].clamp(-limit, limit);
        }
        AppliedInput {
            thrust: thrust.clamp(self.thrust_min, self.thrust_max),
            torque_body,
            saturation,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clamps_are_honoured_and_flagged() {
        let limits = ActuatorLimits::default();
        let trig = EulerTrig::new(&Vector3::zeros());
        let a = limits.apply(&trig, 25.0, &Vector3::new(3.0, -0.5, -4.0));
        assert_eq!(a.thrust, 20.0);
        assert_eq!(a.torque_body, Vector3::new(2.0, -0.5, -2.0));
        assert_eq!(
            a.saturation,
            Saturation {
                thrust: true,
                torque: [true, false, true]
            }
        );
        let b = limits.apply(&trig, -1.0, &Vector3::new(0.1, 0.2, 0.3));
        assert_eq!(b.thrust, 0.0);
        assert!(b.saturation.thrust && !b.saturation.torque.iter().any(|&t| t));
    }

    #[test]
    fn maps_generalised_to_body_torque_with_w_inverse_transpose() {
        let eta = Vector3::new(0.3, -0.2, 1.0);
        let trig = EulerTrig::new(&eta);
        let tau_eta = Vector3::new(0.1, -0.2, 0.05);
        let a = ActuatorLimits::default().apply(&trig, 7.0, &tau_eta);
        // Power balance (S6): τ_ηᵀ η̇ = τ_bᵀ ω for every η̇, with ω = W η̇.
        let eta_dot = Vector3::new(0.7, -1.1, 0.4);
        let omega = trig.euler_rate_matrix() * eta_dot;
        assert!((tau_eta.dot(&eta_dot) - a.torque_body.dot(&omega)).abs() < 1e-15);
    }

    #[test]
    fn nan_command_is_not_turned_into_a_number() {
        let a = ActuatorLimits::default().apply(
            &EulerTrig::new(&Vector3::zeros()),
            f64::NAN,
            &Vector3::new(f64::NAN, 0.0, 0.0),
        );
        assert!(a.thrust.is_nan() && a.torque_body[0].is_nan());
    }
}
