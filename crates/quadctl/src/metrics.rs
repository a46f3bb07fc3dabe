//! Performance indexes of a run (`docs/metrics.md`), computed from every row of its trace, and,
//! apart from them, the statistics of the measured control times (the one non-deterministic
//! output of a run, written to `timing.json`, not `metrics.json`).
//!
//! Errors are actual − reference: positions against the path at t_k, attitudes against ηr (the
//! filter output the attitude loop tracks), yaw wrapped. A diverged run uses the rows before
//! its first non-finite value, with T the time of the last row used.
//!
//! | index | definition |
//! | --- | --- |
//! | ISE | ∫₀ᵀ e² dt, trapezoidal rule on the rows |
//! | IAE | ∫₀ᵀ \|e\| dt, trapezoidal rule |
//! | RMSE | √(ISE / T) |
//! | final max error | max \|e\| over the rows with t ∈ [T − 4 s, T] |
//! | IADU | Σ \|u(k) − u(k−1)\| over the commanded U1 (after the controller's clamp) and τηa |
//! | saturation fractions | plant steps with an actuator clamp; position updates with the thrust / tilt limit |
//!
//! [`control_time`] gives the median and 99th percentile of one position / attitude update [µs];
//! [`file`] (feature `serde`) writes `metrics.json` and `timing.json`.

#[cfg(feature = "serde")]
pub mod file;

#[cfg(feature = "serde")]
pub use file::{MetricsFile, TerminationRecord, TimingFile};

use crate::analysis::Window;
use crate::sim::{ControlTimes, Trace, TraceRow};

pub use crate::analysis::usable_rows;

/// Length of the final window of `final_max_error` [s].
pub const FINAL_WINDOW_S: f64 = 4.0;

/// One value per coordinate x, y, z, φ, θ, ψ.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PerCoordinate {
    /// x [m-based unit].
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// φ [rad-based unit].
    pub phi: f64,
    /// θ.
    pub theta: f64,
    /// ψ.
    pub psi: f64,
}

impl PerCoordinate {
    /// From [x, y, z, φ, θ, ψ].
    pub fn from_array(a: [f64; 6]) -> Self {
        Self {
            x: a[0],
            y: a[1],
            z: a[2],
            phi: a[3],
            theta: a[4],
            psi: a[5],
        }
    }

    /// As [x, y, z, φ, θ, ψ].
    pub fn to_array(&self) -> [f64; 6] {
        [self.x, self.y, self.z, self.phi, self.theta, self.psi]
    }
}

/// One value per commanded input U1, τφ, τθ, τψ.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PerInput {
    /// U1 [N].
    pub thrust: f64,
    /// τφ [N·m].
    pub tau_phi: f64,
    /// τθ [N·m].
    pub tau_theta: f64,
    /// τψ [N·m].
    pub tau_psi: f64,
}

impl PerInput {
    /// As [U1, τφ, τθ, τψ].
    pub fn to_array(&self) -> [f64; 4] {
        [self.thrust, self.tau_phi, self.tau_theta, self.tau_psi]
    }
}

/// Median and 99th percentile [µs].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Percentiles {
    /// Median [µs].
    pub median: f64,
    /// 99th percentile [µs].
    pub p99: f64,
}

/// Control-time statistics.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ControlTime {
    /// One position-loop update.
    pub position: Percentiles,
    /// One attitude-loop update.
    pub attitude: Percentiles,
}

/// The indexes of one run.
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Metrics {
    /// T of the rows used [s].
    pub duration_s: f64,
    /// Integral square error [m²·s, rad²·s].
    pub ise: PerCoordinate,
    /// Integral absolute error [m·s, rad·s].
    pub iae: PerCoordinate,
    /// Root mean square error [m, rad].
    pub rmse: PerCoordinate,
    /// Max |error| over the last 4 s [m, rad].
    pub final_max_error: PerCoordinate,
    /// Integral of the absolute control increments [N, N·m].
    pub iadu: PerInput,
    /// Fraction of plant steps with an actuator clamp.
    pub actuator_saturation_fraction: f64,
    /// Fraction of position updates with U1 clamped by the controller.
    pub thrust_limit_fraction: f64,
    /// Fraction of position updates with ū scaled to the tilt limit.
    pub tilt_limit_fraction: f64,
}

fn errors(row: &TraceRow) -> [f64; 6] {
    let p = row.position_error();
    let a = row.attitude_error();
    [p.x, p.y, p.z, a.x, a.y, a.z]
}

fn inputs(row: &TraceRow) -> [f64; 4] {
    [
        row.thrust_cmd,
        row.torque_cmd.x,
        row.torque_cmd.y,
        row.torque_cmd.z,
    ]
}

/// Median and 99th percentile by the nearest-rank method (0 for no samples).
pub fn percentiles(samples: &[f64]) -> Percentiles {
    if samples.is_empty() {
        return Percentiles::default();
    }
    let mut sorted = samples.to_vec();
    sorted.sort_by(f64::total_cmp);
    let rank = |p: f64| {
        let r = (p * sorted.len() as f64).ceil() as usize;
        sorted[r.clamp(1, sorted.len()) - 1]
    };
    Percentiles {
        median: rank(0.5),
        p99: rank(0.99),
    }
}

/// Median and 99th percentile of the measured update times of each loop [µs] (0 for a loop
/// that was not timed).
pub fn control_time(times: &ControlTimes) -> ControlTime {
    ControlTime {
        position: percentiles(&times.position_us),
        attitude: percentiles(&times.attitude_us),
    }
}

/// Computes every index of `docs/metrics.md` from `trace`: a function of the trace alone, so
/// the same run gives bit-identical metrics.
pub fn compute(trace: &Trace) -> Metrics {
    let rows = usable_rows(trace);
    let mut m = Metrics::default();
    let (Some(first), Some(last)) = (rows.first(), rows.last()) else {
        return m;
    };
    m.duration_s = last.t - first.t;
    let mut ise = [0.0; 6];
    let mut iae = [0.0; 6];
    let mut iadu = [0.0; 4];
    let mut final_max = [0.0f64; 6];
    let mut prev_e = errors(first);
    let mut prev_u = inputs(first);
    let mut prev_t = first.t;
    for (k, row) in rows.iter().enumerate() {
        let e = errors(row);
        if k > 0 {
            let dt = row.t - prev_t;
            let u = inputs(row);
            for i in 0..6 {
                ise[i] += 0.5 * dt * (prev_e[i] * prev_e[i] + e[i] * e[i]);
                iae[i] += 0.5 * dt * (prev_e[i].abs() + e[i].abs());
            }
            for i in 0..4 {
                iadu[i] += (u[i] - prev_u[i]).abs();
            }
            prev_u = u;
        }
        prev_e = e;
        prev_t = row.t;
    }
    // The final window [T − 4 s, T], decided on step counts, not floats.
    for row in Window::Last(FINAL_WINDOW_S).rows(trace) {
        let e = errors(row);
        for i in 0..6 {
            final_max[i] = final_max[i].max(e[i].abs());
        }
    }
    let rmse = ise.map(|v| {
        if m.duration_s > 0.0 {
            (v / m.duration_s).sqrt()
        } else {
            0.0
        }
    });
    m.ise = PerCoordinate::from_array(ise);
    m.iae = PerCoordinate::from_array(iae);
    m.rmse = PerCoordinate::from_array(rmse);
    m.final_max_error = PerCoordinate::from_array(final_max);
    m.iadu = PerInput {
        thrust: iadu[0],
        tau_phi: iadu[1],
        tau_theta: iadu[2],
        tau_psi: iadu[3],
    };
    // Plant steps are the rows followed by an integration step: every row used if the trace was
    // cut at a non-finite row (all of them were integrated), else all but the last row.
    let steps = if rows.len() < trace.rows.len() {
        rows
    } else {
        &rows[..rows.len() - 1]
    };
    if !steps.is_empty() {
        m.actuator_saturation_fraction =
            steps.iter().filter(|r| r.actuator_saturated).count() as f64 / steps.len() as f64;
    }
    let updates = rows.iter().filter(|r| r.position_update).count();
    if updates > 0 {
        m.thrust_limit_fraction =
            rows.iter().filter(|r| r.thrust_limited).count() as f64 / updates as f64;
        m.tilt_limit_fraction =
            rows.iter().filter(|r| r.tilt_limited).count() as f64 / updates as f64;
    }
    m
}
