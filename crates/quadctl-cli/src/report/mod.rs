//! The report of `quadctl paper`: `report.md`, `report.html` and `summary.json`, every number
//! read from the runs (only the paper's own published values are constants, in [`PAPER_ISE`] and
//! [`PAPER_IADU`]).

pub mod doc;

use crate::paper::{Finished, Group};
use doc::{Block, Doc};
use quadctl::control::backstepping::BacksteppingGains;
use quadctl::metrics::Metrics;
use quadctl::scenario::ControllerKind;
use quadctl::sim::TraceRow;
use serde::Serialize;
use std::path::Path;

/// Paper Table 1 (ISE), x, y, z, φ, θ, ψ: (MPC + NL H∞, backstepping, reduction [%]) as the
/// paper prints them (scenarios.md).
pub const PAPER_ISE: [(f64, f64, f64); 6] = [
    (18.2883, 26.1467, 30.05),
    (16.4420, 22.0603, 25.47),
    (11.2947, 19.0209, 40.62),
    (4.6388, 19.4346, 76.13),
    (4.7846, 8.0633, 40.66),
    (4.6225, 5.2219, 11.48),
];

/// Paper Table 2 (IADU), U1, τφ, τθ, τψ: (MPC + NL H∞, backstepping, reduction [%]) as printed.
pub const PAPER_IADU: [(f64, f64, f64); 4] = [
    (17.6692, 20.8502, 15.26),
    (63.9550, 199.9717, 68.02),
    (65.4172, 220.3820, 70.32),
    (18.7141, 43.1515, 56.63),
];

/// Steady-state tolerances of the circle claims: 5 mm and 2 mrad (the paper says "null").
pub const STEADY_POSITION_M: f64 = 5e-3;
/// See [`STEADY_POSITION_M`].
pub const STEADY_ATTITUDE_RAD: f64 = 2e-3;
/// A vehicle farther than this from the path at the end "never returns" (5 cm).
pub const LOST_POSITION_M: f64 = 5e-2;

const COORDINATES: [&str; 6] = ["x", "y", "z", "phi", "theta", "psi"];
const COORDINATE_NAMES: [&str; 6] = ["x", "y", "z", "φ", "θ", "ψ"];
const INPUTS: [&str; 4] = ["thrust", "tau_phi", "tau_theta", "tau_psi"];
const INPUT_NAMES: [&str; 4] = ["U1", "τφ", "τθ", "τψ"];

/// 100 · (baseline − proposed) / baseline [%].
pub fn reduction(proposed: f64, baseline: f64) -> f64 {
    100.0 * (baseline - proposed) / baseline
}

/// A number with 4 significant digits, plain where readable, trailing zeros dropped.
pub fn num(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    let a = x.abs();
    if a == 0.0 {
        return "0".into();
    }
    let trim = |s: String| {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    };
    if (1e-3..1e5).contains(&a) {
        let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
        trim(format!("{x:.decimals$}"))
    } else {
        let s = format!("{x:.3e}");
        match s.split_once('e') {
            Some((m, e)) => format!("{}e{e}", trim(m.to_string())),
            None => s,
        }
    }
}

/// A percentage with two decimals, as the paper prints them.
pub fn pct(x: f64) -> String {
    format!("{x:.2} %")
}

/// One row of a comparison table.
#[derive(Debug, Clone, Serialize)]
pub struct TableRow {
    /// Ours, MPC + H∞.
    pub mpc_hinf: f64,
    /// Ours, backstepping.
    pub backstepping: f64,
    /// Our reduction [%].
    pub reduction_pct: f64,
    /// The paper's MPC + H∞.
    pub paper_mpc_hinf: f64,
    /// The paper's backstepping.
    pub paper_backstepping: f64,
    /// The paper's reduction [%].
    pub paper_reduction_pct: f64,
}

/// A claim of the paper and our verdict.
#[derive(Debug, Clone, Serialize)]
pub struct Claim {
    /// What the paper says.
    pub claim: String,
    /// `reproduced` or `not reproduced`.
    pub verdict: &'static str,
    /// The numbers that decide it.
    pub evidence: String,
}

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
    metrics: &'a Metrics,
}

/// `summary.json`.
#[derive(Serialize)]
struct Summary<'a> {
    quadctl_version: &'static str,
    runs: Vec<RunSummary<'a>>,
    table1_ise: std::collections::BTreeMap<&'static str, TableRow>,
    table2_iadu: std::collections::BTreeMap<&'static str, TableRow>,
    backstepping_tuning: String,
    claims: &'a [Claim],
}

/// The results the report is made of.
pub struct Results<'a> {
    /// Every run of the grid, in grid order.
    pub runs: &'a [Finished],
    /// The figures written, as (stem, caption), in order.
    pub figures: &'a [(String, String)],
    /// The command line that produced them.
    pub command: String,
}

impl Results<'_> {
    fn find(
        &self,
        group: Group,
        kind: ControllerKind,
        scale: f64,
        integral: bool,
    ) -> Option<&Finished> {
        self.runs.iter().find(|f| {
            f.run.group == group
                && f.scenario.controller.kind() == kind
                && f.run.scale == scale
                && f.scenario.controller.integral_action == integral
        })
    }

    fn stretches(&self) -> Option<(&Finished, &Finished)> {
        Some((
            self.find(Group::Stretches, ControllerKind::MpcHinf, 1.0, true)?,
            self.find(Group::Stretches, ControllerKind::Backstepping, 1.0, true)?,
        ))
    }

    /// Table 1: ISE per coordinate.
    pub fn table_ise(&self) -> Vec<(&'static str, TableRow)> {
        self.comparison(|m| m.ise.to_array(), &COORDINATES, &PAPER_ISE)
    }

    /// Table 2: IADU per input.
    pub fn table_iadu(&self) -> Vec<(&'static str, TableRow)> {
        self.comparison(|m| m.iadu.to_array(), &INPUTS, &PAPER_IADU)
    }

    /// One row per index of the stretches runs: ours beside the paper's (empty if not run).
    fn comparison<const N: usize>(
        &self,
        index: impl Fn(&Metrics) -> [f64; N],
        names: &[&'static str; N],
        paper: &[(f64, f64, f64); N],
    ) -> Vec<(&'static str, TableRow)> {
        let Some((m, b)) = self.stretches() else {
            return Vec::new();
        };
        let (mi, bi) = (index(&m.metrics), index(&b.metrics));
        (0..N)
            .map(|i| (names[i], row(mi[i], bi[i], paper[i])))
            .collect()
    }

    /// Which backstepping gains the comparison used.
    pub fn backstepping_tuning(&self) -> String {
        match self.stretches() {
            Some((_, b))
                if b.scenario.controller.backstepping() == Some(&BacksteppingGains::default()) =>
            {
                "gain-matched defaults of control.md §5 (same linear feedback at hover as the cascade)".into()
            }
            Some((_, b)) => format!("user-set gains {:?}", b.scenario.controller.backstepping()),
            None => "not run".into(),
        }
    }

    /// The paper's claims with our verdicts.
    pub fn claims(&self) -> Vec<Claim> {
        let mut out = Vec::new();
        let verdict = |ok: bool| if ok { "reproduced" } else { "not reproduced" };
        let steady = |f: &Finished| {
            let e = f.metrics.final_max_error.to_array();
            (e[0].max(e[1]).max(e[2]), e[3].max(e[4]).max(e[5]))
        };
        let window = |f: &Finished| {
            let t = f.metrics.duration_s;
            format!(
                "[{}, {}] s",
                num(t - quadctl::metrics::FINAL_WINDOW_S),
                num(t)
            )
        };

        let with: Vec<&Finished> = self
            .runs
            .iter()
            .filter(|f| f.run.group == Group::Circle && f.scenario.controller.integral_action)
            .collect();
        if !with.is_empty() {
            let ok = with.iter().all(|f| {
                let (p, a) = steady(f);
                f.output.termination.is_completed()
                    && p < STEADY_POSITION_M
                    && a < STEADY_ATTITUDE_RAD
            });
            let evidence = with
                .iter()
                .map(|f| {
                    let (p, a) = steady(f);
                    format!(
                        "{}: max |position error| {} m, max |attitude error| {} rad over {}",
                        f.run.label,
                        num(p),
                        num(a),
                        window(f)
                    )
                })
                .collect::<Vec<_>>()
                .join("; ");
            out.push(Claim {
                claim: format!(
                    "With integral action, null steady-state error under sustained gusts for every parameter set (circle; we require < {} mm and < {} mrad at the end)",
                    num(STEADY_POSITION_M * 1e3),
                    num(STEADY_ATTITUDE_RAD * 1e3)
                ),
                verdict: verdict(ok),
                evidence,
            });
        }
        let without: Vec<&Finished> = self
            .runs
            .iter()
            .filter(|f| f.run.group == Group::Circle && !f.scenario.controller.integral_action)
            .collect();
        if !without.is_empty() {
            // The paper shows the nominal vehicle: on the path until the first gust, off it
            // after, for good. The ±30 % vehicles are reported beside it (without integral
            // action their height is off before any gust: the model mismatch alone does it).
            let lines: Vec<(bool, bool, String)> = without
                .iter()
                .map(|f| {
                    let rows = &f.output.trace.rows;
                    let t_end = f.metrics.duration_s;
                    let gust = crate::run::gust_onsets(&f.scenario).first().copied();
                    let (_, end_min) = distance(rows, t_end - quadctl::metrics::FINAL_WINDOW_S, t_end);
                    let before = gust.map(|g| distance(rows, g - 1.0, g - 1e-9).0);
                    let on_path_before = before.is_some_and(|d| d < LOST_POSITION_M);
                    let never_returns = end_min > LOST_POSITION_M;
                    let text = match (gust, before) {
                        (Some(g), Some(d)) => format!(
                            "{}: largest distance to the path in the second before the first gust ({} s) {} m; smallest over {} {} m",
                            f.run.label, num(g), num(d), window(f), num(end_min)
                        ),
                        _ => format!(
                            "{}: no gust in the run; smallest distance to the path over {} {} m",
                            f.run.label, window(f), num(end_min)
                        ),
                    };
                    (f.run.scale == 1.0 && on_path_before && never_returns, never_returns, text)
                })
                .collect();
            let nominal_ok = lines.iter().any(|l| l.0);
            out.push(Claim {
                claim: format!(
                    "Without integral action the vehicle leaves the path at the first gust and never returns (circle, nominal vehicle as in the paper: within {} cm before the first gust, more than {} cm away all through the end of the run)",
                    num(LOST_POSITION_M * 1e2),
                    num(LOST_POSITION_M * 1e2)
                ),
                verdict: verdict(nominal_ok),
                evidence: lines.iter().map(|l| l.2.clone()).collect::<Vec<_>>().join("; "),
            });
        }
        if let Some((m, b)) = self.stretches() {
            out.push(lower_everywhere(
                "Smoother control: lower IADU than backstepping on every input (stretches, Table 2)",
                &self.table_iadu(),
                &INPUT_NAMES,
            ));
            out.push(lower_everywhere(
                "Lower accumulated error: lower ISE than backstepping on every coordinate (stretches, Table 1)",
                &self.table_ise(),
                &COORDINATE_NAMES,
            ));
            let first_gust = self
                .runs
                .iter()
                .filter(|f| f.run.group == Group::Stretches)
                .flat_map(|f| crate::run::gust_onsets(&f.scenario))
                .fold(f64::INFINITY, f64::min);
            let (until, window_text) = if first_gust.is_finite() {
                (
                    first_gust,
                    format!("before the first gust at {} s", num(first_gust)),
                )
            } else {
                (
                    m.metrics.duration_s + 1.0,
                    "over the whole run (no gust in it)".to_string(),
                )
            };
            let (om, ob) = (
                overshoot(&m.output.trace.rows, until),
                overshoot(&b.output.trace.rows, until),
            );
            out.push(Claim {
                claim: format!(
                    "Higher initial x, y overshoot than backstepping (stretches, {window_text}; overshoot = how far the error crosses zero against its initial sign)"
                ),
                verdict: verdict(om[0] > ob[0] && om[1] > ob[1]),
                evidence: format!(
                    "x: {} m vs {} m; y: {} m vs {} m (MPC + H∞ vs backstepping)",
                    num(om[0]),
                    num(ob[0]),
                    num(om[1]),
                    num(ob[1])
                ),
            });
        }
        out
    }

    /// `summary.json`.
    pub fn summary_json(&self, claims: &[Claim]) -> anyhow::Result<String> {
        let runs = self
            .runs
            .iter()
            .map(|f| RunSummary {
                name: &f.run.name,
                group: f.run.group.name(),
                scenario: &f.scenario.name,
                controller: f.scenario.controller.kind().name(),
                mass_scale: f.scenario.plant.mass_scale,
                inertia_scale: f.scenario.plant.inertia_scale,
                integral_action: f.scenario.controller.integral_action,
                termination: f.output.termination.to_string(),
                metrics: &f.metrics,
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

    /// The report as a document.
    pub fn document(&self, claims: &[Claim]) -> Doc {
        let mut d = Doc {
            title: "quadctl: reproduction of Raffo, Ortega & Rubio (2010), §6".into(),
            blocks: Vec::new(),
        };
        d.push(Block::Paragraph(format!(
            "Integral predictive / nonlinear H∞ control of a quadrotor (*Automatica* 46 (2010) 29–39), \
             reproduced by quadctl {} with `{}`. Every number below is read from the runs in `runs/`; \
             only the paper's own values are quoted from the paper.",
            env!("CARGO_PKG_VERSION"),
            self.command
        )));

        d.push(Block::Heading(1, "What was run".into()));
        d.push(Block::Table {
            header: [
                "run",
                "scenario",
                "controller",
                "mass × / inertia ×",
                "integral action",
                "termination",
                "duration [s]",
            ]
            .map(String::from)
            .to_vec(),
            rows: self
                .runs
                .iter()
                .map(|f| {
                    vec![
                        format!("`{}`", f.run.name),
                        f.scenario.name.clone(),
                        f.scenario.controller.kind().name().into(),
                        format!(
                            "{} / {}",
                            num(f.scenario.plant.mass_scale),
                            num(f.scenario.plant.inertia_scale)
                        ),
                        if f.scenario.controller.integral_action {
                            "on"
                        } else {
                            "off"
                        }
                        .into(),
                        f.output.termination.to_string(),
                        num(f.metrics.duration_s),
                    ]
                })
                .collect(),
        });

        if let Some(f) = self.runs.first() {
            let s = &f.scenario;
            let c = &s.controller;
            // The first run is the paper's circle with the mpc-hinf cascade.
            let esspc = c.esspc().cloned().unwrap_or_default();
            let p = &s.plant;
            d.push(Block::Heading(
                1,
                "Settings the paper leaves open, and ours".into(),
            ));
            d.push(Block::List(vec![
                format!(
                    "Sample times: position loop Δt = {} s, attitude loop h_att = {} s, plant RK4 step h = {} s (the paper gives none).",
                    num(s.timing.position_step_s), num(s.timing.attitude_step_s), num(s.timing.plant_step_s)
                ),
                format!(
                    "Plant: quaternion Newton–Euler with a full inertia tensor, cross inertia [Ixy, Ixz, Iyz] = [{}, {}, {}] kg·m² (the paper's structural uncertainty has no values).",
                    num(p.cross_inertia_kg_m2[0]), num(p.cross_inertia_kg_m2[1]), num(p.cross_inertia_kg_m2[2])
                ),
                format!(
                    "Actuator: thrust in [{}, {}] N, body torques within ±[{}, {}, {}] N·m; controller tilt limit {} rad.",
                    num(p.thrust_min_n), num(p.thrust_max_n), num(p.torque_max_n_m[0]), num(p.torque_max_n_m[1]), num(p.torque_max_n_m[2]), num(c.tilt_max_rad)
                ),
                format!(
                    "Attitude references: a third-order reference filter, ωf = {} rad/s, gives φr, θr, ψr and their derivatives; attitude errors are measured against it.",
                    c.filter.omega_rad_s().map_or("none".to_string(), num)
                ),
                format!(
                    "E-SSPC terminal weight `{}`; reference thrust `{}`; horizons N2z = Nuz = {} / {}, N2xy = Nuxy = {} / {}.",
                    match esspc.terminal {
                        quadctl::control::esspc::Terminal::Dare => "dare",
                        quadctl::control::esspc::Terminal::None => "none",
                    },
                    match esspc.reference_thrust {
                        quadctl::control::reference::ReferenceThrust::Paper => "paper",
                        quadctl::control::reference::ReferenceThrust::Exact => "exact",
                    },
                    esspc.height.horizon,
                    esspc.height.control_horizon,
                    esspc.xy.horizon,
                    esspc.xy.control_horizon
                ),
                "Coriolis matrix: the Christoffel factorisation (the printed one is a different factorisation of the same vector).".into(),
                format!(
                    "Initial state: position {:?} m, Euler angles {:?} rad, at rest.",
                    s.initial.position_m, s.initial.euler_rad
                ),
                "The `stretches` path: quadctl's published definition (`quadctl show stretches`); the paper shows its path only as a figure.".into(),
                format!("Backstepping gains: {}.", self.backstepping_tuning()),
                "ISE and IAE: trapezoidal integrals over every plant step; IADU: the sum of |Δu| over the controller updates. The paper says neither, nor its sample time, so only its reductions compare with ours.".into(),
            ]));
        }

        d.push(Block::Heading(1, "Table 1: ISE (stretches)".into()));
        d.push(comparison_table(
            "coordinate",
            &COORDINATE_NAMES,
            &self.table_ise(),
        ));
        d.push(Block::Heading(1, "Table 2: IADU (stretches)".into()));
        d.push(comparison_table("input", &INPUT_NAMES, &self.table_iadu()));
        d.push(Block::Paragraph(format!(
            "Reduction = 100 · (backstepping − MPC + H∞) / backstepping. Backstepping tuning: {}. \
             With gain-matched gains both cascades share their linear feedback at hover, so the paper's large \
             reductions are **not** expected here: what differs is the nonlinear terms, the model mismatch, \
             saturation and the predictive structure.",
            self.backstepping_tuning()
        )));

        d.push(Block::Heading(1, "The paper's claims".into()));
        d.push(Block::Table {
            header: ["claim", "verdict", "evidence"].map(String::from).to_vec(),
            rows: claims
                .iter()
                .map(|c| {
                    vec![
                        c.claim.clone(),
                        format!("**{}**", c.verdict),
                        c.evidence.clone(),
                    ]
                })
                .collect(),
        });

        d.push(Block::Heading(
            1,
            "Circle: errors at the end of the run".into(),
        ));
        d.push(Block::Table {
            header: [
                "run",
                "max |x̃|",
                "max |ỹ|",
                "max |z̃|",
                "max |φ̃|",
                "max |θ̃|",
                "max |ψ̃|",
                "ISE x",
                "ISE y",
                "ISE z",
            ]
            .map(String::from)
            .to_vec(),
            rows: self
                .runs
                .iter()
                .filter(|f| f.run.group == Group::Circle)
                .map(|f| {
                    let e = f.metrics.final_max_error.to_array();
                    let ise = f.metrics.ise.to_array();
                    let mut r = vec![f.run.label.clone()];
                    r.extend(e.iter().map(|v| num(*v)));
                    r.extend(ise[..3].iter().map(|v| num(*v)));
                    r
                })
                .collect(),
        });
        d.push(Block::Paragraph(format!(
            "Maxima over the last {} s of each run [m, rad].",
            num(quadctl::metrics::FINAL_WINDOW_S)
        )));

        d.push(Block::Heading(1, "Beyond the paper".into()));
        d.push(Block::Table {
            header: [
                "run",
                "actuator saturation",
                "thrust limit",
                "tilt limit",
                "position update median / p99 [µs]",
                "attitude update median / p99 [µs]",
            ]
            .map(String::from)
            .to_vec(),
            rows: self
                .runs
                .iter()
                .map(|f| {
                    let m = &f.metrics;
                    let t = &m.control_time_us;
                    vec![
                        format!("`{}`", f.run.name),
                        pct(100.0 * m.actuator_saturation_fraction),
                        pct(100.0 * m.thrust_limit_fraction),
                        pct(100.0 * m.tilt_limit_fraction),
                        format!("{} / {}", num(t.position.median), num(t.position.p99)),
                        format!("{} / {}", num(t.attitude.median), num(t.attitude.p99)),
                    ]
                })
                .collect(),
        });
        d.push(Block::Paragraph(
            "Saturation: share of plant steps on which the actuator clamped a channel; thrust and tilt limit: \
             share of position updates on which the controller clamped U1 or scaled ū. Control times are wall \
             times of one update on this machine (they are the only non-deterministic output)."
                .into(),
        ));

        d.push(Block::Heading(1, "Figures".into()));
        for (stem, caption) in self.figures {
            d.push(Block::Figure {
                stem: stem.clone(),
                caption: caption.clone(),
            });
        }
        d
    }
}

/// The claim that the proposed structure is lower than the baseline on every row of `table`.
fn lower_everywhere(claim: &str, table: &[(&'static str, TableRow)], names: &[&str]) -> Claim {
    let lower = table
        .iter()
        .filter(|(_, r)| r.mpc_hinf < r.backstepping)
        .count();
    let rows = table
        .iter()
        .zip(names)
        .map(|((_, r), n)| {
            format!(
                "{n} {} vs {} ({})",
                num(r.mpc_hinf),
                num(r.backstepping),
                pct(r.reduction_pct)
            )
        })
        .collect::<Vec<_>>()
        .join(", ");
    Claim {
        claim: claim.to_string(),
        verdict: if lower == table.len() {
            "reproduced"
        } else {
            "not reproduced"
        },
        evidence: format!("lower on {lower} of {}: {rows}", table.len()),
    }
}

fn row(proposed: f64, baseline: f64, paper: (f64, f64, f64)) -> TableRow {
    TableRow {
        mpc_hinf: proposed,
        backstepping: baseline,
        reduction_pct: reduction(proposed, baseline),
        paper_mpc_hinf: paper.0,
        paper_backstepping: paper.1,
        paper_reduction_pct: paper.2,
    }
}

fn comparison_table(what: &str, names: &[&str], rows: &[(&'static str, TableRow)]) -> Block {
    Block::Table {
        header: [
            what,
            "MPC + H∞ (ours)",
            "backstepping (ours)",
            "reduction (ours)",
            "MPC + H∞ (paper)",
            "backstepping (paper)",
            "reduction (paper)",
        ]
        .map(String::from)
        .to_vec(),
        rows: rows
            .iter()
            .zip(names)
            .map(|((_, r), n)| {
                vec![
                    n.to_string(),
                    num(r.mpc_hinf),
                    num(r.backstepping),
                    pct(r.reduction_pct),
                    // The paper's values as it prints them (4 decimals).
                    format!("{:.4}", r.paper_mpc_hinf),
                    format!("{:.4}", r.paper_backstepping),
                    pct(r.paper_reduction_pct),
                ]
            })
            .collect(),
    }
}

/// (max, min) of the distance ‖p − p_ref‖ [m] over the rows with t ∈ [from, to].
pub fn distance(rows: &[TraceRow], from: f64, to: f64) -> (f64, f64) {
    rows.iter()
        .filter(|r| r.t >= from && r.t <= to)
        .map(|r| r.position_error().norm())
        .fold((0.0, f64::INFINITY), |(hi, lo), d| (hi.max(d), lo.min(d)))
}

/// Overshoot of x and y before `until` [s]: max over the rows of (−sign(e(0)) · e(t)), ≥ 0.
pub fn overshoot(rows: &[TraceRow], until: f64) -> [f64; 2] {
    let mut out = [0.0f64; 2];
    let Some(first) = rows.first() else {
        return out;
    };
    let e0 = first.position_error();
    for r in rows.iter().take_while(|r| r.t < until) {
        let e = r.position_error();
        for i in 0..2 {
            let s = if e0[i] >= 0.0 { 1.0 } else { -1.0 };
            out[i] = out[i].max(-s * e[i]);
        }
    }
    out
}

/// Writes `report.md`, `report.html` and `summary.json` into `dir` (figures already in
/// `dir/figures`).
pub fn write(dir: &Path, results: &Results) -> anyhow::Result<()> {
    let claims = results.claims();
    let doc = results.document(&claims);
    let w = |name: &str, text: String| -> anyhow::Result<()> {
        let p = dir.join(name);
        std::fs::write(&p, text).map_err(|e| anyhow::anyhow!("cannot write {}: {e}", p.display()))
    };
    w("report.md", doc.markdown())?;
    w("report.html", doc.html(&dir.join("figures")))?;
    w("summary.json", results.summary_json(&claims)?)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_have_four_significant_digits() {
        assert_eq!(num(18.2883), "18.29");
        assert_eq!(num(0.0008521), "8.521e-4");
        assert_eq!(num(0.001016), "0.001016");
        assert_eq!(num(0.00001234), "1.234e-5");
        assert_eq!(num(-30.05), "-30.05");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(123456.0), "1.235e5");
    }

    #[test]
    fn reduction_matches_the_papers_percentages() {
        // Our formula on the paper's values gives its printed reductions (to its rounding).
        for (p, b, printed) in PAPER_ISE.iter().chain(PAPER_IADU.iter()) {
            assert!(
                (reduction(*p, *b) - printed).abs() < 0.006,
                "{p} {b} {printed}"
            );
        }
    }
}
