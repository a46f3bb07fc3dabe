//! Vehicle presets (`docs/vehicle.md` §6): `paper`, `hummingbird`, `crazyflie` — the nominal vehicle
//! (mass, inertia, g) and its rotors (geometry and coefficients).
//!
//! | preset | mass kg | J diag kg·m² | layout, arm m | k_η | k_m | Ω rad/s | τ_m s | c_D; k_d, k_z, k_h |
//! | --- | --- | --- | --- | --- | --- | --- | --- | --- |
//! | paper | 0.74 | 0.004, 0.004, 0.0084 | plus, 0.21 | 2.2222e-6 | 5.42e-8 | 0–1500 | 0.005 | Hummingbird's |
//! | hummingbird | 0.5 | 3.65e-3, 3.68e-3, 7.03e-3 | x, 0.17 | 5.57e-6 | 1.36e-7 | 0–1500 | 0.005 | [5e-3, 5e-3, 1e-2]; 1.19e-4, 2.32e-4, 3.39e-3 |
//! | crazyflie | 0.03 | 1.43e-5, 1.43e-5, 2.89e-5 | x, 0.043 | 2.3e-8 | 7.8e-10 | 0–2500 | 0.072 | [0, 0, 0]; 1.02506e-6, 7.553e-7, 0 |
//!
//! k_flap = 0 and J_r = 0 for all three.

use super::params::VehicleParams;
use super::rotor_geometry::{RotorGeometry, RotorLayout};
use super::rotors::RotorParams;
use nalgebra::Vector3;

/// A named vehicle (`vehicle.preset`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum VehiclePreset {
    /// The paper's vehicle (§6) on four rotors: at 1500 rad/s they give the 20 N of the ideal
    /// actuator (k_η = 20 / (4 · 1500²)); k_m/k_η is the Hummingbird's 0.0244 m; the
    /// Hummingbird's aerodynamic coefficients.
    Paper,
    /// The AscTec Hummingbird of RotorPy (Folk et al.), `rotorpy/vehicles/hummingbird_params.py`.
    Hummingbird,
    /// The Bitcraze Crazyflie 2.0 of RotorPy, `rotorpy/vehicles/crazyflie_params.py`.
    Crazyflie,
}

/// The Hummingbird's aerodynamic coefficients: k_d, k_z, k_h and [c_Dx, c_Dy, c_Dz]
/// (`rotorpy/vehicles/hummingbird_params.py`).
const HUMMINGBIRD_AERO: (f64, f64, f64, [f64; 3]) = (1.19e-4, 2.32e-4, 3.39e-3, [5e-3, 5e-3, 1e-2]);

impl VehiclePreset {
    /// Every preset.
    pub const ALL: [VehiclePreset; 3] = [
        VehiclePreset::Paper,
        VehiclePreset::Hummingbird,
        VehiclePreset::Crazyflie,
    ];

    /// Its name in a scenario file.
    pub fn name(self) -> &'static str {
        match self {
            VehiclePreset::Paper => "paper",
            VehiclePreset::Hummingbird => "hummingbird",
            VehiclePreset::Crazyflie => "crazyflie",
        }
    }

    /// The nominal vehicle: mass \[kg\], arm \[m\], g = 9.81 m/s², diagonal inertia [kg·m²].
    pub fn vehicle(self) -> VehicleParams {
        let (mass, arm_length, inertia) = match self {
            VehiclePreset::Paper => return VehicleParams::paper(),
            VehiclePreset::Hummingbird => (0.5, 0.17, Vector3::new(3.65e-3, 3.68e-3, 7.03e-3)),
            VehiclePreset::Crazyflie => (0.03, 0.043, Vector3::new(1.43e-5, 1.43e-5, 2.89e-5)),
        };
        VehicleParams::known(mass, arm_length, 9.81, inertia)
    }

    /// Its rotor layout (`plus` for the paper's vehicle, `x` for RotorPy's).
    pub fn layout(self) -> RotorLayout {
        match self {
            VehiclePreset::Paper => RotorLayout::Plus,
            VehiclePreset::Hummingbird | VehiclePreset::Crazyflie => RotorLayout::X,
        }
    }

    /// The rotors: layout at the vehicle's arm length and the coefficients of the table.
    pub fn rotors(self) -> RotorParams {
        let arm = self.vehicle().arm_length();
        let layout = self.layout();
        let (k_eta, k_m, speed_max, motor_tau, (k_d, k_z, k_h, drag)) = match self {
            VehiclePreset::Paper => (2.2222e-6, 5.42e-8, 1500.0, 0.005, HUMMINGBIRD_AERO),
            VehiclePreset::Hummingbird => (5.57e-6, 1.36e-7, 1500.0, 0.005, HUMMINGBIRD_AERO),
            VehiclePreset::Crazyflie => (
                2.3e-8,
                7.8e-10,
                2500.0,
                0.072,
                (1.02506e-6, 7.553e-7, 0.0, [0.0; 3]),
            ),
        };
        RotorParams {
            // The arms of the table are positive constants.
            geometry: RotorGeometry::layout(layout, arm),
            k_eta,
            k_m,
            speed_min: 0.0,
            speed_max,
            motor_tau,
            rotor_inertia: 0.0,
            k_d,
            k_z,
            k_h,
            k_flap: 0.0,
            drag: Vector3::from(drag),
        }
    }
}

impl std::str::FromStr for VehiclePreset {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| format!("unknown preset \"{s}\" (paper, hummingbird, crazyflie)"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::PlantParams;

    #[test]
    fn presets_are_valid_and_can_hover_with_margin() {
        for p in VehiclePreset::ALL {
            let v = p.vehicle();
            let r = p.rotors();
            // `VehicleParams::known` is checked here: every preset passes the constructor.
            let checked =
                VehicleParams::new(v.mass(), v.arm_length(), v.gravity(), v.inertia()).unwrap();
            assert_eq!(checked, v);
            PlantParams::nominal(&v).unwrap();
            r.validate().unwrap();
            let max_thrust = 4.0 * r.k_eta * r.speed_max * r.speed_max;
            assert!(
                max_thrust > 1.5 * v.hover_thrust(),
                "{}: {max_thrust} N",
                p.name()
            );
            assert_eq!(p.name().parse::<VehiclePreset>().unwrap(), p);
        }
        // Paper: four rotors at 1500 rad/s give the ideal actuator's 20 N; k_m/k_η = 0.0244 m.
        let r = VehiclePreset::Paper.rotors();
        assert!((4.0 * r.k_eta * 1500.0f64.powi(2) - 20.0).abs() < 1e-3);
        assert!((r.k_m / r.k_eta - 0.02439).abs() < 1e-4);
        assert!("heli".parse::<VehiclePreset>().is_err());
    }
}
