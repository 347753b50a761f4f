//! Where along the shaft is it damaged? A sparse map of the stiffness loss of every element in
//! each bending plane, from the measured standstill frequency shifts, before anyone knows how many
//! cracks there are (docs/physics.md §7.4).
//!
//! **Unknowns.** In every element $e$ and plane $P$ (V: motion along Y, DOFs $v, \Gamma$; H:
//! along Z, DOFs $w, \beta$) a rotational spring at the element's middle, in series with it, as a
//! crack adds one (so a crack at an element's middle is represented exactly). Its compliance is
//! $c = u\,\ell_e/EI_e$; $u \ge 0$ is the unknown and $x = u/(1 + u)$, reported as the *loss*, is
//! the fraction of the element's bending stiffness lost under a uniform moment.
//!
//! **Linear model.** In $z_i = \omega_{i,0}^2/\omega_i^2 - 1$ (exactly linear in a series
//! flexibility for one degree of freedom, and close to linear for a rotor: measured χ² of the
//! linear model 15.5 against 22 of the eigen-model for α/R = 0.5, where the squared-ratio form
//! gave 1500) with the eigenvalue sensitivity of the quadratic problem
//! $(\lambda^2 M + \lambda C + K)\phi = 0$ at rest: $K_e(c) = K_e - \frac{c}{1 + cs} g g^T$
//! (Sherman–Morrison on the element kernel, see `Springs`), so
//! $\partial\lambda/\partial c = (g^T\phi)^2 / ((1 + cs)^2\,\phi^T(2\lambda M + C)\phi)$ for
//! symmetric $K$, $C$ (the left eigenvector is $\phi$), $\omega = \operatorname{Im}\lambda$;
//! $g^T\phi$ is the bending moment of the mode at the spring. A member of a repeated pair (an
//! isotropic rotor) is taken in its pure V or pure H form, so the split of the pair stays linear;
//! unlabelled peaks of a pair are matched lower → V, which on an isotropic rotor is a choice of
//! names, not of physics.
//!
//! **The fit.** $\min_u \tfrac12\lVert W(Ju - z)\rVert^2 + \lambda\sum_k \lVert (WJ)_k\rVert u_k$,
//! $0 \le u \le 999$, $W = \operatorname{diag}(1/\sigma_z)$: a convex QP, solved by clarabel's
//! interior-point method with the residual as extra variables ($P$ diagonal). Since $u \ge 0$ the
//! L1 term is linear; weighting it by each column's norm keeps it from favouring the places whose
//! springs move the frequencies most (unweighted, a crack at 0.3 L was mapped to 0.7 L). **λ by the discrepancy principle** (Morozov): the largest λ whose fit leaves
//! χ² at the 95 % point of χ² with n degrees of freedom (n frequencies), i.e. the sparsest map that
//! explains the data to the stated noise. It needs no held-out data (cross-validation over 8–16
//! frequencies leaves too few to fit an underdetermined map) and gives an empty map for a healthy
//! measurement 95 % of the time. χ²(λ) grows with λ, so λ is found by bisection in log λ between
//! 0 and $\lambda_{max}$, above which $u = 0$.
//!
//! **Deep cracks.** The map is re-linearised at its own solution (the eigen-solve of $K(x)$, new
//! sensitivities) while the true χ² at the map exceeds the target, a few times.
//!
//! **Spread and places.** The weighted data are resampled with the stated noise and the QP solved
//! again at the same λ (a parametric bootstrap): an entry is flagged when it exceeds twice its
//! bootstrap spread and alone moves some frequency by at least one standard deviation. Flagged
//! neighbouring elements form a place; its added bending flexibility $\sum_e c_e$ \[rad/(N m)\]
//! over both planes is matched to an open crack's (θ = 180°) bending compliances on the place's
//! section: the equivalent depth.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use faer::c64;
use rayon::prelude::*;
use serde::Serialize;

use crate::analysis::modal::{ModalResult, Solver, analyse_system};
use crate::crack::element::{equilibrium_matrix, transfer};
use crate::crack::flexibility::{Opening, crack_compliance_tube_cached, fixed_frame};
use crate::element::shaft::ElementMatrix;
use crate::error::{Error, Result};
use crate::linalg::banded::Banded;
use crate::model::rotor::{Rotor, SystemMatrices};
use nalgebra::SVector;

use super::forward::{Forward, Parameterisation, match_peaks, modes_for};
use super::measurement::{MeasuredPeak, Measurements, plane_of};

/// Element DOFs of the V plane $[v_1, \Gamma_1, v_2, \Gamma_2]$ and the H plane
/// $[w_1, \beta_1, w_2, \beta_2]$.
const PLANE_DOFS: [[usize; 4]; 2] = [[0, 3, 4, 7], [1, 2, 5, 6]];

/// How λ is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Regularisation {
    /// The discrepancy principle: χ² at its 95 % point for the number of frequencies.
    #[default]
    Discrepancy,
    /// A given λ (in units of the weighted squared residual).
    Fixed(f64),
}

/// Options of the map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DamageMapOptions {
    /// How λ is chosen.
    pub regularisation: Regularisation,
    /// Resamples of the parametric bootstrap (0: no spread, nothing flagged).
    pub bootstrap_samples: usize,
    /// Re-linearisations at the map at most (0: the healthy model's sensitivities only).
    pub relinearisations: usize,
    /// Seed of the bootstrap's noise (the map is reproducible for a given seed).
    pub seed: u64,
}

impl Default for DamageMapOptions {
    fn default() -> Self {
        Self {
            regularisation: Regularisation::Discrepancy,
            bootstrap_samples: 40,
            relinearisations: 3,
            seed: 0x5eed_da3a_9e37_79b9,
        }
    }
}

/// The map of one element.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ElementLoss {
    /// Element index, from the left end.
    pub element: usize,
    /// Position of the element's middle, fraction of the shaft length.
    pub middle: f64,
    /// Length of the element, fraction of the shaft length.
    pub length: f64,
    /// Fractional stiffness loss in the V plane (motion along Y).
    pub loss_v: f64,
    /// Fractional stiffness loss in the H plane (motion along Z).
    pub loss_h: f64,
    /// Bootstrap standard deviation of `loss_v`.
    pub loss_v_std: f64,
    /// Bootstrap standard deviation of `loss_h`.
    pub loss_h_std: f64,
    /// The loss exceeds twice its spread in a plane.
    pub flagged: bool,
}

/// Neighbouring flagged elements: one damaged place.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DamagedPlace {
    /// First and last element of the place.
    pub elements: (usize, usize),
    /// Loss-weighted middle of the place, fraction of the length.
    pub position: f64,
    /// Left and right ends of the place, fractions of the length.
    pub extent: (f64, f64),
    /// Largest loss of its elements (either plane).
    pub largest_loss: f64,
    /// Added bending flexibility in the V plane \[rad/(N m)\].
    pub added_flexibility_v_rad_per_n_m: f64,
    /// Added bending flexibility in the H plane \[rad/(N m)\].
    pub added_flexibility_h_rad_per_n_m: f64,
    /// Depth ratio of the open crack (θ = 180°) on the place's section whose compliance adds
    /// the same flexibility over both planes (None: more than the deepest crack searched adds,
    /// 0.95 or just short of a bore).
    pub equivalent_depth_ratio: Option<f64>,
    /// Orientation assumed for the equivalent crack \[deg\] (open: 180°).
    pub equivalent_orientation_deg: f64,
}

/// The damage map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DamageMap {
    /// Every element, left to right.
    pub elements: Vec<ElementLoss>,
    /// The flagged places, strongest (largest added flexibility) first.
    pub places: Vec<DamagedPlace>,
    /// λ of the L1 penalty.
    pub lambda: f64,
    /// How λ was chosen.
    pub lambda_choice: String,
    /// χ² of the linear model at the map.
    pub chi2_linear: f64,
    /// χ² of the eigen-model with the map's losses (the true misfit).
    pub chi2: f64,
    /// The discrepancy target (95 % point of χ² with `frequencies` degrees of freedom).
    pub chi2_target: f64,
    /// Frequencies used (standstill peaks).
    pub frequencies: usize,
    /// Linearisations solved (1 + re-linearisations).
    pub linearisations: usize,
    /// Remarks.
    pub warnings: Vec<String>,
}

/// One accepted pass: (x, λ, linear χ², eigen-model χ², the linear model it came from, that
/// model's expansion point).
type Pass = (Vec<f64>, f64, f64, f64, Linear, Vec<f64>);

/// A linear model of $z = \omega_0^2/\omega^2 - 1$ around a state of the springs.
struct Linear {
    /// $z_i(u)$ of the eigen-model at the state.
    y: Vec<f64>,
    /// $\partial z_i/\partial u_k$, rows per peak.
    jacobian: Vec<Vec<f64>>,
}

/// The element blocks and the healthy system, shared by every linearisation.
struct Setup<'a> {
    rotor: &'a Rotor,
    peaks: Vec<MeasuredPeak>,
    baseline_hz: Vec<f64>,
    /// measured $z$ and its standard deviation
    y_measured: Vec<f64>,
    sigma_y: Vec<f64>,
    system: SystemMatrices,
    elements: Vec<Springs>,
}

/// A rotational spring at the middle of one element, in each plane: with compliance $c$ in series
/// with the element (as a crack adds, docs/physics.md §4), the element kernel becomes
/// $X(c) = (C_e + c\,b b^T)^{-1}$, so by Sherman–Morrison
/// $K_e(c) = K_e - \frac{c}{1 + c s}\,g g^T$ with $g = \mathcal T X b$, $s = b^T X b$, where $b$
/// carries the node-2 loads to the moment at the middle. The unknown is $u = c\,EI_e/\ell_e$, the
/// spring's flexibility over the element's own ($x = u/(1 + u)$ is the loss of the element's
/// bending stiffness under a uniform moment).
struct Springs {
    /// $g$ of the V and H planes.
    g: [SVector<f64, 8>; 2],
    /// $s$ of the V and H planes.
    s: [f64; 2],
    /// $\ell_e/EI_e$ \[rad/(N m)\]: $c = u\,\ell_e/EI_e$.
    scale: f64,
    /// Reduced indices of the element's DOFs.
    dofs: [Option<usize>; 8],
}

impl Springs {
    fn new(rotor: &Rotor, e: usize) -> Result<Self> {
        let ke: ElementMatrix = rotor.element_stiffness(e)?;
        let length_m = rotor.nodes_m[e + 1] - rotor.nodes_m[e];
        let t = equilibrium_matrix(length_m);
        // the kernel X from K_e = T X Tᵀ (T has full column rank)
        let tt_inv = (t.transpose() * t)
            .try_inverse()
            .ok_or_else(|| Error::numerical("damage map", "singular equilibrium matrix"))?;
        let x = tt_inv * t.transpose() * ke * t * tt_inv;
        let b_transfer = transfer(0.5 * length_m);
        // moments at the middle: M_Z (row 3) bends the V plane, M_Y (row 2) the H plane
        let b = [b_transfer.row(3).transpose(), b_transfer.row(2).transpose()];
        let sections = &rotor.element_sections[e];
        let ei = sections.body.ei_n_m2 + sections.layers.iter().map(|l| l.ei_n_m2).sum::<f64>();
        Ok(Self {
            g: [t * x * b[0], t * x * b[1]],
            s: [
                (b[0].transpose() * x * b[0])[0],
                (b[1].transpose() * x * b[1])[0],
            ],
            scale: length_m / ei,
            dofs: rotor.element_dofs(e),
        })
    }

    /// $g^T\phi$ over the free DOFs.
    fn project(&self, plane: usize, phi: &[c64]) -> c64 {
        let mut sum = c64::new(0.0, 0.0);
        for (a, d) in self.dofs.iter().enumerate() {
            if let Some(r) = d {
                sum += phi[*r] * self.g[plane][a];
            }
        }
        sum
    }
}

/// $\phi^T A \phi$ for a complex $\phi$ (unconjugated) and a real symmetric band $A$.
fn quadratic(a: &Banded, phi: &[c64]) -> c64 {
    let n = phi.len();
    let (re, im): (Vec<f64>, Vec<f64>) = phi.iter().map(|c| (c.re, c.im)).unzip();
    let (mut are, mut aim) = (vec![0.0; n], vec![0.0; n]);
    a.mul_into(&re, &mut are);
    a.mul_into(&im, &mut aim);
    let dot = |u: &[f64], v: &[f64]| u.iter().zip(v).map(|(p, q)| p * q).sum::<f64>();
    c64::new(
        dot(&re, &are) - dot(&im, &aim),
        dot(&re, &aim) + dot(&im, &are),
    )
}

/// The shape with the other plane's DOFs zeroed (`plane` 0: V, 1: H).
fn in_plane(rotor: &Rotor, shape: &[c64], plane: usize) -> Vec<c64> {
    let mut keep = vec![false; rotor.dof_count()];
    for node in 0..rotor.node_count() {
        for &local in &PLANE_DOFS[plane][..2] {
            if let Some(r) = rotor.reduced(node, local) {
                keep[r] = true;
            }
        }
    }
    shape
        .iter()
        .zip(&keep)
        .map(|(c, k)| if *k { *c } else { c64::new(0.0, 0.0) })
        .collect()
}

fn norm(v: &[c64]) -> f64 {
    v.iter().map(|c| c.norm_sqr()).sum::<f64>().sqrt()
}

impl<'a> Setup<'a> {
    fn new(rotor: &'a Rotor, measured: &Measurements) -> Result<(Self, Vec<String>)> {
        let param = Parameterisation {
            cracks: 0,
            orientation: false,
            temperature: false,
            max_depth: 0.95,
        };
        let (forward, mut warnings) = Forward::new(rotor, measured, param)?;
        let t = &forward.targets;
        let at_rest: Vec<usize> = (0..t.peaks.len())
            .filter(|&i| t.peaks[i].speed_rpm == 0.0)
            .collect();
        if at_rest.is_empty() {
            return Err(Error::invalid(
                "measured",
                "no standstill peak",
                "the damage map is built from frequencies at rest (speed_rpm = 0); spinning \
                 peaks need the crack fit (identify without --map)",
            ));
        }
        if at_rest.len() < t.peaks.len() {
            warnings.push(format!(
                "the damage map uses the {} standstill peaks; {} peaks at speed are left out",
                at_rest.len(),
                t.peaks.len() - at_rest.len()
            ));
        }
        let system = rotor.system(0.0)?;
        if !system.stiffness.is_symmetric_within(1e-12)
            || !system.damping.is_symmetric_within(1e-12)
        {
            return Err(Error::invalid(
                "bearings",
                "cross-coupled",
                "the damage map's sensitivities need symmetric stiffness and damping at rest \
                 (equal cross-coupled bearing terms)",
            ));
        }
        let elements = (0..rotor.element_count())
            .map(|e| Springs::new(rotor, e))
            .collect::<Result<Vec<_>>>()?;
        let pick = |v: &[f64]| at_rest.iter().map(|&i| v[i]).collect::<Vec<f64>>();
        let target = pick(&t.target);
        let sigma = pick(&t.sigma);
        Ok((
            Self {
                rotor,
                peaks: at_rest.iter().map(|&i| t.peaks[i].clone()).collect(),
                baseline_hz: pick(&t.baseline_hz),
                y_measured: target.iter().map(|r| 1.0 / (r * r) - 1.0).collect(),
                sigma_y: target
                    .iter()
                    .zip(&sigma)
                    .map(|(r, s)| 2.0 * s / (r * r * r))
                    .collect(),
                system,
                elements,
            },
            warnings,
        ))
    }

    fn unknowns(&self) -> usize {
        2 * self.elements.len()
    }

    /// The system with the losses `x` applied.
    fn damaged(&self, x: &[f64]) -> Result<SystemMatrices> {
        let mut sys = self.system.clone();
        for (e, springs) in self.elements.iter().enumerate() {
            for plane in 0..2 {
                let c = x[2 * e + plane] * springs.scale;
                if c == 0.0 {
                    continue;
                }
                let factor = c / (1.0 + c * springs.s[plane]);
                let g = &springs.g[plane];
                for (a, da) in springs.dofs.iter().enumerate() {
                    let Some(ra) = da else { continue };
                    for (bb, db) in springs.dofs.iter().enumerate() {
                        if let Some(rb) = db {
                            sys.stiffness.add(*ra, *rb, -factor * g[a] * g[bb])?;
                        }
                    }
                }
            }
        }
        Ok(sys)
    }

    /// Eigen-solve at the state `x` and the sensitivities there.
    fn linearise(&self, x: &[f64]) -> Result<Linear> {
        let sys = self.damaged(x)?;
        let here: Vec<&MeasuredPeak> = self.peaks.iter().collect();
        let count = modes_for(&here);
        let res: ModalResult = analyse_system(self.rotor, &sys, count, Solver::Krylov)?;
        let results = vec![(0.0, res)];
        let matched = match_peaks(&self.peaks, &results)?;
        let res = &results[0].1;
        // planes of the members of repeated pairs, as the peak matching counts them
        let mut toggle = false;
        let pair_plane: Vec<Option<usize>> = res
            .modes
            .iter()
            .map(|m| match plane_of(m.plane, m.polarisation_deg) {
                Some(_) => None,
                None => {
                    toggle = !toggle;
                    Some(if toggle { 0 } else { 1 })
                }
            })
            .collect();
        let m = self.unknowns();
        let mut y = Vec::with_capacity(matched.len());
        let mut jacobian = Vec::with_capacity(matched.len());
        for (i, &j) in matched.iter().enumerate() {
            let mode = &res.modes[j];
            let mut phi = self.rotor.restrict(&mode.shape);
            if let Some(plane) = pair_plane[j] {
                // the pure-plane form of the pair: project both members, keep the stronger one
                let partner = [j.wrapping_sub(1), j + 1].into_iter().find(|&k| {
                    k < res.modes.len()
                        && pair_plane[k].is_some()
                        && (res.modes[k].frequency_rad_s - mode.frequency_rad_s).abs()
                            <= 1e-6 * mode.frequency_rad_s
                });
                let own = in_plane(self.rotor, &phi, plane);
                phi = match partner {
                    Some(k) => {
                        let other =
                            in_plane(self.rotor, &self.rotor.restrict(&res.modes[k].shape), plane);
                        if norm(&other) > norm(&own) {
                            other
                        } else {
                            own
                        }
                    }
                    None => own,
                };
            }
            let lambda = c64::new(mode.eigenvalue_re, mode.frequency_rad_s);
            let denominator =
                quadratic(&sys.mass, &phi) * (lambda * 2.0) + quadratic(&sys.damping, &phi);
            let w0 = self.baseline_hz[i] * std::f64::consts::TAU;
            let w = mode.frequency_rad_s;
            // z = ω₀²/ω² − 1
            y.push((self.baseline_hz[i] / mode.frequency_hz).powi(2) - 1.0);
            let mut row = vec![0.0; m];
            for (e, springs) in self.elements.iter().enumerate() {
                for plane in 0..2 {
                    let k = 2 * e + plane;
                    // dK/dc = −g gᵀ/(1 + c s)², so dλ/dc = (gᵀφ)²/(1 + c s)² / φᵀ(2λM + C)φ
                    let c = x[k] * springs.scale;
                    let gphi = springs.project(plane, &phi);
                    let dlambda_dc =
                        gphi * gphi / ((1.0 + c * springs.s[plane]).powi(2)) / denominator;
                    let dw_du = dlambda_dc.im * springs.scale;
                    // z = ω₀²/ω² − 1: dz/dω = −2ω₀²/ω³
                    row[k] = -2.0 * w0 * w0 / w.powi(3) * dw_du;
                }
            }
            jacobian.push(row);
        }
        Ok(Linear { y, jacobian })
    }

    /// The weighted QP data of the linear model `lin` around `x0`: A = W J, b = W(y − y₀ + J x₀).
    fn weighted(&self, lin: &Linear, x0: &[f64]) -> (Vec<Vec<f64>>, Vec<f64>) {
        let a: Vec<Vec<f64>> = lin
            .jacobian
            .iter()
            .zip(&self.sigma_y)
            .map(|(row, s)| row.iter().map(|v| v / s).collect())
            .collect();
        let b = (0..lin.y.len())
            .map(|i| {
                let jx: f64 = lin.jacobian[i].iter().zip(x0).map(|(j, x)| j * x).sum();
                (self.y_measured[i] - lin.y[i] + jx) / self.sigma_y[i]
            })
            .collect();
        (a, b)
    }

    /// χ² of the eigen-model at `lin`'s state.
    fn chi2(&self, lin: &Linear) -> f64 {
        lin.y
            .iter()
            .zip(&self.y_measured)
            .zip(&self.sigma_y)
            .map(|((m, t), s)| ((m - t) / s).powi(2))
            .sum()
    }
}

/// $\min_x \tfrac12\lVert Ax - b\rVert^2 + \lambda \sum_k \lVert a_k\rVert x_k$ subject to
/// $0 \le x_k \le$ `upper` ($a_k$: column k of A; a nonnegative, column-weighted L1-regularised
/// least-squares problem; rows of `a` are the data), by clarabel.
/// The residual $u = Ax - b$ is a variable of its own, so the QP's $P$ is the identity on $u$
/// and $A$ enters only the (sparse) equality constraints.
pub fn nonnegative_l1_least_squares(
    a: &[Vec<f64>],
    b: &[f64],
    lambda: f64,
    upper: f64,
) -> Result<Vec<f64>> {
    let n = a.len();
    let m = a.first().map_or(0, Vec::len);
    if b.len() != n || a.iter().any(|r| r.len() != m) {
        return Err(Error::invalid(
            "a",
            "ragged",
            "every row needs one entry per unknown, b one per row",
        ));
    }
    if !(lambda.is_finite() && lambda >= 0.0) {
        return Err(Error::invalid("lambda", lambda, "must be finite and >= 0"));
    }
    if !(upper.is_finite() && upper > 0.0) {
        return Err(Error::invalid("upper", upper, "must be finite and > 0"));
    }
    if a.iter().flatten().chain(b).any(|v| !v.is_finite()) {
        return Err(Error::invalid("a, b", "non-finite", "must be finite"));
    }
    // variables z = [x (m); u (n)]
    let vars = m + n;
    let p = CscMatrix::new(
        vars,
        vars,
        (0..=vars).map(|k| k.saturating_sub(m)).collect(),
        (m..vars).collect(),
        vec![1.0; n],
    );
    // λ times each column's norm: an unweighted L1 would favour the places whose springs move
    // the frequencies most (fewer units of u buy the same fit), whatever the data say
    let mut q: Vec<f64> = (0..m)
        .map(|k| lambda * a.iter().map(|row| row[k] * row[k]).sum::<f64>().sqrt())
        .collect();
    q.extend(std::iter::repeat_n(0.0, n));
    // rows: n equalities A x − u = b, then m rows −x ≤ 0, then m rows x ≤ upper
    let (mut colptr, mut rowval, mut nzval) = (vec![0], Vec::new(), Vec::new());
    for k in 0..m {
        for (i, row) in a.iter().enumerate() {
            if row[k] != 0.0 {
                rowval.push(i);
                nzval.push(row[k]);
            }
        }
        rowval.extend([n + k, n + m + k]);
        nzval.extend([-1.0, 1.0]);
        colptr.push(rowval.len());
    }
    for i in 0..n {
        rowval.push(i);
        nzval.push(-1.0);
        colptr.push(rowval.len());
    }
    let constraints = CscMatrix::new(n + 2 * m, vars, colptr, rowval, nzval);
    let mut rhs = b.to_vec();
    rhs.extend(std::iter::repeat_n(0.0, m));
    rhs.extend(std::iter::repeat_n(upper, m));
    let cones = [
        SupportedConeT::ZeroConeT(n),
        SupportedConeT::NonnegativeConeT(2 * m),
    ];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-9)
        .tol_gap_rel(1e-9)
        .tol_feas(1e-9)
        .max_iter(200)
        .build()
        .map_err(|e| Error::numerical("clarabel", e.to_string()))?;
    let mut solver = DefaultSolver::new(&p, &q, &constraints, &rhs, &cones, settings)
        .map_err(|e| Error::numerical("clarabel", e.to_string()))?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {}
        other => {
            return Err(Error::numerical(
                "clarabel",
                format!("the damage-map QP ended {other:?}"),
            ));
        }
    }
    // the interior point stays strictly inside the box: snap what is within its tolerance
    Ok(solver.solution.x[..m]
        .iter()
        .map(|v| v.clamp(0.0, upper))
        .collect())
}

/// χ² of the linear fit ‖Ax − b‖².
fn linear_chi2(a: &[Vec<f64>], b: &[f64], x: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(row, bi)| (row.iter().zip(x).map(|(p, q)| p * q).sum::<f64>() - bi).powi(2))
        .sum()
}

/// 95 % point of χ² with `n` degrees of freedom: tabulated up to 8, Wilson–Hilferty above
/// (26.30 for n = 16 against the exact 26.296).
pub fn chi2_95(n: usize) -> f64 {
    if (1..=super::CHI2_95.len()).contains(&n) {
        return super::CHI2_95[n - 1];
    }
    let k = n.max(1) as f64;
    let h = 2.0 / (9.0 * k);
    k * (1.0 - h + 1.644_853_6 * h.sqrt()).powi(3)
}

/// λ at or above which the map is zero: the largest entry of $A^Tb$ over its column's norm (the
/// gradient of the misfit at x = 0 is $-A^Tb$).
fn lambda_max(a: &[Vec<f64>], b: &[f64]) -> f64 {
    let m = a.first().map_or(0, Vec::len);
    (0..m)
        .map(|k| {
            let norm = a.iter().map(|row| row[k] * row[k]).sum::<f64>().sqrt();
            let g = a.iter().zip(b).map(|(row, bi)| row[k] * bi).sum::<f64>();
            if norm > 0.0 { g / norm } else { 0.0 }
        })
        .fold(0.0, f64::max)
}

/// The discrepancy-principle λ of one linear model: (λ, x, χ², reached the target).
fn discrepancy(a: &[Vec<f64>], b: &[f64], target: f64) -> Result<(f64, Vec<f64>, f64, bool)> {
    let m = a.first().map_or(0, Vec::len);
    let top = lambda_max(a, b);
    let zero_chi2 = linear_chi2(a, b, &vec![0.0; m]);
    if zero_chi2 <= target || top == 0.0 {
        return Ok((top, vec![0.0; m], zero_chi2, zero_chi2 <= target));
    }
    let solve = |lambda: f64| -> Result<(Vec<f64>, f64)> {
        let x = nonnegative_l1_least_squares(a, b, lambda, FLEXIBILITY_RATIO_MAX)?;
        let c = linear_chi2(a, b, &x);
        Ok((x, c))
    };
    let (mut lo, mut hi) = ((top * 1e-10).ln(), top.ln());
    let (x_lo, c_lo) = solve(lo.exp())?;
    if c_lo > target {
        return Ok((lo.exp(), x_lo, c_lo, false));
    }
    let mut best = (lo.exp(), x_lo, c_lo);
    // χ²(λ) is nondecreasing: keep the largest λ whose χ² is within the target
    for _ in 0..40 {
        if hi - lo < 1e-3 {
            break;
        }
        let mid = 0.5 * (lo + hi);
        let (x, c) = solve(mid.exp())?;
        if c <= target {
            lo = mid;
            best = (mid.exp(), x, c);
        } else {
            hi = mid;
        }
    }
    Ok((best.0, best.1, best.2, true))
}

/// Deterministic standard normal samples (xorshift64 + Box–Muller).
fn normals(seed: u64, count: usize) -> Vec<f64> {
    let mut s = seed.max(1);
    let mut uniform = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        ((s >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    (0..count)
        .map(|_| {
            let (u, v) = (uniform(), uniform());
            (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
        })
        .collect()
}

/// The damage map of `rotor` (the healthy model) from `measured` (its standstill peaks).
pub fn damage_map(
    rotor: &Rotor,
    measured: &Measurements,
    options: &DamageMapOptions,
) -> Result<DamageMap> {
    if let Regularisation::Fixed(l) = options.regularisation
        && !(l.is_finite() && l >= 0.0)
    {
        return Err(Error::invalid("lambda", l, "must be finite and >= 0"));
    }
    let (setup, mut warnings) = Setup::new(rotor, measured)?;
    let n = setup.peaks.len();
    let m = setup.unknowns();
    let target = chi2_95(n);
    let mut x0 = vec![0.0; m];
    let mut lin = setup.linearise(&x0)?;
    let mut best: Option<Pass> = None;
    let mut linearisations = 0;
    let mut reached = false;
    for pass in 0..=options.relinearisations {
        let (a, b) = setup.weighted(&lin, &x0);
        let (lambda, x, c_lin) = match options.regularisation {
            Regularisation::Discrepancy => {
                let (l, x, c, ok) = discrepancy(&a, &b, target)?;
                reached = ok;
                (l, x, c)
            }
            Regularisation::Fixed(l) => {
                let x = nonnegative_l1_least_squares(&a, &b, l, FLEXIBILITY_RATIO_MAX)?;
                let c = linear_chi2(&a, &b, &x);
                (l, x, c)
            }
        };
        linearisations = pass + 1;
        let at_map = setup.linearise(&x)?;
        let c_true = setup.chi2(&at_map);
        // a re-linearised map is taken only where the eigen-model agrees it fits better; a
        // step that overshoots is halved (twice) before the passes stop
        let mut candidate = (x, c_true, at_map);
        if let Some(prev) = &best {
            let mut t = 0.5;
            while candidate.1 >= prev.3 && t > 0.2 {
                let xt: Vec<f64> = prev
                    .0
                    .iter()
                    .zip(&candidate.0)
                    .map(|(p, q)| p + t * (q - p))
                    .collect();
                let lt = setup.linearise(&xt)?;
                candidate = (xt, setup.chi2(&lt), lt);
                t *= 0.5;
            }
        }
        let (x, c_true, at_map) = candidate;
        let better = best.as_ref().is_none_or(|bst| c_true < bst.3);
        let done = c_true <= target || x.iter().all(|v| *v == 0.0);
        if better {
            best = Some((x.clone(), lambda, c_lin, c_true, lin, x0));
        }
        if done || !better {
            break;
        }
        x0 = x;
        lin = at_map;
    }
    let (x, lambda, chi2_linear, chi2, lin, x0) = best.expect("at least one pass");
    if !reached && matches!(options.regularisation, Regularisation::Discrepancy) {
        warnings.push(format!(
            "the map cannot explain the data to the stated noise (linear χ² {chi2_linear:.1} > \
             {target:.1}, the 95 % point for {n} frequencies): a model mismatch, a wrong noise \
             level, or damage beyond what the linearisation carries"
        ));
    }
    if chi2 > 2.0 * target && x.iter().any(|v| *v > 0.0) {
        warnings.push(format!(
            "with the map's losses the eigen-model leaves χ² = {chi2:.1} (target {target:.1}) \
             after {linearisations} linearisations: read the losses as indicative"
        ));
    }
    // parametric bootstrap at the chosen λ
    let (a, b) = setup.weighted(&lin, &x0);
    let samples: Vec<Vec<f64>> = (0..options.bootstrap_samples)
        .into_par_iter()
        .map(|s| {
            let noise = normals(
                options
                    .seed
                    .wrapping_add(0x9e37_79b9_7f4a_7c15u64.wrapping_mul(s as u64 + 1)),
                n,
            );
            let bs: Vec<f64> = b.iter().zip(&noise).map(|(v, e)| v + e).collect();
            nonnegative_l1_least_squares(&a, &bs, lambda, FLEXIBILITY_RATIO_MAX)
        })
        .collect::<Result<Vec<_>>>()?;
    // spreads of the losses x = u/(1 + u) and of u itself
    let spread_of = |f: &dyn Fn(f64) -> f64, k: usize| -> f64 {
        if samples.len() < 2 {
            return f64::INFINITY;
        }
        let v: Vec<f64> = samples.iter().map(|s| f(s[k])).collect();
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
    };
    let length = rotor.definition.length_m;
    // above the noise: more than twice its bootstrap spread, and alone enough to move some
    // frequency by one standard deviation
    let flag = |k: usize| {
        let effect = a.iter().map(|row| row[k].abs()).fold(0.0, f64::max) * x[k];
        x[k] > 0.0 && x[k] > 2.0 * spread_of(&|u| u, k) && effect >= 1.0
    };
    let elements: Vec<ElementLoss> = (0..rotor.element_count())
        .map(|e| ElementLoss {
            element: e,
            middle: 0.5 * (rotor.nodes_m[e] + rotor.nodes_m[e + 1]) / length,
            length: (rotor.nodes_m[e + 1] - rotor.nodes_m[e]) / length,
            loss_v: loss_of(x[2 * e]),
            loss_h: loss_of(x[2 * e + 1]),
            loss_v_std: spread_of(&loss_of, 2 * e),
            loss_h_std: spread_of(&loss_of, 2 * e + 1),
            flagged: flag(2 * e) || flag(2 * e + 1),
        })
        .collect();
    let mut places = Vec::new();
    let mut e = 0;
    while e < elements.len() {
        if !elements[e].flagged {
            e += 1;
            continue;
        }
        let first = e;
        while e + 1 < elements.len() && elements[e + 1].flagged {
            e += 1;
        }
        places.push(place(rotor, &setup, &x, &elements[first..=e])?);
        e += 1;
    }
    places.sort_by(|p, q| {
        let s = |d: &DamagedPlace| {
            d.added_flexibility_v_rad_per_n_m + d.added_flexibility_h_rad_per_n_m
        };
        s(q).total_cmp(&s(p))
    });
    let lambda_choice = match options.regularisation {
        Regularisation::Discrepancy => format!(
            "discrepancy principle: the largest λ leaving χ² ≤ {target:.2}, the 95 % point of χ² \
             with {n} degrees of freedom"
        ),
        Regularisation::Fixed(_) => "given".to_string(),
    };
    Ok(DamageMap {
        elements,
        places,
        lambda,
        lambda_choice,
        chi2_linear,
        chi2,
        chi2_target: target,
        frequencies: n,
        linearisations,
        warnings,
    })
}

/// Fractional stiffness loss $x = u/(1 + u)$ of an added flexibility ratio $u$.
fn loss_of(u: f64) -> f64 {
    u / (1.0 + u)
}

/// Largest added flexibility ratio searched: a loss of 0.999.
const FLEXIBILITY_RATIO_MAX: f64 = 999.0;

/// Deepest equivalent crack searched.
const EQUIVALENT_DEPTH_MAX: f64 = 0.95;

/// A place from its run of flagged elements (`u`: the map's flexibility ratios).
fn place(rotor: &Rotor, setup: &Setup, u: &[f64], run: &[ElementLoss]) -> Result<DamagedPlace> {
    let length = rotor.definition.length_m;
    let (mut flex_v, mut flex_h, mut moment) = (0.0, 0.0, 0.0);
    let mut largest: f64 = 0.0;
    for el in run {
        let scale = setup.elements[el.element].scale;
        let (cv, ch) = (u[2 * el.element] * scale, u[2 * el.element + 1] * scale);
        flex_v += cv;
        flex_h += ch;
        moment += (cv + ch) * el.middle;
        largest = largest.max(el.loss_v).max(el.loss_h);
    }
    let weight = flex_v + flex_h;
    let position = if weight > 0.0 {
        moment / weight
    } else {
        run[0].middle
    };
    let first = &run[0];
    let last = &run[run.len() - 1];
    let extent = (
        first.middle - 0.5 * first.length,
        last.middle + 0.5 * last.length,
    );
    let equivalent_depth_ratio = equivalent_depth(rotor, position * length, weight)?;
    Ok(DamagedPlace {
        elements: (first.element, last.element),
        position,
        extent,
        largest_loss: largest,
        added_flexibility_v_rad_per_n_m: flex_v,
        added_flexibility_h_rad_per_n_m: flex_h,
        equivalent_depth_ratio,
        equivalent_orientation_deg: 180.0,
    })
}

/// Depth ratio of the open crack at `position_m` whose bending compliances (both planes)
/// add up to `flexibility` (bisection; the compliance grows with depth).
fn equivalent_depth(rotor: &Rotor, position_m: f64, flexibility: f64) -> Result<Option<f64>> {
    let starts = crate::model::geometry::segment_starts(&rotor.shaft);
    let (segment, t) = crate::model::geometry::locate(&starts, position_m);
    let body = &rotor.shaft[segment].body;
    let (outer, inner) = body.diameters_at(t);
    let options = rotor.definition.crack_model.flexibility;
    let bending = |depth: f64| -> Result<f64> {
        let c = crack_compliance_tube_cached(
            &body.material,
            0.5 * outer,
            inner / outer,
            depth,
            Opening::Full,
            &options,
        )?;
        let f = fixed_frame(&c, std::f64::consts::PI);
        Ok(f[(2, 2)] + f[(3, 3)])
    };
    // a hollow section's crack must stop short of the bore
    let deepest = EQUIVALENT_DEPTH_MAX.min(1.0 - inner / outer - 1e-3);
    if bending(deepest)? < flexibility {
        return Ok(None);
    }
    let (mut lo, mut hi) = (0.0, deepest);
    while hi - lo > 1e-4 {
        let mid = 0.5 * (lo + hi);
        if bending(mid)? < flexibility {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(Some(0.5 * (lo + hi)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::modal::analyse;
    use crate::model::definition::CrackDefinition;
    use crate::model::file::ModelFile;

    /// The spring sensitivities dz/du equal central differences of the eigen-solves of the
    /// spring-modified system, at a damaged state (so that the pairs are split and each
    /// frequency is differentiable).
    #[test]
    fn sensitivities_equal_finite_differences() {
        let mut f = ModelFile::default_model();
        f.disks[0].position = Some(0.4);
        let rotor = f.build().unwrap();
        let mut def = f.definition().unwrap();
        def.cracks.push(CrackDefinition {
            position_m: 0.3 * def.length_m,
            depth_ratio: 0.5,
            orientation_rad: std::f64::consts::PI,
        });
        let cracked = Rotor::new(def).unwrap();
        let hz: Vec<f64> = analyse(&cracked, 0.0, 8, Solver::Krylov)
            .unwrap()
            .modes
            .iter()
            .map(|m| m.frequency_hz)
            .collect();
        let m = Measurements {
            relative_std: 1e-3,
            cracked_hz: hz,
            ..Default::default()
        };
        let (setup, _) = Setup::new(&rotor, &m).unwrap();
        let mut x = vec![0.0; setup.unknowns()];
        x[14] = 0.4;
        x[15] = 0.1;
        x[35] = 0.3;
        x[20] = 0.05;
        x[21] = 0.02;
        let lin = setup.linearise(&x).unwrap();
        let h = 1e-6;
        for k in [14usize, 15, 20, 21, 35] {
            let (mut lo, mut hi) = (x.clone(), x.clone());
            lo[k] = (x[k] - h).max(0.0);
            hi[k] = x[k] + h;
            let (a, b) = (setup.linearise(&lo).unwrap(), setup.linearise(&hi).unwrap());
            let scale = lin.jacobian.iter().map(|r| r[k].abs()).fold(0.0, f64::max);
            for (i, row) in lin.jacobian.iter().enumerate() {
                let fd = (b.y[i] - a.y[i]) / (hi[k] - lo[k]);
                assert!(
                    (fd - row[k]).abs() <= 1e-5 * scale,
                    "unknown {k}, peak {i}: {} vs {fd}",
                    row[k]
                );
            }
        }
    }
}
