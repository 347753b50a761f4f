//! Banded matrices: matrix–vector products and an LU factorisation with partial pivoting that
//! only touches the band (cost $O(n\,k_l(k_l+k_u))$ instead of $O(n^3)$).
//!
//! Rotor matrices have half-bandwidth 7 (two nodes of four DOFs per element), so factorising
//! $K - \sigma M$ costs a few microseconds; this is what makes shift-invert Krylov solvers fast.

use faer::Mat;

use crate::error::{Error, Result};

/// Lower and upper bandwidth of a dense matrix (largest `i - j` and `j - i` with a nonzero entry).
pub fn bandwidths(a: &Mat<f64>) -> (usize, usize) {
    let (mut kl, mut ku) = (0, 0);
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            if a[(i, j)] != 0.0 {
                if i > j {
                    kl = kl.max(i - j);
                } else {
                    ku = ku.max(j - i);
                }
            }
        }
    }
    (kl, ku)
}

/// A square matrix with its band, for fast products.
#[derive(Debug, Clone)]
pub struct Banded {
    n: usize,
    kl: usize,
    ku: usize,
    /// row-major dense copy (only the band is read)
    data: Vec<f64>,
}

impl Banded {
    /// Wrap a dense square matrix, detecting its bandwidths.
    pub fn from_dense(a: &Mat<f64>) -> Self {
        let n = a.nrows();
        let (kl, ku) = bandwidths(a);
        let mut data = vec![0.0; n * n];
        for i in 0..n {
            for j in i.saturating_sub(kl)..(i + ku + 1).min(n) {
                data[i * n + j] = a[(i, j)];
            }
        }
        Self { n, kl, ku, data }
    }

    /// Order of the matrix.
    pub fn n(&self) -> usize {
        self.n
    }

    /// `y = A x`.
    pub fn mul_into(&self, x: &[f64], y: &mut [f64]) {
        let n = self.n;
        for (i, yi) in y.iter_mut().enumerate().take(n) {
            let lo = i.saturating_sub(self.kl);
            let hi = (i + self.ku + 1).min(n);
            let row = &self.data[i * n + lo..i * n + hi];
            *yi = row.iter().zip(&x[lo..hi]).map(|(a, b)| a * b).sum();
        }
    }

    /// `y += alpha A x`.
    pub fn mul_add(&self, alpha: f64, x: &[f64], y: &mut [f64]) {
        let n = self.n;
        for (i, yi) in y.iter_mut().enumerate().take(n) {
            let lo = i.saturating_sub(self.kl);
            let hi = (i + self.ku + 1).min(n);
            let row = &self.data[i * n + lo..i * n + hi];
            *yi += alpha * row.iter().zip(&x[lo..hi]).map(|(a, b)| a * b).sum::<f64>();
        }
    }
}

/// LU factorisation $PA = LU$ of a banded matrix with partial pivoting.
#[derive(Debug, Clone)]
pub struct BandedLu {
    n: usize,
    kl: usize,
    ku_fill: usize,
    data: Vec<f64>,
    pivots: Vec<usize>,
}

impl BandedLu {
    /// Factorise the linear combination $\sum_i c_i A_i$ of dense matrices of equal size.
    pub fn factor_combination(terms: &[(f64, &Mat<f64>)]) -> Result<Self> {
        let n = terms.first().map(|t| t.1.nrows()).unwrap_or(0);
        let (mut kl, mut ku) = (0, 0);
        for (c, a) in terms {
            if *c != 0.0 {
                let (l, u) = bandwidths(a);
                kl = kl.max(l);
                ku = ku.max(u);
            }
        }
        let ku_fill = (ku + kl).min(n.saturating_sub(1));
        let mut data = vec![0.0; n * n];
        let mut norm: f64 = 0.0;
        for (c, a) in terms {
            if *c == 0.0 {
                continue;
            }
            for i in 0..n {
                for j in i.saturating_sub(kl)..(i + ku + 1).min(n) {
                    data[i * n + j] += c * a[(i, j)];
                }
            }
        }
        for v in &data {
            norm = norm.max(v.abs());
        }
        if !norm.is_finite() {
            return Err(Error::numerical(
                "banded LU",
                "matrix has non-finite entries",
            ));
        }
        let mut pivots = vec![0; n];
        for k in 0..n {
            let last = (k + kl).min(n - 1);
            let (mut p, mut best) = (k, data[k * n + k].abs());
            for i in k + 1..=last {
                let v = data[i * n + k].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            if best <= 1e-14 * norm || best == 0.0 {
                return Err(Error::numerical(
                    "banded LU",
                    format!("matrix is singular to working precision (pivot {k} of {n})"),
                ));
            }
            pivots[k] = p;
            let jmax = (k + ku_fill).min(n - 1);
            if p != k {
                for j in k..=jmax {
                    data.swap(k * n + j, p * n + j);
                }
            }
            let pivot = data[k * n + k];
            for i in k + 1..=last {
                let l = data[i * n + k] / pivot;
                data[i * n + k] = l;
                if l != 0.0 {
                    for j in k + 1..=jmax {
                        data[i * n + j] -= l * data[k * n + j];
                    }
                }
            }
        }
        Ok(Self {
            n,
            kl,
            ku_fill,
            data,
            pivots,
        })
    }

    /// Solve $A x = b$ in place.
    // band index arithmetic (row i, column k of the factor) reads clearer with explicit indices
    #[allow(clippy::needless_range_loop)]
    pub fn solve_in_place(&self, b: &mut [f64]) {
        let n = self.n;
        for k in 0..n {
            let p = self.pivots[k];
            if p != k {
                b.swap(k, p);
            }
            let bk = b[k];
            if bk != 0.0 {
                for i in k + 1..=(k + self.kl).min(n.saturating_sub(1)) {
                    b[i] -= self.data[i * n + k] * bk;
                }
            }
        }
        for k in (0..n).rev() {
            let mut s = b[k];
            for j in k + 1..=(k + self.ku_fill).min(n - 1) {
                s -= self.data[k * n + j] * b[j];
            }
            b[k] = s / self.data[k * n + k];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn banded_lu_solves_nonsymmetric_band_system() {
        let n = 30;
        // band matrix (kl = 3, ku = 2) with small diagonal to force pivoting
        let a = Mat::<f64>::from_fn(n, n, |i, j| {
            let d = j as i64 - i as i64;
            if (-3..=2).contains(&d) {
                ((i * 13 + j * 7) % 11) as f64 - 5.0 + if d == 0 { 0.01 } else { 0.0 }
            } else {
                0.0
            }
        });
        let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut b = vec![0.0; n];
        Banded::from_dense(&a).mul_into(&x, &mut b);
        let lu = BandedLu::factor_combination(&[(1.0, &a)]).unwrap();
        lu.solve_in_place(&mut b);
        for i in 0..n {
            assert!((b[i] - x[i]).abs() < 1e-9, "{i}: {} vs {}", b[i], x[i]);
        }
    }

    #[test]
    fn singular_matrix_is_reported() {
        let a = Mat::<f64>::from_fn(4, 4, |i, j| if i == j && i < 3 { 1.0 } else { 0.0 });
        assert!(BandedLu::factor_combination(&[(1.0, &a)]).is_err());
    }
}
