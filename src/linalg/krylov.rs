//! Shift-invert Krylov eigen-solvers on banded rotor matrices.
//!
//! * [`lanczos_shift_invert`]: lowest eigenpairs of $K\phi = \lambda M\phi$ ($K$, $M$ symmetric,
//!   $M$ positive definite) from Lanczos on $(K-\sigma M)^{-1}M$ in the $M$ inner product, with full
//!   reorthogonalisation.
//! * [`arnoldi_state_space`]: eigenvalues of $(\lambda^2 M + \lambda D + K)x = 0$ closest to $\sigma$
//!   from Arnoldi on $(A-\sigma I)^{-1}$, where $A$ is the first-order state matrix. Applying the
//!   inverse needs one banded solve with $K + \sigma D + \sigma^2 M$, never $M^{-1}$ or $A$ itself,
//!   so the eleven-decade spread of $A$ never enters a dense eigen-solve.
//!
//! Both grow the Krylov basis, checking every few steps, until every wanted Ritz pair has a
//! relative residual below [`RITZ_TOLERANCE`]; they fail (rather than return unconverged values)
//! if the whole space is exhausted. A start vector may be supplied (warm start from a nearby
//! problem, e.g. the previous speed of a Campbell sweep) together with the basis size at which to
//! check first.

use faer::{Mat, c64};
use multiversion::multiversion;

use super::banded::{BandFactor, Banded};
use super::hessenberg::Hessenberg;
use crate::error::{Error, Result};

/// Relative residual required of every returned Ritz pair.
pub const RITZ_TOLERANCE: f64 = 1e-10;

/// Deterministic start vector (reproducible results, no random-number state).
fn start_vector(n: usize) -> Vec<f64> {
    let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
    (0..n)
        .map(|_| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            0.5 + (s >> 11) as f64 / (1u64 << 53) as f64
        })
        .collect()
}

/// Dot product with eight independent partial sums, so that the compiler can vectorise it
/// (a single running sum is a serial chain of floating-point additions).
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0f64; 8];
    let (ca, cb) = (a.chunks_exact(8), b.chunks_exact(8));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for k in 0..8 {
            acc[k] += x[k] * y[k];
        }
    }
    let tail: f64 = ra.iter().zip(rb).map(|(x, y)| x * y).sum();
    acc.iter().sum::<f64>() + tail
}

/// Rows per block of the blocked Gram–Schmidt sweeps (16 kB of `w`: stays in L1 while every
/// basis vector streams past it once).
const GS_BLOCK: usize = 2048;

/// `c[i] = v[i] · w` for the whole basis, one sweep over it by blocks of rows.
fn basis_dots(v: &[Vec<f64>], w: &[f64], c: &mut [f64]) {
    c.iter_mut().for_each(|x| *x = 0.0);
    for start in (0..w.len()).step_by(GS_BLOCK) {
        let end = (start + GS_BLOCK).min(w.len());
        for (ci, vi) in c.iter_mut().zip(v) {
            *ci += dot(&vi[start..end], &w[start..end]);
        }
    }
}

/// `w -= Σ c[i] v[i]`, one sweep over the basis by blocks of rows.
fn basis_subtract(v: &[Vec<f64>], c: &[f64], w: &mut [f64]) {
    for start in (0..w.len()).step_by(GS_BLOCK) {
        let end = (start + GS_BLOCK).min(w.len());
        for (ci, vi) in c.iter().zip(v) {
            axpy(-ci, &vi[start..end], &mut w[start..end]);
        }
    }
}

fn axpy(alpha: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += alpha * xi;
    }
}

/// Where to start and when to first test convergence.
#[derive(Debug, Clone, Default)]
pub struct KrylovStart {
    /// Start vector (length of the operator's space); `None` for the built-in deterministic one.
    pub vector: Option<Vec<f64>>,
    /// Basis size of the first convergence test; `None` for a default from the wanted count.
    pub first_check: Option<usize>,
}

/// Real eigenpairs of the symmetric-definite pencil.
#[derive(Debug, Clone)]
pub struct SymmetricPairs {
    /// Eigenvalues $\lambda = \omega^2$ in ascending order.
    pub values: Vec<f64>,
    /// $M$-orthonormal eigenvectors, one per value.
    pub vectors: Vec<Vec<f64>>,
}

/// Lowest `nev` eigenpairs of $K\phi = \lambda M\phi$ above the shift `sigma` (choose `sigma`
/// below the lowest eigenvalue; 0 for a supported rotor).
///
/// `first_check` is the basis size of the first convergence test (`None`: $2\,nev + 10$). A
/// single-vector Krylov space finds a repeated eigenvalue only through rounding, late; test early
/// only when the spectrum is known to be simple (e.g. one bending plane).
#[multiversion(targets("x86_64+avx2+fma"))]
pub fn lanczos_shift_invert(
    k: &Banded,
    m: &Banded,
    nev: usize,
    sigma: f64,
    first_check: Option<usize>,
) -> Result<SymmetricPairs> {
    let n = k.size();
    let nev = nev.min(n);
    let factor = BandFactor::factor_combination(&[(1.0, k), (-sigma, m)], true)?;
    let mb = m;
    let mut q: Vec<Vec<f64>> = Vec::new();
    let mut mq: Vec<Vec<f64>> = Vec::new();
    let (mut alpha, mut beta) = (Vec::new(), Vec::new());
    let mut v = start_vector(n);
    let mut mv = vec![0.0; n];
    mb.mul_into(&v, &mut mv);
    let nrm = dot(&v, &mv).sqrt();
    v.iter_mut().for_each(|x| *x /= nrm);
    mv.iter_mut().for_each(|x| *x /= nrm);
    q.push(v);
    mq.push(mv);
    let mut next_check = first_check.unwrap_or(2 * nev + 10).max(nev + 1).min(n);
    for j in 0..n {
        // w = (K - σM)^{-1} M q_j, then M-orthogonalise against the basis (twice)
        let mut w = mq[j].clone();
        factor.solve_in_place(&mut w);
        alpha.push(dot(&w, &mq[j]));
        // M-orthogonalise against the whole basis; a second pass only if the first removed most
        // of the vector (Daniel–Gragg–Kaufman–Stewart criterion), measured in the M-norm
        let mut mw = vec![0.0; n];
        mb.mul_into(&w, &mut mw);
        let mut norm_before = dot(&w, &mw).max(0.0).sqrt();
        let mut b = 0.0;
        for _pass in 0..2 {
            for i in 0..=j {
                let c = dot(&w, &mq[i]);
                axpy(-c, &q[i], &mut w);
            }
            mb.mul_into(&w, &mut mw);
            b = dot(&w, &mw).max(0.0).sqrt();
            if b > 0.7 * norm_before {
                break;
            }
            norm_before = b;
        }
        let m = j + 1;
        let breakdown = b <= 1e-13 * alpha[j].abs();
        if m >= next_check || breakdown || m == n {
            let exhausted = breakdown || m == n;
            if lanczos_converged(&alpha, &beta, b, nev, exhausted)? {
                return lanczos_pairs(&q, &alpha, &beta, nev, (k, mb));
            }
            if exhausted {
                return Err(Error::numerical(
                    "Lanczos",
                    "Ritz pairs did not converge in the full space",
                ));
            }
            // the test costs O(m²): test often
            next_check = (m + 3).min(n);
        }
        beta.push(b);
        w.iter_mut().for_each(|x| *x /= b);
        mw.iter_mut().for_each(|x| *x /= b);
        q.push(w);
        mq.push(mw);
    }
    Err(Error::numerical(
        "Lanczos",
        "Ritz pairs did not converge in the full space",
    ))
}

/// Whether the `nev` largest Ritz values θ (eigenvalues closest above σ) have converged.
fn lanczos_converged(
    alpha: &[f64],
    beta: &[f64],
    residual_beta: f64,
    nev: usize,
    exhausted: bool,
) -> Result<bool> {
    let m = alpha.len();
    if m < nev {
        return Ok(false);
    }
    let (theta, last) = super::tridiagonal::eigen_last_components(alpha, &beta[..m - 1])?;
    for i in (0..m).rev().take(nev) {
        let th = theta[i];
        if th <= 0.0 {
            if exhausted {
                return Err(Error::numerical(
                    "Lanczos",
                    "shift is above the wanted eigenvalues",
                ));
            }
            return Ok(false);
        }
        if !(exhausted || (residual_beta * last[i]).abs() <= RITZ_TOLERANCE * th) {
            return Ok(false);
        }
    }
    Ok(true)
}

/// The Ritz pairs of the `nev` largest θ. Each eigenvalue is the Rayleigh quotient
/// $\phi^T K \phi / \phi^T M \phi$ of its Ritz vector rather than $\sigma + 1/\theta$: the
/// quotient's error is quadratic in the vector's, whereas $1/\theta$ inherits the rounding of θ
/// relative to the largest θ (measured on a free–free shaft at σ = −1 s⁻²: 1.2e-10 relative in
/// the sixth frequency from $\sigma + 1/\theta$, 5e-15 from the quotient, against the dense solver).
fn lanczos_pairs(
    q: &[Vec<f64>],
    alpha: &[f64],
    beta: &[f64],
    nev: usize,
    (k, mb): (&Banded, &Banded),
) -> Result<SymmetricPairs> {
    let m = alpha.len();
    let (_theta, y) = super::tridiagonal::eigen(alpha, &beta[..m - 1])?;
    // largest θ first ⇔ eigenvalues closest above σ
    let n = q[0].len();
    let mut pairs: Vec<(f64, Vec<f64>)> = Vec::with_capacity(nev);
    let (mut kphi, mut mphi) = (vec![0.0; n], vec![0.0; n]);
    for i in (0..m).rev().take(nev) {
        let mut phi = vec![0.0; n];
        for (jj, qj) in q.iter().enumerate().take(m) {
            axpy(y[i][jj], qj, &mut phi);
        }
        k.mul_into(&phi, &mut kphi);
        mb.mul_into(&phi, &mut mphi);
        pairs.push((dot(&phi, &kphi) / dot(&phi, &mphi), phi));
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (values, vectors) = pairs.into_iter().unzip();
    Ok(SymmetricPairs { values, vectors })
}

/// Complex eigenpairs of the quadratic problem.
#[derive(Debug, Clone)]
pub struct ComplexPairs {
    /// Eigenvalues $\lambda$ (both members of conjugate pairs, and real ones).
    pub values: Vec<c64>,
    /// Displacement parts $x$ of the eigenvectors (state vector $[x; \lambda x]$), one per value.
    pub vectors: Vec<Vec<c64>>,
    /// Krylov basis size that was needed (0 for the dense solver).
    pub krylov_steps: usize,
}

impl ComplexPairs {
    /// A real state-space start vector spanning these eigenvectors (for a warm start on a
    /// nearby problem): $\sum_i [\mathrm{Re}\,x_i + \mathrm{Im}\,x_i;\ \mathrm{Re}\,\lambda_i x_i + \mathrm{Im}\,\lambda_i x_i]$
    /// with each eigenvector scaled to unit norm.
    pub fn warm_start_vector(&self) -> Vec<f64> {
        let n = self.vectors.first().map(|v| v.len()).unwrap_or(0);
        let mut z = vec![0.0; 2 * n];
        for (lam, x) in self.values.iter().zip(&self.vectors) {
            let scale =
                x.iter().map(|c| c.norm_sqr()).sum::<f64>().sqrt() * lam.norm().max(1.0).sqrt();
            if scale == 0.0 {
                continue;
            }
            for (i, xi) in x.iter().enumerate() {
                z[i] += (xi.re + xi.im) / scale;
                let vel = lam * xi;
                z[n + i] += (vel.re + vel.im) / scale / lam.norm().max(1.0);
            }
        }
        z
    }
}

/// The `count` eigenvalues of $\lambda^2 M + \lambda D + K$ closest to the real shift `sigma`,
/// with displacement eigenvectors. Needs $K + \sigma D + \sigma^2 M$ nonsingular.
#[allow(clippy::too_many_arguments)]
pub fn arnoldi_state_space(
    m: &Banded,
    d: &Banded,
    k: &Banded,
    count: usize,
    sigma: f64,
    start: &KrylovStart,
) -> Result<ComplexPairs> {
    let n = m.size();
    if d.size() != n || k.size() != n {
        return Err(Error::numerical("Arnoldi", "M, D and K differ in size"));
    }
    // at σ = 0 the operator needs K alone: Cholesky when K is symmetric (no cross-coupling)
    let symmetric = sigma == 0.0 && k.is_symmetric_within(0.0);
    let lu =
        BandFactor::factor_combination(&[(1.0, k), (sigma, d), (sigma * sigma, m)], symmetric)?;
    let op = StateInverse { n, sigma, lu, m, d };
    let count = count.min(2 * n);
    arnoldi_run(&op, count, start)
}

struct StateInverse<'a> {
    n: usize,
    sigma: f64,
    lu: BandFactor,
    m: &'a Banded,
    d: &'a Banded,
}

impl StateInverse<'_> {
    /// u = (A - σI)^{-1} z for z = [z1; z2]:
    /// (K + σD + σ²M) u1 = -M z2 - (D + σM) z1,  u2 = z1 + σ u1.
    fn apply(&self, z: &[f64], u: &mut [f64]) {
        let n = self.n;
        let (z1, z2) = z.split_at(n);
        let (u1, u2) = u.split_at_mut(n);
        self.m.mul_into(z2, u1);
        self.d.mul_add(1.0, z1, u1);
        self.m.mul_add(self.sigma, z1, u1); // nothing at σ = 0
        u1.iter_mut().for_each(|x| *x = -*x);
        self.lu.solve_in_place(u1);
        for i in 0..n {
            u2[i] = z1[i] + self.sigma * u1[i];
        }
    }
}

/// Arnoldi with classical Gram–Schmidt (blocked: each pass streams the basis once, which is what
/// large meshes are bound by) and a second pass only when the first lost more than 30 % of the
/// norm (Daniel–Gragg–Kaufman–Stewart criterion, which makes CGS as orthogonal as modified
/// Gram–Schmidt twice); the basis grows until the `count` Ritz values of largest modulus have
/// converged.
fn arnoldi_run(op: &StateInverse, count: usize, start: &KrylovStart) -> Result<ComplexPairs> {
    let dim = 2 * op.n;
    let mut v: Vec<Vec<f64>> = Vec::new();
    // column j of the Hessenberg matrix has j + 2 entries
    let mut h: Vec<Vec<f64>> = Vec::new();
    let mut s = match &start.vector {
        Some(z) if z.len() == dim && dot(z, z) > 0.0 => z.clone(),
        _ => start_vector(dim),
    };
    let nrm = dot(&s, &s).sqrt();
    s.iter_mut().for_each(|x| *x /= nrm);
    v.push(s);
    let mut next_check = start.first_check.unwrap_or(count + 20).max(count).min(dim);
    for j in 0..dim {
        let mut w = vec![0.0; dim];
        op.apply(&v[j], &mut w);
        let mut norm_before = dot(&w, &w).sqrt();
        let wn = norm_before;
        let mut col = vec![0.0; j + 2];
        let mut c = vec![0.0; v.len()];
        for _pass in 0..2 {
            basis_dots(&v, &w, &mut c);
            basis_subtract(&v, &c, &mut w);
            for (ci, cc) in col.iter_mut().zip(&c) {
                *ci += cc;
            }
            let after = dot(&w, &w).sqrt();
            if after > 0.7 * norm_before {
                break;
            }
            norm_before = after;
        }
        let b = dot(&w, &w).sqrt();
        col[j + 1] = b;
        h.push(col);
        let m = j + 1;
        let breakdown = b <= 1e-13 * wn;
        if m >= next_check || breakdown || m == dim {
            let exhausted = breakdown || m == dim;
            if let Some(pairs) = arnoldi_extract(op, &v, &h, m, count, exhausted)? {
                return Ok(pairs);
            }
            if exhausted {
                return Err(Error::numerical(
                    "Arnoldi",
                    "Ritz pairs did not converge in the full space",
                ));
            }
            next_check = (m + (m / 4).max(4)).min(dim);
        }
        w.iter_mut().for_each(|x| *x /= b);
        v.push(w);
    }
    Err(Error::numerical(
        "Arnoldi",
        "Ritz pairs did not converge in the full space",
    ))
}

fn arnoldi_extract(
    op: &StateInverse,
    v: &[Vec<f64>],
    h: &[Vec<f64>],
    m: usize,
    count: usize,
    exhausted: bool,
) -> Result<Option<ComplexPairs>> {
    if m < count {
        return Ok(None);
    }
    let n = op.n;
    let hm = Hessenberg::from_fn(m, |i, j| if i < h[j].len() { h[j][i] } else { 0.0 });
    let last_h = h[m - 1][m];
    // our QR, else faer's (it balances and uses a multishift QR: slower, and a last resort)
    let mu = match hm.eigenvalues() {
        Ok(mu) => mu,
        Err(_) => Mat::<f64>::from_fn(m, m, |i, j| if i < h[j].len() { h[j][i] } else { 0.0 })
            .eigenvalues()
            .map_err(|e| {
                Error::numerical("Arnoldi", format!("Hessenberg eigen-solve failed: {e:?}"))
            })?,
    };
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| mu[b].norm().total_cmp(&mu[a].norm()));
    order.truncate(count);
    // eigenvectors of H for the wanted Ritz values only: by inverse iteration for Im μ ≥ 0,
    // conjugated for the partner of a pair; vectors of (numerically) repeated values are kept
    // orthogonal to each other
    let close = |a: c64, b: c64| (a - b).norm() <= 1e-8 * a.norm().max(b.norm());
    let mut y: Vec<Option<Vec<c64>>> = vec![None; m];
    for &i in &order {
        if mu[i].im < 0.0 {
            continue;
        }
        let cluster: Vec<Vec<c64>> = order
            .iter()
            .filter(|&&j| j != i && close(mu[j], mu[i]))
            .filter_map(|&j| y[j].clone())
            .collect();
        y[i] = Some(hm.eigenvector(mu[i], &cluster)?);
    }
    let mut partner_used = vec![false; m];
    for &i in &order {
        if mu[i].im >= 0.0 {
            continue;
        }
        let partner = order
            .iter()
            .copied()
            .find(|&j| mu[j].im >= 0.0 && !partner_used[j] && close(mu[j], mu[i].conj()));
        y[i] = Some(match partner {
            Some(j) => {
                partner_used[j] = true;
                y[j].as_ref()
                    .expect("computed")
                    .iter()
                    .map(|v| v.conj())
                    .collect()
            }
            None => {
                let cluster: Vec<Vec<c64>> = order
                    .iter()
                    .filter(|&&j| j != i && close(mu[j], mu[i]))
                    .filter_map(|&j| y[j].clone())
                    .collect();
                hm.eigenvector(mu[i], &cluster)?
            }
        });
    }
    for &i in &order {
        let yi = y[i].as_ref().expect("computed");
        let res = last_h * yi[m - 1].norm(); // y has unit norm
        if !(exhausted || res <= RITZ_TOLERANCE * mu[i].norm()) {
            return Ok(None);
        }
        if mu[i].norm() == 0.0 {
            return Err(Error::numerical("Arnoldi", "zero Ritz value"));
        }
    }
    let values: Vec<c64> = order
        .iter()
        .map(|&i| c64::new(op.sigma, 0.0) + c64::new(1.0, 0.0) / mu[i])
        .collect();
    // x_i = V y_i on the displacement half, all Ritz vectors in one sweep over the basis, by
    // blocks of rows that stay in cache (one pass over V instead of one per vector: at 10⁵ DOFs
    // the basis is tens of MB)
    let ys: Vec<&Vec<c64>> = order
        .iter()
        .map(|&i| y[i].as_ref().expect("computed"))
        .collect();
    let mut vectors = vec![vec![c64::new(0.0, 0.0); n]; order.len()];
    const BLOCK: usize = 1024;
    for start in (0..n).step_by(BLOCK) {
        let end = (start + BLOCK).min(n);
        for (jj, vj) in v.iter().enumerate().take(m) {
            let block = &vj[start..end];
            for (x, yi) in vectors.iter_mut().zip(&ys) {
                let c = yi[jj];
                for (xk, vk) in x[start..end].iter_mut().zip(block) {
                    *xk += c * *vk;
                }
            }
        }
    }
    Ok(Some(ComplexPairs {
        values,
        vectors,
        krylov_steps: m,
    }))
}
