//! PX4's rate loop (S38, `rate_control.cpp`): a PID on the body rate in PX4's normalised torque
//! (derivative on the filtered gyro derivative, feed-forward on the set-point), scaled to N·m
//! by the torque authority; the integrator's rules: attenuated for large errors, clamped, and
//! frozen in the direction of a saturated axis.

use crate::control::butterworth::{Butterworth3, ButterworthCoefficients};
use crate::error::ParamError;
use crate::signals::Limit;
use nalgebra::Vector3;

/// 400°/s \[rad/s\]: the error at which the integrator stops integrating.
const I_FACTOR_RATE: f64 = 400.0 * std::f64::consts::PI / 180.0;

/// The rate loop's gains, in PX4's normalised torque.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RateGains {
    /// K_P [norm/(rad/s)].
    pub p: Vector3<f64>,
    /// K_I [norm/rad].
    pub i: Vector3<f64>,
    /// K_D [norm/(rad/s²)].
    pub d: Vector3<f64>,
    /// K_FF [norm/(rad/s)].
    pub ff: Vector3<f64>,
    /// |I_ω| limit [norm].
    pub int_limit: f64,
    /// S: N·m per unit of normalised torque (roll, pitch, yaw).
    pub authority: Vector3<f64>,
}

/// The rate PID's state.
#[derive(Debug, Clone, PartialEq)]
pub struct Px4Rate {
    gains: RateGains,
    h: f64,
    derivative: Butterworth3,
    last_rate: Option<Vector3<f64>>,
    integral: Vector3<f64>,
}

impl Px4Rate {
    /// The loop of `gains` with its derivative filtered at `cutoff_hz`, run every `h` \[s\].
    ///
    /// # Errors
    /// A cut-off not in (0, 1/(2h)).
    pub fn new(gains: RateGains, cutoff_hz: f64, h: f64) -> Result<Self, ParamError> {
        Ok(Self {
            gains,
            h,
            derivative: Butterworth3::new(ButterworthCoefficients::new(cutoff_hz, h)?),
            last_rate: None,
            integral: Vector3::zeros(),
        })
    }

    /// Zeroes the integrator and the filter.
    pub fn reset(&mut self) {
        self.derivative.reset();
        self.last_rate = None;
        self.integral = Vector3::zeros();
    }

    /// I_ω [norm].
    pub fn integral(&self) -> Vector3<f64> {
        self.integral
    }

    /// The body torque \[N·m\] for set-point `rate_sp` and gyro `rate` \[rad/s\]; `saturated`:
    /// the signed torque saturation of the last command (τx, τy, τz).
    pub fn update(
        &mut self,
        rate_sp: &Vector3<f64>,
        rate: &Vector3<f64>,
        saturated: [Limit; 3],
    ) -> Vector3<f64> {
        let g = &self.gains;
        let raw = match self.last_rate {
            Some(last) => (rate - last) / self.h,
            None => Vector3::zeros(),
        };
        self.last_rate = Some(*rate);
        let accel = self.derivative.update(&raw);
        let e = rate_sp - rate;
        let torque = g.p.component_mul(&e) + self.integral - g.d.component_mul(&accel)
            + g.ff.component_mul(rate_sp);
        for i in 0..3 {
            let mut ei = e[i];
            match saturated[i] {
                Limit::Upper => ei = ei.min(0.0),
                Limit::Lower => ei = ei.max(0.0),
                Limit::Free => {}
            }
            let f = ei / I_FACTOR_RATE;
            let factor = (1.0 - f * f).max(0.0);
            let next = self.integral[i] + factor * g.i[i] * ei * self.h;
            if next.is_finite() {
                self.integral[i] = next.clamp(-g.int_limit, g.int_limit);
            }
        }
        torque.component_mul(&g.authority)
    }
}
