//! Questions asked of a finished trace: the largest error over a window (the steady error), the
//! overshoot after a reference change, the distance to the path, the settle time, and a typed
//! [`Verdict`] for a claim decided from them (`docs/metrics.md`).
//!
//! Errors are those of [`TraceRow`]: actual − reference, positions against the path at t_k,
//! attitudes against ηr (the filter output (S20)), yaw wrapped. Every function looks only at the
//! usable rows of a trace ([`usable_rows`]: those before its first non-finite row), so a diverged
//! run is analysed on the data it kept, as the metrics are.

use crate::model::kinematics::wrap_angle;
use crate::sim::{Trace, TraceRow};
use nalgebra::Vector3;
use std::cmp::Ordering;

/// "Null" steady position error of the paper's circle claim: 5 mm [m] (the paper says "null").
pub const STEADY_POSITION_M: f64 = 5e-3;
/// "Null" steady attitude error of the paper's circle claim: 2 mrad [rad].
pub const STEADY_ATTITUDE_RAD: f64 = 2e-3;
/// A vehicle farther than this from the path "has left it" [m] (5 cm).
pub const LOST_POSITION_M: f64 = 5e-2;

/// The rows an analysis looks at, always within the usable rows of the trace.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Window {
    /// Every usable row.
    All,
    /// The last `s` seconds [s]: the rows whose step index is within round(s / h) steps of the
    /// last usable row's, decided on step counts, not on float times (the final window of the
    /// metrics).
    Last(f64),
    /// The rows with t ≥ `from_s` [s].
    From(f64),
    /// The rows with `from_s` ≤ t < `to_s` [s].
    Between {
        /// Start, included [s].
        from_s: f64,
        /// End, excluded [s].
        to_s: f64,
    },
}

impl Window {
    /// The rows of `trace` in the window (a contiguous slice: rows are in time order; empty
    /// if none).
    pub fn rows<'a>(&self, trace: &'a Trace) -> &'a [TraceRow] {
        let rows = usable_rows(trace);
        let at_or_after = |t: f64| rows.partition_point(|r| r.t < t);
        match *self {
            Window::All => rows,
            Window::Last(seconds) => {
                let Some(last) = rows.last() else {
                    return rows;
                };
                let steps = if trace.plant_step > 0.0 && seconds.is_finite() && seconds > 0.0 {
                    (seconds / trace.plant_step).round() as u64
                } else {
                    0
                };
                let first = rows.partition_point(|r| r.step + steps < last.step);
                &rows[first..]
            }
            Window::From(from_s) => &rows[at_or_after(from_s)..],
            Window::Between { from_s, to_s } => {
                let (a, b) = (at_or_after(from_s), at_or_after(to_s));
                if a < b {
                    &rows[a..b]
                } else {
                    &[]
                }
            }
        }
    }
}

/// The rows the analyses and the metrics use: all, or those before the first non-finite row.
pub fn usable_rows(trace: &Trace) -> &[TraceRow] {
    let end = trace
        .rows
        .iter()
        .position(|r| !r.is_finite())
        .unwrap_or(trace.rows.len());
    &trace.rows[..end]
}

/// Which error of a row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Signal {
    /// Position error p − ξr [m].
    Position,
    /// Attitude error η − ηr against the filtered reference the attitude loop tracks [rad],
    /// yaw wrapped.
    Attitude,
    /// Attitude error η − ηc against the position loop's command, before the filter [rad],
    /// yaw wrapped.
    AttitudeToCommand,
}

impl Signal {
    /// The error vector of `row`.
    pub fn error(self, row: &TraceRow) -> Vector3<f64> {
        match self {
            Signal::Position => row.position_error(),
            Signal::Attitude => row.attitude_error(),
            Signal::AttitudeToCommand => {
                let mut e = row.eta - row.eta_cmd;
                e.z = wrap_angle(e.z);
                e
            }
        }
    }
}

/// Largest |component| of `signal`'s error over `window` [m or rad] (0 for an empty window).
pub fn max_error(trace: &Trace, window: Window, signal: Signal) -> f64 {
    window
        .rows(trace)
        .iter()
        .map(|r| signal.error(r).amax())
        .fold(0.0, f64::max)
}

/// Root mean square of ‖`signal`'s error‖ over the rows of `window` [m or rad] (the rows are
/// equally spaced in a trace; 0 for an empty window).
pub fn rms_error(trace: &Trace, window: Window, signal: Signal) -> f64 {
    let rows = window.rows(trace);
    if rows.is_empty() {
        return 0.0;
    }
    let sum: f64 = rows.iter().map(|r| signal.error(r).norm_squared()).sum();
    (sum / rows.len() as f64).sqrt()
}

/// The largest position and attitude error over a window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyError {
    /// Largest |x̃|, |ỹ|, |z̃| [m].
    pub position_m: f64,
    /// Largest |φ̃|, |θ̃|, |ψ̃| [rad].
    pub attitude_rad: f64,
}

impl SteadyError {
    /// Both below the tolerances of the paper's "null steady-state error"
    /// ([`STEADY_POSITION_M`], [`STEADY_ATTITUDE_RAD`]).
    pub fn is_null(&self) -> bool {
        self.position_m < STEADY_POSITION_M && self.attitude_rad < STEADY_ATTITUDE_RAD
    }
}

/// Largest position and attitude errors over `window` (0 for an empty window); with
/// `Window::Last(4.0)` these are the maxima of the metrics' final max error.
pub fn steady_error(trace: &Trace, window: Window) -> SteadyError {
    SteadyError {
        position_m: max_error(trace, window, Signal::Position),
        attitude_rad: max_error(trace, window, Signal::Attitude),
    }
}

/// The distance ‖p − ξr‖ to the path over a window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Distance {
    /// Largest distance [m].
    pub max_m: f64,
    /// Smallest distance [m].
    pub min_m: f64,
}

/// Largest and smallest distance to the path over `window`; `None` for an empty window.
pub fn distance(trace: &Trace, window: Window) -> Option<Distance> {
    let rows = window.rows(trace);
    if rows.is_empty() {
        return None;
    }
    let (max_m, min_m) = rows
        .iter()
        .map(|r| r.position_error().norm())
        .fold((0.0f64, f64::INFINITY), |(hi, lo), d| {
            (hi.max(d), lo.min(d))
        });
    Some(Distance { max_m, min_m })
}

/// Position overshoot over `window`, per axis x, y, z [m]: how far the error crosses zero
/// against its sign at the window's first row, max over the rows of −sign(e₀)·e (a zero e₀
/// counts as positive), ≥ 0 (0 for an empty window).
pub fn overshoot(trace: &Trace, window: Window) -> Vector3<f64> {
    let rows = window.rows(trace);
    let mut out = Vector3::zeros();
    let Some(first) = rows.first() else {
        return out;
    };
    let e0 = first.position_error();
    for r in rows {
        let e = r.position_error();
        for i in 0..3 {
            let s = if e0[i] >= 0.0 { 1.0 } else { -1.0 };
            out[i] = f64::max(out[i], -s * e[i]);
        }
    }
    out
}

/// Settle time [s]: the time of the first row of `window` from which on every row of the
/// window has |component| of `signal`'s error ≤ `tolerance`; `None` if the window is empty or
/// its last row is outside the tolerance.
pub fn settle_time(trace: &Trace, window: Window, signal: Signal, tolerance: f64) -> Option<f64> {
    let rows = window.rows(trace);
    // A NaN tolerance admits nothing.
    let within = |r: &TraceRow| {
        matches!(
            signal.error(r).amax().partial_cmp(&tolerance),
            Some(Ordering::Less | Ordering::Equal)
        )
    };
    let outside = rows.iter().rposition(|r| !within(r));
    match outside {
        None => rows.first().map(|r| r.t),
        Some(i) => rows.get(i + 1).map(|r| r.t),
    }
}

/// Whether a claim holds on the evidence.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Verdict {
    /// The claim holds.
    #[cfg_attr(feature = "serde", serde(rename = "reproduced"))]
    Reproduced,
    /// The claim does not hold.
    #[cfg_attr(feature = "serde", serde(rename = "not reproduced"))]
    NotReproduced,
}

impl Verdict {
    /// `Reproduced` if `holds`.
    pub fn of(holds: bool) -> Self {
        if holds {
            Verdict::Reproduced
        } else {
            Verdict::NotReproduced
        }
    }

    /// The claim holds.
    pub fn holds(self) -> bool {
        self == Verdict::Reproduced
    }

    /// `reproduced` or `not reproduced`.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Reproduced => "reproduced",
            Verdict::NotReproduced => "not reproduced",
        }
    }
}

impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A row at step k (t = k h) with position error `ex` in x, `ey` in y, roll error `ephi`
    /// against ηr and roll command `phi_cmd`.
    fn row(k: u64, h: f64, ex: f64, ey: f64, ephi: f64, phi_cmd: f64) -> TraceRow {
        TraceRow {
            step: k,
            t: k as f64 * h,
            position: Vector3::new(ex, ey, 0.0),
            velocity: Vector3::zeros(),
            eta: Vector3::new(ephi, 0.0, 3.1),
            body_rate: Vector3::zeros(),
            position_ref: Vector3::zeros(),
            velocity_ref: Vector3::zeros(),
            eta_ref: Vector3::new(0.0, 0.0, 3.1),
            thrust_cmd: 7.0,
            torque_cmd: Vector3::zeros(),
            thrust: 7.0,
            torque_body: Vector3::zeros(),
            // ψ against the command: 3.1 − (−3.1) wraps to 6.2 − 2π.
            eta_cmd: Vector3::new(phi_cmd, 0.0, -3.1),
            actuator_saturated: false,
            position_update: true,
            thrust_limited: false,
            tilt_limited: false,
            rotors: Default::default(),
            control: Default::default(),
            sensing: Default::default(),
        }
    }

    #[test]
    fn rms_error_is_the_root_mean_square_of_the_error_norm() {
        // Rows t ≥ 1.5 s (k = 3 … 8): x errors −0.125, 0.02, 0.01, −0.004, 0.003, 0.001, y 0.
        let ex: [f64; 6] = [-0.125, 0.02, 0.01, -0.004, 0.003, 0.001];
        let want = (ex.iter().map(|e| e * e).sum::<f64>() / 6.0).sqrt();
        let got = rms_error(&trace(), Window::From(1.5), Signal::Position);
        assert!((got - want).abs() < 1e-15, "{got} vs {want}");
        assert_eq!(
            rms_error(&trace(), Window::From(9.0), Signal::Position),
            0.0
        );
    }

    /// Rows k = 0 … 8, h = 0.5 s (t = 0 … 4 s): x error 1, −0.5, 0.25, −0.125, 0.02, 0.01,
    /// −0.004, 0.003, 0.001; y error −2 then 0.3 at t = 1 s then 0; roll error 0.1 · x error.
    fn trace() -> Trace {
        let ex = [1.0, -0.5, 0.25, -0.125, 0.02, 0.01, -0.004, 0.003, 0.001];
        let ey = [-2.0, 0.0, 0.3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        Trace {
            rows: (0..9)
                .map(|k| row(k as u64, 0.5, ex[k], ey[k], 0.1 * ex[k], 0.0))
                .collect(),
            plant_step: 0.5,
        }
    }

    #[test]
    fn windows_select_the_rows_they_name() {
        let t = trace();
        let steps = |w: Window| w.rows(&t).iter().map(|r| r.step).collect::<Vec<_>>();
        assert_eq!(steps(Window::All).len(), 9);
        // The last 1 s = 2 steps: steps 6, 7, 8.
        assert_eq!(steps(Window::Last(1.0)), [6, 7, 8]);
        assert_eq!(steps(Window::Last(0.0)), [8]);
        assert_eq!(steps(Window::From(3.0)), [6, 7, 8]);
        // [1, 2): t = 1 and 1.5.
        assert_eq!(
            steps(Window::Between {
                from_s: 1.0,
                to_s: 2.0
            }),
            [2, 3]
        );
        assert!(steps(Window::Between {
            from_s: 2.0,
            to_s: 1.0
        })
        .is_empty());
        assert!(steps(Window::From(10.0)).is_empty());
        assert!(Window::Last(4.0).rows(&Trace::default()).is_empty());
    }

    #[test]
    fn a_diverged_trace_is_analysed_up_to_its_first_non_finite_row() {
        let mut t = trace();
        t.rows[5].position.x = f64::NAN;
        assert_eq!(usable_rows(&t).len(), 5);
        // The last usable row is step 4: the last 1 s is steps 2, 3, 4.
        let last: Vec<u64> = Window::Last(1.0).rows(&t).iter().map(|r| r.step).collect();
        assert_eq!(last, [2, 3, 4]);
        assert_eq!(max_error(&t, Window::From(2.0), Signal::Position), 0.02);
    }

    #[test]
    fn steady_error_is_the_largest_component_over_the_window() {
        let t = trace();
        // Last 1 s: x errors −0.004, 0.003, 0.001, y 0; roll 0.1 · x.
        let s = steady_error(&t, Window::Last(1.0));
        assert_eq!(s.position_m, 0.004);
        assert!((s.attitude_rad - 0.0004).abs() < 1e-18);
        assert!(s.is_null());
        // Over everything the y error of −2 m dominates.
        let all = steady_error(&t, Window::All);
        assert_eq!(all.position_m, 2.0);
        assert!(!all.is_null());
        // Yaw against the command wraps: |6.2 − 2π| = 0.0832 rad, not 6.2.
        let c = max_error(&t, Window::Last(1.0), Signal::AttitudeToCommand);
        assert!(
            (c - (2.0 * std::f64::consts::PI - 6.2)).abs() < 1e-12,
            "{c}"
        );
    }

    #[test]
    fn distance_is_the_norm_of_the_position_error() {
        let t = trace();
        // t ∈ [0, 1): rows (1, −2) and (−0.5, 0): √5 and 0.5.
        let d = distance(
            &t,
            Window::Between {
                from_s: 0.0,
                to_s: 1.0,
            },
        )
        .unwrap();
        assert!((d.max_m - 5.0f64.sqrt()).abs() < 1e-15);
        assert_eq!(d.min_m, 0.5);
        // t = 1 s: (0.25, 0.3) → 0.3905.
        let d = distance(
            &t,
            Window::Between {
                from_s: 1.0,
                to_s: 1.5,
            },
        )
        .unwrap();
        assert!((d.max_m - (0.25f64.powi(2) + 0.09).sqrt()).abs() < 1e-15);
        assert_eq!(d.max_m, d.min_m);
        assert!(distance(&t, Window::From(9.0)).is_none());
    }

    #[test]
    fn overshoot_is_measured_against_the_initial_sign() {
        let t = trace();
        // x starts at +1: the largest negative excursion is −0.5 → 0.5.
        // y starts at −2: the largest positive excursion is 0.3.
        let o = overshoot(&t, Window::All);
        assert_eq!((o.x, o.y, o.z), (0.5, 0.3, 0.0));
        // From t = 2 s (e0 = +0.02 in x): the crossing to −0.004.
        let o = overshoot(&t, Window::From(2.0));
        assert_eq!(o.x, 0.004);
        // A signal that never crosses has no overshoot.
        let o = overshoot(
            &t,
            Window::Between {
                from_s: 2.0,
                to_s: 3.0,
            },
        );
        assert_eq!(o.x, 0.0);
    }

    #[test]
    fn settle_time_is_the_first_row_after_the_last_violation() {
        let t = trace();
        // |x| ≤ 0.05 from t = 2 s on (row 4, 0.02); row 3 (−0.125) is the last outside.
        assert_eq!(
            settle_time(&t, Window::All, Signal::Position, 0.05),
            Some(2.0)
        );
        // |x| ≤ 0.0035 only from row 7 (0.003) on: t = 3.5 s.
        assert_eq!(
            settle_time(&t, Window::All, Signal::Position, 0.0035),
            Some(3.5)
        );
        // Tighter than the last row: never settles.
        assert_eq!(settle_time(&t, Window::All, Signal::Position, 1e-4), None);
        // Within tolerance from the first row of the window: its time.
        assert_eq!(
            settle_time(&t, Window::From(2.0), Signal::Position, 0.05),
            Some(2.0)
        );
        // Roll is 0.1 · x: 0.0125 at row 3, 0.002 at row 4.
        assert_eq!(
            settle_time(&t, Window::All, Signal::Attitude, 0.005),
            Some(2.0)
        );
        assert_eq!(
            settle_time(&t, Window::From(9.0), Signal::Position, 1.0),
            None
        );
        assert_eq!(
            settle_time(&t, Window::All, Signal::Position, f64::NAN),
            None
        );
    }

    #[test]
    fn verdicts_name_themselves() {
        assert_eq!(Verdict::of(true), Verdict::Reproduced);
        assert!(!Verdict::of(false).holds());
        assert_eq!(Verdict::NotReproduced.to_string(), "not reproduced");
    }
}
