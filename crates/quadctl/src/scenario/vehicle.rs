//! `[vehicle]` and `[plant]` (docs/scenario-file.md, docs/vehicle.md §6): the nominal vehicle,
//! its rotors, a preset that fills them, and which plant flies it.
//!
//! - `vehicle.preset = "paper" | "hummingbird" | "crazyflie"` fills every key of `[vehicle]`
//!   that the file does not give (mass, arm, g, inertia, and on a rotor plant every rotor key);
//!   without a preset the defaults are the `paper` preset's. A preset also carries a controller
//!   tuning ([`PresetTuning`]): when a file is read, its keys become the defaults of
//!   `controller.thrust_max_n` and `controller.hinf.wu` (explicit keys, in the file or by
//!   `--set`, win), see [`apply_preset_tuning`].
//! - `plant.kind = "ideal"` (default; S7–S9) takes `actuator`, `thrust_min_n`, `thrust_max_n`,
//!   `torque_max_n_m`; `plant.kind = "rotors"` (S24–S27) takes `aero` and `coefficient_scale`.
//!   A key of the other kind is refused, naming it; so is a rotor key of `[vehicle]` on an
//!   `ideal` plant.

use crate::error::{check, ConfigError, Rule};
use crate::model::allocation::{AllocationMode, Allocator};
use crate::model::presets::VehiclePreset;
use crate::model::rotor_geometry::{RotorGeometry, RotorLayout, ROTORS};
use crate::model::rotors::{RotorParams, RotorPlant};
use crate::model::{
    ActuatorLimits, Plant, PlantKind, PlantModel, PlantParams, RotorVehicle, VehicleParams,
};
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
    fn first_given_rotor_key(&self) -> Option<&'static str> {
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

/// `plant.actuator` (kept for files written before `plant.kind`; `ideal` is the only value).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum ActuatorKind {
    /// Thrust and body torques applied directly, clamped (S9).
    #[default]
    Ideal,
}

/// The keys of `plant.kind`: one variant per kind, each with only its own keys.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(tag = "kind", rename_all = "snake_case"))]
pub enum PlantModelConfig {
    /// The rigid body driven through the clamped actuator (S7–S9).
    Ideal {
        /// Actuator model.
        actuator: ActuatorKind,
        /// Lowest thrust \[N\].
        thrust_min_n: f64,
        /// Highest thrust \[N\].
        thrust_max_n: f64,
        /// Body torque limits [N·m].
        torque_max_n_m: [f64; 3],
    },
    /// Four rotors with motors and aerodynamics (S24–S27).
    Rotors {
        /// The aerodynamic terms of (S25) (default true).
        aero: bool,
        /// Scale of the plant's k_η and k_m (a thrust-coefficient mismatch; default 1).
        coefficient_scale: f64,
    },
}

impl PlantModelConfig {
    /// The ideal plant with the paper's actuator box (S9).
    pub fn ideal() -> Self {
        let a = ActuatorLimits::default();
        PlantModelConfig::Ideal {
            actuator: ActuatorKind::Ideal,
            thrust_min_n: a.thrust_min(),
            thrust_max_n: a.thrust_max(),
            torque_max_n_m: a.torque_max().into(),
        }
    }

    /// The rotor plant with aerodynamics on and nominal coefficients.
    pub fn rotors() -> Self {
        PlantModelConfig::Rotors {
            aero: true,
            coefficient_scale: 1.0,
        }
    }

    /// Which kind.
    pub fn kind(&self) -> PlantKind {
        match self {
            PlantModelConfig::Ideal { .. } => PlantKind::Ideal,
            PlantModelConfig::Rotors { .. } => PlantKind::Rotors,
        }
    }
}

/// `[plant]`: the simulated vehicle's uncertainty (S8) and its kind.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "PlantRaw"))]
pub struct PlantConfig {
    /// 1 + δm.
    pub mass_scale: f64,
    /// 1 + δJ.
    pub inertia_scale: f64,
    /// [Ixy, Ixz, Iyz] [kg·m²].
    pub cross_inertia_kg_m2: [f64; 3],
    /// `kind` and its keys.
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub model: PlantModelConfig,
}

impl Default for PlantConfig {
    fn default() -> Self {
        Self {
            mass_scale: 1.0,
            inertia_scale: 1.0,
            cross_inertia_kg_m2: [2.0e-4, 4.0e-4, 3.0e-4],
            model: PlantModelConfig::ideal(),
        }
    }
}

/// `[plant]` as the union of both kinds' keys.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
#[doc(hidden)]
pub struct PlantRaw {
    mass_scale: Option<f64>,
    inertia_scale: Option<f64>,
    cross_inertia_kg_m2: Option<[f64; 3]>,
    actuator: Option<ActuatorKind>,
    thrust_min_n: Option<f64>,
    thrust_max_n: Option<f64>,
    torque_max_n_m: Option<[f64; 3]>,
    aero: Option<bool>,
    coefficient_scale: Option<f64>,
    kind: Option<PlantKind>,
}

/// A key of `[plant]` that its kind does not take.
#[derive(Debug, Clone, PartialEq)]
pub struct PlantKindError(String);

impl std::fmt::Display for PlantKindError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

#[cfg(feature = "serde")]
impl TryFrom<PlantRaw> for PlantConfig {
    type Error = PlantKindError;

    fn try_from(r: PlantRaw) -> Result<Self, PlantKindError> {
        let d = PlantConfig::default();
        let kind = r.kind.unwrap_or_default();
        let (name, other, takes) = match kind {
            PlantKind::Ideal => (
                "ideal",
                [
                    ("aero", r.aero.is_some()),
                    ("coefficient_scale", r.coefficient_scale.is_some()),
                ]
                .to_vec(),
                "`actuator`, `thrust_min_n`, `thrust_max_n`, `torque_max_n_m`",
            ),
            PlantKind::Rotors => (
                "rotors",
                [
                    ("actuator", r.actuator.is_some()),
                    ("thrust_min_n", r.thrust_min_n.is_some()),
                    ("thrust_max_n", r.thrust_max_n.is_some()),
                    ("torque_max_n_m", r.torque_max_n_m.is_some()),
                ]
                .to_vec(),
                "`aero`, `coefficient_scale`",
            ),
        };
        if let Some((key, _)) = other.iter().find(|(_, given)| *given) {
            return Err(PlantKindError(format!(
                "`{key}` is not a key of a plant of kind \"{name}\" (besides `kind`, \
                 `mass_scale`, `inertia_scale`, `cross_inertia_kg_m2` it takes {takes})"
            )));
        }
        let model = match (kind, PlantModelConfig::ideal()) {
            (
                PlantKind::Ideal,
                PlantModelConfig::Ideal {
                    thrust_min_n,
                    thrust_max_n,
                    torque_max_n_m,
                    ..
                },
            ) => PlantModelConfig::Ideal {
                actuator: r.actuator.unwrap_or_default(),
                thrust_min_n: r.thrust_min_n.unwrap_or(thrust_min_n),
                thrust_max_n: r.thrust_max_n.unwrap_or(thrust_max_n),
                torque_max_n_m: r.torque_max_n_m.unwrap_or(torque_max_n_m),
            },
            _ => PlantModelConfig::Rotors {
                aero: r.aero.unwrap_or(true),
                coefficient_scale: r.coefficient_scale.unwrap_or(1.0),
            },
        };
        Ok(PlantConfig {
            mass_scale: r.mass_scale.unwrap_or(d.mass_scale),
            inertia_scale: r.inertia_scale.unwrap_or(d.inertia_scale),
            cross_inertia_kg_m2: r.cross_inertia_kg_m2.unwrap_or(d.cross_inertia_kg_m2),
            model,
        })
    }
}

impl PlantConfig {
    /// Which plant.
    pub fn kind(&self) -> PlantKind {
        self.model.kind()
    }

    /// The validated plant parameters for the nominal `vehicle`.
    ///
    /// # Errors
    /// A scale or cross term out of range (S8), with its key.
    pub fn params(&self, vehicle: &VehicleParams) -> Result<PlantParams, ConfigError> {
        PlantParams::new(
            vehicle,
            self.mass_scale,
            self.inertia_scale,
            self.cross_inertia_kg_m2,
        )
    }

    /// The validated actuator limits of an ideal plant (the paper's box on a rotor plant,
    /// which has none).
    ///
    /// # Errors
    /// A limit that is not finite, a minimum not below the maximum, a torque limit ≤ 0.
    pub fn actuator(&self) -> Result<ActuatorLimits, ConfigError> {
        match self.model {
            PlantModelConfig::Ideal {
                thrust_min_n,
                thrust_max_n,
                torque_max_n_m,
                ..
            } => ActuatorLimits::new(thrust_min_n, thrust_max_n, Vector3::from(torque_max_n_m)),
            PlantModelConfig::Rotors { .. } => Ok(ActuatorLimits::default()),
        }
    }

    /// The plant model of this table for the nominal `vehicle` table: the ideal plant with its
    /// actuator, or the rotor plant with its allocation (from the nominal rotors, S27).
    ///
    /// # Errors
    /// Any bad value of `[plant]` or `[vehicle]`, with its key; a rotor key of `[vehicle]` on
    /// an ideal plant.
    pub fn build(&self, vehicle: &VehicleConfig) -> Result<PlantModel, ConfigError> {
        let body = self.params(&vehicle.params()?)?;
        match self.model {
            PlantModelConfig::Ideal { .. } => {
                if let Some(key) = vehicle.first_given_rotor_key() {
                    return Err(ConfigError::new(
                        format!("vehicle.{key}"),
                        Rule::Other(
                            "is a rotor key, valid only with plant.kind = \"rotors\"".into(),
                        ),
                    ));
                }
                Ok(PlantModel::Ideal {
                    plant: Plant::new(body),
                    actuator: self.actuator()?,
                })
            }
            PlantModelConfig::Rotors {
                aero,
                coefficient_scale,
            } => {
                let rotors = vehicle.rotor_params()?;
                check::finite("plant.coefficient_scale", coefficient_scale)?;
                Ok(PlantModel::Rotors(RotorVehicle {
                    plant: RotorPlant::new(body, &rotors, coefficient_scale, aero)?,
                    allocator: Allocator::from_rotors(&rotors, vehicle.allocation())?,
                }))
            }
        }
    }
}

/// The controller tuning a preset carries (docs/vehicle.md §6): the keys a file read with
/// this preset takes as defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PresetTuning {
    /// `controller.thrust_max_n` \[N\]: what the four rotors give at Ω_max (rounded down).
    pub thrust_max_n: f64,
    /// `plant.cross_inertia_kg_m2` [kg·m²]: the paper's structural uncertainty
    /// [2, 4, 3]·10⁻⁴ scaled by I_xx / 0.004 (the paper's values would make the Crazyflie's J_p
    /// indefinite).
    pub cross_inertia_kg_m2: [f64; 3],
    /// `controller.hinf.wu`: keeps the H∞ pole −1/(ωu² I_x) of (S22) at the paper's
    /// −1/(1.5² · 0.004) ≈ −111 rad/s, ωu = 1.5 √(0.004 / I_x), rounded — unless the motors
    /// are slower than that (Crazyflie).
    pub hinf_wu: f64,
}

/// The tuning of `preset`: the paper's for `paper`, scaled for the others.
pub fn preset_tuning(preset: VehiclePreset) -> PresetTuning {
    let ratio = preset.vehicle().inertia().x / VehiclePreset::Paper.vehicle().inertia().x;
    let cross_inertia_kg_m2 = [2.0e-4 * ratio, 4.0e-4 * ratio, 3.0e-4 * ratio];
    match preset {
        VehiclePreset::Paper => PresetTuning {
            thrust_max_n: 20.0,
            cross_inertia_kg_m2,
            hinf_wu: 1.5,
        },
        // 4 · 5.57e-6 · 1500² = 50.1 N; √(0.004 / 3.65e-3) · 1.5 = 1.57.
        VehiclePreset::Hummingbird => PresetTuning {
            thrust_max_n: 50.0,
            cross_inertia_kg_m2,
            hinf_wu: 1.6,
        },
        // 4 · 2.3e-8 · 2500² = 0.575 N. The pole rule would give ωu = 25, but the Crazyflie's
        // motors are slow (τ_m = 72 ms, a pole at −14 rad/s): the attitude loop must stay below
        // them, and ωu = 100 puts the H∞ pole at −1/(100² · 1.43e-5) ≈ −7 rad/s (with ωu ≤ 60
        // the rotor plant tips over within 1.3 s of the circle's start).
        VehiclePreset::Crazyflie => PresetTuning {
            thrust_max_n: 0.575,
            cross_inertia_kg_m2,
            hinf_wu: 100.0,
        },
    }
}

/// Writes the tuning of the file's `vehicle.preset` into the document wherever the file (or
/// `--set`) gives no value: `plant.cross_inertia_kg_m2`, `controller.thrust_max_n`, and
/// `controller.hinf.wu` when the controller is `mpc-hinf` (the default kind). A document without a preset, or whose
/// preset is not a known word, is left alone (deserialisation then reports the word).
#[cfg(feature = "toml")]
pub fn apply_preset_tuning(doc: &mut toml::Table) {
    let Some(preset) = doc
        .get("vehicle")
        .and_then(|v| v.get("preset"))
        .and_then(|p| p.as_str())
        .and_then(|p| p.parse::<VehiclePreset>().ok())
    else {
        return;
    };
    let tuning = preset_tuning(preset);
    if let Some(plant) = doc
        .entry("plant")
        .or_insert_with(|| toml::Value::Table(toml::Table::new()))
        .as_table_mut()
    {
        plant.entry("cross_inertia_kg_m2").or_insert_with(|| {
            toml::Value::Array(
                tuning
                    .cross_inertia_kg_m2
                    .iter()
                    .map(|v| toml::Value::Float(*v))
                    .collect(),
            )
        });
    }
    let Some(controller) = doc
        .entry("controller")
        .or_insert_with(|| toml::Value::Table(toml::Table::new()))
        .as_table_mut()
    else {
        return;
    };
    controller
        .entry("thrust_max_n")
        .or_insert(toml::Value::Float(tuning.thrust_max_n));
    let mpc_hinf = controller
        .get("kind")
        .is_none_or(|k| k.as_str() == Some("mpc-hinf"));
    if mpc_hinf {
        if let Some(hinf) = controller
            .entry("hinf")
            .or_insert_with(|| toml::Value::Table(toml::Table::new()))
            .as_table_mut()
        {
            hinf.entry("wu")
                .or_insert(toml::Value::Float(tuning.hinf_wu));
        }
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

    #[test]
    fn rotor_keys_on_an_ideal_plant_and_bad_rotors_are_refused() {
        let mut v = VehicleConfig {
            motor_tau_s: Some(0.01),
            ..VehicleConfig::default()
        };
        let e = PlantConfig::default().build(&v).unwrap_err();
        assert_eq!(e.key, "vehicle.motor_tau_s");
        let rotors = PlantConfig {
            model: PlantModelConfig::rotors(),
            ..PlantConfig::default()
        };
        assert!(rotors.build(&v).is_ok());
        v.motor_tau_s = Some(-0.01);
        assert_eq!(rotors.build(&v).unwrap_err().key, "vehicle.motor_tau_s");
        v.motor_tau_s = None;
        v.rotor_speed_min_rad_s = Some(1500.0);
        assert!(rotors
            .build(&v)
            .unwrap_err()
            .key
            .starts_with("vehicle.rotor_speed"));
        v.rotor_speed_min_rad_s = None;
        v.k_d = Some(f64::NAN);
        assert_eq!(rotors.build(&v).unwrap_err().key, "vehicle.k_d");
        v.k_d = None;
        v.rotor_positions_m = Some([[0.2, 0.0, 0.0]; 4]);
        assert_eq!(
            rotors.build(&v).unwrap_err().key,
            "vehicle.rotor_positions_m"
        );
        // Four rotors on a line: A is singular.
        v.rotor_positions_m = Some([
            [0.1, 0.0, 0.0],
            [0.2, 0.0, 0.0],
            [-0.1, 0.0, 0.0],
            [-0.2, 0.0, 0.0],
        ]);
        assert_eq!(
            rotors.build(&v).unwrap_err().key,
            "vehicle.rotor_positions_m"
        );
    }

    #[cfg(feature = "toml")]
    #[test]
    fn keys_of_the_other_plant_kind_are_refused() {
        let parse = |text: &str| toml::from_str::<PlantConfig>(text);
        assert!(parse("kind = \"rotors\"\naero = false").is_ok());
        let e = parse("kind = \"rotors\"\nthrust_max_n = 10.0").unwrap_err();
        assert!(e.to_string().contains("`thrust_max_n` is not a key"), "{e}");
        let e = parse("coefficient_scale = 1.1").unwrap_err();
        assert!(e.to_string().contains("`coefficient_scale`"), "{e}");
        let ideal = parse("thrust_max_n = 10.0").unwrap();
        assert_eq!(ideal.actuator().unwrap().thrust_max(), 10.0);
        // Round trip through TOML.
        let text = toml::to_string(&PlantConfig {
            model: PlantModelConfig::rotors(),
            ..PlantConfig::default()
        })
        .unwrap();
        assert_eq!(parse(&text).unwrap().kind(), PlantKind::Rotors);
        assert_eq!(
            parse(&toml::to_string(&PlantConfig::default()).unwrap()).unwrap(),
            PlantConfig::default()
        );
    }

    #[cfg(feature = "toml")]
    #[test]
    fn a_preset_tuning_fills_only_missing_controller_keys() {
        let mut doc: toml::Table = "[vehicle]\npreset = \"crazyflie\"\n[controller.hinf]\nw1 = 0.2"
            .parse()
            .unwrap();
        apply_preset_tuning(&mut doc);
        assert_eq!(doc["controller"]["thrust_max_n"].as_float(), Some(0.575));
        assert_eq!(doc["controller"]["hinf"]["wu"].as_float(), Some(100.0));
        let cross = doc["plant"]["cross_inertia_kg_m2"].as_array().unwrap();
        assert!((cross[0].as_float().unwrap() - 2e-4 * 1.43e-5 / 0.004).abs() < 1e-15);
        let mut doc: toml::Table =
            "[vehicle]\npreset = \"crazyflie\"\n[controller]\nkind = \"backstepping\"\nthrust_max_n = 0.5"
                .parse()
                .unwrap();
        apply_preset_tuning(&mut doc);
        assert_eq!(doc["controller"]["thrust_max_n"].as_float(), Some(0.5));
        assert!(doc["controller"].get("hinf").is_none());
        let mut doc: toml::Table = "name = \"x\"".parse().unwrap();
        apply_preset_tuning(&mut doc);
        assert!(doc.get("controller").is_none());
    }
}
