//! The paper's claims and our verdicts, each decided from the runs with `quadctl::analysis`.

use super::format::{num, pct};
use super::tables::{TableRow, COORDINATE_NAMES, INPUT_NAMES};
use super::Results;
use crate::grid::{self, Finished, Group};
use crate::plot::gust_onsets;
use quadctl::analysis::{self, Verdict, Window, LOST_POSITION_M};
use quadctl::analysis::{STEADY_ATTITUDE_RAD, STEADY_POSITION_M};
use quadctl::metrics::FINAL_WINDOW_S;
use serde::Serialize;

/// A claim of the paper and our verdict.
#[derive(Debug, Clone, Serialize)]
pub struct Claim {
    /// What the paper says.
    pub claim: String,
    /// Whether our runs reproduce it.
    pub verdict: Verdict,
    /// The numbers that decide it.
    pub evidence: String,
}

/// The final window of the metrics, [T − 4 s, T].
const FINAL: Window = Window::Last(FINAL_WINDOW_S);

/// "[T − 4, T] s" of a run.
fn final_window(f: &Finished) -> String {
    let t = f.metrics.duration_s;
    format!("[{}, {}] s", num(t - FINAL_WINDOW_S), num(t))
}

impl Results<'_> {
    /// The paper's claims with our verdicts.
    pub fn claims(&self) -> Vec<Claim> {
        let mut out = Vec::new();
        let circle = |integral: bool| -> Vec<&Finished> {
            self.runs
                .iter()
                .filter(|f| f.run.group == Group::Circle && f.run.integral_action == integral)
                .collect()
        };
        let with = circle(true);
        if !with.is_empty() {
            out.push(null_steady_error(&with));
        }
        let without = circle(false);
        if !without.is_empty() {
            out.push(never_returns(&without));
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
                .flat_map(|f| gust_onsets(&f.scenario))
                .fold(f64::INFINITY, f64::min);
            out.push(higher_overshoot(m, b, first_gust));
        }
        out
    }
}

/// Circle with integral action: null steady error for every parameter set.
fn null_steady_error(with: &[&Finished]) -> Claim {
    let steady = |f: &Finished| analysis::steady_error(&f.output.trace, FINAL);
    let ok = with
        .iter()
        .all(|f| f.output.termination.is_completed() && steady(f).is_null());
    let evidence = with
        .iter()
        .map(|f| {
            let s = steady(f);
            format!(
                "{}: max |position error| {} m, max |attitude error| {} rad over {}",
                f.run.label,
                num(s.position_m),
                num(s.attitude_rad),
                final_window(f)
            )
        })
        .collect::<Vec<_>>()
        .join("; ");
    Claim {
        claim: format!(
            "With integral action, null steady-state error under sustained gusts for every parameter set (circle; we require < {} mm and < {} mrad at the end)",
            num(STEADY_POSITION_M * 1e3),
            num(STEADY_ATTITUDE_RAD * 1e3)
        ),
        verdict: Verdict::of(ok),
        evidence,
    }
}

/// Circle without integral action: off the path at the first gust, for good.
///
/// The paper shows the nominal vehicle: on the path until the first gust, off it after, for
/// good. The ±30 % vehicles are reported beside it (without integral action their height is
/// off before any gust: the model mismatch alone does it).
fn never_returns(without: &[&Finished]) -> Claim {
    let nominal = grid::circle_name(1.0, false);
    let lines: Vec<(bool, String)> = without
        .iter()
        .map(|f| {
            let trace = &f.output.trace;
            let gust = gust_onsets(&f.scenario).first().copied();
            let end_min = analysis::distance(trace, FINAL).map_or(f64::INFINITY, |d| d.min_m);
            let before = gust.map(|g| {
                let second_before = Window::Between {
                    from_s: g - 1.0,
                    to_s: g,
                };
                analysis::distance(trace, second_before).map_or(0.0, |d| d.max_m)
            });
            let on_path_before = before.is_some_and(|d| d < LOST_POSITION_M);
            let never_returns = end_min > LOST_POSITION_M;
            let text = match (gust, before) {
                (Some(g), Some(d)) => format!(
                    "{}: largest distance to the path in the second before the first gust ({} s) {} m; smallest over {} {} m",
                    f.run.label, num(g), num(d), final_window(f), num(end_min)
                ),
                _ => format!(
                    "{}: no gust in the run; smallest distance to the path over {} {} m",
                    f.run.label, final_window(f), num(end_min)
                ),
            };
            (f.run.name == nominal && on_path_before && never_returns, text)
        })
        .collect();
    Claim {
        claim: format!(
            "Without integral action the vehicle leaves the path at the first gust and never returns (circle, nominal vehicle as in the paper: within {} cm before the first gust, more than {} cm away all through the end of the run)",
            num(LOST_POSITION_M * 1e2),
            num(LOST_POSITION_M * 1e2)
        ),
        verdict: Verdict::of(lines.iter().any(|l| l.0)),
        evidence: lines
            .iter()
            .map(|l| l.1.clone())
            .collect::<Vec<_>>()
            .join("; "),
    }
}

/// Stretches: the proposed structure overshoots more in x and y than backstepping before the
/// first gust at `first_gust` [s] (infinite: no gust).
fn higher_overshoot(m: &Finished, b: &Finished, first_gust: f64) -> Claim {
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
    let window = Window::Between {
        from_s: f64::NEG_INFINITY,
        to_s: until,
    };
    let (om, ob) = (
        analysis::overshoot(&m.output.trace, window),
        analysis::overshoot(&b.output.trace, window),
    );
    Claim {
        claim: format!(
            "Higher initial x, y overshoot than backstepping (stretches, {window_text}; overshoot = how far the error crosses zero against its initial sign)"
        ),
        verdict: Verdict::of(om.x > ob.x && om.y > ob.y),
        evidence: format!(
            "x: {} m vs {} m; y: {} m vs {} m (MPC + H∞ vs backstepping)",
            num(om.x),
            num(ob.x),
            num(om.y),
            num(ob.y)
        ),
    }
}

/// The claim that the proposed structure is lower than the baseline on every row of `table`.
pub fn lower_everywhere(claim: &str, table: &[(&'static str, TableRow)], names: &[&str]) -> Claim {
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
        verdict: Verdict::of(lower == table.len()),
        evidence: format!("lower on {lower} of {}: {rows}", table.len()),
    }
}
