//! Incremental nonlinear dynamic inversion of the angular acceleration (S39–S40): the inner
//! loop that `se3.inner = "indi"` and `px4.rate = "indi"` put in place of a PD or PID law.
//!
//! τ_cmd = τ_f + J (α_d − ω̇_f): the torque produced, filtered, plus the design inertia times
//! the angular acceleration still missing. Gyro and produced torque go through the same
//! second-order Butterworth (S39) so both are equally delayed; ω̇_f is the backward difference
//! of the filtered gyro, (ω_f,k − ω_f,k−1)/h (as Paparazzi's `stabilization_indi_simple`).
//! The torque produced is, where the measurement carries rotor speeds, the moment rows of the
//! nominal rotor model applied to them (k_η A Ω², without aerodynamics, S25); elsewhere, the
//! body torque the actuator feedback reports as applied (after the actuator's clamp).

use super::butterworth::{Butterworth3, ButterworthCoefficients};
use crate::error::{check, ParamError};
use crate::signals::Measurement;
use nalgebra::{Matrix3, Matrix3x4, Vector3};

/// The INDI inner loop's state: its filters and what it knows of the vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Indi {
    inertia: Matrix3<f64>,
    rotor_moments: Option<Matrix3x4<f64>>,
    tau_f: Vector3<f64>,
    gyro: Butterworth3,
    torque: Butterworth3,
    h: f64,
    last_rate: Option<Vector3<f64>>,
    alpha_filtered: Vector3<f64>,
}

impl Indi {
    /// The loop with cut-off `cutoff_hz` at step `h` \[s\], design inertia `inertia` [kg·m²]
    /// and, for a vehicle whose rotor speeds are measured, the moment rows k_η·A[1..4, :] of the
    /// nominal rotor model [N·m/(rad/s)²].
    ///
    /// # Errors
    /// A cut-off not in (0, 1/(2h)), a step not > 0, an inertia or rotor model not finite.
    pub fn new(
        cutoff_hz: f64,
        h: f64,
        inertia: Matrix3<f64>,
        rotor_moments: Option<Matrix3x4<f64>>,
    ) -> Result<Self, ParamError> {
        let c = ButterworthCoefficients::new(cutoff_hz, h)?;
        check::finite_all("inertia", inertia.as_slice())?;
        if let Some(m) = &rotor_moments {
            check::finite_all("rotor_moments", m.as_slice())?;
        }
        Ok(Self {
            inertia,
            rotor_moments,
            tau_f: Vector3::zeros(),
            gyro: Butterworth3::new(c),
            torque: Butterworth3::new(c),
            h,
            last_rate: None,
            alpha_filtered: Vector3::zeros(),
        })
    }

    /// Forgets the filters' history.
    pub fn reset(&mut self) {
        self.gyro.reset();
        self.torque.reset();
        self.last_rate = None;
        self.alpha_filtered = Vector3::zeros();
        self.tau_f = Vector3::zeros();
    }

    /// The torque produced now, as (S40) reads it from `m`: the rotor model on measured rotor
    /// speeds, else the applied body torque of the feedback \[N·m\].
    #[inline]
    pub fn produced_torque(&self, m: &Measurement) -> Vector3<f64> {
        match (&self.rotor_moments, &m.rotor_speeds) {
            (Some(a), Some(w)) => a * w.component_mul(w),
            _ => m.feedback.torque_body,
        }
    }

    /// ω̇_f of the last update [rad/s²].
    pub fn alpha_filtered(&self) -> Vector3<f64> {
        self.alpha_filtered
    }

    /// The filtered body rate ω_f of the last update \[rad/s\].
    pub fn rate_filtered(&self) -> Vector3<f64> {
        self.gyro.output()
    }

    /// Filters the gyro and the torque produced (one sample each): τ_f, ω_f and ω̇_f.
    #[inline]
    pub fn observe(&mut self, m: &Measurement) {
        let produced = self.produced_torque(m);
        self.tau_f = self.torque.update(&produced);
        let rate_f = self.gyro.update(&m.body_rate);
        self.alpha_filtered = match self.last_rate {
            Some(last) => (rate_f - last) / self.h,
            None => Vector3::zeros(),
        };
        self.last_rate = Some(rate_f);
    }

    /// (S40): τ_cmd = τ_f + J (α_d − ω̇_f) for the angular acceleration `alpha_d` [rad/s²]
    /// asked, with the filters as [`Indi::observe`] left them.
    #[inline]
    pub fn command(&self, alpha_d: &Vector3<f64>) -> Vector3<f64> {
        self.tau_f + self.inertia * (alpha_d - self.alpha_filtered)
    }

    /// [`Indi::observe`] then [`Indi::command`].
    #[inline]
    pub fn torque(&mut self, alpha_d: &Vector3<f64>, m: &Measurement) -> Vector3<f64> {
        self.observe(m);
        self.command(alpha_d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::allocation::allocation_matrix;
    use crate::model::presets::VehiclePreset;
    use crate::model::PlantState;
    use crate::signals::{ActuatorFeedback, TrueState};
    use nalgebra::Vector4;

    fn measurement(
        rate: Vector3<f64>,
        speeds: Option<Vector4<f64>>,
        torque: Vector3<f64>,
    ) -> Measurement {
        let s = PlantState::from_euler(Vector3::zeros(), Vector3::zeros(), Vector3::zeros(), rate);
        let feedback = ActuatorFeedback {
            torque_body: torque,
            ..ActuatorFeedback::default()
        };
        Measurement::exact(0.0, &TrueState::new(s, speeds), feedback)
    }

    #[test]
    fn the_law_is_the_produced_torque_plus_j_times_the_missing_acceleration() {
        // (S40) with inputs held constant: the filters start at them, ω̇_f = 0, and
        // τ = τ_f + J α_d exactly.
        let j = Matrix3::from_diagonal(&Vector3::new(0.004, 0.005, 0.008));
        let mut indi = Indi::new(8.0, 0.001, j, None).unwrap();
        let m = measurement(
            Vector3::new(0.1, -0.2, 0.3),
            None,
            Vector3::new(0.05, -0.02, 0.01),
        );
        let alpha = Vector3::new(3.0, -1.0, 2.0);
        for _ in 0..5 {
            let tau = indi.torque(&alpha, &m);
            assert!(
                (tau - (Vector3::new(0.05, -0.02, 0.01) + j * alpha)).amax() < 1e-12,
                "{tau}"
            );
            assert!(indi.alpha_filtered().amax() < 1e-10);
        }
        // A rate ramp of 2 rad/s² on x: once the filter has settled ω̇_f = 2, so the law asks
        // J (α_d − 2) beyond the torque produced.
        indi.reset();
        let mut tau = Vector3::zeros();
        for k in 0..3000 {
            let m = measurement(
                Vector3::new(2.0 * k as f64 * 0.001, 0.0, 0.0),
                None,
                Vector3::zeros(),
            );
            tau = indi.torque(&alpha, &m);
        }
        assert!(
            (indi.alpha_filtered().x - 2.0).abs() < 1e-9,
            "{}",
            indi.alpha_filtered()
        );
        assert!((tau.x - 0.004 * (3.0 - 2.0)).abs() < 1e-11, "{tau}");
    }

    #[test]
    fn the_produced_torque_is_the_rotor_models_on_measured_speeds() {
        let r = VehiclePreset::Hummingbird.rotors();
        let a = allocation_matrix(&r.geometry, r.k_m / r.k_eta) * r.k_eta;
        let moments = a.fixed_rows::<3>(1).into_owned();
        let indi = Indi::new(8.0, 0.001, Matrix3::identity(), Some(moments)).unwrap();
        // Equal speeds: no torque. One rotor faster: its lever arm and spin, by hand.
        let hover = Vector4::repeat(469.2);
        let m = measurement(Vector3::zeros(), Some(hover), Vector3::new(9.0, 9.0, 9.0));
        assert!(indi.produced_torque(&m).amax() < 1e-12);
        let mut w = hover;
        w[0] = 500.0;
        let m = measurement(Vector3::zeros(), Some(w), Vector3::zeros());
        let df = r.k_eta * (500.0f64.powi(2) - 469.2f64.powi(2));
        let p = r.geometry.positions()[0];
        let s = r.geometry.spins()[0];
        let expected = Vector3::new(p.y * df, -p.x * df, s * r.k_m / r.k_eta * df);
        assert!(
            (indi.produced_torque(&m) - expected).amax() < 1e-12,
            "{}",
            indi.produced_torque(&m)
        );
        // Without measured speeds: the applied torque of the feedback.
        let indi = Indi::new(8.0, 0.001, Matrix3::identity(), None).unwrap();
        let m = measurement(Vector3::zeros(), Some(w), Vector3::new(0.1, 0.2, 0.3));
        assert_eq!(indi.produced_torque(&m), Vector3::new(0.1, 0.2, 0.3));
    }
}
