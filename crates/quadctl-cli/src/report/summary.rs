//! `summary.json`: every run's metrics and measured control times, the tables and the claims.

use super::claims::Claim;
use super::tables::TableRow;
use super::Results;
use quadctl::metrics::{ControlTime, Metrics};
use serde::Serialize;
use std::collections::BTreeMap;

/// One run in `summary.json`.
#[derive(Serialize)]
struct RunSummary<'a> {
    name: &'a str,
    group: &'static str,
    scenario: &'a str,
    controller: &'static str,
    mass_scale: f64,
    inertia_scale: f64,
    integral_action: bool,
    termination: String,
    /// As in the run's `metrics.json`.
    metrics: &'a Metrics,
    /// As in the run's `timing.json` (wall clock).
    control_time_us: &'a ControlTime,
}

/// `summary.json`.
#[derive(Serialize)]
struct Summary<'a> {
    quadctl_version: &'static str,
    runs: Vec<RunSummary<'a>>,
    table1_ise: BTreeMap<&'static str, TableRow>,
    table2_iadu: BTreeMap<&'static str, TableRow>,
    backstepping_tuning: String,
    claims: &'a [Claim],
}

impl Results<'_> {
    /// The text of `summary.json`.
    ///
    /// # Errors
    /// If the JSON cannot be written (a non-string map key; not expected).
    pub fn summary_json(&self, claims: &[Claim]) -> anyhow::Result<String> {
        let runs = self
            .runs
            .iter()
            .map(|f| RunSummary {
                name: &f.run.name,
                group: f.run.group.name(),
                scenario: &f.scenario.name,
                controller: f.run.controller.name(),
                mass_scale: f.run.vehicle_scale,
                inertia_scale: f.run.vehicle_scale,
                integral_action: f.run.integral_action,
                termination: f.output.termination.to_string(),
                metrics: &f.metrics,
                control_time_us: &f.control_time,
            })
            .collect();
        let s = Summary {
            quadctl_version: env!("CARGO_PKG_VERSION"),
            runs,
            table1_ise: self.table_ise().into_iter().collect(),
            table2_iadu: self.table_iadu().into_iter().collect(),
            backstepping_tuning: self.backstepping_tuning(),
            claims,
        };
        Ok(serde_json::to_string_pretty(&s)? + "\n")
    }
}
