//! The second-order Butterworth low-pass of the INDI loop (S39) and PX4's derivative filters
//! (S35, S38): one filter per vector channel, bilinear transform with pre-warping, as the
//! Paparazzi and Crazyflie firmware write it.

use crate::error::{check, ParamError, Rule};
use nalgebra::Vector3;

/// The coefficients of (S39) for cut-off `f_c` \[Hz\] at sample step `h` \[s\]:
/// K = tan(π f_c h), poly = K² + √2 K + 1, b0 = K²/poly, b1 = 2 b0, b2 = b0,
/// a1 = 2(K² − 1)/poly, a2 = (K² − √2 K + 1)/poly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ButterworthCoefficients {
    b0: f64,
    b1: f64,
    b2: f64,
    a1: f64,
    a2: f64,
}

impl ButterworthCoefficients {
    /// The coefficients for cut-off `cutoff_hz` at step `h` \[s\].
    ///
    /// # Errors
    /// `cutoff_hz` or `h` not finite and > 0, or the cut-off at or above the Nyquist frequency
    /// 1/(2h) (named `cutoff_hz`).
    pub fn new(cutoff_hz: f64, h: f64) -> Result<Self, ParamError> {
        check::positive("cutoff_hz", cutoff_hz)?;
        check::positive("step", h)?;
        let nyquist = 0.5 / h;
        // f_c h < 1/2 (below Nyquist), formed as a product so that a huge f_c with a tiny h
        // does not overflow.
        let ratio = cutoff_hz * h;
        if ratio >= 0.5 {
            return Err(ParamError::new(
                "cutoff_hz",
                Rule::OutOfRange {
                    value: cutoff_hz,
                    range: format!("(0, {nyquist}) Hz (below the Nyquist frequency of the loop)"),
                },
            ));
        }
        let k = (std::f64::consts::PI * ratio).tan();
        let s2 = std::f64::consts::SQRT_2;
        let poly = k * k + s2 * k + 1.0;
        let b0 = k * k / poly;
        if !(b0.is_finite() && b0 > 0.0 && poly.is_finite()) {
            return Err(ParamError::new(
                "cutoff_hz",
                Rule::Other(format!(
                    "gives no usable filter at a step of {h} s (f_c h = {ratio})"
                )),
            ));
        }
        Ok(Self {
            b0,
            b1: 2.0 * b0,
            b2: b0,
            a1: 2.0 * (k * k - 1.0) / poly,
            a2: (k * k - s2 * k + 1.0) / poly,
        })
    }

    /// [b0, b1, b2, a1, a2].
    pub fn values(&self) -> [f64; 5] {
        [self.b0, self.b1, self.b2, self.a1, self.a2]
    }
}

/// A second-order Butterworth on each of three channels:
/// y_k = b0 x_k + b1 x_{k−1} + b2 x_{k−2} − a1 y_{k−1} − a2 y_{k−2}. Its state starts at the
/// first input (x and y histories equal to it), so a constant input passes without a transient.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Butterworth3 {
    c: ButterworthCoefficients,
    x1: Vector3<f64>,
    x2: Vector3<f64>,
    y1: Vector3<f64>,
    y2: Vector3<f64>,
    started: bool,
}

impl Butterworth3 {
    /// A filter with coefficients `c`, not started.
    pub fn new(c: ButterworthCoefficients) -> Self {
        Self {
            c,
            x1: Vector3::zeros(),
            x2: Vector3::zeros(),
            y1: Vector3::zeros(),
            y2: Vector3::zeros(),
            started: false,
        }
    }

    /// Forgets its history: the next input starts it.
    pub fn reset(&mut self) {
        self.started = false;
    }

    /// The last output (zero before the first input).
    pub fn output(&self) -> Vector3<f64> {
        self.y1
    }

    /// Filters one sample and returns y_k.
    #[inline]
    pub fn update(&mut self, x: &Vector3<f64>) -> Vector3<f64> {
        if !self.started {
            self.x1 = *x;
            self.x2 = *x;
            self.y1 = *x;
            self.y2 = *x;
            self.started = true;
        }
        let c = &self.c;
        let y = x * c.b0 + self.x1 * c.b1 + self.x2 * c.b2 - self.y1 * c.a1 - self.y2 * c.a2;
        self.x2 = self.x1;
        self.x1 = *x;
        self.y2 = self.y1;
        self.y1 = y;
        y
    }
}

/// PX4's first-order low-pass derivative (`BlockDerivative`, S35): the backward difference of
/// the input through y_k = y_{k−1} + α (d_k − y_{k−1}), α = h/(h + 1/(2π f_c)); zero at the
/// first sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LowPassDerivative {
    alpha: f64,
    h: f64,
    last: Option<Vector3<f64>>,
    y: Vector3<f64>,
}

impl LowPassDerivative {
    /// The derivative filtered at `cutoff_hz`, sampled every `h` \[s\].
    ///
    /// # Errors
    /// `cutoff_hz` or `h` not finite and > 0.
    pub fn new(cutoff_hz: f64, h: f64) -> Result<Self, ParamError> {
        check::positive("cutoff_hz", cutoff_hz)?;
        check::positive("step", h)?;
        let tau = 1.0 / (2.0 * std::f64::consts::PI * cutoff_hz);
        Ok(Self {
            alpha: h / (h + tau),
            h,
            last: None,
            y: Vector3::zeros(),
        })
    }

    /// Forgets its history.
    pub fn reset(&mut self) {
        self.last = None;
        self.y = Vector3::zeros();
    }

    /// The filtered derivative after input `x`.
    #[inline]
    pub fn update(&mut self, x: &Vector3<f64>) -> Vector3<f64> {
        if let Some(last) = self.last {
            let d = (x - last) / self.h;
            self.y += (d - self.y) * self.alpha;
        }
        self.last = Some(*x);
        self.y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coefficients_match_a_hand_computation() {
        // f_c = 8 Hz at 1 kHz: K = tan(0.008π) = 0.0251380…; worked out separately:
        let c = ButterworthCoefficients::new(8.0, 0.001).unwrap().values();
        let k = (0.008 * std::f64::consts::PI).tan();
        assert!((k - 0.025_138_0).abs() < 1e-7);
        let poly = k * k + 2f64.sqrt() * k + 1.0;
        // b0, a1, a2 by Python's math module.
        assert!((c[0] - 6.098_547_187_172_994e-4).abs() < 1e-15, "{c:?}");
        assert_eq!(c[1], 2.0 * c[0]);
        assert_eq!(c[2], c[0]);
        assert!((c[3] + 1.928_942_263_252_033_4).abs() < 1e-13);
        assert!((c[4] - 0.931_381_682_126_902_5).abs() < 1e-13);
        assert!((c[3] - 2.0 * (k * k - 1.0) / poly).abs() < 1e-15);
        // DC gain 1: (b0 + b1 + b2)/(1 + a1 + a2) = 1.
        let dc = (c[0] + c[1] + c[2]) / (1.0 + c[3] + c[4]);
        assert!((dc - 1.0).abs() < 1e-12);
        assert!(ButterworthCoefficients::new(500.0, 0.001).is_err());
        assert!(ButterworthCoefficients::new(-1.0, 0.001).is_err());
    }

    #[test]
    fn gain_at_the_cutoff_is_minus_3_db_and_constants_pass() {
        let h = 0.001;
        let fc = 20.0;
        let c = ButterworthCoefficients::new(fc, h).unwrap();
        let mut f = Butterworth3::new(c);
        // A constant passes from the first sample (the state starts at it).
        for _ in 0..5 {
            assert_eq!(
                f.update(&Vector3::new(2.0, -1.0, 0.5)),
                Vector3::new(2.0, -1.0, 0.5)
            );
        }
        // A sine at f_c comes out with amplitude 1/√2 (the bilinear map is pre-warped there).
        f.reset();
        let mut peak: f64 = 0.0;
        for k in 0..20_000 {
            let x = (2.0 * std::f64::consts::PI * fc * k as f64 * h).sin();
            let y = f.update(&Vector3::new(x, 0.0, 0.0));
            if k > 10_000 {
                peak = peak.max(y.x.abs());
            }
        }
        assert!((peak - 0.5f64.sqrt()).abs() < 2e-3, "{peak}");
    }

    #[test]
    fn the_derivative_of_a_ramp_settles_at_its_slope() {
        let mut d = LowPassDerivative::new(5.0, 0.01).unwrap();
        assert_eq!(d.update(&Vector3::zeros()), Vector3::zeros());
        let mut y = Vector3::zeros();
        for k in 1..200 {
            y = d.update(&Vector3::new(3.0 * k as f64 * 0.01, 0.0, 0.0));
        }
        assert!((y.x - 3.0).abs() < 1e-9, "{y}");
    }
}
