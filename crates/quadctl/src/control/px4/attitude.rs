//! PX4's attitude loop (S37, `AttitudeControl::update`): the reduced attitude first (the
//! shortest rotation taking the current thrust axis to the set-point's), then the full
//! set-point mixed in with the yaw weight; body-rate set-point from the quaternion error, the
//! yaw-rate feed-forward in body axes, and the rate limits.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// The attitude loop's gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttitudeGains {
    /// K_att (roll, pitch, yaw) \[s⁻¹\], before the yaw weight divides the yaw gain.
    pub p: Vector3<f64>,
    /// w_ψ in (0, 1].
    pub yaw_weight: f64,
    /// Rate limits \[rad/s\].
    pub rate_max: Vector3<f64>,
}

/// ω_sp \[rad/s\] for attitude `q` (B → I), set-point `q_d` and yaw-rate feed-forward `yaw_rate`
/// \[rad/s\] about the inertial z (S37).
pub fn rate_setpoint(
    g: &AttitudeGains,
    q: &UnitQuaternion<f64>,
    q_d: &UnitQuaternion<f64>,
    yaw_rate: f64,
) -> Vector3<f64> {
    let e_z = q * Vector3::z();
    let e_z_d = q_d * Vector3::z();
    // The reduced target: the shortest (inertial-frame) rotation e_z → e_z_d applied to q.
    let q_red = match UnitQuaternion::rotation_between(&e_z, &e_z_d) {
        Some(r) if r.i.abs() <= 1.0 - 1e-5 && r.j.abs() <= 1.0 - 1e-5 => r * q,
        _ => *q_d,
    };
    // Mix the full set-point in with the yaw weight.
    let mut mix = (q_red.inverse() * q_d).into_inner();
    if mix.w < 0.0 {
        mix = -mix;
    }
    let w = mix.w.clamp(-1.0, 1.0);
    let z = mix.k.clamp(-1.0, 1.0);
    let yaw_part = Quaternion::new(
        (g.yaw_weight * w.acos()).cos(),
        0.0,
        0.0,
        (g.yaw_weight * z.asin()).sin(),
    );
    // As PX4 writes it: the yaw factor is not renormalised (it is unit when q_mix is a pure
    // yaw, and within round-off of it otherwise).
    let q_target = q_red.into_inner() * yaw_part;
    let q_inv = q.inverse();
    let mut e = q_inv.into_inner() * q_target;
    if e.w < 0.0 {
        e = -e;
    }
    let eq = Vector3::new(e.i, e.j, e.k) * 2.0;
    let k = Vector3::new(g.p.x, g.p.y, g.p.z / g.yaw_weight);
    let feedforward = q_inv * Vector3::z() * yaw_rate;
    let rate = k.component_mul(&eq) + feedforward;
    Vector3::new(
        rate.x.clamp(-g.rate_max.x, g.rate_max.x),
        rate.y.clamp(-g.rate_max.y, g.rate_max.y),
        rate.z.clamp(-g.rate_max.z, g.rate_max.z),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gains() -> AttitudeGains {
        AttitudeGains {
            p: Vector3::new(4.0, 4.0, 2.8),
            yaw_weight: 0.4,
            rate_max: Vector3::new(3.84, 3.84, 3.49),
        }
    }

    #[test]
    fn a_small_roll_error_gives_k_times_the_angle() {
        let q = UnitQuaternion::identity();
        let q_d = UnitQuaternion::from_euler_angles(0.01, 0.0, 0.0);
        let w = rate_setpoint(&gains(), &q, &q_d, 0.0);
        assert!((w.x - 4.0 * 0.01).abs() < 1e-6, "{w}");
        assert!(w.y.abs() < 1e-9 && w.z.abs() < 1e-9);
    }

    #[test]
    fn a_pure_yaw_error_is_weighted_and_the_gain_restores_it() {
        // With only a yaw error the reduced attitude is q itself, the mix applies w_ψ ψ_e
        // and K_z/w_ψ undoes the weight: ω_z ≈ 2.8 ψ_e for small ψ_e.
        let q = UnitQuaternion::identity();
        let q_d = UnitQuaternion::from_euler_angles(0.0, 0.0, 0.02);
        let w = rate_setpoint(&gains(), &q, &q_d, 0.0);
        assert!((w.z - 2.8 * 0.02).abs() < 1e-5, "{w}");
        // Large errors hit the rate limit; the yaw-rate feed-forward adds in body axes.
        let w = rate_setpoint(
            &gains(),
            &q,
            &UnitQuaternion::from_euler_angles(1.2, 0.0, 0.0),
            0.0,
        );
        assert_eq!(w.x, 3.84);
        let w = rate_setpoint(&gains(), &q, &q, 0.5);
        assert!((w.z - 0.5).abs() < 1e-12);
    }
}
