//! The sensing stage's part of a trace row (docs/sensing.md §5): the controller's view of the
//! state and the IMU's latest sample, written as columns after the plant's when the controller
//! does not see the exact state.

use crate::signals::Measurement;
use nalgebra::{UnitQuaternion, Vector3};

/// The columns of [`SensingRow`], in order.
pub const SENSING_COLUMN_NAMES: [&str; 18] = [
    "x_est_m",
    "y_est_m",
    "z_est_m",
    "vx_est_m_s",
    "vy_est_m_s",
    "vz_est_m_s",
    "phi_est_rad",
    "theta_est_rad",
    "psi_est_rad",
    "p_est_rad_s",
    "q_est_rad_s",
    "r_est_rad_s",
    "gyro_x_rad_s",
    "gyro_y_rad_s",
    "gyro_z_rad_s",
    "acc_x_m_s2",
    "acc_y_m_s2",
    "acc_z_m_s2",
];

/// The angle of the rotation a⁻¹ b \[rad\], 2 asin(s) with s = ‖(a⁻¹ b)_xyz‖: for s < 1e-3 by
/// its series 2s + s³/3 (relative error below 1e-13), otherwise by atan2.
#[inline]
pub fn rotation_angle(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    let d = a.inverse() * b;
    let s2 = d.i * d.i + d.j * d.j + d.k * d.k;
    if s2 < 1e-6 {
        let s = s2.sqrt();
        2.0 * s + s * s2 / 3.0
    } else {
        2.0 * s2.sqrt().atan2(d.w.abs())
    }
}

/// What the controller was handed at a row, and the error of its attitude.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SensingRow {
    /// The row is of a run whose controller does not see the exact state.
    pub sensed: bool,
    /// Position \[m\].
    pub position: Vector3<f64>,
    /// Velocity \[m/s\].
    pub velocity: Vector3<f64>,
    /// Euler angles η \[rad\].
    pub eta: Vector3<f64>,
    /// Body rate \[rad/s\].
    pub body_rate: Vector3<f64>,
    /// The latest gyro sample \[rad/s\] (NaN without an IMU).
    pub gyro: Vector3<f64>,
    /// The latest specific-force sample \[m/s²\] (NaN without an IMU).
    pub accel: Vector3<f64>,
    /// The angle of the rotation between the controller's attitude and the true one \[rad\].
    pub attitude_error: f64,
}

impl SensingRow {
    /// The row of the measurement `m` handed to the controller when the true state is `exact`.
    #[inline]
    pub fn of(m: &Measurement, exact: &Measurement) -> Self {
        let nan = Vector3::repeat(f64::NAN);
        let (gyro, accel) = m
            .imu
            .map_or((nan, nan), |s| (s.angular_rate, s.specific_force));
        Self {
            sensed: true,
            position: m.position,
            velocity: m.velocity,
            eta: m.eta,
            body_rate: m.body_rate,
            gyro,
            accel,
            attitude_error: rotation_angle(&m.attitude, &exact.attitude),
        }
    }

    /// Writes its [`SENSING_COLUMN_NAMES`] values into `out` (18 entries).
    pub fn fill(&self, out: &mut [f64]) {
        let vectors = [
            &self.position,
            &self.velocity,
            &self.eta,
            &self.body_rate,
            &self.gyro,
            &self.accel,
        ];
        for (chunk, v) in out.chunks_mut(3).zip(vectors) {
            chunk.copy_from_slice(v.as_slice());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rotation_angle_is_that_of_the_relative_rotation() {
        let a = UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3);
        for angle in [0.0, 1e-6, 5e-4, 0.02, 1.0, 3.0] {
            let axis = nalgebra::Unit::new_normalize(Vector3::new(1.0, 2.0, -0.5));
            let b = a * UnitQuaternion::from_axis_angle(&axis, angle);
            let got = rotation_angle(&a, &b);
            assert!(
                (got - angle).abs() <= 1e-13 * angle.max(1e-3),
                "{angle}: {got}"
            );
        }
    }
}
