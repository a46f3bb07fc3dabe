//! The section "Beyond the paper: noise and latency" of `quadctl paper` (docs/sensing.md §5):
//! every controller kind (`ControllerKind::WORDS`) on `circle-rotors` with realistic sensing
//! (the built-in `circle-rotors-sensed`: IMU at the attitude rate, motion capture at 100 Hz,
//! the complementary estimator): the motion-capture latency 0 / 10 / 20 / 30 / 50 ms with and
//! without delay compensation, and Sun et al.'s estimation latency 10 / 30 / 50 ms, beside the
//! same circle on ideal sensing. Position RMSE, IADU and crashes per controller, where each one
//! breaks, and the paper's "smoother control" claim re-read under noise.
//!
//! 13 runs per controller, scored online without a trace (`Keep::Nothing`) and not written out,
//! so the section costs about a second per controller.

use super::doc::{Block, Doc};
use super::format::num;
use crate::builtin;
use crate::load::{self, Source};
use quadctl::metrics::{run_scored, Keep, Metrics};
use quadctl::scenario::{ControllerKind, EstimatorConfig, LatencyConfig, Scenario, SensorsConfig};
use quadctl::sim::Termination;
use rayon::prelude::*;

/// The built-in scenario of the section.
pub const SCENARIO: &str = "circle-rotors-sensed";
/// Motion-capture latencies [ms].
pub const MOCAP_LATENCIES_MS: [u32; 5] = [0, 10, 20, 30, 50];
/// Estimation latencies [ms] (Sun et al.).
pub const ESTIMATE_LATENCIES_MS: [u32; 3] = [10, 30, 50];

/// How one run of the section senses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sensing {
    /// Ideal sensing (the reference).
    Ideal,
    /// The motion capture `ms` late, with or without delay compensation.
    Mocap {
        /// Latency [ms].
        ms: u32,
        /// Delay compensation on.
        compensated: bool,
    },
    /// The estimate `ms` late (motion capture on time).
    Estimate {
        /// Latency [ms].
        ms: u32,
    },
}

impl Sensing {
    /// Every case, in report order.
    pub fn all() -> Vec<Sensing> {
        let mut out = vec![Sensing::Ideal];
        for ms in MOCAP_LATENCIES_MS {
            out.push(Sensing::Mocap {
                ms,
                compensated: false,
            });
            if ms > 0 {
                out.push(Sensing::Mocap {
                    ms,
                    compensated: true,
                });
            }
        }
        out.extend(ESTIMATE_LATENCIES_MS.map(|ms| Sensing::Estimate { ms }));
        out
    }

    /// How the table names it.
    pub fn label(&self) -> String {
        match self {
            Sensing::Ideal => "ideal sensing".into(),
            Sensing::Mocap { ms, compensated } => format!(
                "mocap {ms} ms{}",
                if *compensated { ", compensated" } else { "" }
            ),
            Sensing::Estimate { ms } => format!("estimate {ms} ms"),
        }
    }

    /// `base` (the built-in with the user's `--set`s) edited for this case and `controller`.
    fn scenario(&self, base: &Scenario, controller: ControllerKind) -> Scenario {
        let mut s = base.clone();
        s.controller.set_kind(controller);
        let mut mocap = s.sensors.mocap.unwrap_or_default();
        mocap.latency_s = 0.0;
        s.estimator.delay_compensation = Some(false);
        s.latency = LatencyConfig::default();
        match *self {
            Sensing::Ideal => {
                s.sensors = SensorsConfig::default();
                s.estimator = EstimatorConfig::default();
                return s;
            }
            Sensing::Mocap { ms, compensated } => {
                mocap.latency_s = f64::from(ms) * 1e-3;
                s.estimator.delay_compensation = Some(compensated);
            }
            Sensing::Estimate { ms } => s.latency.estimate_s = f64::from(ms) * 1e-3,
        }
        s.sensors.mocap = Some(mocap);
        s
    }
}

/// One finished run.
pub struct SensedRun {
    /// Which controller.
    pub controller: ControllerKind,
    /// How it sensed.
    pub sensing: Sensing,
    /// How it ended.
    pub termination: Termination,
    /// Its indexes.
    pub metrics: Metrics,
}

impl SensedRun {
    /// ‖(RMSE x, y, z)‖ [m].
    pub fn position_rmse(&self) -> f64 {
        let r = &self.metrics.rmse;
        (r.x * r.x + r.y * r.y + r.z * r.z).sqrt()
    }

    /// Σ IADU over U1 and the three torques.
    pub fn iadu(&self) -> f64 {
        self.metrics.iadu.to_array().iter().sum()
    }

    /// It crashed (diverged or the controller failed).
    pub fn crashed(&self) -> bool {
        !self.termination.is_completed()
    }
}

/// The section's results, or why it was not run.
pub enum Section {
    /// Every run, controller by controller in [`Sensing::all`] order.
    Ran(Vec<SensedRun>),
    /// The user's `--set`s do not apply to the section's scenario.
    NotRun(String),
}

/// Every built-in controller kind.
fn controllers() -> Vec<ControllerKind> {
    ControllerKind::WORDS
        .iter()
        .filter_map(|w| ControllerKind::from_name(w))
        .collect()
}

/// Runs the section (rayon), with the user's `sets` on its scenario.
pub fn run(sets: &[String]) -> Section {
    let source = Source {
        name: format!("{SCENARIO} (built-in)"),
        text: builtin::find(SCENARIO).unwrap_or_default().to_string(),
    };
    let base = match load::parse(&source, sets) {
        Ok(s) => s,
        Err(e) => return Section::NotRun(e.to_string()),
    };
    let cases: Vec<(ControllerKind, Sensing, Scenario)> = controllers()
        .into_iter()
        .flat_map(|c| {
            let base = &base;
            Sensing::all()
                .into_iter()
                .map(move |s| (c, s, s.scenario(base, c)))
        })
        .collect();
    let built: Result<Vec<_>, String> = cases
        .into_iter()
        .map(|(c, s, sc)| {
            sc.build()
                .map(|sim| (c, s, sim))
                .map_err(|e| format!("{} / {}: {e}", c.name(), s.label()))
        })
        .collect();
    let built = match built {
        Ok(b) => b,
        Err(e) => return Section::NotRun(e),
    };
    Section::Ran(
        built
            .into_par_iter()
            .map(|(controller, sensing, mut sim)| {
                sim.set_measure_control_time(false);
                let (out, metrics) = run_scored(&mut sim, Keep::Nothing);
                SensedRun {
                    controller,
                    sensing,
                    termination: out.termination,
                    metrics,
                }
            })
            .collect(),
    )
}

impl Section {
    /// Its blocks.
    pub fn push(&self, d: &mut Doc) {
        d.push(Block::Heading(
            1,
            "Beyond the paper: noise and latency".into(),
        ));
        let runs = match self {
            Section::NotRun(why) => {
                d.push(Block::Paragraph(format!(
                    "Not run: the overrides of this command do not apply to `{SCENARIO}` ({why})."
                )));
                return;
            }
            Section::Ran(runs) => runs,
        };
        d.push(Block::Paragraph(format!(
            "Every controller so far read the true state at the step it ran. Here each flies \
             `circle-rotors` on what a vehicle knows (docs/sensing.md, S43–S47, the built-in \
             `{SCENARIO}`): a MEMS-grade IMU at the attitude rate, a motion capture at 100 Hz \
             (σ 0.5 mm, 5 mm/s, 0.5 mrad) and the complementary estimator; the motion capture's \
             latency 0–50 ms with and without delay compensation, then Sun et al.'s estimation \
             latency (the estimate itself late) 10–50 ms. RMSE is ‖(RMSE x, y, z)‖ over the whole \
             run, IADU the sum over U1 and the three torques, est. error the RMS of ‖p̂ − p‖. The \
             estimation latency delays the whole estimate, the body rate included, which the \
             attitude loops of these cascades feed back directly (no separate gyro loop)."
        )));
        let mut rows = Vec::new();
        for r in runs {
            rows.push(vec![
                r.controller.name().to_string(),
                r.sensing.label(),
                r.termination.to_string(),
                num(r.position_rmse()),
                num(r.iadu()),
                r.metrics
                    .estimation_error_rms
                    .map_or("–".into(), |e| num(e.position_m)),
            ]);
        }
        d.push(Block::Table {
            header: [
                "controller",
                "sensing",
                "termination",
                "RMSE [m]",
                "IADU Σ",
                "est. error [m]",
            ]
            .map(String::from)
            .to_vec(),
            rows,
        });
        d.push(Block::List(verdicts(runs)));
    }
}

/// Where each controller breaks (its first crash along each latency family), and the
/// smoother-control claim with and without noise.
fn verdicts(runs: &[SensedRun]) -> Vec<String> {
    let mut out = Vec::new();
    for c in controllers() {
        let mine: Vec<&SensedRun> = runs.iter().filter(|r| r.controller == c).collect();
        let first_crash = |pick: &dyn Fn(&Sensing) -> Option<u32>| {
            mine.iter()
                .filter(|r| r.crashed())
                .filter_map(|r| pick(&r.sensing))
                .min()
        };
        let say = |v: Option<u32>| {
            v.map_or("survives every latency tried".into(), |ms| {
                format!("first crashes at {ms} ms")
            })
        };
        let raw = first_crash(&|s| match s {
            Sensing::Mocap {
                ms,
                compensated: false,
            } => Some(*ms),
            _ => None,
        });
        let comp = first_crash(&|s| match s {
            Sensing::Mocap {
                ms,
                compensated: true,
            } => Some(*ms),
            _ => None,
        });
        let est = first_crash(&|s| match s {
            Sensing::Estimate { ms } => Some(*ms),
            _ => None,
        });
        out.push(format!(
            "{}: motion-capture latency uncompensated {}, compensated {}; estimation latency {}.",
            c.name(),
            say(raw),
            say(comp),
            say(est)
        ));
    }
    let pick =
        |c: ControllerKind, s: Sensing| runs.iter().find(|r| r.controller == c && r.sensing == s);
    let noisy = Sensing::Mocap {
        ms: 10,
        compensated: true,
    };
    for other in controllers()
        .into_iter()
        .filter(|c| *c != ControllerKind::MpcHinf)
    {
        let (Some(a0), Some(b0), Some(a1), Some(b1)) = (
            pick(ControllerKind::MpcHinf, Sensing::Ideal),
            pick(other, Sensing::Ideal),
            pick(ControllerKind::MpcHinf, noisy),
            pick(other, noisy),
        ) else {
            continue;
        };
        let verdict = |a: &SensedRun, b: &SensedRun| {
            if a.crashed() || b.crashed() {
                "not comparable (a run crashed)".to_string()
            } else if a.iadu() < b.iadu() {
                format!("holds ({} vs {})", num(a.iadu()), num(b.iadu()))
            } else {
                format!("does not hold ({} vs {})", num(a.iadu()), num(b.iadu()))
            }
        };
        out.push(format!(
            "\"Smoother control\" (lower IADU Σ than {}): on ideal sensing {}; with noise and a \
             10 ms compensated motion capture {}.",
            other.name(),
            verdict(a0, b0),
            verdict(a1, b1)
        ));
    }
    out
}
