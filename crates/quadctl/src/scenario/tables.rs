//! The tables of a scenario file (docs/scenario-file.md). Every key carries its unit and
//! has the paper's value as default (docs/scenario-file.md).

use crate::control::{CommandLimits, EsspcTuning, FilterKind, HinfTuning};
use crate::error::{check, ConfigError, Rule};
use crate::model::PlantState;
use crate::sim::ValidityLimits;
use nalgebra::Vector3;

/// `[timing]`.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct TimingConfig {
    /// h [s].
    pub plant_step_s: f64,
    /// h_att [s].
    pub attitude_step_s: f64,
    /// Δt [s].
    pub position_step_s: f64,
}

impl Default for TimingConfig {
    /// h = h_att = 1 ms, Δt = 50 ms.
    fn default() -> Self {
        Self {
            plant_step_s: 0.001,
            attitude_step_s: 0.001,
            position_step_s: 0.05,
        }
    }
}

/// `[initial]`.
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct InitialConfig {
    /// p(0) [m].
    pub position_m: [f64; 3],
    /// v(0) [m/s].
    pub velocity_m_s: [f64; 3],
    /// η(0) [rad].
    pub euler_rad: [f64; 3],
    /// ω(0) [rad/s].
    pub body_rate_rad_s: [f64; 3],
}

impl InitialConfig {
    /// The validated initial plant state (|φ|, |θ| < π/2).
    pub fn state(&self) -> Result<PlantState, ConfigError> {
        check::finite_all("initial.position_m", &self.position_m)?;
        check::finite_all("initial.velocity_m_s", &self.velocity_m_s)?;
        check::finite_all("initial.euler_rad", &self.euler_rad)?;
        check::finite_all("initial.body_rate_rad_s", &self.body_rate_rad_s)?;
        for i in 0..2 {
            let half_pi = std::f64::consts::FRAC_PI_2;
            check::open_interval(
                &format!("initial.euler_rad[{i}]"),
                self.euler_rad[i],
                -half_pi,
                half_pi,
                "(-pi/2, pi/2)",
            )?;
        }
        Ok(PlantState::from_euler(
            Vector3::from(self.position_m),
            Vector3::from(self.velocity_m_s),
            Vector3::from(self.euler_rad),
            Vector3::from(self.body_rate_rad_s),
        ))
    }
}

/// `[simulation]`.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct SimulationConfig {
    /// Keep every n-th row in `trace.csv` (row N always); metrics use every row.
    pub log_every: u64,
}

impl Default for SimulationConfig {
    fn default() -> Self {
        Self { log_every: 1 }
    }
}

impl SimulationConfig {
    /// Checks `log_every` ≥ 1.
    pub fn validate(&self) -> Result<(), ConfigError> {
        if self.log_every == 0 {
            return Err(ConfigError::new(
                "simulation.log_every",
                Rule::TooSmall { value: 0, min: 1 },
            ));
        }
        Ok(())
    }
}

/// `[termination]`.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct TerminationConfig {
    /// Largest ‖p − p_ref‖ before the run ends `diverged (position)` [m].
    pub max_position_error_m: f64,
}

impl Default for TerminationConfig {
    fn default() -> Self {
        Self {
            max_position_error_m: ValidityLimits::default().max_position_error,
        }
    }
}

impl TerminationConfig {
    /// The validated limits of (S11).
    pub fn limits(&self) -> Result<ValidityLimits, ConfigError> {
        Ok(ValidityLimits {
            max_position_error: check::positive(
                "termination.max_position_error_m",
                self.max_position_error_m,
            )?,
            ..ValidityLimits::default()
        })
    }
}

/// `controller.kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum ControllerKind {
    /// E-SSPC position loop + nonlinear H∞ attitude loop (the paper's structure).
    #[default]
    MpcHinf,
    /// Integral backstepping position and attitude (the paper's baseline).
    Backstepping,
}

impl ControllerKind {
    /// The name used in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::MpcHinf => "mpc-hinf",
            ControllerKind::Backstepping => "backstepping",
        }
    }
}

/// `controller.filter.kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum FilterKindName {
    /// The third-order filter (S20).
    #[default]
    ThirdOrder,
    /// No filter.
    None,
}

/// `[controller.filter]`.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct FilterConfig {
    /// Which filter.
    pub kind: FilterKindName,
    /// ωf [rad/s].
    pub omega_rad_s: f64,
}

impl Default for FilterConfig {
    fn default() -> Self {
        Self {
            kind: FilterKindName::ThirdOrder,
            omega_rad_s: 30.0,
        }
    }
}

impl FilterConfig {
    /// The filter kind with its bandwidth.
    pub fn kind(&self) -> FilterKind {
        match self.kind {
            FilterKindName::ThirdOrder => FilterKind::ThirdOrder {
                omega: self.omega_rad_s,
            },
            FilterKindName::None => FilterKind::None,
        }
    }
}

/// `[controller]`.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct ControllerConfig {
    /// Which cascade.
    pub kind: ControllerKind,
    /// Integral action in both loops of whichever controller runs.
    pub integral_action: bool,
    /// Tilt limit [rad], in (0, π/2).
    pub tilt_max_rad: f64,
    /// The controller's lowest thrust [N].
    pub thrust_min_n: f64,
    /// The controller's highest thrust [N].
    pub thrust_max_n: f64,
    /// Freeze integrators whose channel is saturated (docs/control.md §2; the paper has none).
    pub anti_windup: bool,
    /// `[controller.esspc]`.
    pub esspc: EsspcTuning,
    /// `[controller.hinf]`.
    pub hinf: HinfTuning,
    /// `[controller.filter]`.
    pub filter: FilterConfig,
    /// `[controller.backstepping]`.
    pub backstepping: crate::control::backstepping::BacksteppingGains,
}

impl Default for ControllerConfig {
    fn default() -> Self {
        let l = CommandLimits::default();
        Self {
            kind: ControllerKind::MpcHinf,
            integral_action: true,
            tilt_max_rad: l.tilt_max,
            thrust_min_n: l.thrust_min,
            thrust_max_n: l.thrust_max,
            anti_windup: false,
            esspc: EsspcTuning::default(),
            hinf: HinfTuning::default(),
            filter: FilterConfig::default(),
            backstepping: Default::default(),
        }
    }
}

impl ControllerConfig {
    /// The validated command limits.
    pub fn limits(&self) -> Result<CommandLimits, ConfigError> {
        let l = CommandLimits {
            thrust_min: self.thrust_min_n,
            thrust_max: self.thrust_max_n,
            tilt_max: self.tilt_max_rad,
        };
        l.validate()?;
        Ok(l)
    }
}
