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

use rayon::prelude::*;
use serde::Serialize;

use crate::error::{Error, Result};
use crate::model::rotor::Rotor;

mod linear_model;
mod places;
mod sparse_fit;

pub use sparse_fit::{chi2_95, nonnegative_l1_least_squares};

use linear_model::*;
use places::*;
use sparse_fit::*;

use super::measurement::Measurements;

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

/// Largest added flexibility ratio searched: a loss of 0.999.
const FLEXIBILITY_RATIO_MAX: f64 = 999.0;

/// Deepest equivalent crack searched.
const EQUIVALENT_DEPTH_MAX: f64 = 0.95;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::modal::{Solver, analyse};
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
