//! Plots (plotters): Campbell diagrams, line panels and colour maps, as PNG or SVG chosen by the
//! file extension. Every plot is drawn as SVG; a PNG is that SVG rasterised, anti-aliased, by
//! resvg. Text is set in the embedded DejaVu Sans font (no system fonts needed), colours come
//! from one colour-blind-safe palette (Okabe & Ito), tick labels are written as short as the
//! value allows ("5000", not "5000.0").

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

mod contour;
mod shapes;
pub use shapes::{RotorSketch, mode_shapes};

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
    Error::plot(e.to_string())
}

/// The Okabe–Ito palette (Okabe & Ito 2008, "Color Universal Design"), told apart with any of
/// the common colour-vision deficiencies: blue, vermillion, bluish green, reddish purple,
/// orange, sky blue, yellow, black.
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(240, 228, 66),
    RGBColor(0, 0, 0),
];

/// The palette's colour for curve `i` (cycling).
fn pick(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// A tick label as short as the value allows: "5000", "0.25", "-3", "1e-6"; never "-0".
/// Values below 1e-15 in magnitude read as 0.
pub fn tick(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    // an axis position computed as 0.05 − 0.05 lands at ±1e-18: that is zero (no plotted
    // quantity of this crate is read at 1e-15 of its unit)
    if v.abs() < 1e-15 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e6).contains(&a) {
        let t = format!("{v:.3e}");
        // 1.500e-6 -> 1.5e-6
        return match t.split_once('e') {
            Some((m, e)) => {
                let m = m.trim_end_matches('0').trim_end_matches('.');
                format!("{m}e{e}")
            }
            None => t,
        };
    }
    // round away the binary noise of the axis arithmetic (0.30000000000000004)
    let digits = (6 - a.log10().floor() as i32).clamp(0, 9) as usize;
    let t = format!("{v:.digits$}");
    let t = if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    };
    if t == "-0" { "0".into() } else { t }
}

/// Draw a `size` plot by `draw` onto an SVG canvas, written to `path` as SVG, or rasterised
/// (anti-aliased) to PNG by resvg with the embedded font.
fn render(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(DrawingArea<SVGBackend, Shift>) -> Result<()>,
) -> Result<()> {
    register_font();
    match format_of(path)? {
        Format::Svg => draw(SVGBackend::new(path, size).into_drawing_area()),
        Format::Png => {
            let mut svg = String::new();
            draw(SVGBackend::with_string(&mut svg, size).into_drawing_area())?;
            let png = rasterise(&svg)?;
            std::fs::write(path, png).map_err(|e| Error::Io {
                path: path.display().to_string(),
                source: e,
            })
        }
    }
}

/// The one font the rasteriser knows: the embedded DejaVu Sans, for every family the SVG asks
/// for (plotters writes `sans-serif`).
struct EmbeddedFont;

impl resvg::usvg::FontResolver for EmbeddedFont {
    fn select_font(&self, _: &resvg::usvg::Font) -> Option<resvg::usvg::FontKey> {
        Some(resvg::usvg::FontKey(0))
    }

    fn select_fallback(
        &self,
        _: char,
        _: &resvg::usvg::Font,
        _: &[resvg::usvg::FontKey],
    ) -> Option<resvg::usvg::FontKey> {
        None
    }

    fn load(&self, _: resvg::usvg::FontKey) -> Option<resvg::usvg::FontData> {
        Some(resvg::usvg::FontData::new(dejavu::sans::regular(), 0))
    }
}

/// The PNG of an SVG drawn by this module (resvg, white background, the embedded font).
fn rasterise(svg: &str) -> Result<Vec<u8>> {
    use resvg::{tiny_skia, usvg};
    let resolvers = usvg::Resolvers {
        font: &EmbeddedFont,
        ..usvg::Resolvers::default()
    };
    let tree =
        usvg::Tree::from_str(svg, &usvg::Options::default(), &resolvers).map_err(plot_err)?;
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| Error::plot("the picture has no area"))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    pixmap.encode_png().map_err(plot_err)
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
    render(path, (1000, 700), |root| {
        draw_campbell(root, result, orders, title)
    })
}

fn whirl_color(w: Whirl) -> RGBColor {
    match w {
        Whirl::Forward => PALETTE[0],
        Whirl::Backward => PALETTE[1],
        Whirl::None => RGBColor(110, 110, 110),
    }
}

/// `n` in Unicode subscript digits ("₁₂"), for labels such as ω₁.
pub fn subscript(n: usize) -> String {
    n.to_string()
        .chars()
        .map(|c| char::from_u32(0x2080 + c.to_digit(10).unwrap_or(0)).unwrap_or(c))
        .collect()
}

/// "1X", "2X", "0.5X" for an excitation order.
pub fn order_name(order: f64) -> String {
    format!("{}X", tick(order))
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
        // headroom above the highest mode for the legend
        * 1.3;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 24))
        .margin(15)
        .margin_right(40)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(x_min..x_max, 0.0..y_max.max(1e-9))
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .x_desc("spin speed [rpm]")
        .y_desc("natural whirl frequency [Hz]")
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18))
        .draw()
        .map_err(plot_err)?;
    // excitation lines: 1X solid, the others dashed, each named where it leaves the plot
    let y_top = y_max.max(1e-9);
    for (i, &order) in orders.iter().enumerate() {
        let hz = |r: f64| order * r / RPM_PER_RAD_S / TWO_PI;
        // where the line leaves the plot: the right edge or the top
        let x_end = if hz(x_max) > y_top {
            y_top * TWO_PI * RPM_PER_RAD_S / order
        } else {
            x_max
        };
        let points = vec![(x_min, hz(x_min)), (x_end, hz(x_end))];
        let grey = RGBColor(60, 60, 60);
        let s = if i == 0 {
            chart
                .draw_series(LineSeries::new(points, grey.stroke_width(1)))
                .map_err(plot_err)?
        } else {
            chart
                .draw_series(DashedLineSeries::new(points, 8, 5, grey.stroke_width(1)))
                .map_err(plot_err)?
        };
        if i == 0 {
            s.label("excitation r·Ω (1X solid, others dashed)")
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], grey));
        }
        // the name just inside the plot, left of where the line leaves it
        let anchor = (
            x_end - 0.045 * (x_max - x_min),
            (hz(x_end - 0.045 * (x_max - x_min)) + 0.035 * y_top).min(0.96 * y_top),
        );
        chart
            .draw_series(std::iter::once(Text::new(
                order_name(order),
                anchor,
                ("sans-serif", 15).into_font().color(&grey),
            )))
            .map_err(plot_err)?;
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
    // crossings of forward (and planar) modes with the excitation lines: at 1X they are the
    // critical speeds (filled), at other orders resonances of that order (open); backward
    // crossings are not excited by unbalance and are left unmarked
    let crossings: Vec<(f64, f64, f64)> = result
        .crossings
        .iter()
        .filter(|c| c.whirl != Whirl::Backward)
        .map(|c| {
            (
                c.speed_rad_s * RPM_PER_RAD_S,
                c.order * c.speed_rad_s / TWO_PI,
                c.order,
            )
        })
        .collect();
    let critical: Vec<(f64, f64)> = crossings
        .iter()
        .filter(|c| c.2 == 1.0)
        .map(|c| (c.0, c.1))
        .collect();
    let other: Vec<(f64, f64)> = crossings
        .iter()
        .filter(|c| c.2 != 1.0)
        .map(|c| (c.0, c.1))
        .collect();
    if !critical.is_empty() {
        chart
            .draw_series(critical.iter().map(|p| Circle::new(*p, 6, BLACK.filled())))
            .map_err(plot_err)?
            .label("critical speed (1X, forward)")
            .legend(|(x, y)| Circle::new((x + 10, y), 5, BLACK.filled()));
    }
    if !other.is_empty() {
        chart
            .draw_series(
                other
                    .iter()
                    .map(|p| Circle::new(*p, 6, BLACK.stroke_width(2))),
            )
            .map_err(plot_err)?
            .label("resonance at a higher order (forward)")
            .legend(|(x, y)| Circle::new((x + 10, y), 5, BLACK.stroke_width(2)));
    }
    // labels along the bottom, on as many rows as needed so that none overlaps the next
    let mut sorted = crossings.clone();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    let width_rpm = 0.11 * (x_max - x_min);
    let mut row_end: Vec<f64> = Vec::new();
    for (x, _, order) in &sorted {
        let row = match row_end.iter().position(|end| *x > *end) {
            Some(r) => r,
            None => {
                row_end.push(f64::MIN);
                row_end.len() - 1
            }
        };
        row_end[row] = x + width_rpm;
        chart
            .draw_series(std::iter::once(Text::new(
                format!("{} {x:.0} rpm", order_name(*order)),
                (*x, y_top * (0.015 + 0.045 * row as f64)),
                ("sans-serif", 14),
            )))
            .map_err(plot_err)?;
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
    /// Colour and line pattern (`None`: by the curve's place in the panel, the palette's
    /// colours in turn, then again dashed, then dotted).
    pub look: Option<Look>,
}

/// A curve's colour (an index into [`PALETTE`], cycling) and line pattern, for families of
/// curves: colour by one parameter, pattern by another.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Look {
    /// Index into [`PALETTE`].
    pub colour: usize,
    /// Line pattern.
    pub dash: Dash,
}

/// A line pattern.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dash {
    /// Unbroken.
    Solid,
    /// Long dashes.
    Dashed,
    /// Short dots.
    Dotted,
}

impl Look {
    /// The look of the `slot`-th curve of a panel when none is given.
    fn of_slot(slot: usize) -> Self {
        let round = slot / PALETTE.len();
        Self {
            colour: slot,
            dash: [Dash::Solid, Dash::Dashed, Dash::Dotted][round.min(2)],
        }
    }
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
    let width = 650 * panels.len().max(1) as u32;
    render(path, (width, 560), |root| {
        draw_panels(root, &panels, (1, panels.len().max(1)), None)
    })
}

/// `panels` in a grid of `layout` (rows, columns), each with the rotor `sketch` drawn along its
/// x axis when given.
fn draw_panels<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    panels: &[Panel],
    layout: (usize, usize),
    sketch: Option<&RotorSketch>,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(plot_err)?;
    let areas = root.split_evenly(layout);
    for (area, panel) in areas.iter().zip(panels) {
        let pts = || panel.curves.iter().flat_map(|c| c.points.iter());
        let (mut xlo, mut xhi) =
            pts().fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.0), b.max(p.0)));
        let (mut lo, mut hi) =
            pts().fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.1), b.max(p.1)));
        if let Some(s) = sketch {
            // room for the rotor drawn along y = 0: the shaft's ends, disks and bearings
            let reach = 0.2 * (hi - lo).max(hi.abs()).max(lo.abs());
            (lo, hi) = (lo.min(-reach), hi.max(reach));
            (xlo, xhi) = (
                xlo.min(0.0) - 0.03 * s.length_m,
                xhi.max(s.length_m) + 0.03 * s.length_m,
            );
        }
        if !(xlo.is_finite() && xhi.is_finite() && lo.is_finite() && hi.is_finite()) {
            return Err(Error::plot(format!(
                "panel '{}' has no finite data",
                panel.title
            )));
        }
        // curves that coincide to within a pixel (v and w of an isotropic rotor, the two
        // bearings of a symmetric one) are drawn once, with one legend entry naming them all:
        // "a = b" when equal, "a ≈ b" when apart by less than 1e-3 of the panel's height
        let span = (hi - lo).abs().max(1e-300);
        let gap = |a: &Profile, b: &Profile| -> Option<f64> {
            (a.markers == b.markers
                && a.points.len() == b.points.len()
                && a.points.iter().zip(&b.points).all(|(p, q)| p.0 == q.0))
            .then(|| {
                a.points
                    .iter()
                    .zip(&b.points)
                    .map(|(p, q)| (p.1 - q.1).abs())
                    .fold(0.0, f64::max)
            })
            .filter(|g| *g <= 1e-3 * span)
        };
        let mut shown: Vec<(usize, String)> = Vec::new();
        for (i, c) in panel.curves.iter().enumerate() {
            let twin = shown
                .iter_mut()
                .find_map(|(k, label)| gap(&panel.curves[*k], c).map(|g| (label, g)));
            match twin {
                Some((label, g)) => {
                    label.push_str(if g == 0.0 { " = " } else { " ≈ " });
                    label.push_str(&c.label);
                }
                None => shown.push((i, c.label.clone())),
            }
        }
        let pad = 0.05 * (hi - lo).max(1e-12 * hi.abs().max(1.0));
        // room above the data for the legend (about 0.045 of the height per entry), so that it
        // never covers a curve
        let sketched = sketch.map_or(0, RotorSketch::legend_entries);
        let entries = if shown.len() < 2 && sketched == 0 {
            0
        } else {
            shown.len() + sketched
        };
        let room = if entries == 0 {
            0.0
        } else {
            ((entries as f64 + 1.0) * 0.045).clamp(0.1, 0.5)
        };
        let top = hi + pad + (hi - lo + 2.0 * pad) * room / (1.0 - room);
        let xpad = if xhi > xlo { 0.0 } else { 1.0 };
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", 22))
            .margin(15)
            .margin_right(30)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d((xlo - xpad)..(xhi + xpad), (lo - pad)..top)
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc(panel.x_label.as_str())
            .y_desc(panel.y_label.as_str())
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&|v| tick(*v))
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 17))
            .draw()
            .map_err(plot_err)?;
        for (slot, (i, label)) in shown.iter().enumerate() {
            let c = &panel.curves[*i];
            let look = c.look.unwrap_or(Look::of_slot(slot));
            let color = pick(look.colour).to_rgba();
            if c.markers {
                chart
                    .draw_series(
                        c.points
                            .iter()
                            .map(|p| Circle::new(*p, 4, color.stroke_width(2))),
                    )
                    .map_err(plot_err)?
                    .label(label.clone())
                    .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.stroke_width(2)));
            } else if look.dash == Dash::Solid {
                chart
                    .draw_series(LineSeries::new(c.points.clone(), color.stroke_width(2)))
                    .map_err(plot_err)?
                    .label(label.clone())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                    });
            } else {
                let (dash, gap) = if look.dash == Dash::Dashed {
                    (8, 5)
                } else {
                    (2, 4)
                };
                chart
                    .draw_series(DashedLineSeries::new(
                        c.points.clone(),
                        dash,
                        gap,
                        color.stroke_width(2),
                    ))
                    .map_err(plot_err)?
                    .label(label.clone())
                    .legend(move |(x, y)| {
                        let d = dash;
                        let g = gap;
                        EmptyElement::at((x, y))
                            + PathElement::new(vec![(0, 0), (d, 0)], color.stroke_width(2))
                            + PathElement::new(
                                vec![(d + g, 0), (2 * d + g, 0)],
                                color.stroke_width(2),
                            )
                    });
            }
        }
        if let Some(sketch) = sketch {
            shapes::draw_sketch(&mut chart, sketch, hi - lo + 2.0 * pad)?;
        }
        if shown.len() < 2 && sketch.is_none() {
            // one curve: the title and axes say what it is
            continue;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .position(emptiest_corner(panel, (xlo, xhi), (lo - pad, top)))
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

#[cfg(test)]
mod tests {
    use super::tick;

    #[test]
    fn ticks_are_short_and_never_minus_zero() {
        for (v, t) in [
            (5000.0, "5000"),
            (0.25, "0.25"),
            (-3.0, "-3"),
            (0.30000000000000004, "0.3"),
            (-1.735e-18, "0"),
            (-0.0, "0"),
            (1.5e-6, "1.5e-6"),
            (2.0e7, "2e7"),
            (12000.0, "12000"),
        ] {
            assert_eq!(tick(v), t, "{v}");
        }
    }
}
