//! The sparse fit: a non-negative, column-weighted L1-regularised least-squares problem solved
//! by clarabel, χ² quantiles, and λ by the discrepancy principle.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

use crate::error::{Error, Result};

use super::*;

/// $\min_x \tfrac12\lVert Ax - b\rVert^2 + \lambda \sum_k \lVert a_k\rVert x_k$ subject to
/// $0 \le x_k \le$ `upper` ($a_k$: column k of A; a nonnegative, column-weighted L1-regularised
/// least-squares problem; rows of `a` are the data), by clarabel.
/// The residual $u = Ax - b$ is a variable of its own, so the QP's $P$ is the identity on $u$
/// and $A$ enters only the (sparse) equality constraints.
pub fn nonnegative_l1_least_squares(
    a: &[Vec<f64>],
    b: &[f64],
    lambda: f64,
    upper: f64,
) -> Result<Vec<f64>> {
    let n = a.len();
    let m = a.first().map_or(0, Vec::len);
    if b.len() != n || a.iter().any(|r| r.len() != m) {
        return Err(Error::invalid(
            "a",
            "ragged",
            "every row needs one entry per unknown, b one per row",
        ));
    }
    if !(lambda.is_finite() && lambda >= 0.0) {
        return Err(Error::invalid("lambda", lambda, "must be finite and >= 0"));
    }
    if !(upper.is_finite() && upper > 0.0) {
        return Err(Error::invalid("upper", upper, "must be finite and > 0"));
    }
    if a.iter().flatten().chain(b).any(|v| !v.is_finite()) {
        return Err(Error::invalid("a, b", "non-finite", "must be finite"));
    }
    // variables z = [x (m); u (n)]
    let vars = m + n;
    let p = CscMatrix::new(
        vars,
        vars,
        (0..=vars).map(|k| k.saturating_sub(m)).collect(),
        (m..vars).collect(),
        vec![1.0; n],
    );
    // λ times each column's norm: an unweighted L1 would favour the places whose springs move
    // the frequencies most (fewer units of u buy the same fit), whatever the data say
    let mut q: Vec<f64> = (0..m)
        .map(|k| lambda * a.iter().map(|row| row[k] * row[k]).sum::<f64>().sqrt())
        .collect();
    q.extend(std::iter::repeat_n(0.0, n));
    // rows: n equalities A x − u = b, then m rows −x ≤ 0, then m rows x ≤ upper
    let (mut colptr, mut rowval, mut nzval) = (vec![0], Vec::new(), Vec::new());
    for k in 0..m {
        for (i, row) in a.iter().enumerate() {
            if row[k] != 0.0 {
                rowval.push(i);
                nzval.push(row[k]);
            }
        }
        rowval.extend([n + k, n + m + k]);
        nzval.extend([-1.0, 1.0]);
        colptr.push(rowval.len());
    }
    for i in 0..n {
        rowval.push(i);
        nzval.push(-1.0);
        colptr.push(rowval.len());
    }
    let constraints = CscMatrix::new(n + 2 * m, vars, colptr, rowval, nzval);
    let mut rhs = b.to_vec();
    rhs.extend(std::iter::repeat_n(0.0, m));
    rhs.extend(std::iter::repeat_n(upper, m));
    let cones = [
        SupportedConeT::ZeroConeT(n),
        SupportedConeT::NonnegativeConeT(2 * m),
    ];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-9)
        .tol_gap_rel(1e-9)
        .tol_feas(1e-9)
        .max_iter(200)
        .build()
        .map_err(|e| Error::numerical("clarabel", e.to_string()))?;
    let mut solver = DefaultSolver::new(&p, &q, &constraints, &rhs, &cones, settings)
        .map_err(|e| Error::numerical("clarabel", e.to_string()))?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {}
        other => {
            return Err(Error::numerical(
                "clarabel",
                format!("the damage-map QP ended {other:?}"),
            ));
        }
    }
    // the interior point stays strictly inside the box: snap what is within its tolerance
    Ok(solver.solution.x[..m]
        .iter()
        .map(|v| v.clamp(0.0, upper))
        .collect())
}

/// χ² of the linear fit ‖Ax − b‖².
pub(super) fn linear_chi2(a: &[Vec<f64>], b: &[f64], x: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(row, bi)| (row.iter().zip(x).map(|(p, q)| p * q).sum::<f64>() - bi).powi(2))
        .sum()
}

/// 95 % point of χ² with `n` degrees of freedom: tabulated up to 8, Wilson–Hilferty above
/// (26.30 for n = 16 against the exact 26.296).
pub fn chi2_95(n: usize) -> f64 {
    if (1..=crate::analysis::identify::CHI2_95.len()).contains(&n) {
        return crate::analysis::identify::CHI2_95[n - 1];
    }
    let k = n.max(1) as f64;
    let h = 2.0 / (9.0 * k);
    k * (1.0 - h + 1.644_853_6 * h.sqrt()).powi(3)
}

/// λ at or above which the map is zero: the largest entry of $A^Tb$ over its column's norm (the
/// gradient of the misfit at x = 0 is $-A^Tb$).
pub(super) fn lambda_max(a: &[Vec<f64>], b: &[f64]) -> f64 {
    let m = a.first().map_or(0, Vec::len);
    (0..m)
        .map(|k| {
            let norm = a.iter().map(|row| row[k] * row[k]).sum::<f64>().sqrt();
            let g = a.iter().zip(b).map(|(row, bi)| row[k] * bi).sum::<f64>();
            if norm > 0.0 { g / norm } else { 0.0 }
        })
        .fold(0.0, f64::max)
}

/// The discrepancy-principle λ of one linear model: (λ, x, χ², reached the target).
pub(super) fn discrepancy(
    a: &[Vec<f64>],
    b: &[f64],
    target: f64,
) -> Result<(f64, Vec<f64>, f64, bool)> {
    let m = a.first().map_or(0, Vec::len);
    let top = lambda_max(a, b);
    let zero_chi2 = linear_chi2(a, b, &vec![0.0; m]);
    if zero_chi2 <= target || top == 0.0 {
        return Ok((top, vec![0.0; m], zero_chi2, zero_chi2 <= target));
    }
    let solve = |lambda: f64| -> Result<(Vec<f64>, f64)> {
        let x = nonnegative_l1_least_squares(a, b, lambda, FLEXIBILITY_RATIO_MAX)?;
        let c = linear_chi2(a, b, &x);
        Ok((x, c))
    };
    let (mut lo, mut hi) = ((top * 1e-10).ln(), top.ln());
    let (x_lo, c_lo) = solve(lo.exp())?;
    if c_lo > target {
        return Ok((lo.exp(), x_lo, c_lo, false));
    }
    let mut best = (lo.exp(), x_lo, c_lo);
    // χ²(λ) is nondecreasing: keep the largest λ whose χ² is within the target
    for _ in 0..40 {
        if hi - lo < 1e-3 {
            break;
        }
        let mid = 0.5 * (lo + hi);
        let (x, c) = solve(mid.exp())?;
        if c <= target {
            lo = mid;
            best = (mid.exp(), x, c);
        } else {
            hi = mid;
        }
    }
    Ok((best.0, best.1, best.2, true))
}

/// Deterministic standard normal samples (xorshift64 + Box–Muller).
pub(super) fn normals(seed: u64, count: usize) -> Vec<f64> {
    let mut s = seed.max(1);
    let mut uniform = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        ((s >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    (0..count)
        .map(|_| {
            let (u, v) = (uniform(), uniform());
            (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
        })
        .collect()
}
