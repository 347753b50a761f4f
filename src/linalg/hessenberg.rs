//! Eigenvalues and selected eigenvectors of a small real upper Hessenberg matrix (the Arnoldi
//! projection): the Francis double-shift QR iteration on the eigenvalues alone (Wilkinson &
//! Reinsch, *Handbook for Automatic Computation* II, 1971, procedure `hqr`), then one inverse
//! iteration per wanted eigenvalue. Only a few of the $m$ eigenvectors are needed, so this costs
//! about a third of a full Schur decomposition with vectors; and unlike a general dense solver it
//! does not reduce the (already Hessenberg) matrix again.

use faer::c64;

use crate::error::{Error, Result};

/// Double-shift sweeps allowed per eigenvalue.
const MAX_ITERATIONS: usize = 100;

/// Square matrix in row-major order.
#[derive(Debug, Clone)]
pub struct Hessenberg {
    n: usize,
    a: Vec<f64>,
}

impl Hessenberg {
    /// An `n`×`n` matrix from `entry(i, j)`; entries below the subdiagonal are ignored.
    pub fn from_fn(n: usize, entry: impl Fn(usize, usize) -> f64) -> Self {
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            for j in i.saturating_sub(1)..n {
                a[i * n + j] = entry(i, j);
            }
        }
        Self { n, a }
    }

    /// Size.
    pub fn size(&self) -> usize {
        self.n
    }

    fn at(&self, i: usize, j: usize) -> f64 {
        self.a[i * self.n + j]
    }

    /// All eigenvalues (complex pairs adjacent, order otherwise unspecified).
    pub fn eigenvalues(&self) -> Result<Vec<c64>> {
        let n = self.n;
        let mut a = self.a.clone();
        let idx = |i: usize, j: usize| i * n + j;
        let mut values = vec![c64::new(0.0, 0.0); n];
        let norm: f64 = (0..n)
            .flat_map(|i| (i.saturating_sub(1)..n).map(move |j| (i, j)))
            .map(|(i, j)| a[idx(i, j)].abs())
            .sum();
        if norm == 0.0 {
            return Ok(values);
        }
        if !norm.is_finite() {
            return Err(Error::numerical("Hessenberg QR", "non-finite entries"));
        }
        let mut shift_sum = 0.0; // exceptional shifts accumulated into the diagonal
        let mut hi = n as isize - 1;
        while hi >= 0 {
            let nn = hi as usize;
            let mut its = 0;
            loop {
                // lowest l with a negligible subdiagonal a[l][l-1]: the active block is l..=nn
                let mut l = nn;
                while l >= 1 {
                    let mut s = a[idx(l - 1, l - 1)].abs() + a[idx(l, l)].abs();
                    if s == 0.0 {
                        s = norm;
                    }
                    if a[idx(l, l - 1)].abs() <= f64::EPSILON * s {
                        a[idx(l, l - 1)] = 0.0;
                        break;
                    }
                    l -= 1;
                }
                let x = a[idx(nn, nn)];
                if l == nn {
                    values[nn] = c64::new(x + shift_sum, 0.0);
                    hi -= 1;
                    break;
                }
                let y = a[idx(nn - 1, nn - 1)];
                let w = a[idx(nn, nn - 1)] * a[idx(nn - 1, nn)];
                if l == nn - 1 {
                    // 2×2 block: a real pair or a complex-conjugate pair
                    let p = 0.5 * (y - x);
                    let q = p * p + w;
                    let z = q.abs().sqrt();
                    let base = x + shift_sum;
                    if q >= 0.0 {
                        let z = p + z.copysign(p);
                        let r1 = base + z;
                        let r2 = if z != 0.0 { base - w / z } else { r1 };
                        values[nn - 1] = c64::new(r1, 0.0);
                        values[nn] = c64::new(r2, 0.0);
                    } else {
                        values[nn - 1] = c64::new(base + p, z);
                        values[nn] = c64::new(base + p, -z);
                    }
                    hi -= 2;
                    break;
                }
                if its == MAX_ITERATIONS {
                    return Err(Error::numerical(
                        "Hessenberg QR",
                        format!("no convergence in {MAX_ITERATIONS} iterations"),
                    ));
                }
                let (mut x, mut y, mut w) = (x, y, w);
                if its > 0 && its % 10 == 0 {
                    // exceptional shift every ten stalled sweeps (nearly repeated eigenvalues);
                    // alternately from the bottom and the top of the active block
                    shift_sum += x;
                    for i in 0..=nn {
                        a[idx(i, i)] -= x;
                    }
                    let s = if its % 20 == 0 {
                        a[idx(l + 1, l)].abs() + a[idx(l + 2, l + 1)].abs()
                    } else {
                        a[idx(nn, nn - 1)].abs() + a[idx(nn - 1, nn - 2)].abs()
                    };
                    x = 0.75 * s;
                    y = x;
                    w = -0.4375 * s * s;
                }
                its += 1;
                // look for two consecutive small subdiagonals to start the double-shift sweep
                let mut m = nn - 2;
                let (mut p, mut q, mut r);
                loop {
                    let z = a[idx(m, m)];
                    let rr = x - z;
                    let ss = y - z;
                    p = (rr * ss - w) / a[idx(m + 1, m)] + a[idx(m, m + 1)];
                    q = a[idx(m + 1, m + 1)] - z - rr - ss;
                    r = a[idx(m + 2, m + 1)];
                    let s = p.abs() + q.abs() + r.abs();
                    p /= s;
                    q /= s;
                    r /= s;
                    if m == l {
                        break;
                    }
                    let u = a[idx(m, m - 1)].abs() * (q.abs() + r.abs());
                    let v = p.abs()
                        * (a[idx(m - 1, m - 1)].abs() + z.abs() + a[idx(m + 1, m + 1)].abs());
                    if u <= f64::EPSILON * v {
                        break;
                    }
                    m -= 1;
                }
                for i in m + 2..=nn {
                    a[idx(i, i - 2)] = 0.0;
                    if i != m + 2 {
                        a[idx(i, i - 3)] = 0.0;
                    }
                }
                // chase the bulge with 3×3 Householder reflections
                let mut k = m;
                while k < nn {
                    let last = k + 1 == nn;
                    let mut scale = 0.0;
                    if k != m {
                        p = a[idx(k, k - 1)];
                        q = a[idx(k + 1, k - 1)];
                        r = if last { 0.0 } else { a[idx(k + 2, k - 1)] };
                        scale = p.abs() + q.abs() + r.abs();
                        if scale != 0.0 {
                            p /= scale;
                            q /= scale;
                            r /= scale;
                        }
                    }
                    let s = (p * p + q * q + r * r).sqrt().copysign(p);
                    if s != 0.0 {
                        if k == m {
                            if l != m {
                                a[idx(k, k - 1)] = -a[idx(k, k - 1)];
                            }
                        } else {
                            a[idx(k, k - 1)] = -s * scale;
                        }
                        p += s;
                        let (xx, yy, zz) = (p / s, q / s, r / s);
                        let (qq, rr) = (q / p, r / p);
                        for j in k..=nn {
                            let mut pp = a[idx(k, j)] + qq * a[idx(k + 1, j)];
                            if !last {
                                pp += rr * a[idx(k + 2, j)];
                                a[idx(k + 2, j)] -= pp * zz;
                            }
                            a[idx(k + 1, j)] -= pp * yy;
                            a[idx(k, j)] -= pp * xx;
                        }
                        let imax = nn.min(k + 3);
                        for i in l..=imax {
                            let mut pp = xx * a[idx(i, k)] + yy * a[idx(i, k + 1)];
                            if !last {
                                pp += zz * a[idx(i, k + 2)];
                                a[idx(i, k + 2)] -= pp * rr;
                            }
                            a[idx(i, k + 1)] -= pp * qq;
                            a[idx(i, k)] -= pp;
                        }
                    }
                    k += 1;
                }
            }
        }
        Ok(values)
    }

    /// Unit eigenvector for the eigenvalue `mu` by inverse iteration on $H - \mu I$ (Hessenberg
    /// LU with partial pivoting, complex arithmetic), made orthogonal to `others` (vectors already
    /// computed for eigenvalues too close to separate).
    pub fn eigenvector(&self, mu: c64, others: &[Vec<c64>]) -> Result<Vec<c64>> {
        let n = self.n;
        let zero = c64::new(0.0, 0.0);
        let norm = self
            .a
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()))
            .max(f64::MIN_POSITIVE);
        // H − μI as a dense complex copy; Gaussian elimination on the Hessenberg structure needs
        // only row swaps between neighbours
        let mut u: Vec<c64> = self.a.iter().map(|v| c64::new(*v, 0.0)).collect();
        for i in 0..n {
            u[i * n + i] -= mu;
        }
        let mut mult = vec![zero; n];
        let mut swapped = vec![false; n];
        for k in 0..n.saturating_sub(1) {
            let l1 = |z: c64| z.re.abs() + z.im.abs();
            if l1(u[(k + 1) * n + k]) > l1(u[k * n + k]) {
                swapped[k] = true;
                for j in k..n {
                    u.swap(k * n + j, (k + 1) * n + j);
                }
            }
            let piv = u[k * n + k];
            let l = if piv == zero {
                zero
            } else {
                u[(k + 1) * n + k] / piv
            };
            mult[k] = l;
            if l != zero {
                for j in k + 1..n {
                    let t = u[k * n + j];
                    u[(k + 1) * n + j] -= l * t;
                }
            }
        }
        // a zero pivot (μ exact) is replaced by a tiny one: inverse iteration wants that
        let tiny = f64::EPSILON * norm;
        for k in 0..n {
            if u[k * n + k].re.abs() + u[k * n + k].im.abs() < tiny {
                u[k * n + k] = c64::new(tiny, 0.0);
            }
        }
        let solve = |b: &mut Vec<c64>| {
            for k in 0..n.saturating_sub(1) {
                if swapped[k] {
                    b.swap(k, k + 1);
                }
                let t = b[k];
                b[k + 1] -= mult[k] * t;
            }
            for k in (0..n).rev() {
                let mut s = b[k];
                for j in k + 1..n {
                    s -= u[k * n + j] * b[j];
                }
                b[k] = s / u[k * n + k];
            }
        };
        let orthonormalise = |y: &mut Vec<c64>| -> bool {
            for o in others {
                let c: c64 = o.iter().zip(y.iter()).map(|(a, b)| a.conj() * *b).sum();
                for (yi, oi) in y.iter_mut().zip(o) {
                    *yi -= c * *oi;
                }
            }
            let nrm = y.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
            if !(nrm.is_finite() && nrm > 0.0) {
                return false;
            }
            y.iter_mut().for_each(|v| *v /= nrm);
            true
        };
        // start from a vector with every component, then two steps
        let mut y: Vec<c64> = (0..n)
            .map(|i| c64::new(1.0 + (i % 7) as f64 * 0.1, 0.0))
            .collect();
        for _ in 0..3 {
            if !orthonormalise(&mut y) {
                break;
            }
            solve(&mut y);
        }
        if !orthonormalise(&mut y) {
            return Err(Error::numerical(
                "Hessenberg inverse iteration",
                "eigenvector iterate vanished",
            ));
        }
        Ok(y)
    }

    /// $\|Hy - \mu y\|$ (for tests and diagnostics).
    pub fn residual(&self, mu: c64, y: &[c64]) -> f64 {
        let n = self.n;
        (0..n)
            .map(|i| {
                let lo = i.saturating_sub(1);
                let s = y[lo..]
                    .iter()
                    .enumerate()
                    .fold(-mu * y[i], |s, (k, yj)| s + *yj * self.at(i, lo + k));
                s.norm_sqr()
            })
            .sum::<f64>()
            .sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;

    /// Adversarial input ends, with an error or with finite values: a NaN entry and entries
    /// whose norm overflows are refused; entries of 1e-300 (a scale where products underflow)
    /// give finite eigenvalues; an exactly zero matrix gives zeros.
    #[test]
    fn adversarial_matrices_end_with_an_error_or_finite_values() {
        let nan = random_hessenberg(12, 3);
        let mut vals: Vec<f64> = (0..144).map(|k| nan.at(k / 12, k % 12)).collect();
        vals[5 * 12 + 4] = f64::NAN;
        assert!(
            Hessenberg::from_fn(12, |i, j| vals[i * 12 + j])
                .eigenvalues()
                .is_err()
        );
        let base = random_hessenberg(12, 5);
        let huge = Hessenberg::from_fn(12, |i, j| base.at(i, j) * f64::MAX);
        assert!(huge.eigenvalues().is_err());
        let tiny = Hessenberg::from_fn(12, |i, j| base.at(i, j) * 1e-300);
        if let Ok(v) = tiny.eigenvalues() {
            assert!(
                v.iter().all(|z| z.re.is_finite() && z.im.is_finite()),
                "{v:?}"
            );
        }
        let zero = Hessenberg::from_fn(8, |_, _| 0.0).eigenvalues().unwrap();
        assert!(zero.iter().all(|z| z.norm() == 0.0));
    }

    fn random_hessenberg(n: usize, seed: u64) -> Hessenberg {
        let mut s = seed;
        let vals: Vec<f64> = (0..n * n)
            .map(|_| {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            })
            .collect();
        Hessenberg::from_fn(n, |i, j| vals[i * n + j])
    }

    #[test]
    fn eigenvalues_match_faer_and_vectors_have_small_residual() {
        for (n, seed) in [(1usize, 3u64), (2, 5), (7, 11), (24, 17), (40, 23)] {
            let h = random_hessenberg(n, seed);
            let mut ours = h.eigenvalues().unwrap();
            let dense = Mat::<f64>::from_fn(n, n, |i, j| if i <= j + 1 { h.at(i, j) } else { 0.0 });
            let mut reference = dense.eigenvalues().unwrap();
            let key = |z: &c64| (z.re * 1e6).round() * 1e7 + z.im;
            ours.sort_by(|a, b| key(a).total_cmp(&key(b)));
            reference.sort_by(|a, b| key(a).total_cmp(&key(b)));
            for (a, b) in ours.iter().zip(&reference) {
                assert!((a - b).norm() < 1e-10, "n = {n}: {a} vs {b}");
            }
            for mu in &ours {
                let y = h.eigenvector(*mu, &[]).unwrap();
                assert!(h.residual(*mu, &y) < 1e-10, "n = {n}, μ = {mu}");
            }
        }
    }

    #[test]
    fn nearly_repeated_complex_pairs_converge() {
        // companion matrix (upper Hessenberg) of a polynomial with two complex pairs 1e-7 apart
        let roots = [
            c64::new(0.3, 1.7),
            c64::new(0.3, -1.7),
            c64::new(0.3 + 1e-7, 1.7 + 1e-7),
            c64::new(0.3 + 1e-7, -1.7 - 1e-7),
            c64::new(-1.0, 0.0),
            c64::new(2.0, 0.0),
        ];
        let mut coef = vec![c64::new(1.0, 0.0)]; // highest power first
        for r in roots {
            let mut next = vec![c64::new(0.0, 0.0); coef.len() + 1];
            for (i, c) in coef.iter().enumerate() {
                next[i] += *c;
                next[i + 1] -= *c * r;
            }
            coef = next;
        }
        let n = roots.len();
        // x^n + a_{n-1}x^{n-1} + … + a_0: H[i+1][i] = 1, H[i][n-1] = −a_i
        let h = Hessenberg::from_fn(n, |i, j| {
            if j == n - 1 {
                -coef[n - i].re
            } else if i == j + 1 {
                1.0
            } else {
                0.0
            }
        });
        let values = h.eigenvalues().unwrap();
        for r in roots {
            let d = values
                .iter()
                .map(|v| (v - r).norm())
                .fold(f64::INFINITY, f64::min);
            // a near-double root is only determined to about √ε·(its spread)
            assert!(d < 1e-6, "root {r}: nearest computed {d:e} away");
        }
    }

    #[test]
    fn arnoldi_projection_with_two_nearly_repeated_pairs_converges() {
        // the 38×38 projection of the paper rotor's damped problem at 64.1 rad/s (the second
        // speed of the bench's Campbell grid): two FW/BW pairs split by only the small gyroscopic
        // effect. With exceptional shifts only at sweeps 10 and 20 the QR stalled on it.
        let text = include_str!("testdata/stalled_projection.txt");
        let mut lines = text.lines();
        let n: usize = lines.next().unwrap().trim().parse().unwrap();
        let mut dense = Mat::<f64>::zeros(n, n);
        for l in lines {
            let f: Vec<&str> = l.split_whitespace().collect();
            let (i, j): (usize, usize) = (f[0].parse().unwrap(), f[1].parse().unwrap());
            dense[(i, j)] = f[2].parse().unwrap();
        }
        let h = Hessenberg::from_fn(n, |i, j| dense[(i, j)]);
        let ours = h.eigenvalues().expect("converges");
        let scale = ours.iter().fold(0.0f64, |m, v| m.max(v.norm()));
        for r in dense.eigenvalues().unwrap() {
            let d = ours
                .iter()
                .map(|v| (v - r).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(d < 1e-9 * scale, "faer's {r}: nearest of ours {d:e} away");
        }
        for mu in &ours {
            let y = h.eigenvector(*mu, &[]).unwrap();
            assert!(h.residual(*mu, &y) < 1e-9 * scale);
        }
    }

    #[test]
    fn repeated_eigenvalue_gets_independent_vectors() {
        // block diagonal with two identical 2×2 rotation-like blocks: a double complex pair
        let n = 4;
        let blk = [[0.3, 2.0], [-1.5, 0.3]];
        let h = Hessenberg::from_fn(n, |i, j| {
            if i / 2 == j / 2 {
                blk[i % 2][j % 2]
            } else {
                0.0
            }
        });
        let mu = c64::new(0.3, (3.0f64).sqrt());
        let y1 = h.eigenvector(mu, &[]).unwrap();
        let y2 = h.eigenvector(mu, std::slice::from_ref(&y1)).unwrap();
        assert!(h.residual(mu, &y1) < 1e-12 && h.residual(mu, &y2) < 1e-12);
        let overlap: c64 = y1.iter().zip(&y2).map(|(a, b)| a.conj() * *b).sum();
        assert!(overlap.norm() < 1e-12);
    }
}
