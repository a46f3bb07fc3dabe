//! A scenario: everything one run needs, as the scenario file states it (docs/scenario-file.md,
//! "Keys"), and its validation into a [`Simulation`].
//!
//! The types derive `serde` behind the `serde` feature, with `deny_unknown_fields` and the
//! paper's values as defaults; `load` (feature `toml`) reads a built-in name or a TOML file
//! with `KEY=VALUE` overrides, for the command line, the campaigns and Python alike.
//! [`Scenario::build`] checks every value and returns the first [`ConfigError`], which names the
//! dotted key and the rule.
//!
//! Choice where the spec is silent: a file without `[[disturbance]]` tables has **no**
//! disturbances (the built-in scenario files, `scenarios/*.toml`, list the paper's gusts
//! explicitly).

#[cfg(feature = "toml")]
pub mod builtin;
pub mod disturbance;
#[cfg(feature = "toml")]
pub mod load;
#[cfg(feature = "serde")]
#[doc(hidden)]
pub mod raw;
pub mod tables;
pub mod vehicle;
pub mod wind;

pub use crate::model::PlantKind;
pub use disturbance::{DisturbanceConfig, DisturbanceKind, ProfileConfig};
pub use tables::{
    ControlLaw, ControllerConfig, ControllerKind, FilterConfig, FilterKindName, HinfConfig,
    InitialConfig, SimulationConfig, TerminationConfig, TimingConfig,
};
pub use vehicle::{ActuatorKind, PlantConfig, PlantModelConfig, VehicleConfig};
pub use wind::{TurbulenceConfig, TurbulenceModel, WindConfig, WindGustConfig};

use crate::control::backstepping::{BacksteppingAttitude, BacksteppingPosition};
use crate::control::{
    AttitudeController, AttitudeFilter, Cascade, Esspc, HinfAttitude, PositionController,
};
use crate::error::{check, ConfigError, Rule};
use crate::model::Disturbances;
use crate::path::PathConfig;
use crate::sim::{Simulation, Timing};
use crate::wind::WindField;

/// A whole scenario file.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Scenario {
    /// Name (required); used for output folders.
    pub name: String,
    /// One line of description.
    #[cfg_attr(feature = "serde", serde(default))]
    pub description: String,
    /// T [s] (required), > 0, a multiple of the plant step.
    pub duration_s: f64,
    /// `[timing]`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub timing: TimingConfig,
    /// `[vehicle]`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub vehicle: VehicleConfig,
    /// `[plant]`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub plant: PlantConfig,
    /// `[initial]`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub initial: InitialConfig,
    /// `[path]` (required).
    pub path: PathConfig,
    /// `[[disturbance]]`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub disturbance: Vec<DisturbanceConfig>,
    /// `[simulation]`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub simulation: SimulationConfig,
    /// `[controller]`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub controller: ControllerConfig,
    /// `[termination]`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub termination: TerminationConfig,
    /// `[wind]` (S28–S29; felt by the rotor plant only).
    #[cfg_attr(feature = "serde", serde(default))]
    pub wind: WindConfig,
}

impl Scenario {
    /// The scenario with every default written out (what `scenario.toml` records, so that
    /// running it repeats the run exactly). The tables hold every key of their kind with its
    /// default already; `[vehicle]` and the keys its preset tunes (`controller.thrust_max_n`,
    /// `controller.hinf.wu`, `plant.cross_inertia_kg_m2`, see [`vehicle::tuning`]) are filled in
    /// here.
    pub fn resolved(&self) -> Self {
        let tuning = self.vehicle.tuning();
        let mut r = self.clone();
        r.vehicle = self.vehicle.resolved(self.plant.kind());
        r.plant = self.plant.tuned(&tuning);
        r.controller = self.controller.tuned(&tuning);
        r
    }

    /// The validated rates.
    ///
    /// # Errors
    /// A [`ConfigError`] at a `timing.*` key or `duration_s` (see [`Timing::new`]).
    pub fn timing(&self) -> Result<Timing, ConfigError> {
        Timing::new(
            self.timing.plant_step_s,
            self.timing.attitude_step_s,
            self.timing.position_step_s,
            self.duration_s,
        )
    }

    /// Validates every value and builds the simulation.
    ///
    /// # Errors
    /// The first value that breaks a rule, as a [`ConfigError`] with its dotted key.
    pub fn build(&self) -> Result<Simulation, ConfigError> {
        if self.name.trim().is_empty() {
            return Err(ConfigError::new(
                "name",
                Rule::Other("must not be empty".into()),
            ));
        }
        check::positive("duration_s", self.duration_s)?;
        let timing = self.timing()?;
        let h = timing.plant_step();
        let vehicle = self.vehicle.params()?;
        let plant = self.plant.build(&self.vehicle)?;
        // The rotor plant starts with its rotors at the speed that carries the nominal weight.
        let initial = plant.initial_state(self.initial.state()?, vehicle.hover_thrust());
        let wind_spec = self.wind.spec(h)?;
        let wind = match plant.kind() {
            PlantKind::Rotors => WindField::new(&wind_spec, h)?,
            PlantKind::Ideal => WindField::calm(),
        };
        let path = self.path.build(h)?;
        // Extreme path parameters (a period of 1e-300 s) can overflow its derivatives: refuse a
        // path that is not finite at the start or the end rather than fly a NaN.
        for t in [0.0, timing.duration()] {
            let p = path.sample(t);
            let finite = |v: &nalgebra::Vector3<f64>| v.iter().all(|x| x.is_finite());
            if !(finite(&p.position)
                && finite(&p.velocity)
                && finite(&p.acceleration)
                && p.yaw.is_finite())
            {
                return Err(ConfigError::new(
                    "path",
                    Rule::Other(format!(
                        "the reference (position, velocity, acceleration, yaw) is not finite at \
                         t = {t} s"
                    )),
                ));
            }
        }
        let disturbances = Disturbances::new(
            self.disturbance
                .iter()
                .enumerate()
                .map(|(i, d)| d.build(i, h))
                .collect::<Result<_, _>>()?,
        );
        self.simulation.validate()?;
        let limits = self.termination.limits()?;

        let c = &self.controller;
        // The keys the vehicle preset tunes, where the scenario leaves them unset.
        let tuning = self.vehicle.tuning();
        let command_limits = c.limits(&tuning)?;
        let (dt, h_att) = (timing.position_step(), timing.attitude_step());
        let integral = c.integral();
        let position_key = param_key("timing.position_step_s");
        let attitude_key = param_key("timing.attitude_step_s");
        let (position, attitude): (Box<dyn PositionController>, Box<dyn AttitudeController>) =
            match &c.law {
                ControlLaw::MpcHinf { esspc, hinf } => (
                    Box::new(
                        Esspc::new(&vehicle, esspc, &command_limits, dt, integral)
                            .map_err(|e| e.at(position_key("controller.esspc")))?,
                    ),
                    Box::new(
                        HinfAttitude::new(&vehicle, &hinf.tuning(&tuning), h_att, integral)
                            .map_err(|e| e.at(attitude_key("controller.hinf")))?,
                    ),
                ),
                ControlLaw::Backstepping { backstepping } => (
                    Box::new(
                        BacksteppingPosition::new(
                            &vehicle,
                            backstepping,
                            &command_limits,
                            dt,
                            integral,
                        )
                        .map_err(|e| e.at(position_key("controller.backstepping")))?,
                    ),
                    Box::new(
                        BacksteppingAttitude::new(&vehicle, backstepping, h_att, integral)
                            .map_err(|e| e.at(attitude_key("controller.backstepping")))?,
                    ),
                ),
            };
        let filter = AttitudeFilter::new(c.filter.kind(), h_att).map_err(|e| {
            e.at(|n| match n {
                "omega" => "controller.filter.omega_rad_s".into(),
                _ => "timing.attitude_step_s".into(),
            })
        })?;
        Ok(Simulation {
            timing,
            plant,
            disturbances,
            wind,
            path,
            controller: Box::new(Cascade::new(position, filter, attitude)),
            initial,
            limits,
            measure_control_time: true,
        })
    }
}

/// Maps the parameter names of a controller constructor ([`crate::error::ParamError`]) to the
/// scenario's dotted keys: `step` is the loop's step key `step_key`, a name the constructor
/// reports with a key of its own (the vehicle's and the command limits', validated before)
/// stays, any other is a key of the controller's `table` (`w1` → `controller.hinf.w1`).
fn param_key(step_key: &'static str) -> impl Fn(&'static str) -> Box<dyn Fn(&str) -> String> {
    move |table| {
        Box::new(move |name: &str| {
            if name == "step" {
                step_key.to_string()
            } else if name.starts_with("vehicle.") || name.starts_with("controller.") {
                name.to_string()
            } else {
                format!("{table}.{name}")
            }
        })
    }
}
