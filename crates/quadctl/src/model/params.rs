//! Physical parameters: the nominal vehicle the controllers are designed for (docs/model.md §2) and
//! the uncertain plant the simulator integrates (S8).

use super::design::RotationalModel;
use crate::error::{check, ConfigError, Rule};
use nalgebra::{Matrix3, Vector3};

/// Nominal parameters of the design model (paper §6). Valid by construction: every value is
/// finite and > 0 ([`VehicleParams::new`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleParams {
    /// Mass m \[kg\].
    mass: f64,
    /// Arm length l \[m\] (kept for rotor-level actuators; unused by the `ideal` actuator).
    arm_length: f64,
    /// Gravitational acceleration g [m/s²].
    gravity: f64,
    /// Diagonal inertia [Ixx, Iyy, Izz] [kg·m²].
    inertia: Vector3<f64>,
}

impl VehicleParams {
    /// The vehicle of mass m \[kg\], arm length l \[m\], gravity g [m/s²] and diagonal inertia
    /// [Ixx, Iyy, Izz] [kg·m²] (keys of the `[vehicle]` table).
    ///
    /// # Errors
    /// A [`ConfigError`] at `vehicle.mass_kg`, `vehicle.arm_length_m`, `vehicle.gravity_m_s2` or
    /// `vehicle.inertia_kg_m2[i]` for the first value that is not finite and > 0.
    pub fn new(
        mass: f64,
        arm_length: f64,
        gravity: f64,
        inertia: Vector3<f64>,
    ) -> Result<Self, ConfigError> {
        check::positive("vehicle.mass_kg", mass)?;
        check::positive("vehicle.arm_length_m", arm_length)?;
        check::positive("vehicle.gravity_m_s2", gravity)?;
        check::positive_all("vehicle.inertia_kg_m2", inertia.as_slice())?;
        Ok(Self::known(mass, arm_length, gravity, inertia))
    }

    /// A vehicle of the crate's own constants (the paper's, the presets'), which a test checks
    /// against [`VehicleParams::new`].
    pub(crate) const fn known(
        mass: f64,
        arm_length: f64,
        gravity: f64,
        inertia: Vector3<f64>,
    ) -> Self {
        Self {
            mass,
            arm_length,
            gravity,
            inertia,
        }
    }

    /// The vehicle of paper §6: m = 0.74 kg, l = 0.21 m, g = 9.81 m/s², Ixx = Iyy = 0.004,
    /// Izz = 0.0084 kg·m².
    pub fn paper() -> Self {
        Self::known(0.74, 0.21, 9.81, Vector3::new(0.004, 0.004, 0.0084))
    }

    /// Mass m \[kg\].
    #[inline]
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// Arm length l \[m\].
    #[inline]
    pub fn arm_length(&self) -> f64 {
        self.arm_length
    }

    /// Gravitational acceleration g [m/s²].
    #[inline]
    pub fn gravity(&self) -> f64 {
        self.gravity
    }

    /// Diagonal inertia [Ixx, Iyy, Izz] [kg·m²].
    #[inline]
    pub fn inertia(&self) -> Vector3<f64> {
        self.inertia
    }

    /// Hover thrust m g \[N\].
    pub fn hover_thrust(&self) -> f64 {
        self.mass * self.gravity
    }

    /// The design rotational model, J = diag(Ixx, Iyy, Izz).
    pub fn rotational_model(&self) -> RotationalModel {
        RotationalModel::diagonal(&self.inertia)
    }
}

impl Default for VehicleParams {
    fn default() -> Self {
        Self::paper()
    }
}

/// Parameters of the simulated plant (S8): m_p = (1 + δm) m, J_p = (1 + δJ) J_diag + J_cross.
/// Valid by construction: m_p and g finite and > 0, J_p symmetric positive definite with a
/// finite inverse ([`PlantParams::new`], [`PlantParams::from_inertia`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantParams {
    /// Mass m_p \[kg\].
    mass: f64,
    /// Gravitational acceleration g [m/s²].
    gravity: f64,
    /// Full inertia tensor J_p, body frame [kg·m²].
    inertia: Matrix3<f64>,
    /// J_p⁻¹ [1/(kg·m²)], computed once.
    inertia_inverse: Matrix3<f64>,
}

impl PlantParams {
    /// The plant of `vehicle` with `mass_scale` = 1 + δm, `inertia_scale` = 1 + δJ and the
    /// cross inertia `cross` = [Ixy, Ixz, Iyz] [kg·m²] of (S8). Rejects a J_p that is not positive
    /// definite (key `plant.cross_inertia_kg_m2`).
    ///
    /// # Errors
    /// A [`ConfigError`]: a scale at `plant.mass_scale` / `plant.inertia_scale` that is not
    /// finite and > 0, a non-finite `plant.cross_inertia_kg_m2[i]`, or J_p not symmetric
    /// positive definite (see [`PlantParams::from_inertia`]).
    pub fn new(
        vehicle: &VehicleParams,
        mass_scale: f64,
        inertia_scale: f64,
        cross: [f64; 3],
    ) -> Result<Self, ConfigError> {
        check::positive("plant.mass_scale", mass_scale)?;
        check::positive("plant.inertia_scale", inertia_scale)?;
        check::finite_all("plant.cross_inertia_kg_m2", &cross)?;
        let [ixy, ixz, iyz] = cross;
        let j_cross = Matrix3::new(0.0, -ixy, -ixz, -ixy, 0.0, -iyz, -ixz, -iyz, 0.0);
        Self::from_inertia(
            mass_scale * vehicle.mass,
            vehicle.gravity,
            Matrix3::from_diagonal(&(inertia_scale * vehicle.inertia)) + j_cross,
        )
    }

    /// A plant with an explicit mass \[kg\] and inertia tensor [kg·m²] (symmetric positive
    /// definite with a finite inverse, checked).
    ///
    /// # Errors
    /// A [`ConfigError`]: a mass that is not finite and > 0 (reported at `plant.mass_scale`), a
    /// gravity that is not (at `vehicle.gravity_m_s2`), or an inertia that is not finite,
    /// symmetric and positive definite with a finite inverse ([`Rule::Other`] at
    /// `plant.cross_inertia_kg_m2`).
    pub fn from_inertia(
        mass: f64,
        gravity: f64,
        inertia: Matrix3<f64>,
    ) -> Result<Self, ConfigError> {
        check::positive("plant.mass_scale", mass)?;
        check::positive("vehicle.gravity_m_s2", gravity)?;
        let finite = |m: &Matrix3<f64>| m.iter().all(|v| v.is_finite());
        let symmetric = (inertia - inertia.transpose()).amax() <= 1e-15 * inertia.amax();
        let inertia_inverse = Some(inertia)
            .filter(|j| finite(j) && symmetric)
            .and_then(|j| j.cholesky())
            .map(|c| c.inverse())
            .filter(finite)
            .ok_or_else(|| {
                ConfigError::new(
                    "plant.cross_inertia_kg_m2",
                    Rule::Other(format!(
                        "the plant inertia J_p = (inertia_scale) J_diag + J_cross must be \
                         symmetric positive definite; here J_p = {:?}",
                        inertia.as_slice()
                    )),
                )
            })?;
        Ok(Self {
            mass,
            gravity,
            inertia,
            inertia_inverse,
        })
    }

    /// The nominal plant: the design vehicle itself, no cross inertia.
    ///
    /// # Errors
    /// A [`ConfigError`] when J_p = diag(Ixx, Iyy, Izz) has no finite inverse (an inertia so
    /// small that 1/I overflows); never for the presets.
    pub fn nominal(vehicle: &VehicleParams) -> Result<Self, ConfigError> {
        Self::new(vehicle, 1.0, 1.0, [0.0; 3])
    }

    /// Mass m_p \[kg\].
    #[inline]
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// Gravitational acceleration g [m/s²].
    #[inline]
    pub fn gravity(&self) -> f64 {
        self.gravity
    }

    /// Full inertia tensor J_p, body frame [kg·m²].
    #[inline]
    pub fn inertia(&self) -> &Matrix3<f64> {
        &self.inertia
    }

    /// J_p⁻¹ [1/(kg·m²)], computed once.
    #[inline]
    pub fn inertia_inverse(&self) -> &Matrix3<f64> {
        &self.inertia_inverse
    }
}
