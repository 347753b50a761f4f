//! Small dense matrices (tens of rows, row-major `Vec<f64>`), where faer's blocked algorithms
//! spend more on set-up than on arithmetic: a reduced time-step model refactorises one at every
//! new speed.

use crate::error::{Error, Result};

/// `a` (n × n, row-major) ← $a^{-1}$ by Gauss–Jordan elimination with partial pivoting, in
/// place (n³ multiply–adds, each row update a contiguous sweep). A pivot that is zero or not
/// finite, or an inverse with a non-finite entry, is an error: the matrix is singular to
/// working precision.
pub fn invert_in_place(a: &mut [f64], n: usize) -> Result<()> {
    assert_eq!(a.len(), n * n, "invert_in_place: a is not n × n");
    let singular = || Error::numerical("dense inverse", "the matrix is singular");
    let mut pivots = vec![0usize; n];
    let mut row_k = vec![0.0; n];
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| a[i * n + k].abs().total_cmp(&a[j * n + k].abs()))
            .unwrap_or(k);
        let pivot = a[p * n + k];
        if pivot == 0.0 || !pivot.is_finite() {
            return Err(singular());
        }
        pivots[k] = p;
        if p != k {
            for j in 0..n {
                a.swap(k * n + j, p * n + j);
            }
        }
        // row k ← row k / pivot, with the inverse's column k taking the place of column k
        let d = 1.0 / pivot;
        a[k * n + k] = 1.0;
        for x in &mut a[k * n..(k + 1) * n] {
            *x *= d;
        }
        row_k.copy_from_slice(&a[k * n..(k + 1) * n]);
        for i in (0..n).filter(|&i| i != k) {
            let f = a[i * n + k];
            if f != 0.0 {
                a[i * n + k] = 0.0;
                for (x, r) in a[i * n..(i + 1) * n].iter_mut().zip(&row_k) {
                    *x -= f * r;
                }
            }
        }
    }
    // the row swaps of A are column swaps of its inverse, undone in reverse order
    for k in (0..n).rev() {
        let p = pivots[k];
        if p != k {
            for i in 0..n {
                a.swap(i * n + k, i * n + p);
            }
        }
    }
    if a.iter().any(|x| !x.is_finite()) {
        return Err(singular());
    }
    Ok(())
}

/// Solve $A X = B$ in place by Gaussian elimination with partial pivoting: `a` (n × n,
/// row-major) is overwritten by its eliminated form and `b` (n × m, row-major, m = `b.len() / n`
/// right-hand sides) by the solution $X$. A pivot that is zero or not finite is an error:
/// the matrix is singular to working precision. `what` names the caller in that error.
pub fn solve_in_place(a: &mut [f64], b: &mut [f64], n: usize, what: &'static str) -> Result<()> {
    assert_eq!(a.len(), n * n, "solve_in_place: a is not n × n");
    assert!(
        n > 0 && b.len().is_multiple_of(n),
        "solve_in_place: b is not n × m"
    );
    let m = b.len() / n;
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| a[i * n + k].abs().total_cmp(&a[j * n + k].abs()))
            .unwrap_or(k);
        if a[p * n + k] == 0.0 || !a[p * n + k].is_finite() {
            return Err(Error::numerical(what, "the matrix is singular"));
        }
        if p != k {
            for j in 0..n {
                a.swap(k * n + j, p * n + j);
            }
            for c in 0..m {
                b.swap(k * m + c, p * m + c);
            }
        }
        for i in k + 1..n {
            let l = a[i * n + k] / a[k * n + k];
            if l != 0.0 {
                for j in k..n {
                    a[i * n + j] -= l * a[k * n + j];
                }
                for c in 0..m {
                    b[i * m + c] -= l * b[k * m + c];
                }
            }
        }
    }
    for k in (0..n).rev() {
        for c in 0..m {
            let s: f64 = (k + 1..n).map(|j| a[k * n + j] * b[j * m + c]).sum();
            b[k * m + c] = (b[k * m + c] - s) / a[k * n + k];
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn product(a: &[f64], b: &[f64], n: usize) -> Vec<f64> {
        let mut c = vec![0.0; n * n];
        for i in 0..n {
            for k in 0..n {
                for j in 0..n {
                    c[i * n + j] += a[i * n + k] * b[k * n + j];
                }
            }
        }
        c
    }

    #[test]
    fn the_inverse_times_the_matrix_is_the_identity_even_when_rows_must_be_swapped() {
        // a well-conditioned non-symmetric matrix with a zero leading entry (a swap is forced)
        // and entries over six decades, like a reduced model's modal and physical coordinates
        let n = 9;
        let a: Vec<f64> = (0..n * n)
            .map(|t| {
                let (i, j) = (t / n, t % n);
                let scale = 10f64.powi((i % 3) as i32 * 3 - 3);
                if i == 0 && j == 0 {
                    0.0
                } else {
                    scale
                        * (if i == j {
                            4.0
                        } else {
                            ((i * 7 + j * 3) % 5) as f64 * 0.3 - 0.6
                        })
                }
            })
            .collect();
        let mut inv = a.clone();
        invert_in_place(&mut inv, n).unwrap();
        // each entry of A A⁻¹ − I and A⁻¹ A − I against the size of the terms it sums (rows of
        // A differ by 10⁶, so entries of A A⁻¹ off the diagonal are not small absolutely)
        for (x, y, what) in [(&a, &inv, "A A⁻¹"), (&inv, &a, "A⁻¹ A")] {
            let m = product(x, y, n);
            for i in 0..n {
                for j in 0..n {
                    let want = if i == j { 1.0 } else { 0.0 };
                    let size: f64 = (0..n).map(|k| (x[i * n + k] * y[k * n + j]).abs()).sum();
                    let err = (m[i * n + j] - want).abs();
                    assert!(err <= 1e-14 * size.max(1.0), "{what} at ({i},{j}): {err:e}");
                }
            }
        }
    }

    #[test]
    fn elimination_solves_several_right_hand_sides_and_refuses_a_singular_matrix() {
        // a permutation-heavy 3 × 3 system (a zero leading entry forces a swap), two columns
        let a = [0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0];
        let x = [1.0, -2.0, 0.5, 3.0, -1.5, 0.25];
        let mut b = vec![0.0; 6];
        for i in 0..3 {
            for c in 0..2 {
                b[i * 2 + c] = (0..3).map(|k| a[i * 3 + k] * x[k * 2 + c]).sum();
            }
        }
        let mut lu = a.to_vec();
        solve_in_place(&mut lu, &mut b, 3, "test").unwrap();
        for (got, want) in b.iter().zip(&x) {
            assert!((got - want).abs() < 1e-14, "{got} vs {want}");
        }
        let mut s = vec![1.0, 2.0, 2.0, 4.0];
        assert!(solve_in_place(&mut s, &mut [1.0, 1.0], 2, "test").is_err());
    }

    #[test]
    fn a_singular_matrix_is_an_error() {
        let mut a = vec![1.0, 2.0, 2.0, 4.0];
        assert!(invert_in_place(&mut a, 2).is_err());
        let mut b = vec![1.0, f64::NAN, 0.0, 1.0];
        assert!(invert_in_place(&mut b, 2).is_err());
    }
}
