//! Forced response: the unbalance Bode plot (amplitude and phase against speed at every station)
//! and a time response (signals, orbit, spectrum with the running-speed orders).

use plotly::common::{DashType, Line, Mode};
use plotly::layout::{Axis, AxisType, GridPattern, Layout, LayoutGrid, Legend};
use plotly::{Plot, Scatter};

use super::{Figure, RPM_PER_RAD_S, Section, cell, colour};
use crate::analysis::unbalance::{UnbalanceResponse, unwrap_phase_deg};
use crate::error::Result;
use crate::signal::amplitude_spectrum;

/// The section "Unbalance response": amplitude (log scale) of v and w at every station and the
/// unwrapped phase of each, over the speed grid. `at` names where the unbalance sits.
pub fn unbalance_section(
    result: &UnbalanceResponse,
    amount_kg_m: f64,
    at: &str,
) -> Result<Section> {
    let rpm: Vec<f64> = result
        .speeds_rad_s
        .iter()
        .map(|s| s * RPM_PER_RAD_S)
        .collect();
    let mut plot = Plot::new();
    for (k, station) in result.stations.iter().enumerate() {
        for (which, name) in [(0usize, "v"), (1, "w")] {
            let pick = |r: &crate::analysis::unbalance::StationResponse| {
                if which == 0 { r.v } else { r.w }
            };
            let amplitude_um: Vec<f64> = result
                .response
                .iter()
                .map(|row| pick(&row[k]).amplitude * 1e6)
                .collect();
            let mut phase: Vec<f64> = result
                .response
                .iter()
                .map(|row| pick(&row[k]).phase_deg)
                .collect();
            unwrap_phase_deg(&mut phase);
            let label = format!("{} {name}", station.name);
            let line = Line::new().color(colour(k)).width(1.8).dash(if which == 0 {
                DashType::Solid
            } else {
                DashType::Dash
            });
            plot.add_trace(
                Scatter::new(rpm.clone(), amplitude_um)
                    .mode(Mode::Lines)
                    .name(label.clone())
                    .legend_group(label.clone())
                    .line(line.clone())
                    .hover_template(format!(
                        "{label}<br>%{{x:.0f}} rpm: %{{y:.4g}} µm<extra></extra>"
                    )),
            );
            plot.add_trace(
                Scatter::new(rpm.clone(), phase)
                    .mode(Mode::Lines)
                    .name(label.clone())
                    .legend_group(label.clone())
                    .show_legend(false)
                    .line(line)
                    .x_axis("x2")
                    .y_axis("y2")
                    .hover_template(format!(
                        "{label}<br>%{{x:.0f}} rpm: phase %{{y:.1f}}°<extra></extra>"
                    )),
            );
        }
    }
    plot.set_layout(
        Layout::new()
            .title(format!(
                "Unbalance response: {} kg·m at {at}",
                cell(amount_kg_m, 4)
            ))
            .grid(
                LayoutGrid::new()
                    .rows(2)
                    .columns(1)
                    .pattern(GridPattern::Independent),
            )
            .x_axis(Axis::new().title("spin speed [rpm]").matches("x2"))
            .y_axis(Axis::new().title("amplitude [µm]").type_(AxisType::Log))
            .x_axis2(Axis::new().title("spin speed [rpm]"))
            .y_axis2(Axis::new().title("phase [deg] (unwrapped)"))
            .legend(Legend::new().x(1.02).y(1.0))
            .hover_mode(plotly::layout::HoverMode::Closest),
    );
    let mut paragraphs = vec![format!(
        "Steady response to {} kg·m of unbalance at {at} over {} speeds from {} to {} rpm, at every disk and \
         bearing (v solid, w dashed); v(t) = A cos(Ωt + φ). Click a legend entry to hide a curve.",
        cell(amount_kg_m, 4),
        rpm.len(),
        cell(rpm[0], 5),
        cell(rpm[rpm.len() - 1], 5)
    )];
    paragraphs.extend(result.warnings.iter().map(|w| format!("Warning: {w}")));
    Ok(Section {
        anchor: "unbalance".into(),
        heading: "Unbalance response".into(),
        paragraphs,
        table: None,
        figures: vec![Figure::from_plot(&plot, 640)?],
    })
}

/// A recorded time response at one station, for [`time_section`].
#[derive(Debug, Clone)]
pub struct TimeSignals<'a> {
    /// Station name (`disk1`, …).
    pub station: &'a str,
    /// Sample interval \[s\].
    pub sample_interval_s: f64,
    /// Displacement along Y \[m\].
    pub v_m: &'a [f64],
    /// Displacement along Z \[m\].
    pub w_m: &'a [f64],
    /// Constant running speed \[rpm\] (orders marked on the spectrum), if any.
    pub speed_rpm: Option<f64>,
    /// Free decay after a tap (whole record analysed) rather than a run (second half).
    pub tap: bool,
}

/// The section "Time response": signals, orbit and spectrum.
pub fn time_section(s: &TimeSignals) -> Result<Section> {
    let n = s.v_m.len();
    let dt = s.sample_interval_s;
    let t: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
    let um = |x: &[f64]| x.iter().map(|v| v * 1e6).collect::<Vec<_>>();
    let mut signals = Plot::new();
    for (k, (name, x)) in [("v (Y)", s.v_m), ("w (Z)", s.w_m)].into_iter().enumerate() {
        signals.add_trace(
            Scatter::new(t.clone(), um(x))
                .mode(Mode::Lines)
                .name(name)
                .line(Line::new().color(colour(k)).width(1.2))
                .hover_template(format!(
                    "{name}<br>t = %{{x:.4f}} s: %{{y:.4g}} µm<extra></extra>"
                )),
        );
    }
    signals.set_layout(
        Layout::new()
            .title(format!("Displacement at {}", s.station))
            .x_axis(Axis::new().title("time [s]"))
            .y_axis(Axis::new().title("displacement [µm]"))
            .legend(Legend::new().x(1.02).y(1.0)),
    );
    // a run's orbit and spectrum: the second half, after the start transient
    let from = if s.tap { 0 } else { n / 2 };
    let mut orbit = Plot::new();
    orbit.add_trace(
        Scatter::new(um(&s.w_m[from..]), um(&s.v_m[from..]))
            .mode(Mode::Lines)
            .name("orbit")
            .show_legend(false)
            .line(Line::new().color(colour(0)).width(1.2))
            .hover_template("w %{x:.4g} µm, v %{y:.4g} µm<extra></extra>"),
    );
    orbit.set_layout(
        Layout::new()
            .title(if s.tap {
                format!("Orbit at {} (whole decay)", s.station)
            } else {
                format!("Orbit at {} (second half of the run)", s.station)
            })
            .x_axis(Axis::new().title("w (Z) [µm]"))
            .y_axis(Axis::new().title("v (Y) [µm]").scale_anchor("x")),
    );
    let spectrum = amplitude_spectrum(&s.v_m[from..], dt)?;
    let top_hz = match s.speed_rpm {
        Some(rpm) if rpm > 0.0 => (4.0 * rpm / 60.0).max(50.0),
        _ => 0.5 / dt,
    }
    .min(0.5 / dt);
    let (f, a): (Vec<f64>, Vec<f64>) = spectrum
        .frequencies_hz
        .iter()
        .zip(&spectrum.amplitudes)
        .filter(|(f, _)| **f <= top_hz)
        .map(|(f, a)| (*f, a.max(1e-30) * 1e6))
        .unzip();
    let mut spec = Plot::new();
    let (lo, hi) = a
        .iter()
        .fold((f64::MAX, f64::MIN), |(l, h), v| (l.min(*v), h.max(*v)));
    spec.add_trace(
        Scatter::new(f, a)
            .mode(Mode::Lines)
            .name("v amplitude")
            .line(Line::new().color(colour(0)).width(1.2))
            .hover_template("%{x:.2f} Hz: %{y:.4g} µm<extra></extra>"),
    );
    if let Some(rpm) = s.speed_rpm.filter(|r| *r > 0.0) {
        for k in 1..=3 {
            let fk = k as f64 * rpm / 60.0;
            spec.add_trace(
                Scatter::new(vec![fk, fk], vec![lo.max(1e-30), hi.max(1e-30)])
                    .mode(Mode::Lines)
                    .name(format!("{k}X = {} Hz", cell(fk, 4)))
                    .line(
                        Line::new()
                            .color(colour(k + 1))
                            .width(1.0)
                            .dash(DashType::Dash),
                    )
                    .hover_template(format!("{k}X: %{{x:.2f}} Hz<extra></extra>")),
            );
        }
    }
    spec.set_layout(
        Layout::new()
            .title(if s.tap {
                "Spectrum of v (whole decay)".to_string()
            } else {
                "Spectrum of v (second half), orders of the running speed dashed".to_string()
            })
            .x_axis(Axis::new().title("frequency [Hz]"))
            .y_axis(Axis::new().title("amplitude [µm]").type_(AxisType::Log))
            .legend(Legend::new().x(1.02).y(1.0)),
    );
    Ok(Section {
        anchor: "time".into(),
        heading: "Time response".into(),
        paragraphs: vec![format!(
            "{n} samples every {} s at {}{}.",
            cell(dt, 4),
            s.station,
            match s.speed_rpm {
                Some(r) => format!(", constant speed {} rpm", cell(r, 5)),
                None => String::new(),
            }
        )],
        table: None,
        figures: vec![
            Figure::from_plot(&signals, 380)?,
            Figure::from_plot(&orbit, 480)?,
            Figure::from_plot(&spec, 380)?,
        ],
    })
}
