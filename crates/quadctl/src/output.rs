//! The output layer: the two JSON files of a run (docs/cli.md), as the command line writes them
//! and Python's `Run.metrics` and `Run.timing` hold them (file formats sit above the numerics):
//! - `metrics.json` ([`MetricsFile`]): the scenario's name, the controller, how the run ended
//!   and every index of [`Metrics`]; a function of the run alone (a rerun gives the same bytes);
//! - `timing.json` ([`TimingFile`]): the measured control times, which differ between runs.

use crate::control::esspc::{QpMetrics, QpSolveTimes, QpStats};
use crate::metrics::{ControlTime, Metrics};
use crate::scenario::Scenario;
use crate::signals::Diagnostics;
use crate::sim::{RunOutput, Termination};
use serde::Serialize;

/// `termination` in `metrics.json`: `{"kind": "completed"}`, or with the reason, time [s] and
/// detail of a divergence, or the time and cause of a controller error.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum TerminationRecord {
    /// Ran to T.
    Completed,
    /// Stopped by the validity check (S11) or a non-finite value.
    Diverged {
        /// `tilt`, `position` or `non_finite`.
        reason: &'static str,
        /// The time of the first bad row [s].
        t_s: f64,
        /// What was seen, in words.
        detail: String,
    },
    /// Stopped because the controller reported an error.
    ControllerError {
        /// When [s].
        t_s: f64,
        /// What the controller reported.
        detail: String,
    },
}

impl From<&Termination> for TerminationRecord {
    fn from(termination: &Termination) -> Self {
        match termination {
            Termination::Completed => Self::Completed,
            Termination::Diverged { reason, t, detail } => Self::Diverged {
                reason: reason.name(),
                t_s: *t,
                detail: detail.clone(),
            },
            Termination::ControllerError { t, cause } => Self::ControllerError {
                t_s: *t,
                detail: cause.to_string(),
            },
        }
    }
}

/// The contents of `metrics.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MetricsFile<'a> {
    /// The scenario's `name`.
    pub scenario: &'a str,
    /// The controller's word (`controller.kind`).
    pub controller: &'a str,
    /// How the run ended.
    pub termination: TerminationRecord,
    /// Every index, flattened into the top level.
    #[serde(flatten)]
    pub metrics: &'a Metrics,
    /// The QP statistics (`docs/constrained.md` §3), with `constraints = "qp"` only (their
    /// reproducible part: counts, no times).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub qp: Option<QpMetrics>,
}

impl<'a> MetricsFile<'a> {
    /// The file of a run of `scenario` that ended with `termination` and scored `metrics`.
    pub fn new(scenario: &'a Scenario, termination: &Termination, metrics: &'a Metrics) -> Self {
        Self {
            scenario: &scenario.name,
            controller: scenario.controller.name(),
            termination: termination.into(),
            metrics,
            qp: None,
        }
    }

    /// The same file with the controller's statistics of the run that the file holds (the
    /// E-SSPC's QP statistics, if it solved QPs).
    pub fn with_controller(mut self, diagnostics: &Diagnostics) -> Self {
        self.qp = diagnostics.get::<QpStats>().map(QpStats::metrics);
        self
    }

    /// The text of `metrics.json`: pretty-printed JSON and a final newline.
    ///
    /// # Errors
    /// A `serde_json` error (not expected: every field has a JSON form; a non-finite index is
    /// written as `null`).
    pub fn to_json(&self) -> Result<String, serde_json::Error> {
        Ok(serde_json::to_string_pretty(self)? + "\n")
    }
}

/// How many controller updates were timed (every [`crate::sim::ATTITUDE_TIMING_EVERY`]-th).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct TimedUpdates {
    /// Timed updates that ran the outer (position) loop.
    pub position: usize,
    /// Timed updates that ran the inner loop only.
    pub attitude: usize,
}

/// The contents of `timing.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TimingFile<'a> {
    /// The scenario's `name`.
    pub scenario: &'a str,
    /// The controller's word (`controller.kind`).
    pub controller: &'a str,
    /// Median and p99 of one position / attitude update [µs].
    pub control_time_us: &'a ControlTime,
    /// How many updates the statistics are over.
    pub timed_updates: TimedUpdates,
    /// Wall-clock QP solve times per loop [µs] (`docs/constrained.md` §3), with `qp` only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub qp_solve_time_us: Option<QpSolveTimes>,
}

impl<'a> TimingFile<'a> {
    /// The file of `run` of `scenario`, whose control times [`crate::metrics::control_time`] gave
    /// `times`.
    pub fn new(scenario: &'a Scenario, run: &RunOutput, times: &'a ControlTime) -> Self {
        Self {
            scenario: &scenario.name,
            controller: scenario.controller.name(),
            control_time_us: times,
            timed_updates: TimedUpdates {
                position: run.control_times.position_us.len(),
                attitude: run.control_times.attitude_us.len(),
            },
            qp_solve_time_us: run.controller.get::<QpStats>().map(QpStats::solve_times),
        }
    }

    /// The text of `timing.json`: pretty-printed JSON and a final newline.
    ///
    /// # Errors
    /// A `serde_json` error (not expected).
    pub fn to_json(&self) -> Result<String, serde_json::Error> {
        Ok(serde_json::to_string_pretty(self)? + "\n")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::DivergenceReason;

    fn circle() -> Scenario {
        toml::from_str(include_str!("../../../scenarios/circle.toml")).unwrap()
    }

    #[test]
    fn a_controller_error_is_its_own_termination() {
        let scenario = circle();
        let termination = Termination::ControllerError {
            t: 0.1,
            cause: crate::ControlError::NotPositiveDefinite {
                controller: "E-SSPC position",
                what: "beta^2 H0 + R",
            },
        };
        let metrics = Metrics::default();
        let json = MetricsFile::new(&scenario, &termination, &metrics)
            .to_json()
            .unwrap();
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        assert_eq!(v["termination"]["kind"], "controller_error");
        assert_eq!(v["termination"]["t_s"], 0.1);
        assert_eq!(
            v["termination"]["detail"],
            "E-SSPC position: `beta^2 H0 + R` is not positive definite"
        );
    }

    #[test]
    fn the_file_names_the_run_and_flattens_the_indexes() {
        let scenario = circle();
        let mut metrics = Metrics::default();
        metrics.ise.y = 0.25;
        metrics.tilt_limit_fraction = 0.5;
        let termination = Termination::Diverged {
            reason: DivergenceReason::Tilt,
            t: 2.5,
            detail: "|θ| = 1.53 rad".into(),
        };
        let json = MetricsFile::new(&scenario, &termination, &metrics)
            .to_json()
            .unwrap();
        assert!(json.ends_with("}\n"));
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        assert_eq!(v["scenario"], "circle");
        assert_eq!(v["controller"], "mpc-hinf");
        assert_eq!(
            v["termination"],
            serde_json::json!({"kind": "diverged", "reason": "tilt", "t_s": 2.5, "detail": "|θ| = 1.53 rad"})
        );
        assert_eq!(v["ise"]["y"], 0.25);
        assert_eq!(v["tilt_limit_fraction"], 0.5);
        let completed = MetricsFile::new(&scenario, &Termination::Completed, &metrics);
        let v: serde_json::Value = serde_json::from_str(&completed.to_json().unwrap()).unwrap();
        assert_eq!(v["termination"], serde_json::json!({"kind": "completed"}));
    }

    #[test]
    fn timing_counts_the_timed_updates() {
        let mut scenario = circle();
        scenario.duration_s = 0.2;
        let run = scenario.build().unwrap().run();
        let times = crate::metrics::control_time(&run.control_times);
        let json = TimingFile::new(&scenario, &run, &times).to_json().unwrap();
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        assert_eq!(
            v["timed_updates"]["position"],
            run.control_times.position_us.len()
        );
        assert_eq!(
            v["timed_updates"]["attitude"],
            run.control_times.attitude_us.len()
        );
        assert!(!run.control_times.position_us.is_empty());
        assert_eq!(v["scenario"], "circle");
        assert!(v["control_time_us"]["position"]["median"].as_f64().unwrap() > 0.0);
    }
}
