//! Tables 1 (ISE) and 2 (IADU) of the paper: the stretches runs' indexes beside the paper's
//! published values, with both reductions.

use super::doc::Block;
use super::format::{num, pct};
use super::Results;
use quadctl::control::backstepping::BacksteppingGains;
use quadctl::metrics::Metrics;
use serde::Serialize;

/// Paper Table 1 (ISE), x, y, z, φ, θ, ψ: (MPC + NL H∞, backstepping, reduction [%]) as the
/// paper prints them.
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

/// The coordinates' keys in `summary.json`.
pub const COORDINATES: [&str; 6] = ["x", "y", "z", "phi", "theta", "psi"];
/// The coordinates' names in the report.
pub const COORDINATE_NAMES: [&str; 6] = ["x", "y", "z", "φ", "θ", "ψ"];
/// The inputs' keys in `summary.json`.
pub const INPUTS: [&str; 4] = ["thrust", "tau_phi", "tau_theta", "tau_psi"];
/// The inputs' names in the report.
pub const INPUT_NAMES: [&str; 4] = ["U1", "τφ", "τθ", "τψ"];

/// 100 · (baseline − proposed) / baseline [%].
pub fn reduction(proposed: f64, baseline: f64) -> f64 {
    100.0 * (baseline - proposed) / baseline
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

impl Results<'_> {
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
            Some((_, b)) if b.scenario.controller.backstepping() == Some(&BacksteppingGains::default()) => {
                "gain-matched defaults of `docs/control.md` (S23) (same linear feedback at hover as the cascade)".into()
            }
            Some((_, b)) => format!("user-set gains {:?}", b.scenario.controller.backstepping()),
            None => "not run".into(),
        }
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

/// A comparison table as a document block: one row per index, ours beside the paper's.
pub fn comparison_table(what: &str, names: &[&str], rows: &[(&'static str, TableRow)]) -> Block {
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

#[cfg(test)]
mod tests {
    use super::*;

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

    #[test]
    fn comparison_tables_print_ours_beside_the_papers() {
        let rows = vec![("x", row(1.0, 2.0, PAPER_ISE[0]))];
        let Block::Table { header, rows } = comparison_table("coordinate", &["x"], &rows) else {
            panic!("a table");
        };
        assert_eq!(header.len(), 7);
        assert_eq!(
            rows[0],
            ["x", "1", "2", "50.00 %", "18.2883", "26.1467", "30.05 %"]
        );
    }
}
