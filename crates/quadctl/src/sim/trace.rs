//! The trace of a run (docs/simulation.md §3): row k holds the state measured at t_k, the
//! path at t_k, and the commands in force over [t_k, t_k+1).

use crate::control::ControlRow;
use crate::plant::PlantRow;
use crate::sensors::SensingRow;
use nalgebra::Vector3;

/// One row of the trace.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraceRow {
    /// Plant step index k.
    pub step: u64,
    /// t_k = k h [s].
    pub t: f64,
    /// Position p [m].
    pub position: Vector3<f64>,
    /// Velocity v [m/s].
    pub velocity: Vector3<f64>,
    /// Euler angles η [rad] (ψ in (−π, π]).
    pub eta: Vector3<f64>,
    /// Body rate ω [rad/s].
    pub body_rate: Vector3<f64>,
    /// Path position ξr(t_k) [m].
    pub position_ref: Vector3<f64>,
    /// Path velocity ξ̇r(t_k) [m/s].
    pub velocity_ref: Vector3<f64>,
    /// The attitude reference ηr the attitude loop tracks (filter output) [rad], ψ wrapped.
    pub eta_ref: Vector3<f64>,
    /// Commanded thrust U1 after the controller's clamp [N].
    pub thrust_cmd: f64,
    /// Commanded generalised torque τηa [N·m].
    pub torque_cmd: Vector3<f64>,
    /// Applied thrust [N].
    pub thrust: f64,
    /// Applied body torque τ_b [N·m].
    pub torque_body: Vector3<f64>,
    /// The position loop's attitude command ηc, before the filter [rad].
    pub eta_cmd: Vector3<f64>,
    /// The actuator clamped some channel over this step.
    pub actuator_saturated: bool,
    /// A position update happened at this row.
    pub position_update: bool,
    /// At this row's position update the controller clamped U1.
    pub thrust_limited: bool,
    /// At this row's position update the controller scaled ū to the tilt limit.
    pub tilt_limited: bool,
    /// The plant's part: rotor speeds, their commands and the wind (zero on the ideal plant).
    pub rotors: PlantRow,
    /// The controller's part: the reference's flat outputs, the commanded wrench and what the
    /// controller adds (filled only for a controller with its own columns, zero otherwise).
    pub control: ControlRow,
    /// The controller's view and the IMU's sample, where it is not the exact state.
    pub sensing: SensingRow,
}

impl TraceRow {
    /// Every number of the row finite.
    pub fn is_finite(&self) -> bool {
        let v = |x: &Vector3<f64>| x.iter().all(|c| c.is_finite());
        self.t.is_finite()
            && v(&self.position)
            && v(&self.velocity)
            && v(&self.eta)
            && v(&self.body_rate)
            && v(&self.position_ref)
            && v(&self.velocity_ref)
            && v(&self.eta_ref)
            && self.thrust_cmd.is_finite()
            && v(&self.torque_cmd)
            && self.thrust.is_finite()
            && v(&self.torque_body)
            && v(&self.eta_cmd)
    }

    /// Position error p − ξr [m].
    pub fn position_error(&self) -> Vector3<f64> {
        self.position - self.position_ref
    }

    /// Attitude error η − ηr [rad], yaw wrapped.
    pub fn attitude_error(&self) -> Vector3<f64> {
        crate::model::kinematics::attitude_error(&self.eta, &self.eta_ref)
    }
}

/// All rows of a run, k = 0 … N (fewer if it diverged).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trace {
    /// The rows in time order.
    pub rows: Vec<TraceRow>,
    /// The plant step h of the rows [s].
    pub plant_step: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every f64 field [`TraceRow::is_finite`] covers, as a mutable reference.
    fn fields(r: &mut TraceRow) -> Vec<&mut f64> {
        let mut out: Vec<&mut f64> = vec![&mut r.t, &mut r.thrust_cmd, &mut r.thrust];
        for v in [
            &mut r.position,
            &mut r.velocity,
            &mut r.eta,
            &mut r.body_rate,
            &mut r.position_ref,
            &mut r.velocity_ref,
            &mut r.eta_ref,
            &mut r.torque_cmd,
            &mut r.torque_body,
            &mut r.eta_cmd,
        ] {
            out.extend(v.iter_mut());
        }
        out
    }

    fn row(value: f64) -> TraceRow {
        let v = Vector3::repeat(value);
        TraceRow {
            step: 3,
            t: value,
            position: v,
            velocity: -v,
            eta: v,
            body_rate: -v,
            position_ref: v,
            velocity_ref: v,
            eta_ref: -v,
            thrust_cmd: value,
            torque_cmd: v,
            thrust: -value,
            torque_body: v,
            eta_cmd: v,
            actuator_saturated: false,
            position_update: false,
            thrust_limited: false,
            tilt_limited: false,
            rotors: PlantRow::default(),
            control: ControlRow::default(),
            sensing: SensingRow::default(),
        }
    }

    #[test]
    fn a_row_is_finite_unless_one_of_its_values_is_not() {
        // The largest finite values, their negatives and subnormals count as finite.
        for value in [0.0, -0.0, 1.5, f64::MAX, f64::MIN_POSITIVE / 4.0] {
            assert!(row(value).is_finite(), "{value}");
        }
        assert_eq!(fields(&mut row(1.0)).len(), 33);
        for i in 0..33 {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut r = row(f64::MAX);
                *fields(&mut r).swap_remove(i) = bad;
                assert!(!r.is_finite(), "field {i} = {bad}");
            }
        }
    }
}
