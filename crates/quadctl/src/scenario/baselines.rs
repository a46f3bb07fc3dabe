//! The factories of `controller.kind = "se3"` and `"px4"` (docs/se3.md, docs/px4.md): the
//! controllers people fly, built from `[controller.se3]` / `[controller.px4]`, the design
//! model and the nominal rotors of `[vehicle]` (a controller never reads the plant).

use super::registry::{self, Context};
use super::{ControlLaw, ControllerConfig};
use crate::control::indi::Indi;
use crate::control::px4::{torque_authority, Px4Control, Px4Gains, RateLaw};
use crate::control::se3::{Se3Control, Se3Gains, Se3Inner, Se3Vehicle};
use crate::control::Controller;
use crate::error::{check, ConfigError, ParamError, Rule};
use crate::model::allocation::allocation_matrix;
use nalgebra::{Matrix3, Matrix3x4};

/// `controller.kind = "se3"` and `"px4"`.
pub(super) fn baseline(ctx: &Context<'_>) -> Result<Box<dyn Controller>, ConfigError> {
    let c = &ctx.scenario.controller;
    let period = period(ctx)?;
    refuse_cascade_keys(c)?;
    let v = ctx.vehicle;
    let inertia = Matrix3::from_diagonal(&v.inertia());
    let tuning = ctx.scenario.vehicle.tuning();
    let indi = |cutoff_hz: f64, table: &'static str| -> Result<Indi, ConfigError> {
        Indi::new(cutoff_hz, period, inertia, rotor_moments(ctx)?).map_err(|e| {
            e.at(|n| match n {
                "step" => "controller.period_s".into(),
                n => format!("controller.{table}.indi.{n}"),
            })
        })
    };
    match &c.law {
        ControlLaw::Se3 { se3 } => {
            let key = |e: ParamError| e.at(|n| format!("controller.se3.{n}"));
            let gains = Se3Gains::new(
                se3.kp,
                se3.kv,
                se3.k_r.unwrap_or(tuning.se3_attitude.0),
                se3.k_omega.unwrap_or(tuning.se3_attitude.1),
            )
            .map_err(key)?;
            let inner = match se3.inner {
                Se3Inner::Pd => None,
                Se3Inner::Indi => Some(indi(se3.indi.cutoff_hz, "se3")?),
            };
            let vehicle = Se3Vehicle {
                mass: v.mass(),
                gravity: v.gravity(),
                inertia,
            };
            Ok(Box::new(
                Se3Control::new(gains, se3.feedforward, vehicle, inner, period).map_err(key)?,
            ))
        }
        ControlLaw::Px4 { px4 } => {
            let authority = torque_authority(&ctx.scenario.vehicle.rotor_params()?);
            let key = |e: ParamError| {
                e.at(|n| {
                    if n.starts_with("controller.") {
                        n.to_string()
                    } else {
                        format!("controller.px4.{n}")
                    }
                })
            };
            let gains = Px4Gains::new(px4, c.thrust_min_n, c.thrust_max(&tuning), authority.into())
                .map_err(key)?;
            let inner = match px4.rate {
                RateLaw::Pid => None,
                RateLaw::Indi => Some(indi(px4.indi.cutoff_hz, "px4")?),
            };
            Ok(Box::new(
                Px4Control::new(gains, v.mass(), v.gravity(), period, inner).map_err(key)?,
            ))
        }
        _ => Err(registry::controllers().unknown(c.name())),
    }
}

/// `controller.period_s` (default h_att): > 0 and a whole number of plant steps.
fn period(ctx: &Context<'_>) -> Result<f64, ConfigError> {
    let Some(p) = ctx.scenario.controller.period_s else {
        return Ok(ctx.timing.attitude_step());
    };
    check::positive("controller.period_s", p)?;
    crate::grid::steps(
        "controller.period_s",
        p,
        ctx.timing.plant_step(),
        "timing.plant_step_s",
    )?;
    Ok(p)
}

/// The keys of `[controller]` that belong to the paper's cascade have no meaning for these
/// laws: a value other than the default is refused rather than ignored.
fn refuse_cascade_keys(c: &ControllerConfig) -> Result<(), ConfigError> {
    let d = ControllerConfig::default();
    let kind = c.name();
    let unused = |key: &str, what: &str| {
        ConfigError::new(
            key,
            Rule::Other(format!(
                "has no effect on controller.kind = \"{kind}\" ({what}); remove the key"
            )),
        )
    };
    if c.tilt_max_rad != d.tilt_max_rad {
        let what = if kind == "px4" {
            "its tilt limit is controller.px4.tilt_max_rad"
        } else {
            "RotorPy's law has no tilt limit"
        };
        return Err(unused("controller.tilt_max_rad", what));
    }
    if c.anti_windup != d.anti_windup || c.integral_action != d.integral_action {
        let key = if c.anti_windup != d.anti_windup {
            "controller.anti_windup"
        } else {
            "controller.integral_action"
        };
        let what = if kind == "px4" {
            "PX4's integrators and anti-windup are its own, in [controller.px4]"
        } else {
            "the SE(3) law has no integrator"
        };
        return Err(unused(key, what));
    }
    if c.filter != d.filter {
        return Err(unused(
            "controller.filter",
            "the attitude-reference filter belongs to the paper's cascade",
        ));
    }
    Ok(())
}

/// k_η·A[1..4, :] of the nominal rotors (S25 without aerodynamics), for INDI's produced
/// torque on measured rotor speeds.
fn rotor_moments(ctx: &Context<'_>) -> Result<Option<Matrix3x4<f64>>, ConfigError> {
    let r = ctx.scenario.vehicle.rotor_params()?;
    let a = allocation_matrix(&r.geometry, r.k_m / r.k_eta) * r.k_eta;
    Ok(Some(a.fixed_rows::<3>(1).into_owned()))
}
