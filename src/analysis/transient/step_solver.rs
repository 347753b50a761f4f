//! The linear algebra of one Newmark step: the effective matrix factorised per (Ω, Ω̇, h) as a
//! band LU or a reduced model's dense inverse, and the Woodbury update of the breathing cracks.

use nalgebra::Matrix4;

use super::*;
use crate::element::bearing::BearingCoefficients;
use crate::error::{Error, Result};
use crate::linalg::banded::{Banded, BandedLu};
use breathing_update::Breathing;

/// Largest relative size of the neglected remainder when a step over a speed ramp is solved
/// with the factorisation of a nearby speed (see [`Effective::solving`]).
pub(super) const REUSE_TOLERANCE: f64 = 1e-12;

/// Corrections a step may take before the effective matrix is factorised anew at the step's
/// own speed; a step that needed more than [`KEEP_AFTER`] has the next step refactorise.
pub(super) const MAX_CORRECTIONS: usize = 4;
pub(super) const KEEP_AFTER: usize = 1;

/// Factorised effective matrix at one (Ω, Ω̇, h).
///
/// Over a speed ramp, S changes with Ω and Ω̇ only through $\Delta S = (2/h)\Delta\Omega\,G +
/// \Delta\dot\Omega\,K_{st}$. A step at (Ω, Ω̇) near the factorised (Ω₀, Ω̇₀) (`solving` ≠
/// `key`) is solved with the factorisation of $A_0 = S_0 + U\Delta U^T$ (the breathing update
/// included) as the Neumann series $x = \sum_k \delta_k$, $\delta_0 = A_0^{-1}b$,
/// $\delta_k = -A_0^{-1}\Delta S\,\delta_{k-1}$, whose ratio is
/// $\rho = \|A_0^{-1}\Delta S\| \approx h|\Delta\Omega|\,\|M^{-1}G\|/2$: about 1e-6 per 0.01 rad/s
/// at h = 1e-4 s, so one correction covers about that much speed. The series stops when the
/// estimated remainder $\|\delta_k\|^2/\|\delta_{k-1}\|$ is below [`REUSE_TOLERANCE`] × ‖x‖, i.e. the step solves the Newmark equations with a matrix
/// within 1e-12 of the exact one; a step that needs more than [`KEEP_AFTER`] corrections makes
/// the next one refactorise at its own speed, and one that does not converge in
/// [`MAX_CORRECTIONS`] is solved again after refactorising.
#[derive(Debug, Clone)]
pub(super) struct Effective {
    /// (Ω₀, Ω̇₀, h) of the factorisation
    pub(super) key: [f64; 3],
    /// (Ω, Ω̇) of the step being solved
    pub(super) solving: [f64; 2],
    /// corrections the last step took (refactorise when above [`KEEP_AFTER`])
    pub(super) corrections: usize,
    /// solves with the effective matrix S
    pub(super) solver: StepSolver,
    /// $W = S^{-1}U$ (columns)
    pub(super) w: Vec<Vec<f64>>,
    /// $Z = U^TW$, row-major 4m × 4m
    pub(super) z: Vec<f64>,
    pub(super) bearings: Vec<BearingCoefficients>,
}

/// How a step solves with S: band LU for the full model; dense products for a reduced model,
/// whose matrices are full (dense products beat band sweeps and triangular solves there).
#[derive(Debug, Clone)]
pub(super) enum StepSolver {
    Band {
        lu: Box<BandedLu>,
        /// $D = C + C_s + \Omega G$
        damping: Banded,
    },
    Dense(DenseStep),
}

impl StepSolver {
    /// `b` ← $S^{-1}b$.
    pub(super) fn solve(&self, b: &mut [f64]) {
        match self {
            StepSolver::Band { lu, .. } => lu.solve_in_place(b),
            StepSolver::Dense(d) => d.solve_alone(b),
        }
    }
}

/// A reduced model's matrices as dense row-major ones, the speed-independent parts of S and D
/// made once per step length (and per speed when a bearing is tabulated against it).
#[derive(Debug, Clone)]
pub(super) struct DenseParts {
    pub(super) key: [f64; 2],
    pub(super) r: usize,
    /// K + (2/h)(C + C_s) + (4/h²)M (r × r)
    pub(super) base: Vec<f64>,
    /// $[M\;\; C + C_s]$ (r × 2r)
    pub(super) mass_damping: Vec<f64>,
    pub(super) gyroscopic: Vec<f64>,
    pub(super) k_st: Vec<f64>,
}

impl DenseParts {
    pub(super) fn new(
        key: [f64; 2],
        base: &Banded,
        damping: &Banded,
        mass: &Banded,
        g: &Banded,
        k_st: &Banded,
    ) -> Self {
        let r = base.size();
        let dense = |m: &Banded| {
            let mut a = vec![0.0; r * r];
            for i in 0..r {
                let (lo, row) = m.row(i);
                a[i * r + lo..i * r + lo + row.len()].copy_from_slice(row);
            }
            a
        };
        let (m, c) = (dense(mass), dense(damping));
        let mut mass_damping = vec![0.0; 2 * r * r];
        for i in 0..r {
            mass_damping[2 * i * r..(2 * i + 1) * r].copy_from_slice(&m[i * r..(i + 1) * r]);
            mass_damping[(2 * i + 1) * r..(2 * i + 2) * r].copy_from_slice(&c[i * r..(i + 1) * r]);
        }
        Self {
            key,
            r,
            base: dense(base),
            mass_damping,
            gyroscopic: dense(g),
            k_st: dense(k_st),
        }
    }
}

/// A reduced model's step as two dense matrix–vector products (faer's, vectorised for the CPU
/// it runs on): the right-hand side $f + [M\;\; D](x_1, x_2)$, then $S^{-1}$ times it, with
/// $S^{-1}$ formed once per (Ω, Ω̇, h) by Gauss–Jordan elimination. A new speed costs one
/// r × r inversion and no r × r × r products.
#[derive(Debug, Clone)]
pub(super) struct DenseStep {
    /// $S^{-1}$, row-major (r × r): each product is r dot products over contiguous rows
    /// (faster than column updates at these sizes, measured)
    pub(super) inverse: Vec<f64>,
    /// $[M\;\; D]$, row-major (r × 2r)
    pub(super) mass_damping: Vec<f64>,
    /// (x₁, x₂), then the right-hand side
    pub(super) input: Vec<f64>,
}

impl DenseStep {
    pub(super) fn new(parts: &DenseParts, speed: f64, accel: f64, h: f64) -> Result<Self> {
        let r = parts.r;
        let g = 2.0 * speed / h;
        let mut inverse: Vec<f64> = parts
            .base
            .iter()
            .zip(&parts.gyroscopic)
            .zip(&parts.k_st)
            .map(|((b, gy), k)| b + g * gy + accel * k)
            .collect();
        crate::linalg::small_dense::invert_in_place(&mut inverse, r).map_err(|_| {
            Error::numerical("reduced time step", "the effective matrix is singular")
        })?;
        let mut mass_damping = parts.mass_damping.clone();
        if speed != 0.0 {
            for (i, gy) in parts.gyroscopic.chunks_exact(r).enumerate() {
                let d = &mut mass_damping[(2 * i + 1) * r..(2 * i + 2) * r];
                for (x, y) in d.iter_mut().zip(gy) {
                    *x += speed * y;
                }
            }
        }
        Ok(Self {
            inverse,
            mass_damping,
            input: vec![0.0; 2 * r],
        })
    }

    /// `b` ← $S^{-1}b$ (for the Woodbury columns, not per step).
    pub(super) fn solve_alone(&self, b: &mut [f64]) {
        let x: Vec<f64> = self
            .inverse
            .chunks_exact(b.len())
            .map(|row| row.iter().zip(b.iter()).map(|(a, y)| a * y).sum())
            .collect();
        b.copy_from_slice(&x);
    }

    /// `rhs` ← $S^{-1}(\mathrm{rhs} + Mx_1 + Dx_2)$.
    pub(super) fn solve(&mut self, x1: &[f64], x2: &[f64], rhs: &mut [f64]) {
        use faer::linalg::matmul::matmul;
        let r = rhs.len();
        self.input[..r].copy_from_slice(x1);
        self.input[r..].copy_from_slice(x2);
        // a row-major matrix is the column-major storage of its transpose
        matmul(
            faer::ColMut::from_slice_mut(rhs).as_mat_mut(),
            faer::Accum::Add,
            faer::MatRef::from_column_major_slice(&self.mass_damping, 2 * r, r).transpose(),
            faer::ColRef::from_slice(&self.input).as_mat(),
            1.0,
            faer::Par::Seq,
        );
        let b = &mut self.input[..r];
        b.copy_from_slice(rhs);
        matmul(
            faer::ColMut::from_slice_mut(rhs).as_mat_mut(),
            faer::Accum::Replace,
            faer::MatRef::from_column_major_slice(&self.inverse, r, r).transpose(),
            faer::ColRef::from_slice(b).as_mat(),
            1.0,
            faer::Par::Seq,
        );
    }
}

/// $x \leftarrow x - Wc$ with $(I + \Delta X Z)c = \Delta X U^T x$ ($\Delta X$ block diagonal).
pub(super) fn woodbury(
    breathing: &Breathing,
    kernels: &[Matrix4<f64>],
    w: &[Vec<f64>],
    z: &[f64],
    work: &mut [f64],
    x: &mut [f64],
) -> Result<()> {
    let m4 = w.len();
    if kernels.iter().all(|k| k.iter().all(|v| *v == 0.0)) {
        return Ok(());
    }
    let (a, rest) = work.split_at_mut(m4 * m4);
    let (p, c) = rest.split_at_mut(m4);
    breathing.project(x, p);
    // A = I + ΔX Z, c = ΔX p
    for i in 0..m4 {
        let (e, li) = (i / 4, i % 4);
        let k = &kernels[e];
        c[i] = (0..4).map(|j| k[(li, j)] * p[4 * e + j]).sum();
        for j in 0..m4 {
            let s: f64 = (0..4).map(|t| k[(li, t)] * z[(4 * e + t) * m4 + j]).sum();
            a[i * m4 + j] = s + if i == j { 1.0 } else { 0.0 };
        }
    }
    solve_small(a, c, m4)?;
    for (wj, cj) in w.iter().zip(c.iter()) {
        if *cj != 0.0 {
            for (xi, wi) in x.iter_mut().zip(wj) {
                *xi -= cj * wi;
            }
        }
    }
    Ok(())
}

/// Gaussian elimination with partial pivoting on a small dense row-major system (in place).
pub(super) fn solve_small(a: &mut [f64], b: &mut [f64], n: usize) -> Result<()> {
    if n == 4 {
        // one cracked element: nalgebra's fixed-size LU, the same partial pivoting (0.05 µs per
        // step against 0.09 µs for the loops below, measured with perf)
        let m = Matrix4::from_row_slice(a);
        let x = m
            .lu()
            .solve(&nalgebra::Vector4::from_column_slice(b))
            .filter(|x| x.iter().all(|v| v.is_finite()))
            .ok_or_else(|| {
                Error::numerical("breathing update", "the low-rank correction is singular")
            })?;
        b.copy_from_slice(x.as_slice());
        return Ok(());
    }
    crate::linalg::small_dense::solve_in_place(a, b, n, "breathing update")
        .map_err(|_| Error::numerical("breathing update", "the low-rank correction is singular"))
}

impl Effective {
    /// `x` ← the breathing cracks' Woodbury update of `x` = $S^{-1}b$, i.e. $A^{-1}b$ with the
    /// kernel changes `kernels` of the step (nothing when no kernel changed or there is no crack).
    pub(super) fn breathe(
        &self,
        breathing: &Breathing,
        kernels: &[Matrix4<f64>],
        work: &mut [f64],
        x: &mut [f64],
    ) -> Result<()> {
        woodbury(breathing, kernels, &self.w, &self.z, work, x)
    }
}

impl Simulator {
    /// Make the effective matrix ready for a step at (Ω, Ω̇, h): kept when it was factorised for
    /// these, or for a nearby speed and acceleration on a ramp with the same h (the step then
    /// corrects for the difference, [`Effective`]), else factorised anew.
    pub(super) fn effective(&mut self, speed: f64, accel: f64, h: f64) -> Result<()> {
        let key = [speed, accel, h];
        let reuse = self.reuse_factorisation && self.reduction.is_none() && !self.speed_dependent;
        if let Some(e) = self.effective.as_mut() {
            let near = reuse
                && e.key[2] == h
                && e.corrections <= KEEP_AFTER
                && matches!(e.solver, StepSolver::Band { .. });
            if e.key == key || near {
                e.solving = [speed, accel];
                return Ok(());
            }
        }
        self.factorise(speed, accel, h)
    }

    /// Factorise the effective matrix at (Ω, Ω̇, h) (see [`Simulator::effective`]).
    pub(super) fn factorise(&mut self, speed: f64, accel: f64, h: f64) -> Result<()> {
        let key = [speed, accel, h];
        self.factorisations += 1;
        // K + (2/h)(C + C_s) + (4/h²)M and C + C_s change only with h, and with the speed when
        // a bearing's coefficients are tabulated against it
        let static_key = [if self.speed_dependent { speed } else { 0.0 }, h];
        if self.static_part.as_ref().is_none_or(|s| s.0 != static_key) {
            let (k, c) = self.stiffness_damping(speed)?;
            let c_total = match &self.structural {
                Some(s) => Banded::combination(&[(1.0, &c), (1.0, s)])?,
                None => c,
            };
            let base = Banded::combination(&[
                (1.0, &k),
                (2.0 / h, &c_total),
                (4.0 / (h * h), &self.mass),
            ])?;
            self.static_part = Some((static_key, base, c_total));
        }
        let (_, base, c_total) = self.static_part.as_ref().expect("built above");
        let solver = match self.reduction {
            Some(_) => {
                if self
                    .dense_parts
                    .as_ref()
                    .is_none_or(|d| d.key != static_key)
                {
                    self.dense_parts = Some(DenseParts::new(
                        static_key,
                        base,
                        c_total,
                        &self.mass,
                        &self.gyroscopic,
                        &self.k_st,
                    ));
                }
                let parts = self.dense_parts.as_ref().expect("built above");
                StepSolver::Dense(DenseStep::new(parts, speed, accel, h)?)
            }
            None => StepSolver::Band {
                lu: Box::new(BandedLu::factor_terms(&[
                    (1.0, base),
                    (2.0 * speed / h, &self.gyroscopic),
                    (accel, &self.k_st),
                ])?),
                damping: Banded::combination(&[(1.0, c_total), (speed, &self.gyroscopic)])?,
            },
        };
        let w: Vec<Vec<f64>> = self
            .basis
            .iter()
            .map(|u| {
                let mut x = u.clone();
                solver.solve(&mut x);
                x
            })
            .collect();
        let m4 = w.len();
        let mut z = vec![0.0; m4 * m4];
        let mut col = vec![0.0; m4];
        for (j, wj) in w.iter().enumerate() {
            self.breathing.project(wj, &mut col);
            for i in 0..m4 {
                z[i * m4 + j] = col[i];
            }
        }
        let bearings = self.rotor.bearing_coefficients_at(speed)?;
        self.effective = Some(Effective {
            key,
            solving: [speed, accel],
            corrections: 0,
            solver,
            w,
            z,
            bearings,
        });
        Ok(())
    }
}
