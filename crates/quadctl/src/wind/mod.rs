//! Wind (S28): w(t) = w̄ + w_turb(t) + Σ gust profiles, inertial frame [m/s].
//!
//! The gusts use the `step`, `pulse` and `sine` profiles of the disturbances (S10)
//! ([`crate::model::Profile`]) on the channels x, y, z [m/s]; the turbulence is Dryden's (S29,
//! [`dryden`]). A [`WindField`] is sampled once per plant step, in order, and held over the step
//! (`docs/simulation.md` step 5); it allocates nothing when sampled.

pub mod dryden;

pub use dryden::{DrydenParams, DrydenScales, DrydenTurbulence};

use crate::error::{check, ConfigError};
use crate::model::Profile;
use nalgebra::Vector3;

/// A wind channel: an inertial axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum WindAxis {
    /// Inertial x [m/s].
    X,
    /// Inertial y [m/s].
    Y,
    /// Inertial z (up) [m/s].
    Z,
}

impl WindAxis {
    /// 0, 1, 2 for x, y, z.
    pub fn index(self) -> usize {
        match self {
            WindAxis::X => 0,
            WindAxis::Y => 1,
            WindAxis::Z => 2,
        }
    }
}

/// One wind gust: a profile [m/s] on an axis (`[[wind.gust]]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindGust {
    /// The axis it blows along.
    pub axis: WindAxis,
    /// Its time profile (times in plant steps), values in m/s.
    pub profile: Profile,
}

/// The description of a scenario's wind (`[wind]`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WindSpec {
    /// Mean wind w̄ [m/s], inertial (`mean_m_s`, default 0).
    pub mean: Vector3<f64>,
    /// Gust profiles, added up.
    pub gusts: Vec<WindGust>,
    /// Dryden turbulence, or none.
    pub turbulence: Option<DrydenParams>,
}

/// The wind a run samples: mean + gusts + turbulence (S28).
#[derive(Debug, Clone)]
pub struct WindField {
    mean: Vector3<f64>,
    gusts: Vec<WindGust>,
    turbulence: Option<DrydenTurbulence>,
}

impl WindField {
    /// No wind at all.
    pub fn calm() -> Self {
        Self {
            mean: Vector3::zeros(),
            gusts: Vec::new(),
            turbulence: None,
        }
    }

    /// The wind of `spec`, sampled every plant step `h` [s].
    ///
    /// # Errors
    /// A non-finite mean wind (`wind.mean_m_s`) or gust value (`wind.gust[i]`), or invalid
    /// turbulence parameters (see [`DrydenTurbulence::new`]).
    pub fn new(spec: &WindSpec, h: f64) -> Result<Self, ConfigError> {
        check::finite_all("wind.mean_m_s", spec.mean.as_slice())?;
        for (i, g) in spec.gusts.iter().enumerate() {
            let numbers = match g.profile {
                Profile::Step { value, .. } | Profile::Pulse { value, .. } => [value, 0.0, 0.0],
                Profile::Sine {
                    amplitude,
                    frequency_hz,
                    phase_rad,
                    ..
                } => [amplitude, frequency_hz, phase_rad],
            };
            check::finite_all(&format!("wind.gust[{i}]"), &numbers)?;
        }
        let turbulence = spec
            .turbulence
            .as_ref()
            .map(|p| DrydenTurbulence::new(p, &spec.mean, h))
            .transpose()?;
        Ok(Self {
            mean: spec.mean,
            gusts: spec.gusts.clone(),
            turbulence,
        })
    }

    /// The mean wind w̄ [m/s].
    pub fn mean(&self) -> &Vector3<f64> {
        &self.mean
    }

    /// The turbulence generator, if any.
    pub fn turbulence(&self) -> Option<&DrydenTurbulence> {
        self.turbulence.as_ref()
    }

    /// Back to the start of the run (the same turbulence sequence again).
    pub fn reset(&mut self) {
        if let Some(t) = self.turbulence.as_mut() {
            t.reset();
        }
    }

    /// w at plant step `k`, t = k h [s], inertial [m/s]; the turbulence advances one step. Call
    /// once per plant step, k = 0, 1, 2, … in order, after [`WindField::reset`].
    #[inline]
    pub fn sample(&mut self, k: u64, t: f64) -> Vector3<f64> {
        let mut w = self.mean;
        for g in &self.gusts {
            w[g.axis.index()] += g.profile.value(k, t);
        }
        if let Some(turb) = self.turbulence.as_mut() {
            w += turb.next_velocity();
        }
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_and_gusts_add_up_on_their_axes() {
        let spec = WindSpec {
            mean: Vector3::new(2.0, 0.0, 0.0),
            gusts: vec![
                WindGust {
                    axis: WindAxis::Y,
                    profile: Profile::Step {
                        value: 1.5,
                        start: 2,
                    },
                },
                WindGust {
                    axis: WindAxis::X,
                    profile: Profile::Pulse {
                        value: -0.5,
                        start: 1,
                        end: 3,
                    },
                },
            ],
            turbulence: None,
        };
        let mut wind = WindField::new(&spec, 0.1).unwrap();
        let w: Vec<Vector3<f64>> = (0..4).map(|k| wind.sample(k, k as f64 * 0.1)).collect();
        assert_eq!(w[0], Vector3::new(2.0, 0.0, 0.0));
        assert_eq!(w[1], Vector3::new(1.5, 0.0, 0.0));
        assert_eq!(w[2], Vector3::new(1.5, 1.5, 0.0));
        assert_eq!(w[3], Vector3::new(2.0, 1.5, 0.0));
        assert_eq!(WindField::calm().sample(7, 0.7), Vector3::zeros());
    }

    #[test]
    fn bad_wind_is_refused_with_its_key() {
        let mut spec = WindSpec {
            mean: Vector3::new(f64::NAN, 0.0, 0.0),
            ..WindSpec::default()
        };
        assert_eq!(
            WindField::new(&spec, 1e-3).unwrap_err().key,
            "wind.mean_m_s[0]"
        );
        spec.mean = Vector3::zeros();
        spec.turbulence = Some(DrydenParams::new(1.0, 7.7, 0));
        assert_eq!(
            WindField::new(&spec, 1e-3).unwrap_err().key,
            "wind.turbulence.altitude_m"
        );
    }
}
