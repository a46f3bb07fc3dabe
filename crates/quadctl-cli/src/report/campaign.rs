//! The paper report's section "Beyond the paper: N draws": the built-in campaign `paper-mc`
//! (docs/campaign.md) flown into `<out>/monte-carlo/`, its figures drawn into the paper's
//! `figures/` (stems `mc-…`), and the paper's comparison of the two controllers judged on the
//! paired draws instead of one run each.

use super::doc::Block;
use super::format::num;
use crate::campaign::{self as cmd, figures, report};
use crate::Failure;
use quadctl::campaign::summary::{BaseSummary, PairedMetric};
use quadctl::campaign::Summary;
use std::path::Path;

/// Draws of the section when `quadctl paper` is not told otherwise (`--mc-runs`).
pub const DEFAULT_RUNS: u64 = 1000;

/// The metrics whose comparison the paper claims (its Tables 1 and 2).
const CLAIMED: [(&str, &str); 10] = [
    ("ise_x", "ISE x"),
    ("ise_y", "ISE y"),
    ("ise_z", "ISE z"),
    ("ise_phi", "ISE φ"),
    ("ise_theta", "ISE θ"),
    ("ise_psi", "ISE ψ"),
    ("iadu_thrust", "IADU U1"),
    ("iadu_tau_phi", "IADU τφ"),
    ("iadu_tau_theta", "IADU τθ"),
    ("iadu_tau_psi", "IADU τψ"),
];

/// What the paired draws say of "MPC + H∞ is lower than backstepping" for one metric.
fn verdict(m: &PairedMetric) -> &'static str {
    if m.high < 0.0 {
        "supported: MPC + H∞ lower (interval below 0)"
    } else if m.low > 0.0 {
        "contradicted: backstepping lower (interval above 0)"
    } else {
        "not resolved: the interval contains 0"
    }
}

/// The claim table of one base (the pair mpc-hinf − backstepping).
fn claim_table(b: &BaseSummary) -> Option<Block> {
    let pair = b
        .pairs
        .iter()
        .find(|p| p.first == "mpc-hinf" && p.second == "backstepping")?;
    let rows = CLAIMED
        .iter()
        .filter_map(|(metric, label)| {
            let m = pair.metrics.iter().find(|m| m.metric == *metric)?;
            Some(vec![
                label.to_string(),
                num(m.median_difference),
                format!("[{}, {}]", num(m.low), num(m.high)),
                format!("{:.1} %", 100.0 * m.first_wins),
                m.wilcoxon_p.map_or("–".into(), |p| format!("{p:.2e}")),
                verdict(m).to_string(),
            ])
        })
        .collect();
    Some(Block::Table {
        header: [
            "index",
            "median MPC+H∞ − backstepping",
            "95 % interval",
            "MPC+H∞ lower on",
            "Wilcoxon p",
            "the paper's claim (MPC+H∞ lower)",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    })
}

/// Flies `paper-mc` with `runs` draws (the paper's `--set` overrides added to its `set`) into
/// `dir/monte-carlo/`, draws its figures into `dir/figures/` and returns the section's blocks.
pub fn section(dir: &Path, runs: u64, sets: &[String]) -> Result<Vec<Block>, Failure> {
    let c = cmd::load_with("paper-mc", Some(runs), sets)?;
    let mc_dir = dir.join("monte-carlo");
    // The paper's own output folder: a new report flies the section afresh.
    if mc_dir.exists() {
        std::fs::remove_dir_all(&mc_dir).map_err(|e| Failure {
            code: 2,
            message: format!("{}: cannot clear: {e}", mc_dir.display()),
        })?;
    }
    let rows = cmd::execute(&c, &mc_dir, None, false, 0, 0)?;
    let summary = Summary::from_rows(&c, &rows);
    let plots = figures::figures(&c, &rows, "mc-");
    let figures_dir = dir.join("figures");
    for p in &plots {
        crate::plot::render::write(p, &figures_dir).map_err(|e| Failure {
            code: 2,
            message: format!("{e:#}"),
        })?;
    }
    let mut out = vec![
        Block::Heading(1, format!("Beyond the paper: {runs} draws")),
        Block::Paragraph(format!(
            "The paper compares the controllers on one run each. Here the question is asked on \
             {runs} seeded draws (campaign `paper-mc`, `quadctl campaign paper-mc`): mass and \
             inertia scales uniform on [0.7, 1.3] drawn independently, the cross-inertia terms \
             uniform within ±100 % of their defaults, each gust's value normal around the \
             paper's with a 30 % spread and its onset jittered by ±1 s on the time grid; every \
             draw flown by both controllers on both paths. The rows are in \
             `monte-carlo/runs.csv`, every statistic in `monte-carlo/summary.json`."
        )),
    ];
    for b in &summary.bases {
        if let Some(t) = claim_table(b) {
            out.push(Block::Paragraph(format!(
                "The paper's claims on `{}`, judged on the paired draws both controllers \
                 completed (differences MPC+H∞ − backstepping; a claim is supported when the \
                 whole 95 % bootstrap interval of the median difference is below 0):",
                b.base
            )));
            out.push(t);
        }
    }
    out.extend(report::blocks(&c, &summary, &plots, 2));
    Ok(out)
}
