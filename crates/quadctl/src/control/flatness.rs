//! The attitude, body rate and angular acceleration that a path's flat outputs imply (S34):
//! the no-drag form of Faessler et al. 2018, as in Mellinger & Kumar 2011. A vehicle that flies
//! the path exactly has thrust direction z_B = (p̈_r + g e3)/‖p̈_r + g e3‖, its x axis ⊥ y_C,
//! and these body rates; the SE(3) law feeds them forward.

use crate::signals::Reference;
use nalgebra::{Matrix3, Vector3};

/// The reference frame of a path at one instant (S34).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlatAttitude {
    /// R_r = [x_B y_B z_B], body → inertial.
    pub rotation: Matrix3<f64>,
    /// Mass-normalised collective thrust c = ‖p̈_r + g e3‖ [m/s²].
    pub thrust_accel: f64,
    /// Body rate ω_r of R_r, in its own axes \[rad/s\].
    pub body_rate: Vector3<f64>,
    /// Body angular acceleration ω̇_r, in its own axes [rad/s²].
    pub body_acceleration: Vector3<f64>,
}

/// The flat attitude of `r` under gravity `g` [m/s²]; `None` where it is not defined (a
/// zero thrust, c = 0, or a thrust axis along y_C, ‖y_C × z_B‖ = 0).
pub fn flat_attitude(r: &Reference, g: f64) -> Option<FlatAttitude> {
    let force = r.acceleration + Vector3::new(0.0, 0.0, g);
    let c = force.norm();
    if !(c > 0.0 && c.is_finite()) {
        return None;
    }
    let z_b = force / c;
    let (s, co) = r.yaw.sin_cos();
    let x_c = Vector3::new(co, s, 0.0);
    let y_c = Vector3::new(-s, co, 0.0);
    let cross = y_c.cross(&z_b);
    let n = cross.norm();
    if n.is_nan() || n <= 0.0 {
        return None;
    }
    let x_b = cross / n;
    let y_b = z_b.cross(&x_b);
    let (j, sn) = (&r.jerk, &r.snap);
    let (psi_dot, psi_ddot) = (r.yaw_rate, r.yaw_acceleration);
    let c_dot = z_b.dot(j);
    let wx = -y_b.dot(j) / c;
    let wy = x_b.dot(j) / c;
    let wz = (psi_dot * x_c.dot(&x_b) + wy * y_c.dot(&z_b)) / n;
    let ax = -(y_b.dot(sn) + 2.0 * c_dot * wx - c * wy * wz) / c;
    let ay = (x_b.dot(sn) - 2.0 * c_dot * wy - c * wx * wz) / c;
    let az = (psi_ddot * x_c.dot(&x_b) + 2.0 * psi_dot * (wz * x_c.dot(&y_b) - wy * x_c.dot(&z_b))
        - wx * wy * y_c.dot(&y_b)
        - wx * wz * y_c.dot(&z_b)
        + ay * y_c.dot(&z_b))
        / n;
    Some(FlatAttitude {
        rotation: Matrix3::from_columns(&[x_b, y_b, z_b]),
        thrust_accel: c,
        body_rate: Vector3::new(wx, wy, wz),
        body_acceleration: Vector3::new(ax, ay, az),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A smooth 3-D reference with every derivative analytic: p = (a sin t, b sin 2t, c cos 3t),
    /// ψ = 0.3 sin(0.7 t) (so ψ̇, ψ̈ ≠ 0).
    fn reference(t: f64) -> Reference {
        let (a, b, c) = (2.0, 1.0, 0.5);
        let s = |k: f64, n: i32| -> f64 {
            // the n-th derivative of sin(k t)
            let phase = t * k + f64::from(n) * std::f64::consts::FRAC_PI_2;
            k.powi(n) * phase.sin()
        };
        let cs = |k: f64, n: i32| -> f64 {
            let phase = t * k + f64::from(n) * std::f64::consts::FRAC_PI_2;
            k.powi(n) * phase.cos()
        };
        let p = |n: i32| Vector3::new(a * s(1.0, n), b * s(2.0, n), c * cs(3.0, n));
        Reference {
            position: p(0),
            velocity: p(1),
            acceleration: p(2),
            jerk: p(3),
            snap: p(4),
            yaw: 0.3 * s(0.7, 0),
            yaw_rate: 0.3 * s(0.7, 1),
            yaw_acceleration: 0.3 * s(0.7, 2),
        }
    }

    fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
        Vector3::new(m[(2, 1)], m[(0, 2)], m[(1, 0)])
    }

    #[test]
    fn rates_and_accelerations_match_finite_differences_of_the_frame() {
        let g = 9.81;
        let dt = 1e-5;
        for t in [0.0, 0.4, 1.3, 2.9] {
            let at = |t| flat_attitude(&reference(t), g).unwrap();
            let f = at(t);
            // The thrust axis is the direction of p̈ + g e3 and x_B ⊥ y_C.
            let r = &f.rotation;
            assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-12);
            assert!((r.determinant() - 1.0).abs() < 1e-12);
            // Ṙ = R ω̂: ω = vee(Rᵀ Ṙ) by central differences.
            let r_dot = (at(t + dt).rotation - at(t - dt).rotation) / (2.0 * dt);
            let w = vee(&(r.transpose() * r_dot));
            assert!(
                (w - f.body_rate).norm() < 1e-7,
                "t {t}: {w} vs {}",
                f.body_rate
            );
            let w_dot = (at(t + dt).body_rate - at(t - dt).body_rate) / (2.0 * dt);
            assert!(
                (w_dot - f.body_acceleration).norm() < 1e-6,
                "t {t}: {w_dot} vs {}",
                f.body_acceleration
            );
            // The thrust: m c z_B = m (p̈ + g e3).
            let force = reference(t).acceleration + Vector3::new(0.0, 0.0, g);
            assert!((r.column(2) * f.thrust_accel - force).norm() < 1e-12);
        }
    }

    #[test]
    fn hover_has_no_rates_and_free_fall_is_undefined() {
        let f = flat_attitude(&Reference::hold(Vector3::new(1.0, 2.0, 3.0), 0.4), 9.81).unwrap();
        assert_eq!(f.body_rate, Vector3::zeros());
        assert!(
            (f.rotation.column(0) - Vector3::new(0.4f64.cos(), 0.4f64.sin(), 0.0)).norm() < 1e-15
        );
        let mut r = Reference::hold(Vector3::zeros(), 0.0);
        r.acceleration = Vector3::new(0.0, 0.0, -9.81);
        assert!(flat_attitude(&r, 9.81).is_none());
    }
}
