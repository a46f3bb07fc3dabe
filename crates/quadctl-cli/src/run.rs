//! `quadctl run`: one scenario, its files, a short summary.

use crate::output;
use crate::plot;
use crate::Failure;
use quadctl::metrics;
use quadctl::metrics::Metrics;
use quadctl::scenario::Scenario;
use quadctl::sim::{RunOutput, Termination};
use std::path::{Path, PathBuf};

/// Builds and runs a validated scenario (building cannot fail after `load::load`, which has
/// already built it once; an error here is still reported, not unwrapped).
pub fn simulate(s: &Scenario) -> Result<RunOutput, Failure> {
    let mut sim = s.build().map_err(|e| Failure {
        code: 2,
        message: format!("{}: {e}", s.name),
    })?;
    Ok(sim.run())
}

/// Runs a validated scenario keeping only the rows `trace.csv` will hold (every
/// `simulation.log_every`-th step and the last), the metrics accumulated online from every row:
/// memory grows with the rows written, not with the duration. The metrics are those of the
/// whole trace, bit for bit.
pub fn simulate_thinned(s: &Scenario) -> Result<(RunOutput, Metrics), Failure> {
    let mut sim = s.build().map_err(|e| Failure {
        code: 2,
        message: format!("{}: {e}", s.name),
    })?;
    Ok(metrics::run_scored(
        &mut sim,
        metrics::Keep::Logged(s.simulation.log_every),
    ))
}

/// The default output folder of `run`.
pub fn default_out(s: &Scenario) -> PathBuf {
    Path::new("out").join(format!("{}-{}", s.name, s.controller.name()))
}

fn output_failure(e: anyhow::Error) -> Failure {
    Failure {
        code: 2,
        message: format!("{e:#}"),
    }
}

/// `quadctl run`.
pub fn run_and_write(s: &Scenario, out: Option<PathBuf>, plot: bool) -> Result<(), Failure> {
    let dir = out.unwrap_or_else(|| default_out(s));
    let (run, m) = simulate_thinned(s)?;
    let times = metrics::control_time(&run.control_times);
    output::write_run(&dir, s, &run, &m, &times).map_err(output_failure)?;
    if plot {
        let label = s.controller.name();
        let title = format!("{} ({label})", s.name);
        let views = [plot::RunView {
            label,
            rows: &run.trace.rows,
        }];
        let onsets = plot::gust_onsets(s);
        let mut figures = plot::run_figures(&plot::FigureNames::plain(""), &title, &views, &onsets);
        figures.extend(plot::rotor_figures(
            "rotor-speeds",
            "wind",
            &title,
            &views,
            &onsets,
        ));
        for f in &figures {
            plot::render::write(f, &dir).map_err(output_failure)?;
        }
    }
    let n = crate::report::format::num;
    let ise = m.ise;
    let iadu = m.iadu;
    println!(
        "{} with {}: {}\n  ISE  x {}  y {}  z {}  φ {}  θ {}  ψ {}\n  IADU U1 {}  τφ {}  τθ {}  τψ {}\n  files in {}",
        s.name,
        s.controller.name(),
        run.termination,
        n(ise.x),
        n(ise.y),
        n(ise.z),
        n(ise.phi),
        n(ise.theta),
        n(ise.psi),
        n(iadu.thrust),
        n(iadu.tau_phi),
        n(iadu.tau_theta),
        n(iadu.tau_psi),
        dir.display()
    );
    match &run.termination {
        Termination::Completed => Ok(()),
        t => Err(Failure {
            code: 1,
            message: format!("run {t}; trace and metrics written to {}", dir.display()),
        }),
    }
}
