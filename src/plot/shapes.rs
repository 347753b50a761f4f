//! Mode shapes: the deflected shaft of each mode in both planes, with the rotor (shaft axis,
//! disks, bearings, cracks) drawn along it.

use std::path::Path;

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::panels::draw_panels;
use super::{PALETTE, Panel, plot_err, render};
use crate::error::Result;

/// Where the rotor's parts sit along the shaft \[m\], for drawing.
#[derive(Debug, Clone, Default)]
pub struct RotorSketch {
    /// Shaft length \[m\].
    pub length_m: f64,
    /// Disk positions \[m\].
    pub disks_m: Vec<f64>,
    /// Bearing positions \[m\].
    pub bearings_m: Vec<f64>,
    /// Crack positions \[m\].
    pub cracks_m: Vec<f64>,
}

impl RotorSketch {
    /// Legend entries the sketch adds (disk, bearing, crack: those present).
    pub(super) fn legend_entries(&self) -> usize {
        [&self.disks_m, &self.bearings_m, &self.cracks_m]
            .iter()
            .filter(|v| !v.is_empty())
            .count()
    }
}

/// One panel per mode (two columns), each with the rotor drawn along its axis, as PNG or SVG by
/// the extension of `path`.
pub fn mode_shapes(panels: Vec<Panel>, sketch: &RotorSketch, path: &Path) -> Result<()> {
    let columns = panels.len().clamp(1, 2);
    let rows = panels.len().div_ceil(columns).max(1);
    render(path, (650 * columns as u32, 430 * rows as u32), |root| {
        draw_panels(root, &panels, (rows, columns), Some(sketch))
    })
}

/// The shaft axis (grey), disks (grey bars), bearings (triangles below the axis) and cracks
/// (vermillion crosses) on a panel whose data span `span` vertically.
pub(super) fn draw_sketch<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    sketch: &RotorSketch,
    span: f64,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let grey = RGBColor(120, 120, 120);
    let h = 0.12 * span;
    let w = 0.008 * sketch.length_m;
    chart
        .draw_series(LineSeries::new(
            vec![(0.0, 0.0), (sketch.length_m, 0.0)],
            grey.stroke_width(1),
        ))
        .map_err(plot_err)?;
    if !sketch.disks_m.is_empty() {
        chart
            .draw_series(
                sketch
                    .disks_m
                    .iter()
                    .map(|&x| Rectangle::new([(x - w, -h), (x + w, h)], grey.mix(0.55).filled())),
            )
            .map_err(plot_err)?
            .label("disk")
            .legend(move |(x, y)| Rectangle::new([(x + 6, y - 7), (x + 12, y + 7)], grey.filled()));
    }
    if !sketch.bearings_m.is_empty() {
        chart
            .draw_series(
                sketch
                    .bearings_m
                    .iter()
                    .map(|&x| TriangleMarker::new((x, -0.6 * h), 8, BLACK.filled())),
            )
            .map_err(plot_err)?
            .label("bearing")
            .legend(|(x, y)| TriangleMarker::new((x + 10, y), 7, BLACK.filled()));
    }
    if !sketch.cracks_m.is_empty() {
        let red = PALETTE[1];
        chart
            .draw_series(
                sketch
                    .cracks_m
                    .iter()
                    .map(|&x| Cross::new((x, 0.0), 7, red.stroke_width(3))),
            )
            .map_err(plot_err)?
            .label("crack")
            .legend(move |(x, y)| Cross::new((x + 10, y), 6, red.stroke_width(3)));
    }
    Ok(())
}
