//! The quadratic matrix polynomial $T(\lambda) = \lambda^2 M + \lambda D + K$ of a rotor, with
//! real band matrices $M$, $D$, $K$: products $T(\lambda)x$ and an LU factorisation of
//! $T(\lambda)$ at one complex $\lambda$ with partial pivoting inside the band (LAPACK `zgbtrf`
//! layout, cost $O(n\,k_l(k_l+k_u))$). This is what refines single eigenpairs along a Campbell
//! sweep without a dense or Krylov eigen-solve.

use faer::c64;
use multiversion::multiversion;

use super::banded::{Band, Banded};
use crate::error::{Error, Result};

/// $T(\lambda) = \lambda^2 M + \lambda D + K$ with band matrices that share one band.
#[derive(Debug, Clone)]
pub struct QuadraticBand {
    /// Mass.
    pub mass: Banded,
    /// Damping including the gyroscopic term, $D = C + \Omega G$.
    pub damping: Banded,
    /// Stiffness.
    pub stiffness: Banded,
    /// Largest absolute entry of $M$, $D$, $K$ (for backward errors).
    norms: [f64; 3],
}

/// The three products $Mx$, $Dx$, $Kx$ of one vector.
#[derive(Debug, Clone)]
pub struct Products {
    /// $Mx$.
    pub mx: Vec<c64>,
    /// $Dx$.
    pub dx: Vec<c64>,
    /// $Kx$.
    pub kx: Vec<c64>,
}

impl QuadraticBand {
    /// Bundle the three matrices (all the same size; the union of their bands is used).
    pub fn new(mass: Banded, damping: Banded, stiffness: Banded) -> Result<Self> {
        let n = mass.size();
        if damping.size() != n || stiffness.size() != n {
            return Err(Error::numerical(
                "quadratic band",
                "M, D and K differ in size",
            ));
        }
        let norms = [mass.max_abs(), damping.max_abs(), stiffness.max_abs()];
        Ok(Self {
            mass,
            damping,
            stiffness,
            norms,
        })
    }

    /// Matrix size.
    pub fn size(&self) -> usize {
        self.mass.size()
    }

    /// $Mx$, $Dx$, $Kx$.
    pub fn products(&self, x: &[c64]) -> Products {
        let n = self.size();
        let zero = c64::new(0.0, 0.0);
        let mut p = Products {
            mx: vec![zero; n],
            dx: vec![zero; n],
            kx: vec![zero; n],
        };
        // real and imaginary parts apart: six plain real band products, which vectorise
        let xr: Vec<f64> = x.iter().map(|v| v.re).collect();
        let xi: Vec<f64> = x.iter().map(|v| v.im).collect();
        let (mut yr, mut yi) = (vec![0.0; n], vec![0.0; n]);
        for (a, out) in [
            (&self.mass, &mut p.mx),
            (&self.damping, &mut p.dx),
            (&self.stiffness, &mut p.kx),
        ] {
            yr.iter_mut().for_each(|v| *v = 0.0);
            yi.iter_mut().for_each(|v| *v = 0.0);
            a.mul_add(1.0, &xr, &mut yr);
            a.mul_add(1.0, &xi, &mut yi);
            for ((o, r), i) in out.iter_mut().zip(&yr).zip(&yi) {
                *o = c64::new(*r, *i);
            }
        }
        p
    }

    /// A scale of $\|T(\lambda)\|$: $|\lambda|^2 \max|M| + |\lambda| \max|D| + \max|K|$.
    pub fn scale(&self, lambda: c64) -> f64 {
        let a = lambda.norm();
        a * a * self.norms[0] + a * self.norms[1] + self.norms[2]
    }

    /// LU factorisation of $T(\lambda)$.
    pub fn factor(&self, lambda: c64) -> Result<ComplexBandLu> {
        ComplexBandLu::factor(self, lambda, &[])
    }

    /// LU factorisation of $T(\lambda) + \sum_j c_jA_j$ (same size; e.g. a speed's $i\Omega^2G$
    /// added to a speed-independent $T$, so that a frequency sweep assembles nothing per speed).
    pub fn factor_with(&self, lambda: c64, extra: &[(c64, &Banded)]) -> Result<ComplexBandLu> {
        if extra.iter().any(|(_, a)| a.size() != self.size()) {
            return Err(Error::numerical(
                "complex band LU",
                "an added term differs in size",
            ));
        }
        ComplexBandLu::factor(self, lambda, extra)
    }
}

/// Threshold pivoting: the diagonal stays the pivot while |a_kk| ≥ 0.1 max |a_ik|.
const PIVOT_THRESHOLD_SQ: f64 = 1e-2;

/// $PT = LU$ of a complex band matrix with partial pivoting; each row of $U$ only spans the
/// columns that pivoting actually filled in.
#[derive(Debug, Clone)]
pub struct ComplexBandLu {
    n: usize,
    kl: usize,
    /// row i holds columns i - kl ..= i + ku_fill
    width: usize,
    data: Vec<c64>,
    pivots: Vec<usize>,
    /// last column of each row of U
    row_end: Vec<usize>,
}

impl ComplexBandLu {
    fn factor(t: &QuadraticBand, lambda: c64, extra: &[(c64, &Banded)]) -> Result<Self> {
        factor_quadratic(t, lambda, extra)
    }

    /// Solve $T x = b$ in place.
    pub fn solve_in_place(&self, b: &mut [c64]) {
        solve_complex_band(self, b);
    }
}

/// The LU factorisation of $T(λ)$ (and the extra terms); compiled for the baseline and for
/// AVX2 + FMA and chosen at run time (`super::cpu`); both do the same operations in the same
/// order.
#[multiversion(targets("x86_64+avx2+fma"))]
fn factor_quadratic(
    t: &QuadraticBand,
    lambda: c64,
    extra: &[(c64, &Banded)],
) -> Result<ComplexBandLu> {
    if !(lambda.re.is_finite() && lambda.im.is_finite()) {
        return Err(Error::numerical(
            "complex band LU",
            format!("non-finite shift {lambda}"),
        ));
    }
    let n = t.size();
    let band: Band = extra.iter().fold(
        t.mass
            .band()
            .union(t.damping.band())
            .union(t.stiffness.band()),
        |b, (_, a)| b.union(a.band()),
    );
    let kl = band.lower;
    let ku_fill = (band.upper + kl).min(n.saturating_sub(1));
    let w = kl + ku_fill + 1;
    let zero = c64::new(0.0, 0.0);
    let mut data = vec![zero; n * w];
    let l2 = lambda * lambda;
    for (i, row) in data.chunks_exact_mut(w).enumerate() {
        let (lo, m) = t.mass.row(i);
        let (lo_d, d) = t.damping.row(i);
        let (lo_k, k) = t.stiffness.row(i);
        if lo_d == lo && lo_k == lo && d.len() == m.len() && k.len() == m.len() {
            let dst = &mut row[lo + kl - i..lo + kl - i + m.len()];
            for (((x, mv), dv), kv) in dst.iter_mut().zip(m).zip(d).zip(k) {
                *x = c64::new(
                    l2.re * mv + lambda.re * dv + kv,
                    l2.im * mv + lambda.im * dv,
                );
            }
        } else {
            for (coef, lo_a, a) in [
                (l2, lo, m),
                (lambda, lo_d, d),
                (c64::new(1.0, 0.0), lo_k, k),
            ] {
                let dst = &mut row[lo_a + kl - i..lo_a + kl - i + a.len()];
                for (x, v) in dst.iter_mut().zip(a) {
                    *x += coef * *v;
                }
            }
        }
        for (coef, a) in extra {
            let (lo_a, values) = a.row(i);
            let dst = &mut row[lo_a + kl - i..lo_a + kl - i + values.len()];
            for (x, v) in dst.iter_mut().zip(values) {
                *x += *coef * *v;
            }
        }
    }
    let mut pivots = vec![0; n];
    let mut row_end: Vec<usize> = (0..n).map(|i| (i + band.upper).min(n - 1)).collect();
    for k in 0..n {
        let last = (k + kl).min(n - 1);
        // entry (i, k) sits at i·w + k + kl − i = i·(w − 1) + k + kl
        let diag = data[k * w + kl].norm_sqr();
        let (mut p, mut best) = (k, diag);
        for i in k + 1..=last {
            let v = data[i * (w - 1) + k + kl].norm_sqr();
            if v > best {
                best = v;
                p = i;
            }
        }
        // threshold pivoting: keep the diagonal unless it is below a tenth of the column's
        // largest entry (squared: 1e-2); fewer swaps, less fill. The factorisation only
        // preconditions residual inverse iteration, whose residuals are always exact.
        if p != k && diag >= PIVOT_THRESHOLD_SQ * best {
            p = k;
            best = diag;
        }
        // exactly singular only: T(λ) at an eigenvalue is singular in theory, and a tiny
        // pivot still gives a useful (huge, eigenvector-rich) solution for inverse iteration
        if best == 0.0 || !best.is_finite() {
            return Err(Error::numerical(
                "complex band LU",
                format!("zero or non-finite pivot {k} of {n}"),
            ));
        }
        pivots[k] = p;
        if p != k {
            let end = row_end[k].max(row_end[p]);
            let (a, b) = data.split_at_mut(p * w);
            let rk = &mut a[k * w + kl..k * w + kl + end - k + 1];
            let rp = &mut b[k + kl - p..k + kl - p + end - k + 1];
            rk.swap_with_slice(rp);
            row_end.swap(k, p);
            row_end[k] = end;
        }
        let len = row_end[k] - k; // entries right of the diagonal
        let (head, tail) = data.split_at_mut((k + 1) * w);
        let urow = &head[k * w + kl..k * w + kl + len + 1];
        let inv = c64::new(1.0, 0.0) / urow[0];
        for (r, row) in tail.chunks_exact_mut(w).take(last - k).enumerate() {
            let i = k + 1 + r;
            let off = k + kl - i;
            let target = &mut row[off..off + len + 1];
            let l = target[0] * inv;
            target[0] = l;
            if l != zero {
                row_end[i] = row_end[i].max(k + len);
                for (x, u) in target[1..].iter_mut().zip(&urow[1..]) {
                    *x -= l * *u;
                }
            }
        }
    }
    Ok(ComplexBandLu {
        n,
        kl,
        width: w,
        data,
        pivots,
        row_end,
    })
}

/// [`ComplexBandLu::solve_in_place`], compiled for the baseline and for AVX2 + FMA and chosen at
/// run time.
#[multiversion(targets("x86_64+avx2+fma"))]
fn solve_complex_band(lu: &ComplexBandLu, b: &mut [c64]) {
    let (n, w, kl) = (lu.n, lu.width, lu.kl);
    for k in 0..n {
        let p = lu.pivots[k];
        if p != k {
            b.swap(k, p);
        }
        let bk = b[k];
        let last = (k + kl).min(n - 1);
        for (i, bi) in b.iter_mut().enumerate().take(last + 1).skip(k + 1) {
            *bi -= lu.data[i * (w - 1) + k + kl] * bk;
        }
    }
    for k in (0..n).rev() {
        let len = lu.row_end[k] - k;
        let row = &lu.data[k * w + kl..k * w + kl + len + 1];
        let mut s = b[k];
        for (u, bj) in row[1..].iter().zip(&b[k + 1..=k + len]) {
            s -= *u * *bj;
        }
        b[k] = s / row[0];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;

    fn band_matrix(n: usize, seed: usize, diag: f64) -> Mat<f64> {
        Mat::<f64>::from_fn(n, n, |i, j| {
            let d = j as i64 - i as i64;
            if (-3..=3).contains(&d) {
                ((i * 13 + j * 7 + seed) % 11) as f64 - 5.0 + if d == 0 { diag } else { 0.0 }
            } else {
                0.0
            }
        })
    }

    #[test]
    fn factorisation_solves_the_polynomial_at_a_complex_point() {
        let n = 25;
        let (m, d, k) = (
            band_matrix(n, 1, 20.0),
            band_matrix(n, 4, 0.0),
            band_matrix(n, 9, 0.01),
        );
        let band = Band::of(&m).union(Band::of(&d)).union(Band::of(&k));
        let t = QuadraticBand::new(
            Banded::from_dense(&m, band),
            Banded::from_dense(&d, band),
            Banded::from_dense(&k, band),
        )
        .unwrap();
        let lambda = c64::new(-0.3, 0.7);
        let x: Vec<c64> = (0..n)
            .map(|i| c64::new((i as f64 * 0.37).sin(), (i as f64 * 0.11).cos()))
            .collect();
        // b = T(λ) x computed densely, independent of the band code
        let b: Vec<c64> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        (lambda * lambda * m[(i, j)]
                            + lambda * d[(i, j)]
                            + c64::new(k[(i, j)], 0.0))
                            * x[j]
                    })
                    .sum()
            })
            .collect();
        let p = t.products(&x);
        for (i, bi) in b.iter().enumerate() {
            let ti = lambda * lambda * p.mx[i] + lambda * p.dx[i] + p.kx[i];
            assert!((ti - bi).norm() < 1e-10 * bi.norm().max(1.0));
        }
        let mut sol = b.clone();
        t.factor(lambda).unwrap().solve_in_place(&mut sol);
        for i in 0..n {
            assert!((sol[i] - x[i]).norm() < 1e-9, "{i}: {} vs {}", sol[i], x[i]);
        }
    }
}
