//! PX4's position and velocity loops and its thrust vector (S35–S36), in z-up frames and
//! newtons: position P → velocity PID (derivative on the filtered measurement, PX4's
//! anti-windup) → acceleration → thrust vector with the tilt limit and vertical priority.

use super::Px4Gains;
use crate::control::butterworth::LowPassDerivative;
use crate::error::ParamError;
use crate::signals::{Limit, Measurement, Reference};
use nalgebra::{Matrix3, UnitQuaternion, Vector2, Vector3};

/// The set-points of one position update.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PositionSetpoint {
    /// v_sp \[m/s\].
    pub velocity: Vector3<f64>,
    /// a_sp [m/s²].
    pub acceleration: Vector3<f64>,
    /// The thrust vector F \[N\] after the cut.
    pub thrust_vector: Vector3<f64>,
    /// U1 = ‖F‖ \[N\].
    pub thrust: f64,
    /// The attitude set-point q_d (from b3_sp and ψ_r).
    pub attitude: UnitQuaternion<f64>,
    /// U1 was clamped or cut to the thrust limits.
    pub thrust_limited: bool,
    /// b3_sp was tilted back to θ_max.
    pub tilt_limited: bool,
}

/// The position and velocity loops' state.
#[derive(Debug, Clone)]
pub struct Px4Position {
    gains: Px4Gains,
    mass: f64,
    gravity: f64,
    h: f64,
    derivative: LowPassDerivative,
    integral: Vector3<f64>,
    last: Option<PositionSetpoint>,
}

impl Px4Position {
    /// The loops of `gains` for a vehicle of `mass` \[kg\] under `gravity` [m/s²], run every
    /// `h` \[s\].
    ///
    /// # Errors
    /// A derivative cut-off or step not > 0.
    pub fn new(gains: Px4Gains, mass: f64, gravity: f64, h: f64) -> Result<Self, ParamError> {
        Ok(Self {
            derivative: LowPassDerivative::new(gains.vel_d_cutoff_hz, h)?,
            gains,
            mass,
            gravity,
            h,
            integral: Vector3::zeros(),
            last: None,
        })
    }

    /// Zeroes the integrator and the derivative filter.
    pub fn reset(&mut self) {
        self.derivative.reset();
        self.integral = Vector3::zeros();
        self.last = None;
    }

    /// I_v [m/s²].
    pub fn integral(&self) -> Vector3<f64> {
        self.integral
    }

    /// One update (S35–S36); `thrust_feedback` is the plant's signed thrust saturation.
    pub fn update(
        &mut self,
        m: &Measurement,
        r: &Reference,
        thrust_feedback: Limit,
    ) -> PositionSetpoint {
        let g = &self.gains;
        // (S35) position P, the position part first in the horizontal speed limit.
        let v_pos = -g.pos_p.component_mul(&(m.position - r.position));
        let xy = constrain_xy(v_pos.xy(), r.velocity.xy(), g.vel_max_xy);
        let vz = (v_pos.z + r.velocity.z).clamp(-g.vel_max_down, g.vel_max_up);
        let v_sp = Vector3::new(xy.x, xy.y, vz);
        let mut e_v = v_sp - m.velocity;
        let v_dot = self.derivative.update(&m.velocity);
        let a_sp = r.acceleration + g.vel_p.component_mul(&e_v) + self.integral
            - g.vel_d.component_mul(&v_dot);
        let (sp, z_limit) = self.thrust(a_sp, r.yaw);
        if g.anti_windup {
            // z: conditional integration, frozen while the thrust is at a limit in the
            // direction the error asks (own cut or the plant's clamp).
            let at_max = z_limit == Limit::Upper || thrust_feedback == Limit::Upper;
            let at_min = z_limit == Limit::Lower || thrust_feedback == Limit::Lower;
            if (at_max && e_v.z >= 0.0) || (at_min && e_v.z <= 0.0) {
                e_v.z = 0.0;
            }
            // x–y: tracking anti-windup (gain 2/K_vP,x) on the part of a_sp,xy not produced.
            let produced = sp.thrust_vector.xy() / self.mass;
            let asked = a_sp.xy();
            if asked.norm_squared() > produced.norm_squared() {
                let arw = 2.0 / g.vel_p.x;
                let d = (asked - produced) * arw;
                e_v.x -= d.x;
                e_v.y -= d.y;
            }
        }
        self.integral += g.vel_i.component_mul(&e_v) * self.h;
        self.integral.z = self.integral.z.clamp(-self.gravity, self.gravity);
        let sp = PositionSetpoint {
            velocity: v_sp,
            acceleration: a_sp,
            ..sp
        };
        self.last = Some(sp);
        sp
    }

    /// (S36): the thrust vector and attitude set-point of the acceleration `a_sp`, and which
    /// limit the vertical thrust met (`Upper`: cut, `Lower`: raised to T_min).
    fn thrust(&self, a_sp: Vector3<f64>, yaw: f64) -> (PositionSetpoint, Limit) {
        let g = &self.gains;
        let (m, grav) = (self.mass, self.gravity);
        // MPC_ACC_DECOUPLE: the horizontal acceleration tilts, the vertical part stays.
        let wanted = Vector3::new(a_sp.x, a_sp.y, grav).normalize();
        let (b3, tilt_limited) = limit_tilt(wanted, g.tilt_max);
        let mut collective = m * (grav + a_sp.z) / b3.z;
        let mut thrust_limited = false;
        let mut z_limit = Limit::Free;
        if collective < g.thrust_min {
            collective = g.thrust_min;
            thrust_limited = true;
            z_limit = Limit::Lower;
        }
        let mut f = b3 * collective;
        // Vertical priority with a horizontal reserve.
        let t_max = g.thrust_max;
        let xy_norm = f.xy().norm();
        let reserve = xy_norm.min(g.thrust_xy_margin * t_max);
        let z_max = (t_max * t_max - reserve * reserve).max(0.0).sqrt();
        if f.z > z_max {
            f.z = z_max;
            thrust_limited = true;
            z_limit = Limit::Upper;
        }
        let xy_max = (t_max * t_max - f.z * f.z).max(0.0).sqrt();
        if xy_norm > xy_max {
            let s = xy_max / xy_norm;
            f.x *= s;
            f.y *= s;
            thrust_limited = true;
        }
        // ‖F‖ ≤ T_max by construction; the min removes the round-off of the cut.
        let mut thrust = f.norm().min(t_max);
        if thrust < g.thrust_min {
            thrust = g.thrust_min;
            thrust_limited = true;
        }
        let b3_sp = if f.norm() > 0.0 {
            f / f.norm()
        } else {
            Vector3::z()
        };
        let sp = PositionSetpoint {
            velocity: Vector3::zeros(),
            acceleration: a_sp,
            thrust_vector: f,
            thrust,
            attitude: body_z_to_attitude(b3_sp, yaw),
            thrust_limited,
            tilt_limited,
        };
        (sp, z_limit)
    }
}

/// PX4 `constrainXY`: v0 + v1 limited to `max` with v0 (the position part) kept first.
pub fn constrain_xy(v0: Vector2<f64>, v1: Vector2<f64>, max: f64) -> Vector2<f64> {
    if (v0 + v1).norm() <= max {
        return v0 + v1;
    }
    if v0.norm() >= max {
        return v0 * (max / v0.norm());
    }
    if (v1 - v0).norm() < 1e-3 {
        return v0 * (max / v0.norm());
    }
    if v0.norm() < 1e-3 {
        return v1 * (max / v1.norm());
    }
    let u1 = v1 / v1.norm();
    let m = u1.dot(&v0);
    let c = v0.dot(&v0) - max * max;
    let s = -m + (m * m - c).sqrt();
    v0 + u1 * s
}

/// PX4 `limitTilt`: `b` tilted back to at most `tilt_max` \[rad\] from e3; whether it was.
pub fn limit_tilt(b: Vector3<f64>, tilt_max: f64) -> (Vector3<f64>, bool) {
    let e3 = Vector3::z();
    let angle = b.dot(&e3).clamp(-1.0, 1.0).acos();
    if angle <= tilt_max {
        return (b, false);
    }
    let mut rej = b - e3 * b.dot(&e3);
    if rej.norm_squared() < f64::EPSILON {
        rej = Vector3::x();
    }
    let rej = rej.normalize();
    (e3 * tilt_max.cos() + rej * tilt_max.sin(), true)
}

/// PX4 `bodyzToAttitude`: the attitude with thrust axis `z` and heading ψ (x ⊥ y_C).
pub fn body_z_to_attitude(z: Vector3<f64>, yaw: f64) -> UnitQuaternion<f64> {
    let z = if z.norm_squared() < f64::EPSILON {
        Vector3::z()
    } else {
        z.normalize()
    };
    let y_c = Vector3::new(-yaw.sin(), yaw.cos(), 0.0);
    let mut x = y_c.cross(&z);
    if z.z < 0.0 {
        x = -x;
    }
    if z.z.abs() < 1e-6 {
        x = Vector3::z();
    }
    let x = x.normalize();
    let y = z.cross(&x);
    UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(
        Matrix3::from_columns(&[x, y, z]),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constrain_xy_keeps_the_position_part_first() {
        let v = constrain_xy(Vector2::new(3.0, 0.0), Vector2::new(0.0, 10.0), 5.0);
        assert!(
            (v.norm() - 5.0).abs() < 1e-12 && (v.x - 3.0).abs() < 1e-12,
            "{v}"
        );
        let v = constrain_xy(Vector2::new(8.0, 0.0), Vector2::new(0.0, 1.0), 5.0);
        assert_eq!(v, Vector2::new(5.0, 0.0));
        let v = constrain_xy(Vector2::new(1.0, 0.0), Vector2::new(1.0, 0.0), 5.0);
        assert_eq!(v, Vector2::new(2.0, 0.0));
    }

    #[test]
    fn tilt_is_limited_towards_the_same_heading() {
        let b = Vector3::new(1.0, 1.0, 0.2).normalize();
        let (l, hit) = limit_tilt(b, 0.5);
        assert!(hit);
        assert!((l.z - 0.5f64.cos()).abs() < 1e-12 && (l.x - l.y).abs() < 1e-12);
        assert_eq!(limit_tilt(Vector3::z(), 0.5), (Vector3::z(), false));
    }

    #[test]
    fn the_attitude_setpoint_has_the_thrust_axis_and_heading_asked() {
        let z = Vector3::new(0.2, -0.1, 1.0).normalize();
        let q = body_z_to_attitude(z, 0.7);
        let r = q.to_rotation_matrix();
        assert!((r * Vector3::z() - z).norm() < 1e-12);
        // x_B ⊥ y_C: the heading of x_B is ψ.
        let x = r * Vector3::x();
        assert!(x.dot(&Vector3::new(-0.7f64.sin(), 0.7f64.cos(), 0.0)).abs() < 1e-12);
    }
}
