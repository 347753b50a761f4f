//! Eigenpairs of a small symmetric tridiagonal matrix by the implicit QL method with Wilkinson
//! shifts (the classical EISPACK `tql2` algorithm), for the Lanczos projection. faer has no
//! tridiagonal entry point and would first re-tridiagonalise the dense matrix.

use multiversion::multiversion;

use crate::error::{Error, Result};

/// Eigenvalues (ascending) and unit eigenvectors (`vectors[i]` belongs to `values[i]`) of the
/// symmetric tridiagonal matrix with diagonal `diag` and off-diagonal `off` (`off.len() + 1 ==
/// diag.len()`).
pub fn eigen(diag: &[f64], off: &[f64]) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
    ql(diag, off, false)
}

/// Eigenvalues (ascending) and the last component of each unit eigenvector: what a Lanczos
/// convergence test needs, in $O(n^2)$ instead of $O(n^3)$.
pub fn eigen_last_components(diag: &[f64], off: &[f64]) -> Result<(Vec<f64>, Vec<f64>)> {
    let (values, vectors) = ql(diag, off, true)?;
    Ok((values, vectors.into_iter().map(|v| v[0]).collect()))
}

/// Implicit QL; with `last_only` each returned "vector" holds only the last component.
#[multiversion(targets("x86_64+avx2+fma"))]
fn ql(diag: &[f64], off: &[f64], last_only: bool) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
    let n = diag.len();
    if n == 0 || off.len() + 1 != n {
        return Err(Error::numerical(
            "tridiagonal eigen",
            "off-diagonal length must be n - 1",
        ));
    }
    let mut d = diag.to_vec();
    let mut e: Vec<f64> = off.iter().copied().chain(std::iter::once(0.0)).collect();
    // z[i·rows + k]: tracked component k of eigenvector i (vectors stored contiguously), start
    // from I (or from its last row)
    let rows = if last_only { 1 } else { n };
    let mut z = vec![0.0; n * rows];
    if last_only {
        z[n - 1] = 1.0;
    } else {
        for i in 0..n {
            z[i * n + i] = 1.0;
        }
    }
    // √(a² + b²) without libm's overflow-safe (and slow) hypot: Lanczos entries are O(1)
    let hyp = |a: f64, b: f64| (a * a + b * b).sqrt();
    for l in 0..n {
        let mut iter = 0;
        loop {
            // look for a small off-diagonal element to split the matrix
            let mut m = l;
            while m + 1 < n {
                let dd = d[m].abs() + d[m + 1].abs();
                if e[m].abs() <= f64::EPSILON * dd {
                    break;
                }
                m += 1;
            }
            if m == l {
                break;
            }
            iter += 1;
            if iter > 60 {
                return Err(Error::numerical(
                    "tridiagonal eigen",
                    "QL iteration did not converge",
                ));
            }
            // Wilkinson shift
            let mut g = (d[l + 1] - d[l]) / (2.0 * e[l]);
            let mut r = hyp(g, 1.0);
            g = d[m] - d[l] + e[l] / (g + r.copysign(g));
            let (mut s, mut c, mut p) = (1.0, 1.0, 0.0);
            let mut i = m;
            let mut deflated = false;
            while i > l {
                i -= 1;
                let f = s * e[i];
                let b = c * e[i];
                r = hyp(f, g);
                e[i + 1] = r;
                if r == 0.0 {
                    d[i + 1] -= p;
                    e[m] = 0.0;
                    deflated = true;
                    break;
                }
                s = f / r;
                c = g / r;
                g = d[i + 1] - p;
                r = (d[i] - g) * s + 2.0 * c * b;
                p = s * r;
                d[i + 1] = g + p;
                g = c * r - b;
                let (lo, hi) = z.split_at_mut((i + 1) * rows);
                for (zi, zi1) in lo[i * rows..].iter_mut().zip(&mut hi[..rows]) {
                    let t = *zi1;
                    *zi1 = s * *zi + c * t;
                    *zi = c * *zi - s * t;
                }
            }
            if deflated {
                continue;
            }
            d[l] -= p;
            e[l] = g;
            e[m] = 0.0;
        }
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| d[a].total_cmp(&d[b]));
    let values = order.iter().map(|&i| d[i]).collect();
    let vectors = order
        .iter()
        .map(|&i| z[i * rows..(i + 1) * rows].to_vec())
        .collect();
    Ok((values, vectors))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A NaN on the diagonal cannot split the matrix, so the QL iteration would never converge:
    /// it stops at its cap with an error instead of looping.
    #[test]
    fn non_finite_entries_end_with_an_error() {
        let mut diag = vec![2.0; 10];
        let off = vec![-1.0; 9];
        diag[4] = f64::NAN;
        assert!(eigen(&diag, &off).is_err());
        // an infinite entry decouples: one infinite value, the others those of the two chains
        // either side (finite), returned at once
        diag[4] = f64::INFINITY;
        let (values, _) = eigen(&diag, &off).unwrap();
        assert_eq!(
            values.iter().filter(|v| v.is_infinite()).count(),
            1,
            "{values:?}"
        );
        assert_eq!(
            values.iter().filter(|v| v.is_finite()).count(),
            9,
            "{values:?}"
        );
    }

    #[test]
    fn matches_definition_and_is_orthonormal() {
        let n = 30;
        let diag: Vec<f64> = (0..n).map(|i| ((i * 37 % 11) as f64 - 5.0) * 1.3).collect();
        let off: Vec<f64> = (0..n - 1)
            .map(|i| ((i * 13 % 7) as f64 + 0.5) * 0.7)
            .collect();
        let (vals, vecs) = eigen(&diag, &off).unwrap();
        let scale = diag.iter().chain(&off).fold(0.0f64, |a, b| a.max(b.abs()));
        for (lam, v) in vals.iter().zip(&vecs) {
            for k in 0..n {
                let mut tv = diag[k] * v[k];
                if k > 0 {
                    tv += off[k - 1] * v[k - 1];
                }
                if k + 1 < n {
                    tv += off[k] * v[k + 1];
                }
                assert!((tv - lam * v[k]).abs() < 1e-12 * scale, "residual at {k}");
            }
        }
        for i in 0..n {
            for j in 0..n {
                let d: f64 = vecs[i].iter().zip(&vecs[j]).map(|(a, b)| a * b).sum();
                assert!((d - if i == j { 1.0 } else { 0.0 }).abs() < 1e-12);
            }
        }
        assert!(vals.windows(2).all(|w| w[0] <= w[1]));
        let (vals_only, last) = eigen_last_components(&diag, &off).unwrap();
        for i in 0..n {
            assert_eq!(vals_only[i], vals[i]);
            assert_eq!(last[i], vecs[i][n - 1]);
        }
        // a known spectrum: the (2, -1) Toeplitz matrix has eigenvalues 2 - 2cos(kπ/(n+1))
        let (v, _) = eigen(&[2.0; 10], &[-1.0; 9]).unwrap();
        for (k, lam) in v.iter().enumerate() {
            let want = 2.0 - 2.0 * (std::f64::consts::PI * (k + 1) as f64 / 11.0).cos();
            assert!((lam - want).abs() < 1e-13);
        }
    }
}
