//! The Campbell diagram (whirl frequencies against speed, excitation orders, crossings by order
//! and whirl) and the stability chart (log decrement against speed), with values on hover.

use plotly::common::{DashType, Line, Marker, MarkerSymbol, Mode};
use plotly::layout::{Axis, Layout, Legend, Shape, ShapeLine, ShapeType};
use plotly::{Plot, Scatter};

use super::{Figure, RPM_PER_RAD_S, Section, Table, cell, colour, grey};
use crate::analysis::campbell::Campbell;
use crate::analysis::modal::Whirl;
use crate::error::Result;
use crate::plot::order_name;

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

fn whirl_word(w: Whirl) -> &'static str {
    match w {
        Whirl::Forward => "forward",
        Whirl::Backward => "backward",
        Whirl::None => "planar",
    }
}

/// Dash of the excitation line of the `k`-th order, so that 1X, 2X, 3X are told apart in print.
fn order_dash(k: usize) -> DashType {
    [
        DashType::Solid,
        DashType::Dash,
        DashType::Dot,
        DashType::DashDot,
        DashType::LongDash,
    ][k % 5]
        .clone()
}

/// The section "Campbell diagram and stability": two figures and the crossings as a table.
pub fn section(result: &Campbell, orders: &[f64]) -> Result<Section> {
    let rpm: Vec<f64> = result
        .speeds_rad_s
        .iter()
        .map(|s| s * RPM_PER_RAD_S)
        .collect();
    let (x_min, x_max) = (rpm[0], rpm[rpm.len() - 1]);
    let f_max = result
        .modes
        .iter()
        .flat_map(|m| m.frequency_rad_s.iter())
        .fold(0.0f64, |a, &b| a.max(b))
        / TWO_PI;
    let mut campbell = Plot::new();
    for (i, m) in result.modes.iter().enumerate() {
        let hz: Vec<f64> = m.frequency_rad_s.iter().map(|w| w / TWO_PI).collect();
        let text: Vec<String> = (0..rpm.len())
            .map(|k| {
                format!(
                    "{} whirl, log dec {}",
                    whirl_word(m.whirl[k]),
                    cell(m.log_dec[k], 3)
                )
            })
            .collect();
        let colours: Vec<_> = m
            .whirl
            .iter()
            .map(|w| match w {
                Whirl::Forward => colour(0),
                Whirl::Backward => colour(1),
                Whirl::None => grey(),
            })
            .collect();
        campbell.add_trace(
            Scatter::new(rpm.clone(), hz)
                .mode(Mode::LinesMarkers)
                .name(format!("mode {}", i + 1))
                .line(Line::new().color(colour(i + 2)).width(1.5))
                .marker(Marker::new().size(5).color_array(colours))
                .text_array(text)
                .hover_template(format!(
                    "mode {}<br>%{{x:.0f}} rpm: %{{y:.3f}} Hz<br>%{{text}}<extra></extra>",
                    i + 1
                )),
        );
    }
    for (k, &order) in orders.iter().enumerate() {
        // the line ω = rΩ up to the top of the frequency axis
        let top_rpm = (1.1 * f_max * 60.0 / order.max(1e-12)).min(x_max);
        campbell.add_trace(
            Scatter::new(
                vec![x_min, top_rpm],
                vec![x_min / 60.0 * order, top_rpm / 60.0 * order],
            )
            .mode(Mode::Lines)
            .name(format!("{} excitation", order_name(order)))
            .line(Line::new().color(colour(7)).width(1.2).dash(order_dash(k)))
            .hover_template(format!(
                "{}: %{{y:.2f}} Hz at %{{x:.0f}} rpm<extra></extra>",
                order_name(order)
            )),
        );
    }
    // crossings grouped by (order, whirl), so the legend names what each marker is
    for (k, &order) in orders.iter().enumerate() {
        for whirl in [Whirl::Forward, Whirl::Backward, Whirl::None] {
            let hits: Vec<_> = result
                .crossings
                .iter()
                .filter(|c| c.order == order && c.whirl == whirl)
                .collect();
            if hits.is_empty() {
                continue;
            }
            let critical = whirl != Whirl::Backward && (order - 1.0).abs() < 1e-12;
            let name = if critical {
                format!(
                    "critical speeds ({}, {})",
                    order_name(order),
                    whirl_word(whirl)
                )
            } else {
                format!("{} crossings, {}", order_name(order), whirl_word(whirl))
            };
            let xs: Vec<f64> = hits.iter().map(|c| c.speed_rad_s * RPM_PER_RAD_S).collect();
            let ys: Vec<f64> = xs.iter().map(|x| x / 60.0 * order).collect();
            let text: Vec<String> = hits
                .iter()
                .map(|c| {
                    format!(
                        "mode {} ({} whirl) × {}",
                        c.mode + 1,
                        whirl_word(c.whirl),
                        order_name(order)
                    )
                })
                .collect();
            campbell.add_trace(
                Scatter::new(xs, ys)
                    .mode(Mode::Markers)
                    .name(name)
                    .marker(
                        Marker::new()
                            .size(if critical { 12 } else { 9 })
                            .symbol(if critical {
                                MarkerSymbol::Diamond
                            } else {
                                MarkerSymbol::CircleOpen
                            })
                            .color(if whirl == Whirl::Backward {
                                colour(1)
                            } else {
                                colour(k + 4)
                            })
                            .line(plotly::common::Line::new().color(colour(7)).width(1.0)),
                    )
                    .text_array(text)
                    .hover_template("%{text}<br>at %{x:.1f} rpm, %{y:.2f} Hz<extra></extra>"),
            );
        }
    }
    campbell.set_layout(
        Layout::new()
            .title(
                "Campbell diagram (markers: blue forward, vermillion backward, grey planar whirl)",
            )
            .x_axis(
                Axis::new()
                    .title("spin speed [rpm]")
                    .range(vec![x_min, x_max]),
            )
            .y_axis(
                Axis::new()
                    .title("whirl frequency [Hz]")
                    .range(vec![0.0, 1.1 * f_max.max(1e-9)]),
            )
            .legend(Legend::new().x(1.02).y(1.0))
            .hover_mode(plotly::layout::HoverMode::Closest),
    );

    let mut stability = Plot::new();
    for (i, m) in result.modes.iter().enumerate() {
        stability.add_trace(
            Scatter::new(rpm.clone(), m.log_dec.clone())
                .mode(Mode::Lines)
                .name(format!("mode {}", i + 1))
                .line(Line::new().color(colour(i + 2)).width(1.5))
                .hover_template(format!(
                    "mode {}<br>%{{x:.0f}} rpm: log dec %{{y:.4g}}<extra></extra>",
                    i + 1
                )),
        );
    }
    let mut shapes = vec![
        Shape::new()
            .shape_type(ShapeType::Line)
            .x_ref("paper")
            .x0(0.0)
            .x1(1.0)
            .y0(0.0)
            .y1(0.0)
            .line(ShapeLine::new().color(colour(7)).width(1.0)),
    ];
    if let Some(s) = result.stability_threshold_rad_s {
        shapes.push(
            Shape::new()
                .shape_type(ShapeType::Line)
                .y_ref("paper")
                .x0(s * RPM_PER_RAD_S)
                .x1(s * RPM_PER_RAD_S)
                .y0(0.0)
                .y1(1.0)
                .line(
                    ShapeLine::new()
                        .color(colour(1))
                        .width(2.0)
                        .dash(DashType::Dash),
                ),
        );
    }
    stability.set_layout(
        Layout::new()
            .title("Stability: log decrement of each mode (below 0: the mode grows)")
            .x_axis(
                Axis::new()
                    .title("spin speed [rpm]")
                    .range(vec![x_min, x_max]),
            )
            .y_axis(Axis::new().title("log decrement [-]"))
            .legend(Legend::new().x(1.02).y(1.0))
            .shapes(shapes)
            .hover_mode(plotly::layout::HoverMode::Closest),
    );

    let rows = result
        .crossings
        .iter()
        .map(|c| {
            vec![
                format!("mode {}", c.mode + 1),
                whirl_word(c.whirl).into(),
                order_name(c.order),
                cell(c.speed_rad_s * RPM_PER_RAD_S, 5),
                if c.whirl != Whirl::Backward && (c.order - 1.0).abs() < 1e-12 {
                    "critical speed".into()
                } else {
                    "".into()
                },
            ]
        })
        .collect();
    let stability_text = match result.stability_threshold_rad_s {
        Some(s) if result.unstable_at_start => format!(
            "Already unstable at the first speed, {} rpm (dashed line).",
            cell(s * RPM_PER_RAD_S, 5)
        ),
        Some(s) => format!(
            "Stability threshold: {} rpm (dashed line), where a log decrement first falls below zero.",
            cell(s * RPM_PER_RAD_S, 5)
        ),
        None => "No log decrement falls below zero in the speed range: stable throughout.".into(),
    };
    let mut paragraphs = vec![
        format!(
            "{} modes tracked over {} speeds from {} to {} rpm. Crossings with the excitation orders {} are listed \
             below; critical speeds are 1X crossings of modes that do not whirl backward.",
            result.modes.len(),
            rpm.len(),
            cell(x_min, 5),
            cell(x_max, 5),
            orders
                .iter()
                .map(|&o| order_name(o))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        stability_text,
    ];
    paragraphs.extend(result.warnings.iter().map(|w| format!("Warning: {w}")));
    Ok(Section {
        anchor: "campbell".into(),
        heading: "Campbell diagram and stability".into(),
        paragraphs,
        table: (!result.crossings.is_empty()).then(|| Table {
            header: vec![
                "mode".into(),
                "whirl".into(),
                "order".into(),
                "speed [rpm]".into(),
                "".into(),
            ],
            rows,
        }),
        figures: vec![
            Figure::from_plot(&campbell, 560)?,
            Figure::from_plot(&stability, 380)?,
        ],
    })
}
