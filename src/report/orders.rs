//! Order tracks on a page: Bode plots of every sensor's orders and the polar plot of the first
//! sensor, with the values on hover.

use plotly::common::{DashType, Line, Mode};
use plotly::layout::{Axis, AxisType, GridPattern, Layout, LayoutGrid, Legend};
use plotly::{Plot, Scatter};

use super::{Figure, Section, colour};
use crate::analysis::order_tracks::{Direction, OrderTracks, PHASE_CONVENTION};
use crate::analysis::unbalance::unwrap_phase_deg;
use crate::error::Result;

/// The section "Order tracks" of `tracks` (orders up to `max_order`): a Bode figure (amplitude
/// in µm on a log scale, unwrapped phase; colour by order, v solid, w dashed, one legend group
/// per sensor) and a polar figure of the first sensor's v.
pub fn section(tracks: &OrderTracks, max_order: u32, heading: &str) -> Result<Section> {
    let orders: Vec<u32> = tracks
        .orders()
        .into_iter()
        .filter(|k| *k <= max_order)
        .collect();
    let mut bode = Plot::new();
    let mut polar = Plot::new();
    for (s, sensor) in tracks.sensors.iter().enumerate() {
        for (slot, &k) in orders.iter().enumerate() {
            for direction in [Direction::V, Direction::W] {
                let series = tracks.series(&sensor.name, direction, k);
                if series.is_empty() {
                    continue;
                }
                let rpm: Vec<f64> = series.iter().map(|p| p.0).collect();
                let amplitude_um: Vec<f64> = series.iter().map(|p| p.1.norm() * 1e6).collect();
                let mut phase: Vec<f64> = series.iter().map(|p| p.1.arg().to_degrees()).collect();
                unwrap_phase_deg(&mut phase);
                let label = format!("{} {k}X {}", sensor.name, direction.name());
                let line = Line::new()
                    .color(colour(slot))
                    .width(if s == 0 { 2.0 } else { 1.2 })
                    .dash(match direction {
                        Direction::V => DashType::Solid,
                        Direction::W => DashType::Dash,
                    });
                bode.add_trace(
                    Scatter::new(rpm.clone(), amplitude_um)
                        .mode(Mode::Lines)
                        .name(label.clone())
                        .legend_group(sensor.name.clone())
                        .visible(if s == 0 {
                            plotly::common::Visible::True
                        } else {
                            plotly::common::Visible::LegendOnly
                        })
                        .line(line.clone())
                        .hover_template(format!(
                            "{label}<br>%{{x:.0f}} rpm: %{{y:.4g}} µm<extra></extra>"
                        )),
                );
                bode.add_trace(
                    Scatter::new(rpm.clone(), phase)
                        .mode(Mode::Lines)
                        .name(label.clone())
                        .legend_group(sensor.name.clone())
                        .show_legend(false)
                        .visible(if s == 0 {
                            plotly::common::Visible::True
                        } else {
                            plotly::common::Visible::LegendOnly
                        })
                        .line(line.clone())
                        .x_axis("x2")
                        .y_axis("y2")
                        .hover_template(format!(
                            "{label}<br>%{{x:.0f}} rpm: phase %{{y:.1f}}°<extra></extra>"
                        )),
                );
                if s == 0 && direction == Direction::V {
                    let text: Vec<String> = rpm.iter().map(|r| format!("{r:.0} rpm")).collect();
                    polar.add_trace(
                        Scatter::new(
                            series.iter().map(|p| p.1.re * 1e6).collect(),
                            series.iter().map(|p| p.1.im * 1e6).collect(),
                        )
                        .mode(Mode::Lines)
                        .name(label.clone())
                        .text_array(text)
                        .line(line)
                        .hover_template(format!(
                            "{label}<br>%{{text}}: (%{{x:.4g}}, %{{y:.4g}}) µm<extra></extra>"
                        )),
                    );
                }
            }
        }
    }
    bode.set_layout(
        Layout::new()
            .title(heading)
            .grid(
                LayoutGrid::new()
                    .rows(2)
                    .columns(1)
                    .pattern(GridPattern::Independent),
            )
            .x_axis(Axis::new().title("spin speed [rpm]").matches("x2"))
            .y_axis(
                Axis::new()
                    .title("amplitude [µm] (0-pk)")
                    .type_(AxisType::Log),
            )
            .x_axis2(Axis::new().title("spin speed [rpm]"))
            .y_axis2(Axis::new().title("phase [deg] (unwrapped)"))
            .legend(Legend::new().x(1.02).y(1.0))
            .hover_mode(plotly::layout::HoverMode::Closest),
    );
    let first = tracks.sensors.first().map_or("", |s| s.name.as_str());
    polar.set_layout(
        Layout::new()
            .title(format!("Polar plot of {first} v"))
            .x_axis(Axis::new().title("A cos(phase) [µm]"))
            .y_axis(
                Axis::new()
                    .title("A sin(phase) [µm]")
                    .scale_anchor("x")
                    .scale_ratio(1.0),
            )
            .hover_mode(plotly::layout::HoverMode::Closest),
    );
    let speeds: Vec<f64> = tracks.points.iter().map(|p| p.speed_rpm).collect();
    let lo = speeds.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = speeds.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let mut paragraphs = vec![
        format!(
            "{}: orders up to {max_order}X at {} sensor(s) from {lo:.0} to {hi:.0} rpm. The first sensor is \
             shown; click a legend entry to show another (v solid, w dashed, colour by order).",
            tracks.source,
            tracks.sensors.len()
        ),
        format!("Convention: {PHASE_CONVENTION}."),
    ];
    let unstable: Vec<String> = tracks
        .stability
        .iter()
        .filter(|f| !f.stable)
        .map(|f| format!("{:.0}", f.speed_rpm))
        .collect();
    if !tracks.stability.is_empty() {
        paragraphs.push(if unstable.is_empty() {
            "Hill's method: the periodic solution is stable at every speed checked.".into()
        } else {
            format!(
                "Hill's method: the periodic solution is unstable (parametric instability) at {} rpm.",
                unstable.join(", ")
            )
        });
    }
    Ok(Section {
        anchor: "orders".into(),
        heading: heading.into(),
        paragraphs,
        table: None,
        figures: vec![
            Figure::from_plot(&bode, 640)?,
            Figure::from_plot(&polar, 560)?,
        ],
    })
}
