//! `[sensors.imu]`, `[sensors.mocap]`, `[estimator]` and `[latency]` (docs/sensing.md,
//! S43–S47): the keys of `sensors.kind = "mocap-imu"`, its estimator, and the latencies of any
//! run. Their defaults (ideal sensing, no estimator, no latency) are not written out in a
//! resolved scenario, so every run without them is the run it was.

use super::registry::Context;
use super::Scenario;
use crate::error::{check, ConfigError, ParamError, Rule};
use crate::sensors::estimator::{EstimatorKind, EstimatorParams, K_I, K_P};
use crate::sensors::imu::{self, ImuParams};
use crate::sensors::mocap::{self, MocapParams};
use crate::sensors::{Delayed, MocapImu, MocapImuParams, Sensors};
use nalgebra::Vector3;

/// The kind word whose keys these are.
pub const MOCAP_IMU: &str = "mocap-imu";

/// `[sensors.imu]` (S43).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct ImuConfig {
    /// f_s \[Hz\]; unset: the attitude rate 1/`timing.attitude_step_s`.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub rate_hz: Option<f64>,
    /// N_g \[rad/s/√Hz\].
    pub gyro_noise_density: f64,
    /// N_a \[m/s²/√Hz\].
    pub accel_noise_density: f64,
    /// B_g \[rad/s²/√Hz\].
    pub gyro_bias_walk: f64,
    /// B_a \[m/s³/√Hz\].
    pub accel_bias_walk: f64,
    /// b_g,0 \[rad/s\].
    pub gyro_bias_rad_s: [f64; 3],
    /// b_a,0 \[m/s²\].
    pub accel_bias_m_s2: [f64; 3],
}

impl Default for ImuConfig {
    fn default() -> Self {
        Self {
            rate_hz: None,
            gyro_noise_density: imu::GYRO_NOISE_DENSITY,
            accel_noise_density: imu::ACCEL_NOISE_DENSITY,
            gyro_bias_walk: imu::GYRO_BIAS_WALK,
            accel_bias_walk: imu::ACCEL_BIAS_WALK,
            gyro_bias_rad_s: [0.0; 3],
            accel_bias_m_s2: [0.0; 3],
        }
    }
}

/// `[sensors.mocap]` (S44).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct MocapConfig {
    /// Rate \[Hz\] (default 100).
    pub rate_hz: f64,
    /// σ_p \[m\].
    pub position_sigma_m: f64,
    /// σ_v \[m/s\].
    pub velocity_sigma_m_s: f64,
    /// σ_att \[rad\].
    pub attitude_sigma_rad: f64,
    /// Latency \[s\] (default 0).
    pub latency_s: f64,
    /// Dropout probability in [0, 1) (default 0).
    pub dropout_prob: f64,
}

impl Default for MocapConfig {
    fn default() -> Self {
        let d = MocapParams::default();
        Self {
            rate_hz: mocap::RATE_HZ,
            position_sigma_m: d.position_sigma_m,
            velocity_sigma_m_s: d.velocity_sigma_m_s,
            attitude_sigma_rad: d.attitude_sigma_rad,
            latency_s: 0.0,
            dropout_prob: d.dropout_prob,
        }
    }
}

/// `[estimator]` (S45–S46).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct EstimatorConfig {
    /// `none` (default) or `complementary`.
    pub kind: EstimatorKind,
    /// k_P \[rad/s\] (complementary; default 1).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub k_p_rad_s: Option<f64>,
    /// k_I \[1/s²\] (complementary; default 0.05).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub k_i: Option<f64>,
    /// Correct a late motion-capture sample at its own time (complementary; default false).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub delay_compensation: Option<bool>,
}

impl EstimatorConfig {
    /// No estimator keys: not written out.
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }

    /// Every key of its kind with its default filled in.
    pub fn resolved(&self) -> Self {
        match self.kind {
            EstimatorKind::None => *self,
            EstimatorKind::Complementary => Self {
                kind: self.kind,
                k_p_rad_s: Some(self.k_p_rad_s.unwrap_or(K_P)),
                k_i: Some(self.k_i.unwrap_or(K_I)),
                delay_compensation: Some(self.delay_compensation.unwrap_or(false)),
            },
        }
    }

    /// The estimator's parameters, refusing a key the kind does not take.
    ///
    /// # Errors
    /// A [`ConfigError`] at `estimator.<key>`.
    pub fn params(&self) -> Result<EstimatorParams, ConfigError> {
        if self.kind == EstimatorKind::None {
            for (key, set) in [
                ("k_p_rad_s", self.k_p_rad_s.is_some()),
                ("k_i", self.k_i.is_some()),
                ("delay_compensation", self.delay_compensation.is_some()),
            ] {
                if set {
                    return Err(ConfigError::new(
                        format!("estimator.{key}"),
                        Rule::Other("is a key of estimator.kind = \"complementary\"".into()),
                    ));
                }
            }
        }
        let p = EstimatorParams {
            kind: self.kind,
            k_p_rad_s: self.k_p_rad_s.unwrap_or(K_P),
            k_i: self.k_i.unwrap_or(K_I),
            delay_compensation: self.delay_compensation.unwrap_or(false),
        };
        p.validate()
            .map_err(|e| e.at(|n| format!("estimator.{n}")))?;
        Ok(p)
    }
}

/// `[latency]` (S47).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct LatencyConfig {
    /// The controller sees the estimate as it was this long ago \[s\].
    pub estimate_s: f64,
    /// A command reaches the plant this much later \[s\].
    pub actuation_s: f64,
}

impl LatencyConfig {
    /// No latency: not written out.
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

/// A latency `value` \[s\] at `key` in plant steps: on the grid and not longer than the run.
///
/// # Errors
/// A [`ConfigError`] at `key`.
pub fn latency_steps(key: &str, value: f64, s: &Scenario, h: f64) -> Result<u64, ConfigError> {
    let steps = crate::grid::steps(key, value, h, "timing.plant_step_s")?;
    if value > s.duration_s {
        return Err(ConfigError::new(
            key,
            Rule::OutOfRange {
                value,
                range: format!("[0, duration_s = {} s]", crate::error::show(&s.duration_s)),
            },
        ));
    }
    Ok(steps)
}

impl super::SensorsConfig {
    /// Its keys with their defaults filled in for `mocap-imu` (the IMU at the attitude rate
    /// 1/`attitude_step_s`).
    pub fn resolved(&self, attitude_step_s: f64) -> Self {
        let mut r = self.clone();
        if self.kind == MOCAP_IMU {
            r.seed = Some(self.seed.unwrap_or(0));
            let mut imu = self.imu.unwrap_or_default();
            imu.rate_hz = Some(imu.rate_hz.unwrap_or(1.0 / attitude_step_s));
            r.imu = Some(imu);
            r.mocap = Some(self.mocap.unwrap_or_default());
        }
        r
    }

    /// Refuses the keys of `mocap-imu` on another kind.
    ///
    /// # Errors
    /// A [`ConfigError`] at `sensors.seed`, `sensors.imu` or `sensors.mocap`.
    pub fn check_kind(&self) -> Result<(), ConfigError> {
        if self.kind == MOCAP_IMU {
            return Ok(());
        }
        for (key, set) in [
            ("seed", self.seed.is_some()),
            ("imu", self.imu.is_some()),
            ("mocap", self.mocap.is_some()),
        ] {
            if set {
                return Err(ConfigError::new(
                    format!("sensors.{key}"),
                    Rule::Other(format!(
                        "is a key of sensors.kind = \"{MOCAP_IMU}\", not of \"{}\"",
                        self.kind
                    )),
                ));
            }
        }
        Ok(())
    }
}

/// `sensors.kind = "mocap-imu"`: the IMU, the motion capture and the estimator of the scenario.
pub(super) fn mocap_imu(ctx: &Context<'_>) -> Result<Box<dyn Sensors>, ConfigError> {
    let s = ctx.scenario;
    let h = ctx.timing.plant_step();
    let imu = s.sensors.imu.unwrap_or_default();
    let m = s.sensors.mocap.unwrap_or_default();
    let estimator = s.estimator.params()?;
    latency_steps("sensors.mocap.latency_s", m.latency_s, s, h)?;
    let params = MocapImuParams {
        imu: ImuParams {
            rate_hz: imu.rate_hz.unwrap_or(1.0 / ctx.timing.attitude_step()),
            gyro_noise_density: imu.gyro_noise_density,
            accel_noise_density: imu.accel_noise_density,
            gyro_bias_walk: imu.gyro_bias_walk,
            accel_bias_walk: imu.accel_bias_walk,
            gyro_bias_rad_s: Vector3::from(imu.gyro_bias_rad_s),
            accel_bias_m_s2: Vector3::from(imu.accel_bias_m_s2),
        },
        mocap_rate_hz: m.rate_hz,
        mocap: MocapParams {
            position_sigma_m: m.position_sigma_m,
            velocity_sigma_m_s: m.velocity_sigma_m_s,
            attitude_sigma_rad: m.attitude_sigma_rad,
            dropout_prob: m.dropout_prob,
        },
        mocap_latency_s: m.latency_s,
        estimator,
        seed: s.sensors.seed.unwrap_or(0),
        plant_step: h,
        gravity: ctx.vehicle.gravity(),
    };
    let stage = MocapImu::new(&params).map_err(sensors_key)?;
    Ok(Box::new(stage))
}

/// A parameter of [`MocapImu::new`] at its key: `estimator.*` at the top level, the rest under
/// `sensors`.
fn sensors_key(e: ParamError) -> ConfigError {
    e.at(|n| {
        if n.starts_with("estimator.") {
            n.to_string()
        } else {
            format!("sensors.{n}")
        }
    })
}

/// The sensing stage of the scenario with its estimation latency (S47), and the actuation
/// latency in plant steps; the estimator's keys checked against the sensors' kind.
///
/// # Errors
/// A [`ConfigError`] at the first key that breaks a rule.
pub(super) fn stage(
    ctx: &Context<'_>,
    sensors: Box<dyn Sensors>,
) -> Result<(Box<dyn Sensors>, u64), ConfigError> {
    let s = ctx.scenario;
    let h = ctx.timing.plant_step();
    s.sensors.check_kind()?;
    s.estimator.params()?;
    if s.sensors.kind != MOCAP_IMU && !s.estimator.is_default() {
        return Err(ConfigError::new(
            "estimator.kind",
            Rule::Other(format!(
                "an estimator needs sensors.kind = \"{MOCAP_IMU}\" (it is \"{}\")",
                s.sensors.kind
            )),
        ));
    }
    let estimate = latency_steps("latency.estimate_s", s.latency.estimate_s, s, h)?;
    let actuation = latency_steps("latency.actuation_s", s.latency.actuation_s, s, h)?;
    check::finite("latency.actuation_s", s.latency.actuation_s)?;
    let sensors: Box<dyn Sensors> = if estimate == 0 {
        sensors
    } else {
        Box::new(
            Delayed::new(sensors, estimate).map_err(|e| e.at(|_| "latency.estimate_s".into()))?,
        )
    };
    Ok((sensors, actuation))
}
