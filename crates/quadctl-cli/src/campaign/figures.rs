//! The figures of a campaign (docs/campaign.md §4), per base: the empirical CDF of position ISE
//! per controller; each varied key against position ISE (one panel per key, one colour per
//! controller, runs that did not complete as crosses); the histogram of the paired differences
//! of position ISE of each pair of controllers.

use crate::plot::scatter::{Group, Scatter, ScatterPanel};
use crate::plot::{Figure, Panel, Plot, Series, PALETTE};
use quadctl::campaign::{Campaign, RunRow};

/// Bins of the paired-difference histogram.
const BINS: usize = 30;

/// The file-stem part of a base (`circle`, or a file's stem).
pub fn base_stem(base: &str) -> String {
    std::path::Path::new(base)
        .file_stem()
        .map_or(base.to_string(), |s| s.to_string_lossy().into_owned())
}

/// Stems: `<prefix>ecdf-<base>`, `<prefix>scatter-<base>`, `<prefix>paired-<base>-<a>-vs-<b>`.
pub fn figures(c: &Campaign, rows: &[RunRow], prefix: &str) -> Vec<Plot> {
    let spec = c.spec();
    let keys = c.varied_keys();
    let mut plots = Vec::new();
    for base in &spec.bases {
        let stem = base_stem(base);
        let of = |label: &str| -> Vec<&RunRow> {
            rows.iter()
                .filter(|r| &r.base == base && r.controller == label)
                .collect()
        };
        // ECDF: sorted completed values, step to i/n.
        let series = spec
            .controllers
            .iter()
            .enumerate()
            .map(|(i, ctl)| {
                let mut v: Vec<f64> = of(&ctl.label)
                    .iter()
                    .filter(|r| r.is_completed())
                    .map(|r| r.position_ise())
                    .collect();
                v.sort_by(f64::total_cmp);
                let n = v.len() as f64;
                let mut points = Vec::with_capacity(2 * v.len());
                for (k, &x) in v.iter().enumerate() {
                    points.push((x, k as f64 / n));
                    points.push((x, (k + 1) as f64 / n));
                }
                Series {
                    label: ctl.label.clone(),
                    color: PALETTE[i % PALETTE.len()],
                    dashed: false,
                    points,
                }
            })
            .collect();
        plots.push(Plot::Lines(Figure {
            name: format!("{prefix}ecdf-{stem}"),
            title: format!(
                "{}, {base}: empirical CDF of position ISE (completed runs)",
                c.name()
            ),
            x_label: "position ISE, ISE x + y + z [m²·s]".into(),
            panels: vec![Panel {
                y_label: "share of draws".into(),
                series,
            }],
            markers: Vec::new(),
        }));
        if !keys.is_empty() {
            let panels = keys
                .iter()
                .enumerate()
                .map(|(k, key)| ScatterPanel {
                    x_label: key.clone(),
                    groups: spec
                        .controllers
                        .iter()
                        .enumerate()
                        .map(|(i, ctl)| {
                            let mut g = Group {
                                label: ctl.label.clone(),
                                color: PALETTE[i % PALETTE.len()],
                                points: Vec::new(),
                                marked: Vec::new(),
                            };
                            for r in of(&ctl.label) {
                                let (Some(x), y) = (r.values[k].as_f64(), r.position_ise()) else {
                                    continue;
                                };
                                if r.is_completed() {
                                    g.points.push((x, y));
                                } else {
                                    g.marked.push((x, y));
                                }
                            }
                            g
                        })
                        .collect(),
                })
                .collect();
            plots.push(Plot::Scatter(Scatter {
                name: format!("{prefix}scatter-{stem}"),
                title: format!("{}, {base}: each varied key against position ISE", c.name()),
                y_label: "position ISE [m²·s]".into(),
                panels,
            }));
        }
        for i in 0..spec.controllers.len() {
            for j in i + 1..spec.controllers.len() {
                let (a, b) = (&spec.controllers[i].label, &spec.controllers[j].label);
                let (ra, rb) = (of(a), of(b));
                let d: Vec<f64> = ra
                    .iter()
                    .filter_map(|x| {
                        let y = rb.iter().find(|y| y.draw == x.draw)?;
                        (x.is_completed() && y.is_completed())
                            .then(|| x.position_ise() - y.position_ise())
                    })
                    .collect();
                plots.push(Plot::Lines(Figure {
                    name: format!("{prefix}paired-{stem}-{a}-vs-{b}"),
                    title: format!(
                        "{}, {base}: paired differences of position ISE, {a} − {b}",
                        c.name()
                    ),
                    x_label: format!("position ISE of {a} − of {b} [m²·s]"),
                    panels: vec![Panel {
                        y_label: "draws".into(),
                        series: vec![Series {
                            label: format!("{} draws both completed", d.len()),
                            color: PALETTE[0],
                            dashed: false,
                            points: histogram_outline(&d),
                        }],
                    }],
                    markers: Vec::new(),
                }));
            }
        }
    }
    plots
}

/// The outline of a histogram of `d` in [`BINS`] equal bins (empty for no values).
fn histogram_outline(d: &[f64]) -> Vec<(f64, f64)> {
    let finite: Vec<f64> = d.iter().copied().filter(|x| x.is_finite()).collect();
    let Some(lo) = finite.iter().copied().reduce(f64::min) else {
        return Vec::new();
    };
    let hi = finite.iter().copied().fold(lo, f64::max);
    let width = if hi > lo {
        (hi - lo) / BINS as f64
    } else {
        1.0
    };
    let mut counts = [0u64; BINS];
    for x in &finite {
        let k = (((x - lo) / width) as usize).min(BINS - 1);
        counts[k] += 1;
    }
    let mut out = vec![(lo, 0.0)];
    for (k, &n) in counts.iter().enumerate() {
        let (a, b) = (lo + k as f64 * width, lo + (k + 1) as f64 * width);
        out.push((a, n as f64));
        out.push((b, n as f64));
    }
    out.push((lo + BINS as f64 * width, 0.0));
    out
}
