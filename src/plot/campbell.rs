//! The Campbell diagram: whirl frequencies against speed, excitation orders and critical
//! speeds.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::*;
use crate::analysis::campbell::Campbell;
use crate::analysis::modal::Whirl;
use crate::error::Result;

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
