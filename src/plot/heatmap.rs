//! Colour maps in panels, with a colour bar and optional contour lines.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::*;
use crate::error::Result;

/// One panel of a colour map: `values[j][i]` at (`xs[i]`, `ys[j]`).
pub struct HeatPanel {
    /// Panel title.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Grid abscissae (ascending).
    pub xs: Vec<f64>,
    /// Grid ordinates (ascending).
    pub ys: Vec<f64>,
    /// Values, one row per ordinate.
    pub values: Vec<Vec<f64>>,
    /// What the colours show, with its unit (the colour bar's label).
    pub value_label: String,
    /// Points to mark (x, y): the first as a filled black circle, the others as open ones.
    pub marks: Vec<(f64, f64)>,
    /// About this many contour lines at round values (0: none), also marked on the colour bar.
    pub contours: usize,
}

/// A vertical colour bar for values `lo` … `hi`, labelled `label`, in `area`.
fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    lo: f64,
    hi: f64,
    label: &str,
    contours: &[f64],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        (lo - 0.5, lo + 0.5)
    };
    let mut bar = ChartBuilder::on(area)
        .margin_top(50)
        .margin_bottom(60)
        .margin_right(10)
        .y_label_area_size(75)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(plot_err)?;
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(label)
        .y_label_formatter(&|v| tick(*v))
        .y_labels(6)
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 14))
        .draw()
        .map_err(plot_err)?;
    let steps = 120;
    bar.draw_series((0..steps).map(|k| {
        let (a, b) = (k as f64 / steps as f64, (k + 1) as f64 / steps as f64);
        let (y0, y1) = (lo + a * (hi - lo), lo + b * (hi - lo));
        Rectangle::new([(0.0, y0), (1.0, y1)], ramp(0.5 * (a + b)).filled())
    }))
    .map_err(plot_err)?;
    bar.draw_series(
        contours
            .iter()
            .map(|&v| PathElement::new(vec![(0.0, v), (1.0, v)], BLACK.stroke_width(1))),
    )
    .map_err(plot_err)?;
    Ok(())
}

/// Colour of `t` ∈ [0, 1] on a blue → green → yellow → red scale.
fn ramp(t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let stops = [
        (49.0, 54.0, 149.0),
        (69.0, 170.0, 120.0),
        (253.0, 231.0, 37.0),
        (215.0, 48.0, 39.0),
    ];
    let s = t * (stops.len() - 1) as f64;
    let i = (s.floor() as usize).min(stops.len() - 2);
    let f = s - i as f64;
    let mix = |a: f64, b: f64| (a + (b - a) * f).round() as u8;
    RGBColor(
        mix(stops[i].0, stops[i + 1].0),
        mix(stops[i].1, stops[i + 1].1),
        mix(stops[i].2, stops[i + 1].2),
    )
}

/// Colour maps side by side, each scaled to its own range and with its colour bar, as PNG or SVG.
pub fn heatmaps(panels: Vec<HeatPanel>, path: &Path) -> Result<()> {
    let width = 700 * panels.len().max(1) as u32;
    render(path, (width, 540), |root| draw_heatmaps(root, &panels))
}

fn draw_heatmaps<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    panels: &[HeatPanel],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(plot_err)?;
    let areas = root.split_evenly((1, panels.len().max(1)));
    for (whole, p) in areas.iter().zip(panels) {
        // the map, and a slim colour bar at its right
        let (w, _) = whole.dim_in_pixel();
        let (area, bar_area) = whole.split_horizontally(w.saturating_sub(120));
        let (nx, ny) = (p.xs.len(), p.ys.len());
        if nx == 0 || ny == 0 || p.values.len() != ny || p.values.iter().any(|r| r.len() != nx) {
            return Err(Error::plot(format!(
                "panel '{}' has an inconsistent grid",
                p.title
            )));
        }
        let (lo, hi) = p
            .values
            .iter()
            .flatten()
            .filter(|v| v.is_finite())
            .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
        if lo > hi {
            return Err(Error::plot(format!(
                "panel '{}' has no finite value",
                p.title
            )));
        }
        // cell edges halfway between grid values
        let edges = |g: &[f64]| -> Vec<f64> {
            let mut e = Vec::with_capacity(g.len() + 1);
            let half = |i: usize| {
                if g.len() > 1 {
                    0.5 * (g[i + 1] - g[i])
                } else {
                    0.5
                }
            };
            e.push(g[0] - half(0));
            for i in 0..g.len() - 1 {
                e.push(0.5 * (g[i] + g[i + 1]));
            }
            e.push(g[g.len() - 1] + half(g.len().saturating_sub(2)));
            e
        };
        let (ex, ey) = (edges(&p.xs), edges(&p.ys));
        let mut chart = ChartBuilder::on(&area)
            .caption(p.title.as_str(), ("sans-serif", 19))
            .margin(15)
            .margin_right(20)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(ex[0]..ex[nx], ey[0]..ey[ny])
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(p.x_label.as_str())
            .y_desc(p.y_label.as_str())
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&|v| tick(*v))
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 17))
            .draw()
            .map_err(plot_err)?;
        let span = if hi > lo { hi - lo } else { 1.0 };
        chart
            .draw_series((0..ny).flat_map(|j| {
                let (ex, ey) = (&ex, &ey);
                (0..nx).map(move |i| {
                    let t = (p.values[j][i] - lo) / span;
                    Rectangle::new([(ex[i], ey[j]), (ex[i + 1], ey[j + 1])], ramp(t).filled())
                })
            }))
            .map_err(plot_err)?;
        let levels = contour::levels(lo, hi, p.contours);
        for &level in &levels {
            chart
                .draw_series(
                    contour::segments(&p.xs, &p.ys, &p.values, level)
                        .into_iter()
                        .map(|s| PathElement::new(s.to_vec(), BLACK.mix(0.7).stroke_width(1))),
                )
                .map_err(plot_err)?;
        }
        for (k, &(x, y)) in p.marks.iter().enumerate() {
            let style = if k == 0 {
                BLACK.filled()
            } else {
                WHITE.stroke_width(3)
            };
            chart
                .draw_series(std::iter::once(Circle::new((x, y), 7, style)))
                .map_err(plot_err)?;
        }
        colour_bar(&bar_area, lo, hi, &p.value_label, &levels)?;
    }
    root.present().map_err(plot_err)?;
    Ok(())
}
