//! Crack identification from a running machine's order tracks: the crack's position, depth and
//! orientation (from the keyphasor mark) fitted to measured 1X, 2X, 3X vectors over a run-up or
//! coast-down, by weighted least squares over the harmonic balance of the breathing crack
//! ([`crate::analysis::harmonic_balance`]).
//!
//! **The unknowns.** The crack (x/L, α/R, θ) and the unbalance, one complex value per disk
//! (midspan without disks). The periodic response is linear in the loads,
//! $X = X_g(p) + \sum_j (u_j' X'_j(p) + u_j'' X''_j(p))$ with the weight's part $X_g$ and the
//! parts of a unit unbalance at 0° and 90° at disk j, so the unbalance is eliminated by
//! variable projection (Golub & Pereyra, SIAM J. Numer. Anal. 10 (1973)): for each crack the
//! best unbalance is a small linear least-squares fit, and the nonlinear fit runs over the crack
//! alone. Probe gaps (0X) are not used.
//!
//! **Residuals.** Every tracks point (order 1…`max_order`) gives the real and imaginary part of
//! $(X_{measured} - X_{model})/\sigma$. σ combines the point's noise `std_m` (or a floor the
//! caller sets) with the model's own error on a run-up: the model is the steady state, and a
//! vector measured while the speed ramps lags it near a resonance by about its change over
//! the tracking window (`change_m`, from `track`'s linear envelope), so
//! $\sigma^2 = \max(\sigma_{noise},\sigma_{floor})^2 + (w\,\Delta X)^2$ with
//! w = [`DEFAULT_CHANGE_WEIGHT`]. Without that term the fit weights the fast-changing points
//! near a resonance by their (small) noise and is pulled by the lag.
//!
//! **Search.** A global stage first locates candidate places by equivalent loads on the healthy
//! rotor (`equivalent_load_scan`: the 2X, 3X data fitted by a free self-equilibrated load on
//! each element in turn), then tries depths × orientations at the three best places (its local minima first) over a subset
//! of the speeds (all cores); the best of each starts a bounded Levenberg–Marquardt fit
//! ([`super::lm`]) on all the data, with Jacobians of the projected residuals from the
//! balance's sensitivities (implicit function theorem,
//! [`crate::analysis::harmonic_balance::sensitivity`]). **Uncertainty**: $(J^TJ)^{-1}$ of the projected residuals at the
//! solution, the Cramér–Rao bound of the data at the stated noise (the unbalance's uncertainty
//! is in it, eliminated); other local solutions within the 95 % χ² quantile are listed.
//! **Healthy rotors**: with [`CrackCount::Auto`] the fit without a crack (unbalance only) and
//! with one are compared by the Bayesian information criterion.
//!
//! **Model error.** Bearings and damping are rarely known well: `fit_bearings` adds one
//! stiffness scale per bearing and `fit_damping` the damping ratio as unknowns, fitted first on
//! the healthy model (the 1X resonance fixes them) and then with the crack.
//!
//! **Two cracks** (`CrackCount::Two`, or `Auto` when one crack leaves a misfit beyond the noise):
//! the second crack's places are the scan's other candidates (0.1 L from the first), each crack
//! kept on its side of the midpoint between the starts. With `Auto` it is kept only if it pays
//! its BIC penalty with χ² scaled by the two-crack misfit (quasi-likelihood) and removes at least
//! half of what one crack leaves above the noise: a model error (bearings, mesh) leaves a
//! misfit that a second crack only nibbles at.
//!
//! **Standstill frequencies** ([`StandstillFrequencies`]) join the same least-squares problem:
//! their weighted residuals ([`super::forward`]) are appended to the orders', the crack shared.

mod data;
mod jacobian;
mod readings;
mod scan;

use data::Data;
use readings::{Reading, read_at, readings};
use scan::equivalent_load_scan;

use faer::c64;
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use serde::Serialize;

use super::forward::{Forward as FrequencyModel, Parameterisation};
use super::measurement::Measurements;
use super::{CHI2_95, CrackCount, CrackEstimate, lm};
use crate::analysis::harmonic_balance::{
    DEFAULT_HARMONICS, HarmonicBalanceOptions, LoadCase, Problem,
};
use crate::analysis::order_tracks::OrderTracks;
use crate::analysis::stations;
use crate::analysis::unbalance::Unbalance;
use crate::error::{Error, Result};
use crate::model::definition::{CrackDefinition, RotorDefinition};
use crate::model::rotor::Rotor;

/// Options of a fit to order tracks.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderFitOptions {
    /// Highest order used (1X … this).
    pub max_order: u32,
    /// Harmonics of the balance.
    pub harmonics: usize,
    /// Structural damping ratio of the model.
    pub damping_ratio: f64,
    /// One crack, two, or `Auto` (none, one or two, by BIC; module docs).
    pub cracks: CrackCount,
    /// Positions of the global grid when the data hold no order above 1X (else the places come
    /// from the equivalent-load scan).
    pub grid_positions: usize,
    /// Depths tried at each candidate place.
    pub grid_depths: usize,
    /// Orientations tried at each candidate place.
    pub grid_orientations: usize,
    /// Largest depth ratio searched.
    pub max_depth_ratio: f64,
    /// Speeds the global stage uses (evenly picked from the data's; all if fewer).
    pub global_speeds: usize,
    /// Lower bound of every point's σ \[m\] (0: the file's σ, which must then be positive).
    pub std_floor_m: f64,
    /// Weight of each point's `change_m` (its change across the tracking window) in its σ:
    /// $\sigma^2 = \max(\sigma_{noise}, \sigma_{floor})^2 + (w\,\Delta X)^2$ (module docs).
    pub change_weight: f64,
    /// Fit one stiffness scale per bearing (all its stiffness coefficients times s, s in
    /// [0.5, 2]) as further unknowns: bearings are rarely known to better than 10 %.
    pub fit_bearings: bool,
    /// Fit the Rayleigh damping ratio (in [0.002, 0.2]) as a further unknown, starting from
    /// `damping_ratio`.
    pub fit_damping: bool,
    /// Speeds used, evenly picked from the data's (0: all): the fit's cost grows with them.
    pub max_speeds: usize,
    /// Standstill frequencies (a tap test) fitted together with the orders, if any.
    pub frequencies: Option<StandstillFrequencies>,
}

/// Standstill frequencies fitted in one least-squares problem with the order tracks: the same
/// crack (position, depth) must explain both. Their residuals are those of
/// [`super::forward`] (frequency ratios over their σ), appended to the orders'. The frequency
/// model takes the bearings as the model file gives them (a fitted bearing scale largely cancels
/// in the ratios to the healthy frequencies).
#[derive(Debug, Clone, PartialEq)]
pub struct StandstillFrequencies {
    /// The measured frequencies.
    pub measurements: Measurements,
    /// Shaft angle at which the machine stood for the tap test, from the keyphasor mark \[rad\]:
    /// the crack's mouth then sits at θ + this angle. None: unknown, and the crack is taken fully
    /// open there (180°), as `identify --measured` takes it without `--fit-orientation`.
    pub shaft_angle_rad: Option<f64>,
}

impl Default for OrderFitOptions {
    fn default() -> Self {
        Self {
            max_order: 3,
            harmonics: DEFAULT_HARMONICS,
            damping_ratio: 0.0,
            cracks: CrackCount::One,
            grid_positions: 25,
            grid_depths: 4,
            grid_orientations: 12,
            max_depth_ratio: 0.8,
            global_speeds: 24,
            std_floor_m: 0.0,
            change_weight: DEFAULT_CHANGE_WEIGHT,
            fit_bearings: false,
            fit_damping: false,
            max_speeds: 64,
            frequencies: None,
        }
    }
}

/// Weight of a vector's change across its window in its σ (module docs): a resonance of
/// damping ratio ζ at ω responds with the time constant 1/(ζω), and on the embedded rotor at
/// ζ = 0.02 that is about the duration of a 4-revolution window at ω/2, where 2X resonates.
pub const DEFAULT_CHANGE_WEIGHT: f64 = 1.0;

/// The fitted unbalance at one disk.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UnbalanceEstimate {
    /// Station (`disk1`, …).
    pub station: String,
    /// m·e \[kg m\].
    pub amount_kg_m: f64,
    /// Angle from the keyphasor mark, +Y towards +Z \[deg\].
    pub phase_deg: f64,
}

/// Another local solution the data cannot rule out.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OrderAlternative {
    /// Its (first) crack.
    pub crack: CrackEstimate,
    /// All its cracks (one, or two with a two-crack fit), `crack` first.
    pub cracks: Vec<CrackEstimate>,
    /// Its χ².
    pub chi2: f64,
}

/// The result of a fit to order tracks.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OrderIdentification {
    /// The crack (empty: the data show none).
    pub cracks: Vec<CrackEstimate>,
    /// The fitted unbalance per disk.
    pub unbalance: Vec<UnbalanceEstimate>,
    /// Fitted stiffness scale of each bearing with its σ (with `fit_bearings`).
    pub bearing_scales: Vec<(f64, f64)>,
    /// Fitted damping ratio with its σ (with `fit_damping`).
    pub damping_ratio: Option<(f64, f64)>,
    /// Other solutions within the 95 % χ² quantile.
    pub alternatives: Vec<OrderAlternative>,
    /// χ² of the best fit.
    pub chi2: f64,
    /// RMS of the weighted residuals (≈ 1 when the noise is as stated).
    pub residual_rms: f64,
    /// Residuals (two per order vector, one per standstill frequency).
    pub residuals: usize,
    /// Standstill frequencies fitted with the orders.
    pub frequencies: usize,
    /// Distinct speeds of the data.
    pub speeds: usize,
    /// Model solves (one rotor, every speed, three load cases each).
    pub forward_solves: usize,
    /// The crack-count candidates (with `Auto`), χ² and BIC each.
    pub model_selection: Vec<super::ModelChoice>,
    /// Remarks.
    pub warnings: Vec<String>,
}

/// The model side of the fit. Its parameter vector is each crack's (x/L, α/R, θ) in turn,
/// then the model unknowns: one stiffness scale per bearing (`fit_bearings`), the damping
/// ratio (`fit_damping`).
struct Forward<'a> {
    base: &'a RotorDefinition,
    data: Data,
    options: &'a OrderFitOptions,
    solves: std::sync::atomic::AtomicUsize,
    standstill: Option<&'a Standstill<'a>>,
}

/// The standstill frequencies' models, by crack count (0, 1, 2).
struct Standstill<'a> {
    models: Vec<FrequencyModel<'a>>,
    shaft_angle_rad: Option<f64>,
}

impl<'a> Standstill<'a> {
    fn new(
        healthy: &'a Rotor,
        given: &StandstillFrequencies,
        options: &OrderFitOptions,
    ) -> Result<(Self, Vec<String>)> {
        let mut models = Vec::new();
        let mut warnings = Vec::new();
        let mut table = None;
        for cracks in 0..=2 {
            let param = Parameterisation {
                cracks,
                orientation: given.shaft_angle_rad.is_some(),
                temperature: false,
                max_depth: options.max_depth_ratio,
            };
            let (mut model, w) =
                FrequencyModel::with_others(healthy, &given.measurements, param, 1)?;
            if cracks == 1 {
                warnings = w;
                table = model.orientation_table()?.map(std::sync::Arc::new);
            }
            // (the healthy model needs none; the one- and two-crack models share it)
            if let Some(t) = &table {
                model.use_table(t.clone());
            }
            models.push(model);
        }
        Ok((
            Self {
                models,
                shaft_angle_rad: given.shaft_angle_rad,
            },
            warnings,
        ))
    }

    /// Weighted frequency residuals with `cracks` (the orientation shifted by the shaft angle).
    fn residuals(&self, cracks: &[Crack]) -> Result<Vec<f64>> {
        let mut p = Vec::with_capacity(3 * cracks.len());
        for &(x, d, theta) in cracks {
            p.extend([x, d]);
            if let Some(angle) = self.shaft_angle_rad {
                p.push(theta + angle);
            }
        }
        self.models[cracks.len()].residuals(&p)
    }

    fn count(&self) -> usize {
        self.models[0].targets.peaks.len()
    }
}

/// The model unknowns' count, start, bounds and σ of the finite-difference step.
fn extras(base: &RotorDefinition, options: &OrderFitOptions) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (mut start, mut lo, mut hi) = (Vec::new(), Vec::new(), Vec::new());
    if options.fit_bearings {
        for _ in &base.bearings {
            start.push(1.0);
            lo.push(0.5);
            hi.push(2.0);
        }
    }
    if options.fit_damping {
        start.push(options.damping_ratio.clamp(0.002, 0.2));
        lo.push(0.002);
        hi.push(0.2);
    }
    (start, lo, hi)
}

/// One periodic solution, borrowed.
type PeriodicSolutionRef<'s> = &'s crate::analysis::harmonic_balance::PeriodicSolution;

/// The load cases of a fit on `rotor`: the weight, then a unit unbalance at 0° and at 90° on
/// each disk (midspan without disks); and those stations' names.
fn load_cases(rotor: &Rotor) -> (Vec<LoadCase>, Vec<String>) {
    let disks: Vec<(String, usize)> = stations::named(rotor)
        .into_iter()
        .filter(|s| s.bearing.is_none())
        .map(|s| (s.name, s.node))
        .collect();
    let mut cases = vec![LoadCase {
        gravity: true,
        unbalance: Vec::new(),
    }];
    for &(_, node) in &disks {
        for phase in [0.0, std::f64::consts::FRAC_PI_2] {
            cases.push(LoadCase {
                gravity: false,
                unbalance: vec![Unbalance {
                    node,
                    amount_kg_m: 1.0,
                    phase_rad: phase,
                }],
            });
        }
    }
    (cases, disks.into_iter().map(|(n, _)| n).collect())
}

/// The model's parts at the data points for one crack: the weight's part and the unbalance
/// basis (two columns per disk), each one complex value per point.
struct Parts {
    gravity: Vec<c64>,
    unbalance: Vec<Vec<c64>>,
    /// names of the unbalance stations
    stations: Vec<String>,
}

impl Forward<'_> {
    /// The damping ratio and the definition with the model unknowns `extra` applied.
    fn model(&self, extra: &[f64]) -> (RotorDefinition, f64) {
        let mut def = self.base.clone();
        let mut k = 0;
        if self.options.fit_bearings {
            for (_, b) in def.bearings.iter_mut() {
                for c in b.coefficients.iter_mut() {
                    c.stiffness_n_m *= extra[k];
                }
                k += 1;
            }
        }
        let damping = if self.options.fit_damping {
            extra[k]
        } else {
            self.options.damping_ratio
        };
        (def, damping)
    }

    fn rotor(&self, cracks: &[Crack], extra: &[f64]) -> Result<(Rotor, f64)> {
        let (mut def, damping) = self.model(extra);
        for &(x, d, theta) in cracks {
            def.cracks.push(CrackDefinition {
                position_m: x * def.length_m,
                depth_ratio: d,
                orientation_rad: theta,
            });
        }
        Ok((Rotor::new(def)?, damping))
    }

    /// The harmonic-balance options of the model with `damping`.
    fn balance_options(&self, damping: f64) -> HarmonicBalanceOptions {
        let mut hb = HarmonicBalanceOptions::new(Vec::new(), damping);
        hb.harmonics = self.options.harmonics.max(self.options.max_order as usize);
        hb
    }

    /// The model's value at every data point of each of `solutions` (`[speed][case]`, or any
    /// per-speed pick): one column per case.
    fn columns<'s>(
        &self,
        rotor: &Rotor,
        readings: &[Reading],
        cases: usize,
        solution: impl Fn(usize, usize) -> PeriodicSolutionRef<'s>,
    ) -> Vec<Vec<c64>> {
        (0..cases)
            .map(|case| {
                self.data
                    .points
                    .iter()
                    .map(|&(s, sensor, d, k, _, _)| {
                        let sol = solution(s, case);
                        read_at(rotor, &readings[sensor], d, |dof| sol.order(dof, k))
                    })
                    .collect()
            })
            .collect()
    }

    fn parts(&self, cracks: &[Crack], extra: &[f64]) -> Result<Parts> {
        let (rotor, damping) = self.rotor(cracks, extra)?;
        let readings = readings(&rotor, &self.data.sensors)?;
        let (cases, stations) = load_cases(&rotor);
        let problem = Problem::new(&rotor, &self.balance_options(damping))?;
        let solutions: Vec<Vec<_>> = self
            .data
            .speeds_rad_s
            .iter()
            .map(|&s| problem.solve_cases(s, &cases))
            .collect::<Result<_>>()?;
        self.solves
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let mut columns = self
            .columns(&rotor, &readings, cases.len(), |s, c| &solutions[s][c])
            .into_iter();
        Ok(Parts {
            gravity: columns.next().unwrap_or_default(),
            unbalance: columns.collect(),
            stations,
        })
    }

    /// Weighted residuals with the unbalance projected out, and the fitted unbalance
    /// coefficients (two per disk: at 0° and at 90°).
    fn projected(&self, cracks: &[Crack], extra: &[f64]) -> Result<(Vec<f64>, Vec<f64>, Parts)> {
        let parts = self.parts(cracks, extra)?;
        let n = self.data.points.len();
        let m = parts.unbalance.len();
        // real rows: (re, im) of each point, weighted
        let mut b = DVector::<f64>::zeros(2 * n);
        let mut a = DMatrix::<f64>::zeros(2 * n, m);
        for (i, &(_, _, _, _, measured, sigma)) in self.data.points.iter().enumerate() {
            let r = (measured - parts.gravity[i]) / sigma;
            b[2 * i] = r.re;
            b[2 * i + 1] = r.im;
            for (j, col) in parts.unbalance.iter().enumerate() {
                let v = col[i] / sigma;
                a[(2 * i, j)] = v.re;
                a[(2 * i + 1, j)] = v.im;
            }
        }
        let u = if m > 0 {
            let svd = a.clone().svd(true, true);
            svd.solve(&b, 1e-12)
                .map_err(|e| Error::numerical("variable projection", e.to_string()))?
        } else {
            DVector::zeros(0)
        };
        let r = &b - &a * &u;
        let mut r: Vec<f64> = r.iter().copied().collect();
        if let Some(standstill) = self.standstill {
            r.extend(standstill.residuals(cracks)?);
        }
        Ok((r, u.iter().copied().collect(), parts))
    }

    /// Projected residuals at `p`: `cracks` cracks' three parameters each, then the model
    /// unknowns.
    fn residuals_of(&self, p: &[f64], cracks: usize) -> Result<Vec<f64>> {
        Ok(self.projected(&cracks_of(p, cracks), &p[3 * cracks..])?.0)
    }

    /// Central differences of the projected residuals (1e-3 in the cracks' parameters, 1e-4 in
    /// the model unknowns), kept inside `lo`..`hi`: the columns of the parameters `which`.
    fn difference_columns(
        &self,
        p: &[f64],
        cracks: usize,
        (lo, hi): (&[f64], &[f64]),
        which: &[usize],
    ) -> Result<Vec<Vec<f64>>> {
        which
            .par_iter()
            .map(|&k| {
                let step = if k < 3 * cracks { 1e-3 } else { 1e-4 };
                let mut plus = p.to_vec();
                let mut minus = p.to_vec();
                plus[k] = (p[k] + step).min(hi[k]);
                minus[k] = (p[k] - step).max(lo[k]);
                let (rp, rm) = (
                    self.residuals_of(&plus, cracks)?,
                    self.residuals_of(&minus, cracks)?,
                );
                let h = plus[k] - minus[k];
                Ok(rp.iter().zip(&rm).map(|(a, b)| (a - b) / h).collect())
            })
            .collect()
    }
}

/// One crack's (x/L, α/R, θ \[rad\]).
type Crack = (f64, f64, f64);
/// A local fit's parameters and χ².
type Solution = (Vec<f64>, f64);
/// The x/L interval a crack is kept in.
type Span = (f64, f64);

/// The `count` cracks at the head of a parameter vector.
fn cracks_of(p: &[f64], count: usize) -> Vec<Crack> {
    (0..count)
        .map(|c| (p[3 * c], p[3 * c + 1], p[3 * c + 2]))
        .collect()
}

/// Box bounds of the parameter vector: one crack per interval of `spans` (x/L from, to), then
/// the model unknowns.
fn bounds_of(
    base: &RotorDefinition,
    options: &OrderFitOptions,
    spans: &[(f64, f64)],
) -> (Vec<f64>, Vec<f64>) {
    let (_, xlo, xhi) = extras(base, options);
    let (mut lo, mut hi) = (Vec::new(), Vec::new());
    for &(from, to) in spans {
        // the orientation is periodic: a box of two turns keeps the fit off its ends
        lo.extend([from, 0.01, -std::f64::consts::TAU]);
        hi.extend([to, options.max_depth_ratio, 2.0 * std::f64::consts::TAU]);
    }
    lo.extend(xlo);
    hi.extend(xhi);
    (lo, hi)
}

/// The whole shaft for one crack.
const ONE_SPAN: [(f64, f64); 1] = [(0.01, 0.99)];

/// Two cracks apart: each keeps to its side of the midpoint between their starts (so that the
/// mesh can give each its own element and the two do not swap).
fn two_spans(a: f64, b: f64) -> [(f64, f64); 2] {
    let mid = 0.5 * (a + b);
    [(0.01, mid - 0.01), (mid + 0.01, 0.99)]
}

/// A fit as argmin sees it: `cracks` cracks lead the parameter vector, kept in `lo`..`hi`.
struct Fit<'a, 'b> {
    forward: &'b Forward<'a>,
    cracks: usize,
    lo: Vec<f64>,
    hi: Vec<f64>,
}

impl argmin::core::Operator for Fit<'_, '_> {
    type Param = Vec<f64>;
    type Output = Vec<f64>;
    fn apply(&self, p: &Vec<f64>) -> std::result::Result<Vec<f64>, argmin::core::Error> {
        Ok(self.forward.residuals_of(p, self.cracks)?)
    }
}

impl argmin::core::Jacobian for Fit<'_, '_> {
    type Param = Vec<f64>;
    type Jacobian = Vec<Vec<f64>>;
    fn jacobian(&self, p: &Vec<f64>) -> std::result::Result<Vec<Vec<f64>>, argmin::core::Error> {
        Ok(self
            .forward
            .jacobian_of(p, self.cracks, &self.lo, &self.hi)?)
    }
}

impl Fit<'_, '_> {
    /// Bounded LM from `start`: (p, χ²).
    fn run(self, start: Vec<f64>) -> Result<(Vec<f64>, f64)> {
        let bounds = (self.lo.clone(), self.hi.clone());
        lm::fit_bounded(self, bounds, start, 40)
    }
}

/// Bounded LM of `forward` with one crack per span of `spans` from `start`: (p, χ²).
fn local_fit(forward: &Forward, start: Vec<f64>, spans: &[(f64, f64)]) -> Result<(Vec<f64>, f64)> {
    let (lo, hi) = bounds_of(forward.base, forward.options, spans);
    Fit {
        forward,
        cracks: spans.len(),
        lo,
        hi,
    }
    .run(start)
}

/// σ of every parameter at `p` (one crack per span of `spans`): the Cramér–Rao bound.
fn deviations(forward: &Forward, p: &[f64], spans: &[(f64, f64)]) -> Result<Vec<f64>> {
    let (lo, hi) = bounds_of(forward.base, forward.options, spans);
    let jac = forward.jacobian_of(p, spans.len(), &lo, &hi)?;
    Ok(super::standard_deviations(&jac, p.len()))
}

/// Places of the equivalent-load scan tried by the crack fit.
const CANDIDATE_PLACES: usize = 3;
/// Of the second crack's candidate places, those whose best grid point starts a two-crack fit.
const TWO_CRACK_STARTS: usize = 2;

fn chi2(r: &[f64]) -> f64 {
    r.iter().map(|v| v * v).sum()
}

/// Fit a crack (and the unbalance) of `base` to `tracks`.
pub fn run(
    base: &RotorDefinition,
    tracks: &OrderTracks,
    options: &OrderFitOptions,
) -> Result<OrderIdentification> {
    if !base.cracks.is_empty() {
        return Err(Error::invalid(
            "model cracks",
            base.cracks.len(),
            "the identification model must be the healthy rotor (no cracks in the model file)",
        ));
    }
    if !(options.change_weight.is_finite() && options.change_weight >= 0.0) {
        return Err(Error::invalid(
            "change_weight",
            options.change_weight,
            "must be finite and >= 0",
        ));
    }
    if !(options.std_floor_m.is_finite() && options.std_floor_m >= 0.0) {
        return Err(Error::invalid(
            "std_floor_m",
            options.std_floor_m,
            "must be finite and >= 0",
        ));
    }
    if !(1..=16).contains(&options.max_order) {
        return Err(Error::invalid(
            "max_order",
            options.max_order,
            "must be in 1..=16",
        ));
    }
    if options.grid_positions < 2 || options.grid_depths < 1 || options.grid_orientations < 1 {
        return Err(Error::invalid(
            "grid",
            format!(
                "{} × {} × {}",
                options.grid_positions, options.grid_depths, options.grid_orientations
            ),
            "at least 2 positions, 1 depth and 1 orientation",
        ));
    }
    let data = Data::new(
        tracks,
        options.max_order,
        options.std_floor_m,
        options.change_weight,
    )?
    .thinned(options.max_speeds);
    let healthy_rotor = Rotor::new(base.clone())?;
    let mut warnings = Vec::new();
    let standstill = match &options.frequencies {
        Some(given) => {
            let (s, w) = Standstill::new(&healthy_rotor, given, options)?;
            warnings.extend(w);
            Some(s)
        }
        None => None,
    };
    let frequencies = standstill.as_ref().map_or(0, Standstill::count);
    let residual_count = 2 * data.points.len() + frequencies;
    let speeds = data.speeds_rad_s.len();
    let full = Forward {
        base,
        data,
        options,
        solves: Default::default(),
        standstill: standstill.as_ref(),
    };
    let coarse = Forward {
        base,
        data: full.data.thinned(options.global_speeds),
        options,
        solves: Default::default(),
        standstill: standstill.as_ref(),
    };
    // healthy: the unbalance alone (and the model unknowns, fitted on it)
    let (extra0, _, _) = extras(base, options);
    let n_extra = extra0.len();
    let extra0 = if n_extra > 0 {
        local_fit(&full, extra0, &[])?.0
    } else {
        extra0
    };
    let (r0, u0, parts0) = full.projected(&[], &extra0)?;
    let chi2_0 = chi2(&r0);
    // global stage: where (equivalent loads on the healthy rotor with the model unknowns as
    // fitted), then depth × orientation there on a subset of the speeds
    let (scan_def, scan_damping) = full.model(&extra0);
    let scan = equivalent_load_scan(&scan_def, &full.data, options.max_order, scan_damping)?;
    let starts = global_starts(&coarse, &scan, &[], &extra0)?;
    let mut solutions: Vec<Solution> = starts
        .into_iter()
        .filter_map(|s| local_fit(&full, s, &ONE_SPAN).ok())
        .collect();
    if solutions.is_empty() {
        return Err(Error::numerical("order fit", "every local fit failed"));
    }
    solutions.sort_by(|a, b| a.1.total_cmp(&b.1));
    let n = residual_count as f64;
    let k_unbalance = parts0.unbalance.len() as f64;
    let k_model = k_unbalance + n_extra as f64;
    let bic_0 = chi2_0 + k_model * n.ln();
    let chi2_1 = solutions[0].1;
    let bic_1 = chi2_1 + (3.0 + k_model) * n.ln();
    let healthy = options.cracks == CrackCount::Auto && bic_0 <= bic_1;
    // a second crack: always with `Two`; with `Auto` when one crack leaves a misfit beyond
    // the noise (χ² more than 3σ above its expectation, σ = √(2·dof))
    let dof_1 = (n - 3.0 - k_model).max(1.0);
    let misfit_left = chi2_1 > dof_1 + 3.0 * (2.0 * dof_1).sqrt();
    let mut two: Option<(Vec<Solution>, [Span; 2])> = None;
    if options.cracks == CrackCount::Two
        || (options.cracks == CrackCount::Auto && !healthy && misfit_left)
    {
        let first = &solutions[0].0[..3];
        let starts = global_starts(&coarse, &scan, first, &extra0)?;
        let mut fits: Vec<(Vec<f64>, f64, [Span; 2])> = starts
            .into_iter()
            .take(TWO_CRACK_STARTS)
            .filter_map(|s| {
                let spans = two_spans(s[0], s[3]);
                local_fit(&full, s, &spans).ok().map(|(p, c)| (p, c, spans))
            })
            .collect();
        fits.sort_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((_, chi2_2, spans)) = fits.first().cloned() {
            // with model error a second crack absorbs misfit: it must pay its BIC penalty with
            // χ² scaled by the two-crack fit's χ²/dof (quasi-likelihood), not only raw,
            let dof_2 = (n - 6.0 - k_model).max(1.0);
            let scale = (chi2_2 / dof_2).max(1.0);
            let gain = (chi2_1 - chi2_2) / scale;
            // and it must explain at least half of what one crack leaves above the noise: a
            // model error (bearings, mesh) leaves a misfit that a second crack only nibbles at
            let explains = chi2_1 - chi2_2 >= 0.5 * (chi2_1 - dof_1);
            if options.cracks == CrackCount::Two || (gain > 3.0 * n.ln() && explains) {
                // only solutions of the best fit's arrangement are alternatives of it
                let same: Vec<Solution> = fits
                    .into_iter()
                    .filter(|f| f.2 == spans)
                    .map(|f| (f.0, f.1))
                    .collect();
                two = Some((same, spans));
            } else if options.cracks == CrackCount::Auto {
                warnings.push(format!(
                    "a second crack lowers χ² only from {chi2_1:.1} to {chi2_2:.1} ({gain:.1} \
                     after scaling by the misfit, χ²/dof {scale:.2}; BIC penalty {:.1}): it \
                     would absorb model error rather than explain the data, so one crack is \
                     reported",
                    3.0 * n.ln()
                ));
            }
        }
        if options.cracks == CrackCount::Two && two.is_none() {
            return Err(Error::numerical("order fit", "every two-crack fit failed"));
        }
    }
    let (fits, spans): (Vec<Solution>, Vec<Span>) = match &two {
        Some((f, spans)) => (f.clone(), spans.to_vec()),
        None => (solutions.clone(), ONE_SPAN.to_vec()),
    };
    let cracks = spans.len();
    let (best_p, best_chi2) = fits[0].clone();
    let estimates = |p: &[f64], std: &[f64]| -> Vec<CrackEstimate> {
        (0..cracks)
            .map(|c| {
                super::crack_estimate(
                    (p[3 * c], p[3 * c + 1], p[3 * c + 2]),
                    (std[3 * c], std[3 * c + 1], std[3 * c + 2]),
                )
            })
            .collect()
    };
    let best_std = deviations(&full, &best_p, &spans)?;
    let best = estimates(&best_p, &best_std);
    let threshold = best_chi2 + CHI2_95[3 * cracks - 1];
    let mut alternatives = Vec::new();
    for (p, c) in fits.iter().skip(1) {
        let apart = (0..cracks).any(|k| (p[3 * k] - best_p[3 * k]).abs() > 0.02);
        if *c <= threshold && apart {
            let found = estimates(p, &deviations(&full, p, &spans)?);
            alternatives.push(OrderAlternative {
                crack: found[0].clone(),
                cracks: found,
                chi2: *c,
            });
        }
    }
    let (_, u, parts) = if healthy {
        (r0.clone(), u0.clone(), parts0)
    } else {
        full.projected(&cracks_of(&best_p, cracks), &best_p[3 * cracks..])?
    };
    // the model unknowns as fitted, with their σ (of the cracked fit; of the healthy one when
    // no crack is reported)
    let (extra, extra_std): (Vec<f64>, Vec<f64>) = if healthy {
        let std = if n_extra > 0 {
            deviations(&full, &extra0, &[])?
        } else {
            Vec::new()
        };
        (extra0.clone(), std)
    } else {
        (
            best_p[3 * cracks..].to_vec(),
            best_std[3 * cracks..].to_vec(),
        )
    };
    let mut e = 0;
    let bearing_scales: Vec<(f64, f64)> = if options.fit_bearings {
        let v = (0..base.bearings.len())
            .map(|b| (extra[b], extra_std[b]))
            .collect();
        e = base.bearings.len();
        v
    } else {
        Vec::new()
    };
    let damping_ratio = options.fit_damping.then(|| (extra[e], extra_std[e]));
    let unbalance = parts
        .stations
        .iter()
        .enumerate()
        .map(|(j, name)| {
            let z = c64::new(u[2 * j], u[2 * j + 1]);
            UnbalanceEstimate {
                station: name.clone(),
                amount_kg_m: z.norm(),
                phase_deg: z.arg().to_degrees(),
            }
        })
        .collect();
    let final_chi2 = if healthy { chi2_0 } else { best_chi2 };
    let parameters = if healthy { 0.0 } else { 3.0 * cracks as f64 } + k_model;
    let dof = (n - parameters).max(1.0);
    if final_chi2 / dof > 4.0 {
        warnings.push(format!(
            "the residuals are {:.1} times the stated noise: the model does not explain the data \
             (bearings, damping, mesh) or the noise is understated; the standard deviations assume \
             the stated noise",
            (final_chi2 / dof).sqrt()
        ));
    }
    let mut model_selection = Vec::new();
    if options.cracks == CrackCount::Auto {
        model_selection.push(super::ModelChoice {
            cracks: 0,
            chi2: chi2_0,
            bic: bic_0,
        });
        model_selection.push(super::ModelChoice {
            cracks: 1,
            chi2: chi2_1,
            bic: bic_1,
        });
        if let Some((f, _)) = &two {
            model_selection.push(super::ModelChoice {
                cracks: 2,
                chi2: f[0].1,
                bic: f[0].1 + (6.0 + k_model) * n.ln(),
            });
        }
    }
    Ok(OrderIdentification {
        cracks: if healthy { Vec::new() } else { best },
        unbalance,
        bearing_scales,
        damping_ratio,
        alternatives: if healthy { Vec::new() } else { alternatives },
        chi2: final_chi2,
        residual_rms: (final_chi2 / n).sqrt(),
        residuals: residual_count,
        frequencies,
        speeds,
        forward_solves: full.solves.load(std::sync::atomic::Ordering::Relaxed)
            + coarse.solves.load(std::sync::atomic::Ordering::Relaxed),
        model_selection,
        warnings,
    })
}

/// Starts of the local fits of one more crack beside the `fixed` ones (their parameters, three
/// each): the candidate places of the equivalent-load `scan` (its local minima first, then its
/// best elements, each at least 0.1 L from the others and from the fixed cracks; a grid of
/// positions when the data hold no order above 1X), and at each the best depth × orientation of
/// the global grid on `coarse`'s speeds. Each start holds the cracks in axial order, then the
/// model unknowns `extra`; the starts come best first.
fn global_starts(
    coarse: &Forward,
    scan: &[(f64, f64)],
    fixed: &[f64],
    extra: &[f64],
) -> Result<Vec<Vec<f64>>> {
    let options = coarse.options;
    let taken: Vec<f64> = fixed.chunks(3).map(|c| c[0]).collect();
    let mut places: Vec<(f64, f64)> = (0..scan.len())
        .filter(|&i| {
            let c = scan[i].1;
            (i == 0 || scan[i - 1].1 >= c) && (i + 1 == scan.len() || scan[i + 1].1 >= c)
        })
        .map(|i| scan[i])
        .collect();
    places.sort_by(|a, b| a.1.total_cmp(&b.1));
    let mut by_cost = scan.to_vec();
    by_cost.sort_by(|a, b| a.1.total_cmp(&b.1));
    let far = |x: f64, from: &[f64]| from.iter().all(|c| (c - x).abs() >= 0.1);
    let mut candidates: Vec<f64> = Vec::new();
    for (x, _) in places.iter().chain(&by_cost) {
        if candidates.len() == CANDIDATE_PLACES {
            break;
        }
        if far(*x, &candidates) && far(*x, &taken) {
            candidates.push(*x);
        }
    }
    if candidates.is_empty() {
        // orders above 1X missing: a plain grid of positions
        candidates = (0..options.grid_positions)
            .map(|i| 0.04 + 0.92 * i as f64 / (options.grid_positions - 1) as f64)
            .filter(|x| far(*x, &taken))
            .collect();
    }
    let cracks = taken.len() + 1;
    let mut grid = Vec::new();
    for &x in &candidates {
        for j in 0..options.grid_depths {
            let d = options.max_depth_ratio * (j + 1) as f64 / (options.grid_depths + 1) as f64;
            for k in 0..options.grid_orientations {
                let theta = std::f64::consts::TAU * k as f64 / options.grid_orientations as f64;
                let mut all: Vec<[f64; 3]> = fixed.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
                all.push([x, d, theta]);
                all.sort_by(|a, b| a[0].total_cmp(&b[0]));
                let mut p: Vec<f64> = all.concat();
                p.extend_from_slice(extra);
                grid.push((x, p));
            }
        }
    }
    let costs: Vec<(f64, f64, Vec<f64>)> = grid
        .into_par_iter()
        .map(|(x, p)| {
            let c = coarse
                .residuals_of(&p, cracks)
                .map(|r| chi2(&r))
                .unwrap_or(f64::INFINITY);
            (x, c, p)
        })
        .collect();
    // the best (depth, orientation) at each candidate place
    let mut starts: Vec<(f64, Vec<f64>)> = Vec::new();
    for &x in &candidates {
        if let Some((_, c, p)) = costs
            .iter()
            .filter(|(at, _, _)| *at == x)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            && c.is_finite()
        {
            starts.push((*c, p.clone()));
        }
    }
    if starts.is_empty() {
        return Err(Error::unsolvable(
            "no crack of the global grid gives a model solution (check the speeds against the \
             model's critical speeds and the damping)",
        ));
    }
    starts.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(starts.into_iter().map(|(_, p)| p).collect())
}
