//! The section "Beyond the paper: the controllers people fly" of `quadctl paper` (docs/se3.md,
//! docs/px4.md, docs/indi.md): every controller — the paper's two, SE(3) and PX4, each of
//! those two also with INDI — on `circle` and `stretches` (ideal plant), `circle-rotors` and
//! the fast ellipse `ellipse-rotors` (rotor plant): RMSE, ISE, IADU, saturation, crash and the
//! update time; then the paper's claims read again against SE(3) and PX4. Runs are written to
//! `runs/baselines-<track>-<controller>/`.

use super::doc::{Block, Doc};
use super::format::{num, pct};
use crate::builtin;
use crate::load::{self, Source};
use crate::output;
use quadctl::analysis::{rms_error, Signal, Window};
use quadctl::control::px4::RateLaw;
use quadctl::control::se3::Se3Inner;
use quadctl::metrics::{self, Metrics, Percentiles};
use quadctl::scenario::{ControlLaw, ControllerKind, Scenario};
use quadctl::sim::Termination;
use rayon::prelude::*;
use std::path::Path;

/// The scenarios of the section: built-in names.
pub const TRACKS: [&str; 4] = ["circle", "stretches", "circle-rotors", "ellipse-rotors"];

/// One controller of the section: a kind, with INDI as its inner loop or not.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variant {
    /// `controller.kind`.
    pub kind: ControllerKind,
    /// `se3.inner = "indi"` / `px4.rate = "indi"`.
    pub indi: bool,
}

impl Variant {
    /// Every built-in kind, then the INDI form of those that have one.
    pub fn all() -> Vec<Variant> {
        let kinds = ControllerKind::WORDS
            .iter()
            .filter_map(|w| ControllerKind::from_name(w));
        let mut out: Vec<Variant> = kinds
            .clone()
            .map(|kind| Variant { kind, indi: false })
            .collect();
        out.extend(
            kinds
                .filter(|k| matches!(k, ControllerKind::Se3 | ControllerKind::Px4))
                .map(|kind| Variant { kind, indi: true }),
        );
        out
    }

    /// The name in tables and folders: the kind word, `+indi` for INDI.
    pub fn name(&self) -> String {
        format!(
            "{}{}",
            self.kind.name(),
            if self.indi { "+indi" } else { "" }
        )
    }

    /// `base` flown by this controller (its default tuning).
    fn scenario(&self, base: &Scenario) -> Scenario {
        let mut s = base.clone();
        s.controller.set_kind(self.kind);
        match &mut s.controller.law {
            ControlLaw::Se3 { se3 } if self.indi => se3.inner = Se3Inner::Indi,
            ControlLaw::Px4 { px4 } if self.indi => px4.rate = RateLaw::Indi,
            _ => {}
        }
        s
    }
}

/// One finished run.
pub struct BaselineRun {
    /// Which scenario.
    pub track: &'static str,
    /// Which controller.
    pub variant: Variant,
    /// How it ended.
    pub termination: Termination,
    /// Its indexes.
    pub metrics: Metrics,
    /// Position-error RMS over the whole run [m].
    pub rmse_m: f64,
    /// Wall time of one update (one update in eight is timed) [µs].
    pub update_us: Percentiles,
}

/// The section's results.
pub enum BaselineSection {
    /// Every run, tracks in [`TRACKS`] order, controllers in [`Variant::all`] order.
    Ran(Vec<BaselineRun>),
    /// The user's `--set`s do not apply (why).
    NotRun(String),
}

/// Runs the section with the user's `sets` applied to each track's built-in.
///
/// # Errors
/// A file that cannot be written.
pub fn run(dir: &Path, sets: &[String]) -> anyhow::Result<BaselineSection> {
    let mut cases = Vec::new();
    for track in TRACKS {
        let source = Source {
            name: format!("{track} (built-in)"),
            text: builtin::find(track).unwrap_or_default().to_string(),
        };
        let base = match load::parse(&source, sets) {
            Ok(s) => s,
            Err(e) => return Ok(BaselineSection::NotRun(e.to_string())),
        };
        for variant in Variant::all() {
            let s = variant.scenario(&base);
            if let Err(e) = s.build() {
                return Ok(BaselineSection::NotRun(format!(
                    "{track}, {}: {e}",
                    variant.name()
                )));
            }
            cases.push((track, variant, s));
        }
    }
    let runs = cases
        .into_par_iter()
        .map(|(track, variant, s)| -> anyhow::Result<BaselineRun> {
            let output = s.build().map_err(|e| anyhow::anyhow!("{e}"))?.run();
            let metrics = metrics::score(&output);
            let times = metrics::control_time(&output.control_times);
            output::write_run(
                &dir.join("runs")
                    .join(format!("baselines-{track}-{}", variant.name())),
                &s,
                &output,
                &metrics,
                &times,
            )?;
            let all: Vec<f64> = output
                .control_times
                .position_us
                .iter()
                .chain(&output.control_times.attitude_us)
                .copied()
                .collect();
            Ok(BaselineRun {
                track,
                variant,
                termination: output.termination.clone(),
                rmse_m: rms_error(&output.trace, Window::All, Signal::Position),
                metrics,
                update_us: metrics::percentiles(&all),
            })
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    Ok(BaselineSection::Ran(runs))
}

/// Σ of the position ISE over x, y, z [m²·s].
fn position_ise(m: &Metrics) -> f64 {
    m.ise.x + m.ise.y + m.ise.z
}

/// Σ of the torque IADU over τφ, τθ, τψ.
fn torque_iadu(m: &Metrics) -> f64 {
    m.iadu.tau_phi + m.iadu.tau_theta + m.iadu.tau_psi
}

/// The share of steps with something saturated: the rotors on the rotor plant, the actuator
/// box on the ideal plant.
fn saturation(m: &Metrics) -> f64 {
    m.rotor_saturation_fraction
        .unwrap_or(m.actuator_saturation_fraction)
}

impl BaselineSection {
    /// Appends the section to `d`.
    pub fn push(&self, d: &mut Doc) {
        d.push(Block::Heading(
            1,
            "Beyond the paper: the controllers people fly".into(),
        ));
        let runs = match self {
            BaselineSection::NotRun(why) => {
                d.push(Block::Paragraph(format!(
                    "Not run: the overrides of this command do not apply ({why})."
                )));
                return;
            }
            BaselineSection::Ran(runs) => runs,
        };
        d.push(Block::Paragraph(
            "The paper compares its cascade with one integral backstepping controller; quadctl's is \
             gain-matched to the cascade, so that comparison is close to a tie by construction. Here \
             every controller flies the same scenarios with its own default gains: `se3`, RotorPy's \
             geometric SE(3) law (docs/se3.md, S33), and `px4`, the PX4 multicopter cascade with \
             PX4's defaults converted to N·m (docs/px4.md, S35–S38), each also with INDI as its \
             inner loop (`+indi`, docs/indi.md, S39–S40). `circle` and `stretches` are the paper's \
             scenarios on the ideal plant; `circle-rotors` the paper's circle on four rotors in wind; \
             `ellipse-rotors` a fast ellipse (4 m/s, 4 m/s²) on the same rotors. RMSE is the \
             position-error RMS over the whole run; ISE is Σ over x, y, z; IADU Σ over the three \
             torques (the paper's laws command the generalised torque τη, se3 and px4 the body \
             torque); saturation is the share of steps with a rotor (rotor plant) or the actuator box \
             (ideal plant) at a limit; the update time is the wall time of one controller update on \
             this machine (median / p99, the only non-deterministic column)."
                .into(),
        ));
        for track in TRACKS {
            d.push(Block::Heading(2, format!("`{track}`")));
            let rows = runs
                .iter()
                .filter(|r| r.track == track)
                .map(|r| {
                    let m = &r.metrics;
                    vec![
                        format!("`{}`", r.variant.name()),
                        if r.termination.is_completed() {
                            "no".into()
                        } else {
                            format!("**yes**: {}", r.termination)
                        },
                        num(r.rmse_m),
                        num(position_ise(m)),
                        num(torque_iadu(m)),
                        num(m.iadu.thrust),
                        pct(100.0 * saturation(m)),
                        format!("{} / {}", num(r.update_us.median), num(r.update_us.p99)),
                    ]
                })
                .collect();
            d.push(Block::Table {
                header: [
                    "controller",
                    "crash",
                    "RMSE [m]",
                    "ISE x+y+z",
                    "IADU τ Σ",
                    "IADU U1",
                    "saturation",
                    "update [µs] median / p99",
                ]
                .map(String::from)
                .to_vec(),
                rows,
            });
        }
        d.push(Block::Heading(2, "Where each one breaks".into()));
        let crashes: Vec<String> = runs
            .iter()
            .filter(|r| !r.termination.is_completed())
            .map(|r| format!("`{}` on `{}`: {}", r.variant.name(), r.track, r.termination))
            .collect();
        if crashes.is_empty() {
            d.push(Block::Paragraph("No run crashed.".into()));
        } else {
            d.push(Block::List(crashes));
        }
        let s = quadctl::control::px4::torque_authority(
            &quadctl::model::presets::VehiclePreset::Paper.rotors(),
        );
        d.push(Block::Paragraph(format!(
            "The paper's torque gusts on the ideal plant are 1 N·m, {} of the paper vehicle's roll \
             authority under PX4's normalisation (S = {} N·m, docs/px4.md §4). PX4's rate \
             integrator is limited to 0.3 of that authority (MC_RR_INT_LIM, {} N·m), so holding \
             the gust takes a large proportional term, that is a large attitude error: the \
             vehicle tilts and drifts away. The SE(3) law has no integrator at all and holds the \
             gust with a standing attitude error. INDI measures the torque it produces, so it \
             needs neither.",
            pct(100.0 / s.x),
            num(s.x),
            num(0.3 * s.x)
        )));
        d.push(Block::Heading(
            2,
            "The paper's claims, read against SE(3) and PX4".into(),
        ));
        d.push(Block::List(claims(runs)));
    }
}

/// The paper's two claims for its cascade — better tracking (lower ISE) and smoother control
/// (lower IADU) — checked against `se3` and `px4` on each track.
fn claims(runs: &[BaselineRun]) -> Vec<String> {
    let find = |track: &str, kind: ControllerKind| {
        runs.iter()
            .find(|r| r.track == track && r.variant == Variant { kind, indi: false })
    };
    let mut out = Vec::new();
    for track in TRACKS {
        let Some(ours) = find(track, ControllerKind::MpcHinf) else {
            continue;
        };
        for other in [ControllerKind::Se3, ControllerKind::Px4] {
            let Some(them) = find(track, other) else {
                continue;
            };
            let verdict = |a: f64, b: f64| if a < b { "holds" } else { "does not hold" };
            let (ia, ib) = (position_ise(&ours.metrics), position_ise(&them.metrics));
            let (ua, ub) = (torque_iadu(&ours.metrics), torque_iadu(&them.metrics));
            let crashed = |r: &BaselineRun| (!r.termination.is_completed()).then_some(" (crashed)");
            out.push(format!(
                "`{track}`, against `{}`{}: better tracking {} (ISE {} vs {}); smoother control {} \
                 (IADU τ {} vs {}).",
                other.name(),
                crashed(them).or(crashed(ours)).unwrap_or(""),
                verdict(ia, ib),
                num(ia),
                num(ib),
                verdict(ua, ub),
                num(ua),
                num(ub),
            ));
        }
    }
    out
}
