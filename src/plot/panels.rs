//! Line plots in panels: curves with their looks (colour, dash, markers), legends placed in
//! the emptiest corner.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::*;
use crate::error::Result;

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
pub(super) fn draw_panels<DB: DrawingBackend>(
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
