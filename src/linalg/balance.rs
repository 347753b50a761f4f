//! Diagonal balancing of a general square matrix (Parlett & Reinsch 1969, as in LAPACK `dgebal`
//! without permutations). The state matrix of a rotor spans about eleven decades; balancing
//! before the dense eigen-solve keeps the real parts (log decrements) accurate.

use faer::Mat;

/// Scale `a` in place to $D^{-1} A D$ and return the diagonal of $D$ (powers of two, so the
/// scaling is exact). An eigenvector $v'$ of the balanced matrix maps back as $v = D v'$.
pub fn balance_in_place(a: &mut Mat<f64>) -> Vec<f64> {
    const RADIX: f64 = 2.0;
    let n = a.nrows();
    let mut scale = vec![1.0; n];
    for _sweep in 0..200 {
        let mut converged = true;
        for i in 0..n {
            let mut c = 0.0;
            let mut r = 0.0;
            for j in 0..n {
                if j != i {
                    c += a[(j, i)].abs();
                    r += a[(i, j)].abs();
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let s = c + r;
            let mut f = 1.0;
            let mut g = r / RADIX;
            while c < g {
                f *= RADIX;
                c *= RADIX * RADIX;
            }
            g = r * RADIX;
            while c > g {
                f /= RADIX;
                c /= RADIX * RADIX;
            }
            if (c + r) / f < 0.95 * s {
                converged = false;
                scale[i] *= f;
                for j in 0..n {
                    a[(i, j)] /= f;
                }
                for j in 0..n {
                    a[(j, i)] *= f;
                }
            }
        }
        if converged {
            break;
        }
    }
    scale
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn balancing_is_a_similarity_transform() {
        let n = 4;
        let orig = Mat::<f64>::from_fn(n, n, |i, j| {
            ((i * 7 + j * 3) % 5) as f64 * 10f64.powi(3 * i as i32 - 2 * j as i32)
                + if i == j { 1.0 } else { 0.0 }
        });
        let mut a = orig.clone();
        let d = balance_in_place(&mut a);
        for i in 0..n {
            for j in 0..n {
                let back = a[(i, j)] * d[i] / d[j];
                assert!(
                    (back - orig[(i, j)]).abs() <= 1e-14 * orig[(i, j)].abs().max(1e-300),
                    "({i},{j})"
                );
            }
        }
    }
}
