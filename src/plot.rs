//! Plots (plotters): Campbell diagrams and graded-property profiles, as PNG or SVG chosen by the
//! file extension. Text is rendered with the embedded DejaVu Sans font, so no system fonts are
//! needed.

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::analysis::campbell::Campbell;
use crate::analysis::modal::Whirl;
use crate::error::{Error, Result};

const RPM_PER_RAD_S: f64 = 30.0 / std::f64::consts::PI;
const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

fn register_font() {
    static FONT: Once = Once::new();
    FONT.call_once(|| {
        // The embedded font is valid TrueType; failure here would be a packaging bug.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}

fn plot_err(e: impl std::fmt::Display) -> Error {
    Error::Plot(e.to_string())
}

/// Which file type a path asks for.
enum Format {
    Png,
    Svg,
}

fn format_of(path: &Path) -> Result<Format> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
    {
        Some(e) if e == "png" => Ok(Format::Png),
        Some(e) if e == "svg" => Ok(Format::Svg),
        _ => Err(Error::invalid(
            "plot",
            path.display(),
            "the plot file must end in .png or .svg",
        )),
    }
}

/// Campbell diagram: frequency \[Hz\] against speed \[rpm\]; forward whirl blue, backward red,
/// planar grey; excitation lines $r\Omega$ in black; critical speeds (1X, non-backward) marked.
pub fn campbell(result: &Campbell, orders: &[f64], title: &str, path: &Path) -> Result<()> {
    register_font();
    match format_of(path)? {
        Format::Png => draw_campbell(
            BitMapBackend::new(path, (1000, 700)).into_drawing_area(),
            result,
            orders,
            title,
        ),
        Format::Svg => draw_campbell(
            SVGBackend::new(path, (1000, 700)).into_drawing_area(),
            result,
            orders,
            title,
        ),
    }
}

fn whirl_color(w: Whirl) -> RGBColor {
    match w {
        Whirl::Forward => RGBColor(31, 90, 200),
        Whirl::Backward => RGBColor(210, 50, 40),
        Whirl::None => RGBColor(120, 120, 120),
    }
}

fn draw_campbell<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    result: &Campbell,
    orders: &[f64],
    title: &str,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(plot_err)?;
    let rpm: Vec<f64> = result
        .speeds_rad_s
        .iter()
        .map(|s| s * RPM_PER_RAD_S)
        .collect();
    let x_max = *rpm.last().expect("at least two speeds");
    let x_min = rpm[0];
    let y_max = result
        .modes
        .iter()
        .flat_map(|m| m.frequency_rad_s.iter())
        .fold(0.0f64, |a, &b| a.max(b))
        / TWO_PI
        * 1.08;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 24))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(x_min..x_max, 0.0..y_max.max(1e-9))
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .x_desc("spin speed [rpm]")
        .y_desc("natural whirl frequency [Hz]")
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18))
        .draw()
        .map_err(plot_err)?;
    for (i, &order) in orders.iter().enumerate() {
        let hz = |r: f64| order * r / RPM_PER_RAD_S / TWO_PI;
        let s = chart
            .draw_series(LineSeries::new(
                vec![(x_min, hz(x_min)), (x_max, hz(x_max))],
                BLACK.stroke_width(1),
            ))
            .map_err(plot_err)?;
        if i == 0 {
            s.label("excitation rΩ")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
        }
    }
    let mut labelled = [false; 3];
    for mode in &result.modes {
        for k in 1..rpm.len() {
            let w = mode.whirl[k];
            let seg = vec![
                (rpm[k - 1], mode.frequency_rad_s[k - 1] / TWO_PI),
                (rpm[k], mode.frequency_rad_s[k] / TWO_PI),
            ];
            let s = chart
                .draw_series(LineSeries::new(seg, whirl_color(w).stroke_width(2)))
                .map_err(plot_err)?;
            let slot = match w {
                Whirl::Forward => 0,
                Whirl::Backward => 1,
                Whirl::None => 2,
            };
            if !labelled[slot] {
                labelled[slot] = true;
                let name = ["forward whirl", "backward whirl", "planar / degenerate"][slot];
                let c = whirl_color(w);
                s.label(name).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
            }
        }
    }
    let crit: Vec<(f64, f64)> = result
        .crossings
        .iter()
        .filter(|c| c.whirl != Whirl::Backward)
        .map(|c| {
            (
                c.speed_rad_s * RPM_PER_RAD_S,
                c.order * c.speed_rad_s / TWO_PI,
            )
        })
        .collect();
    if !crit.is_empty() {
        chart
            .draw_series(crit.iter().map(|p| Circle::new(*p, 6, BLACK.filled())))
            .map_err(plot_err)?
            .label("critical speed")
            .legend(|(x, y)| Circle::new((x + 10, y), 5, BLACK.filled()));
        for (x, _) in &crit {
            chart
                .draw_series(std::iter::once(Text::new(
                    format!("{x:.0} rpm"),
                    (*x, y_max * 0.02),
                    ("sans-serif", 14),
                )))
                .map_err(plot_err)?;
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperLeft)
        .label_font(("sans-serif", 16))
        .draw()
        .map_err(plot_err)?;
    root.present().map_err(plot_err)?;
    Ok(())
}

/// One curve of a line plot.
pub struct Profile {
    /// Legend text.
    pub label: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Draw the points as markers instead of joining them by a line.
    pub markers: bool,
}

/// One panel of a multi-panel line plot.
pub struct Panel {
    /// Panel title.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Curves.
    pub curves: Vec<Profile>,
}

/// Two-panel profile plot (paper Fig. 2): Young's modulus \[GPa\] and Poisson's ratio against r/R.
pub fn profiles(youngs_gpa: Vec<Profile>, poisson: Vec<Profile>, path: &Path) -> Result<()> {
    panels(
        vec![
            Panel {
                title: "(a) E(r, T)".into(),
                x_label: "radial position r/R [-]".into(),
                y_label: "Young's modulus E [GPa]".into(),
                curves: youngs_gpa,
            },
            Panel {
                title: "(b) ν(r, T)".into(),
                x_label: "radial position r/R [-]".into(),
                y_label: "Poisson's ratio ν [-]".into(),
                curves: poisson,
            },
        ],
        path,
    )
}

/// Panels side by side, as PNG or SVG by the extension of `path`.
pub fn panels(panels: Vec<Panel>, path: &Path) -> Result<()> {
    register_font();
    let width = 650 * panels.len().max(1) as u32;
    match format_of(path)? {
        Format::Png => draw_panels(
            BitMapBackend::new(path, (width, 560)).into_drawing_area(),
            &panels,
        ),
        Format::Svg => draw_panels(
            SVGBackend::new(path, (width, 560)).into_drawing_area(),
            &panels,
        ),
    }
}

fn draw_panels<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, panels: &[Panel]) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(plot_err)?;
    let areas = root.split_evenly((1, panels.len().max(1)));
    for (area, panel) in areas.iter().zip(panels) {
        let pts = || panel.curves.iter().flat_map(|c| c.points.iter());
        let (xlo, xhi) = pts().fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.0), b.max(p.0)));
        let (lo, hi) = pts().fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.1), b.max(p.1)));
        if !(xlo.is_finite() && xhi.is_finite() && lo.is_finite() && hi.is_finite()) {
            return Err(Error::Plot(format!(
                "panel '{}' has no finite data",
                panel.title
            )));
        }
        let pad = 0.05 * (hi - lo).max(1e-12 * hi.abs().max(1.0));
        let xpad = if xhi > xlo { 0.0 } else { 1.0 };
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", 22))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d((xlo - xpad)..(xhi + xpad), (lo - pad)..(hi + pad))
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc(panel.x_label.as_str())
            .y_desc(panel.y_label.as_str())
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 17))
            .draw()
            .map_err(plot_err)?;
        for (i, c) in panel.curves.iter().enumerate() {
            let color = Palette99::pick(i).to_rgba();
            if c.markers {
                chart
                    .draw_series(
                        c.points
                            .iter()
                            .map(|p| Circle::new(*p, 4, color.stroke_width(2))),
                    )
                    .map_err(plot_err)?
                    .label(c.label.clone())
                    .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.stroke_width(2)));
            } else {
                chart
                    .draw_series(LineSeries::new(c.points.clone(), color.stroke_width(2)))
                    .map_err(plot_err)?
                    .label(c.label.clone())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                    });
            }
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .position(emptiest_corner(panel, (xlo, xhi), (lo, hi)))
            .label_font(("sans-serif", 13))
            .draw()
            .map_err(plot_err)?;
    }
    root.present().map_err(plot_err)?;
    Ok(())
}

/// The corner of a panel where the legend hides the least data: of the four boxes a third
/// wide and (for n entries) about n/20 of the height, the one crossed by the curves in the
/// fewest of 40 columns (a column is crossed when a curve's segment or marker in it reaches into
/// the box's height, so a thin resonance spike counts as much as a plateau).
fn emptiest_corner(panel: &Panel, x: (f64, f64), y: (f64, f64)) -> SeriesLabelPosition {
    const COLUMNS: usize = 40;
    let (w, h) = (x.1 - x.0, y.1 - y.0);
    if !(w > 0.0 && h > 0.0) {
        return SeriesLabelPosition::UpperRight;
    }
    let height = ((panel.curves.len() as f64 + 1.0) / 20.0).clamp(0.15, 0.8);
    // per column of the whole panel: the lowest and highest fraction of the height reached
    let mut reach = vec![(f64::INFINITY, f64::NEG_INFINITY); COLUMNS];
    let mut mark = |fx: f64, fy0: f64, fy1: f64| {
        let c = ((fx * COLUMNS as f64) as usize).min(COLUMNS - 1);
        reach[c].0 = reach[c].0.min(fy0.min(fy1));
        reach[c].1 = reach[c].1.max(fy0.max(fy1));
    };
    for c in &panel.curves {
        let f = |p: &(f64, f64)| ((p.0 - x.0) / w, (p.1 - y.0) / h);
        for p in &c.points {
            let (fx, fy) = f(p);
            if fx.is_finite() && fy.is_finite() && (0.0..=1.0).contains(&fx) {
                mark(fx, fy, fy);
            }
        }
        if !c.markers {
            for pair in c.points.windows(2) {
                let ((x0, y0), (x1, y1)) = (f(&pair[0]), f(&pair[1]));
                if [x0, y0, x1, y1].iter().all(|v| v.is_finite()) {
                    let mid = (0.5 * (x0 + x1)).clamp(0.0, 1.0);
                    mark(mid, y0, y1);
                }
            }
        }
    }
    let crossed = |right: bool, upper: bool| {
        let cols = (COLUMNS as f64 * 0.38) as usize;
        let range = if right {
            COLUMNS - cols..COLUMNS
        } else {
            0..cols
        };
        reach[range]
            .iter()
            .filter(|(lo, hi)| {
                if upper {
                    *hi >= 1.0 - height
                } else {
                    *lo <= height
                }
            })
            .count()
    };
    [
        (SeriesLabelPosition::UpperRight, crossed(true, true)),
        (SeriesLabelPosition::UpperLeft, crossed(false, true)),
        (SeriesLabelPosition::LowerRight, crossed(true, false)),
        (SeriesLabelPosition::LowerLeft, crossed(false, false)),
    ]
    .into_iter()
    .min_by_key(|(_, n)| *n)
    .map_or(SeriesLabelPosition::UpperRight, |(p, _)| p)
}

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
    /// Points to mark (x, y): the first as a filled black circle, the others as open ones.
    pub marks: Vec<(f64, f64)>,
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

/// Colour maps side by side (each scaled to its own range, given in the title), as PNG or SVG.
pub fn heatmaps(panels: Vec<HeatPanel>, path: &Path) -> Result<()> {
    register_font();
    let width = 620 * panels.len().max(1) as u32;
    match format_of(path)? {
        Format::Png => draw_heatmaps(
            BitMapBackend::new(path, (width, 540)).into_drawing_area(),
            &panels,
        ),
        Format::Svg => draw_heatmaps(
            SVGBackend::new(path, (width, 540)).into_drawing_area(),
            &panels,
        ),
    }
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
    for (area, p) in areas.iter().zip(panels) {
        let (nx, ny) = (p.xs.len(), p.ys.len());
        if nx == 0 || ny == 0 || p.values.len() != ny || p.values.iter().any(|r| r.len() != nx) {
            return Err(Error::Plot(format!(
                "panel '{}' has an inconsistent grid",
                p.title
            )));
        }
        let (lo, hi) = p
            .values
            .iter()
            .flatten()
            .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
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
        let title = format!("{} ({lo:.5} … {hi:.5})", p.title);
        let mut chart = ChartBuilder::on(area)
            .caption(title.as_str(), ("sans-serif", 19))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(ex[0]..ex[nx], ey[0]..ey[ny])
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(p.x_label.as_str())
            .y_desc(p.y_label.as_str())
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
    }
    root.present().map_err(plot_err)?;
    Ok(())
}
