//! Scatter figures: a grid of panels, each with groups of points (one colour per group) and
//! marked points drawn as crosses (the campaign's divergences).

use super::render::{draw_legend, DrawResult};
use super::Rgb;
use plotters::coord::Shift;
use plotters::prelude::*;

/// One group of points of a panel.
#[derive(Debug, Clone)]
pub struct Group {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub color: Rgb,
    /// (x, y) points, drawn as dots.
    pub points: Vec<(f64, f64)>,
    /// (x, y) points drawn as crosses.
    pub marked: Vec<(f64, f64)>,
}

/// One panel.
#[derive(Debug, Clone)]
pub struct ScatterPanel {
    /// The x-axis label.
    pub x_label: String,
    /// The groups.
    pub groups: Vec<Group>,
}

/// A grid of scatter panels sharing the y quantity.
#[derive(Debug, Clone)]
pub struct Scatter {
    /// File stem.
    pub name: String,
    /// Title.
    pub title: String,
    /// The y-axis label of every panel.
    pub y_label: String,
    /// Panels, row by row.
    pub panels: Vec<ScatterPanel>,
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = if hi - lo > 1e-12 {
        0.05 * (hi - lo)
    } else {
        (0.05 * lo.abs()).max(1e-3)
    };
    (lo - pad, hi + pad)
}

/// Draws `s` on `root` in the font family `family`.
pub fn draw<DB: DrawingBackend>(
    s: &Scatter,
    root: &DrawingArea<DB, Shift>,
    family: &str,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let titled = root.titled(&s.title, (family, 24))?;
    let n = s.panels.len().max(1);
    let cols = (n as f64).sqrt().ceil() as usize;
    let rows = n.div_ceil(cols);
    let areas = titled.split_evenly((rows, cols));
    let small = n > 4;
    for (k, (panel, area)) in s.panels.iter().zip(areas.iter()).enumerate() {
        let all = || {
            panel
                .groups
                .iter()
                .flat_map(|g| g.points.iter().chain(&g.marked))
        };
        let (x0, x1) = range(all().map(|p| p.0));
        let (y0, y1) = range(all().map(|p| p.1));
        let mut chart = ChartBuilder::on(area)
            .margin(6)
            .x_label_area_size(if small { 30 } else { 38 })
            .y_label_area_size(if small { 50 } else { 70 })
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .x_desc(panel.x_label.as_str())
            .y_desc(s.y_label.as_str())
            .x_labels(4)
            .y_labels(4)
            .label_style((family, if small { 10 } else { 14 }))
            .axis_desc_style((family, if small { 11 } else { 16 }))
            .light_line_style(RGBColor(240, 240, 240))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()?;
        for g in &panel.groups {
            let c = RGBColor(g.color.0, g.color.1, g.color.2);
            let dots = chart.draw_series(
                g.points
                    .iter()
                    .map(|&p| Circle::new(p, 2, c.mix(0.6).filled())),
            )?;
            if k == 0 {
                dots.label(g.label.as_str())
                    .legend(move |(x, y)| Circle::new((x + 8, y), 4, c.filled()));
            }
            let crosses = chart.draw_series(
                g.marked
                    .iter()
                    .map(|&p| Cross::new(p, 5, c.stroke_width(2))),
            )?;
            if k == 0 && !g.marked.is_empty() {
                crosses
                    .label(format!("{} (did not complete)", g.label))
                    .legend(move |(x, y)| Cross::new((x + 8, y), 5, c.stroke_width(2)));
            }
        }
        if k == 0 {
            draw_legend(&mut chart, family, 12)?;
        }
    }
    Ok(())
}
