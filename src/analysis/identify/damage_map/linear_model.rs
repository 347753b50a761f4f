//! The linear model of the map: rotational springs at every element's middle in each bending
//! plane (Sherman–Morrison on the element kernel) and the eigenvalue sensitivities of the
//! frequencies to them, at the rotor's nominal state.

use faer::c64;

use crate::analysis::modal::{ModalResult, Solver, analyse_system};
use crate::crack::element::{equilibrium_matrix, transfer};
use crate::element::shaft::ElementMatrix;
use crate::error::{Error, Result};
use crate::linalg::banded::Banded;
use crate::model::rotor::{Rotor, SystemMatrices};
use nalgebra::SVector;

use crate::analysis::identify::forward::{Forward, Parameterisation, match_peaks, modes_for};
use crate::analysis::identify::measurement::{MeasuredPeak, Measurements, plane_of};

use super::*;

/// One accepted pass: (x, λ, linear χ², eigen-model χ², the linear model it came from, that
/// model's expansion point).
pub(super) type Pass = (Vec<f64>, f64, f64, f64, Linear, Vec<f64>);

/// A linear model of $z = \omega_0^2/\omega^2 - 1$ around a state of the springs.
pub(super) struct Linear {
    /// $z_i(u)$ of the eigen-model at the state.
    pub(super) y: Vec<f64>,
    /// $\partial z_i/\partial u_k$, rows per peak.
    pub(super) jacobian: Vec<Vec<f64>>,
}

/// The element blocks and the healthy system, shared by every linearisation.
pub(super) struct Setup<'a> {
    pub(super) rotor: &'a Rotor,
    pub(super) peaks: Vec<MeasuredPeak>,
    pub(super) baseline_hz: Vec<f64>,
    /// measured $z$ and its standard deviation
    pub(super) y_measured: Vec<f64>,
    pub(super) sigma_y: Vec<f64>,
    pub(super) system: SystemMatrices,
    pub(super) elements: Vec<Springs>,
}

/// A rotational spring at the middle of one element, in each plane: with compliance $c$ in series
/// with the element (as a crack adds, docs/physics.md §4), the element kernel becomes
/// $X(c) = (C_e + c\,b b^T)^{-1}$, so by Sherman–Morrison
/// $K_e(c) = K_e - \frac{c}{1 + c s}\,g g^T$ with $g = \mathcal T X b$, $s = b^T X b$, where $b$
/// carries the node-2 loads to the moment at the middle. The unknown is $u = c\,EI_e/\ell_e$, the
/// spring's flexibility over the element's own ($x = u/(1 + u)$ is the loss of the element's
/// bending stiffness under a uniform moment).
pub(super) struct Springs {
    /// $g$ of the V and H planes.
    pub(super) g: [SVector<f64, 8>; 2],
    /// $s$ of the V and H planes.
    pub(super) s: [f64; 2],
    /// $\ell_e/EI_e$ \[rad/(N m)\]: $c = u\,\ell_e/EI_e$.
    pub(super) scale: f64,
    /// Reduced indices of the element's DOFs.
    pub(super) dofs: [Option<usize>; 8],
}

impl Springs {
    pub(super) fn new(rotor: &Rotor, e: usize) -> Result<Self> {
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
    pub(super) fn project(&self, plane: usize, phi: &[c64]) -> c64 {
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
pub(super) fn quadratic(a: &Banded, phi: &[c64]) -> c64 {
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
pub(super) fn in_plane(rotor: &Rotor, shape: &[c64], plane: usize) -> Vec<c64> {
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

pub(super) fn norm(v: &[c64]) -> f64 {
    v.iter().map(|c| c.norm_sqr()).sum::<f64>().sqrt()
}

impl<'a> Setup<'a> {
    pub(super) fn new(rotor: &'a Rotor, measured: &Measurements) -> Result<(Self, Vec<String>)> {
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

    pub(super) fn unknowns(&self) -> usize {
        2 * self.elements.len()
    }

    /// The system with the losses `x` applied.
    pub(super) fn damaged(&self, x: &[f64]) -> Result<SystemMatrices> {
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
    pub(super) fn linearise(&self, x: &[f64]) -> Result<Linear> {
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
    pub(super) fn weighted(&self, lin: &Linear, x0: &[f64]) -> (Vec<Vec<f64>>, Vec<f64>) {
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
    pub(super) fn chi2(&self, lin: &Linear) -> f64 {
        lin.y
            .iter()
            .zip(&self.y_measured)
            .zip(&self.sigma_y)
            .map(|((m, t), s)| ((m - t) / s).powi(2))
            .sum()
    }
}
