//! The report of `quadctl paper`: `report.md`, `report.html` and `summary.json`, every number
//! read from the runs (only the paper's own published values are constants, in
//! [`tables::PAPER_ISE`] and [`tables::PAPER_IADU`]).
//!
//! By concern: [`tables`] (Tables 1–2 beside the paper's), [`claims`] (the paper's claims and
//! our verdicts, decided with `quadctl::analysis`), [`document`] (the report as a [`doc::Doc`]),
//! [`doc`] (the document model and its Markdown and HTML renderers), [`summary`]
//! (`summary.json`) and [`format`] (how numbers are written). The report reads the results of
//! [`crate::grid`] and imports nothing of `paper` or `run`.

pub mod baselines;
pub mod campaign;
pub mod claims;
pub mod constraints;
pub mod doc;
pub mod document;
pub mod format;
pub mod rotors;
pub mod sensing;
pub mod summary;
pub mod tables;

use crate::grid::{self, Finished};
use quadctl::scenario::ControllerKind;
use std::path::Path;

/// The results the report is made of.
pub struct Results<'a> {
    /// Every run of the grid, in grid order.
    pub runs: &'a [Finished],
    /// The figures written, as (stem, caption), in order.
    pub figures: &'a [(String, String)],
    /// The command line that produced them.
    pub command: String,
    /// The section "Beyond the paper: constraints" ([`constraints`]), if it was run.
    pub constraints: Option<&'a constraints::Section>,
    /// The section on the rotor-level vehicle, if it was run.
    pub rotors: Option<&'a rotors::RotorSection>,
    /// The section "Beyond the paper: the controllers people fly", if it was run.
    pub baselines: Option<&'a baselines::BaselineSection>,
    /// The section "Beyond the paper: noise and latency", if it was run.
    pub sensing: Option<&'a sensing::Section>,
    /// The section "Beyond the paper: N draws" ([`campaign::section`]; empty to leave it out).
    pub monte_carlo: Vec<doc::Block>,
}

impl Results<'_> {
    /// The run named `name`, if it was run.
    pub fn by_name(&self, name: &str) -> Option<&Finished> {
        self.runs.iter().find(|f| f.run.name == name)
    }

    /// The two stretches runs (MPC + H∞, backstepping), if both were run.
    pub fn stretches(&self) -> Option<(&Finished, &Finished)> {
        Some((
            self.by_name(&grid::stretches_name(ControllerKind::MpcHinf))?,
            self.by_name(&grid::stretches_name(ControllerKind::Backstepping))?,
        ))
    }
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
