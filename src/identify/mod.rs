//! Crack identification from measured natural frequencies: one open crack (position and depth)
//! fitted by weighted least squares over the eigen-model.
//!
//! Residuals are relative frequency shifts, $r_i = (\omega_i(p)/\omega_{i,0} - \tilde\omega_i/\tilde\omega_{i,0})/\sigma_i$,
//! with the measured baseline $\tilde\omega_{i,0}$ when given, else the model's healthy
//! frequencies (then the ratio also absorbs the model's error in E and ρ only partly, see
//! docs/physics.md §7), and $\sigma_i$ the measurement's relative standard deviation propagated
//! to the ratio. The cost has several minima (on a symmetric rotor x and L − x fit equally), so:
//! 1. a global stage evaluates a crack map ([`crate::sweep`], all cores) on a position × depth
//!    grid and keeps its distinct local minima;
//! 2. a local stage refines each by a Levenberg–Marquardt iteration with the bounds kept exactly
//!    (steps projected onto 0 < x < 1, 0 ≤ α/R ≤ 0.95), Jacobian by central differences;
//! 3. the standard deviations come from $(J^TJ)^{-1}$ of the weighted residuals at the solution,
//!    and every other local solution whose $\chi^2$ exceeds the best by less than 5.99 (95 % for
//!    two parameters) is listed as an alternative.
//!
//! A lone open crack's orientation does not change the frequencies (docs/physics.md §4): it is
//! reported as not identifiable. Not built yet: two cracks, orientation of partly open cracks,
//! temperature as a confounder, spinning data, argmin as the optimisation framework.

pub mod measurement;

use serde::Serialize;

use crate::error::{Error, Result};
use crate::modal::{Solver, analyse};
use crate::model::ModelFile;
use crate::rotor::{CrackDefinition, Rotor};
use crate::sweep::{SweepGrid, crack_map};
pub use measurement::Measurements;

/// Which parameters the data determine.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Identifiable {
    /// Position along the shaft.
    pub position: bool,
    /// Depth ratio.
    pub depth_ratio: bool,
    /// Orientation (never, for one open crack from frequencies).
    pub orientation: bool,
}

/// One fitted crack.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CrackEstimate {
    /// Position, fraction of the shaft length.
    pub position: f64,
    /// Standard deviation of the position.
    pub position_std: f64,
    /// Depth ratio α/R.
    pub depth_ratio: f64,
    /// Standard deviation of the depth ratio.
    pub depth_ratio_std: f64,
    /// Orientation θ [deg] (None: not identifiable).
    pub orientation_deg: Option<f64>,
    /// Standard deviation of the orientation [deg] (None: not identifiable).
    pub orientation_deg_std: Option<f64>,
    /// What the data determine.
    pub identifiable: Identifiable,
}

/// Another solution that fits the data as well.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Alternative {
    /// The cracks of that solution.
    pub cracks: Vec<CrackEstimate>,
    /// RMS of its weighted residuals.
    pub residual_rms: f64,
}

/// The result of an identification.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Identification {
    /// Best estimate.
    pub cracks: Vec<CrackEstimate>,
    /// Other solutions the data cannot rule out (χ² within 5.99 of the best).
    pub alternatives: Vec<Alternative>,
    /// RMS of the weighted residuals of the best estimate (≈ 1 when the noise is as stated).
    pub residual_rms: f64,
    /// Measured cracked frequencies [Hz].
    pub measured_hz: Vec<f64>,
    /// Fitted model frequencies [Hz].
    pub fitted_hz: Vec<f64>,
    /// Eigen-solves of cracked rotors the fit needed.
    pub forward_solves: usize,
    /// Remarks (measurement warnings).
    pub warnings: Vec<String>,
    /// χ² of the global stage's grid (for a map of the cost; not serialised).
    #[serde(skip)]
    pub cost_map: CostMap,
}

/// χ² over the global grid: `chi2[j][i]` at (`positions[i]`, `depth_ratios[j]`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CostMap {
    /// Grid positions (fractions of the length).
    pub positions: Vec<f64>,
    /// Grid depth ratios.
    pub depth_ratios: Vec<f64>,
    /// χ² of the weighted residuals.
    pub chi2: Vec<Vec<f64>>,
}

/// Options of the fit.
#[derive(Debug, Clone, PartialEq)]
pub struct IdentifyOptions {
    /// Positions of the global grid.
    pub grid_positions: usize,
    /// Depths of the global grid.
    pub grid_depths: usize,
    /// Largest depth ratio searched.
    pub max_depth_ratio: f64,
}

impl Default for IdentifyOptions {
    fn default() -> Self {
        Self {
            grid_positions: 49,
            grid_depths: 12,
            max_depth_ratio: 0.95,
        }
    }
}

/// χ² difference within which another solution fits as well (95 %, two parameters).
const ALTERNATIVE_CHI2: f64 = 5.99;

struct Problem<'a> {
    file: &'a ModelFile,
    healthy_model_hz: Vec<f64>,
    /// measured ratios and their standard deviations
    target: Vec<f64>,
    sigma: Vec<f64>,
    solves: std::sync::atomic::AtomicUsize,
    max_depth: f64,
}

impl Problem<'_> {
    fn frequencies(&self, x: f64, depth: f64) -> Result<Vec<f64>> {
        let mut def = self.file.definition()?;
        def.cracks.push(CrackDefinition {
            position_m: x * def.length_m,
            depth_ratio: depth,
            orientation_rad: std::f64::consts::PI,
        });
        self.solves
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let r = analyse(&Rotor::new(def)?, 0.0, self.target.len(), Solver::Krylov)?;
        Ok(r.modes.iter().map(|m| m.frequency_hz).collect())
    }

    fn residuals_of(&self, f: &[f64]) -> Vec<f64> {
        f.iter()
            .zip(&self.healthy_model_hz)
            .zip(self.target.iter().zip(&self.sigma))
            .map(|((fi, f0), (t, s))| (fi / f0 - t) / s)
            .collect()
    }

    fn residuals(&self, p: [f64; 2]) -> Result<Vec<f64>> {
        Ok(self.residuals_of(&self.frequencies(p[0], p[1])?))
    }

    fn clamp(&self, p: [f64; 2]) -> [f64; 2] {
        [
            p[0].clamp(1e-4, 1.0 - 1e-4),
            p[1].clamp(0.0, self.max_depth),
        ]
    }

    /// Central-difference Jacobian (one-sided at a bound).
    fn jacobian(&self, p: [f64; 2], r0: &[f64]) -> Result<Vec<[f64; 2]>> {
        let mut j = vec![[0.0; 2]; r0.len()];
        for k in 0..2 {
            let h = 1e-5;
            let (mut lo, mut hi) = (p, p);
            lo[k] -= h;
            hi[k] += h;
            let (lo, hi) = (self.clamp(lo), self.clamp(hi));
            let span = hi[k] - lo[k];
            let rl = if lo == p {
                r0.to_vec()
            } else {
                self.residuals(lo)?
            };
            let rh = if hi == p {
                r0.to_vec()
            } else {
                self.residuals(hi)?
            };
            for i in 0..r0.len() {
                j[i][k] = (rh[i] - rl[i]) / span;
            }
        }
        Ok(j)
    }

    /// Bounded Levenberg–Marquardt from `start`: (parameters, χ², JᵀJ at the end).
    fn refine(&self, start: [f64; 2]) -> Result<([f64; 2], f64, [[f64; 2]; 2])> {
        let chi2 = |r: &[f64]| r.iter().map(|v| v * v).sum::<f64>();
        let mut p = self.clamp(start);
        let mut r = self.residuals(p)?;
        let mut cost = chi2(&r);
        let mut lambda = 1e-3;
        let mut jtj = [[0.0; 2]; 2];
        for _ in 0..60 {
            let j = self.jacobian(p, &r)?;
            jtj = [[0.0; 2]; 2];
            let mut jtr = [0.0; 2];
            for (row, ri) in j.iter().zip(&r) {
                for a in 0..2 {
                    jtr[a] += row[a] * ri;
                    for b in 0..2 {
                        jtj[a][b] += row[a] * row[b];
                    }
                }
            }
            let mut improved = false;
            for _ in 0..12 {
                let a = [
                    [jtj[0][0] * (1.0 + lambda), jtj[0][1]],
                    [jtj[1][0], jtj[1][1] * (1.0 + lambda)],
                ];
                let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
                if !(det.is_finite() && det.abs() > 0.0) {
                    lambda *= 10.0;
                    continue;
                }
                let d = [
                    -(a[1][1] * jtr[0] - a[0][1] * jtr[1]) / det,
                    -(a[0][0] * jtr[1] - a[1][0] * jtr[0]) / det,
                ];
                let trial = self.clamp([p[0] + d[0], p[1] + d[1]]);
                let rt = self.residuals(trial)?;
                let ct = chi2(&rt);
                if ct < cost {
                    let gain = cost - ct;
                    let step = (trial[0] - p[0]).abs().max((trial[1] - p[1]).abs());
                    p = trial;
                    r = rt;
                    cost = ct;
                    lambda = (lambda / 3.0).max(1e-12);
                    improved = true;
                    if gain <= 1e-14 * (1.0 + cost) || step < 1e-12 {
                        return Ok((p, cost, jtj));
                    }
                    break;
                }
                lambda *= 4.0;
            }
            if !improved {
                break;
            }
        }
        Ok((p, cost, jtj))
    }
}

fn estimate(p: [f64; 2], jtj: [[f64; 2]; 2]) -> CrackEstimate {
    let det = jtj[0][0] * jtj[1][1] - jtj[0][1] * jtj[1][0];
    let (sx, sd) = if det.is_finite() && det > 0.0 {
        ((jtj[1][1] / det).sqrt(), (jtj[0][0] / det).sqrt())
    } else {
        (f64::INFINITY, f64::INFINITY)
    };
    CrackEstimate {
        position: p[0],
        position_std: sx,
        depth_ratio: p[1],
        depth_ratio_std: sd,
        orientation_deg: None,
        orientation_deg_std: None,
        identifiable: Identifiable {
            // a position is meaningless without a crack, and a std beyond the shaft tells nothing
            position: sx.is_finite() && sx < 0.25 && p[1] > 2.0 * sd,
            depth_ratio: sd.is_finite() && sd < 0.5,
            orientation: false,
        },
    }
}

/// Fit one open crack to `measured` on the rotor of `file`.
pub fn identify_one_crack(
    file: &ModelFile,
    measured: &Measurements,
    options: &IdentifyOptions,
) -> Result<Identification> {
    let warnings = measured.validate(2)?;
    let n = measured.cracked_hz.len();
    let healthy_rotor = file.build()?;
    let healthy = analyse(&healthy_rotor, 0.0, n, Solver::Krylov)?;
    if healthy.modes.len() < n {
        return Err(Error::Unsolvable(format!(
            "the model has {} elastic modes, fewer than the {n} measured frequencies",
            healthy.modes.len()
        )));
    }
    let healthy_model_hz: Vec<f64> = healthy.modes.iter().map(|m| m.frequency_hz).collect();
    let s = measured.relative_std;
    let (target, sigma): (Vec<f64>, Vec<f64>) = match &measured.healthy_hz {
        Some(h) => measured
            .cracked_hz
            .iter()
            .zip(h)
            .map(|(c, h)| (c / h, c / h * s * 2f64.sqrt()))
            .unzip(),
        None => measured
            .cracked_hz
            .iter()
            .zip(&healthy_model_hz)
            .map(|(c, h)| (c / h, c / h * s))
            .unzip(),
    };
    let max_depth = options.max_depth_ratio.clamp(0.05, 0.95);
    let problem = Problem {
        file,
        healthy_model_hz,
        target,
        sigma,
        solves: std::sync::atomic::AtomicUsize::new(0),
        max_depth,
    };
    // global stage: the crack map on a grid
    let (nx, nd) = (options.grid_positions.max(3), options.grid_depths.max(2));
    let grid = SweepGrid {
        positions: (0..nx).map(|i| (i as f64 + 0.5) / nx as f64).collect(),
        depth_ratios: (0..nd)
            .map(|j| max_depth * (j as f64 + 1.0) / nd as f64)
            .collect(),
        orientations_deg: vec![180.0],
        temperature_rises_k: vec![file.material.temperature_rise_k.unwrap_or(0.0)],
        modes: n,
    };
    let map = crack_map(file, &grid, &|_| {})?;
    let cost: Vec<f64> = map
        .points
        .iter()
        .map(|p| {
            problem
                .residuals_of(&p.frequencies_hz)
                .iter()
                .map(|v| v * v)
                .sum()
        })
        .collect();
    // local minima of the grid (8 neighbours), best first
    let at = |i: usize, j: usize| cost[j * nx + i];
    let mut minima: Vec<(f64, usize, usize)> = Vec::new();
    for j in 0..nd {
        for i in 0..nx {
            let c = at(i, j);
            let mut lowest = true;
            for dj in -1i64..=1 {
                for di in -1i64..=1 {
                    let (ii, jj) = (i as i64 + di, j as i64 + dj);
                    if (di, dj) != (0, 0)
                        && ii >= 0
                        && jj >= 0
                        && (ii as usize) < nx
                        && (jj as usize) < nd
                        && at(ii as usize, jj as usize) < c
                    {
                        lowest = false;
                    }
                }
            }
            if lowest {
                minima.push((c, i, j));
            }
        }
    }
    minima.sort_by(|a, b| a.0.total_cmp(&b.0));
    minima.truncate(6);
    let mut solutions: Vec<([f64; 2], f64, [[f64; 2]; 2])> = Vec::new();
    for (_, i, j) in minima {
        let sol = problem.refine([grid.positions[i], grid.depth_ratios[j]])?;
        // the same minimum reached from two starts counts once
        if !solutions
            .iter()
            .any(|s| (s.0[0] - sol.0[0]).abs() < 1e-3 && (s.0[1] - sol.0[1]).abs() < 1e-3)
        {
            solutions.push(sol);
        }
    }
    solutions.sort_by(|a, b| a.1.total_cmp(&b.1));
    let Some(best) = solutions.first().copied() else {
        return Err(Error::Unsolvable("the search found no minimum".into()));
    };
    let rms = |chi2: f64| (chi2 / n as f64).sqrt();
    let alternatives = solutions[1..]
        .iter()
        .filter(|s| s.1 - best.1 <= ALTERNATIVE_CHI2)
        .map(|s| Alternative {
            cracks: vec![estimate(s.0, s.2)],
            residual_rms: rms(s.1),
        })
        .collect();
    let fitted_hz = problem.frequencies(best.0[0], best.0[1])?;
    let forward_solves =
        problem.solves.load(std::sync::atomic::Ordering::Relaxed) + map.points.len();
    Ok(Identification {
        cracks: vec![estimate(best.0, best.2)],
        alternatives,
        residual_rms: rms(best.1),
        measured_hz: measured.cracked_hz.clone(),
        fitted_hz,
        forward_solves,
        warnings,
        cost_map: CostMap {
            chi2: (0..nd)
                .map(|j| (0..nx).map(|i| cost[j * nx + i]).collect())
                .collect(),
            positions: grid.positions,
            depth_ratios: grid.depth_ratios,
        },
    })
}
