//! `quadctl paper`: runs the grid of [`crate::grid`] (paper §6), draws its figures and writes its
//! report. The runs are independent and go to the cores with rayon; a progress bar shows on a
//! terminal, plain lines otherwise.

use crate::grid::{self, Finished, Group, GRID_KEYS};
use crate::load::{self, Source};
use crate::plot::{self, FigureNames, RunView};
use crate::report::{self, format};
use crate::{builtin, output, run, Failure};
use indicatif::{ProgressBar, ProgressStyle};
use quadctl::metrics;
use quadctl::scenario::Scenario;
use rayon::prelude::*;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

fn failure(e: anyhow::Error) -> Failure {
    Failure {
        code: 2,
        message: format!("{e:#}"),
    }
}

/// Prints progress: a bar on a terminal, one plain line per step otherwise.
struct Progress {
    bar: Option<ProgressBar>,
    total: usize,
}

impl Progress {
    fn new(total: usize) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = ProgressBar::new(total as u64);
            if let Ok(style) = ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {bar:30} {pos}/{len} {msg}",
            ) {
                b.set_style(style);
            }
            b
        });
        Self { bar, total }
    }

    fn step(&self, done: usize, what: &str) {
        match &self.bar {
            Some(b) => {
                b.inc(1);
                b.set_message(what.to_string());
            }
            None => eprintln!("[{done}/{}] {what}", self.total),
        }
    }

    fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

/// `quadctl paper`.
pub fn paper(out: Option<PathBuf>, sets: &[String], mc_runs: u64) -> Result<(), Failure> {
    let started = Instant::now();
    let dir = out.unwrap_or_else(|| Path::new("out").join("paper"));
    let grid = grid::grid();
    // The grid itself sets these keys; an override would mislabel its runs and tables.
    for set in sets {
        let key = set.split_once('=').map_or(set.as_str(), |(k, _)| k).trim();
        if GRID_KEYS.contains(&key) {
            return Err(Failure {
                code: 2,
                message: format!(
                    "--set {set}: `{key}` is set by the paper grid itself ({}); run `quadctl run` for other combinations",
                    GRID_KEYS.join(", ")
                ),
            });
        }
    }
    // Every scenario is loaded and validated before anything runs: each group's built-in with
    // the user's overrides, then edited for its run.
    let base = |group: Group| -> Result<Scenario, Failure> {
        let name = group.name();
        let source = Source {
            name: format!("{name} (built-in)"),
            text: builtin::find(name).unwrap_or_default().to_string(),
        };
        Ok(load::parse(&source, sets)?)
    };
    let (circle, stretches) = (base(Group::Circle)?, base(Group::Stretches)?);
    let scenarios = grid
        .iter()
        .map(|g| {
            let base = match g.group {
                Group::Circle => &circle,
                Group::Stretches => &stretches,
            };
            let s = grid::configure(base, g);
            s.build().map_err(|e| Failure {
                code: 2,
                message: format!("{}: {e}", g.name),
            })?;
            Ok(s)
        })
        .collect::<Result<Vec<_>, Failure>>()?;

    let constraint_scenarios = report::constraints::scenarios(sets).map_err(failure)?;

    let figure_count = 12;
    let progress = Progress::new(grid.len() + figure_count + 1 + report::constraints::STEPS);
    let done = std::sync::atomic::AtomicUsize::new(0);
    let tick = |what: String| {
        let n = done.fetch_add(1, std::sync::atomic::Ordering::SeqCst) + 1;
        progress.step(n, &what);
    };

    let finished = grid
        .into_par_iter()
        .zip(scenarios)
        .map(|(g, scenario)| {
            let output = run::simulate(&scenario)?;
            let metrics = metrics::score(&output);
            let control_time = metrics::control_time(&output.control_times);
            output::write_run(
                &dir.join("runs").join(&g.name),
                &scenario,
                &output,
                &metrics,
                &control_time,
            )
            .map_err(failure)?;
            tick(format!("{} ({})", g.name, output.termination));
            Ok(Finished {
                run: g,
                scenario,
                output,
                metrics,
                control_time,
            })
        })
        .collect::<Result<Vec<_>, Failure>>()?;

    let figures_dir = dir.join("figures");
    std::fs::create_dir_all(&figures_dir).map_err(|e| {
        failure(anyhow::anyhow!(
            "cannot create {}: {e}",
            figures_dir.display()
        ))
    })?;
    let plots = figures(&finished);
    let captions: Vec<(String, String)> = plots
        .iter()
        .map(|(p, caption)| (p.name().to_string(), caption.clone()))
        .collect();
    plots
        .par_iter()
        .map(|(p, _)| {
            plot::render::write(p, &figures_dir).map_err(failure)?;
            tick(format!("figure {}", p.name()));
            Ok(())
        })
        .collect::<Result<Vec<()>, Failure>>()?;

    let constraints =
        report::constraints::run(constraint_scenarios, &dir, &tick).map_err(failure)?;

    let command = std::iter::once("quadctl paper".to_string())
        .chain(sets.iter().map(|s| format!("--set {s}")))
        .chain((mc_runs != report::campaign::DEFAULT_RUNS).then(|| format!("--mc-runs {mc_runs}")))
        .collect::<Vec<_>>()
        .join(" ");
    let rotors = report::rotors::run(&dir, sets).map_err(failure)?;
    let baselines = report::baselines::run(&dir, sets).map_err(failure)?;
    let sensing = report::sensing::run(sets);
    let monte_carlo = match mc_runs {
        0 => Vec::new(),
        n => report::campaign::section(&dir, n, sets)?,
    };
    let results = report::Results {
        runs: &finished,
        figures: &captions,
        command,
        constraints: Some(&constraints),
        rotors: Some(&rotors),
        baselines: Some(&baselines),
        sensing: Some(&sensing),
        monte_carlo,
    };
    report::write(&dir, &results).map_err(failure)?;
    tick("report".into());
    progress.finish();

    print_summary(&results, &dir, started);
    let diverged: Vec<String> = finished
        .iter()
        .filter(|f| !f.output.termination.is_completed())
        .map(|f| format!("{}: {}", f.run.name, f.output.termination))
        .collect();
    if diverged.is_empty() {
        Ok(())
    } else {
        Err(Failure {
            code: 1,
            message: format!(
                "{} run(s) diverged (their files are written): {}",
                diverged.len(),
                diverged.join("; ")
            ),
        })
    }
}

/// The paper's figures: Figs. 3–7 (circle, one curve per parameter set plus the no-integral
/// run) and Figs. 8–12 (stretches, both controllers), with their captions.
fn figures(finished: &[Finished]) -> Vec<(plot::Plot, String)> {
    let mut out = Vec::new();
    let pick =
        |pred: &dyn Fn(&Finished) -> bool| finished.iter().filter(|f| pred(f)).collect::<Vec<_>>();
    let mut circle = pick(&|f| f.run.group == Group::Circle && f.run.integral_action);
    let nominal_without = grid::circle_name(1.0, false);
    circle.extend(pick(&|f| f.run.name == nominal_without));
    let stretches = pick(&|f| f.run.group == Group::Stretches);
    let named = |n: &[&str; 6]| FigureNames {
        path: n[0].into(),
        position: n[1].into(),
        position_error: n[2].into(),
        orientation: n[3].into(),
        orientation_error: n[4].into(),
        inputs: n[5].into(),
    };
    let groups = [
        (
            &circle,
            named(&[
                "fig03-path",
                "fig04-position",
                "fig05-position-error",
                "fig06-orientation",
                "fig07-orientation-error",
                "circle-inputs",
            ]),
            "Circle",
            [
                "paper Fig. 3",
                "paper Fig. 4",
                "paper Fig. 5",
                "paper Fig. 6",
                "paper Fig. 7",
                "not in the paper",
            ],
        ),
        (
            &stretches,
            named(&[
                "fig08-path",
                "fig09-position",
                "fig10-position-error",
                "fig11-orientation",
                "stretches-orientation-error",
                "fig12-inputs",
            ]),
            "Stretches",
            [
                "paper Fig. 8",
                "paper Fig. 9",
                "paper Fig. 10",
                "paper Fig. 11",
                "not in the paper",
                "paper Fig. 12",
            ],
        ),
    ];
    for (runs, names, title, paper_numbers) in groups {
        if runs.is_empty() {
            continue;
        }
        let views: Vec<RunView> = runs
            .iter()
            .map(|f| RunView {
                label: &f.run.label,
                rows: &f.output.trace.rows,
            })
            .collect();
        let onsets = plot::gust_onsets(&runs[0].scenario);
        let kinds = [
            "path following",
            "position",
            "position error",
            "orientation",
            "orientation error",
            "control inputs",
        ];
        for ((p, number), kind) in plot::run_figures(&names, title, &views, &onsets)
            .into_iter()
            .zip(paper_numbers)
            .zip(kinds)
        {
            out.push((p, format!("{title}: {kind} ({number})")));
        }
    }
    out
}

fn print_summary(results: &report::Results, dir: &Path, started: Instant) {
    println!(
        "paper §6 reproduced in {:.1} s; report in {}",
        started.elapsed().as_secs_f64(),
        dir.join("report.md").display()
    );
    print_table(
        "Table 1 (ISE)",
        &["x", "y", "z", "φ", "θ", "ψ"],
        &results.table_ise(),
    );
    print_table(
        "Table 2 (IADU)",
        &["U1", "τφ", "τθ", "τψ"],
        &results.table_iadu(),
    );
    for c in results.claims() {
        println!("  [{}] {}", c.verdict, c.claim);
    }
}

fn print_table(title: &str, names: &[&str], rows: &[(&'static str, report::tables::TableRow)]) {
    println!("{title:<18} MPC+H∞   backstepping  reduction   (paper)");
    for ((_, r), n) in rows.iter().zip(names) {
        println!(
            "  {n:<3} {:>14} {:>14} {:>10}  ({})",
            format::num(r.mpc_hinf),
            format::num(r.backstepping),
            format::pct(r.reduction_pct),
            format::pct(r.paper_reduction_pct)
        );
    }
}
