//! The section "Beyond the paper: a rotor-level vehicle" of `quadctl paper` (docs/vehicle.md):
//! the built-in `circle-rotors` (the paper's circle on the paper vehicle's four rotors, with
//! motor lag, aerodynamics, mean wind, light Dryden turbulence and the paper's gusts scaled to
//! the rotors) for the three parameter sets and both controllers, each beside the same scenario
//! on the ideal plant; and the same circle in moderate turbulence (W20 = 15.4 m/s) as its own
//! row. Its runs are written to `runs/` and its figures to `figures/` like the grid's.
//!
//! 14 runs of 40 s (≈ 0.1 s each in a release build): the section adds little to `paper`.

use super::doc::{Block, Doc};
use super::format::{num, pct};
use crate::builtin;
use crate::load::{self, Source};
use crate::output;
use crate::plot::{self, RunView};
use quadctl::analysis::{rms_error, Signal, Window};
use quadctl::metrics::{self, Metrics};
use quadctl::scenario::PlantKind;
use quadctl::scenario::{ControllerKind, PlantModelConfig, Scenario};
use quadctl::sim::RunOutput;
use rayon::prelude::*;
use std::path::Path;

/// The built-in scenario of the section.
pub const SCENARIO: &str = "circle-rotors";
/// W20 of the moderate-turbulence row [m/s] (S29).
pub const W20_MODERATE: f64 = 15.4;
/// The bound on the position-error RMS over [10 s, T] [m].
pub const RMS_BOUND_M: f64 = 0.15;
/// Start of the RMS window [s] (after the initial yaw transient).
pub const RMS_FROM_S: f64 = 10.0;

/// The vehicle scales 1 + δ, nominal first.
const SCALES: [f64; 3] = [1.0, 0.7, 1.3];
const CONTROLLERS: [ControllerKind; 2] = [ControllerKind::MpcHinf, ControllerKind::Backstepping];

/// What one run of the section is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Case {
    /// 1 + δm = 1 + δJ.
    pub scale: f64,
    /// Which controller.
    pub controller: ControllerKind,
    /// Which plant.
    pub plant: PlantKind,
    /// Moderate instead of light turbulence.
    pub moderate: bool,
}

impl Case {
    /// The run's folder name under `runs/`.
    pub fn name(&self) -> String {
        let plant = match (self.plant, self.moderate) {
            (PlantKind::Ideal, _) => "-ideal",
            (PlantKind::Rotors, true) => "-moderate",
            (PlantKind::Rotors, false) => "",
        };
        format!(
            "{SCENARIO}{plant}-scale-{:.1}-{}",
            self.scale,
            self.controller.name()
        )
    }

    /// Legend text.
    pub fn label(&self) -> String {
        let delta = ((self.scale - 1.0) * 100.0f64).round();
        if delta == 0.0 {
            "nominal".into()
        } else {
            format!("δm = δJ = {delta:+} %")
        }
    }

    /// `base` (the built-in with the user's `--set`s) edited for this case.
    fn scenario(&self, base: &Scenario) -> Scenario {
        let mut s = base.clone();
        s.plant.mass_scale = self.scale;
        s.plant.inertia_scale = self.scale;
        s.controller.integral_action = true;
        s.controller.set_kind(self.controller);
        if self.moderate {
            s.wind.turbulence.w20_m_s = W20_MODERATE;
        }
        if self.plant == PlantKind::Ideal {
            s.plant.model = PlantModelConfig::ideal();
            s.vehicle = s.vehicle.without_rotor_keys();
        }
        s
    }
}

/// One finished run of the section.
pub struct RotorRun {
    /// What it is.
    pub case: Case,
    /// Its trace and termination.
    pub output: RunOutput,
    /// Its indexes.
    pub metrics: Metrics,
    /// Position-error RMS over [10 s, T] [m].
    pub rms_m: f64,
}

/// The section's results, or why it was not run.
pub enum RotorSection {
    /// Every run, in [`cases`] order, and the figures written as (stem, caption).
    Ran {
        /// The runs.
        runs: Vec<RotorRun>,
        /// The figures.
        figures: Vec<(String, String)>,
    },
    /// The user's `--set`s do not apply to `circle-rotors` (the message says why).
    NotRun(String),
}

/// Every case, in report order: the rotor plant and the ideal plant for each controller and
/// scale, then moderate turbulence for each controller (nominal vehicle).
pub fn cases() -> Vec<Case> {
    let mut out = Vec::new();
    for controller in CONTROLLERS {
        for plant in [PlantKind::Rotors, PlantKind::Ideal] {
            for scale in SCALES {
                out.push(Case {
                    scale,
                    controller,
                    plant,
                    moderate: false,
                });
            }
        }
    }
    for controller in CONTROLLERS {
        out.push(Case {
            scale: 1.0,
            controller,
            plant: PlantKind::Rotors,
            moderate: true,
        });
    }
    out
}

/// Runs the section: `circle-rotors` with the user's `sets`, each case written to
/// `dir/runs/<name>/`, the figures to `dir/figures/`.
///
/// # Errors
/// A file that cannot be written.
pub fn run(dir: &Path, sets: &[String]) -> anyhow::Result<RotorSection> {
    let source = Source {
        name: format!("{SCENARIO} (built-in)"),
        text: builtin::find(SCENARIO).unwrap_or_default().to_string(),
    };
    let base = match load::parse(&source, sets) {
        Ok(s) => s,
        Err(e) => return Ok(RotorSection::NotRun(e.to_string())),
    };
    let scenarios: Vec<(Case, Scenario)> = cases()
        .into_iter()
        .map(|c| (c, c.scenario(&base)))
        .collect();
    if let Some(e) = scenarios
        .iter()
        .find_map(|(c, s)| s.build().err().map(|e| format!("{}: {e}", c.name())))
    {
        return Ok(RotorSection::NotRun(e));
    }
    let runs = scenarios
        .into_par_iter()
        .map(|(case, s)| -> anyhow::Result<RotorRun> {
            let output = s.build().map_err(|e| anyhow::anyhow!("{e}"))?.run();
            let metrics = metrics::score(&output);
            let times = metrics::control_time(&output.control_times);
            output::write_run(
                &dir.join("runs").join(case.name()),
                &s,
                &output,
                &metrics,
                &times,
            )?;
            let rms_m = rms_error(&output.trace, Window::From(RMS_FROM_S), Signal::Position);
            Ok(RotorRun {
                case,
                output,
                metrics,
                rms_m,
            })
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    let figures = write_figures(&dir.join("figures"), &runs, &base)?;
    Ok(RotorSection::Ran { runs, figures })
}

/// Position error, rotor speeds and wind of the three parameter sets (MPC + H∞, rotor plant,
/// light turbulence), and the position error of the moderate-turbulence runs.
fn write_figures(
    dir: &Path,
    runs: &[RotorRun],
    base: &Scenario,
) -> anyhow::Result<Vec<(String, String)>> {
    std::fs::create_dir_all(dir)?;
    let onsets = plot::gust_onsets(base);
    let labels: Vec<String> = runs.iter().map(|r| r.case.label()).collect();
    let views = |pick: &dyn Fn(&Case) -> bool| -> Vec<RunView> {
        runs.iter()
            .zip(&labels)
            .filter(|(r, _)| pick(&r.case))
            .map(|(r, label)| RunView {
                label,
                rows: &r.output.trace.rows,
            })
            .collect()
    };
    let light = views(&|c| {
        c.plant == PlantKind::Rotors && !c.moderate && c.controller == ControllerKind::MpcHinf
    });
    let title = "circle-rotors (MPC + H∞)";
    let mut plots: Vec<(plot::Plot, String)> = Vec::new();
    let names = plot::FigureNames::plain("rotors-");
    if let Some(p) = plot::run_figures(&names, title, &light, &onsets)
        .into_iter()
        .nth(2)
    {
        plots.push((
            p,
            "Rotor plant, light turbulence: position error of the three parameter sets".into(),
        ));
    }
    let rotor = plot::rotor_figures("rotors-speeds", "rotors-wind", title, &light, &onsets);
    for (p, caption) in rotor.into_iter().zip([
        "Rotor plant: rotor speeds Ω_i (solid) and their commands (dashed)",
        "Rotor plant: the wind (mean 2 m/s along x, light Dryden turbulence)",
    ]) {
        plots.push((p, caption.into()));
    }
    let moderate_labels: Vec<String> = runs
        .iter()
        .map(|r| r.case.controller.name().to_string())
        .collect();
    let moderate: Vec<RunView> = runs
        .iter()
        .zip(&moderate_labels)
        .filter(|(r, _)| r.case.moderate)
        .map(|(r, label)| RunView {
            label,
            rows: &r.output.trace.rows,
        })
        .collect();
    let names = plot::FigureNames::plain("rotors-moderate-");
    if let Some(p) = plot::run_figures(
        &names,
        "circle-rotors, moderate turbulence",
        &moderate,
        &onsets,
    )
    .into_iter()
    .nth(2)
    {
        plots.push((
            p,
            "Rotor plant, moderate turbulence (W20 = 15.4 m/s): position error, both controllers"
                .into(),
        ));
    }
    plots
        .par_iter()
        .map(|(p, _)| plot::render::write(p, dir))
        .collect::<anyhow::Result<Vec<_>>>()?;
    Ok(plots
        .into_iter()
        .map(|(p, c)| (p.name().to_string(), c))
        .collect())
}

/// Σ of the position ISE over x, y, z [m²·s].
fn position_ise(m: &Metrics) -> f64 {
    m.ise.x + m.ise.y + m.ise.z
}

/// Σ of the IADU over U1, τφ, τθ, τψ.
fn total_iadu(m: &Metrics) -> f64 {
    m.iadu.to_array().iter().sum()
}

impl RotorSection {
    /// Appends the section to `d`.
    pub fn push(&self, d: &mut Doc) {
        d.push(Block::Heading(
            1,
            "Beyond the paper: a rotor-level vehicle".into(),
        ));
        let (runs, figures) = match self {
            RotorSection::NotRun(why) => {
                d.push(Block::Paragraph(format!(
                    "Not run: the overrides of this command do not apply to `{SCENARIO}` ({why})."
                )));
                return;
            }
            RotorSection::Ran { runs, figures } => (runs, figures),
        };
        d.push(Block::Paragraph(format!(
            "The paper's plant applies any thrust and torque inside a box. `{SCENARIO}` flies the \
             same circle on the paper vehicle's four rotors (docs/vehicle.md, S24–S27): first-order \
             motors (τ_m = 5 ms), speeds 0–1500 rad/s (20 N in all), rotor and frame drag, \
             `prioritized` allocation, a mean wind of 2 m/s along x with light Dryden turbulence \
             (W20 = 7.7 m/s at 10 m, S29), and the paper's gusts scaled to what the rotors can \
             resist (0.5 N, 0.2 N·m, 0.05 N·m in yaw). Each run is shown beside the same scenario \
             on the ideal plant (which the wind does not touch, so its columns repeat the \
             light-turbulence runs on the moderate rows). Integral action on; RMS is the \
             position-error RMS over [{} s, T].",
            num(RMS_FROM_S)
        )));
        let find = |c: &Case| runs.iter().find(|r| r.case == *c);
        let mut rows = Vec::new();
        for r in runs.iter().filter(|r| r.case.plant == PlantKind::Rotors) {
            let ideal = find(&Case {
                plant: PlantKind::Ideal,
                moderate: false,
                ..r.case
            });
            let m = &r.metrics;
            rows.push(vec![
                r.case.controller.name().to_string(),
                r.case.label(),
                if r.case.moderate {
                    "moderate (15.4)"
                } else {
                    "light (7.7)"
                }
                .into(),
                r.output.termination.to_string(),
                num(r.rms_m),
                ideal.map_or("–".into(), |i| num(i.rms_m)),
                num(position_ise(m)),
                ideal.map_or("–".into(), |i| num(position_ise(&i.metrics))),
                num(total_iadu(m)),
                ideal.map_or("–".into(), |i| num(total_iadu(&i.metrics))),
                pct(100.0 * m.rotor_saturation_fraction.unwrap_or(0.0)),
                pct(100.0 * m.allocation_yaw_dropped_fraction.unwrap_or(0.0)),
            ]);
        }
        d.push(Block::Table {
            header: [
                "controller",
                "parameters",
                "turbulence (W20 m/s)",
                "termination",
                "RMS [m]",
                "RMS ideal [m]",
                "ISE x+y+z",
                "ISE ideal",
                "IADU Σ",
                "IADU ideal",
                "rotor saturation",
                "yaw dropped",
            ]
            .map(String::from)
            .to_vec(),
            rows,
        });
        d.push(Block::List(self.verdicts(runs)));
        for (stem, caption) in figures {
            d.push(Block::Figure {
                stem: stem.clone(),
                caption: caption.clone(),
            });
        }
    }

    /// How the verdicts change from the ideal plant to the rotor plant, in plain words, every
    /// number read from the runs.
    fn verdicts(&self, runs: &[RotorRun]) -> Vec<String> {
        let light = |plant: PlantKind, controller: ControllerKind| -> Vec<&RotorRun> {
            runs.iter()
                .filter(|r| {
                    r.case.plant == plant && r.case.controller == controller && !r.case.moderate
                })
                .collect()
        };
        let mut out = Vec::new();
        // 1. The tracking bound.
        for plant in [PlantKind::Ideal, PlantKind::Rotors] {
            let mpc = light(plant, ControllerKind::MpcHinf);
            let within = mpc
                .iter()
                .filter(|r| r.output.termination.is_completed() && r.rms_m < RMS_BOUND_M)
                .count();
            let worst = mpc.iter().map(|r| r.rms_m).fold(0.0, f64::max);
            out.push(format!(
                "{}: MPC + H∞ completes with RMS < {} m in {within} of {} parameter sets (worst {} m).",
                plant_name(plant),
                num(RMS_BOUND_M),
                mpc.len(),
                num(worst)
            ));
        }
        // 2. Which controller tracks better, and which moves its inputs less.
        let mut compare = |what: &str, f: fn(&Metrics) -> f64| {
            let wins = |plant| {
                let (m, b) = (
                    light(plant, ControllerKind::MpcHinf),
                    light(plant, ControllerKind::Backstepping),
                );
                let n = m
                    .iter()
                    .zip(&b)
                    .filter(|(m, b)| f(&m.metrics) < f(&b.metrics))
                    .count();
                (n, m.len().min(b.len()))
            };
            let (ideal, rotors) = (wins(PlantKind::Ideal), wins(PlantKind::Rotors));
            // The verdict of a plant: MPC + H∞ lower in every set, in none, or mixed.
            let verdict = |(n, total): (usize, usize)| match n {
                0 => 0,
                n if n == total => 2,
                _ => 1,
            };
            let same = verdict(ideal) == verdict(rotors);
            out.push(format!(
                "{what}: MPC + H∞ is lower than backstepping in {} of {} sets on the ideal plant and \
                 {} of {} on the rotor plant — the verdict {}.",
                ideal.0,
                ideal.1,
                rotors.0,
                rotors.1,
                if same { "does not change" } else { "changes" }
            ));
        };
        compare("Position ISE (x + y + z)", position_ise);
        compare("IADU (U1 + τ)", total_iadu);
        // 3. What the rotors cost.
        let ratio: Vec<f64> = light(PlantKind::Rotors, ControllerKind::MpcHinf)
            .iter()
            .zip(light(PlantKind::Ideal, ControllerKind::MpcHinf))
            .filter(|(_, i)| i.rms_m > 0.0)
            .map(|(r, i)| r.rms_m / i.rms_m)
            .collect();
        if !ratio.is_empty() {
            let (lo, hi) = ratio
                .iter()
                .fold((f64::INFINITY, 0.0f64), |(l, h), x| (l.min(*x), h.max(*x)));
            out.push(format!(
                "The rotor plant in light turbulence multiplies the MPC + H∞ position RMS by {}–{} \
                 against the ideal plant (motor lag, drag, the wind and the rotors' limits).",
                num(lo),
                num(hi)
            ));
        }
        // 4. Moderate turbulence.
        for r in runs.iter().filter(|r| r.case.moderate) {
            out.push(format!(
                "Moderate turbulence (W20 = {} m/s), {}: {}, position RMS {} m, rotor saturation {}.",
                num(W20_MODERATE),
                r.case.controller.name(),
                r.output.termination,
                num(r.rms_m),
                pct(100.0 * r.metrics.rotor_saturation_fraction.unwrap_or(0.0))
            ));
        }
        out
    }
}

fn plant_name(p: PlantKind) -> &'static str {
    match p {
        PlantKind::Ideal => "Ideal plant",
        PlantKind::Rotors => "Rotor plant",
    }
}
