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
//! Both grow the Krylov space until every wanted Ritz pair has a relative residual below
//! `1e-10` and fail (rather than return unconverged values) if the whole space is exhausted.

use faer::{Mat, Side, c64};

use super::banded::{Banded, BandedLu};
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

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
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
pub fn lanczos_shift_invert(
    k: &Mat<f64>,
    m: &Mat<f64>,
    nev: usize,
    sigma: f64,
) -> Result<SymmetricPairs> {
    let n = k.nrows();
    let nev = nev.min(n);
    let lu = BandedLu::factor_combination(&[(1.0, k), (-sigma, m)])?;
    let mb = Banded::from_dense(m);
    let mut steps = (2 * nev + 16).max(24).min(n);
    loop {
        match lanczos_run(&lu, &mb, n, nev, sigma, steps)? {
            Some(pairs) => return Ok(pairs),
            None if steps < n => steps = (2 * steps).min(n),
            None => {
                return Err(Error::numerical(
                    "Lanczos",
                    "Ritz pairs did not converge in the full space",
                ));
            }
        }
    }
}

fn lanczos_run(
    lu: &BandedLu,
    mb: &Banded,
    n: usize,
    nev: usize,
    sigma: f64,
    steps: usize,
) -> Result<Option<SymmetricPairs>> {
    let mut q: Vec<Vec<f64>> = Vec::with_capacity(steps + 1);
    let mut mq: Vec<Vec<f64>> = Vec::with_capacity(steps + 1);
    let mut alpha = Vec::with_capacity(steps);
    let mut beta: Vec<f64> = Vec::with_capacity(steps);
    let mut v = start_vector(n);
    let mut mv = vec![0.0; n];
    mb.mul_into(&v, &mut mv);
    let nrm = dot(&v, &mv).sqrt();
    v.iter_mut().for_each(|x| *x /= nrm);
    mv.iter_mut().for_each(|x| *x /= nrm);
    q.push(v);
    mq.push(mv);
    let mut residual_beta = 0.0;
    for j in 0..steps {
        // w = (K - σM)^{-1} M q_j
        let mut w = mq[j].clone();
        lu.solve_in_place(&mut w);
        let a = dot(&w, &mq[j]);
        alpha.push(a);
        // full reorthogonalisation (twice) in the M inner product
        for _ in 0..2 {
            for i in 0..=j {
                let c = dot(&w, &mq[i]);
                for (wk, qk) in w.iter_mut().zip(&q[i]) {
                    *wk -= c * qk;
                }
            }
        }
        let mut mw = vec![0.0; n];
        mb.mul_into(&w, &mut mw);
        let b = dot(&w, &mw).max(0.0).sqrt();
        residual_beta = b;
        if j + 1 == steps || b <= 1e-13 * a.abs() {
            break;
        }
        beta.push(b);
        w.iter_mut().for_each(|x| *x /= b);
        mw.iter_mut().for_each(|x| *x /= b);
        q.push(w);
        mq.push(mw);
    }
    let m = alpha.len();
    let t = Mat::<f64>::from_fn(m, m, |i, j| {
        if i == j {
            alpha[i]
        } else if i == j + 1 {
            beta[j]
        } else if j == i + 1 {
            beta[i]
        } else {
            0.0
        }
    });
    let eig = t.self_adjoint_eigen(Side::Lower).map_err(|e| {
        Error::numerical("Lanczos", format!("tridiagonal eigen-solve failed: {e:?}"))
    })?;
    let theta = eig.S().column_vector();
    let y = eig.U();
    // largest θ first ⇔ eigenvalues closest above σ
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| theta[b].total_cmp(&theta[a]));
    let want = nev.min(m);
    let mut values = Vec::with_capacity(want);
    let mut vectors = Vec::with_capacity(want);
    for &i in order.iter().take(want) {
        let th = theta[i];
        let res = (residual_beta * y[(m - 1, i)]).abs();
        let exhausted = m == n || residual_beta <= 1e-13 * th.abs();
        if !(exhausted || res <= RITZ_TOLERANCE * th.abs()) || th <= 0.0 {
            if th <= 0.0 && exhausted {
                return Err(Error::numerical(
                    "Lanczos",
                    "shift is above the wanted eigenvalues",
                ));
            }
            return Ok(None);
        }
        values.push(sigma + 1.0 / th);
        let mut phi = vec![0.0; n];
        for (jj, qj) in q.iter().enumerate().take(m) {
            let c = y[(jj, i)];
            for (p, qv) in phi.iter_mut().zip(qj) {
                *p += c * qv;
            }
        }
        vectors.push(phi);
    }
    if want < nev {
        return Ok(None);
    }
    Ok(Some(SymmetricPairs { values, vectors }))
}

/// Complex eigenpairs of the quadratic problem.
#[derive(Debug, Clone)]
pub struct ComplexPairs {
    /// Eigenvalues $\lambda$ (both members of conjugate pairs, and real ones).
    pub values: Vec<c64>,
    /// Displacement parts $x$ of the eigenvectors (state vector $[x; \lambda x]$), one per value.
    pub vectors: Vec<Vec<c64>>,
}

/// The `count` eigenvalues of $\lambda^2 M + \lambda D + K$ closest to the real shift `sigma`,
/// with displacement eigenvectors. Needs $K + \sigma D + \sigma^2 M$ nonsingular.
pub fn arnoldi_state_space(
    m: &Mat<f64>,
    d: &Mat<f64>,
    k: &Mat<f64>,
    count: usize,
    sigma: f64,
) -> Result<ComplexPairs> {
    let n = m.nrows();
    let lu = BandedLu::factor_combination(&[(1.0, k), (sigma, d), (sigma * sigma, m)])?;
    let op = StateInverse {
        n,
        sigma,
        lu,
        m: Banded::from_dense(m),
        d: Banded::from_dense(d),
    };
    let count = count.min(2 * n);
    let mut steps = (2 * count + 8).max(32).min(2 * n);
    loop {
        match arnoldi_run(&op, count, steps)? {
            Some(p) => return Ok(p),
            None if steps < 2 * n => steps = (2 * steps).min(2 * n),
            None => {
                return Err(Error::numerical(
                    "Arnoldi",
                    "Ritz pairs did not converge in the full space",
                ));
            }
        }
    }
}

struct StateInverse {
    n: usize,
    sigma: f64,
    lu: BandedLu,
    m: Banded,
    d: Banded,
}

impl StateInverse {
    /// u = (A - σI)^{-1} z for z = [z1; z2]:
    /// (K + σD + σ²M) u1 = -M z2 - (D + σM) z1,  u2 = z1 + σ u1.
    fn apply(&self, z: &[f64], u: &mut [f64]) {
        let n = self.n;
        let (z1, z2) = z.split_at(n);
        let (u1, u2) = u.split_at_mut(n);
        self.m.mul_into(z2, u1);
        self.d.mul_add(1.0, z1, u1);
        self.m.mul_add(self.sigma, z1, u1);
        u1.iter_mut().for_each(|x| *x = -*x);
        self.lu.solve_in_place(u1);
        for i in 0..n {
            u2[i] = z1[i] + self.sigma * u1[i];
        }
    }
}

fn arnoldi_run(op: &StateInverse, count: usize, steps: usize) -> Result<Option<ComplexPairs>> {
    let n = op.n;
    let dim = 2 * n;
    let mut v: Vec<Vec<f64>> = Vec::with_capacity(steps + 1);
    let mut h = vec![vec![0.0; steps]; steps + 1];
    let mut s = start_vector(dim);
    let nrm = dot(&s, &s).sqrt();
    s.iter_mut().for_each(|x| *x /= nrm);
    v.push(s);
    let mut m = 0;
    let mut last_h = 0.0;
    for j in 0..steps {
        let mut w = vec![0.0; dim];
        op.apply(&v[j], &mut w);
        let wn = dot(&w, &w).sqrt();
        for _ in 0..2 {
            for (i, vi) in v.iter().enumerate() {
                let c = dot(&w, vi);
                h[i][j] += c;
                for (wk, vk) in w.iter_mut().zip(vi) {
                    *wk -= c * vk;
                }
            }
        }
        let b = dot(&w, &w).sqrt();
        m = j + 1;
        last_h = b;
        h[j + 1][j] = b;
        if j + 1 == steps || b <= 1e-13 * wn {
            break;
        }
        w.iter_mut().for_each(|x| *x /= b);
        v.push(w);
    }
    let hm = Mat::<f64>::from_fn(m, m, |i, j| h[i][j]);
    let eig = hm.eigen().map_err(|e| {
        Error::numerical("Arnoldi", format!("Hessenberg eigen-solve failed: {e:?}"))
    })?;
    let mu = eig.S().column_vector();
    let y = eig.U();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| mu[b].norm().total_cmp(&mu[a].norm()));
    let exhausted = m == dim || last_h <= 1e-13;
    if m < count {
        return Ok(None);
    }
    let mut values = Vec::with_capacity(count);
    let mut vectors = Vec::with_capacity(count);
    for &i in order.iter().take(count) {
        let ynorm: f64 = (0..m).map(|r| y[(r, i)].norm_sqr()).sum::<f64>().sqrt();
        let res = last_h * y[(m - 1, i)].norm() / ynorm;
        if !(exhausted || res <= RITZ_TOLERANCE * mu[i].norm()) {
            return Ok(None);
        }
        if mu[i].norm() == 0.0 {
            return Err(Error::numerical("Arnoldi", "zero Ritz value"));
        }
        values.push(c64::new(op.sigma, 0.0) + c64::new(1.0, 0.0) / mu[i]);
        let mut x = vec![c64::new(0.0, 0.0); n];
        for (jj, vj) in v.iter().enumerate().take(m) {
            let c = y[(jj, i)];
            for (xk, vk) in x.iter_mut().zip(&vj[..n]) {
                *xk += c * *vk;
            }
        }
        vectors.push(x);
    }
    Ok(Some(ComplexPairs { values, vectors }))
}
