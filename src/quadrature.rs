//! Numerical quadrature: Gauss–Legendre rules and adaptive Gauss–Kronrod (7/15) integration.
//!
//! The graded section integrals have integrable endpoint singularities in their derivatives
//! (for example $(1-r/R)^k$ with $k<1$), so fixed rules converge slowly; the adaptive rule
//! bisects until the Kronrod error estimate meets the tolerance.

use crate::error::{Error, Result};

/// Nodes and weights of the `n`-point Gauss–Legendre rule on $[-1, 1]$ (Newton iteration on $P_n$).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut nodes = vec![0.0; n];
    let mut weights = vec![0.0; n];
    let nf = n as f64;
    for i in 0..n.div_ceil(2) {
        // Tricomi's initial guess for the i-th root, refined by Newton's method.
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (nf + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (p, d) = legendre_and_derivative(n, x);
            dp = d;
            let dx = p / d;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        let (_, d) = legendre_and_derivative(n, x);
        dp = if d.is_finite() { d } else { dp };
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        nodes[i] = -x;
        nodes[n - 1 - i] = x;
        weights[i] = w;
        weights[n - 1 - i] = w;
    }
    (nodes, weights)
}

fn legendre_and_derivative(n: usize, x: f64) -> (f64, f64) {
    let mut p0 = 1.0;
    let mut p1 = x;
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 2..=n {
        let kf = k as f64;
        let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
        p0 = p1;
        p1 = p2;
    }
    let d = n as f64 * (x * p1 - p0) / (x * x - 1.0);
    (p1, d)
}

/// Nodes and weights of a quadrature rule.
pub type Rule = (Vec<f64>, Vec<f64>);

/// Gauss–Legendre rule of `n` points, computed once per `n` and shared.
pub fn gauss_legendre_cached(n: usize) -> std::sync::Arc<Rule> {
    use std::collections::HashMap;
    use std::sync::{Arc, Mutex, OnceLock};
    static RULES: OnceLock<Mutex<HashMap<usize, Arc<Rule>>>> = OnceLock::new();
    let rules = RULES.get_or_init(|| Mutex::new(HashMap::new()));
    // a poisoned lock only means another thread panicked while inserting; the map is still valid
    let mut map = rules.lock().unwrap_or_else(|e| e.into_inner());
    map.entry(n)
        .or_insert_with(|| Arc::new(gauss_legendre(n)))
        .clone()
}

// Gauss–Kronrod 7/15 abscissae and weights (Piessens et al., QUADPACK).
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

fn kronrod_15(f: &impl Fn(f64) -> f64, a: f64, b: f64) -> (f64, f64) {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let fc = f(c);
    let mut kron = WGK[7] * fc;
    let mut gauss = WG[3] * fc;
    for j in 0..7 {
        let dx = h * XGK[j];
        let s = f(c - dx) + f(c + dx);
        kron += WGK[j] * s;
        if j % 2 == 1 {
            gauss += WG[j / 2] * s;
        }
    }
    (kron * h, ((kron - gauss) * h).abs())
}

/// Adaptive Gauss–Kronrod integration of `f` over `[a, b]`.
///
/// Stops when the summed error estimate is below `max(abs_tol, rel_tol·|I|)`. Fails with
/// [`Error::Numerical`] if 2000 subintervals do not reach the tolerance, rather than returning an
/// unconverged value.
pub fn integrate_adaptive(
    f: impl Fn(f64) -> f64,
    a: f64,
    b: f64,
    rel_tol: f64,
    abs_tol: f64,
) -> Result<f64> {
    if a == b {
        return Ok(0.0);
    }
    let (v, e) = kronrod_15(&f, a, b);
    let mut intervals = vec![(a, b, v, e)];
    for _ in 0..2000 {
        let total: f64 = intervals.iter().map(|s| s.2).sum();
        let err: f64 = intervals.iter().map(|s| s.3).sum();
        if !total.is_finite() {
            return Err(Error::numerical(
                "integrate_adaptive",
                "integrand is not finite",
            ));
        }
        if err <= abs_tol.max(rel_tol * total.abs()) {
            return Ok(total);
        }
        // Bisect the interval with the largest error estimate.
        let (worst, _) = intervals
            .iter()
            .enumerate()
            .max_by(|x, y| x.1.3.total_cmp(&y.1.3))
            .expect("interval list is never empty");
        let (lo, hi, _, _) = intervals.swap_remove(worst);
        let mid = 0.5 * (lo + hi);
        let (v1, e1) = kronrod_15(&f, lo, mid);
        let (v2, e2) = kronrod_15(&f, mid, hi);
        intervals.push((lo, mid, v1, e1));
        intervals.push((mid, hi, v2, e2));
    }
    Err(Error::numerical(
        "integrate_adaptive",
        format!("tolerance {rel_tol:e} not reached on [{a}, {b}] with 2000 subintervals"),
    ))
}

/// Chebyshev points of the second kind on `[a, b]` (`n ≥ 2`, ascending) and their barycentric
/// weights (Berrut & Trefethen 2004, Eq. 5.4): the interpolation nodes of [`barycentric`].
pub fn chebyshev_points(n: usize, a: f64, b: f64) -> (Vec<f64>, Vec<f64>) {
    let nodes = (0..n)
        .map(|j| {
            a + (b - a) * 0.5 * (1.0 - (std::f64::consts::PI * j as f64 / (n - 1) as f64).cos())
        })
        .collect();
    let weights = (0..n)
        .map(|j| {
            let w = if j % 2 == 0 { 1.0 } else { -1.0 };
            if j == 0 || j == n - 1 { 0.5 * w } else { w }
        })
        .collect();
    (nodes, weights)
}

/// Barycentric polynomial interpolation of vector values `values[j]` given at `nodes[j]` with
/// weights `weights[j]` (from [`chebyshev_points`]), evaluated at `x`.
pub fn barycentric<const K: usize>(
    nodes: &[f64],
    weights: &[f64],
    values: &[[f64; K]],
    x: f64,
) -> [f64; K] {
    let mut num = [0.0; K];
    let mut den = 0.0;
    for ((&xj, &wj), v) in nodes.iter().zip(weights).zip(values) {
        let d = x - xj;
        if d == 0.0 {
            return *v;
        }
        let t = wj / d;
        den += t;
        for k in 0..K {
            num[k] += t * v[k];
        }
    }
    num.map(|v| v / den)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        for n in [1, 2, 5, 20, 40] {
            let (x, w) = gauss_legendre(n);
            let wsum: f64 = w.iter().sum();
            assert!((wsum - 2.0).abs() < 1e-13, "n = {n}: weights sum {wsum}");
            // degree 2n-1 is integrated exactly: ∫ x^(2n-2) dx over [-1,1] = 2/(2n-1)
            let p = 2 * n - 2;
            let s: f64 = x
                .iter()
                .zip(&w)
                .map(|(xi, wi)| wi * xi.powi(p as i32))
                .sum();
            assert!((s - 2.0 / (p as f64 + 1.0)).abs() < 1e-13, "n = {n}: {s}");
        }
    }

    #[test]
    fn adaptive_handles_endpoint_singular_derivative() {
        // ∫_0^1 (1-x)^0.3 x dx = B(2, 1.3) = 1/(1.3·2.3)
        let v = integrate_adaptive(|x: f64| (1.0 - x).powf(0.3) * x, 0.0, 1.0, 1e-13, 0.0).unwrap();
        let exact = 1.0 / (1.3 * 2.3);
        assert!((v - exact).abs() < 1e-12 * exact, "{v} vs {exact}");
    }
}
