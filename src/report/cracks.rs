//! Cracks: the crack map (frequency ratio over crack position × depth, one map per mode) and
//! the identification (misfit map with the estimates and their standard deviations, measured
//! against fitted frequencies).

use plotly::common::{
    ColorBar, ColorScale, ColorScalePalette, ErrorData, ErrorType, Line, Marker, MarkerSymbol,
    Mode, Title,
};
use plotly::layout::{Axis, Layout, Legend};
use plotly::{Bar, HeatMap, Plot, Scatter};

use super::{Figure, Section, Table, cell, colour};
use crate::analysis::identify::{CrackEstimate, Identification};
use crate::analysis::sweep::{CrackMap, SweepGrid};
use crate::error::Result;

/// The section "Crack map": for each of the first `max_modes` modes, the ratio of its frequency
/// with one crack to the healthy rotor's, over the grid's positions and depths (first
/// orientation and temperature rise of the grid).
pub fn map_section(map: &CrackMap, grid: &SweepGrid, max_modes: usize) -> Result<Section> {
    let (nx, ny) = (grid.positions.len(), grid.depth_ratios.len());
    let modes = grid.modes.min(max_modes);
    let mut figures = Vec::new();
    for m in 0..modes {
        let z: Vec<Vec<f64>> = (0..ny)
            .map(|j| (0..nx).map(|i| map.points[j * nx + i].ratios[m]).collect())
            .collect();
        let sub = crate::plot::subscript(m + 1);
        let mut plot = Plot::new();
        plot.add_trace(
            HeatMap::new(grid.positions.clone(), grid.depth_ratios.clone(), z)
                .color_scale(ColorScale::Palette(ColorScalePalette::Viridis))
                .color_bar(ColorBar::new().title(Title::with_text(format!("ω{sub}/ω{sub},healthy [-]"))))
                .hover_template(format!(
                    "x/L = %{{x:.3f}}, α/R = %{{y:.3f}}<br>ω{sub}/ω{sub},healthy = %{{z:.5f}}<extra></extra>"
                )),
        );
        plot.set_layout(
            Layout::new()
                .title(format!(
                    "Mode {}: frequency ratio with one crack (healthy {} Hz)",
                    m + 1,
                    cell(map.healthy_hz[0][m], 5)
                ))
                .x_axis(Axis::new().title("crack position x/L [-]"))
                .y_axis(Axis::new().title("crack depth α/R [-]")),
        );
        figures.push(Figure::from_plot(&plot, 420)?);
    }
    let mut paragraphs = vec![format!(
        "One crack at each of {nx} × {ny} grid points (position × depth), orientation {}°, temperature rise {} K: \
         the ratio of each mode's frequency to the healthy rotor's. Darker is a larger drop. Hover for values.",
        cell(grid.orientations_deg[0], 4),
        cell(grid.temperature_rises_k[0], 4)
    )];
    if grid.orientations_deg.len() > 1 || grid.temperature_rises_k.len() > 1 {
        paragraphs.push(
            "The grid has more orientations or temperature rises; the maps show the first of each."
                .into(),
        );
    }
    Ok(Section {
        anchor: "crack-map".into(),
        heading: "Crack map".into(),
        paragraphs,
        table: None,
        figures,
    })
}

fn estimate_row(what: &str, c: &CrackEstimate) -> Vec<String> {
    let pm = |ok: bool, v: f64, s: f64| {
        if ok {
            format!("{} ± {}", cell(v, 4), cell(s, 2))
        } else {
            "not identifiable".into()
        }
    };
    vec![
        what.into(),
        pm(c.identifiable.position, c.position, c.position_std),
        pm(c.identifiable.depth_ratio, c.depth_ratio, c.depth_ratio_std),
        match (c.orientation_deg, c.orientation_deg_std) {
            (Some(t), Some(s)) => format!("{} ± {}", cell(t, 4), cell(s, 2)),
            _ => "not fitted / not identifiable".into(),
        },
    ]
}

/// The section "Identification": misfit map, estimates, frequencies. `measured_std_hz`: the
/// standard deviation of each measured frequency, in the order of `id.measured_hz`.
pub fn identification_section(id: &Identification, measured_std_hz: &[f64]) -> Result<Section> {
    let c = &id.cost_map;
    let mut map = Plot::new();
    map.add_trace(
        HeatMap::new(
            c.positions.clone(),
            c.depth_ratios.clone(),
            c.chi2
                .iter()
                .map(|row| {
                    row.iter()
                        .map(|v| v.max(1e-300).log10())
                        .collect::<Vec<f64>>()
                })
                .collect::<Vec<_>>(),
        )
        .color_scale(ColorScale::Palette(ColorScalePalette::Viridis))
        .reverse_scale(true)
        .color_bar(ColorBar::new().title(Title::with_text("log10 χ² [-]")))
        .hover_template("x/L = %{x:.3f}, α/R = %{y:.3f}<br>log10 χ² = %{z:.2f}<extra></extra>"),
    );
    let marks = |cracks: &[&CrackEstimate], name: &str, symbol: MarkerSymbol, k: usize| {
        Scatter::new(
            cracks.iter().map(|c| c.position).collect(),
            cracks.iter().map(|c| c.depth_ratio).collect(),
        )
        .mode(Mode::Markers)
        .name(name)
        .marker(
            Marker::new()
                .symbol(symbol)
                .size(13)
                .color(colour(k))
                .line(Line::new().color(colour(7)).width(1.0)),
        )
        .error_x(
            ErrorData::new(ErrorType::Data)
                .array(cracks.iter().map(|c| c.position_std).collect())
                .color(colour(7)),
        )
        .error_y(
            ErrorData::new(ErrorType::Data)
                .array(cracks.iter().map(|c| c.depth_ratio_std).collect())
                .color(colour(7)),
        )
        .hover_template(format!(
            "{name}<br>x/L = %{{x:.4f}}, α/R = %{{y:.4f}}<extra></extra>"
        ))
    };
    let best: Vec<&CrackEstimate> = id.cracks.iter().collect();
    if !best.is_empty() {
        map.add_trace(marks(&best, "estimate (± 1 std)", MarkerSymbol::Star, 4));
    }
    let alternatives: Vec<&CrackEstimate> = id
        .alternatives
        .iter()
        .flat_map(|a| a.cracks.iter())
        .collect();
    if !alternatives.is_empty() {
        map.add_trace(marks(
            &alternatives,
            "alternatives",
            MarkerSymbol::Diamond,
            5,
        ));
    }
    map.set_layout(
        Layout::new()
            .title("Misfit of one crack at each grid point, with the estimate")
            .x_axis(Axis::new().title("crack position x/L [-]"))
            .y_axis(Axis::new().title("crack depth α/R [-]"))
            .legend(
                Legend::new()
                    .orientation(plotly::common::Orientation::Horizontal)
                    .y(-0.2),
            ),
    );
    // the fit's residuals in standard deviations: what the estimate leaves unexplained
    let k: Vec<String> = (1..=id.measured_hz.len())
        .map(|i| format!("f{}", crate::plot::subscript(i)))
        .collect();
    let residual: Vec<f64> = id
        .measured_hz
        .iter()
        .zip(&id.fitted_hz)
        .enumerate()
        .map(|(i, (m, f))| {
            (f - m)
                / measured_std_hz
                    .get(i)
                    .copied()
                    .filter(|s| *s > 0.0)
                    .unwrap_or(f64::NAN)
        })
        .collect();
    let text: Vec<String> = id
        .measured_hz
        .iter()
        .zip(&id.fitted_hz)
        .map(|(m, f)| format!("measured {} Hz, fitted {} Hz", cell(*m, 7), cell(*f, 7)))
        .collect();
    let mut freqs = Plot::new();
    freqs.add_trace(
        Bar::new(k, residual)
            .name("fitted − measured")
            .marker(Marker::new().color(colour(0)))
            .hover_text_array(text)
            .hover_template(
                "%{x}: %{hovertext}<br>fitted − measured = %{y:.3g} std<extra></extra>",
            ),
    );
    freqs.set_layout(
        Layout::new()
            .title("Residuals of the fit: fitted − measured frequency, in standard deviations")
            .x_axis(Axis::new().title("measured frequency"))
            .y_axis(Axis::new().title("residual [std]")),
    );
    let mut rows: Vec<Vec<String>> = id
        .cracks
        .iter()
        .enumerate()
        .map(|(i, c)| estimate_row(&format!("crack {}", i + 1), c))
        .collect();
    for (a, alt) in id.alternatives.iter().enumerate() {
        for c in &alt.cracks {
            rows.push(estimate_row(
                &format!("alternative {} (RMS {})", a + 1, cell(alt.residual_rms, 3)),
                c,
            ));
        }
    }
    let mut paragraphs = vec![if id.cracks.is_empty() {
        format!(
            "No crack: the healthy model explains the {} measured frequencies best (residual RMS {}).",
            id.measured_hz.len(),
            cell(id.residual_rms, 3)
        )
    } else {
        format!(
            "{} crack(s) fitted to {} measured frequencies with {} eigen-solves; residual RMS {} (≈ 1 when the \
             noise is as stated). Error bars are one standard deviation.",
            id.cracks.len(),
            id.measured_hz.len(),
            id.forward_solves,
            cell(id.residual_rms, 3)
        )
    }];
    if let (Some(t), Some(s)) = (id.temperature_rise_k, id.temperature_rise_k_std) {
        paragraphs.push(format!(
            "Temperature rise: {} ± {} K.",
            cell(t, 4),
            cell(s, 2)
        ));
    }
    paragraphs.extend(id.warnings.iter().map(|w| format!("Warning: {w}")));
    Ok(Section {
        anchor: "identification".into(),
        heading: "Identification".into(),
        paragraphs,
        table: (!rows.is_empty()).then(|| Table {
            header: vec![
                "".into(),
                "position x/L".into(),
                "depth α/R".into(),
                "orientation θ [deg]".into(),
            ],
            rows,
        }),
        figures: vec![
            Figure::from_plot(&map, 480)?,
            Figure::from_plot(&freqs, 360)?,
        ],
    })
}
