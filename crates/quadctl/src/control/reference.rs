//! The trajectory generator: the virtual reference vehicle of paper (32) (docs/control.md §1).
//!
//! The virtual vehicle has the design model, no disturbance and a stabilised attitude, so the
//! inputs that make it fly the path are (S12)
//!
//! ```text
//! U1r = m (z̈r + g),   uxr = m ẍr / U1r,   uyr = m ÿr / U1r                       ("paper")
//! U1r = m ‖[ẍr, ÿr, z̈r + g]‖, uxr, uyr as above with this U1r                   ("exact")
//! ```
//!
//! | code | paper | meaning | unit |
//! | --- | --- | --- | --- |
//! | `thrust` | U1r | reference thrust | N |
//! | `ux`, `uy` | uxr, uyr | reference virtual inputs (ẍ = ux U1/m) | – |

use crate::model::VehicleParams;
use crate::signals::Reference;

/// `controller.esspc.reference_thrust`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ReferenceThrust {
    /// U1r = m (z̈r + g) (paper (32)).
    #[default]
    Paper,
    /// U1r = m ‖[ẍr, ÿr, z̈r + g]‖.
    Exact,
}
crate::error::word_enum!(ReferenceThrust {
    Paper = "paper",
    Exact = "exact",
});

/// The virtual vehicle's inputs at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceInputs {
    /// U1r \[N\].
    pub thrust: f64,
    /// uxr [–].
    pub ux: f64,
    /// uyr [–].
    pub uy: f64,
}

/// Smallest reference thrust used as a divisor, as a fraction of m g. A path that asks for
/// near free fall (z̈r ≈ −g) would otherwise divide by ≈ 0; below this floor the virtual inputs
/// are computed with the floor instead (they are then tilt-limited anyway, S19).
pub const THRUST_DIVISOR_FLOOR: f64 = 0.1;

/// (S12) for the path sample `r` and the design vehicle.
pub fn reference_inputs(
    r: &Reference,
    vehicle: &VehicleParams,
    mode: ReferenceThrust,
) -> ReferenceInputs {
    let m = vehicle.mass();
    let acc = r.acceleration;
    let thrust = match mode {
        ReferenceThrust::Paper => m * (acc.z + vehicle.gravity()),
        ReferenceThrust::Exact => {
            m * (acc.x * acc.x + acc.y * acc.y + (acc.z + vehicle.gravity()).powi(2)).sqrt()
        }
    };
    let divisor = thrust.max(THRUST_DIVISOR_FLOOR * m * vehicle.gravity());
    ReferenceInputs {
        thrust,
        ux: m * acc.x / divisor,
        uy: m * acc.y / divisor,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    fn sample(acc: Vector3<f64>) -> Reference {
        Reference {
            acceleration: acc,
            ..Reference::hold(Vector3::zeros(), 0.0)
        }
    }

    #[test]
    fn hover_reference_is_m_g_and_level() {
        let v = VehicleParams::paper();
        let r = reference_inputs(&sample(Vector3::zeros()), &v, ReferenceThrust::Paper);
        assert_eq!(r.thrust, 0.74 * 9.81);
        assert_eq!((r.ux, r.uy), (0.0, 0.0));
    }

    #[test]
    fn virtual_vehicle_with_reference_inputs_reproduces_the_acceleration() {
        // Design model (S3) with ū = (ux, uy) and cθcφ = √(1 − ‖ū‖²): ẍ = ux U1/m,
        // z̈ = cθcφ U1/m − g. "exact" reproduces the acceleration exactly; "paper" to O(tilt²):
        // here (g + z̈r)(1 − √(1 − ‖ū‖²)) ≈ ½ · 10.3 · 0.0013 = 6.6e-3 m/s² in z.
        let v = VehicleParams::paper();
        let acc = Vector3::new(0.3, -0.2, 0.5);
        for (mode, tol) in [
            (ReferenceThrust::Exact, 1e-12),
            (ReferenceThrust::Paper, 7e-3),
        ] {
            let r = reference_inputs(&sample(acc), &v, mode);
            let tilt = (1.0 - r.ux * r.ux - r.uy * r.uy).sqrt();
            let got =
                Vector3::new(r.ux, r.uy, tilt) * r.thrust / v.mass() - Vector3::z() * v.gravity();
            assert!((got - acc).amax() < tol, "{mode:?}: {got} vs {acc}");
        }
    }

    #[test]
    fn free_fall_reference_keeps_inputs_finite() {
        let v = VehicleParams::paper();
        let r = reference_inputs(
            &sample(Vector3::new(1.0, 0.0, -9.81)),
            &v,
            ReferenceThrust::Paper,
        );
        assert!(r.ux.is_finite() && r.uy.is_finite());
    }
}
