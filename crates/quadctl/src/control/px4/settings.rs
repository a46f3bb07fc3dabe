//! `[controller.px4]` (docs/px4.md): PX4's parameters as a scenario gives them
//! ([`Px4Settings`], PX4's defaults) and the validated gains the loops run on ([`Px4Gains`]).

use super::attitude::AttitudeGains;
use super::rate::RateGains;
use crate::error::{check, ParamError, Rule};
use nalgebra::Vector3;

/// `px4.rate`: the inner loop after the attitude loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RateLaw {
    /// PX4's rate PID (S38).
    #[default]
    Pid,
    /// INDI (S40) with α_d = K_rate (ω_sp − ω_f).
    Indi,
}
crate::error::word_enum!(RateLaw {
    Pid = "pid",
    Indi = "indi",
});

/// `[controller.px4.indi]`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct Px4IndiSettings {
    /// Butterworth cut-off f_c \[Hz\] (S39; default 8, Paparazzi's and the Crazyflie's).
    pub cutoff_hz: f64,
    /// K_rate \[s⁻¹\] per axis (default 24, the Crazyflie firmware's INDI rate gain).
    pub rate_gain: [f64; 3],
}

impl Default for Px4IndiSettings {
    fn default() -> Self {
        Self {
            cutoff_hz: 8.0,
            rate_gain: [24.0; 3],
        }
    }
}

/// `[controller.px4]`: PX4's parameters (their PX4 names in the docs), PX4's defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct Px4Settings {
    /// The position loop's period \[s\] (default 0.01), a multiple of `controller.period_s`.
    pub position_period_s: f64,
    /// MPC_XY_P, MPC_XY_P, MPC_Z_P \[s⁻¹\].
    pub pos_p: [f64; 3],
    /// MPC_{XY,Z}_VEL_P_ACC \[s⁻¹\].
    pub vel_p: [f64; 3],
    /// MPC_{XY,Z}_VEL_I_ACC \[s⁻²\].
    pub vel_i: [f64; 3],
    /// MPC_{XY,Z}_VEL_D_ACC \[-\].
    pub vel_d: [f64; 3],
    /// MPC_VELD_LP \[Hz\].
    pub vel_d_cutoff_hz: f64,
    /// MPC_XY_VEL_MAX \[m/s\].
    pub vel_max_xy_m_s: f64,
    /// MPC_Z_VEL_MAX_UP \[m/s\].
    pub vel_max_up_m_s: f64,
    /// MPC_Z_VEL_MAX_DN \[m/s\].
    pub vel_max_down_m_s: f64,
    /// MPC_TILTMAX_AIR \[rad\] (45°).
    pub tilt_max_rad: f64,
    /// MPC_THR_XY_MARG, as a share of T_max.
    pub thrust_xy_margin: f64,
    /// PX4's anti-windup of the velocity integrator (S35; off only to measure what it does).
    pub anti_windup: bool,
    /// MC_{ROLL,PITCH,YAW}_P \[s⁻¹\].
    pub att_p: [f64; 3],
    /// MC_YAW_WEIGHT.
    pub yaw_weight: f64,
    /// MC_{ROLL,PITCH,YAW}RATE_MAX \[rad/s\] (220, 220, 200 °/s).
    pub rate_max_rad_s: [f64; 3],
    /// MC_*RATE_P [normalised torque/(rad/s)].
    pub rate_p: [f64; 3],
    /// MC_*RATE_I [normalised torque/rad].
    pub rate_i: [f64; 3],
    /// MC_*RATE_D [normalised torque/(rad/s²)].
    pub rate_d: [f64; 3],
    /// MC_*RATE_FF [normalised torque/(rad/s)].
    pub rate_ff: [f64; 3],
    /// MC_RR_INT_LIM (all three axes) [normalised torque].
    pub rate_int_limit: f64,
    /// IMU_DGYRO_CUTOFF \[Hz\].
    pub rate_d_cutoff_hz: f64,
    /// The inner loop: `pid` or `indi`.
    pub rate: RateLaw,
    /// S [N·m per normalised torque]; unset: from the nominal rotors (docs/px4.md §4).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub torque_authority_n_m: Option<[f64; 3]>,
    /// `[controller.px4.indi]`.
    pub indi: Px4IndiSettings,
}

impl Default for Px4Settings {
    /// PX4's defaults (docs/px4.md §5).
    fn default() -> Self {
        let deg = std::f64::consts::PI / 180.0;
        Self {
            position_period_s: 0.01,
            pos_p: [0.95, 0.95, 1.0],
            vel_p: [1.8, 1.8, 4.0],
            vel_i: [0.4, 0.4, 2.0],
            vel_d: [0.2, 0.2, 0.0],
            vel_d_cutoff_hz: 5.0,
            vel_max_xy_m_s: 12.0,
            vel_max_up_m_s: 3.0,
            vel_max_down_m_s: 1.5,
            tilt_max_rad: 45.0 * deg,
            thrust_xy_margin: 0.3,
            anti_windup: true,
            att_p: [4.0, 4.0, 2.8],
            yaw_weight: 0.4,
            rate_max_rad_s: [220.0 * deg, 220.0 * deg, 200.0 * deg],
            rate_p: [0.15, 0.15, 0.2],
            rate_i: [0.2, 0.2, 0.1],
            rate_d: [0.003, 0.003, 0.0],
            rate_ff: [0.0; 3],
            rate_int_limit: 0.3,
            rate_d_cutoff_hz: 20.0,
            rate: RateLaw::Pid,
            torque_authority_n_m: None,
            indi: Px4IndiSettings::default(),
        }
    }
}

/// The validated gains of the PX4 cascade (S35–S38) and its thrust limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Px4Gains {
    pub(super) position_period: f64,
    pub(super) pos_p: Vector3<f64>,
    pub(super) vel_p: Vector3<f64>,
    pub(super) vel_i: Vector3<f64>,
    pub(super) vel_d: Vector3<f64>,
    pub(super) vel_d_cutoff_hz: f64,
    pub(super) vel_max_xy: f64,
    pub(super) vel_max_up: f64,
    pub(super) vel_max_down: f64,
    pub(super) tilt_max: f64,
    pub(super) thrust_xy_margin: f64,
    pub(super) anti_windup: bool,
    pub(super) thrust_min: f64,
    pub(super) thrust_max: f64,
    pub(super) att_p: Vector3<f64>,
    pub(super) yaw_weight: f64,
    pub(super) rate_max: Vector3<f64>,
    pub(super) rate_p: Vector3<f64>,
    pub(super) rate_i: Vector3<f64>,
    pub(super) rate_d: Vector3<f64>,
    pub(super) rate_ff: Vector3<f64>,
    pub(super) rate_int_limit: f64,
    pub(super) rate_d_cutoff_hz: f64,
    pub(super) authority: Vector3<f64>,
    pub(super) indi_rate_gain: Vector3<f64>,
}

impl Px4Gains {
    /// The gains of `s`, the thrust range [`thrust_min`, `thrust_max`] \[N\] and the torque
    /// authority `authority` (used where `s` leaves it unset) \[N·m\].
    ///
    /// # Errors
    /// A gain or limit not finite or of the wrong sign (P gains, periods, cut-offs, limits and
    /// the authority > 0; I, D, FF gains ≥ 0), a tilt outside (0, π/2), a yaw weight outside
    /// (0, 1], a margin outside [0, 1), a thrust range that is empty — named by their keys in
    /// `[controller.px4]` (`thrust_min_n`, `thrust_max_n` for the thrust range).
    pub fn new(
        s: &Px4Settings,
        thrust_min: f64,
        thrust_max: f64,
        authority: [f64; 3],
    ) -> Result<Self, ParamError> {
        check::positive("position_period_s", s.position_period_s)?;
        check::positive_all("pos_p", &s.pos_p)?;
        check::positive_all("vel_p", &s.vel_p)?;
        check::non_negative_all("vel_i", &s.vel_i)?;
        check::non_negative_all("vel_d", &s.vel_d)?;
        check::positive("vel_d_cutoff_hz", s.vel_d_cutoff_hz)?;
        check::positive("vel_max_xy_m_s", s.vel_max_xy_m_s)?;
        check::positive("vel_max_up_m_s", s.vel_max_up_m_s)?;
        check::positive("vel_max_down_m_s", s.vel_max_down_m_s)?;
        check::open_interval(
            "tilt_max_rad",
            s.tilt_max_rad,
            0.0,
            std::f64::consts::FRAC_PI_2,
            "(0, pi/2)",
        )?;
        check::non_negative("thrust_xy_margin", s.thrust_xy_margin)?;
        if s.thrust_xy_margin >= 1.0 {
            return Err(ParamError::new(
                "thrust_xy_margin",
                Rule::OutOfRange {
                    value: s.thrust_xy_margin,
                    range: "[0, 1)".into(),
                },
            ));
        }
        check::positive_all("att_p", &s.att_p)?;
        check::positive("yaw_weight", s.yaw_weight)?;
        if s.yaw_weight > 1.0 {
            return Err(ParamError::new(
                "yaw_weight",
                Rule::OutOfRange {
                    value: s.yaw_weight,
                    range: "(0, 1]".into(),
                },
            ));
        }
        check::positive_all("rate_max_rad_s", &s.rate_max_rad_s)?;
        check::positive_all("rate_p", &s.rate_p)?;
        check::non_negative_all("rate_i", &s.rate_i)?;
        check::non_negative_all("rate_d", &s.rate_d)?;
        check::non_negative_all("rate_ff", &s.rate_ff)?;
        check::positive("rate_int_limit", s.rate_int_limit)?;
        check::positive("rate_d_cutoff_hz", s.rate_d_cutoff_hz)?;
        let authority = s.torque_authority_n_m.unwrap_or(authority);
        check::positive_all("torque_authority_n_m", &authority)?;
        check::positive("indi.cutoff_hz", s.indi.cutoff_hz)?;
        check::positive_all("indi.rate_gain", &s.indi.rate_gain)?;
        check::non_negative("controller.thrust_min_n", thrust_min)?;
        check::positive("controller.thrust_max_n", thrust_max)?;
        if thrust_min >= thrust_max {
            return Err(ParamError::new(
                "controller.thrust_min_n",
                Rule::Other(format!(
                    "must be < controller.thrust_max_n = {thrust_max}, got {thrust_min}"
                )),
            ));
        }
        Ok(Self {
            position_period: s.position_period_s,
            pos_p: s.pos_p.into(),
            vel_p: s.vel_p.into(),
            vel_i: s.vel_i.into(),
            vel_d: s.vel_d.into(),
            vel_d_cutoff_hz: s.vel_d_cutoff_hz,
            vel_max_xy: s.vel_max_xy_m_s,
            vel_max_up: s.vel_max_up_m_s,
            vel_max_down: s.vel_max_down_m_s,
            tilt_max: s.tilt_max_rad,
            thrust_xy_margin: s.thrust_xy_margin,
            anti_windup: s.anti_windup,
            thrust_min,
            thrust_max,
            att_p: s.att_p.into(),
            yaw_weight: s.yaw_weight,
            rate_max: s.rate_max_rad_s.into(),
            rate_p: s.rate_p.into(),
            rate_i: s.rate_i.into(),
            rate_d: s.rate_d.into(),
            rate_ff: s.rate_ff.into(),
            rate_int_limit: s.rate_int_limit,
            rate_d_cutoff_hz: s.rate_d_cutoff_hz,
            authority: authority.into(),
            indi_rate_gain: s.indi.rate_gain.into(),
        })
    }

    /// S [N·m per normalised torque].
    pub fn authority(&self) -> Vector3<f64> {
        self.authority
    }

    /// The thrust range [T_min, T_max] \[N\].
    pub fn thrust_range(&self) -> (f64, f64) {
        (self.thrust_min, self.thrust_max)
    }

    /// The tilt limit θ_max \[rad\].
    pub fn tilt_max(&self) -> f64 {
        self.tilt_max
    }

    /// The velocity limits (xy, up, down) \[m/s\].
    pub fn velocity_limits(&self) -> (f64, f64, f64) {
        (self.vel_max_xy, self.vel_max_up, self.vel_max_down)
    }

    /// The rate limits \[rad/s\].
    pub fn rate_max(&self) -> Vector3<f64> {
        self.rate_max
    }

    /// The attitude loop's gains.
    pub(super) fn attitude_gains(&self) -> AttitudeGains {
        AttitudeGains {
            p: self.att_p,
            yaw_weight: self.yaw_weight,
            rate_max: self.rate_max,
        }
    }

    /// The rate loop's gains.
    pub(super) fn rate_gains(&self) -> RateGains {
        RateGains {
            p: self.rate_p,
            i: self.rate_i,
            d: self.rate_d,
            ff: self.rate_ff,
            int_limit: self.rate_int_limit,
            authority: self.authority,
        }
    }
}
