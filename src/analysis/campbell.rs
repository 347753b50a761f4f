//! Campbell diagrams: modal analysis over a range of spin speeds, with modes tracked from speed to
//! speed by the modal assurance criterion (MAC) of their complex shapes rather than by sort
//! order, critical speeds where a tracked mode crosses an excitation order $r\Omega$, and the
//! stability threshold where a log decrement first becomes negative.
//!
//! Tracked modes are continued from speed to speed independently, and crossings refined
//! independently, on all cores (rayon); results are collected in the serial order, so they are
//! identical bit for bit to a one-thread run (`tests/campbell_continuation.rs`).

use faer::c64;
use rayon::prelude::*;
use serde::Serialize;

use crate::analysis::modal::refine::{refine_pair, split_pair};
use crate::analysis::modal::{
    Mode, Plane, Solver, Whirl, analyse, analyse_system_from, make_mode, mark_degenerate_pairs,
};
use crate::error::{Error, Result};
use crate::model::rotor::Rotor;

/// A mode counts as unstable when its log decrement is below `-LOG_DEC_TOLERANCE`; values within
/// ±this are numerically zero (an undamped rotor is marginally stable, δ ≡ 0).
pub const LOG_DEC_TOLERANCE: f64 = 1e-7;

/// A mode continued from the previous speed by eigenpair refinement is accepted only if its shape
/// keeps at least this MAC with the previous one; otherwise that speed is solved in full and the
/// modes are reassigned by MAC (mode veering, crossings of similar shapes).
pub const CONTINUATION_MAC: f64 = 0.9;

/// Options of a Campbell sweep.
#[derive(Debug, Clone)]
pub struct CampbellOptions {
    /// Spin speeds [rad/s]: at least two, finite, ≥ 0 and strictly increasing.
    pub speeds_rad_s: Vec<f64>,
    /// Number of modes to track.
    pub modes: usize,
    /// Excitation orders $r$ for critical speeds ($\omega = r\Omega$); 1 is synchronous (1X).
    pub orders: Vec<f64>,
    /// Eigen-solver.
    pub solver: Solver,
}

impl Default for CampbellOptions {
    fn default() -> Self {
        Self {
            speeds_rad_s: Vec::new(),
            modes: 8,
            orders: vec![1.0],
            solver: Solver::Krylov,
        }
    }
}

/// One mode followed across the speed range.
#[derive(Debug, Clone, Serialize)]
pub struct TrackedMode {
    /// Damped natural frequency at each speed [rad/s].
    pub frequency_rad_s: Vec<f64>,
    /// Log decrement at each speed [-].
    pub log_dec: Vec<f64>,
    /// Whirl direction at each speed.
    pub whirl: Vec<Whirl>,
    /// Whirl index at each speed.
    pub whirl_index: Vec<f64>,
    /// Plane of a planar mode at each speed (V or H for a cracked shaft at rest), else `None`.
    pub plane: Vec<Option<Plane>>,
    /// MAC between this mode's shape at a speed and at the previous speed (1 at the first speed).
    pub tracking_mac: Vec<f64>,
    /// Mode shape at each speed (full DOFs), for tracking and crossing refinement.
    #[serde(skip)]
    shapes: Vec<Vec<c64>>,
    /// Eigenvalue at each speed [1/s].
    #[serde(skip)]
    eigenvalues: Vec<c64>,
}

impl TrackedMode {
    fn start(m: Mode) -> Self {
        Self {
            frequency_rad_s: vec![m.frequency_rad_s],
            log_dec: vec![m.log_dec],
            whirl: vec![m.whirl],
            whirl_index: vec![m.whirl_index],
            plane: vec![m.plane],
            tracking_mac: vec![1.0],
            eigenvalues: vec![c64::new(m.eigenvalue_re, m.frequency_rad_s)],
            shapes: vec![m.shape],
        }
    }

    fn push(&mut self, m: Mode, tracking_mac: f64) {
        self.frequency_rad_s.push(m.frequency_rad_s);
        self.log_dec.push(m.log_dec);
        self.whirl.push(m.whirl);
        self.whirl_index.push(m.whirl_index);
        self.plane.push(m.plane);
        self.tracking_mac.push(tracking_mac);
        self.eigenvalues
            .push(c64::new(m.eigenvalue_re, m.frequency_rad_s));
        self.shapes.push(m.shape);
    }
}

/// A crossing of a tracked mode with an excitation line $\omega = r\Omega$.
#[derive(Debug, Clone, Serialize)]
pub struct Crossing {
    /// Spin speed of the crossing [rad/s].
    pub speed_rad_s: f64,
    /// Index of the tracked mode.
    pub mode: usize,
    /// Excitation order $r$.
    pub order: f64,
    /// Whirl of the mode at the crossing.
    pub whirl: Whirl,
}

/// Result of a sweep.
#[derive(Debug, Clone, Serialize)]
pub struct Campbell {
    /// Speeds of the sweep [rad/s].
    pub speeds_rad_s: Vec<f64>,
    /// Tracked modes.
    pub modes: Vec<TrackedMode>,
    /// All crossings with the requested orders, sorted by speed.
    pub crossings: Vec<Crossing>,
    /// Lowest speed at which a log decrement crosses below zero [rad/s]; `None` if stable over
    /// the whole range. Equal to the first speed when the rotor is already unstable there.
    pub stability_threshold_rad_s: Option<f64>,
    /// True when the first speed of the sweep is already unstable.
    pub unstable_at_start: bool,
    /// Things the user should know.
    pub warnings: Vec<String>,
    /// Number of speeds that needed a full eigen-solve; the others were continued mode by mode
    /// from the previous speed (always all speeds with the dense solver).
    #[serde(skip)]
    pub full_solves: usize,
}

impl Campbell {
    /// Critical speeds [rad/s]: crossings of 1X with modes that are not backward whirl.
    pub fn critical_speeds_rad_s(&self) -> Vec<f64> {
        self.crossings
            .iter()
            .filter(|c| (c.order - 1.0).abs() < 1e-12 && c.whirl != Whirl::Backward)
            .map(|c| c.speed_rad_s)
            .collect()
    }
}

/// Complex MAC $|a^H b|^2 / (a^H a\, b^H b)$.
pub fn mac(a: &[c64], b: &[c64]) -> f64 {
    let mut ab = c64::new(0.0, 0.0);
    let (mut aa, mut bb) = (0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        ab += x.conj() * y;
        aa += x.norm_sqr();
        bb += y.norm_sqr();
    }
    if aa == 0.0 || bb == 0.0 {
        0.0
    } else {
        ab.norm_sqr() / (aa * bb)
    }
}

/// Run a Campbell sweep over `options.speeds_rad_s`.
pub fn run(rotor: &Rotor, options: &CampbellOptions) -> Result<Campbell> {
    let speeds_rad_s = &options.speeds_rad_s[..];
    if options.orders.iter().any(|o| !(o.is_finite() && *o > 0.0)) {
        return Err(Error::invalid(
            "orders",
            format!("{:?}", options.orders),
            "excitation orders must be finite and positive",
        ));
    }
    if speeds_rad_s.len() < 2 {
        return Err(Error::invalid(
            "speeds",
            speeds_rad_s.len(),
            "a Campbell diagram needs at least 2 speeds",
        ));
    }
    if speeds_rad_s.iter().any(|s| !s.is_finite() || *s < 0.0)
        || speeds_rad_s.windows(2).any(|w| w[1] <= w[0])
    {
        return Err(Error::invalid(
            "speeds",
            format!("{:?}", speeds_rad_s),
            "speeds must be finite, >= 0 and strictly increasing",
        ));
    }
    let count = options.modes;
    // every tracked mode keeps its complex shape at every speed
    crate::memory::check(
        "speeds",
        speeds_rad_s.len(),
        "the Campbell diagram's mode shapes",
        16.0 * speeds_rad_s.len() as f64 * count as f64 * (rotor.node_count() * 4) as f64,
    )?;
    let candidates = count + 1;
    let mut warnings = rotor.speed_warnings(speeds_rad_s);
    let mut modes: Vec<TrackedMode> = Vec::new();
    let mut min_dec = Vec::with_capacity(speeds_rad_s.len());
    let mut start = crate::linalg::krylov::KrylovStart::default();
    let continuation = options.solver == Solver::Krylov;
    let mut full_solves = 0;
    for (step, &speed) in speeds_rad_s.iter().enumerate() {
        let continued = if step > 0 && continuation {
            continue_modes(rotor, &modes, &speeds_rad_s[..step], speed)?
        } else {
            None
        };
        if let Some(next) = continued {
            for (t, (m, score)) in modes.iter_mut().zip(next) {
                t.push(m, score);
            }
            // the Krylov warm start belongs to an older speed now
            start = Default::default();
        } else {
            full_solves += 1;
            let sys = rotor.system(speed)?;
            let mut res = analyse_system_from(rotor, &sys, candidates, options.solver, &start)?;
            start = std::mem::take(&mut res.next_start);
            for w in res.warnings {
                if !warnings.contains(&w) {
                    warnings.push(w);
                }
            }
            if step == 0 {
                modes = res
                    .modes
                    .into_iter()
                    .take(count)
                    .map(TrackedMode::start)
                    .collect();
            } else {
                if res.modes.len() < modes.len() {
                    return Err(Error::numerical(
                        "campbell",
                        format!(
                            "at {} rpm only {} oscillating modes were found, {} are tracked \
                             from the lower speeds (the others turned overdamped, or the \
                             matrices went out of range there: {})",
                            crate::units::readable(speed * 30.0 / std::f64::consts::PI),
                            res.modes.len(),
                            modes.len(),
                            if warnings.is_empty() {
                                "no warning".to_string()
                            } else {
                                warnings.join("; ")
                            }
                        ),
                    ));
                }
                let assignment = assign(&modes, &res.modes);
                for (t, (j, score)) in modes.iter_mut().zip(assignment) {
                    t.push(res.modes[j].clone(), score);
                }
            }
        }
        min_dec.push(
            modes
                .iter()
                .map(|t| *t.log_dec.last().expect("pushed"))
                .fold(f64::INFINITY, f64::min),
        );
    }
    // Tracked modes in order of their mean frequency over the sweep (at a degenerate first speed
    // the initial order of a pair is arbitrary).
    let mean =
        |t: &TrackedMode| t.frequency_rad_s.iter().sum::<f64>() / t.frequency_rad_s.len() as f64;
    modes.sort_by(|a, b| mean(a).total_cmp(&mean(b)));
    // Lowest MAC between successive speeds, leaving out steps out of a repeated pair (the shapes of
    // a degenerate pair are arbitrary combinations, MAC 0.5 is expected there).
    let mut min_mac = 1.0f64;
    for k in 1..speeds_rad_s.len() {
        for (i, t) in modes.iter().enumerate() {
            let w = t.frequency_rad_s[k - 1];
            let repeated = modes
                .iter()
                .enumerate()
                .any(|(j, o)| j != i && (o.frequency_rad_s[k - 1] - w).abs() <= 1e-6 * w);
            if !repeated {
                min_mac = min_mac.min(t.tracking_mac[k]);
            }
        }
    }
    if min_mac < 0.5 {
        warnings.push(format!("mode tracking is uncertain somewhere (lowest MAC between speeds {min_mac:.2}); refine the speed grid"));
    }

    // brackets of every crossing of a tracked mode with an excitation order, refined
    // independently on all cores (collected in the serial order)
    let mut brackets = Vec::new();
    for (mi, t) in modes.iter().enumerate() {
        for &order in &options.orders {
            for k in 1..speeds_rad_s.len() {
                let g0 = t.frequency_rad_s[k - 1] - order * speeds_rad_s[k - 1];
                let g1 = t.frequency_rad_s[k] - order * speeds_rad_s[k];
                if g0 == 0.0 || g0.signum() != g1.signum() {
                    brackets.push((mi, order, k, g0, g1));
                }
            }
        }
    }
    let mut crossings = brackets
        .par_iter()
        .map(|&(mi, order, k, g0, g1)| {
            let t = &modes[mi];
            let speed = refine_crossing(rotor, options, t, mi, k, speeds_rad_s, order, g0, g1)?;
            let whirl = if (speed - speeds_rad_s[k - 1]).abs() < (speed - speeds_rad_s[k]).abs() {
                t.whirl[k - 1]
            } else {
                t.whirl[k]
            };
            Ok(Crossing {
                speed_rad_s: speed,
                mode: mi,
                order,
                whirl,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    crossings.sort_by(|a, b| a.speed_rad_s.total_cmp(&b.speed_rad_s));

    let unstable = |d: f64| d < -LOG_DEC_TOLERANCE;
    let unstable_at_start = unstable(min_dec[0]);
    let stability_threshold_rad_s = if unstable_at_start {
        Some(speeds_rad_s[0])
    } else if let Some(k) = (1..min_dec.len()).find(|&k| unstable(min_dec[k])) {
        Some(threshold_in_bracket(
            rotor,
            options,
            &modes,
            k,
            speeds_rad_s,
        )?)
    } else {
        None
    };
    if stability_threshold_rad_s.is_none() && min_dec.iter().all(|d| d.abs() <= LOG_DEC_TOLERANCE) {
        warnings
            .push("every log decrement is zero: the rotor is undamped (marginally stable)".into());
    }
    Ok(Campbell {
        speeds_rad_s: speeds_rad_s.to_vec(),
        modes,
        crossings,
        stability_threshold_rad_s,
        unstable_at_start,
        warnings,
        full_solves,
    })
}

/// Value at `at` of the polynomial through the points (`xs[i]`, `ys[i]`) (Lagrange form).
fn lagrange<T>(xs: &[f64], ys: &[T], at: f64) -> T
where
    T: Copy + std::ops::Mul<f64, Output = T> + std::iter::Sum,
{
    (0..xs.len())
        .map(|i| {
            let l: f64 = (0..xs.len())
                .filter(|&j| j != i)
                .map(|j| (at - xs[j]) / (xs[i] - xs[j]))
                .product();
            ys[i] * l
        })
        .sum()
}

/// A mode's eigenvalue extrapolated from its last (up to) three speeds.
fn extrapolate(speeds: &[f64], values: &[c64], at: f64) -> c64 {
    let k = values.len().min(speeds.len()).min(3);
    lagrange(&speeds[speeds.len() - k..], &values[values.len() - k..], at)
}

/// Refine one tracked mode at `speed` from the predicted eigenvalue `guess` and its shape
/// `shape` (full DOFs) at a nearby speed; `None` if the refinement fails or lands on a mode of a
/// different shape.
fn refine_tracked(
    rotor: &Rotor,
    t: &crate::linalg::complex_band::QuadraticBand,
    guess: c64,
    shape: &[c64],
) -> Option<(Mode, f64)> {
    let p = refine_pair(t, guess, &rotor.restrict(shape)).ok()?;
    if p.value.im <= 1e-9 * p.value.norm() {
        return None; // became overdamped, or landed on the conjugate
    }
    let m = make_mode(rotor, p.value, &p.vector);
    let score = mac(shape, &m.shape);
    (score >= CONTINUATION_MAC).then_some((m, score))
}

/// Continue every tracked mode from the previous speed to `speed` (one band LU per mode, see
/// [`crate::analysis::modal::refine`]); `None` when any mode cannot be continued unambiguously, and the
/// speed must be solved in full.
fn continue_modes(
    rotor: &Rotor,
    modes: &[TrackedMode],
    previous: &[f64],
    speed: f64,
) -> Result<Option<Vec<(Mode, f64)>>> {
    let t = rotor.quadratic_band(speed)?;
    // (predicted eigenvalue, start shape) of each mode; members of a repeated pair at the
    // previous speed (arbitrary shapes in their eigenspace) start from the split of the pair
    let mut plan: Vec<(c64, Vec<c64>)> = modes
        .iter()
        .map(|tm| {
            (
                extrapolate(previous, &tm.eigenvalues, speed),
                tm.shapes.last().expect("non-empty").clone(),
            )
        })
        .collect();
    let last = |tm: &TrackedMode| *tm.eigenvalues.last().expect("non-empty");
    let mut paired = vec![false; modes.len()];
    for i in 0..modes.len() {
        for j in i + 1..modes.len() {
            let (li, lj) = (last(&modes[i]), last(&modes[j]));
            if paired[i] || paired[j] || (li - lj).norm() > 1e-7 * li.norm() {
                continue;
            }
            let centre = (plan[i].0 + plan[j].0) * 0.5;
            let (xa, xb) = (rotor.restrict(&plan[i].1), rotor.restrict(&plan[j].1));
            let Some([(gi, si), (gj, sj)]) = split_pair(&t, centre, &xa, &xb) else {
                return Ok(None);
            };
            if (gi - gj).norm() <= 1e-9 * centre.norm() {
                continue; // still repeated (nothing splits it): the old shapes stay eigenvectors
            }
            plan[i] = (gi, rotor.expand(&si));
            plan[j] = (gj, rotor.expand(&sj));
            paired[i] = true;
            paired[j] = true;
        }
    }
    // every tracked mode is continued on its own (one factorisation and a few solves each), on
    // all cores; the collected order is the modes' order, so the result equals the serial run
    let refined: Vec<Option<(Mode, f64)>> = modes
        .par_iter()
        .zip(plan.par_iter())
        .zip(paired.par_iter())
        .map(|((tm, (guess, start)), split)| {
            let (m, score) = refine_tracked(rotor, &t, *guess, start)?;
            // out of a repeated pair the MAC to the previous (arbitrary) shape means little;
            // report it anyway, the check above was against the split start
            let score = if *split {
                mac(tm.shapes.last().expect("non-empty"), &m.shape)
            } else {
                score
            };
            Some((m, score))
        })
        .collect();
    let Some(out) = refined.into_iter().collect::<Option<Vec<_>>>() else {
        return Ok(None);
    };
    // two tracked modes must not have landed on the same eigenpair
    for i in 0..out.len() {
        for j in i + 1..out.len() {
            let (a, b) = (&out[i].0, &out[j].0);
            let close = (a.frequency_rad_s - b.frequency_rad_s).abs() <= 1e-6 * a.frequency_rad_s
                && (a.eigenvalue_re - b.eigenvalue_re).abs() <= 1e-6 * a.frequency_rad_s;
            if close && mac(&a.shape, &b.shape) > 0.5 {
                return Ok(None);
            }
        }
    }
    let mut found: Vec<Mode> = out.iter().map(|(m, _)| m.clone()).collect();
    mark_degenerate_pairs(&mut found);
    Ok(Some(
        found
            .into_iter()
            .zip(out)
            .map(|(m, (_, score))| (m, score))
            .collect(),
    ))
}

/// Greedy assignment of tracked modes to candidates by MAC, penalised by the relative frequency
/// jump so that degenerate pairs (MAC ambiguous) go to the nearest frequency.
fn assign(tracked: &[TrackedMode], candidates: &[Mode]) -> Vec<(usize, f64)> {
    let mut scores = Vec::new();
    for (i, t) in tracked.iter().enumerate() {
        let w_prev = *t.frequency_rad_s.last().expect("non-empty");
        for (j, c) in candidates.iter().enumerate() {
            let m = mac(t.shapes.last().expect("non-empty"), &c.shape);
            let jump = ((c.frequency_rad_s - w_prev).abs() / w_prev.max(1e-30)).min(1.0);
            scores.push((m - 0.5 * jump, i, j, m));
        }
    }
    scores.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut out = vec![(usize::MAX, 0.0); tracked.len()];
    let mut used = vec![false; candidates.len()];
    for (_, i, j, m) in scores {
        if out[i].0 == usize::MAX && !used[j] {
            out[i] = (j, m);
            used[j] = true;
        }
    }
    // fewer candidates than tracked modes cannot happen (candidates = modes + 4) unless the model
    // has fewer modes; then reuse the closest candidate
    for (i, o) in out.iter_mut().enumerate() {
        if o.0 == usize::MAX {
            let w_prev = *tracked[i].frequency_rad_s.last().expect("non-empty");
            let j = (0..candidates.len())
                .min_by(|&a, &b| {
                    (candidates[a].frequency_rad_s - w_prev)
                        .abs()
                        .total_cmp(&(candidates[b].frequency_rad_s - w_prev).abs())
                })
                .unwrap_or(0);
            *o = (j, 0.0);
        }
    }
    out
}

/// The candidate mode at `speed` that best continues tracked mode `t` (shape at bracket start).
fn follow(
    rotor: &Rotor,
    options: &CampbellOptions,
    count: usize,
    shape: &[c64],
    w_prev: f64,
    guess: c64,
    speed: f64,
) -> Result<Mode> {
    if options.solver == Solver::Krylov {
        let t = rotor.quadratic_band(speed)?;
        if let Some((m, _)) = refine_tracked(rotor, &t, guess, shape) {
            return Ok(m);
        }
    }
    let res = analyse(rotor, speed, count, options.solver)?;
    res.modes
        .into_iter()
        .max_by(|a, b| {
            let sa =
                mac(shape, &a.shape) - 0.5 * ((a.frequency_rad_s - w_prev).abs() / w_prev).min(1.0);
            let sb =
                mac(shape, &b.shape) - 0.5 * ((b.frequency_rad_s - w_prev).abs() / w_prev).min(1.0);
            sa.total_cmp(&sb)
        })
        .ok_or_else(|| Error::numerical("campbell", "no mode found while refining a crossing"))
}

#[allow(clippy::too_many_arguments)]
fn refine_crossing(
    rotor: &Rotor,
    options: &CampbellOptions,
    t: &TrackedMode,
    rank: usize,
    k: usize,
    speeds: &[f64],
    order: f64,
    g0: f64,
    g1: f64,
) -> Result<f64> {
    // Illinois on g(Ω) = ω_tracked(Ω) − rΩ, the mode continued to each trial speed
    let (a, b) = (speeds[k - 1], speeds[k]);
    let (ga, gb) = (g0, g1);
    if ga == 0.0 {
        return Ok(a);
    }
    // tracking reference: the mode's shape and frequency at the bracket start
    let w_ref = t.frequency_rad_s[k - 1];
    let shape = &t.shapes[k - 1];
    // the tracked mode is about the `rank`-th by frequency: solving for a few more is enough
    let count = (rank + 3).min(options.modes + 2);
    // first trial point: the root of the cubic through four grid values of g around the
    // bracket (much closer than the linear one), then Illinois iterations
    let first = cubic_root(t, k, speeds, order, a, b, ga, gb);
    illinois(
        |c| {
            let guess = interpolate_eigenvalue(t, k, speeds, c);
            Ok(follow(rotor, options, count, shape, w_ref, guess, c)?.frequency_rad_s - order * c)
        },
        (a, ga),
        (b, gb),
        Some(first),
        60,
        |c, gc, a, b| {
            gc.abs() <= 1e-10 * (order * c).abs().max(1.0) || (b - a).abs() <= 1e-10 * b.abs()
        },
    )
}

/// Root of `f` in the bracket [a, b] (f(a), f(b) of opposite signs) by the Illinois method
/// (regula falsi that halves the retained end's value when one end stays twice), starting from
/// `first` if given; stops when `converged(c, f(c), a, b)` or after `max_iter` evaluations.
fn illinois(
    mut f: impl FnMut(f64) -> Result<f64>,
    (mut a, mut fa): (f64, f64),
    (mut b, mut fb): (f64, f64),
    mut first: Option<f64>,
    max_iter: usize,
    converged: impl Fn(f64, f64, f64, f64) -> bool,
) -> Result<f64> {
    let mut side = 0i8;
    for _ in 0..max_iter {
        let c = first.take().unwrap_or((a * fb - b * fa) / (fb - fa));
        let fc = f(c)?;
        if converged(c, fc, a, b) {
            return Ok(c);
        }
        if fc.signum() == fb.signum() {
            b = c;
            fb = fc;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        } else {
            a = c;
            fa = fc;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        }
    }
    Ok((a * fb - b * fa) / (fb - fa))
}

/// Eigenvalue of tracked mode `t` at speed `at` inside the bracket [speeds[k−1], speeds[k]],
/// interpolated through (up to) four grid speeds around it.
fn interpolate_eigenvalue(t: &TrackedMode, k: usize, speeds: &[f64], at: f64) -> c64 {
    let (lo, hi) = window(k, speeds.len());
    lagrange(&speeds[lo..hi], &t.eigenvalues[lo..hi], at)
}

/// Up to four grid indices around the bracket [k − 1, k].
fn window(k: usize, len: usize) -> (usize, usize) {
    let count = len.min(4);
    let lo = k.saturating_sub(2).min(len - count);
    (lo, lo + count)
}

/// Root in (a, b) of the cubic interpolating g(Ω) = ω(Ω) − rΩ of tracked mode `t` at four grid
/// speeds around the bracket [speeds[k−1], speeds[k]] (linear if the grid has fewer points).
#[allow(clippy::too_many_arguments)]
fn cubic_root(
    t: &TrackedMode,
    k: usize,
    speeds: &[f64],
    order: f64,
    a: f64,
    b: f64,
    ga: f64,
    gb: f64,
) -> f64 {
    let linear = (a * gb - b * ga) / (gb - ga);
    if speeds.len() < 4 {
        return linear;
    }
    let (lo, hi) = window(k, speeds.len());
    let gs: Vec<f64> = (lo..hi)
        .map(|i| t.frequency_rad_s[i] - order * speeds[i])
        .collect();
    let cubic = |x: f64| lagrange(&speeds[lo..hi], &gs, x);
    // bisection on the cubic inside the bracket (its values at the ends are exactly ga, gb
    // when both ends are among the four points)
    let (mut lo_x, mut hi_x, mut f_lo) = (a, b, cubic(a));
    if f_lo.signum() == cubic(b).signum() {
        return linear;
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo_x + hi_x);
        let fm = cubic(mid);
        if fm.signum() == f_lo.signum() {
            lo_x = mid;
            f_lo = fm;
        } else {
            hi_x = mid;
        }
    }
    0.5 * (lo_x + hi_x)
}

/// Stability threshold inside [speeds[k−1], speeds[k]]: the lowest zero crossing of the log
/// decrement among the tracked modes that are unstable at speeds[k], each found by the Illinois
/// method on that mode (continued by eigenpair refinement). Bisection on the lowest log decrement
/// of full solves if no tracked mode explains the sign change.
fn threshold_in_bracket(
    rotor: &Rotor,
    options: &CampbellOptions,
    modes: &[TrackedMode],
    k: usize,
    speeds: &[f64],
) -> Result<f64> {
    let mut lowest: Option<f64> = None;
    for (rank, t) in modes.iter().enumerate() {
        let (da, db) = (t.log_dec[k - 1], t.log_dec[k]);
        if db >= -LOG_DEC_TOLERANCE {
            continue;
        }
        let root = if da <= 0.0 {
            speeds[k - 1]
        } else {
            let count = (rank + 3).min(options.modes + 2);
            illinois(
                |c| {
                    let guess = interpolate_eigenvalue(t, k, speeds, c);
                    let shape = &t.shapes[k - 1];
                    let w_ref = t.frequency_rad_s[k - 1];
                    Ok(follow(rotor, options, count, shape, w_ref, guess, c)?.log_dec)
                },
                (speeds[k - 1], da),
                (speeds[k], db),
                None,
                100,
                |_, fc, a, b| fc.abs() <= 1e-13 || (b - a) <= 1e-12 * b.abs().max(1.0),
            )?
        };
        lowest = Some(lowest.map_or(root, |l: f64| l.min(root)));
    }
    match lowest {
        Some(r) => Ok(r),
        None => bisect_threshold(rotor, options, speeds[k - 1], speeds[k]),
    }
}

fn bisect_threshold(
    rotor: &Rotor,
    options: &CampbellOptions,
    mut stable: f64,
    mut unstable: f64,
) -> Result<f64> {
    let min_dec = |speed: f64| -> Result<f64> {
        let res = analyse(rotor, speed, options.modes, options.solver)?;
        Ok(res
            .modes
            .iter()
            .map(|m| m.log_dec)
            .fold(f64::INFINITY, f64::min))
    };
    for _ in 0..60 {
        let mid = 0.5 * (stable + unstable);
        if min_dec(mid)? < 0.0 {
            unstable = mid;
        } else {
            stable = mid;
        }
        if unstable - stable <= 1e-12 * unstable.abs().max(1.0) {
            break;
        }
    }
    Ok(0.5 * (stable + unstable))
}
