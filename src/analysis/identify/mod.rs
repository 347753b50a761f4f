//! Crack identification from measured natural frequencies: one or two cracks (position, depth
//! and, on request, orientation) and optionally an unknown uniform temperature rise, fitted by
//! weighted least squares over the eigen-model ([`forward`]), with honest uncertainty.
//!
//! 1. **Global stage**: the one-crack cost χ²(x, α/R) on a position × depth grid (all cores);
//!    its distinct local minima are the starts. With orientation fitted, each start is tried at
//!    seven orientations; with two cracks, the best one-crack solutions are combined with a
//!    second crack started on a coarse grid.
//! 2. **Local stage**: a bounded Levenberg–Marquardt ([`lm`], an argmin solver) from every start,
//!    on all cores, with Jacobians from eigenvalue sensitivities.
//! 3. **Uncertainty**: the covariance $(J^TJ)^{-1}$ of the weighted residuals at the solution;
//!    a parameter with no information (a zero column, e.g. the orientation of an open crack on an
//!    isotropic rotor) or with a standard deviation as wide as its range is reported as not
//!    identifiable, without a value. Every other local solution whose χ² exceeds the best by
//!    less than the 95 % quantile of χ² with as many degrees of freedom as unknowns is listed in
//!    `alternatives` (the mirror position on a symmetric rotor, a depth–orientation trade-off).
//!    Two cracks closer than one shaft diameter are outside the model (it treats cracks as
//!    non-interacting) and are not reported.
//! 4. **How many cracks** (`CrackCount::Auto`): 0, 1 and 2 cracks are fitted and the one with
//!    the lowest Bayesian information criterion χ² + k ln n (k unknowns, n frequencies) is
//!    reported; a healthy rotor is reported with no crack.
//!
//! What standstill frequencies cannot tell: the orientation of a lone open crack (its compliance
//! turns with it; an isotropic rotor's frequencies do not change), the side of a symmetric rotor
//! the crack is on, and — at 0.1 % noise and eight frequencies — position better than about 1 %
//! of the length (docs/physics.md §7).

pub mod damage_map;
pub mod forward;
pub mod lm;
pub mod measurement;
pub mod orders;

use nalgebra::DMatrix;
use rayon::prelude::*;
use serde::Serialize;

use crate::analysis::{Progress, no_progress};
use crate::error::{Error, Result};
use crate::model::rotor::Rotor;
pub use damage_map::{DamageMap, DamageMapOptions, damage_map};
pub use forward::{Forward, Parameterisation};
pub use measurement::Measurements;

/// Which parameters the data determine.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Identifiable {
    /// Position along the shaft.
    pub position: bool,
    /// Depth ratio.
    pub depth_ratio: bool,
    /// Orientation.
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
    /// Orientation θ \[deg\] in [0, 360) (None: not identifiable).
    pub orientation_deg: Option<f64>,
    /// Standard deviation of the orientation \[deg\] (None: not identifiable).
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

/// One candidate number of cracks of the model selection.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelChoice {
    /// Number of cracks.
    pub cracks: usize,
    /// χ² of its best fit.
    pub chi2: f64,
    /// Bayesian information criterion χ² + k ln n.
    pub bic: f64,
}

/// The result of an identification.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Identification {
    /// Best estimate (empty: the data show no crack).
    pub cracks: Vec<CrackEstimate>,
    /// Other solutions the data cannot rule out.
    pub alternatives: Vec<Alternative>,
    /// Fitted uniform temperature rise \[K\] (with `fit_temperature`).
    pub temperature_rise_k: Option<f64>,
    /// Its standard deviation \[K\].
    pub temperature_rise_k_std: Option<f64>,
    /// RMS of the weighted residuals of the best estimate (≈ 1 when the noise is as stated).
    pub residual_rms: f64,
    /// Measured cracked frequencies \[Hz\] (peak order of the file).
    pub measured_hz: Vec<f64>,
    /// Fitted model frequencies \[Hz\].
    pub fitted_hz: Vec<f64>,
    /// Eigen-solves of cracked rotors the fit needed.
    pub forward_solves: usize,
    /// The candidates of the crack-count selection (`CrackCount::Auto`), else the one fitted.
    pub model_selection: Vec<ModelChoice>,
    /// Remarks (measurement warnings).
    pub warnings: Vec<String>,
    /// Places flagged by the damage map that started the local fits (position, equivalent
    /// depth ratio); empty when the map was not used or flagged nothing.
    pub map_starts: Vec<(f64, f64)>,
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

/// How many cracks to fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CrackCount {
    /// Exactly one.
    #[default]
    One,
    /// Exactly two.
    Two,
    /// 0, 1 or 2, chosen by the information criterion.
    Auto,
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
    /// Number of cracks.
    pub cracks: CrackCount,
    /// Fit each crack's orientation (else θ = 180°: fully open, reported not identifiable).
    pub fit_orientation: bool,
    /// Fit a uniform temperature rise with the cracks (graded shafts).
    pub fit_temperature: bool,
    /// With two cracks or `Auto`: start the local fits from the places the damage map
    /// ([`damage_map()`]) flags, instead of a fixed grid of second-crack positions (standstill
    /// peaks; without flagged places the grid is used).
    pub map_starts: bool,
}

impl Default for IdentifyOptions {
    fn default() -> Self {
        Self {
            grid_positions: 49,
            grid_depths: 12,
            max_depth_ratio: crate::crack::MAX_DEPTH_RATIO,
            cracks: CrackCount::One,
            fit_orientation: false,
            fit_temperature: false,
            map_starts: true,
        }
    }
}

/// Iterations of one local Levenberg–Marquardt fit. Starts come from the grid's minima, near a
/// solution, where LM converges quadratically; a fit still moving after 60 is crawling along a
/// bound or a flat valley, which another start covers, and is judged by its χ² as it stands.
const LOCAL_FIT_ITERATIONS: u64 = 60;

/// A position standard deviation at or beyond this fraction of the length says nothing: the
/// 3σ band would cover most of the shaft.
const POSITION_STD_UNINFORMATIVE: f64 = 0.25;

/// A position is meaningful only for a crack deeper than this many depth standard deviations
/// (a crack of depth ≈ 0 has no position).
const DEPTH_SIGMAS_FOR_A_POSITION: f64 = 2.0;

/// A depth-ratio standard deviation at or beyond this is as wide as the admissible range
/// (0 … 0.95): no information.
const DEPTH_STD_UNINFORMATIVE: f64 = 0.5;

/// An orientation standard deviation at or beyond this \[deg\] leaves the quadrant unknown
/// (± 45° spans a quarter turn): reported as not identifiable.
const ORIENTATION_STD_UNINFORMATIVE_DEG: f64 = 45.0;

/// Spacing of the orientation starts when the orientation is fitted \[deg\]: seven starts, 45°
/// to 315°, at least one in every quarter turn, so that the closed, open and both partly open
/// ranges of the breathing law (around 90° and 270°) each hold a start.
const ORIENTATION_START_STEP_DEG: f64 = 45.0;

/// Second-crack start depths of a two-crack fit, as fractions of the depth bound: one shallow
/// and one mid-range start per position.
const SECOND_CRACK_START_DEPTHS: [f64; 2] = [0.25, 0.5];

/// Flagged places of the damage map tried as starts, strongest first (pairs of four: six
/// two-crack starts).
const MAP_PLACES_TRIED: usize = 4;

/// 95 % quantiles of χ² with 1…8 degrees of freedom.
pub(crate) const CHI2_95: [f64; 8] = [3.84, 5.99, 7.81, 9.49, 11.07, 12.59, 14.07, 15.51];

/// A local solution.
#[derive(Debug, Clone)]
struct Fit {
    p: Vec<f64>,
    chi2: f64,
    /// residual Jacobian at `p`
    jacobian: Vec<Vec<f64>>,
}

/// Bounded LM from `start` (argmin executor).
fn local_fit(forward: &Forward, start: Vec<f64>) -> Result<Fit> {
    let (p, chi2) = lm::fit_bounded(
        forward::ArgminProblem(forward),
        forward.param.bounds(),
        start,
        LOCAL_FIT_ITERATIONS,
    )?;
    let jacobian = forward.residual_jacobian(&p)?;
    Ok(Fit { p, chi2, jacobian })
}

/// Standard deviations from $(J^TJ)^{-1}$ over the parameters with information (others ∞).
pub(crate) fn standard_deviations(jacobian: &[Vec<f64>], m: usize) -> Vec<f64> {
    let jm = DMatrix::from_fn(jacobian.len(), m, |i, k| jacobian[i][k]);
    let jtj = jm.transpose() * &jm;
    let scale = (0..m).map(|k| jtj[(k, k)]).fold(0.0, f64::max);
    let informed: Vec<usize> = (0..m)
        .filter(|&k| jtj[(k, k)] > 1e-20 * scale && jtj[(k, k)].is_finite())
        .collect();
    let mut out = vec![f64::INFINITY; m];
    let sub = DMatrix::from_fn(informed.len(), informed.len(), |a, b| {
        jtj[(informed[a], informed[b])]
    });
    if let Some(inv) = sub.try_inverse() {
        for (a, &k) in informed.iter().enumerate() {
            let v = inv[(a, a)];
            if v.is_finite() && v >= 0.0 {
                out[k] = v.sqrt();
            }
        }
    }
    out
}

/// One crack's estimate at (x/L, α/R, θ \[rad\]) with the standard deviations of the three
/// (`std_theta_rad` infinite when the orientation is not fitted), each part judged
/// identifiable by the thresholds above. Shared by the frequency and the order fits.
pub(crate) fn crack_estimate(
    (x, depth, theta): (f64, f64, f64),
    (sx, sd, std_theta_rad): (f64, f64, f64),
) -> CrackEstimate {
    let st = std_theta_rad.to_degrees();
    let orientation_known = st.is_finite() && st < ORIENTATION_STD_UNINFORMATIVE_DEG;
    CrackEstimate {
        position: x,
        position_std: sx,
        depth_ratio: depth,
        depth_ratio_std: sd,
        orientation_deg: orientation_known.then(|| theta.to_degrees().rem_euclid(360.0)),
        orientation_deg_std: orientation_known.then_some(st),
        identifiable: Identifiable {
            // a position is meaningless without a crack, and a std beyond the shaft tells
            // nothing
            position: sx.is_finite()
                && sx < POSITION_STD_UNINFORMATIVE
                && depth > DEPTH_SIGMAS_FOR_A_POSITION * sd,
            depth_ratio: sd.is_finite() && sd < DEPTH_STD_UNINFORMATIVE,
            orientation: orientation_known,
        },
    }
}

/// The crack estimates of a fit (sorted by position).
fn estimates(param: &Parameterisation, fit: &Fit) -> Vec<CrackEstimate> {
    let std = standard_deviations(&fit.jacobian, fit.p.len());
    let mut out: Vec<CrackEstimate> = (0..param.cracks)
        .map(|c| {
            let k = c * param.per_crack();
            let st = if param.orientation {
                std[k + 2]
            } else {
                f64::INFINITY
            };
            crack_estimate(param.crack(&fit.p, c), (std[k], std[k + 1], st))
        })
        .collect();
    out.sort_by(|a, b| a.position.total_cmp(&b.position));
    out
}

/// Local minima (8 neighbours) of a grid cost, best first: (cost, i, j).
fn grid_minima(cost: &[f64], nx: usize, nd: usize) -> Vec<(f64, usize, usize)> {
    let at = |i: usize, j: usize| cost[j * nx + i];
    let mut minima = Vec::new();
    for j in 0..nd {
        for i in 0..nx {
            let c = at(i, j);
            let lowest = (-1i64..=1).all(|dj| {
                (-1i64..=1).all(|di| {
                    let (ii, jj) = (i as i64 + di, j as i64 + dj);
                    (di, dj) == (0, 0)
                        || ii < 0
                        || jj < 0
                        || ii as usize >= nx
                        || jj as usize >= nd
                        || at(ii as usize, jj as usize) >= c
                })
            });
            if lowest && c.is_finite() {
                minima.push((c, i, j));
            }
        }
    }
    minima.sort_by(|a, b| a.0.total_cmp(&b.0));
    minima
}

/// Two solutions describe the same cracks (up to their order).
fn same_solution(param: &Parameterisation, a: &[f64], b: &[f64]) -> bool {
    let cracks = |p: &[f64]| {
        let mut c: Vec<(f64, f64)> = (0..param.cracks)
            .map(|k| {
                let (x, d, _) = param.crack(p, k);
                (x, d)
            })
            .collect();
        c.sort_by(|u, v| u.0.total_cmp(&v.0));
        c
    };
    let (ca, cb) = (cracks(a), cracks(b));
    let cracks_equal = ca
        .iter()
        .zip(&cb)
        .all(|(u, v)| (u.0 - v.0).abs() < 1e-3 && (u.1 - v.1).abs() < 1e-3);
    let angles_equal = !param.orientation
        || (0..param.cracks).all(|k| {
            let (_, _, ta) = param.crack(a, k);
            let (_, _, tb) = param.crack(b, k);
            (ta - tb).abs() < 1e-2
        });
    cracks_equal && angles_equal
}

/// Fits of one parameterisation from `starts`, distinct, best first.
fn fit_all(forward: &Forward, starts: Vec<Vec<f64>>, progress: Progress) -> Result<Vec<Fit>> {
    let total = starts.len();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let fits: Vec<Option<Fit>> = starts
        .into_par_iter()
        .map(|s| {
            // a start the model cannot evaluate (e.g. two cracks at one section) is skipped
            let fit = local_fit(forward, s).ok();
            progress(
                done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1,
                total,
            );
            fit
        })
        .collect();
    let mut fits: Vec<Fit> = fits
        .into_iter()
        .flatten()
        .filter(|f| !forward.cracks_interact(&f.p))
        .collect();
    fits.sort_by(|a, b| a.chi2.total_cmp(&b.chi2));
    let mut distinct: Vec<Fit> = Vec::new();
    for f in fits {
        if !distinct
            .iter()
            .any(|d| same_solution(&forward.param, &d.p, &f.p))
        {
            distinct.push(f);
        }
    }
    if distinct.is_empty() {
        return Err(Error::unsolvable("the search found no minimum"));
    }
    Ok(distinct)
}

/// A grid minimum: (χ², position, depth ratio).
type Minimum = (f64, f64, f64);

/// The one-crack grid: χ² at every (x, α/R), θ = 180°, no temperature change.
fn one_crack_grid(
    rotor: &Rotor,
    measured: &Measurements,
    options: &IdentifyOptions,
    max_depth: f64,
) -> Result<(CostMap, Vec<Minimum>, usize)> {
    let param = Parameterisation {
        cracks: 1,
        orientation: false,
        temperature: false,
        max_depth,
    };
    let (forward, _) = Forward::new(rotor, measured, param)?;
    let (nx, nd) = (options.grid_positions.max(3), options.grid_depths.max(2));
    let positions: Vec<f64> = (0..nx).map(|i| (i as f64 + 0.5) / nx as f64).collect();
    let depth_ratios: Vec<f64> = (0..nd)
        .map(|j| max_depth * (j as f64 + 1.0) / nd as f64)
        .collect();
    let cost: Vec<f64> = (0..nx * nd)
        .into_par_iter()
        .map(|k| {
            let p = [positions[k % nx], depth_ratios[k / nx]];
            forward
                .residuals(&p)
                .map(|r| r.iter().map(|v| v * v).sum())
                .unwrap_or(f64::INFINITY)
        })
        .collect();
    let minima = grid_minima(&cost, nx, nd)
        .into_iter()
        .map(|(c, i, j)| (c, positions[i], depth_ratios[j]))
        .collect();
    let solves = forward.solves.load(std::sync::atomic::Ordering::Relaxed);
    Ok((
        CostMap {
            chi2: (0..nd)
                .map(|j| (0..nx).map(|i| cost[j * nx + i]).collect())
                .collect(),
            positions,
            depth_ratios,
        },
        minima,
        solves,
    ))
}

/// Orientations tried at every start when orientation is fitted [rad].
fn orientation_starts() -> Vec<f64> {
    (0..7)
        .map(|k| (ORIENTATION_START_STEP_DEG * (1.0 + k as f64)).to_radians())
        .collect()
}

/// Starts of a parameterisation from the one-crack minima (and the one-crack fits for two).
fn starts_for(
    param: &Parameterisation,
    minima: &[Minimum],
    one_crack: &[Fit],
    places: &[(f64, f64)],
) -> Vec<Vec<f64>> {
    let thetas = if param.orientation {
        orientation_starts()
    } else {
        vec![std::f64::consts::PI]
    };
    let mut bases: Vec<Vec<(f64, f64)>> = Vec::new();
    match param.cracks {
        0 => bases.push(vec![]),
        1 => {
            for &(_, x, d) in minima.iter().take(6) {
                bases.push(vec![(x, d)]);
            }
            for &place in places {
                bases.push(vec![place]);
            }
        }
        _ => {
            let firsts: Vec<(f64, f64)> = if one_crack.is_empty() {
                minima.iter().take(2).map(|m| (m.1, m.2)).collect()
            } else {
                one_crack.iter().take(2).map(|f| (f.p[0], f.p[1])).collect()
            };
            // the map's places, pairwise and each with the best one-crack fits
            for (i, &a) in places.iter().enumerate() {
                for &b in &places[i + 1..] {
                    bases.push(vec![a, b]);
                }
                for &first in &firsts {
                    if (first.0 - a.0).abs() >= 0.05 {
                        bases.push(vec![first, a]);
                    }
                }
            }
            // and the coarse grid of second cracks (the map may flag one place of two; with two
            // or more places flagged, every second grid position is enough)
            let grid_step = if places.len() >= 2 { 2 } else { 1 };
            for first in firsts {
                for i in (1..10).step_by(grid_step) {
                    let x2 = 0.1 * i as f64;
                    if (x2 - first.0).abs() < 0.05 {
                        continue;
                    }
                    for d2 in SECOND_CRACK_START_DEPTHS.map(|f| f * param.max_depth) {
                        bases.push(vec![first, (x2, d2)]);
                    }
                }
            }
        }
    }
    let mut starts = Vec::new();
    for base in &bases {
        for &theta in &thetas {
            let mut p = Vec::with_capacity(param.len());
            for &(x, d) in base {
                p.extend([x, d]);
                if param.orientation {
                    p.push(theta);
                }
            }
            if param.temperature {
                p.push(0.0);
            }
            starts.push(p);
            if base.is_empty() {
                break;
            }
        }
    }
    starts
}

/// Identify cracks in `rotor` (the healthy model: its own cracks stay in) from `measured`.
pub fn run(
    rotor: &Rotor,
    measured: &Measurements,
    options: &IdentifyOptions,
) -> Result<Identification> {
    run_with_progress(rotor, measured, options, &no_progress)
}

/// [`run`], reporting (local fits done, local fits planned) from any thread.
pub fn run_with_progress(
    rotor: &Rotor,
    measured: &Measurements,
    options: &IdentifyOptions,
    progress: Progress,
) -> Result<Identification> {
    let max_depth = options.max_depth_ratio;
    if !(max_depth.is_finite() && (0.05..=crate::crack::MAX_DEPTH_RATIO).contains(&max_depth)) {
        return Err(Error::invalid(
            "max_depth_ratio",
            max_depth,
            format!(
                "must lie in [0.05, {}] (the deepest crack a rotor takes)",
                crate::crack::MAX_DEPTH_RATIO
            ),
        ));
    }
    let counts: Vec<usize> = match options.cracks {
        CrackCount::One => vec![1],
        CrackCount::Two => vec![2],
        CrackCount::Auto => vec![0, 1, 2],
    };
    let param_of = |cracks: usize| Parameterisation {
        cracks,
        orientation: options.fit_orientation,
        temperature: options.fit_temperature,
        max_depth,
    };
    // validate against the largest model first: clear errors before any work
    let (_, warnings) = Forward::new(
        rotor,
        measured,
        param_of(*counts.iter().max().unwrap_or(&1)),
    )?;
    // partly open cracks at a fixed temperature: one compliance table for every forward model
    let table = Forward::new(rotor, measured, param_of(1))?
        .0
        .orientation_table()?
        .map(std::sync::Arc::new);
    let forward_for = |param: Parameterisation| -> Result<Forward> {
        let (mut f, _) = Forward::new(rotor, measured, param)?;
        if let Some(t) = &table {
            f.use_table(t.clone());
        }
        Ok(f)
    };
    let (cost_map, minima, grid_solves) = one_crack_grid(rotor, measured, options, max_depth)?;
    // the damage map's places as starts (a map that does not apply, e.g. spinning peaks, is
    // simply not used)
    let places: Vec<(f64, f64)> = if options.map_starts && options.cracks != CrackCount::One {
        damage_map::damage_map(rotor, measured, &DamageMapOptions::default())
            .map(|map| {
                map.places
                    .iter()
                    .take(MAP_PLACES_TRIED)
                    .map(|p| {
                        let depth = p.equivalent_depth_ratio.unwrap_or(0.5 * max_depth);
                        (
                            p.position.clamp(1e-3, 1.0 - 1e-3),
                            depth.clamp(0.05, max_depth),
                        )
                    })
                    .collect()
            })
            .unwrap_or_default()
    } else {
        Vec::new()
    };
    let mut solves = grid_solves;
    let mut candidates: Vec<(Parameterisation, Vec<Fit>, usize)> = Vec::new();
    let mut one_crack_fits: Vec<Fit> = Vec::new();
    for &n_cracks in &counts {
        let param = param_of(n_cracks);
        let forward = forward_for(param)?;
        let fits = if param.is_empty() {
            let r = forward.residuals(&[])?;
            vec![Fit {
                p: vec![],
                chi2: r.iter().map(|v| v * v).sum(),
                jacobian: vec![vec![]; r.len()],
            }]
        } else {
            let starts = starts_for(&param, &minima, &one_crack_fits, &places);
            fit_all(&forward, starts, progress)?
        };
        solves += forward.solves.load(std::sync::atomic::Ordering::Relaxed);
        if n_cracks == 1 {
            one_crack_fits = fits.clone();
        }
        candidates.push((param, fits, forward.targets.peaks.len()));
    }
    let bic =
        |param: &Parameterisation, chi2: f64, n: usize| chi2 + param.len() as f64 * (n as f64).ln();
    let model_selection: Vec<ModelChoice> = candidates
        .iter()
        .map(|(param, fits, n)| ModelChoice {
            cracks: param.cracks,
            chi2: fits[0].chi2,
            bic: bic(param, fits[0].chi2, *n),
        })
        .collect();
    let chosen = model_selection
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.bic.total_cmp(&b.1.bic))
        .map(|(i, _)| i)
        .unwrap_or(0);
    let (param, fits, n) = &candidates[chosen];
    let best = &fits[0];
    let threshold = CHI2_95[param.len().clamp(1, CHI2_95.len()) - 1];
    let rms = |chi2: f64| (chi2 / *n as f64).sqrt();
    let alternatives = fits[1..]
        .iter()
        .filter(|f| f.chi2 - best.chi2 <= threshold)
        .map(|f| Alternative {
            cracks: estimates(param, f),
            residual_rms: rms(f.chi2),
        })
        .collect();
    let forward = forward_for(*param)?;
    let fitted_hz = forward.frequencies(&best.p)?;
    let std = standard_deviations(&best.jacobian, best.p.len());
    // the model's own remarks first (a value outside real materials, a shaft too short to be a
    // beam), then the measurement's and the fit's
    let mut warnings: Vec<String> = {
        let mut all: Vec<String> = rotor
            .warnings
            .iter()
            .filter(|w| !warnings.contains(w))
            .cloned()
            .collect();
        all.extend(warnings);
        all
    };
    // a misfit far beyond the stated noise: the χ² of n − k degrees of freedom exceeds its
    // 99.9 % point by far (RMS > 3 is well past it for any n)
    if rms(best.chi2) > 3.0 {
        warnings.push(format!(
            "the best fit leaves a residual RMS of {:.1} standard deviations: the model does not \
             explain the data (check the model, how the peaks are matched to modes, the stated \
             uncertainty, or allow more cracks / a temperature change)",
            rms(best.chi2)
        ));
    }
    let (lo, hi) = param.bounds();
    for ((k, v), name) in best.p.iter().enumerate().zip(param.names()) {
        // a crack of zero depth or an angle at 0/360° is not a limit of the search
        let tol = 1e-6 * (hi[k] - lo[k]);
        let (at_lo, at_hi) = (*v <= lo[k] + tol, *v >= hi[k] - tol);
        let limit = if name.ends_with("orientation_rad") || (name.ends_with("depth_ratio") && at_lo)
        {
            false
        } else {
            at_lo || at_hi
        };
        if limit {
            warnings.push(format!(
                "{name} of the best fit sits on its bound ({v}); the optimum may lie outside the \
                 searched range"
            ));
        }
    }
    let (temperature_rise_k, temperature_rise_k_std) = match param.temperature(&best.p) {
        Some(t) => (Some(t), Some(std[best.p.len() - 1])),
        None => (None, None),
    };
    Ok(Identification {
        cracks: estimates(param, best),
        alternatives,
        temperature_rise_k,
        temperature_rise_k_std,
        residual_rms: rms(best.chi2),
        measured_hz: forward.targets.peaks.iter().map(|p| p.cracked_hz).collect(),
        fitted_hz,
        forward_solves: solves + 1,
        model_selection,
        warnings,
        map_starts: places,
        cost_map,
    })
}

/// One crack, θ = 180° (open): [`run`] with `cracks` set to one.
pub fn identify_one_crack(
    rotor: &Rotor,
    measured: &Measurements,
    options: &IdentifyOptions,
) -> Result<Identification> {
    let options = IdentifyOptions {
        cracks: CrackCount::One,
        ..options.clone()
    };
    run(rotor, measured, &options)
}
