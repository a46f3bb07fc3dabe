//! The section "Beyond the paper: constraints" of `quadctl paper` (`docs/constrained.md` §4): the
//! built-in `saturation` scenario flown five ways — the E-SSPC with the clamp of (S19), with the
//! clamp and anti-windup, with the limits in its QP (S30–S32) without and with anti-windup, and
//! integral backstepping — compared on ISE, IADU, overshoot and settling after the step, time at
//! a limit and the QP statistics, with three figures and a plain verdict against the clamp and
//! the clamp with anti-windup. Every number is read from the runs (the two published overshoot
//! pairs of the clamped controller are quoted beside ours).
//!
//! The runs go to `runs/<name>/` with the grid's; the figures to `figures/`.

use super::doc::{Block, Doc};
use super::format::{num, pct};
use crate::output;
use crate::plot::{self, Figure, Panel, Plot, Series, PALETTE, REFERENCE};
use nalgebra::Vector3;
use quadctl::analysis::{self, Signal, Window};
use quadctl::control::esspc::{Constraints, QpLoopStats, QpStats};
use quadctl::metrics::{self, ControlTime, Metrics};
use quadctl::scenario::load::load;
use quadctl::scenario::{ControlLaw, ControllerKind, Scenario};
use quadctl::sim::{RunOutput, TraceRow};
use rayon::prelude::*;
use std::path::Path;

/// The built-in scenario of the section.
pub const SCENARIO: &str = "saturation";

/// The step of the `saturation` path: at this time [s] the reference jumps to (2, 0, 2.5) …
pub const STEP_AT_S: f64 = 2.0;
/// … and holds until this time [s].
pub const STEP_END_S: f64 = 12.0;
/// The settling band after the step [m]: 5 % of its 2 m in x, on every axis.
pub const SETTLE_TOLERANCE_M: f64 = 0.1;

/// Overshoot in x and z after the step [m] of the clamped E-SSPC as measured by the authors of
/// the specification (`docs/constrained.md` §4), quoted beside ours.
pub const PUBLISHED_CLAMP: [f64; 2] = [0.86, 0.79];
/// The same with anti-windup [m].
pub const PUBLISHED_CLAMP_AW: [f64; 2] = [0.15, 0.24];

/// One way of flying `saturation`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variant {
    /// Folder name under `runs/`.
    pub name: &'static str,
    /// Legend and table text.
    pub label: &'static str,
    /// `controller.kind`.
    pub controller: ControllerKind,
    /// `controller.esspc.constraints` (E-SSPC only).
    pub constraints: Constraints,
    /// `controller.anti_windup`.
    pub anti_windup: bool,
}

/// The five runs, in table order.
pub const VARIANTS: [Variant; 5] = [
    Variant {
        name: "saturation-clamp",
        label: "E-SSPC, clamp",
        controller: ControllerKind::MpcHinf,
        constraints: Constraints::None,
        anti_windup: false,
    },
    Variant {
        name: "saturation-clamp-anti-windup",
        label: "E-SSPC, clamp + anti-windup",
        controller: ControllerKind::MpcHinf,
        constraints: Constraints::None,
        anti_windup: true,
    },
    Variant {
        name: "saturation-qp",
        label: "E-SSPC, QP",
        controller: ControllerKind::MpcHinf,
        constraints: Constraints::Qp,
        anti_windup: false,
    },
    Variant {
        name: "saturation-qp-anti-windup",
        label: "E-SSPC, QP + anti-windup",
        controller: ControllerKind::MpcHinf,
        constraints: Constraints::Qp,
        anti_windup: true,
    },
    Variant {
        name: "saturation-backstepping",
        label: "integral backstepping",
        controller: ControllerKind::Backstepping,
        constraints: Constraints::None,
        anti_windup: false,
    },
];

/// The keys the section sets itself (a `paper --set` of them is overridden for its runs).
pub const SECTION_KEYS: [&str; 3] = [
    "controller.kind",
    "controller.anti_windup",
    "controller.esspc.constraints",
];

/// The scenario of `variant`: `base` (the built-in with the user's `--set`s) with the keys of
/// [`SECTION_KEYS`] set as the variant says.
pub fn configure(base: &Scenario, variant: &Variant) -> Scenario {
    let mut s = base.clone();
    s.controller.set_kind(variant.controller);
    s.controller.anti_windup = variant.anti_windup;
    if let ControlLaw::MpcHinf { esspc, .. } = &mut s.controller.law {
        esspc.constraints = variant.constraints;
    }
    s
}

/// One finished run of the section.
pub struct VariantRun {
    /// What was flown.
    pub variant: Variant,
    /// The scenario as run.
    pub scenario: Scenario,
    /// Trace, termination and QP statistics.
    pub output: RunOutput,
    /// Its indexes.
    pub metrics: Metrics,
    /// Measured control times (wall clock).
    pub control_time: ControlTime,
}

impl VariantRun {
    /// Overshoot after the step in x, y, z [m] (`quadctl::analysis::overshoot` from the first
    /// row after the jump to the end of the hold).
    pub fn overshoot(&self) -> Vector3<f64> {
        analysis::overshoot(&self.output.trace, self.step_window())
    }

    /// Time from the step until every position error stays within [`SETTLE_TOLERANCE_M`] up to
    /// the end of the hold [s]; `None` if it never does.
    pub fn settling_time(&self) -> Option<f64> {
        analysis::settle_time(
            &self.output.trace,
            Window::Between {
                from_s: STEP_AT_S,
                to_s: STEP_END_S,
            },
            Signal::Position,
            SETTLE_TOLERANCE_M,
        )
        .map(|t| t - STEP_AT_S)
    }

    /// The rows after the jump (the row at the step time itself may still hold the old
    /// reference) up to the end of the hold.
    fn step_window(&self) -> Window {
        Window::Between {
            from_s: STEP_AT_S + self.scenario.timing.plant_step_s / 2.0,
            to_s: STEP_END_S,
        }
    }
}

/// The section's runs and figures.
pub struct Section {
    /// In [`VARIANTS`] order.
    pub runs: Vec<VariantRun>,
    /// The figures written, as (stem, caption).
    pub figures: Vec<(String, String)>,
}

/// Progress steps of the section: its runs, its figures.
pub const STEPS: usize = VARIANTS.len() + 3;

/// The five scenarios: the `saturation` built-in with the user's `--set`s, edited by
/// [`configure`] per variant and validated (before anything runs).
///
/// # Errors
/// A `--set` the built-in refuses, or a variant that does not build.
pub fn scenarios(sets: &[String]) -> anyhow::Result<Vec<Scenario>> {
    let base = load(SCENARIO, sets)?;
    VARIANTS
        .iter()
        .map(|v| {
            let s = configure(&base, v);
            s.build().map_err(|e| anyhow::anyhow!("{}: {e}", v.name))?;
            Ok(s)
        })
        .collect()
}

/// Runs the [`scenarios`] on the cores, writes each into `dir/runs/<name>/` and the section's
/// figures into `dir/figures/`; `tick` is called after each run and figure.
///
/// # Errors
/// A file that cannot be written (a scenario that no longer builds).
pub fn run(
    scenarios: Vec<Scenario>,
    dir: &Path,
    tick: &(dyn Fn(String) + Sync),
) -> anyhow::Result<Section> {
    let runs = VARIANTS
        .into_par_iter()
        .zip(scenarios)
        .map(|(variant, scenario)| {
            let mut sim = scenario
                .build()
                .map_err(|e| anyhow::anyhow!("{}: {e}", variant.name))?;
            let output = sim.run();
            let metrics = metrics::score(&output);
            let control_time = metrics::control_time(&output.control_times);
            output::write_run(
                &dir.join("runs").join(variant.name),
                &scenario,
                &output,
                &metrics,
                &control_time,
            )?;
            tick(format!("{} ({})", variant.name, output.termination));
            Ok(VariantRun {
                variant,
                scenario,
                output,
                metrics,
                control_time,
            })
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    let mut section = Section {
        runs,
        figures: Vec::new(),
    };
    let figures_dir = dir.join("figures");
    std::fs::create_dir_all(&figures_dir)?;
    let plots = section.plots();
    plots
        .par_iter()
        .map(|(p, _)| {
            plot::render::write(p, &figures_dir)?;
            tick(format!("figure {}", p.name()));
            Ok(())
        })
        .collect::<anyhow::Result<Vec<()>>>()?;
    section.figures = plots
        .into_iter()
        .map(|(p, caption)| (p.name().to_string(), caption))
        .collect();
    Ok(section)
}

fn pair(o: [f64; 2]) -> String {
    format!("{} m in x, {} m in z", num(o[0]), num(o[1]))
}

fn xz(v: Vector3<f64>) -> [f64; 2] {
    [v.x, v.z]
}

/// The commanded tilt acos(cos φc cos θc) of a row [rad].
fn commanded_tilt(r: &TraceRow) -> f64 {
    (r.eta_cmd.x.cos() * r.eta_cmd.y.cos())
        .clamp(-1.0, 1.0)
        .acos()
}

impl Section {
    fn by_name(&self, name: &str) -> Option<&VariantRun> {
        self.runs.iter().find(|r| r.variant.name == name)
    }

    /// The verdicts, one sentence each: does each QP run beat the clamp, and the clamp with
    /// anti-windup, on the overshoot after the step (beat: no larger in x and in z)?
    pub fn verdicts(&self) -> Vec<String> {
        let (Some(clamp), Some(clamp_aw)) = (
            self.by_name(VARIANTS[0].name),
            self.by_name(VARIANTS[1].name),
        ) else {
            return Vec::new();
        };
        let (c, caw) = (xz(clamp.overshoot()), xz(clamp_aw.overshoot()));
        let mut out = vec![format!(
            "Measured here: the clamp overshoots {} after the step (published: {}); the clamp \
             with anti-windup {} (published: {}).",
            pair(c),
            pair(PUBLISHED_CLAMP),
            pair(caw),
            pair(PUBLISHED_CLAMP_AW)
        )];
        for name in [VARIANTS[2].name, VARIANTS[3].name] {
            let Some(q) = self.by_name(name) else {
                continue;
            };
            let o = xz(q.overshoot());
            // "beats" when no larger on both axes; otherwise which axis is lower, if one is.
            let says = |what: &str, than: [f64; 2]| {
                let (verdict, detail) = match [o[0] <= than[0], o[1] <= than[1]] {
                    [true, true] => ("**beats**", ""),
                    [true, false] => ("**does not beat**", ": lower in x, higher in z"),
                    [false, true] => ("**does not beat**", ": higher in x, lower in z"),
                    [false, false] => ("**does not beat**", ""),
                };
                format!("{verdict} {what} ({}{detail})", pair(than))
            };
            out.push(format!(
                "{} overshoots {}: it {} and {}.",
                q.variant.label,
                pair(o),
                says("the clamp", c),
                says("the clamp with anti-windup", caw),
            ));
        }
        let settle = |name: &str| self.by_name(name).and_then(VariantRun::settling_time);
        if let (Some(q), Some(a)) = (settle(VARIANTS[3].name), settle(VARIANTS[1].name)) {
            out.push(format!(
                "Settling after the step (within {} m): {} s with the QP and anti-windup, {} s \
                 with the clamp and anti-windup.",
                num(SETTLE_TOLERANCE_M),
                num(q),
                num(a)
            ));
        }
        out
    }

    /// The comparison table: one row per run.
    pub fn table(&self) -> Block {
        Block::Table {
            header: [
                "run",
                "termination",
                "ISE x",
                "ISE z",
                "IADU U1",
                "overshoot x [m]",
                "overshoot z [m]",
                "settling [s]",
                "at thrust limit",
                "at tilt limit",
                "position update median / p99 [µs]",
            ]
            .map(String::from)
            .to_vec(),
            rows: self
                .runs
                .iter()
                .map(|r| {
                    let m = &r.metrics;
                    let o = r.overshoot();
                    vec![
                        r.variant.label.to_string(),
                        r.output.termination.to_string(),
                        num(m.ise.x),
                        num(m.ise.z),
                        num(m.iadu.thrust),
                        num(o.x),
                        num(o.z),
                        r.settling_time().map_or("not settled".into(), num),
                        pct(100.0 * m.thrust_limit_fraction),
                        pct(100.0 * m.tilt_limit_fraction),
                        format!(
                            "{} / {}",
                            num(r.control_time.position.median),
                            num(r.control_time.position.p99)
                        ),
                    ]
                })
                .collect(),
        }
    }

    /// The QP statistics of the QP runs, one row per run and loop.
    pub fn qp_table(&self) -> Block {
        let mut rows = Vec::new();
        for r in &self.runs {
            let Some(QpStats { height, xy }) = r.output.controller.get::<QpStats>().copied() else {
                continue;
            };
            for (name, s) in [("height", height), ("x–y", xy)] {
                rows.push(qp_row(r.variant.label, name, &s));
            }
        }
        Block::Table {
            header: [
                "run",
                "loop",
                "iterations median / p99 / max",
                "median when active",
                "active",
                "infeasible",
                "at iteration cap",
                "solve median / p99 [µs]",
            ]
            .map(String::from)
            .to_vec(),
            rows,
        }
    }

    /// The three figures: position (x, z), thrust with its limits, commanded tilt with its
    /// limit, every run on each.
    pub fn plots(&self) -> Vec<(Plot, String)> {
        let Some(first) = self.runs.first() else {
            return Vec::new();
        };
        let s = &first.scenario;
        let (t0, t1) = (0.0, s.duration_s);
        let markers = plot::gust_onsets(s);
        let color = |i: usize| PALETTE[i % PALETTE.len()];
        let curves = |f: &dyn Fn(&TraceRow) -> f64| -> Vec<Series> {
            self.runs
                .iter()
                .enumerate()
                .map(|(i, r)| Series {
                    label: r.variant.label.to_string(),
                    color: color(i),
                    dashed: false,
                    points: plot::decimate(r.output.trace.rows.iter().map(|row| (row.t, f(row)))),
                })
                .collect()
        };
        let level = |label: String, value: f64| Series {
            label,
            color: REFERENCE,
            dashed: true,
            points: vec![(t0, value), (t1, value)],
        };
        let figure = |name: &str, what: &str, panels: Vec<Panel>| {
            Plot::Lines(Figure {
                name: name.to_string(),
                title: format!("Saturation: {what}"),
                x_label: "t [s]".into(),
                panels,
                markers: markers.clone(),
            })
        };
        let position = [(0, "x"), (2, "z")]
            .map(|(a, axis)| {
                let mut series = vec![Series {
                    label: "reference".into(),
                    color: REFERENCE,
                    dashed: true,
                    points: plot::decimate(
                        first
                            .output
                            .trace
                            .rows
                            .iter()
                            .map(|r| (r.t, r.position_ref[a])),
                    ),
                }];
                series.extend(curves(&|r| r.position[a]));
                Panel {
                    y_label: format!("{axis} [m]"),
                    series,
                }
            })
            .to_vec();
        let c = &s.controller;
        let thrust_max = c.thrust_max(&s.vehicle.tuning());
        let mut thrust = curves(&|r| r.thrust_cmd);
        thrust.push(level(format!("limit {} N", num(thrust_max)), thrust_max));
        let mut tilt = curves(&commanded_tilt);
        tilt.push(level(
            format!("limit {} rad", num(c.tilt_max_rad)),
            c.tilt_max_rad,
        ));
        vec![
            (
                figure("saturation-position", "position", position),
                "Saturation: position x and z against the reference (not in the paper)".into(),
            ),
            (
                figure(
                    "saturation-thrust",
                    "commanded thrust",
                    vec![Panel {
                        y_label: "U1 [N]".into(),
                        series: thrust,
                    }],
                ),
                "Saturation: commanded thrust U1 with its limit (not in the paper)".into(),
            ),
            (
                figure(
                    "saturation-tilt",
                    "commanded tilt",
                    vec![Panel {
                        y_label: "acos(cos φc cos θc) [rad]".into(),
                        series: tilt,
                    }],
                ),
                "Saturation: commanded tilt with its limit (not in the paper)".into(),
            ),
        ]
    }

    /// Appends the section to `d`.
    pub fn push(&self, d: &mut Doc) {
        d.push(Block::Heading(1, "Beyond the paper: constraints".into()));
        let s = self.runs.first().map(|r| &r.scenario);
        d.push(Block::Paragraph(format!(
            "The paper chooses predictive control for its constraints, then clamps the \
             unconstrained minimiser (S19). With `controller.esspc.constraints = \"qp\"` the \
             E-SSPC solves the condensed QP (S30) under the thrust bounds and the tilt polygon \
             (S31) with the dual active-set solver (S32) instead (`docs/constrained.md`). The \
             built-in `{SCENARIO}` scenario ({}) makes the limits bite: +30 % mass, thrust limit \
             {} N (hover {} N), tilt limit {} rad, a step of (2, 0, 1.5) m at {} s. Overshoot: \
             largest error past the reference after the step, up to {} s; settling: time after \
             the step until every position error stays within {} m up to {} s; at a limit: \
             share of position updates with the thrust (tilt) clamped by (S19) or a thrust \
             (polygon) row of the first move active in the QP. The section sets {} itself for \
             its runs; every other `--set` of `quadctl paper` applies to them too.",
            s.map_or(0.0, |s| s.duration_s).to_string() + " s",
            s.map_or("?".into(), |s| num(s
                .controller
                .thrust_max(&s.vehicle.tuning()))),
            s.and_then(|s| s.vehicle.params().ok().map(|v| (v, s.plant.mass_scale)))
                .map_or("?".into(), |(v, k)| num(v.hover_thrust() * k)),
            s.map_or("?".into(), |s| num(s.controller.tilt_max_rad)),
            num(STEP_AT_S),
            num(STEP_END_S),
            num(SETTLE_TOLERANCE_M),
            num(STEP_END_S),
            SECTION_KEYS
                .iter()
                .map(|k| format!("`{k}`"))
                .collect::<Vec<_>>()
                .join(", "),
        )));
        d.push(self.table());
        d.push(Block::Heading(2, "Verdict".into()));
        d.push(Block::List(self.verdicts()));
        d.push(Block::Heading(2, "QP statistics".into()));
        d.push(self.qp_table());
        d.push(Block::Paragraph(
            "Iterations: active-set changes per sample (0 when the unconstrained minimiser is \
             feasible and the warm start guessed no row); median when active: over the samples \
             whose solution has an active row, where the warm start can pay. Solve times are \
             wall times on this machine (also in each run's `timing.json`)."
                .into(),
        ));
        for (stem, caption) in &self.figures {
            d.push(Block::Figure {
                stem: stem.clone(),
                caption: caption.clone(),
            });
        }
    }
}

fn qp_row(run: &str, name: &str, s: &QpLoopStats) -> Vec<String> {
    vec![
        run.to_string(),
        name.to_string(),
        format!(
            "{} / {} / {}",
            s.iterations_median, s.iterations_p99, s.iterations_max
        ),
        s.iterations_median_active.to_string(),
        pct(100.0 * s.active_fraction),
        s.infeasible_count.to_string(),
        s.iteration_limit_count.to_string(),
        format!(
            "{} / {}",
            num(s.solve_time_us.median),
            num(s.solve_time_us.p99)
        ),
    ]
}
