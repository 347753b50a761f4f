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
//! ([`super::lm`]) on all the data, with central-difference Jacobians of the projected
//! residuals. **Uncertainty**: $(J^TJ)^{-1}$ of the projected residuals at the
//! solution, the Cramér–Rao bound of the data at the stated noise (the unbalance's uncertainty
//! is in it, eliminated); other local solutions within the 95 % χ² quantile are listed.
//! **Healthy rotors**: with [`CrackCount::Auto`] the fit without a crack (unbalance only) and
//! with one are compared by the Bayesian information criterion.
//!
//! **Model error.** Bearings and damping are rarely known well: `fit_bearings` adds one
//! stiffness scale per bearing and `fit_damping` the damping ratio as unknowns, fitted first on
//! the healthy model (the 1X resonance fixes them) and then with the crack.
//!
//! What this does not yet do: two cracks, frequencies and orders in one fit, and Jacobians by the
//! implicit function theorem on the balance (central differences are used).

use argmin::core::{Executor, State};
use faer::c64;
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use serde::Serialize;

use super::{CHI2_95, CrackCount, CrackEstimate, lm};
use crate::analysis::harmonic_balance::{
    DEFAULT_HARMONICS, HarmonicBalanceOptions, LoadCase, Problem,
};
use crate::analysis::order_tracks::{Direction, OrderTracks};
use crate::analysis::stations::{self, Probe};
use crate::analysis::unbalance::Unbalance;
use crate::error::{Error, Result};
use crate::model::definition::{CrackDefinition, RotorDefinition};
use crate::model::rotor::Rotor;
use crate::units::rad_s_of_rpm;

/// Options of a fit to order tracks.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderFitOptions {
    /// Highest order used (1X … this).
    pub max_order: u32,
    /// Harmonics of the balance.
    pub harmonics: usize,
    /// Structural damping ratio of the model.
    pub damping_ratio: f64,
    /// One crack, or `Auto` (none or one, by BIC). Two cracks are not fitted from orders yet.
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
    /// Its crack.
    pub crack: CrackEstimate,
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
    /// Residuals (two per vector).
    pub residuals: usize,
    /// Distinct speeds of the data.
    pub speeds: usize,
    /// Model solves (one rotor, every speed, three load cases each).
    pub forward_solves: usize,
    /// The crack-count candidates (with `Auto`), χ² and BIC each.
    pub model_selection: Vec<super::ModelChoice>,
    /// Remarks.
    pub warnings: Vec<String>,
}

/// Where a tracks sensor reads on a built rotor.
enum Reading {
    Node(usize),
    Probe(Probe),
}

/// Where each of `sensors` reads on `rotor`: a station of the same name, else a probe at its
/// position.
fn readings(rotor: &Rotor, sensors: &[(String, Option<f64>)]) -> Result<Vec<Reading>> {
    let named = stations::named(rotor);
    sensors
        .iter()
        .map(|(name, position)| {
            if let Some(st) = named.iter().find(|s| s.name == *name) {
                Ok(Reading::Node(st.node))
            } else if let Some(x) = position {
                Ok(Reading::Probe(Probe::at(rotor, *x)?))
            } else {
                Err(Error::MeasurementFile(format!(
                    "sensor {name} is no station of the model ({}) and has no position_m",
                    named
                        .iter()
                        .map(|s| s.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                )))
            }
        })
        .collect()
}

/// The reading in direction `d` of a complex vector on the free DOFs given by `x(dof)`.
fn read_at(rotor: &Rotor, reading: &Reading, d: Direction, x: impl Fn(usize) -> c64) -> c64 {
    match reading {
        Reading::Node(n) => rotor.reduced(*n, d.index()).map_or(c64::new(0.0, 0.0), x),
        Reading::Probe(p) => {
            let v: Vec<c64> = (0..rotor.dof_count()).map(x).collect();
            let re: Vec<f64> = v.iter().map(|z| z.re).collect();
            let im: Vec<f64> = v.iter().map(|z| z.im).collect();
            c64::new(
                p.displacement_m(&re)[d.index()],
                p.displacement_m(&im)[d.index()],
            )
        }
    }
}

/// Equivalent loads (Bachschmid, Pennacchi & Vania, JSV 2002): a crack in element e acts on the
/// healthy rotor, at 2X and above, as a self-equilibrated load $\mathcal T G_k$ on the element's
/// DOFs, nearly constant over speed while the weight drives the breathing. For every element
/// and order k ≥ 2, $G_k \in \mathbb C^4$ is fitted by linear least squares to the data; the
/// misfit against the element (χ² summed over the orders) locates the crack without knowing its
/// depth or orientation. Returns (element centre as a fraction of the length, χ²), by element.
fn equivalent_load_scan(
    base: &RotorDefinition,
    data: &Data,
    options: &OrderFitOptions,
) -> Result<Vec<(f64, f64)>> {
    let orders: Vec<usize> = (2..=options.max_order as usize).collect();
    if orders.is_empty() {
        return Ok(Vec::new());
    }
    let rotor = Rotor::new(base.clone())?;
    let readings = readings(&rotor, &data.sensors)?;
    let hb = HarmonicBalanceOptions::new(Vec::new(), options.damping_ratio);
    let problem = Problem::new(&rotor, &hb)?;
    let elements = rotor.element_count();
    let channels = 2 * readings.len();
    // response[s][order][e][channel][j]: the order vector at a sensor channel of the unit load
    // T e_j on element e
    let response: Vec<Vec<Vec<Vec<[c64; 4]>>>> = data
        .speeds_rad_s
        .par_iter()
        .map(|&speed| -> Result<Vec<Vec<Vec<[c64; 4]>>>> {
            let mut by_order = Vec::with_capacity(orders.len());
            for &k in &orders {
                let lu = problem.factor_harmonic(speed, k)?;
                let mut by_element = Vec::with_capacity(elements);
                for e in 0..elements {
                    let t = crate::crack::element::equilibrium_matrix(
                        rotor.nodes_m[e + 1] - rotor.nodes_m[e],
                    );
                    let mut at = vec![[c64::new(0.0, 0.0); 4]; channels];
                    for j in 0..4 {
                        let mut f = vec![c64::new(0.0, 0.0); rotor.dof_count()];
                        for a in 0..8 {
                            if let Some(r) = rotor.reduced(e + a / 4, a % 4) {
                                f[r] += c64::new(t[(a, j)], 0.0);
                            }
                        }
                        lu.solve_in_place(&mut f);
                        for (c, reading) in readings.iter().enumerate() {
                            for d in [Direction::V, Direction::W] {
                                at[2 * c + d.index()][j] =
                                    read_at(&rotor, reading, d, |dof| f[dof] * 2.0);
                            }
                        }
                    }
                    by_element.push(at);
                }
                by_order.push(by_element);
            }
            Ok(by_order)
        })
        .collect::<Result<_>>()?;
    let out = (0..elements)
        .into_par_iter()
        .map(|e| {
            let mut total = 0.0;
            for (ki, &k) in orders.iter().enumerate() {
                let rows: Vec<_> = data.points.iter().filter(|p| p.3 == k).collect();
                if rows.is_empty() {
                    continue;
                }
                let a = DMatrix::<c64>::from_fn(rows.len(), 4, |i, j| {
                    let p = rows[i];
                    response[p.0][ki][e][2 * p.1 + p.2.index()][j] / p.5
                });
                let b = DVector::<c64>::from_fn(rows.len(), |i, _| rows[i].4 / rows[i].5);
                let g = a
                    .clone()
                    .svd(true, true)
                    .solve(&b, 1e-12)
                    .unwrap_or_else(|_| DVector::zeros(4));
                total += (&b - &a * g).iter().map(|v| v.norm_sqr()).sum::<f64>();
            }
            let centre =
                0.5 * (rotor.nodes_m[e] + rotor.nodes_m[e + 1]) / rotor.definition.length_m;
            (centre, total)
        })
        .collect();
    Ok(out)
}

/// The data as the fit uses them.
struct Data {
    speeds_rad_s: Vec<f64>,
    /// (speed index, sensor index, direction, order, measured vector, σ)
    points: Vec<(usize, usize, Direction, usize, c64, f64)>,
    /// per sensor: its name and position (if given)
    sensors: Vec<(String, Option<f64>)>,
}

impl Data {
    fn new(tracks: &OrderTracks, options: &OrderFitOptions) -> Result<Self> {
        let mut speeds: Vec<f64> = tracks
            .points
            .iter()
            .filter(|p| p.order <= options.max_order)
            .map(|p| p.speed_rpm)
            .collect();
        speeds.sort_by(f64::total_cmp);
        speeds.dedup();
        if speeds.is_empty() {
            return Err(Error::MeasurementFile(format!(
                "the tracks hold no vector of order 1..={}",
                options.max_order
            )));
        }
        let sensors: Vec<(String, Option<f64>)> = tracks
            .sensors
            .iter()
            .map(|s| (s.name.clone(), s.position_m))
            .collect();
        let mut points = Vec::new();
        for p in tracks
            .points
            .iter()
            .filter(|p| p.order <= options.max_order)
        {
            // the noise, and the steady-state model's error on a run-up: the vector lags its
            // steady state by about its change over one window (module docs)
            let sigma = p
                .std_m
                .max(options.std_floor_m)
                .hypot(options.change_weight * p.change_m);
            if sigma.is_nan() || sigma <= 0.0 {
                return Err(Error::MeasurementFile(format!(
                    "{} {} {}X at {} rpm has std_m = 0: give every point a noise estimate (or a \
                     floor, --orders-std-m)",
                    p.sensor,
                    p.direction.name(),
                    p.order,
                    p.speed_rpm
                )));
            }
            let s = speeds.partition_point(|v| *v < p.speed_rpm);
            let sensor = sensors
                .iter()
                .position(|(n, _)| *n == p.sensor)
                .expect("validated tracks list every sensor");
            points.push((s, sensor, p.direction, p.order as usize, p.vector(), sigma));
        }
        Ok(Self {
            speeds_rad_s: speeds.into_iter().map(rad_s_of_rpm).collect(),
            points,
            sensors,
        })
    }

    /// The same data at every `step`-th speed only.
    fn thinned(&self, count: usize) -> Self {
        let n = self.speeds_rad_s.len();
        if count == 0 || n <= count {
            return Self {
                speeds_rad_s: self.speeds_rad_s.clone(),
                points: self.points.clone(),
                sensors: self.sensors.clone(),
            };
        }
        let keep: Vec<usize> = (0..count)
            .map(|i| (i * (n - 1)) / (count - 1).max(1))
            .collect();
        let mut index = vec![None; n];
        for (new, &old) in keep.iter().enumerate() {
            index[old] = Some(new);
        }
        Self {
            speeds_rad_s: keep.iter().map(|&i| self.speeds_rad_s[i]).collect(),
            points: self
                .points
                .iter()
                .filter_map(|p| index[p.0].map(|s| (s, p.1, p.2, p.3, p.4, p.5)))
                .collect(),
            sensors: self.sensors.clone(),
        }
    }
}

/// The model side of the fit. Its parameter vector is the crack's (x/L, α/R, θ), when fitted,
/// then the model unknowns: one stiffness scale per bearing (`fit_bearings`), the damping
/// ratio (`fit_damping`).
struct Forward<'a> {
    base: &'a RotorDefinition,
    data: Data,
    options: &'a OrderFitOptions,
    solves: std::sync::atomic::AtomicUsize,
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

    fn rotor(&self, crack: Option<(f64, f64, f64)>, extra: &[f64]) -> Result<(Rotor, f64)> {
        let (mut def, damping) = self.model(extra);
        if let Some((x, d, theta)) = crack {
            def.cracks.push(CrackDefinition {
                position_m: x * def.length_m,
                depth_ratio: d,
                orientation_rad: theta,
            });
        }
        Ok((Rotor::new(def)?, damping))
    }

    fn parts(&self, crack: Option<(f64, f64, f64)>, extra: &[f64]) -> Result<Parts> {
        let (rotor, damping) = self.rotor(crack, extra)?;
        let named = stations::named(&rotor);
        let readings = readings(&rotor, &self.data.sensors)?;
        let disks: Vec<(String, usize)> = named
            .iter()
            .filter(|s| s.bearing.is_none())
            .map(|s| (s.name.clone(), s.node))
            .collect();
        let mut hb = HarmonicBalanceOptions::new(Vec::new(), damping);
        hb.harmonics = self.options.harmonics.max(self.options.max_order as usize);
        let problem = Problem::new(&rotor, &hb)?;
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
        let solutions: Vec<Vec<_>> = self
            .data
            .speeds_rad_s
            .iter()
            .map(|&s| problem.solve_cases(s, &cases))
            .collect::<Result<_>>()?;
        self.solves
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let read =
            |sol: &crate::analysis::harmonic_balance::PeriodicSolution,
             sensor: usize,
             d: Direction,
             k: usize|
             -> c64 { read_at(&rotor, &readings[sensor], d, |dof| sol.order(dof, k)) };
        let column = |case: usize| -> Vec<c64> {
            self.data
                .points
                .iter()
                .map(|&(s, sensor, d, k, _, _)| read(&solutions[s][case], sensor, d, k))
                .collect()
        };
        Ok(Parts {
            gravity: column(0),
            unbalance: (1..cases.len()).map(column).collect(),
            stations: disks.into_iter().map(|(n, _)| n).collect(),
        })
    }

    /// Weighted residuals with the unbalance projected out, and the fitted unbalance
    /// coefficients (two per disk: at 0° and at 90°).
    fn projected(
        &self,
        crack: Option<(f64, f64, f64)>,
        extra: &[f64],
    ) -> Result<(Vec<f64>, Vec<f64>, Parts)> {
        let parts = self.parts(crack, extra)?;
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
        Ok((
            r.iter().copied().collect(),
            u.iter().copied().collect(),
            parts,
        ))
    }

    /// Projected residuals at `p`: the crack's three parameters first when `cracked`, then the
    /// model unknowns.
    fn residuals_of(&self, p: &[f64], cracked: bool) -> Result<Vec<f64>> {
        if cracked {
            Ok(self.projected(Some((p[0], p[1], p[2])), &p[3..])?.0)
        } else {
            Ok(self.projected(None, p)?.0)
        }
    }

    fn residuals(&self, p: &[f64]) -> Result<Vec<f64>> {
        self.residuals_of(p, true)
    }

    /// Central differences of the projected residuals (1e-3 in every parameter's unit).
    fn jacobian_of(&self, p: &[f64], cracked: bool) -> Result<Vec<Vec<f64>>> {
        let (lo, hi) = bounds_of(self.base, self.options, cracked);
        let columns: Vec<Vec<f64>> = (0..p.len())
            .into_par_iter()
            .map(|k| {
                let steps = vec![if k >= 3 || !cracked { 1e-4 } else { 1e-3 }; p.len()];
                let mut plus = p.to_vec();
                let mut minus = p.to_vec();
                plus[k] = (p[k] + steps[k]).min(hi[k]);
                minus[k] = (p[k] - steps[k]).max(lo[k]);
                let (rp, rm) = (
                    self.residuals_of(&plus, cracked)?,
                    self.residuals_of(&minus, cracked)?,
                );
                let h = plus[k] - minus[k];
                Ok(rp.iter().zip(&rm).map(|(a, b)| (a - b) / h).collect())
            })
            .collect::<Result<_>>()?;
        let rows = columns[0].len();
        Ok((0..rows)
            .map(|i| columns.iter().map(|c| c[i]).collect())
            .collect())
    }
}

/// Box bounds of the parameter vector (crack first when `cracked`, then the model unknowns).
fn bounds_of(
    base: &RotorDefinition,
    options: &OrderFitOptions,
    cracked: bool,
) -> (Vec<f64>, Vec<f64>) {
    let (_, xlo, xhi) = extras(base, options);
    let (mut lo, mut hi) = if cracked {
        // the orientation is periodic: a box of two turns keeps the fit off its ends
        (
            vec![0.01, 0.01, -std::f64::consts::TAU],
            vec![0.99, options.max_depth_ratio, 2.0 * std::f64::consts::TAU],
        )
    } else {
        (Vec::new(), Vec::new())
    };
    lo.extend(xlo);
    hi.extend(xhi);
    (lo, hi)
}

/// The fit as argmin sees it (`cracked`: the crack's parameters lead the vector).
struct ArgminForward<'a, 'b>(&'b Forward<'a>, bool);

impl argmin::core::Operator for ArgminForward<'_, '_> {
    type Param = Vec<f64>;
    type Output = Vec<f64>;
    fn apply(&self, p: &Vec<f64>) -> std::result::Result<Vec<f64>, argmin::core::Error> {
        Ok(self.0.residuals_of(p, self.1)?)
    }
}

impl argmin::core::Jacobian for ArgminForward<'_, '_> {
    type Param = Vec<f64>;
    type Jacobian = Vec<Vec<f64>>;
    fn jacobian(&self, p: &Vec<f64>) -> std::result::Result<Vec<Vec<f64>>, argmin::core::Error> {
        Ok(self.0.jacobian_of(p, self.1)?)
    }
}

/// Bounded LM of `forward` from `start` (`cracked` as in [`ArgminForward`]): (p, χ²).
fn local_fit(forward: &Forward, start: Vec<f64>, cracked: bool) -> Result<(Vec<f64>, f64)> {
    let (lo, hi) = bounds_of(forward.base, forward.options, cracked);
    let solver = lm::BoundedLevenbergMarquardt::new(lo, hi);
    let result = Executor::new(ArgminForward(forward, cracked), solver)
        .configure(|st| st.param(start).max_iters(40))
        .run()
        .map_err(|e| match e.downcast::<Error>() {
            Ok(ours) => ours,
            Err(other) => Error::numerical("Levenberg-Marquardt", other.to_string()),
        })?;
    let state = result.state();
    let p = state
        .get_best_param()
        .cloned()
        .ok_or_else(|| Error::numerical("Levenberg-Marquardt", "no solution"))?;
    Ok((p, state.get_best_cost()))
}

/// Places of the equivalent-load scan tried by the crack fit.
const CANDIDATE_PLACES: usize = 3;

fn chi2(r: &[f64]) -> f64 {
    r.iter().map(|v| v * v).sum()
}

/// Fit a crack (and the unbalance) of `base` to `tracks`.
pub fn run(
    base: &RotorDefinition,
    tracks: &OrderTracks,
    options: &OrderFitOptions,
) -> Result<OrderIdentification> {
    if options.cracks == CrackCount::Two {
        return Err(Error::invalid(
            "cracks",
            2,
            "order tracks fit one crack (or none, with auto); two cracks are not fitted from \
             orders yet",
        ));
    }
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
    let data = Data::new(tracks, options)?.thinned(options.max_speeds);
    let residual_count = 2 * data.points.len();
    let speeds = data.speeds_rad_s.len();
    let full = Forward {
        base,
        data,
        options,
        solves: Default::default(),
    };
    let coarse = Forward {
        base,
        data: full.data.thinned(options.global_speeds),
        options,
        solves: Default::default(),
    };
    // healthy: the unbalance alone (and the model unknowns, fitted on it)
    let (extra0, _, _) = extras(base, options);
    let n_extra = extra0.len();
    let extra0 = if n_extra > 0 {
        local_fit(&full, extra0, false)?.0
    } else {
        extra0
    };
    let (r0, u0, parts0) = full.projected(None, &extra0)?;
    let chi2_0 = chi2(&r0);
    // global stage: where (equivalent loads on the healthy rotor with the model unknowns as
    // fitted), then depth × orientation there on a subset of the speeds
    let (scan_def, scan_damping) = full.model(&extra0);
    let scan_options = OrderFitOptions {
        damping_ratio: scan_damping,
        ..options.clone()
    };
    let scan = equivalent_load_scan(&scan_def, &full.data, &scan_options)?;
    let mut places: Vec<(f64, f64)> = (0..scan.len())
        .filter(|&i| {
            let c = scan[i].1;
            (i == 0 || scan[i - 1].1 >= c) && (i + 1 == scan.len() || scan[i + 1].1 >= c)
        })
        .map(|i| scan[i])
        .collect();
    places.sort_by(|a, b| a.1.total_cmp(&b.1));
    // the best local minima, then the best elements, each at least 0.1 L from those taken
    let mut by_cost = scan.clone();
    by_cost.sort_by(|a, b| a.1.total_cmp(&b.1));
    let mut candidates: Vec<f64> = Vec::new();
    for (x, _) in places.iter().chain(&by_cost) {
        if candidates.len() == CANDIDATE_PLACES {
            break;
        }
        if candidates.iter().all(|c| (c - x).abs() >= 0.1) {
            candidates.push(*x);
        }
    }
    if candidates.is_empty() {
        // orders above 1X missing: a plain grid of positions
        candidates = (0..options.grid_positions)
            .map(|i| 0.04 + 0.92 * i as f64 / (options.grid_positions - 1) as f64)
            .collect();
    }
    let mut grid = Vec::new();
    for &x in &candidates {
        for j in 0..options.grid_depths {
            let d = options.max_depth_ratio * (j + 1) as f64 / (options.grid_depths + 1) as f64;
            for k in 0..options.grid_orientations {
                let theta = std::f64::consts::TAU * k as f64 / options.grid_orientations as f64;
                let mut p = vec![x, d, theta];
                p.extend_from_slice(&extra0);
                grid.push(p);
            }
        }
    }
    let costs: Vec<(f64, Vec<f64>)> = grid
        .par_iter()
        .map(|p| {
            coarse
                .residuals(p)
                .map(|r| (chi2(&r), p.clone()))
                .unwrap_or((f64::INFINITY, p.clone()))
        })
        .collect();
    // the best (depth, orientation) at each candidate place
    let mut starts: Vec<Vec<f64>> = Vec::new();
    for &x in &candidates {
        if let Some((c, p)) = costs
            .iter()
            .filter(|(_, p)| p[0] == x)
            .min_by(|a, b| a.0.total_cmp(&b.0))
            && c.is_finite()
        {
            starts.push(p.clone());
        }
    }
    if starts.is_empty() {
        return Err(Error::unsolvable(
            "no crack of the global grid gives a model solution (check the speeds against the \
             model's critical speeds and the damping)",
        ));
    }
    let mut solutions: Vec<(Vec<f64>, f64)> = starts
        .into_iter()
        .filter_map(|s| local_fit(&full, s, true).ok())
        .collect();
    if solutions.is_empty() {
        return Err(Error::numerical("order fit", "every local fit failed"));
    }
    solutions.sort_by(|a, b| a.1.total_cmp(&b.1));
    let estimate = |p: &[f64]| -> Result<(CrackEstimate, Vec<f64>)> {
        let jac = full.jacobian_of(p, true)?;
        let std = super::standard_deviations(&jac, p.len());
        Ok((
            super::crack_estimate((p[0], p[1], p[2]), (std[0], std[1], std[2])),
            std,
        ))
    };
    let (best_p, best_chi2) = solutions[0].clone();
    let (best, best_std) = estimate(&best_p)?;
    let threshold = best_chi2 + CHI2_95[2];
    let mut alternatives = Vec::new();
    for (p, c) in solutions.iter().skip(1) {
        if *c <= threshold && (p[0] - best_p[0]).abs() > 0.02 {
            alternatives.push(OrderAlternative {
                crack: estimate(p)?.0,
                chi2: *c,
            });
        }
    }
    let n = residual_count as f64;
    let k_unbalance = parts0.unbalance.len() as f64;
    let bic_0 = chi2_0 + (k_unbalance + n_extra as f64) * n.ln();
    let bic_1 = best_chi2 + (3.0 + k_unbalance + n_extra as f64) * n.ln();
    let healthy = options.cracks == CrackCount::Auto && bic_0 <= bic_1;
    let (_, u, parts) = if healthy {
        (r0.clone(), u0.clone(), parts0)
    } else {
        full.projected(Some((best_p[0], best_p[1], best_p[2])), &best_p[3..])?
    };
    // the model unknowns as fitted, with their σ (of the cracked fit; of the healthy one when
    // no crack is reported)
    let (extra, extra_std): (Vec<f64>, Vec<f64>) = if healthy {
        let std = if n_extra > 0 {
            super::standard_deviations(&full.jacobian_of(&extra0, false)?, n_extra)
        } else {
            Vec::new()
        };
        (extra0.clone(), std)
    } else {
        (best_p[3..].to_vec(), best_std[3..].to_vec())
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
    let mut warnings = Vec::new();
    let dof = (residual_count as f64 - 3.0 - k_unbalance - n_extra as f64).max(1.0);
    if final_chi2 / dof > 4.0 {
        warnings.push(format!(
            "the residuals are {:.1} times the stated noise: the model does not explain the data \
             (bearings, damping, mesh) or the noise is understated; the standard deviations assume \
             the stated noise",
            (final_chi2 / dof).sqrt()
        ));
    }
    Ok(OrderIdentification {
        cracks: if healthy { Vec::new() } else { vec![best] },
        unbalance,
        bearing_scales,
        damping_ratio,
        alternatives: if healthy { Vec::new() } else { alternatives },
        chi2: final_chi2,
        residual_rms: (final_chi2 / n).sqrt(),
        residuals: residual_count,
        speeds,
        forward_solves: full.solves.load(std::sync::atomic::Ordering::Relaxed)
            + coarse.solves.load(std::sync::atomic::Ordering::Relaxed),
        model_selection: if options.cracks == CrackCount::Auto {
            vec![
                super::ModelChoice {
                    cracks: 0,
                    chi2: chi2_0,
                    bic: bic_0,
                },
                super::ModelChoice {
                    cracks: 1,
                    chi2: best_chi2,
                    bic: bic_1,
                },
            ]
        } else {
            Vec::new()
        },
        warnings,
    })
}
