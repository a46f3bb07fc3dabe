//! `[vehicle]`: the nominal (design) vehicle, its rotors and the preset that fills them.

use super::{preset_tuning, PresetTuning};
use crate::error::{ConfigError, Rule};
use crate::model::allocation::AllocationMode;
use crate::model::presets::VehiclePreset;
use crate::model::rotor_geometry::{RotorGeometry, RotorLayout, ROTORS};
use crate::model::rotors::RotorParams;
use crate::model::VehicleParams;
use crate::scenario::PlantKind;
use nalgebra::Vector3;

/// `[vehicle]`: the nominal (design) vehicle and its rotors. Every key is optional: a missing
/// one takes the value of `preset` (default `paper`).
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct VehicleConfig {
    /// The preset that fills the other keys (docs/vehicle.md §6).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub preset: Option<VehiclePreset>,
    /// m \[kg\].
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub mass_kg: Option<f64>,
    /// l \[m\] (the arm of a named rotor layout).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub arm_length_m: Option<f64>,
    /// g [m/s²].
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub gravity_m_s2: Option<f64>,
    /// [Ixx, Iyy, Izz] [kg·m²].
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub inertia_kg_m2: Option<[f64; 3]>,
    // The rotor keys (docs/vehicle.md §1, §4, §6), valid only with plant.kind = "rotors".
    /// `plus` or `x` at `arm_length_m`.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub rotor_layout: Option<RotorLayout>,
    /// Explicit rotor positions [m, body frame] (instead of a layout).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub rotor_positions_m: Option<[[f64; 3]; ROTORS]>,
    /// Spin signs s_i ∈ {+1, −1} (default +1, −1, +1, −1).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub rotor_spin: Option<[f64; ROTORS]>,
    /// k_η [N/(rad/s)²].
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub k_eta_n_s2: Option<f64>,
    /// k_m [N·m/(rad/s)²].
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub k_m_n_m_s2: Option<f64>,
    /// Ω_min \[rad/s\].
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub rotor_speed_min_rad_s: Option<f64>,
    /// Ω_max \[rad/s\].
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub rotor_speed_max_rad_s: Option<f64>,
    /// τ_m \[s\] (0: no motor lag).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub motor_tau_s: Option<f64>,
    /// J_r [kg·m²].
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub rotor_inertia_kg_m2: Option<f64>,
    /// k_d [N/(rad/s · m/s)].
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub k_d: Option<f64>,
    /// k_z [N/(rad/s · m/s)].
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub k_z: Option<f64>,
    /// k_h [N/(m/s)²].
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub k_h: Option<f64>,
    /// k_flap [N·m/(rad/s · m/s)].
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub k_flap: Option<f64>,
    /// [c_Dx, c_Dy, c_Dz] [N/(m/s)²].
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub drag_coefficients: Option<[f64; 3]>,
    /// `clip` (default) or `prioritized` (S27).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub allocation: Option<AllocationMode>,
}

impl VehicleConfig {
    /// The first rotor key given, in file order.
    pub(super) fn first_given_rotor_key(&self) -> Option<&'static str> {
        [
            ("rotor_layout", self.rotor_layout.is_some()),
            ("rotor_positions_m", self.rotor_positions_m.is_some()),
            ("rotor_spin", self.rotor_spin.is_some()),
            ("k_eta_n_s2", self.k_eta_n_s2.is_some()),
            ("k_m_n_m_s2", self.k_m_n_m_s2.is_some()),
            (
                "rotor_speed_min_rad_s",
                self.rotor_speed_min_rad_s.is_some(),
            ),
            (
                "rotor_speed_max_rad_s",
                self.rotor_speed_max_rad_s.is_some(),
            ),
            ("motor_tau_s", self.motor_tau_s.is_some()),
            ("rotor_inertia_kg_m2", self.rotor_inertia_kg_m2.is_some()),
            ("k_d", self.k_d.is_some()),
            ("k_z", self.k_z.is_some()),
            ("k_h", self.k_h.is_some()),
            ("k_flap", self.k_flap.is_some()),
            ("drag_coefficients", self.drag_coefficients.is_some()),
            ("allocation", self.allocation.is_some()),
        ]
        .into_iter()
        .find_map(|(k, given)| given.then_some(k))
    }

    /// The preset in force (`paper` when none is named).
    pub fn preset(&self) -> VehiclePreset {
        self.preset.unwrap_or(VehiclePreset::Paper)
    }

    /// The controller tuning of the preset in force: the values of the keys a preset tunes
    /// (`controller.thrust_max_n`, `controller.hinf.wu`, `plant.cross_inertia_kg_m2`) that the
    /// scenario leaves unset.
    pub fn tuning(&self) -> PresetTuning {
        preset_tuning(self.preset())
    }

    /// The validated design vehicle: each key given, else the preset's value.
    ///
    /// # Errors
    /// A value that is not finite and > 0, with its key.
    pub fn params(&self) -> Result<VehicleParams, ConfigError> {
        let p = self.preset().vehicle();
        VehicleParams::new(
            self.mass_kg.unwrap_or(p.mass()),
            self.arm_length_m.unwrap_or(p.arm_length()),
            self.gravity_m_s2.unwrap_or(p.gravity()),
            self.inertia_kg_m2.map(Vector3::from).unwrap_or(p.inertia()),
        )
    }

    /// The allocation mode (default `clip`).
    pub fn allocation(&self) -> AllocationMode {
        self.allocation.unwrap_or_default()
    }

    /// The validated nominal rotors: each key given, else the preset's value (a named layout
    /// at this vehicle's arm length).
    ///
    /// # Errors
    /// A layout given together with explicit positions, coincident rotors, a bad spin, a
    /// coefficient that is not finite or of the wrong sign, Ω_min ≥ Ω_max — with its key.
    pub fn rotor_params(&self) -> Result<RotorParams, ConfigError> {
        let preset = self.preset().rotors();
        let r = self;
        let arm = self.params()?.arm_length();
        let spins = r.rotor_spin.unwrap_or(*preset.geometry.spins());
        let geometry = match (r.rotor_positions_m, r.rotor_layout) {
            (Some(_), Some(_)) => {
                return Err(ConfigError::new(
                    "vehicle.rotor_layout",
                    Rule::Other("give either rotor_layout or rotor_positions_m, not both".into()),
                ))
            }
            (Some(p), None) => RotorGeometry::explicit(p.map(Vector3::from), spins)?,
            (None, layout) => {
                let named = match layout {
                    Some(l) => RotorGeometry::from_layout(l, arm)?,
                    // The preset's layout, at this vehicle's arm length.
                    None => RotorGeometry::from_layout(self.preset().layout(), arm)?,
                };
                if r.rotor_spin.is_some() {
                    RotorGeometry::explicit(*named.positions(), spins)?
                } else {
                    named
                }
            }
        };
        let rotors = RotorParams {
            geometry,
            k_eta: r.k_eta_n_s2.unwrap_or(preset.k_eta),
            k_m: r.k_m_n_m_s2.unwrap_or(preset.k_m),
            speed_min: r.rotor_speed_min_rad_s.unwrap_or(preset.speed_min),
            speed_max: r.rotor_speed_max_rad_s.unwrap_or(preset.speed_max),
            motor_tau: r.motor_tau_s.unwrap_or(preset.motor_tau),
            rotor_inertia: r.rotor_inertia_kg_m2.unwrap_or(preset.rotor_inertia),
            k_d: r.k_d.unwrap_or(preset.k_d),
            k_z: r.k_z.unwrap_or(preset.k_z),
            k_h: r.k_h.unwrap_or(preset.k_h),
            k_flap: r.k_flap.unwrap_or(preset.k_flap),
            drag: r
                .drag_coefficients
                .map(Vector3::from)
                .unwrap_or(preset.drag),
        };
        rotors.validate()?;
        Ok(rotors)
    }

    /// The same table without its rotor keys (for flying the same vehicle on the ideal plant).
    pub fn without_rotor_keys(&self) -> Self {
        Self {
            preset: self.preset,
            mass_kg: self.mass_kg,
            arm_length_m: self.arm_length_m,
            gravity_m_s2: self.gravity_m_s2,
            inertia_kg_m2: self.inertia_kg_m2,
            ..Self::default()
        }
    }

    /// The same table with every key of a plant of `kind` written out (what `scenario.toml`
    /// records): the vehicle's keys, and the rotor keys on a rotor plant.
    pub fn resolved(&self, kind: PlantKind) -> Self {
        let mut r = self.clone();
        let p = self.preset().vehicle();
        r.mass_kg.get_or_insert(p.mass());
        r.arm_length_m.get_or_insert(p.arm_length());
        r.gravity_m_s2.get_or_insert(p.gravity());
        r.inertia_kg_m2.get_or_insert(p.inertia().into());
        if kind == PlantKind::Rotors {
            if let Ok(rotors) = self.rotor_params() {
                let k = &mut r;
                if k.rotor_positions_m.is_none() && k.rotor_layout.is_none() {
                    k.rotor_layout = Some(self.preset().layout());
                }
                k.rotor_spin.get_or_insert(*rotors.geometry.spins());
                k.k_eta_n_s2.get_or_insert(rotors.k_eta);
                k.k_m_n_m_s2.get_or_insert(rotors.k_m);
                k.rotor_speed_min_rad_s.get_or_insert(rotors.speed_min);
                k.rotor_speed_max_rad_s.get_or_insert(rotors.speed_max);
                k.motor_tau_s.get_or_insert(rotors.motor_tau);
                k.rotor_inertia_kg_m2.get_or_insert(rotors.rotor_inertia);
                k.k_d.get_or_insert(rotors.k_d);
                k.k_z.get_or_insert(rotors.k_z);
                k.k_h.get_or_insert(rotors.k_h);
                k.k_flap.get_or_insert(rotors.k_flap);
                k.drag_coefficients.get_or_insert(rotors.drag.into());
                k.allocation.get_or_insert(self.allocation());
            }
        }
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_preset_fills_what_is_not_given() {
        let mut v = VehicleConfig {
            preset: Some(VehiclePreset::Hummingbird),
            mass_kg: Some(0.6),
            ..VehicleConfig::default()
        };
        let p = v.params().unwrap();
        assert_eq!(p.mass(), 0.6);
        assert_eq!(p.inertia(), VehiclePreset::Hummingbird.vehicle().inertia());
        v.k_eta_n_s2 = Some(6e-6);
        let r = v.rotor_params().unwrap();
        assert_eq!(r.k_eta, 6e-6);
        assert_eq!(r.k_m, VehiclePreset::Hummingbird.rotors().k_m);
        assert_eq!(r.geometry, VehiclePreset::Hummingbird.rotors().geometry);
        // Resolved, it gives the same rotors without the preset's help.
        let mut resolved = v.resolved(PlantKind::Rotors);
        resolved.preset = None;
        assert_eq!(resolved.rotor_params().unwrap(), r);
        assert_eq!(resolved.params().unwrap(), p);
        // An ideal plant's resolved table has no rotor keys besides those given.
        assert_eq!(
            v.resolved(PlantKind::Ideal).first_given_rotor_key(),
            Some("k_eta_n_s2")
        );
    }
}
