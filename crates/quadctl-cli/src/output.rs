//! The files of a run: `trace.csv`, `metrics.json` and `scenario.toml`, which a rerun of the
//! same scenario reproduces bit for bit, and `timing.json`, the measured wall-clock control
//! times, which it does not (`docs/simulation.md`).

use anyhow::{Context, Result};
use quadctl::control::esspc::{QpMetrics, QpSolveTimes, QpStats};
use quadctl::metrics::{ControlTime, Metrics};
use quadctl::scenario::Scenario;
use quadctl::sim::{RunOutput, Termination, TraceRow};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

/// The columns of `trace.csv`: the normative ones (`docs/simulation.md`), in order, then ours.
pub const TRACE_COLUMNS: [&str; 36] = [
    "t_s",
    "x_m",
    "y_m",
    "z_m",
    "vx_m_s",
    "vy_m_s",
    "vz_m_s",
    "phi_rad",
    "theta_rad",
    "psi_rad",
    "p_rad_s",
    "q_rad_s",
    "r_rad_s",
    "x_ref_m",
    "y_ref_m",
    "z_ref_m",
    "phi_ref_rad",
    "theta_ref_rad",
    "psi_ref_rad",
    "thrust_cmd_n",
    "tau_phi_cmd_n_m",
    "tau_theta_cmd_n_m",
    "tau_psi_cmd_n_m",
    "thrust_n",
    "tau_x_n_m",
    "tau_y_n_m",
    "tau_z_n_m",
    "phi_cmd_rad",
    "theta_cmd_rad",
    "psi_cmd_rad",
    // Beyond the normative columns:
    "vx_ref_m_s",
    "vy_ref_m_s",
    "vz_ref_m_s",
    "actuator_saturated",
    "thrust_limited",
    "tilt_limited",
];

/// The columns a rotor-plant run adds after [`TRACE_COLUMNS`] (docs/vehicle.md §7).
pub const ROTOR_COLUMNS: [&str; 11] = [
    "omega_1_rad_s",
    "omega_2_rad_s",
    "omega_3_rad_s",
    "omega_4_rad_s",
    "omega_cmd_1_rad_s",
    "omega_cmd_2_rad_s",
    "omega_cmd_3_rad_s",
    "omega_cmd_4_rad_s",
    "wind_x_m_s",
    "wind_y_m_s",
    "wind_z_m_s",
];

/// The numbers of one row in [`ROTOR_COLUMNS`] order.
pub fn rotor_values(r: &TraceRow) -> [f64; 11] {
    let (w, c, v) = (&r.rotors.speeds, &r.rotors.speed_commands, &r.rotors.wind);
    [
        w[0], w[1], w[2], w[3], c[0], c[1], c[2], c[3], v.x, v.y, v.z,
    ]
}

/// The numbers of one row, in [`TRACE_COLUMNS`] order.
pub fn row_values(r: &TraceRow) -> [f64; 36] {
    let flag = |b: bool| if b { 1.0 } else { 0.0 };
    [
        r.t,
        r.position.x,
        r.position.y,
        r.position.z,
        r.velocity.x,
        r.velocity.y,
        r.velocity.z,
        r.eta.x,
        r.eta.y,
        r.eta.z,
        r.body_rate.x,
        r.body_rate.y,
        r.body_rate.z,
        r.position_ref.x,
        r.position_ref.y,
        r.position_ref.z,
        r.eta_ref.x,
        r.eta_ref.y,
        r.eta_ref.z,
        r.thrust_cmd,
        r.torque_cmd.x,
        r.torque_cmd.y,
        r.torque_cmd.z,
        r.thrust,
        r.torque_body.x,
        r.torque_body.y,
        r.torque_body.z,
        r.eta_cmd.x,
        r.eta_cmd.y,
        r.eta_cmd.z,
        r.velocity_ref.x,
        r.velocity_ref.y,
        r.velocity_ref.z,
        flag(r.actuator_saturated),
        flag(r.thrust_limited),
        flag(r.tilt_limited),
    ]
}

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

/// Writes `trace.csv`: every `log_every`-th row and always the last; with `rotors` the
/// [`ROTOR_COLUMNS`] after the others.
pub fn write_trace(path: &Path, rows: &[TraceRow], log_every: u64, rotors: bool) -> Result<()> {
    let file =
        std::fs::File::create(path).with_context(|| format!("cannot create {}", path.display()))?;
    let mut w = csv::Writer::from_writer(std::io::BufWriter::with_capacity(1 << 20, file));
    let extra: &[&str] = if rotors { &ROTOR_COLUMNS } else { &[] };
    w.write_record(TRACE_COLUMNS.iter().chain(extra))?;
    let mut fields: Vec<String> =
        vec![String::with_capacity(24); TRACE_COLUMNS.len() + extra.len()];
    let last = rows.len().saturating_sub(1);
    for (i, r) in rows.iter().enumerate() {
        if i % log_every.max(1) as usize != 0 && i != last {
            continue;
        }
        let values = row_values(r).into_iter().chain(rotor_values(r));
        for (field, v) in fields.iter_mut().zip(values) {
            field.clear();
            write_number(field, v);
        }
        w.write_record(&fields)?;
    }
    w.flush()
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}

/// `termination` in `metrics.json`.
#[derive(Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
enum TerminationJson {
    Completed,
    Diverged {
        reason: &'static str,
        t_s: f64,
        detail: String,
    },
    ControllerError {
        t_s: f64,
        detail: String,
    },
}

/// `metrics.json`.
#[derive(Serialize)]
struct MetricsFile<'a> {
    scenario: &'a str,
    controller: &'a str,
    termination: TerminationJson,
    #[serde(flatten)]
    metrics: &'a Metrics,
    /// The QP statistics (`docs/constrained.md` §3), with `constraints = "qp"` only.
    #[serde(skip_serializing_if = "Option::is_none")]
    qp: Option<QpMetrics>,
}

/// The JSON text of `metrics.json`; `qp`: the run's QP statistics, if it solved QPs (only
/// their reproducible part is written).
pub fn metrics_json(
    scenario: &Scenario,
    termination: &Termination,
    metrics: &Metrics,
    qp: Option<&QpStats>,
) -> Result<String> {
    let termination = match termination {
        Termination::Completed => TerminationJson::Completed,
        Termination::Diverged { reason, t, detail } => TerminationJson::Diverged {
            reason: reason.name(),
            t_s: *t,
            detail: detail.clone(),
        },
        Termination::ControllerError { t, cause } => TerminationJson::ControllerError {
            t_s: *t,
            detail: cause.to_string(),
        },
    };
    let file = MetricsFile {
        scenario: &scenario.name,
        controller: scenario.controller.kind().name(),
        termination,
        metrics,
        qp: qp.map(QpStats::metrics),
    };
    Ok(serde_json::to_string_pretty(&file)? + "\n")
}

/// How many updates of each loop were timed.
#[derive(Serialize)]
struct TimedUpdates {
    position: usize,
    attitude: usize,
}

/// `timing.json`.
#[derive(Serialize)]
struct TimingFile<'a> {
    scenario: &'a str,
    controller: &'a str,
    control_time_us: &'a ControlTime,
    timed_updates: TimedUpdates,
    /// Wall-clock QP solve times per loop [µs] (`docs/constrained.md` §3), with `qp` only.
    #[serde(skip_serializing_if = "Option::is_none")]
    qp_solve_time_us: Option<QpSolveTimes>,
}

/// The JSON text of `timing.json`: median and p99 of one position / attitude update [µs], how
/// many updates were timed, and the QP solve times of a run that solved QPs.
pub fn timing_json(scenario: &Scenario, run: &RunOutput, times: &ControlTime) -> Result<String> {
    let file = TimingFile {
        scenario: &scenario.name,
        controller: scenario.controller.kind().name(),
        control_time_us: times,
        timed_updates: TimedUpdates {
            position: run.control_times.position_us.len(),
            attitude: run.control_times.attitude_us.len(),
        },
        qp_solve_time_us: run.qp_stats.as_ref().map(QpStats::solve_times),
    };
    Ok(serde_json::to_string_pretty(&file)? + "\n")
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
    write_trace(
        &dir.join("trace.csv"),
        &run.trace.rows,
        scenario.simulation.log_every,
        run.allocation.is_some(),
    )?;
    let write = |name: &str, text: String| {
        let p = dir.join(name);
        std::fs::write(&p, text).with_context(|| format!("cannot write {}", p.display()))
    };
    write(
        "metrics.json",
        metrics_json(scenario, &run.termination, metrics, run.qp_stats.as_ref())?,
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

    #[test]
    fn a_controller_error_is_its_own_termination_in_metrics_json() {
        let scenario = crate::load::load("circle", &[]).unwrap();
        let termination = Termination::ControllerError {
            t: 0.1,
            cause: quadctl::ControlError::NotPositiveDefinite {
                controller: "E-SSPC position",
                what: "beta^2 H0 + R",
            },
        };
        let json = metrics_json(&scenario, &termination, &Metrics::default(), None).unwrap();
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        assert_eq!(v["termination"]["kind"], "controller_error");
        assert_eq!(v["termination"]["t_s"], 0.1);
        assert_eq!(
            v["termination"]["detail"],
            "E-SSPC position: `beta^2 H0 + R` is not positive definite"
        );
    }
}
