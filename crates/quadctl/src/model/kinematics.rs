//! Kinematics shared by the design model and the plant (docs/model.md §1, docs/simulation.md
//! "Euler angles and quaternions").
//!
//! | code | paper | meaning | unit |
//! | --- | --- | --- | --- |
//! | `eta` | η = [φ θ ψ]ᵀ | roll, pitch, yaw (Z-Y-X) | rad |
//! | `rotation(eta)` | R(η), paper (1) | body → inertial rotation (S1) | – |
//! | `euler_rate_matrix(eta)` | W(η), paper (3) | ω = W η̇ (S2) | – |
//! | `euler_rate_matrix_inverse(eta)` | W⁻¹ | η̇ = W⁻¹ ω (S2) | – |

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

/// Sines and cosines of φ and θ (and ψ), computed once and shared by every matrix of a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerTrig {
    /// sin φ
    pub s_phi: f64,
    /// cos φ
    pub c_phi: f64,
    /// sin θ
    pub s_theta: f64,
    /// cos θ
    pub c_theta: f64,
    /// sin ψ
    pub s_psi: f64,
    /// cos ψ
    pub c_psi: f64,
}

impl EulerTrig {
    /// Trigonometric values of `eta` = [φ, θ, ψ] \[rad\].
    #[inline]
    pub fn new(eta: &Vector3<f64>) -> Self {
        let (s_phi, c_phi) = eta[0].sin_cos();
        let (s_theta, c_theta) = eta[1].sin_cos();
        let (s_psi, c_psi) = eta[2].sin_cos();
        Self {
            s_phi,
            c_phi,
            s_theta,
            c_theta,
            s_psi,
            c_psi,
        }
    }

    /// The values of φ and θ only, for W, W⁻¹ and their derivatives, which do not depend on ψ.
    /// The ψ fields are NaN, so a misuse in [`EulerTrig::rotation`] shows at once.
    #[inline]
    pub fn roll_pitch(eta: &Vector3<f64>) -> Self {
        let (s_phi, c_phi) = eta[0].sin_cos();
        let (s_theta, c_theta) = eta[1].sin_cos();
        Self {
            s_phi,
            c_phi,
            s_theta,
            c_theta,
            s_psi: f64::NAN,
            c_psi: f64::NAN,
        }
    }

    /// R(η) = Rz(ψ) Ry(θ) Rx(φ), body → inertial (S1).
    #[inline]
    pub fn rotation(&self) -> Matrix3<f64> {
        let (sf, cf, st, ct, sp, cp) = (
            self.s_phi,
            self.c_phi,
            self.s_theta,
            self.c_theta,
            self.s_psi,
            self.c_psi,
        );
        Matrix3::new(
            cp * ct,
            cp * st * sf - sp * cf,
            cp * st * cf + sp * sf,
            sp * ct,
            sp * st * sf + cp * cf,
            sp * st * cf - cp * sf,
            -st,
            ct * sf,
            ct * cf,
        )
    }

    /// W(η): body rates from Euler rates, ω = W η̇ (S2).
    #[inline]
    pub fn euler_rate_matrix(&self) -> Matrix3<f64> {
        let (sf, cf, st, ct) = (self.s_phi, self.c_phi, self.s_theta, self.c_theta);
        Matrix3::new(1.0, 0.0, -st, 0.0, cf, sf * ct, 0.0, -sf, cf * ct)
    }

    /// W(η)⁻¹: Euler rates from body rates, η̇ = W⁻¹ ω (S2). Singular at cos θ = 0; the plant's
    /// validity set (S11) keeps |θ| < π/2 − 0.05 rad.
    #[inline]
    pub fn euler_rate_matrix_inverse(&self) -> Matrix3<f64> {
        let (sf, cf, st, ct) = (self.s_phi, self.c_phi, self.s_theta, self.c_theta);
        let tt = st / ct;
        Matrix3::new(1.0, sf * tt, cf * tt, 0.0, cf, -sf, 0.0, sf / ct, cf / ct)
    }

    /// ∂W/∂φ (W does not depend on ψ). Used by the Christoffel factorisation.
    #[inline]
    pub fn d_euler_rate_matrix_d_phi(&self) -> Matrix3<f64> {
        let (sf, cf, ct) = (self.s_phi, self.c_phi, self.c_theta);
        Matrix3::new(0.0, 0.0, 0.0, 0.0, -sf, cf * ct, 0.0, -cf, -sf * ct)
    }

    /// ∂W/∂θ.
    #[inline]
    pub fn d_euler_rate_matrix_d_theta(&self) -> Matrix3<f64> {
        let (sf, cf, st, ct) = (self.s_phi, self.c_phi, self.s_theta, self.c_theta);
        Matrix3::new(0.0, 0.0, -ct, 0.0, 0.0, -sf * st, 0.0, 0.0, -cf * st)
    }
}

/// R(η) of (S1). Convenience over [`EulerTrig::rotation`].
pub fn rotation(eta: &Vector3<f64>) -> Matrix3<f64> {
    EulerTrig::new(eta).rotation()
}

/// W(η) of (S2).
pub fn euler_rate_matrix(eta: &Vector3<f64>) -> Matrix3<f64> {
    EulerTrig::new(eta).euler_rate_matrix()
}

/// W(η)⁻¹ of (S2).
pub fn euler_rate_matrix_inverse(eta: &Vector3<f64>) -> Matrix3<f64> {
    EulerTrig::new(eta).euler_rate_matrix_inverse()
}

/// Wraps an angle to (−π, π] \[rad\] (−π maps to +π). NaN stays NaN.
#[inline]
pub fn wrap_angle(angle: f64) -> f64 {
    use std::f64::consts::PI;
    // Fast path: most angles are already in range (and `%` is a libm call).
    if angle > -PI && angle <= PI {
        return angle;
    }
    let mut a = angle % (2.0 * PI); // in (−2π, 2π), sign of `angle`
    if a > PI {
        a -= 2.0 * PI;
    } else if a <= -PI {
        a += 2.0 * PI;
    }
    a
}

/// e = η − ηr \[rad\] with the yaw error wrapped to (−π, π].
#[inline]
pub fn attitude_error(eta: &Vector3<f64>, reference: &Vector3<f64>) -> Vector3<f64> {
    let mut e = eta - reference;
    e[2] = wrap_angle(e[2]);
    e
}

/// Euler angles [φ, θ, ψ] \[rad\] of a unit quaternion (body → inertial) by the formulas of
/// docs/simulation.md, φ = atan2(R32, R33), θ = asin(clamp(−R31, −1, 1)), ψ = atan2(R21, R11) mapped
/// to (−π, π], on the five entries of R(q) that they need.
pub fn euler_from_quaternion(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    euler_from_entries(
        1.0 - 2.0 * (y * y + z * z),
        2.0 * (x * y + w * z),
        2.0 * (x * z - w * y),
        2.0 * (y * z + w * x),
        1.0 - 2.0 * (x * x + y * y),
    )
}

/// Euler angles of a unit quaternion and their sines and cosines, read off the same entries of
/// R(q): cθ = √(R32² + R33²) ≥ 0, sθ = −R31, sφ = R32/cθ, cφ = R33/cθ, sψ = R21/cθ, cψ = R11/cθ.
/// Equal to `EulerTrig::new(&euler_from_quaternion(q))` to rounding, without six more
/// trigonometric calls; used by the simulator's measurement. For |θ| → π/2 (cθ → 0) the
/// quotients lose accuracy, which the plant's validity set (|θ| < π/2 − 0.05) keeps away.
pub fn euler_and_trig_from_quaternion(q: &UnitQuaternion<f64>) -> (Vector3<f64>, EulerTrig) {
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    let r11 = 1.0 - 2.0 * (y * y + z * z);
    let r21 = 2.0 * (x * y + w * z);
    let r31 = 2.0 * (x * z - w * y);
    let r32 = 2.0 * (y * z + w * x);
    let r33 = 1.0 - 2.0 * (x * x + y * y);
    let eta = euler_from_entries(r11, r21, r31, r32, r33);
    let c_theta = (r32 * r32 + r33 * r33).sqrt();
    let trig = EulerTrig {
        s_phi: r32 / c_theta,
        c_phi: r33 / c_theta,
        s_theta: (-r31).clamp(-1.0, 1.0),
        c_theta,
        s_psi: r21 / c_theta,
        c_psi: r11 / c_theta,
    };
    (eta, trig)
}

/// Euler angles [φ, θ, ψ] \[rad\] of a rotation matrix (body → inertial), by the formulas of
/// [`euler_from_quaternion`] on its entries (the set-points of the SE(3) and PX4 laws).
pub fn euler_from_rotation(r: &Matrix3<f64>) -> Vector3<f64> {
    euler_from_entries(r[(0, 0)], r[(1, 0)], r[(2, 0)], r[(2, 1)], r[(2, 2)])
}

fn euler_from_entries(r11: f64, r21: f64, r31: f64, r32: f64, r33: f64) -> Vector3<f64> {
    let phi = r32.atan2(r33);
    // `clamp` keeps a NaN a NaN (f64::clamp propagates it), so a broken state stays visible.
    let theta = (-r31).clamp(-1.0, 1.0).asin();
    let mut psi = r21.atan2(r11);
    if psi <= -std::f64::consts::PI {
        psi = std::f64::consts::PI;
    }
    Vector3::new(phi, theta, psi)
}

/// q = q_z(ψ) ⊗ q_y(θ) ⊗ q_x(φ) (docs/simulation.md), consistent with (S1).
pub fn quaternion_from_euler(eta: &Vector3<f64>) -> UnitQuaternion<f64> {
    let (sf, cf) = (0.5 * eta[0]).sin_cos();
    let (st, ct) = (0.5 * eta[1]).sin_cos();
    let (sp, cp) = (0.5 * eta[2]).sin_cos();
    // Product of the three elementary half-angle quaternions, expanded.
    UnitQuaternion::new_unchecked(Quaternion::new(
        cp * ct * cf + sp * st * sf,
        cp * ct * sf - sp * st * cf,
        cp * st * cf + sp * ct * sf,
        sp * ct * cf - cp * st * sf,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use std::f64::consts::PI;

    #[test]
    fn wrap_angle_maps_into_half_open_interval() {
        assert_relative_eq!(wrap_angle(PI), PI);
        assert_relative_eq!(wrap_angle(-PI), PI);
        assert_relative_eq!(wrap_angle(3.0 * PI / 2.0), -PI / 2.0, epsilon = 1e-15);
        assert_relative_eq!(wrap_angle(-7.0), -7.0 + 2.0 * PI, epsilon = 1e-15);
        assert_relative_eq!(wrap_angle(0.25), 0.25);
        assert!(wrap_angle(f64::NAN).is_nan());
    }

    #[test]
    fn quaternion_matches_elementary_product_and_rotation() {
        let eta = Vector3::new(0.3, -0.4, 2.5);
        let q = quaternion_from_euler(&eta);
        let qz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), eta[2]);
        let qy = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), eta[1]);
        let qx = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), eta[0]);
        let product = qz * qy * qx;
        assert_relative_eq!(q.coords, product.coords, epsilon = 1e-15);
        assert_relative_eq!(
            *q.to_rotation_matrix().matrix(),
            rotation(&eta),
            epsilon = 1e-15
        );
        assert_relative_eq!(euler_from_quaternion(&q), eta, epsilon = 1e-14);
    }

    #[test]
    fn trig_from_quaternion_equals_trig_of_its_angles() {
        for eta in [
            Vector3::new(0.3, -0.4, 2.5),
            Vector3::new(-1.2, 1.4, -3.0),
            Vector3::new(0.0, 0.0, 0.0),
        ] {
            let (angles, t) = euler_and_trig_from_quaternion(&quaternion_from_euler(&eta));
            let r = EulerTrig::new(&eta);
            assert_relative_eq!(angles, eta, epsilon = 1e-14);
            for (a, b) in [
                (t.s_phi, r.s_phi),
                (t.c_phi, r.c_phi),
                (t.s_theta, r.s_theta),
                (t.c_theta, r.c_theta),
                (t.s_psi, r.s_psi),
                (t.c_psi, r.c_psi),
            ] {
                assert!((a - b).abs() < 1e-14, "{a} vs {b}");
            }
        }
    }

    #[test]
    fn w_inverse_is_inverse_and_derivatives_match_finite_differences() {
        let eta = Vector3::new(-0.7, 0.9, 1.1);
        let t = EulerTrig::new(&eta);
        assert_relative_eq!(
            t.euler_rate_matrix() * t.euler_rate_matrix_inverse(),
            Matrix3::identity(),
            epsilon = 1e-14
        );
        let d = 1e-6;
        let fd = |i: usize| {
            let mut p = eta;
            let mut m = eta;
            p[i] += d;
            m[i] -= d;
            (euler_rate_matrix(&p) - euler_rate_matrix(&m)) / (2.0 * d)
        };
        assert_relative_eq!(t.d_euler_rate_matrix_d_phi(), fd(0), epsilon = 1e-9);
        assert_relative_eq!(t.d_euler_rate_matrix_d_theta(), fd(1), epsilon = 1e-9);
        assert_relative_eq!(fd(2), Matrix3::zeros(), epsilon = 1e-12);
    }
}
