//! Periodic steady state of a rotor with breathing cracks at a constant spin speed, by harmonic
//! balance: the 1X, 2X, 3X … order vectors a monitoring system records.
//!
//! At a constant speed Ω the shaft angle is φ = Ωt and the time core's equation of motion
//! ([`crate::analysis::transient`]) reads
//! $$M\ddot q + (C + C_s + \Omega G)\dot q + \big(K + U\Delta X(\varphi)U^T\big)q = F_g + F_u(\varphi),$$
//! with the cracks' kernel change $\Delta X(\varphi)$ (rank 4 per cracked element,
//! [`crate::analysis::transient::breathing_update`]), gravity $F_g$ and the unbalance at 1X. Its
//! periodic solution is $q(t) = \sum_{k=-H}^{H} Q_k e^{ik\Omega t}$. Per harmonic the linear
//! part is the band matrix $\Lambda_k = K - (k\Omega)^2M + ik\Omega(C + C_s + \Omega G)$, so with
//! $Z_k = U^TQ_k$ and the crack forces' harmonics $G_k$ ([`aft`]):
//! $$Q_k = \Lambda_k^{-1}F_k - \Lambda_k^{-1}U\,G_k(Z),\qquad
//!   r_k(Z) = Z_k + R_k G_k(Z) - U^T\Lambda_k^{-1}F_k = 0,\quad R_k = U^T\Lambda_k^{-1}U.$$
//! **Condensation.** Newton runs on the $(2H+1)\cdot 4m$ condensed unknowns only, with the exact
//! Jacobian $\partial r_k/\partial Z_l = \delta_{kl}I + R_k\tilde D_{k-l}$. A speed costs $H+1$
//! complex band factorisations ($\Lambda_{-k} = \bar\Lambda_k$), $4m + 1$ solves with each, and
//! one dense solve of that small system.
//!
//! **One model with the time core.** The breathing follows the shaft angle (the laws of
//! [`crate::crack::breathing`], the partial opening tabulated from the stress state of a shaft
//! bent by its weight, as in the time core), so $G$ is linear in $Z$: Newton converges in one
//! step, and the second residual evaluation confirms it (`newton_iterations` = 1). Speeds are
//! therefore independent problems, solved in parallel; no continuation predictor is needed.
//! Without cracks the 1X vector is [`crate::analysis::unbalance`]'s response.
//!
//! **Order vectors.** A DOF moves as $x(t) = \mathrm{Re}\sum_{k\ge0} X_k e^{ik\varphi}$ with
//! $X_0 = Q_0$ and $X_k = 2Q_k$: amplitude $|X_k|$ (zero to peak), phase $\arg X_k$, so the kX
//! component is $|X_k|\cos(k\varphi + \arg X_k)$ with φ = 0 when the keyphasor mark passes
//! (the shaft angle of the time core and of `simulate --csv`). Bently Nevada's phase *lag* is
//! $-\arg X_k$.

pub mod aft;
pub mod hill;
pub mod sensitivity;

use faer::c64;
use nalgebra::DMatrix;
use rayon::prelude::*;

use crate::analysis::order_tracks::{Direction, OrderTracks, Sensor, StabilityFlag, TrackPoint};
use crate::analysis::stations::{self, Station};
use crate::analysis::transient::breathing_update::Breathing;
use crate::analysis::transient::gravity_load;
use crate::analysis::unbalance::{
    Phasor, Unbalance, quadratic, speed_independent_band, unbalance_load,
};
use crate::error::{Error, Result};
use crate::linalg::banded::Banded;
use crate::linalg::complex_band::{ComplexBandLu, QuadraticBand};
use crate::model::rotor::Rotor;
use aft::CrackForces;

/// Harmonics kept when the caller leaves it open.
pub const DEFAULT_HARMONICS: usize = 5;
/// Most harmonics a run may ask for.
pub const MAX_HARMONICS: usize = 64;
/// Most Newton iterations per speed (one is enough for the angle-driven breathing; more means
/// the Jacobian is wrong or the system singular, and is reported, not looped on).
pub const MAX_NEWTON_ITERATIONS: usize = 6;
/// Newton stops when $\|r\| \le$ this times $\|Z\|$.
const NEWTON_TOLERANCE: f64 = 1e-11;

/// Options of a harmonic-balance run.
#[derive(Debug, Clone, PartialEq)]
pub struct HarmonicBalanceOptions {
    /// Spin speeds [rad/s] (finite, ≥ 0). At 0 the result is the slow roll: the static
    /// deflection of the turning cracked shaft against its angle.
    pub speeds_rad_s: Vec<f64>,
    /// The unbalances.
    pub unbalance: Vec<Unbalance>,
    /// Structural Rayleigh damping ratio fitted at the first two bending modes (0: the model
    /// file's `[damping]` section, none without one; [`crate::analysis::damping`]).
    pub damping_ratio: f64,
    /// Gravity along −Y (it holds the crack in its weight-driven breathing).
    pub gravity: bool,
    /// Harmonics H kept (1..=[`MAX_HARMONICS`]).
    pub harmonics: usize,
    /// Shaft angles per revolution of the alternating frequency–time step (0:
    /// [`aft::default_samples`]; else ≥ 4H + 1).
    pub samples_per_revolution: usize,
    /// Judge each periodic solution's stability by Hill's method ([`hill`]); None: not judged.
    pub stability: Option<hill::HillOptions>,
}

impl HarmonicBalanceOptions {
    /// Gravity on, [`DEFAULT_HARMONICS`], the default sampling, no unbalance.
    pub fn new(speeds_rad_s: Vec<f64>, damping_ratio: f64) -> Self {
        Self {
            speeds_rad_s,
            unbalance: Vec::new(),
            damping_ratio,
            gravity: true,
            harmonics: DEFAULT_HARMONICS,
            samples_per_revolution: 0,
            stability: None,
        }
    }
}

/// The periodic steady state at one speed.
#[derive(Debug, Clone)]
pub struct PeriodicSolution {
    /// Spin speed [rad/s].
    pub speed_rad_s: f64,
    /// $Q_k$ on the free DOFs, k = 0..=H.
    pub harmonics: Vec<Vec<c64>>,
    /// Newton iterations taken (0 without cracks).
    pub newton_iterations: usize,
    /// Final relative residual $\|r\|/\|Z\|$ (0 without cracks).
    pub residual: f64,
}

impl PeriodicSolution {
    /// The order vector $X_k$ of free DOF `dof` (module docs): $Q_0$ for k = 0, $2Q_k$ above.
    pub fn order(&self, dof: usize, k: usize) -> c64 {
        let q = self.harmonics[k][dof];
        if k == 0 { q } else { q * 2.0 }
    }

    /// The displacement of free DOF `dof` at shaft angle `angle_rad`.
    pub fn at_angle(&self, dof: usize, angle_rad: f64) -> f64 {
        (0..self.harmonics.len())
            .map(|k| {
                let e = c64::new((k as f64 * angle_rad).cos(), (k as f64 * angle_rad).sin());
                (self.order(dof, k) * e).re
            })
            .sum()
    }
}

/// The order vectors $X_0 \dots X_H$ of one station's v and w translation \[m\].
pub type StationOrders = [Vec<c64>; 2];

/// Order vectors at the named stations over a speed grid.
#[derive(Debug, Clone)]
pub struct HarmonicBalanceResponse {
    /// Spin speeds [rad/s], as asked.
    pub speeds_rad_s: Vec<f64>,
    /// Harmonics kept.
    pub harmonics: usize,
    /// The stations: the disks (or midspan) and the bearings ([`stations::named`]).
    pub stations: Vec<Station>,
    /// `orders[speed][station][direction][k]`: the order vector $X_k$, k = 0..=H, of the
    /// station's v (direction 0) and w (direction 1) translation \[m\].
    pub orders: Vec<Vec<StationOrders>>,
    /// Newton iterations per speed.
    pub newton_iterations: Vec<usize>,
    /// Stability per speed (Hill's method), when asked for; empty otherwise.
    pub stability: Vec<hill::Stability>,
    /// Remarks: the rotor's, an undamped model.
    pub warnings: Vec<String>,
}

impl HarmonicBalanceResponse {
    /// The orders 1X..HX as tracks (exact: σ = 0) at `speeds_rpm` (the speeds as the caller
    /// wrote them, one per speed of the run), each station with its axial position.
    pub fn tracks(&self, rotor: &Rotor, speeds_rpm: &[f64]) -> OrderTracks {
        let sensors = self
            .stations
            .iter()
            .map(|s| Sensor {
                name: s.name.clone(),
                position_m: Some(rotor.nodes_m[s.node]),
            })
            .collect();
        let mut points = Vec::new();
        for (rpm, row) in speeds_rpm.iter().zip(&self.orders) {
            for (st, orders) in self.stations.iter().zip(row) {
                for (direction, xs) in [Direction::V, Direction::W].into_iter().zip(orders) {
                    for (k, x) in xs.iter().enumerate().skip(1) {
                        let p = Phasor::of(*x);
                        points.push(TrackPoint {
                            speed_rpm: *rpm,
                            sensor: st.name.clone(),
                            direction,
                            order: k as u32,
                            amplitude_m: p.amplitude,
                            phase_deg: p.phase_deg,
                            std_m: 0.0,
                            change_m: 0.0,
                        });
                    }
                }
            }
        }
        let mut tracks = OrderTracks::new(
            format!("harmonic balance, H = {}", self.harmonics),
            sensors,
            points,
        );
        tracks.stability = speeds_rpm
            .iter()
            .zip(&self.stability)
            .map(|(rpm, s)| StabilityFlag {
                speed_rpm: *rpm,
                max_floquet_real_1_s: s.max_real_1_s,
                stable: s.stable,
            })
            .collect();
        tracks
    }
}

/// Everything of a run that does not depend on the speed.
pub struct Problem<'r> {
    rotor: &'r Rotor,
    harmonics: usize,
    unbalance: Vec<Unbalance>,
    gravity: bool,
    /// the weight on the free DOFs, complex (the same at every speed)
    gravity_load: Vec<c64>,
    structural: Option<Banded>,
    /// M, C + C_s, K when no bearing depends on the speed (the speed's ΩG is added per LU)
    fixed: Option<QuadraticBand>,
    /// the condensation basis U, as dense columns
    basis: Vec<Vec<f64>>,
    forces: CrackForces,
}

impl<'r> Problem<'r> {
    /// Check `options` and prepare the speed-independent parts for `rotor`.
    pub fn new(rotor: &'r Rotor, options: &HarmonicBalanceOptions) -> Result<Self> {
        let h = options.harmonics;
        if !(1..=MAX_HARMONICS).contains(&h) {
            return Err(Error::invalid(
                "harmonics",
                h,
                format!("must be in 1..={MAX_HARMONICS}"),
            ));
        }
        let ratio = options.damping_ratio;
        if !(ratio.is_finite() && ratio >= 0.0) {
            return Err(Error::invalid(
                "damping_ratio",
                ratio,
                "must be finite and >= 0",
            ));
        }
        if rotor.has_speed_dependent_mass() {
            return Err(Error::invalid(
                "bearing added mass",
                "tabulated against speed",
                "harmonic balance takes a speed-independent mass matrix, as the time core does",
            ));
        }
        for (i, u) in options.unbalance.iter().enumerate() {
            if u.node >= rotor.node_count()
                || !u.amount_kg_m.is_finite()
                || !u.phase_rad.is_finite()
            {
                return Err(Error::invalid(
                    format!("unbalance[{i}]"),
                    format!("node {} amount {}", u.node, u.amount_kg_m),
                    "node must exist and the amount and phase be finite",
                ));
            }
        }
        let samples = match options.samples_per_revolution {
            0 => aft::default_samples(h),
            n if n > 1 << 16 => {
                return Err(Error::invalid(
                    "samples_per_revolution",
                    n,
                    "must be at most 65536",
                ));
            }
            n => n,
        };
        let structural = crate::analysis::damping::structural_matrix(rotor, ratio)?;
        let fixed = speed_independent_band(rotor, structural.as_ref())?;
        let breathing = Breathing::new(rotor)?;
        let forces = CrackForces::new(&breathing, h, samples)?;
        Ok(Self {
            rotor,
            harmonics: h,
            unbalance: options.unbalance.clone(),
            gravity: options.gravity,
            gravity_load: gravity_load(rotor)
                .into_iter()
                .map(|v| c64::new(v, 0.0))
                .collect(),
            structural,
            fixed,
            basis: breathing.basis(rotor.dof_count()),
            forces,
        })
    }

    /// $\Lambda_k$ at `speed_rad_s`, factorised (of the rotor as built, its cracks at rest).
    pub fn factor_harmonic(&self, speed_rad_s: f64, k: usize) -> Result<ComplexBandLu> {
        let local = match self.fixed {
            Some(_) => None,
            None => Some(quadratic(
                self.rotor,
                self.structural.as_ref(),
                speed_rad_s,
            )?),
        };
        self.factor(speed_rad_s, k, local.as_ref())
    }

    /// $\Lambda_k$ at `speed_rad_s`, factorised.
    fn factor(
        &self,
        speed_rad_s: f64,
        k: usize,
        local: Option<&QuadraticBand>,
    ) -> Result<ComplexBandLu> {
        let s = c64::new(0.0, k as f64 * speed_rad_s);
        let lu = match (&self.fixed, local) {
            (Some(t), _) => t.factor_with(
                s,
                &[(
                    c64::new(0.0, k as f64 * speed_rad_s * speed_rad_s),
                    self.rotor.gyroscopic_band(),
                )],
            ),
            (None, Some(t)) => t.factor(s),
            (None, None) => unreachable!("a speed-dependent model passes its matrices"),
        };
        lu.map_err(|_| {
            Error::unsolvable(format!(
                "harmonic {k} at {speed_rad_s} rad/s meets an undamped natural frequency \
                 (or the rotor is not supported): the periodic response is unbounded (add damping)"
            ))
        })
    }

    /// The periodic steady state at `speed_rad_s` under the options' loads.
    pub fn solve(&self, speed_rad_s: f64) -> Result<PeriodicSolution> {
        let case = LoadCase {
            gravity: self.gravity,
            unbalance: self.unbalance.clone(),
        };
        let mut out = self.solve_cases(speed_rad_s, std::slice::from_ref(&case))?;
        Ok(out.remove(0))
    }

    /// The periodic steady states at `speed_rad_s` under several load cases, sharing the
    /// factorisations and the condensed Jacobian (the response is linear in the loads: this is
    /// how an identification separates the unbalance's part from the weight's).
    pub fn solve_cases(
        &self,
        speed_rad_s: f64,
        cases: &[LoadCase],
    ) -> Result<Vec<PeriodicSolution>> {
        let loads = cases
            .iter()
            .map(|c| self.harmonic_loads(speed_rad_s, c))
            .collect::<Result<Vec<_>>>()?;
        let (operator, y) = self.operator_with(speed_rad_s, &loads)?;
        self.solve_responses(&operator, y)
    }

    /// The load harmonics $F_k$, k = 0..=H, of `case` (None: zero): $F_0 = F_g$ and
    /// $F_1 = \hat F_u/2$ ($F_u = (\hat F e^{i\varphi} + \text{conj})/2$).
    pub(crate) fn harmonic_loads(
        &self,
        speed_rad_s: f64,
        case: &LoadCase,
    ) -> Result<Vec<Option<Vec<c64>>>> {
        let mut loads = vec![None; self.harmonics + 1];
        if case.gravity {
            loads[0] = Some(self.gravity_load.clone());
        }
        if !case.unbalance.is_empty() {
            let f = unbalance_load(self.rotor, &case.unbalance, speed_rad_s)?;
            loads[1] = Some(f.into_iter().map(|v| v * 0.5).collect());
        }
        Ok(loads)
    }

    /// The balance's linear operator at `speed_rad_s`, factorised: $\Lambda_k$ for k = 0..=H,
    /// $W_k = \Lambda_k^{-1}U$, the condensed $R_k$ and the LU of the condensed Jacobian.
    pub(crate) fn operator(&self, speed_rad_s: f64) -> Result<Operator> {
        Ok(self.operator_with(speed_rad_s, &[])?.0)
    }

    /// [`Problem::operator`], and $Y_k = \Lambda_k^{-1}F_k$ of each of `loads` (per case: $F_k$,
    /// k = 0..=H, None for zero) solved while each factorisation is fresh in the cache.
    fn operator_with(
        &self,
        speed_rad_s: f64,
        loads: &[Vec<Option<Vec<c64>>>],
    ) -> Result<(Operator, Vec<Vec<Vec<c64>>>)> {
        if !(speed_rad_s.is_finite() && speed_rad_s >= 0.0) {
            return Err(Error::invalid(
                "speeds_rad_s",
                speed_rad_s,
                "speeds must be finite and >= 0",
            ));
        }
        let (h, m) = (self.harmonics, self.forces.size());
        let local = match self.fixed {
            Some(_) => None,
            None => Some(quadratic(
                self.rotor,
                self.structural.as_ref(),
                speed_rad_s,
            )?),
        };
        let zero = c64::new(0.0, 0.0);
        let n = self.rotor.dof_count();
        let mut lus = Vec::with_capacity(h + 1);
        let mut w: Vec<Vec<Vec<c64>>> = Vec::with_capacity(h + 1);
        let mut y = vec![Vec::with_capacity(h + 1); loads.len()];
        for k in 0..=h {
            let lu = self.factor(speed_rad_s, k, local.as_ref())?;
            for (yc, case) in y.iter_mut().zip(loads) {
                yc.push(match case.get(k).and_then(|f| f.as_ref()) {
                    Some(f) => {
                        let mut v = f.clone();
                        lu.solve_in_place(&mut v);
                        v
                    }
                    None => vec![zero; n],
                });
            }
            let mut cols = Vec::with_capacity(m);
            for u in &self.basis {
                let mut col: Vec<c64> = u.iter().map(|v| c64::new(*v, 0.0)).collect();
                lu.solve_in_place(&mut col);
                cols.push(col);
            }
            w.push(cols);
            lus.push(lu);
        }
        if m == 0 {
            let operator = Operator {
                speed_rad_s,
                lus,
                w,
                r_all: Vec::new(),
                jacobian: None,
            };
            return Ok((operator, y));
        }
        // condensed: R_k = UᵀW_k for k = 0..=H; k < 0 by conjugation
        let r_pos: Vec<DMatrix<c64>> = w
            .iter()
            .map(|cols| {
                let mut r = DMatrix::<c64>::zeros(m, m);
                for (b, col) in cols.iter().enumerate() {
                    for (a, v) in self.project(col).into_iter().enumerate() {
                        r[(a, b)] = v;
                    }
                }
                r
            })
            .collect();
        let hi = h as isize;
        let size = (2 * h + 1) * m;
        let block = |k: isize| ((k + hi) as usize) * m;
        let r_of = |k: isize| -> DMatrix<c64> {
            if k >= 0 {
                r_pos[k as usize].clone()
            } else {
                r_pos[(-k) as usize].map(|v| v.conj())
            }
        };
        let r_all: Vec<DMatrix<c64>> = (-hi..=hi).map(r_of).collect();
        // J = I + R_k D̃_{k−l}: D̃ is block diagonal by element
        let mut jac = faer::Mat::<c64>::identity(size, size);
        let elements = self.forces.elements();
        for k in -hi..=hi {
            let rk = &r_all[(k + hi) as usize];
            for l in -hi..=hi {
                for e in 0..elements {
                    let d = self.forces.coefficient(k - l, e);
                    for a in 0..m {
                        for c in 0..4 {
                            let mut s = zero;
                            for b in 0..4 {
                                s += rk[(a, 4 * e + b)] * d[(b, c)];
                            }
                            jac[(block(k) + a, block(l) + 4 * e + c)] += s;
                        }
                    }
                }
            }
        }
        let operator = Operator {
            speed_rad_s,
            lus,
            w,
            r_all,
            jacobian: Some(jac.partial_piv_lu()),
        };
        Ok((operator, y))
    }

    /// $U^Tx$.
    fn project(&self, x: &[c64]) -> Vec<c64> {
        self.basis
            .iter()
            .map(|u| u.iter().zip(x).map(|(a, b)| b * *a).sum())
            .collect()
    }

    /// The periodic solutions under the load harmonics `loads` (per case: $F_k$, k = 0..=H, None
    /// for zero) with the factorised `operator`.
    pub(crate) fn solve_loads(
        &self,
        operator: &Operator,
        loads: &[Vec<Option<Vec<c64>>>],
    ) -> Result<Vec<PeriodicSolution>> {
        let (n, h) = (self.rotor.dof_count(), self.harmonics);
        let zero = c64::new(0.0, 0.0);
        // per case and harmonic: Y_k = Λ_k⁻¹F_k
        let y: Vec<Vec<Vec<c64>>> = loads
            .iter()
            .map(|case| {
                (0..=h)
                    .map(|k| match case.get(k).and_then(|f| f.as_ref()) {
                        Some(f) => {
                            let mut v = f.clone();
                            operator.lus[k].solve_in_place(&mut v);
                            v
                        }
                        None => vec![zero; n],
                    })
                    .collect()
            })
            .collect();
        self.solve_responses(operator, y)
    }

    /// The periodic solutions from the linear responses `y` (per case: $Y_k$, k = 0..=H).
    fn solve_responses(
        &self,
        operator: &Operator,
        y: Vec<Vec<Vec<c64>>>,
    ) -> Result<Vec<PeriodicSolution>> {
        let speed_rad_s = operator.speed_rad_s;
        let (h, m) = (self.harmonics, self.forces.size());
        let zero = c64::new(0.0, 0.0);
        let Some(lu) = &operator.jacobian else {
            return Ok(y
                .into_iter()
                .map(|harmonics| PeriodicSolution {
                    speed_rad_s,
                    harmonics,
                    newton_iterations: 0,
                    residual: 0.0,
                })
                .collect());
        };
        let r_all = &operator.r_all;
        let hi = h as isize;
        let size = (2 * h + 1) * m;
        let block = |k: isize| ((k + hi) as usize) * m;
        let norm = |v: &[c64]| v.iter().map(|x| x.norm_sqr()).sum::<f64>().sqrt();
        let mut out = Vec::with_capacity(y.len());
        for yc in y {
            let mut z_lin = vec![zero; size];
            for k in 0..=hi {
                let zl = self.project(&yc[k as usize]);
                for a in 0..m {
                    z_lin[block(k) + a] = zl[a];
                    z_lin[block(-k) + a] = zl[a].conj();
                }
            }
            let residual_of = |z: &[c64]| -> (Vec<c64>, Vec<c64>) {
                let g = self.forces.force_harmonics(z);
                let mut r = vec![zero; size];
                for k in -hi..=hi {
                    let rk = &r_all[(k + hi) as usize];
                    for a in 0..m {
                        let mut s = z[block(k) + a] - z_lin[block(k) + a];
                        for b in 0..m {
                            s += rk[(a, b)] * g[block(k) + b];
                        }
                        r[block(k) + a] = s;
                    }
                }
                (r, g)
            };
            let mut z = z_lin.clone();
            let mut iterations = 0;
            let mut relative;
            let g = loop {
                let (r, g) = residual_of(&z);
                let scale = norm(&z).max(norm(&z_lin));
                relative = if scale > 0.0 { norm(&r) / scale } else { 0.0 };
                if !relative.is_finite() {
                    return Err(Error::numerical(
                        "harmonic balance",
                        format!("the residual is not finite at {speed_rad_s} rad/s"),
                    ));
                }
                if relative <= NEWTON_TOLERANCE {
                    break g;
                }
                if iterations == MAX_NEWTON_ITERATIONS {
                    return Err(Error::numerical(
                        "harmonic balance",
                        format!(
                            "Newton did not converge in {MAX_NEWTON_ITERATIONS} iterations at \
                             {speed_rad_s} rad/s (relative residual {relative:.3e})"
                        ),
                    ));
                }
                let step = {
                    use faer::linalg::solvers::Solve;
                    lu.solve(faer::Mat::<c64>::from_fn(size, 1, |i, _| r[i]))
                };
                if (0..size).any(|i| !(step[(i, 0)].re.is_finite() && step[(i, 0)].im.is_finite()))
                {
                    return Err(Error::unsolvable(format!(
                        "the harmonic-balance Jacobian is singular at {speed_rad_s} rad/s"
                    )));
                }
                for (i, zi) in z.iter_mut().enumerate() {
                    *zi -= step[(i, 0)];
                }
                iterations += 1;
            };
            // Q_k = Y_k − W_k G_k, G at the converged Z
            let mut q = yc;
            for k in 0..=h {
                let gk = &g[block(k as isize)..block(k as isize) + m];
                for (col, gb) in operator.w[k].iter().zip(gk) {
                    for (qi, wi) in q[k].iter_mut().zip(col) {
                        *qi -= wi * gb;
                    }
                }
            }
            out.push(PeriodicSolution {
                speed_rad_s,
                harmonics: q,
                newton_iterations: iterations,
                residual: relative,
            });
        }
        Ok(out)
    }
}

/// One speed's balance operator, factorised ([`Problem::operator`]): it solves the balance for
/// any loads ([`Problem::solve_loads`]).
pub(crate) struct Operator {
    speed_rad_s: f64,
    /// LU of $\Lambda_k$, k = 0..=H
    lus: Vec<ComplexBandLu>,
    /// $W_k = \Lambda_k^{-1}U$ as columns
    w: Vec<Vec<Vec<c64>>>,
    /// $R_k = U^TW_k$, k = −H..=H
    r_all: Vec<DMatrix<c64>>,
    /// LU of the condensed Jacobian (None without cracks)
    jacobian: Option<faer::linalg::solvers::PartialPivLu<c64>>,
}

/// The loads of one harmonic-balance solve.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LoadCase {
    /// The weight along −Y.
    pub gravity: bool,
    /// Unbalances.
    pub unbalance: Vec<Unbalance>,
}

/// One speed's station orders, Newton iterations and stability.
type SpeedRow = (Vec<StationOrders>, usize, Option<hill::Stability>);

/// Order vectors of `rotor` at the named stations over `options.speeds_rad_s`.
pub fn run(rotor: &Rotor, options: &HarmonicBalanceOptions) -> Result<HarmonicBalanceResponse> {
    crate::analysis::grid::check_speeds_rad_s(&options.speeds_rad_s)?;
    if options.stability.is_some() && options.speeds_rad_s.contains(&0.0) {
        return Err(Error::invalid(
            "speeds_rad_s",
            "0",
            "stability (Hill's method) is judged at spin speeds > 0 only",
        ));
    }
    let problem = Problem::new(rotor, options)?;
    let hill = match &options.stability {
        Some(o) => Some(hill::HillModel::new(&problem, o)?),
        None => None,
    };
    let stations = stations::named(rotor);
    let h = options.harmonics;
    let rows: Vec<Result<SpeedRow>> = options
        .speeds_rad_s
        .par_iter()
        .map(|&speed| {
            let sol = problem.solve(speed)?;
            let stability = match &hill {
                Some(model) => Some(model.stability(&problem, speed)?),
                None => None,
            };
            let row = stations
                .iter()
                .map(|st| {
                    [0, 1].map(|d| {
                        (0..=h)
                            .map(|k| {
                                rotor
                                    .reduced(st.node, d)
                                    .map_or(c64::new(0.0, 0.0), |r| sol.order(r, k))
                            })
                            .collect()
                    })
                })
                .collect();
            Ok((row, sol.newton_iterations, stability))
        })
        .collect();
    let mut orders = Vec::with_capacity(rows.len());
    let mut newton_iterations = Vec::with_capacity(rows.len());
    let mut stability = Vec::new();
    for r in rows {
        let (row, it, st) = r?;
        orders.push(row);
        newton_iterations.push(it);
        stability.extend(st);
    }

    let mut warnings = rotor.warnings.clone();
    warnings.extend(rotor.speed_warnings(&options.speeds_rad_s));
    let undamped_bearings = rotor.definition.bearings.iter().all(|(_, b)| {
        b.coefficients
            .iter()
            .all(|c| c.damping_ns_m.iter().all(|v| *v == 0.0))
    });
    if !crate::analysis::damping::has_structural(rotor, options.damping_ratio) && undamped_bearings
    {
        warnings.push(
            "the model has no damping: order amplitudes near kX = a critical speed are unbounded \
             (use --damping-ratio)"
                .into(),
        );
    }
    Ok(HarmonicBalanceResponse {
        speeds_rad_s: options.speeds_rad_s.clone(),
        harmonics: h,
        stations,
        orders,
        newton_iterations,
        stability,
        warnings,
    })
}
