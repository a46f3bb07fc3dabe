//! The per-axis linear Kalman filter of (S46): state x = [p, v] on one inertial axis, predicted
//! with the IMU's acceleration a (its specific force rotated to the inertial frame, gravity
//! removed) over the IMU interval Δt, corrected by a motion-capture position z:
//!
//! ```text
//! predict:  x ← F x + G a,  P ← F P Fᵀ + σ_a² G Gᵀ,   F = [1 Δt; 0 1],  G = [Δt²/2; Δt]
//! correct:  S = P₀₀ + σ_p²,  K = P[:,0] / S,  x ← x + K (z − p),  P ← (I − K H) P
//! ```
//!
//! σ_a = N_a √f_s is the accelerometer's per-sample noise (S43), held over the interval, so the
//! velocity's variance grows by N_a² Δt per sample as the IMU's density says; σ_p the motion
//! capture's per-sample position noise (S44). P is held as its three distinct entries.

/// One axis: position, velocity and their covariance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisKalman {
    /// Position \[m\].
    pub p: f64,
    /// Velocity \[m/s\].
    pub v: f64,
    /// Covariance entries P₀₀ \[m²\], P₀₁ \[m²/s\], P₁₁ \[m²/s²\].
    pub cov: [f64; 3],
}

impl AxisKalman {
    /// At `p` \[m\], `v` \[m/s\] with variances `var_p` \[m²\], `var_v` \[m²/s²\].
    pub fn new(p: f64, v: f64, var_p: f64, var_v: f64) -> Self {
        Self {
            p,
            v,
            cov: [var_p, 0.0, var_v],
        }
    }

    /// One prediction over `dt` \[s\] with acceleration `a` \[m/s²\] of per-sample variance
    /// `var_a` \[m²/s⁴\].
    #[inline]
    pub fn predict(&mut self, a: f64, dt: f64, var_a: f64) {
        let half_dt2 = 0.5 * dt * dt;
        self.p += self.v * dt + half_dt2 * a;
        self.v += a * dt;
        let [p00, p01, p11] = self.cov;
        // F P Fᵀ, then + var_a G Gᵀ.
        let n00 = p00 + 2.0 * dt * p01 + dt * dt * p11;
        let n01 = p01 + dt * p11;
        self.cov = [
            n00 + var_a * half_dt2 * half_dt2,
            n01 + var_a * half_dt2 * dt,
            p11 + var_a * dt * dt,
        ];
    }

    /// One correction with the position `z` \[m\] of variance `var_z` \[m²\]; returns the
    /// innovation z − p \[m\].
    #[inline]
    pub fn correct(&mut self, z: f64, var_z: f64) -> f64 {
        let [p00, p01, p11] = self.cov;
        let innovation = z - self.p;
        let s = p00 + var_z;
        if s > 0.0 {
            let (k0, k1) = (p00 / s, p01 / s);
            self.p += k0 * innovation;
            self.v += k1 * innovation;
            self.cov = [p00 - k0 * p00, p01 - k0 * p01, p11 - k1 * p01];
        } else {
            // Nothing uncertain and an exact measurement: take it.
            self.p = z;
        }
        innovation
    }

    /// The normalised estimation error squared eᵀ P⁻¹ e of the error e = (p̂ − p, v̂ − v)
    /// against the truth `p` \[m\], `v` \[m/s\] (the filter's consistency, NEES).
    pub fn nees(&self, p: f64, v: f64) -> f64 {
        let (e0, e1) = (self.p - p, self.v - v);
        let [a, b, c] = self.cov;
        let det = a * c - b * b;
        (c * e0 * e0 - 2.0 * b * e0 * e1 + a * e1 * e1) / det
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prediction_is_constant_acceleration_and_covariance_is_f_p_ft_plus_q() {
        let mut k = AxisKalman::new(1.0, 2.0, 0.5, 0.25);
        k.cov[1] = 0.1;
        k.predict(3.0, 0.1, 4.0);
        assert!((k.p - (1.0 + 0.2 + 0.5 * 0.01 * 3.0)).abs() < 1e-15);
        assert!((k.v - 2.3).abs() < 1e-15);
        // By hand: F P Fᵀ = [0.5 + 0.02 + 0.0025, 0.1 + 0.025; ·, 0.25], Q = 4 [2.5e-5, 5e-4; ·, 0.01].
        let want = [0.5225 + 4.0 * 2.5e-5, 0.125 + 4.0 * 5e-4, 0.25 + 0.04];
        for (a, b) in k.cov.iter().zip(want) {
            assert!((a - b).abs() < 1e-15, "{a} {b}");
        }
    }

    #[test]
    fn correction_is_the_scalar_kalman_update() {
        let mut k = AxisKalman::new(0.0, 0.0, 1.0, 2.0);
        k.cov[1] = 0.5;
        let innovation = k.correct(3.0, 1.0);
        assert_eq!(innovation, 3.0);
        // K = [1, 0.5] / 2, x = [1.5, 0.75], P = [0.5, 0.25, 2 − 0.125].
        assert_eq!((k.p, k.v), (1.5, 0.75));
        assert_eq!(k.cov, [0.5, 0.25, 1.875]);
        assert!((k.nees(1.5, 0.75)).abs() < 1e-15);
        // An exact state and an exact measurement: the measurement is taken.
        let mut exact = AxisKalman::new(0.0, 1.0, 0.0, 0.0);
        exact.correct(0.5, 0.0);
        assert_eq!((exact.p, exact.v), (0.5, 1.0));
    }
}
