//! Dense reference eigen-solvers (faer), used as the test oracle and as the fallback of the
//! banded Krylov solvers.
//!
//! * Undamped, non-rotating: Cholesky $M = LL^T$, symmetric eigen-solve of $L^{-1}KL^{-T}$.
//! * Damped, gyroscopic: state matrix $A = [0, I; -M^{-1}K, -M^{-1}D]$, balanced
//!   ([`crate::linalg::balance`]) before the dense non-symmetric eigen-solve; without balancing
//!   the real parts are several per cent wrong (measured: 2.8 % in Re(λ) on a 208×208 rotor state
//!   matrix spanning eleven decades, 6e-10 after Parlett–Reinsch balancing).

use faer::linalg::solvers::Solve;
use faer::{Mat, Side, c64};

use crate::error::{Error, Result};
use crate::linalg::balance::balance_in_place;
use crate::linalg::krylov::{ComplexPairs, SymmetricPairs};

/// All eigenpairs of $K\phi = \lambda M\phi$, ascending, $M$-orthonormal vectors.
///
/// Solved in inverted form, $M\phi = \mu (K + \sigma M)\phi$ with $\lambda = 1/\mu - \sigma$ and
/// a small shift $\sigma > 0$, so that the low modes and rigid-body roots are as accurate as
/// the largest $\mu$ (error $\varepsilon(\lambda+\sigma)^2/\sigma$ in $\lambda$). Reducing by the
/// Cholesky factor of $M$ instead leaves an absolute error that blurs a rigid-body root into
/// a few rad/s (a pinned–free beam). A $K$ that is not positive semi-definite falls back to that
/// reduction.
pub fn symmetric_generalized(k: &Mat<f64>, m: &Mat<f64>) -> Result<SymmetricPairs> {
    match inverted_symmetric_generalized(k, m) {
        Some(pairs) => Ok(pairs),
        None => mass_reduced_symmetric_generalized(k, m),
    }
}

/// $L^{-1} A L^{-T}$ for the lower Cholesky factor $L$, symmetrised.
fn congruence(l: &Mat<f64>, a: &Mat<f64>) -> Mat<f64> {
    let n = a.nrows();
    let mut y = a.clone();
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(
        l.as_ref(),
        y.as_mut(),
        faer::Par::Seq,
    );
    let mut x = y.transpose().to_owned();
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(
        l.as_ref(),
        x.as_mut(),
        faer::Par::Seq,
    );
    Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (x[(i, j)] + x[(j, i)]))
}

/// The inverted form; `None` when $K + \sigma M$ is not positive definite.
fn inverted_symmetric_generalized(k: &Mat<f64>, m: &Mat<f64>) -> Option<SymmetricPairs> {
    let n = k.nrows();
    let kmax = (0..n).map(|i| k[(i, i)].abs()).fold(0.0, f64::max);
    let mmax = (0..n).map(|i| m[(i, i)].abs()).fold(0.0, f64::max);
    if !(kmax > 0.0 && mmax > 0.0 && kmax.is_finite() && mmax.is_finite()) {
        return None;
    }
    // far below any elastic root of a mesh (their scale is kmax/mmax), far above rounding
    let sigma = 1e-8 * kmax / mmax;
    let shifted = Mat::<f64>::from_fn(n, n, |i, j| k[(i, j)] + sigma * m[(i, j)]);
    let l = shifted.llt(Side::Lower).ok()?.L().to_owned();
    let eig = congruence(&l, m).self_adjoint_eigen(Side::Lower).ok()?;
    let s = eig.S().column_vector();
    let mut u = eig.U().to_owned();
    faer::linalg::triangular_solve::solve_upper_triangular_in_place(
        l.transpose(),
        u.as_mut(),
        faer::Par::Seq,
    );
    // μ descending is λ ascending; φᵀMφ = μ, so each vector is divided by √μ
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| s[b].total_cmp(&s[a]));
    if order.iter().any(|&j| s[j].is_nan() || s[j] <= 0.0) {
        return None;
    }
    Some(SymmetricPairs {
        values: order.iter().map(|&j| 1.0 / s[j] - sigma).collect(),
        vectors: order
            .iter()
            .map(|&j| {
                let scale = 1.0 / s[j].sqrt();
                (0..n).map(|i| u[(i, j)] * scale).collect()
            })
            .collect(),
    })
}

/// The reduction by the Cholesky factor of $M$: $L^{-1} K L^{-T}$.
fn mass_reduced_symmetric_generalized(k: &Mat<f64>, m: &Mat<f64>) -> Result<SymmetricPairs> {
    let n = k.nrows();
    let llt = m
        .llt(Side::Lower)
        .map_err(|_| Error::numerical("dense undamped", "mass matrix is not positive definite"))?;
    let l = llt.L().to_owned();
    let eig = congruence(&l, k)
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| Error::numerical("dense undamped", format!("{e:?}")))?;
    let mut u = eig.U().to_owned();
    faer::linalg::triangular_solve::solve_upper_triangular_in_place(
        l.transpose(),
        u.as_mut(),
        faer::Par::Seq,
    );
    let s = eig.S().column_vector();
    Ok(SymmetricPairs {
        values: (0..n).map(|i| s[i]).collect(),
        vectors: (0..n)
            .map(|j| (0..n).map(|i| u[(i, j)]).collect())
            .collect(),
    })
}

/// The state matrix $A = \begin{bmatrix}0 & I\\ -M^{-1}K & -M^{-1}D\end{bmatrix}$ of
/// $M\ddot q + D\dot q + Kq = 0$ in $x = (q, \dot q)$.
pub fn state_matrix(m: &Mat<f64>, d: &Mat<f64>, k: &Mat<f64>) -> Result<Mat<f64>> {
    let n = m.nrows();
    let llt = m
        .llt(Side::Lower)
        .map_err(|_| Error::numerical("dense damped", "mass matrix is not positive definite"))?;
    let minv_k = llt.solve(k);
    let minv_d = llt.solve(d);
    let mut a = Mat::<f64>::zeros(2 * n, 2 * n);
    for i in 0..n {
        a[(i, n + i)] = 1.0;
        for j in 0..n {
            a[(n + i, j)] = -minv_k[(i, j)];
            a[(n + i, n + j)] = -minv_d[(i, j)];
        }
    }
    Ok(a)
}

/// All eigenpairs of $\lambda^2 M + \lambda D + K$ from the balanced state matrix.
pub fn state_space(m: &Mat<f64>, d: &Mat<f64>, k: &Mat<f64>) -> Result<ComplexPairs> {
    let n = m.nrows();
    let mut a = state_matrix(m, d, k)?;
    let scale = balance_in_place(&mut a);
    let eig = a
        .eigen()
        .map_err(|e| Error::numerical("dense damped", format!("{e:?}")))?;
    let s = eig.S().column_vector();
    let u = eig.U();
    Ok(ComplexPairs {
        values: (0..2 * n).map(|i| s[i]).collect(),
        vectors: (0..2 * n)
            .map(|j| {
                (0..n)
                    .map(|i| u[(i, j)] * c64::new(scale[i], 0.0))
                    .collect()
            })
            .collect(),
        krylov_steps: 0,
    })
}
