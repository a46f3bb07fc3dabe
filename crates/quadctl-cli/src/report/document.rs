//! The report as a document: what was run, the settings the paper leaves open, Tables 1–2, the
//! claims, the circle's final errors, what goes beyond the paper, and the figures.

use super::claims::Claim;
use super::doc::{Block, Doc};
use super::format::{num, pct};
use super::tables::{comparison_table, COORDINATE_NAMES, INPUT_NAMES};
use super::Results;
use crate::grid::Group;
use quadctl::control::esspc::Terminal;
use quadctl::control::reference::ReferenceThrust;
use quadctl::metrics::FINAL_WINDOW_S;

impl Results<'_> {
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
                        f.run.controller.name().into(),
                        format!(
                            "{} / {}",
                            num(f.scenario.plant.mass_scale),
                            num(f.scenario.plant.inertia_scale)
                        ),
                        if f.run.integral_action { "on" } else { "off" }.into(),
                        f.output.termination.to_string(),
                        num(f.metrics.duration_s),
                    ]
                })
                .collect(),
        });

        if let Some(f) = self.runs.first() {
            let s = &f.scenario;
            let c = &s.controller;
            let esspc = c.esspc().cloned().unwrap_or_default();
            let p = &s.plant;
            let a = p.actuator().unwrap_or_default();
            let cross = p.cross_inertia(&s.vehicle.tuning());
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
                    num(cross[0]), num(cross[1]), num(cross[2])
                ),
                format!(
                    "Actuator: thrust in [{}, {}] N, body torques within ±[{}, {}, {}] N·m; controller tilt limit {} rad.",
                    num(a.thrust_min()), num(a.thrust_max()), num(a.torque_max()[0]), num(a.torque_max()[1]), num(a.torque_max()[2]), num(c.tilt_max_rad)
                ),
                format!(
                    "Attitude references: a third-order reference filter, ωf = {} rad/s, gives φr, θr, ψr and their derivatives; attitude errors are measured against it.",
                    c.filter.omega_rad_s().map_or("none".to_string(), num)
                ),
                format!(
                    "E-SSPC terminal weight `{}`; reference thrust `{}`; horizons N2z = Nuz = {} / {}, N2xy = Nuxy = {} / {}.",
                    match esspc.terminal {
                        Terminal::Dare => "dare",
                        Terminal::None => "none",
                    },
                    match esspc.reference_thrust {
                        ReferenceThrust::Paper => "paper",
                        ReferenceThrust::Exact => "exact",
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
            num(FINAL_WINDOW_S)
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
                    let t = &f.control_time;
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
             times of one update on this machine (they are the only non-deterministic output, kept in each run's `timing.json`)."
                .into(),
        ));
        if let Some(r) = self.rotors {
            r.push(&mut d);
        }

        // The controllers people fly, then how they all fare on what a vehicle knows.
        if let Some(b) = self.baselines {
            b.push(&mut d);
        }

        if let Some(s) = self.sensing {
            s.push(&mut d);
        }

        if let Some(c) = self.constraints {
            c.push(&mut d);
        }

        d.blocks.extend(self.monte_carlo.iter().cloned());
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
