//! The rotor as built: shaft segments (outer and bore radius, cones and layers), mesh nodes,
//! disks, bearings and cracks, each with its values on hover.

use plotly::common::{Fill, Line, Marker, MarkerSymbol, Mode};
use plotly::layout::{Axis, Layout, Legend};
use plotly::{Plot, Scatter};

use super::{Figure, Section, Table, cell, colour, grey};
use crate::error::Result;
use crate::model::geometry::segment_starts;
use crate::model::rotor::Rotor;

/// Outline of a tube between `x0` and `x1` with radii (outer, inner) at both ends, upper half
/// then lower half, as one closed path (a `None` gap between the halves).
fn tube_outline(
    x: [f64; 2],
    outer: [f64; 2],
    inner: [f64; 2],
) -> (Vec<Option<f64>>, Vec<Option<f64>>) {
    let mut xs = Vec::new();
    let mut ys = Vec::new();
    for sign in [1.0, -1.0] {
        for (px, py) in [
            (x[0], inner[0]),
            (x[1], inner[1]),
            (x[1], outer[1]),
            (x[0], outer[0]),
            (x[0], inner[0]),
        ] {
            xs.push(Some(px));
            ys.push(Some(sign * py));
        }
        xs.push(None);
        ys.push(None);
    }
    (xs, ys)
}

/// Radius of the uniform solid disk with the mass and polar inertia of `d` (I_p = m r²/2) \[m\];
/// a rigid disk carries no diameter of its own.
fn equivalent_disk_radius_m(d: &crate::element::disk::Disk) -> f64 {
    if d.mass_kg > 0.0 {
        (2.0 * d.polar_inertia_kg_m2 / d.mass_kg).sqrt()
    } else {
        0.0
    }
}

/// The section "The rotor": a drawing (radii exaggerated) and a table of its parts.
pub fn section(rotor: &Rotor, model_label: &str) -> Result<Section> {
    let mut plot = Plot::new();
    let starts = segment_starts(&rotor.shaft);
    let mut r_max: f64 = 0.0;
    for (k, s) in rotor.shaft.iter().enumerate() {
        let x = [starts[k], starts[k + 1]];
        let tubes = std::iter::once(&s.body).chain(s.layers.iter());
        for (layer, t) in tubes.enumerate() {
            let outer = [t.outer_diameter_m[0] / 2.0, t.outer_diameter_m[1] / 2.0];
            let inner = [t.inner_diameter_m[0] / 2.0, t.inner_diameter_m[1] / 2.0];
            r_max = r_max.max(outer[0]).max(outer[1]);
            let (xs, ys) = tube_outline(x, outer, inner);
            let what = if layer == 0 {
                format!("segment {}", k + 1)
            } else {
                format!("segment {} layer {layer}", k + 1)
            };
            let hover = format!(
                "{what}<br>x {:.4}–{:.4} m, {} element(s)<br>outer Ø {:.4}–{:.4} m<br>bore Ø {:.4}–{:.4} m",
                x[0],
                x[1],
                s.elements,
                t.outer_diameter_m[0],
                t.outer_diameter_m[1],
                t.inner_diameter_m[0],
                t.inner_diameter_m[1]
            );
            plot.add_trace(
                Scatter::new(xs, ys)
                    .mode(Mode::Lines)
                    .fill(Fill::ToSelf)
                    .fill_color(if layer == 0 {
                        "rgba(120,120,120,0.35)"
                    } else {
                        "rgba(0,158,115,0.35)"
                    })
                    .line(Line::new().color(grey()).width(1.0))
                    .name("shaft")
                    .legend_group("shaft")
                    .show_legend(k == 0 && layer == 0)
                    .hover_on(plotly::common::HoverOn::Fills)
                    .hover_info(plotly::common::HoverInfo::Text)
                    .text(hover),
            );
        }
    }
    let r_max = r_max.max(1e-6);
    let x = &rotor.nodes_m;
    plot.add_trace(
        Scatter::new(x.clone(), vec![0.0; x.len()])
            .mode(Mode::Markers)
            .marker(
                Marker::new()
                    .symbol(MarkerSymbol::LineNSOpen)
                    .size(8)
                    .color(grey()),
            )
            .name("mesh nodes")
            .text_array((0..x.len()).map(|n| format!("node {n}")).collect())
            .hover_template("%{text}<br>x = %{x:.4f} m<extra></extra>"),
    );
    let def = &rotor.definition;
    if !def.disks.is_empty() {
        // drawn at the radius of the equivalent solid disk, at least twice the shaft's
        for (k, ((_, d), &node)) in def.disks.iter().zip(&rotor.disk_nodes).enumerate() {
            let xd = x[node];
            let r = equivalent_disk_radius_m(d).max(2.0 * r_max);
            let w = 0.006 * def.length_m;
            let label = format!(
                "disk {} at node {node}, x = {xd:.4} m<br>m = {} kg, I_p = {} kg m², I_d = {} kg m²",
                k + 1,
                cell(d.mass_kg, 4),
                cell(d.polar_inertia_kg_m2, 4),
                cell(d.diametral_inertia_kg_m2, 4)
            );
            plot.add_trace(
                Scatter::new(
                    vec![xd - w, xd + w, xd + w, xd - w, xd - w],
                    vec![-r, -r, r, r, -r],
                )
                .mode(Mode::Lines)
                .fill(Fill::ToSelf)
                .fill_color("rgba(0,114,178,0.45)")
                .line(Line::new().color(colour(0)).width(1.0))
                .name("disks")
                .legend_group("disks")
                .show_legend(k == 0)
                .hover_on(plotly::common::HoverOn::Fills)
                .hover_info(plotly::common::HoverInfo::Text)
                .text(label),
            );
        }
    }
    if !def.bearings.is_empty() {
        let mut text = Vec::new();
        let mut xs = Vec::new();
        for (k, ((_, b), &node)) in def.bearings.iter().zip(&rotor.bearing_nodes).enumerate() {
            let c = &b.coefficients[0];
            let speed = b
                .speeds_rad_s
                .first()
                .map(|s| {
                    format!(
                        " (at {:.0} rpm, table of {})",
                        s * super::RPM_PER_RAD_S,
                        b.speeds_rad_s.len()
                    )
                })
                .unwrap_or_default();
            text.push(format!(
                "bearing {} at node {node}, x = {:.4} m{speed}<br>k_vv = {} N/m, k_ww = {} N/m<br>c_vv = {} N s/m, c_ww = {} N s/m",
                k + 1,
                x[node],
                cell(c.stiffness_n_m[(0, 0)], 4),
                cell(c.stiffness_n_m[(1, 1)], 4),
                cell(c.damping_ns_m[(0, 0)], 4),
                cell(c.damping_ns_m[(1, 1)], 4)
            ));
            xs.push(x[node]);
        }
        plot.add_trace(
            Scatter::new(xs.clone(), vec![-1.25 * r_max; xs.len()])
                .mode(Mode::Markers)
                .marker(
                    Marker::new()
                        .symbol(MarkerSymbol::TriangleUp)
                        .size(16)
                        .color(colour(7)),
                )
                .name("bearings")
                .text_array(text)
                .hover_template("%{text}<extra></extra>"),
        );
    }
    if !rotor.cracks.is_empty() {
        let (mut xs, mut ys, mut text) = (Vec::new(), Vec::new(), Vec::new());
        for (k, c) in rotor.cracks.iter().enumerate() {
            let d = &c.definition;
            let label = format!(
                "crack {} at x = {:.4} m (x/L = {:.4})<br>depth α/R = {:.3}, orientation θ = {:.1}°<br>in element {}",
                k + 1,
                d.position_m,
                d.position_m / def.length_m,
                d.depth_ratio,
                d.orientation_rad.to_degrees(),
                c.element + 1
            );
            // the crack from the surface to its front, at depth α = (α/R)·R below the top
            for y in [c.radius_m, c.radius_m * (1.0 - d.depth_ratio)] {
                xs.push(Some(d.position_m));
                ys.push(Some(y));
                text.push(label.clone());
            }
            xs.push(None);
            ys.push(None);
            text.push(String::new());
        }
        plot.add_trace(
            Scatter::new(xs, ys)
                .mode(Mode::LinesMarkers)
                .line(Line::new().color(colour(1)).width(4.0))
                .marker(Marker::new().size(6).color(colour(1)))
                .name("cracks")
                .text_array(text)
                .hover_template("%{text}<extra></extra>"),
        );
    }
    let disk_r = def
        .disks
        .iter()
        .map(|(_, d)| equivalent_disk_radius_m(d))
        .fold(2.0 * r_max, f64::max);
    plot.set_layout(
        Layout::new()
            .title(format!("Rotor: {model_label}"))
            .x_axis(Axis::new().title("axial position x [m]").zero_line(false))
            .y_axis(
                Axis::new()
                    .title("radius [m] (not to the axial scale)")
                    .range(vec![-1.25 * disk_r, 1.25 * disk_r]),
            )
            .legend(
                Legend::new()
                    .orientation(plotly::common::Orientation::Horizontal)
                    .y(-0.25),
            )
            .hover_mode(plotly::layout::HoverMode::Closest),
    );
    let mut rows = vec![
        vec!["length".into(), format!("{} m", cell(def.length_m, 6))],
        vec!["shaft segments".into(), rotor.shaft.len().to_string()],
        vec![
            "elements / nodes / free DOFs".into(),
            format!(
                "{} / {} / {}",
                rotor.element_count(),
                rotor.node_count(),
                rotor.dof_count()
            ),
        ],
        vec!["disks".into(), def.disks.len().to_string()],
        vec!["bearings".into(), def.bearings.len().to_string()],
    ];
    for (k, c) in rotor.cracks.iter().enumerate() {
        let d = &c.definition;
        rows.push(vec![
            format!("crack {}", k + 1),
            format!(
                "x/L = {:.4}, α/R = {:.3}, θ = {:.1}°",
                d.position_m / def.length_m,
                d.depth_ratio,
                d.orientation_rad.to_degrees()
            ),
        ]);
    }
    Ok(Section {
        anchor: "rotor".into(),
        heading: "The rotor".into(),
        paragraphs: vec![
            "Shaft segments in grey (layers in green), disks in blue, bearings as triangles, cracks in vermillion \
             from the surface to the crack front. Radii are drawn on their own scale; a disk is drawn at the radius \
             of a uniform solid disk with its mass and polar inertia. Hover a part for its values."
                .into(),
        ],
        table: Some(Table {
            header: vec!["".into(), "value".into()],
            rows,
        }),
        figures: vec![Figure::from_plot(&plot, 420)?],
    })
}
