//! The files of a run: `trace.csv`, `metrics.json` and `scenario.toml`, which a rerun of the
//! same scenario reproduces bit for bit, and `timing.json`, the measured wall-clock control
//! times, which it does not (`docs/simulation.md`).

use anyhow::{Context, Result};
use quadctl::metrics::{ControlTime, Metrics};
use quadctl::output::{MetricsFile, TimingFile};
use quadctl::scenario::Scenario;
use quadctl::signals::Diagnostics;
use quadctl::sim::{RunOutput, Termination};
use std::fmt::Write as _;
use std::path::Path;

/// Shortest text that reads back to the same f64: plain decimal in a readable range, else
/// scientific (Rust's `{}` and `{:e}` are both shortest round-trip).
pub fn write_number(out: &mut String, x: f64) {
    let a = x.abs();
    if x == 0.0 || (1e-4..1e15).contains(&a) || !x.is_finite() {
        let _ = write!(out, "{x}");
    } else {
        let _ = write!(out, "{x:e}");
    }
}

/// Writes `trace.csv`: the run's columns ([`RunOutput::trace_columns`]), every `log_every`-th
/// row and always the last.
pub fn write_trace(path: &Path, run: &RunOutput, log_every: u64) -> Result<()> {
    let file =
        std::fs::File::create(path).with_context(|| format!("cannot create {}", path.display()))?;
    let mut w = csv::Writer::from_writer(std::io::BufWriter::with_capacity(1 << 20, file));
    let columns = run.trace_columns();
    w.write_record(columns.names())?;
    let mut fields: Vec<String> = vec![String::with_capacity(24); columns.len()];
    let mut values = Vec::with_capacity(columns.len());
    for r in run.trace.logged_rows(log_every) {
        values.clear();
        columns.extend_row(r, &mut values);
        for (field, &v) in fields.iter_mut().zip(&values) {
            field.clear();
            write_number(field, v);
        }
        w.write_record(&fields)?;
    }
    w.flush()
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}

/// The JSON text of `metrics.json` ([`MetricsFile`]).
pub fn metrics_json(
    scenario: &Scenario,
    termination: &Termination,
    metrics: &Metrics,
    controller: &Diagnostics,
) -> Result<String> {
    Ok(MetricsFile::new(scenario, termination, metrics)
        .with_controller(controller)
        .to_json()?)
}

/// The JSON text of `timing.json` ([`TimingFile`]).
pub fn timing_json(scenario: &Scenario, run: &RunOutput, times: &ControlTime) -> Result<String> {
    Ok(TimingFile::new(scenario, run, times).to_json()?)
}

/// The TOML text of the resolved scenario (every default written out).
pub fn scenario_toml(scenario: &Scenario) -> Result<String> {
    let body = toml::to_string(&scenario.resolved()).context("cannot serialise the scenario")?;
    Ok(format!(
        "# The scenario as run, every default filled in: `quadctl run scenario.toml` repeats it.\n{body}"
    ))
}

/// Writes the four files of a run into `dir` (created if needed).
pub fn write_run(
    dir: &Path,
    scenario: &Scenario,
    run: &RunOutput,
    metrics: &Metrics,
    times: &ControlTime,
) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    write_trace(&dir.join("trace.csv"), run, scenario.simulation.log_every)?;
    let write = |name: &str, text: String| {
        let p = dir.join(name);
        std::fs::write(&p, text).with_context(|| format!("cannot write {}", p.display()))
    };
    write(
        "metrics.json",
        metrics_json(scenario, &run.termination, metrics, &run.controller)?,
    )?;
    write("timing.json", timing_json(scenario, run, times)?)?;
    write("scenario.toml", scenario_toml(scenario)?)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_back_to_the_same_f64() {
        let values = [
            0.0,
            -0.0,
            1.0,
            -2.5,
            0.1,
            1.0 / 3.0,
            1e-4,
            9.99e-5,
            1e-300,
            5e-324,
            1e15,
            123456789.125,
            -1.7976931348623157e308,
            2.0f64.sqrt(),
            std::f64::consts::PI * 1e-9,
        ];
        for v in values {
            let mut s = String::new();
            write_number(&mut s, v);
            assert_eq!(
                s.parse::<f64>().unwrap().to_bits(),
                v.to_bits(),
                "{v} → {s}"
            );
            assert!(s.len() <= 25, "{s}");
        }
        let mut s = String::new();
        write_number(&mut s, f64::NAN);
        assert_eq!(s, "NaN");
    }
}
