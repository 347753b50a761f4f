//! Mode shapes, animated: the deflected shaft of each mode in both planes over one period of
//! its whirl, with the disks, bearings and cracks marked on the axis.

use faer::c64;
use plotly::common::{DashType, Line, Marker, MarkerSymbol, Mode};
use plotly::layout::{Axis, Layout, Legend};
use plotly::{Plot, Scatter};
use serde_json::json;

use super::{Figure, RPM_PER_RAD_S, Section, Table, cell, colour, grey};
use crate::analysis::modal::{ModalResult, Plane, Whirl};
use crate::error::Result;
use crate::model::rotor::Rotor;

/// Phases of one animation period.
const FRAMES: usize = 24;

/// Deflection of DOF `dof` (0 = v, 1 = w) along the shaft at phase `phase` of the whirl:
/// Re(φ e^{i·phase}).
fn at_phase(shape: &[c64], dof: usize, phase: f64) -> Vec<f64> {
    let (s, c) = phase.sin_cos();
    shape
        .chunks_exact(4)
        .map(|d| d[dof].re * c - d[dof].im * s)
        .collect()
}

/// How a mode moves, in words: "forward whirl", "backward whirl", "planar, V plane",
/// "planar at 30°", "planar (one of a repeated pair)".
pub fn describe(m: &crate::analysis::modal::Mode) -> String {
    match (m.whirl, m.plane) {
        (Whirl::Forward, _) => "forward whirl".into(),
        (Whirl::Backward, _) => "backward whirl".into(),
        (_, Some(Plane::V)) => "planar, V plane".into(),
        (_, Some(Plane::H)) => "planar, H plane".into(),
        (_, Some(Plane::Inclined)) => {
            format!("planar at {:.0}°", m.polarisation_deg.unwrap_or(f64::NAN))
        }
        _ => "planar (one of a repeated pair)".into(),
    }
}

/// One figure per mode (at most `max_figures`) and the modal table.
pub fn section(rotor: &Rotor, result: &ModalResult, max_figures: usize) -> Result<Section> {
    let x = &rotor.nodes_m;
    let def = &rotor.definition;
    let mut figures = Vec::new();
    for (i, m) in result.modes.iter().enumerate().take(max_figures) {
        let scale = m
            .shape
            .chunks_exact(4)
            .map(|d| d[0].norm().max(d[1].norm()))
            .fold(0.0f64, f64::max)
            .max(1e-300);
        let shape: Vec<c64> = m.shape.iter().map(|z| z / scale).collect();
        let mut plot = Plot::new();
        for (dof, name) in [(0, "v (along Y)"), (1, "w (along Z)")] {
            plot.add_trace(
                Scatter::new(x.clone(), at_phase(&shape, dof, 0.0))
                    .mode(Mode::LinesMarkers)
                    .name(name)
                    .line(Line::new().color(colour(dof)).width(2.5))
                    .marker(Marker::new().size(4).color(colour(dof)))
                    .hover_template(format!(
                        "{name}<br>x = %{{x:.4f}} m: %{{y:.3f}}<extra></extra>"
                    )),
            );
        }
        for (dof, name) in [(0, "|v| envelope"), (1, "|w| envelope")] {
            let amp: Vec<f64> = shape.chunks_exact(4).map(|d| d[dof].norm()).collect();
            let both: Vec<Option<f64>> = amp
                .iter()
                .map(|a| Some(*a))
                .chain(std::iter::once(None))
                .chain(amp.iter().map(|a| Some(-a)))
                .collect();
            let xs: Vec<Option<f64>> = x
                .iter()
                .map(|v| Some(*v))
                .chain(std::iter::once(None))
                .chain(x.iter().map(|v| Some(*v)))
                .collect();
            plot.add_trace(
                Scatter::new(xs, both)
                    .mode(Mode::Lines)
                    .name(name)
                    .line(
                        Line::new()
                            .color(colour(dof))
                            .width(1.0)
                            .dash(DashType::Dot),
                    )
                    .hover_info(plotly::common::HoverInfo::Skip),
            );
        }
        let parts: [(&str, Vec<f64>, MarkerSymbol, plotly::color::Rgb); 3] = [
            (
                "disks",
                rotor.disk_nodes.iter().map(|&n| x[n]).collect(),
                MarkerSymbol::Square,
                colour(0),
            ),
            (
                "bearings",
                rotor.bearing_nodes.iter().map(|&n| x[n]).collect(),
                MarkerSymbol::TriangleUp,
                colour(7),
            ),
            (
                "cracks",
                def.cracks.iter().map(|c| c.position_m).collect(),
                MarkerSymbol::X,
                colour(1),
            ),
        ];
        for (name, xs, symbol, c) in parts {
            if xs.is_empty() {
                continue;
            }
            let n = xs.len();
            plot.add_trace(
                Scatter::new(xs, vec![0.0; n])
                    .mode(Mode::Markers)
                    .name(name)
                    .marker(Marker::new().symbol(symbol).size(12).color(c))
                    .hover_template(format!("{name}: x = %{{x:.4f}} m<extra></extra>")),
            );
        }
        plot.add_trace(
            Scatter::new(vec![0.0, def.length_m], vec![0.0, 0.0])
                .mode(Mode::Lines)
                .name("shaft axis")
                .show_legend(false)
                .line(Line::new().color(grey()).width(1.0))
                .hover_info(plotly::common::HoverInfo::Skip),
        );
        let speed_note = if result.speed_rad_s > 0.0 {
            format!(" at {} rpm", cell(result.speed_rad_s * RPM_PER_RAD_S, 5))
        } else {
            String::new()
        };
        plot.set_layout(
            Layout::new()
                .title(format!(
                    "Mode {}: {} Hz, {}, log dec {}{speed_note}",
                    i + 1,
                    cell(m.frequency_hz, 5),
                    describe(m),
                    cell(m.log_dec, 3)
                ))
                .x_axis(Axis::new().title("axial position x [m]"))
                .y_axis(
                    Axis::new()
                        .title("deflection [-] (largest translation 1)")
                        .range(vec![-1.15, 1.15]),
                )
                .legend(Legend::new().x(1.02).y(1.0)),
        );
        let mut figure = Figure::from_plot(&plot, 460)?;
        let frames: Vec<_> = (0..FRAMES)
            .map(|k| {
                let phase = std::f64::consts::TAU * k as f64 / FRAMES as f64;
                json!({
                    "name": k.to_string(),
                    "traces": [0, 1],
                    "data": [{"y": at_phase(&shape, 0, phase)}, {"y": at_phase(&shape, 1, phase)}],
                })
            })
            .collect();
        figure.document["frames"] = json!(frames);
        let step = json!({"frame": {"duration": 60, "redraw": false}, "transition": {"duration": 0}, "mode": "immediate"});
        figure.set_layout(
            "updatemenus",
            json!([{
                "type": "buttons", "showactive": false, "x": 0.0, "y": -0.3, "xanchor": "left",
                "direction": "left",
                "buttons": [
                    {"label": "▶ play", "method": "animate",
                     "args": [null, {"frame": {"duration": 60, "redraw": false}, "transition": {"duration": 0}, "fromcurrent": true, "mode": "immediate"}]},
                    {"label": "❚❚ pause", "method": "animate", "args": [[null], step]},
                ],
            }]),
        );
        figure.set_layout(
            "sliders",
            json!([{
                "x": 0.2, "len": 0.8, "y": -0.22, "currentvalue": {"prefix": "phase ", "suffix": "°"},
                "steps": (0..FRAMES).map(|k| json!({
                    "label": format!("{}", 360 * k / FRAMES),
                    "method": "animate",
                    "args": [[k.to_string()], step],
                })).collect::<Vec<_>>(),
            }]),
        );
        figure.set_layout("margin", json!({"b": 150}));
        figures.push(figure);
    }
    let rows = result
        .modes
        .iter()
        .enumerate()
        .map(|(i, m)| {
            vec![
                format!("{}", i + 1),
                cell(m.frequency_hz, 6),
                cell(m.log_dec, 3),
                cell(m.damping_ratio, 3),
                describe(m),
                // −1 backward … +1 forward; below 1e-6 it is round-off of a planar mode
                if m.whirl_index.abs() < 1e-6 {
                    "0".into()
                } else {
                    format!("{:.3}", m.whirl_index)
                },
            ]
        })
        .collect();
    let mut paragraphs = vec![format!(
        "{} modes at {} rpm. Each figure shows a mode's deflected shaft in both planes; press play (or drag the \
         phase slider) to follow one period of the whirl. Dotted lines are the envelopes |v| and |w|.",
        result.modes.len(),
        cell(result.speed_rad_s * RPM_PER_RAD_S, 5)
    )];
    if result.modes.len() > max_figures {
        paragraphs.push(format!(
            "Shapes are drawn for the first {max_figures} modes."
        ));
    }
    paragraphs.extend(result.warnings.iter().map(|w| format!("Warning: {w}")));
    Ok(Section {
        anchor: "modes".into(),
        heading: "Modes and mode shapes".into(),
        paragraphs,
        table: Some(Table {
            header: vec![
                "mode".into(),
                "frequency [Hz]".into(),
                "log dec [-]".into(),
                "damping ratio [-]".into(),
                "whirl".into(),
                "whirl index [-]".into(),
            ],
            rows,
        }),
        figures,
    })
}
