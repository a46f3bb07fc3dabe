//! Motion capture (S44): position, velocity and attitude with white noise of per-sample standard
//! deviations σ_p, σ_v, σ_att, the attitude perturbed on the right (q ⊗ exp(δθ), δθ ~ N(0,
//! σ_att² I) in the body frame), and dropouts: with probability `dropout_prob` a sample is lost
//! (the estimator keeps the last one). Its latency is the sensing stage's
//! ([`super::MocapImu`]): a sample taken at t reaches the estimator at t + latency.

use super::noise::{self, MOCAP_ATTITUDE, MOCAP_DROPOUT, MOCAP_POSITION, MOCAP_VELOCITY};
use crate::error::{check, ParamError, Rule};
use crate::signals::TrueState;
use nalgebra::{UnitQuaternion, Vector3};
use rand_chacha::ChaCha8Rng;

/// σ_p by default \[m\].
pub const POSITION_SIGMA: f64 = 0.5e-3;
/// σ_v by default \[m/s\].
pub const VELOCITY_SIGMA: f64 = 5e-3;
/// σ_att by default \[rad\].
pub const ATTITUDE_SIGMA: f64 = 0.5e-3;
/// The motion capture's rate by default \[Hz\].
pub const RATE_HZ: f64 = 100.0;

/// The motion capture's noise (S44), named as the keys of `[sensors.mocap]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MocapParams {
    /// σ_p \[m\], per sample.
    pub position_sigma_m: f64,
    /// σ_v \[m/s\], per sample.
    pub velocity_sigma_m_s: f64,
    /// σ_att \[rad\], per sample and axis.
    pub attitude_sigma_rad: f64,
    /// Probability that a sample is lost, in [0, 1).
    pub dropout_prob: f64,
}

impl Default for MocapParams {
    /// The defaults of (S44): a good motion-capture system, no dropouts.
    fn default() -> Self {
        Self {
            position_sigma_m: POSITION_SIGMA,
            velocity_sigma_m_s: VELOCITY_SIGMA,
            attitude_sigma_rad: ATTITUDE_SIGMA,
            dropout_prob: 0.0,
        }
    }
}

impl MocapParams {
    /// No noise, no dropouts.
    pub fn exact() -> Self {
        Self {
            position_sigma_m: 0.0,
            velocity_sigma_m_s: 0.0,
            attitude_sigma_rad: 0.0,
            dropout_prob: 0.0,
        }
    }

    /// σ's ≥ 0, the dropout probability in [0, 1).
    ///
    /// # Errors
    /// A [`ParamError`] naming the parameter.
    pub fn validate(&self) -> Result<(), ParamError> {
        check::non_negative("position_sigma_m", self.position_sigma_m)?;
        check::non_negative("velocity_sigma_m_s", self.velocity_sigma_m_s)?;
        check::non_negative("attitude_sigma_rad", self.attitude_sigma_rad)?;
        let p = check::finite("dropout_prob", self.dropout_prob)?;
        if !(0.0..1.0).contains(&p) {
            return Err(ParamError::new(
                "dropout_prob",
                Rule::OutOfRange {
                    value: p,
                    range: "[0, 1)".into(),
                },
            ));
        }
        Ok(())
    }
}

/// One motion-capture sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MocapSample {
    /// The plant step it was taken at.
    pub step: u64,
    /// Position \[m\].
    pub position: Vector3<f64>,
    /// Velocity \[m/s\].
    pub velocity: Vector3<f64>,
    /// Attitude, body → inertial.
    pub attitude: UnitQuaternion<f64>,
}

/// The motion capture of (S44) with its streams.
#[derive(Debug, Clone)]
pub struct Mocap {
    params: MocapParams,
    seed: u64,
    position: [ChaCha8Rng; 3],
    velocity: [ChaCha8Rng; 3],
    attitude: [ChaCha8Rng; 3],
    dropout: ChaCha8Rng,
}

impl Mocap {
    /// A motion capture of `params` drawing from `seed`'s streams.
    ///
    /// # Errors
    /// A [`ParamError`] naming the parameter ([`MocapParams::validate`]).
    pub fn new(params: &MocapParams, seed: u64) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self {
            params: *params,
            seed,
            position: noise::axes(seed, MOCAP_POSITION),
            velocity: noise::axes(seed, MOCAP_VELOCITY),
            attitude: noise::axes(seed, MOCAP_ATTITUDE),
            dropout: noise::stream(seed, MOCAP_DROPOUT),
        })
    }

    /// Back to the streams' starts.
    pub fn reset(&mut self) {
        if let Ok(fresh) = Self::new(&self.params, self.seed) {
            *self = fresh;
        }
    }

    /// Its parameters.
    pub fn params(&self) -> &MocapParams {
        &self.params
    }

    /// The sample of `state` taken at plant step `step`, or `None` when it is lost. The noise
    /// is drawn whether or not the sample is lost (so the dropout probability does not change
    /// the other draws).
    #[inline]
    pub fn capture(&mut self, step: u64, state: &TrueState) -> Option<MocapSample> {
        let p = &self.params;
        let body = &state.body;
        let mut position = body.position;
        let mut velocity = body.velocity;
        let mut dtheta = Vector3::zeros();
        for i in 0..3 {
            position[i] += p.position_sigma_m * noise::normal(&mut self.position[i]);
            velocity[i] += p.velocity_sigma_m_s * noise::normal(&mut self.velocity[i]);
            dtheta[i] = p.attitude_sigma_rad * noise::normal(&mut self.attitude[i]);
        }
        let lost = noise::uniform(&mut self.dropout) < p.dropout_prob;
        // exp(0) is the identity exactly, and q ⊗ 1 is q bit for bit.
        let attitude = body.attitude * noise::rotation_exp(&dtheta);
        (!lost).then_some(MocapSample {
            step,
            position,
            velocity,
            attitude,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::PlantState;

    fn state() -> TrueState {
        TrueState::new(
            PlantState::from_euler(
                Vector3::new(1.0, 2.0, 3.0),
                Vector3::new(0.1, 0.2, 0.3),
                Vector3::new(0.1, -0.2, 0.3),
                Vector3::zeros(),
            ),
            None,
        )
    }

    #[test]
    fn exact_motion_capture_returns_the_state_bit_for_bit() {
        let mut m = Mocap::new(&MocapParams::exact(), 3).unwrap();
        let s = m.capture(7, &state()).unwrap();
        let b = state().body;
        assert_eq!(s.step, 7);
        assert_eq!(
            (s.position, s.velocity, s.attitude),
            (b.position, b.velocity, b.attitude)
        );
    }

    #[test]
    fn bad_parameters_are_named() {
        for (p, name) in [
            (
                MocapParams {
                    position_sigma_m: -1e-3,
                    ..Default::default()
                },
                "position_sigma_m",
            ),
            (
                MocapParams {
                    velocity_sigma_m_s: f64::INFINITY,
                    ..Default::default()
                },
                "velocity_sigma_m_s",
            ),
            (
                MocapParams {
                    attitude_sigma_rad: -0.1,
                    ..Default::default()
                },
                "attitude_sigma_rad",
            ),
            (
                MocapParams {
                    dropout_prob: 1.0,
                    ..Default::default()
                },
                "dropout_prob",
            ),
            (
                MocapParams {
                    dropout_prob: -0.1,
                    ..Default::default()
                },
                "dropout_prob",
            ),
        ] {
            assert_eq!(Mocap::new(&p, 0).unwrap_err().name, name);
        }
    }
}
