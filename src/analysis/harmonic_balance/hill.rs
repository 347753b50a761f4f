//! Stability of the periodic solution by Hill's method: the Floquet exponents of the rotor
//! with breathing cracks, from the harmonic-balance Jacobian of the perturbation equation.
//!
//! A perturbation $\delta q$ of the periodic solution obeys the same equation without loads,
//! $M\ddot{\delta q} + D(\Omega)\dot{\delta q} + \big(K + U\Delta X(\Omega t)U^T\big)\delta q = 0$:
//! the breathing follows the shaft angle, so the perturbation equation is linear with
//! coefficients of period $T = 2\pi/\Omega$ (and the stability is the same for every load). By
//! Floquet's theorem its solutions are $e^{\mu t}p(t)$ with p of period T. Writing
//! $p = \sum_k P_k e^{ik\Omega t}$ in the first-order form $\dot x = A(t)x$,
//! $A(t) = \sum_p A_p e^{ip\Omega t}$, gives Hill's eigenvalue problem
//! $$\mu P_k = \sum_l A_{k-l}P_l - ik\Omega P_k,\qquad |k|,|l| \le H_h$$
//! (Hill 1886; Lazarus & Thomas, C. R. Mécanique 338 (2010) 510–517). The motion grows when an
//! exponent has $\mathrm{Re}\,\mu > 0$; the breathing crack's parametric instability (near a
//! critical speed for an open crack's 2X stiffness variation, at fractions of it for a breathing
//! one) shows as a speed range with such an exponent.
//!
//! **Reduction.** The full Hill matrix has $(2H_h+1)\cdot 2n$ rows. It is written on a
//! Rayleigh–Ritz basis V instead: the lowest undamped modes of the rotor as built (symmetric
//! part of its stiffness at rest) plus the static responses $K^{-1}U$ to the cracks' 4 kernel
//! directions per cracked element, which carry the cracks' local flexibility exactly at low
//! frequency. The basis is M-orthonormalised and rotated to its own Ritz modes. On it the state
//! is $x = (W\eta, \dot\eta)$ with $W = \mathrm{diag}(\omega_i)$, which keeps the entries of A
//! within the modes' frequencies instead of their squares.
//!
//! **Selection.** The truncated matrix holds each exponent $2H_h+1$ times, shifted by
//! $ik\Omega$; the copies far from the central harmonic are spoiled by the truncation. Of all
//! eigenvalues the $2r$ whose eigenvectors weigh most in the central block are kept (Lazarus &
//! Thomas's criterion), and their imaginary parts are wrapped into $(-\Omega/2, \Omega/2]$.
//!
//! [`HillModel::monodromy_exponents`] computes the same exponents from the monodromy matrix of
//! the same reduced model (exact exponentials of the sampled A over one revolution): a check of
//! the truncation in $H_h$, sharing nothing with the Hill eigen-solve.

use faer::c64;
use nalgebra::{DMatrix, SymmetricEigen};

use super::Problem;
use crate::analysis::modal::dense::symmetric_generalized;
use crate::analysis::unbalance::quadratic;
use crate::error::{Error, Result};
use crate::linalg::banded::{BandFactor, Banded};
use crate::linalg::complex_band::QuadraticBand;

/// Undamped modes in the Ritz basis when the caller leaves it open.
pub const DEFAULT_HILL_MODES: usize = 12;
/// Harmonics of the Hill matrix when the caller leaves it open.
pub const DEFAULT_HILL_HARMONICS: usize = 4;
/// Largest Hill matrix (rows) a run may build: a dense complex eigen-solve of this size takes
/// about a second.
pub const MAX_HILL_SIZE: usize = 2400;
/// Growth rates below this fraction of the reduced model's largest rate are rounding.
const GROWTH_TOLERANCE: f64 = 1e-9;
/// Up to this many free DOFs the Ritz modes come from a dense eigen-solve.
const DENSE_LIMIT: usize = 1500;

/// How the stability is computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HillOptions {
    /// Undamped modes of the rotor as built in the Ritz basis (≥ 2; the cracks' static
    /// responses are added to them).
    pub modes: usize,
    /// Harmonics $H_h$ of the Hill matrix (1..=the balance's H).
    pub harmonics: usize,
}

impl Default for HillOptions {
    fn default() -> Self {
        Self {
            modes: DEFAULT_HILL_MODES,
            harmonics: DEFAULT_HILL_HARMONICS,
        }
    }
}

/// The stability of the periodic solution at one speed.
#[derive(Debug, Clone, PartialEq)]
pub struct Stability {
    /// Spin speed [rad/s].
    pub speed_rad_s: f64,
    /// The Floquet exponents μ \[1/s\], imaginary parts in (−Ω/2, Ω/2], by decreasing real part.
    pub exponents: Vec<c64>,
    /// The largest real part \[1/s\] (> 0: a perturbation grows like $e^{\mathrm{Re}\,\mu\,t}$).
    pub max_real_1_s: f64,
    /// No exponent grows (rates within rounding of zero count as stable).
    pub stable: bool,
}

/// The reduced perturbation equation at one speed: $\dot x = A(\varphi)x$ with
/// $x = (W\eta, \dot\eta)$.
struct Reduced {
    /// $A$ with the cracks as built (φ = 0 of the kernel change removed: $A_0$ of the mean is
    /// `base` + the mean kernel change)
    base: DMatrix<f64>,
    /// $M_r^{-1}$ (≈ I)
    mass_inverse: DMatrix<f64>,
    /// $W^{-1}$ diagonal
    w_inverse: Vec<f64>,
    /// largest |entry| scale of A (the fastest rate of the model) \[1/s\]
    rate_scale: f64,
}

/// The Ritz basis of a problem and what does not depend on the speed.
pub struct HillModel {
    options: HillOptions,
    /// r M-orthonormal Ritz vectors on the free DOFs
    basis: Vec<Vec<f64>>,
    /// $P = U^TV$ (4m × r)
    crack_projection: DMatrix<f64>,
}

impl HillModel {
    /// Build the Ritz basis of `problem`'s rotor.
    pub fn new(problem: &Problem, options: &HillOptions) -> Result<Self> {
        if options.modes < 2 {
            return Err(Error::invalid(
                "hill modes",
                options.modes,
                "must be at least 2",
            ));
        }
        if !(1..=problem.harmonics).contains(&options.harmonics) {
            return Err(Error::invalid(
                "hill harmonics",
                options.harmonics,
                format!(
                    "must be in 1..={} (the harmonics of the balance)",
                    problem.harmonics
                ),
            ));
        }
        let rotor = problem.rotor;
        let n = rotor.dof_count();
        let at_rest = match &problem.fixed {
            Some(t) => t.stiffness.clone(),
            None => quadratic(rotor, problem.structural.as_ref(), 0.0)?.stiffness,
        };
        let stiffness = symmetric_part(&at_rest)?;
        let mass = rotor.mass_band();
        let modes = options.modes.min(n);
        let mut candidates = lowest_modes(&stiffness, mass, modes)?;
        let factor = BandFactor::factor_combination(&[(1.0, &stiffness)], true).map_err(|_| {
            Error::unsolvable(
                "Hill's method needs a supported rotor: the stiffness at rest is singular",
            )
        })?;
        for u in &problem.basis {
            let mut x = u.clone();
            factor.solve_in_place(&mut x);
            candidates.push(x);
        }
        let basis = m_orthonormal(candidates, mass);
        let r = basis.len();
        // Rayleigh–Ritz on the basis: rotate to the Ritz modes (ascending)
        let mut kr = DMatrix::<f64>::zeros(r, r);
        project(&stiffness, &basis, &mut kr);
        let kr = (&kr + kr.transpose()) * 0.5;
        let eig = SymmetricEigen::new(kr);
        let mut order: Vec<usize> = (0..r).collect();
        order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
        let basis: Vec<Vec<f64>> = order
            .iter()
            .map(|&j| {
                let mut v = vec![0.0; n];
                for (i, b) in basis.iter().enumerate() {
                    let c = eig.eigenvectors[(i, j)];
                    v.iter_mut().zip(b).for_each(|(a, x)| *a += c * x);
                }
                v
            })
            .collect();
        let size = (2 * options.harmonics + 1) * 2 * basis.len();
        if size > MAX_HILL_SIZE {
            return Err(Error::invalid(
                "hill matrix",
                size,
                format!(
                    "(2·harmonics + 1)·2·(modes + 4·cracked elements) rows must be at most \
                     {MAX_HILL_SIZE}: ask for fewer modes or harmonics"
                ),
            ));
        }
        let m = problem.basis.len();
        let crack_projection = DMatrix::from_fn(m, r, |a, j| dot(&problem.basis[a], &basis[j]));
        Ok(Self {
            options: *options,
            basis,
            crack_projection,
        })
    }

    /// Size r of the Ritz basis.
    pub fn basis_size(&self) -> usize {
        self.basis.len()
    }

    /// Rows of the Hill matrix: $(2H_h + 1)\cdot 2r$.
    pub fn hill_size(&self) -> usize {
        (2 * self.options.harmonics + 1) * 2 * self.basis.len()
    }

    fn reduced(&self, problem: &Problem, speed_rad_s: f64) -> Result<Reduced> {
        if !(speed_rad_s.is_finite() && speed_rad_s > 0.0) {
            return Err(Error::invalid(
                "speed",
                speed_rad_s,
                "Hill's method and the monodromy need a spin speed > 0 (a periodic motion)",
            ));
        }
        let rotor = problem.rotor;
        let local;
        let t: &QuadraticBand = match &problem.fixed {
            Some(t) => t,
            None => {
                local = quadratic(rotor, problem.structural.as_ref(), speed_rad_s)?;
                &local
            }
        };
        let r = self.basis.len();
        let mut kr = DMatrix::<f64>::zeros(r, r);
        let mut dr = DMatrix::<f64>::zeros(r, r);
        let mut mr = DMatrix::<f64>::zeros(r, r);
        project(&t.stiffness, &self.basis, &mut kr);
        project(&t.damping, &self.basis, &mut dr);
        project(&t.mass, &self.basis, &mut mr);
        if problem.fixed.is_some() && speed_rad_s != 0.0 {
            let mut gr = DMatrix::<f64>::zeros(r, r);
            project(rotor.gyroscopic_band(), &self.basis, &mut gr);
            dr += gr * speed_rad_s;
        }
        let mass_inverse = mr.try_inverse().ok_or_else(|| {
            Error::numerical("Hill's method", "the reduced mass matrix is singular")
        })?;
        let kd = (0..r).map(|i| kr[(i, i)].abs()).fold(0.0, f64::max);
        let w: Vec<f64> = (0..r)
            .map(|i| kr[(i, i)].abs().max(1e-12 * kd).sqrt())
            .collect();
        let w_inverse: Vec<f64> = w.iter().map(|x| 1.0 / x).collect();
        let mk = &mass_inverse * &kr;
        let md = &mass_inverse * &dr;
        let mut base = DMatrix::<f64>::zeros(2 * r, 2 * r);
        for i in 0..r {
            base[(i, r + i)] = w[i];
            for j in 0..r {
                base[(r + i, j)] = -mk[(i, j)] * w_inverse[j];
                base[(r + i, r + j)] = -md[(i, j)];
            }
        }
        let rate_scale = base.iter().fold(speed_rad_s, |a, x| a.max(x.abs()));
        if !rate_scale.is_finite() {
            return Err(Error::numerical(
                "Hill's method",
                format!("the reduced model is not finite at {speed_rad_s} rad/s"),
            ));
        }
        Ok(Reduced {
            base,
            mass_inverse,
            w_inverse,
            rate_scale,
        })
    }

    /// The cracks' part $-M_r^{-1}P^T\Delta X P W^{-1}$ of A for one kernel change (complex:
    /// a Fourier coefficient; the element blocks of `kernel` give ΔX).
    fn crack_block(
        &self,
        reduced: &Reduced,
        kernel: impl Fn(usize) -> nalgebra::Matrix4<c64>,
        elements: usize,
    ) -> DMatrix<c64> {
        let r = self.basis.len();
        let p = &self.crack_projection;
        // B = Pᵀ blockdiag(ΔX_e) P
        let mut b = DMatrix::<c64>::zeros(r, r);
        for e in 0..elements {
            let d = kernel(e);
            for i in 0..r {
                for j in 0..r {
                    let mut s = c64::new(0.0, 0.0);
                    for a in 0..4 {
                        for c in 0..4 {
                            s += d[(a, c)] * (p[(4 * e + a, i)] * p[(4 * e + c, j)]);
                        }
                    }
                    b[(i, j)] += s;
                }
            }
        }
        let minv = reduced.mass_inverse.map(|x| c64::new(x, 0.0));
        let mut out = minv * b;
        for j in 0..r {
            for i in 0..r {
                out[(i, j)] *= -reduced.w_inverse[j];
            }
        }
        out
    }

    /// The Floquet exponents at `speed_rad_s` by Hill's method (module docs).
    pub fn stability(&self, problem: &Problem, speed_rad_s: f64) -> Result<Stability> {
        let size = self.hill_size();
        let reduced = self.reduced(problem, speed_rad_s)?;
        let r = self.basis.len();
        let s = 2 * r;
        let hh = self.options.harmonics as isize;
        let forces = &problem.forces;
        let elements = forces.elements();
        let blocks: Vec<DMatrix<c64>> = (-2 * hh..=2 * hh)
            .map(|p| self.crack_block(&reduced, |e| *forces.coefficient(p, e), elements))
            .collect();
        let block = |k: isize| ((k + hh) as usize) * s;
        let mut hill = faer::Mat::<c64>::zeros(size, size);
        for k in -hh..=hh {
            for l in -hh..=hh {
                let bp = &blocks[(k - l + 2 * hh) as usize];
                for i in 0..r {
                    for j in 0..r {
                        hill[(block(k) + r + i, block(l) + j)] += bp[(i, j)];
                    }
                }
            }
            for i in 0..s {
                for j in 0..s {
                    hill[(block(k) + i, block(k) + j)] += c64::new(reduced.base[(i, j)], 0.0);
                }
                hill[(block(k) + i, block(k) + i)] -= c64::new(0.0, k as f64 * speed_rad_s);
            }
        }
        let eig = hill
            .eigen()
            .map_err(|e| Error::numerical("Hill's method", format!("{e:?}")))?;
        let values = eig.S().column_vector();
        let vectors = eig.U();
        let mut ranked: Vec<(f64, c64)> = (0..size)
            .map(|j| {
                let total: f64 = (0..size).map(|i| vectors[(i, j)].norm_sqr()).sum();
                let central: f64 = (0..s).map(|i| vectors[(block(0) + i, j)].norm_sqr()).sum();
                (central / total.max(f64::MIN_POSITIVE), values[j])
            })
            .collect();
        ranked.sort_by(|a, b| b.0.total_cmp(&a.0));
        let exponents: Vec<c64> = ranked
            .into_iter()
            .take(s)
            .map(|(_, mu)| wrap(mu, speed_rad_s))
            .collect();
        Ok(finish(speed_rad_s, exponents, reduced.rate_scale))
    }

    /// The Floquet exponents at `speed_rad_s` from the monodromy matrix of the same reduced
    /// model: the product over one revolution of $e^{A(\varphi_j)\Delta t}$, A held at each of
    /// `problem`'s AFT samples over the step centred on it (midpoint rule, second order in
    /// the step). Exponents are $\ln\rho / T$ of its eigenvalues ρ.
    pub fn monodromy_exponents(&self, problem: &Problem, speed_rad_s: f64) -> Result<Stability> {
        let reduced = self.reduced(problem, speed_rad_s)?;
        let r = self.basis.len();
        let forces = &problem.forces;
        let samples = forces.samples();
        let period = 2.0 * std::f64::consts::PI / speed_rad_s;
        let dt = period / samples as f64;
        let mut monodromy = DMatrix::<f64>::identity(2 * r, 2 * r);
        for j in 0..samples {
            let b = self.crack_block(
                &reduced,
                |e| forces.kernel(j, e).map(|x| c64::new(x, 0.0)),
                forces.elements(),
            );
            let mut a = reduced.base.clone();
            for i in 0..r {
                for c in 0..r {
                    a[(r + i, c)] += b[(i, c)].re;
                }
            }
            monodromy = (a * dt).exp() * monodromy;
        }
        let rho = monodromy.complex_eigenvalues();
        let exponents = rho
            .iter()
            .map(|z| {
                let z = c64::new(z.re, z.im);
                wrap(
                    c64::new(z.norm().ln() / period, z.arg() / period),
                    speed_rad_s,
                )
            })
            .collect();
        Ok(finish(speed_rad_s, exponents, reduced.rate_scale))
    }
}

/// Sort, take the largest real part, judge it against rounding at `rate_scale`.
fn finish(speed_rad_s: f64, mut exponents: Vec<c64>, rate_scale: f64) -> Stability {
    exponents.sort_by(|a, b| b.re.total_cmp(&a.re));
    let max_real_1_s = exponents.first().map_or(f64::NEG_INFINITY, |m| m.re);
    Stability {
        speed_rad_s,
        exponents,
        max_real_1_s,
        stable: max_real_1_s <= GROWTH_TOLERANCE * rate_scale,
    }
}

/// μ with its imaginary part wrapped into (−Ω/2, Ω/2].
fn wrap(mu: c64, speed_rad_s: f64) -> c64 {
    let mut im = mu.im.rem_euclid(speed_rad_s);
    if im > 0.5 * speed_rad_s {
        im -= speed_rad_s;
    }
    c64::new(mu.re, im)
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// `out = Vᵀ A V` for the columns V of `basis`.
fn project(a: &Banded, basis: &[Vec<f64>], out: &mut DMatrix<f64>) {
    let n = a.size();
    let mut av = vec![0.0; n];
    for (j, v) in basis.iter().enumerate() {
        a.mul_into(v, &mut av);
        for (i, u) in basis.iter().enumerate() {
            out[(i, j)] = dot(u, &av);
        }
    }
}

/// $(A + A^T)/2$ in the same band (rotor bands are symmetric in shape).
fn symmetric_part(a: &Banded) -> Result<Banded> {
    let n = a.size();
    let band = a.band();
    let mut s = Banded::zeros(n, band);
    for i in 0..n {
        let (lo, row) = a.row(i);
        for (c, v) in row.iter().enumerate() {
            let j = lo + c;
            s.add(i, j, 0.5 * (v + a.get(j, i)))?;
        }
    }
    Ok(s)
}

/// The lowest `count` undamped modes of $(K, M)$: dense up to [`DENSE_LIMIT`] DOFs, else
/// shift-invert Lanczos (a few more asked for, so that a repeated pair is not cut).
fn lowest_modes(stiffness: &Banded, mass: &Banded, count: usize) -> Result<Vec<Vec<f64>>> {
    let n = stiffness.size();
    if n <= DENSE_LIMIT {
        let pairs = symmetric_generalized(&stiffness.to_dense()?, &mass.to_dense()?)?;
        return Ok(pairs.vectors.into_iter().take(count).collect());
    }
    let pairs = crate::linalg::krylov::lanczos_shift_invert(
        stiffness,
        mass,
        (count + 4).min(n),
        0.0,
        None,
    )?;
    Ok(pairs.vectors)
}

/// M-orthonormal basis of the span of `vectors` (Gram–Schmidt twice; a vector with less than
/// 1e-8 of its M-norm left after the projection adds nothing and is dropped).
fn m_orthonormal(vectors: Vec<Vec<f64>>, mass: &Banded) -> Vec<Vec<f64>> {
    let n = mass.size();
    let mut basis: Vec<Vec<f64>> = Vec::with_capacity(vectors.len());
    let mut masses: Vec<Vec<f64>> = Vec::with_capacity(vectors.len());
    let mut mv = vec![0.0; n];
    for mut v in vectors {
        mass.mul_into(&v, &mut mv);
        let start = dot(&v, &mv).sqrt();
        if !(start.is_finite() && start > 0.0) {
            continue;
        }
        for _ in 0..2 {
            for (b, mb) in basis.iter().zip(&masses) {
                let c = dot(&v, mb);
                v.iter_mut().zip(b).for_each(|(x, y)| *x -= c * y);
            }
        }
        mass.mul_into(&v, &mut mv);
        let left = dot(&v, &mv).sqrt();
        if left <= 1e-8 * start {
            continue;
        }
        v.iter_mut().for_each(|x| *x /= left);
        mv.iter_mut().for_each(|x| *x /= left);
        basis.push(v);
        masses.push(mv.clone());
    }
    basis
}
