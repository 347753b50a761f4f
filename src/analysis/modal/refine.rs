//! Refinement of one eigenpair of $T(\lambda)x = (\lambda^2 M + \lambda D + K)x = 0$ from a
//! nearby estimate, e.g. the same mode at the previous speed of a Campbell sweep.
//!
//! Residual inverse iteration (A. Neumaier, SIAM J. Numer. Anal. 22 (1985) 914–923): with one LU
//! factorisation of $T(\sigma)$ at the predicted eigenvalue $\sigma$,
//! $x_{k+1} = x_k - T(\sigma)^{-1} T(\lambda_k) x_k$, where $\lambda_k$ is the root of the
//! Rayleigh functional $x_k^H T(\lambda) x_k = 0$ nearest the previous estimate. It converges
//! linearly with a factor of order $|\sigma-\lambda_*|/\mathrm{gap}$, i.e. in two or three cheap
//! steps when $\sigma$ is a good prediction; if it stalls, $T$ is refactorised at the current
//! estimate (a Rayleigh-quotient step). A pair is accepted when its normwise backward error
//! $\|T(\lambda)x\| / ((|\lambda|^2\|M\| + |\lambda|\|D\| + \|K\|)\|x\|)$ is below
//! [`BACKWARD_TOLERANCE`]; otherwise the caller gets an error and must solve the whole problem.

use faer::c64;

use crate::error::{Error, Result};
use crate::linalg::complex_band::QuadraticBand;

/// Normwise backward error required of a refined pair.
pub const BACKWARD_TOLERANCE: f64 = 1e-12;

/// Backward error at which iterating further gains nothing in double precision.
const ROUNDING_FLOOR: f64 = 1e-15;

/// Iterations before giving up.
const MAX_ITERATIONS: usize = 12;

/// A refined eigenpair.
#[derive(Debug, Clone)]
pub struct RefinedPair {
    /// Eigenvalue $\lambda$ [1/s].
    pub value: c64,
    /// Eigenvector (unit 2-norm).
    pub vector: Vec<c64>,
    /// Normwise backward error of the pair.
    pub backward_error: f64,
    /// LU factorisations used.
    pub factorisations: usize,
}

fn dot_h(a: &[c64], b: &[c64]) -> c64 {
    a.iter()
        .zip(b)
        .fold(c64::new(0.0, 0.0), |s, (x, y)| s + x.conj() * *y)
}

fn normalise(x: &mut [c64]) -> Result<()> {
    let n = x.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
    if !(n.is_finite() && n > 0.0) {
        return Err(Error::numerical(
            "eigenpair refinement",
            "iterate vanished or overflowed",
        ));
    }
    x.iter_mut().for_each(|v| *v /= n);
    Ok(())
}

/// Root of $a\lambda^2 + b\lambda + c = 0$ nearest `near` ($a \ne 0$), computed without
/// cancellation.
fn quadratic_root_near(a: c64, b: c64, c: c64, near: c64) -> c64 {
    let disc = (b * b - a * c * 4.0).sqrt();
    // choose the sign that avoids cancellation in q = -(b ± √disc)/2
    let q = if (b.conj() * disc).re >= 0.0 {
        (b + disc) * -0.5
    } else {
        (b - disc) * -0.5
    };
    let r1 = q / a;
    let r2 = if q.norm() > 0.0 { c / q } else { r1 };
    if (r1 - near).norm() <= (r2 - near).norm() {
        r1
    } else {
        r2
    }
}

/// Refine the eigenpair of `t` near (`shift`, `start`).
pub fn refine_pair(t: &QuadraticBand, shift: c64, start: &[c64]) -> Result<RefinedPair> {
    let n = t.size();
    if start.len() != n {
        return Err(Error::numerical(
            "eigenpair refinement",
            format!("start vector has {} entries, the model {n}", start.len()),
        ));
    }
    let mut x = start.to_vec();
    normalise(&mut x)?;
    let mut lu = t.factor(shift)?;
    let mut factorisations = 1;
    let mut near = shift;
    let mut last_error = f64::INFINITY;
    let mut accepted: Option<RefinedPair> = None;
    for it in 0..MAX_ITERATIONS {
        let p = t.products(&x);
        let a = dot_h(&x, &p.mx);
        if a.norm() == 0.0 {
            return Err(Error::numerical(
                "eigenpair refinement",
                "iterate has no mass (x^H M x = 0)",
            ));
        }
        let lam = quadratic_root_near(a, dot_h(&x, &p.dx), dot_h(&x, &p.kx), near);
        let l2 = lam * lam;
        let mut r: Vec<c64> = (0..n)
            .map(|i| l2 * p.mx[i] + lam * p.dx[i] + p.kx[i])
            .collect();
        let backward_error = r.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt() / t.scale(lam);
        if !backward_error.is_finite() {
            break;
        }
        if let Some(best) = &accepted
            && backward_error >= best.backward_error
        {
            return Ok(accepted.expect("checked"));
        }
        // accept below the tolerance, but keep iterating while each step still gains a factor
        // 10: a backward error of 1e-12 relative to max|K| can leave 1e-10 in λ (log decrements
        // near a stability threshold need better), and one more step costs one solve
        let improving = backward_error < 0.1 * last_error;
        if backward_error <= BACKWARD_TOLERANCE && (!improving || backward_error <= ROUNDING_FLOOR)
        {
            return Ok(RefinedPair {
                value: lam,
                vector: x,
                backward_error,
                factorisations,
            });
        }
        if backward_error <= BACKWARD_TOLERANCE {
            accepted = Some(RefinedPair {
                value: lam,
                vector: x.clone(),
                backward_error,
                factorisations,
            });
        }
        // stalled (less than a factor 10 gained): refactorise at the current estimate
        if it > 0 && backward_error > 0.1 * last_error && factorisations < 3 {
            lu = t.factor(lam)?;
            factorisations += 1;
        }
        last_error = backward_error;
        lu.solve_in_place(&mut r);
        for (xi, ri) in x.iter_mut().zip(&r) {
            *xi -= *ri;
        }
        normalise(&mut x)?;
        near = lam;
    }
    if let Some(best) = accepted {
        return Ok(best);
    }
    Err(Error::numerical(
        "eigenpair refinement",
        format!("no convergence in {MAX_ITERATIONS} iterations (backward error {last_error:.1e})"),
    ))
}

/// Starting points for the two members of a (numerically) repeated eigenvalue `lambda0` of a
/// nearby problem whose eigenvectors `xa`, `xb` are an arbitrary basis of its eigenspace: to
/// first order in $\delta = \lambda - \lambda_0$, $X^H(T(\lambda_0) + \delta T'(\lambda_0))Xc = 0$
/// with $X = [x_a, x_b]$, a 2×2 problem whose two roots and null vectors $c$ give the guesses
/// $\lambda_0 + \delta$ and start vectors $Xc$ that continue the split pair. `None` if the 2×2
/// problem is degenerate (no first-order splitting).
pub fn split_pair(
    t: &QuadraticBand,
    lambda0: c64,
    xa: &[c64],
    xb: &[c64],
) -> Option<[(c64, Vec<c64>); 2]> {
    let (pa, pb) = (t.products(xa), t.products(xb));
    let two = c64::new(2.0, 0.0);
    // T(λ0)x and T'(λ0)x of both vectors
    let tx = |p: &crate::linalg::complex_band::Products| -> (Vec<c64>, Vec<c64>) {
        let l2 = lambda0 * lambda0;
        let v = (0..p.mx.len())
            .map(|i| l2 * p.mx[i] + lambda0 * p.dx[i] + p.kx[i])
            .collect();
        let d = (0..p.mx.len())
            .map(|i| two * lambda0 * p.mx[i] + p.dx[i])
            .collect();
        (v, d)
    };
    let ((ta, da), (tb, db)) = (tx(&pa), tx(&pb));
    let x = [xa, xb];
    let p = [
        [dot_h(x[0], &ta), dot_h(x[0], &tb)],
        [dot_h(x[1], &ta), dot_h(x[1], &tb)],
    ];
    let q = [
        [dot_h(x[0], &da), dot_h(x[0], &db)],
        [dot_h(x[1], &da), dot_h(x[1], &db)],
    ];
    // det(P + δQ) = det(Q) δ² + (P00 Q11 + P11 Q00 − P01 Q10 − P10 Q01) δ + det(P)
    let a = q[0][0] * q[1][1] - q[0][1] * q[1][0];
    let b = p[0][0] * q[1][1] + p[1][1] * q[0][0] - p[0][1] * q[1][0] - p[1][0] * q[0][1];
    let c = p[0][0] * p[1][1] - p[0][1] * p[1][0];
    if a.norm() == 0.0 || !(a.re.is_finite() && b.re.is_finite() && c.re.is_finite()) {
        return None;
    }
    let zero = c64::new(0.0, 0.0);
    let d1 = quadratic_root_near(a, b, c, zero);
    let d2 = {
        // the other root: sum of roots is −b/a
        -b / a - d1
    };
    let start = |d: c64| -> Vec<c64> {
        let n = [
            [p[0][0] + d * q[0][0], p[0][1] + d * q[0][1]],
            [p[1][0] + d * q[1][0], p[1][1] + d * q[1][1]],
        ];
        // null vector of the (singular) 2×2 matrix from its larger row
        let c =
            if n[0][0].norm_sqr() + n[0][1].norm_sqr() >= n[1][0].norm_sqr() + n[1][1].norm_sqr() {
                [n[0][1], -n[0][0]]
            } else {
                [n[1][1], -n[1][0]]
            };
        xa.iter()
            .zip(xb)
            .map(|(u, v)| c[0] * *u + c[1] * *v)
            .collect()
    };
    let (s1, s2) = (start(d1), start(d2));
    let norm = |v: &[c64]| v.iter().map(|z| z.norm_sqr()).sum::<f64>();
    if norm(&s1) == 0.0 || norm(&s2) == 0.0 || (d1 - d2).norm() == 0.0 {
        return None;
    }
    Some([(lambda0 + d1, s1), (lambda0 + d2, s2)])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quadratic_root_picks_the_nearest() {
        // (λ - 2)(λ - 1e-9) = λ² - (2 + 1e-9)λ + 2e-9
        let (a, b, c) = (
            c64::new(1.0, 0.0),
            c64::new(-(2.0 + 1e-9), 0.0),
            c64::new(2e-9, 0.0),
        );
        let small = quadratic_root_near(a, b, c, c64::new(0.0, 0.0));
        assert!((small.re - 1e-9).abs() < 1e-22, "{small}");
        let big = quadratic_root_near(a, b, c, c64::new(1.5, 0.0));
        assert!((big.re - 2.0).abs() < 1e-15);
    }
}
