//! Crack maps: the lowest natural frequencies of the rotor at rest with one added crack, over a
//! grid of crack positions, depths, orientations and temperature rises, as ratios to the rotor
//! without that crack at the same temperature. These are the frequency-contour maps of
//! crack-identification work (a measured shift of each mode is a contour in position × depth;
//! the crack sits where the contours of several modes meet).
//!
//! Grid points are independent: they are solved on all cores (rayon), and the result does not
//! depend on the number of threads (each point is computed alone, in the same way).

use rayon::prelude::*;
use serde::Serialize;

use crate::analysis::modal::{Solver, analyse};
use crate::analysis::{Progress, no_progress};
use crate::error::{Error, Result};
use crate::model::definition::CrackDefinition;
use crate::model::rotor::Rotor;

/// The grid of a crack map.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepGrid {
    /// Crack positions as fractions of the shaft length, strictly inside (0, 1).
    pub positions: Vec<f64>,
    /// Depth ratios α/R in [0, 0.95].
    pub depth_ratios: Vec<f64>,
    /// Orientations θ \[deg\] (180: fully open).
    pub orientations_deg: Vec<f64>,
    /// Uniform temperature rises \[K\] (graded shafts; `[0]` otherwise).
    pub temperature_rises_k: Vec<f64>,
    /// Lowest modes to report.
    pub modes: usize,
}

/// One grid point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepPoint {
    /// Crack position (fraction of the length).
    pub position: f64,
    /// α/R.
    pub depth_ratio: f64,
    /// θ \[deg\].
    pub orientation_deg: f64,
    /// Temperature rise \[K\].
    pub temperature_rise_k: f64,
    /// Natural frequencies \[Hz\], lowest first.
    pub frequencies_hz: Vec<f64>,
    /// The same over the frequencies without the crack at this temperature.
    pub ratios: Vec<f64>,
}

/// A computed map.
#[derive(Debug, Clone, Serialize)]
pub struct CrackMap {
    /// Frequencies without the added crack \[Hz\], one list per temperature rise (grid order).
    pub healthy_hz: Vec<Vec<f64>>,
    /// Points, with the position varying fastest, then depth, orientation and temperature.
    pub points: Vec<SweepPoint>,
}

fn lowest(rotor: &Rotor, modes: usize) -> Result<Vec<f64>> {
    let r = analyse(rotor, 0.0, modes, Solver::Krylov)?;
    if r.modes.len() < modes {
        return Err(Error::unsolvable(format!(
            "the rotor has {} elastic modes, fewer than the {modes} asked for",
            r.modes.len()
        )));
    }
    Ok(r.modes.iter().map(|m| m.frequency_hz).collect())
}

/// The crack map of `rotor` (its own cracks stay in both the cracked and the reference rotor).
pub fn run(rotor: &Rotor, grid: &SweepGrid) -> Result<CrackMap> {
    run_with_progress(rotor, grid, &no_progress)
}

/// [`run`], reporting (points done, points planned) from any thread.
pub fn run_with_progress(rotor: &Rotor, grid: &SweepGrid, progress: Progress) -> Result<CrackMap> {
    let base = &rotor.definition;
    if grid.modes == 0 {
        return Err(Error::invalid("modes", 0, "ask for at least one mode"));
    }
    for (name, list) in [
        ("crack position", &grid.positions),
        ("depth ratio", &grid.depth_ratios),
        ("orientation", &grid.orientations_deg),
        ("temperature rise", &grid.temperature_rises_k),
    ] {
        if list.is_empty() {
            return Err(Error::invalid(
                name,
                "an empty list",
                "give at least one value",
            ));
        }
    }
    let points = [
        &grid.positions,
        &grid.depth_ratios,
        &grid.orientations_deg,
        &grid.temperature_rises_k,
    ]
    .iter()
    .map(|l| l.len() as f64)
    .product::<f64>();
    // per point: the job, its frequencies and ratios
    crate::memory::check(
        "grid",
        format!("{points} points"),
        "the crack map",
        points * (64.0 + 24.0 * grid.modes as f64),
    )?;
    let healthy_hz = grid
        .temperature_rises_k
        .par_iter()
        .map(|&t| lowest(&Rotor::new(base.at_temperature_rise(t)?)?, grid.modes))
        .collect::<Result<Vec<_>>>()?;
    let mut jobs = Vec::new();
    for (ti, &t) in grid.temperature_rises_k.iter().enumerate() {
        for &o in &grid.orientations_deg {
            for &d in &grid.depth_ratios {
                for &x in &grid.positions {
                    jobs.push((ti, t, o, d, x));
                }
            }
        }
    }
    let done = std::sync::atomic::AtomicUsize::new(0);
    let points = jobs
        .par_iter()
        .map(|&(ti, t, o, d, x)| {
            let mut def = base.at_temperature_rise(t)?;
            def.cracks.push(CrackDefinition {
                position_m: x * def.length_m,
                depth_ratio: d,
                orientation_rad: o.to_radians(),
            });
            let f = lowest(&Rotor::new(def)?, grid.modes)?;
            progress(
                done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1,
                jobs.len(),
            );
            Ok(SweepPoint {
                position: x,
                depth_ratio: d,
                orientation_deg: o,
                temperature_rise_k: t,
                ratios: f.iter().zip(&healthy_hz[ti]).map(|(a, b)| a / b).collect(),
                frequencies_hz: f,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(CrackMap { healthy_hz, points })
}
