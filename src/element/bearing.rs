//! Linear bearing or seal: full 2×2 stiffness, damping and added-mass coefficients on the
//! node's translations $(v, w)$, stiffness and damping either constant or tabulated against
//! spin speed.
//!
//! Between table speeds the coefficients follow the curve ROSS uses, so that the same file
//! gives the same rotor in both tools: linear through two points, the parabola through three,
//! and from four points on a cubic spline through the points with not-a-knot ends (what
//! FITPACK's interpolating spline is; ROSS's `UnivariateSpline` with its smoothing factor
//! passes through the points to round-off for coefficients of realistic size). At a table speed
//! the value is the tabulated one. Outside the table the end pieces are extrapolated, as ROSS
//! does, and [`Bearing::outside_table`] lets every analysis warn about it.
//!
//! A seal is the same element (ROSS's `SealElement`): coefficients between the shaft and a
//! rigid casing.

use nalgebra::Matrix2;

use crate::error::Result;
use crate::linalg::small_dense::solve_in_place;

/// Eight bearing coefficients at one speed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BearingCoefficients {
    /// Stiffness $[k_{vv}, k_{vw}; k_{wv}, k_{ww}]$ \[N/m\].
    pub stiffness_n_m: Matrix2<f64>,
    /// Damping $[c_{vv}, c_{vw}; c_{wv}, c_{ww}]$ [N s/m].
    pub damping_ns_m: Matrix2<f64>,
}

/// A bearing: one set of coefficients, or a table of coefficients against speed.
#[derive(Debug, Clone, PartialEq)]
pub struct Bearing {
    /// Speeds of the table \[rad/s\], strictly increasing; empty for constant coefficients.
    pub speeds_rad_s: Vec<f64>,
    /// Coefficients, one per table speed (exactly one if the table is empty).
    pub coefficients: Vec<BearingCoefficients>,
    /// Added mass $[m_{vv}, m_{vw}; m_{wv}, m_{ww}]$ \[kg\] when it does not depend on speed.
    pub mass_kg: Matrix2<f64>,
    /// Added mass at each table speed \[kg\] when it does (empty: `mass_kg` holds).
    pub mass_table_kg: Vec<Matrix2<f64>>,
}

impl Bearing {
    /// Speed-independent bearing without added mass.
    pub fn constant(c: BearingCoefficients) -> Self {
        Self {
            speeds_rad_s: Vec::new(),
            coefficients: vec![c],
            mass_kg: Matrix2::zeros(),
            mass_table_kg: Vec::new(),
        }
    }

    /// Whether the added mass changes with speed.
    pub fn has_speed_dependent_mass(&self) -> bool {
        !self.mass_table_kg.is_empty()
    }

    /// Added mass at `speed_rad_s` \[kg\], interpolated like the other coefficients.
    pub fn mass_at(&self, speed_rad_s: f64) -> Matrix2<f64> {
        let s = &self.speeds_rad_s;
        if self.mass_table_kg.is_empty() || s.len() <= 1 {
            return self.mass_table_kg.first().copied().unwrap_or(self.mass_kg);
        }
        if let Some(i) = s.iter().position(|&v| v == speed_rad_s) {
            return self.mass_table_kg[i];
        }
        weights(s, speed_rad_s)
            .iter()
            .zip(&self.mass_table_kg)
            .fold(Matrix2::zeros(), |acc, (w, m)| acc + m * *w)
    }

    /// True when `speed_rad_s` lies outside a coefficient table (beyond a rounding-level
    /// tolerance): the coefficients there are extrapolated.
    pub fn outside_table(&self, speed_rad_s: f64) -> bool {
        let s = &self.speeds_rad_s;
        if s.len() < 2 {
            return false;
        }
        let (lo, hi) = (s[0], s[s.len() - 1]);
        let tol = 1e-9 * hi.abs().max(1.0);
        speed_rad_s < lo - tol || speed_rad_s > hi + tol
    }

    /// Coefficients at spin speed `speed_rad_s` (interpolated in a table, extrapolated outside
    /// it; see the module notes).
    pub fn at(&self, speed_rad_s: f64) -> Result<BearingCoefficients> {
        crate::physical_ranges::speed("speed", speed_rad_s)?;
        let s = &self.speeds_rad_s;
        if s.len() <= 1 {
            return Ok(self.coefficients[0]);
        }
        // exact at the table points (the weights are 1 and 0 there only up to rounding)
        if let Some(i) = s.iter().position(|&v| v == speed_rad_s) {
            return Ok(self.coefficients[i]);
        }
        // every coefficient is interpolated the same way: one weight per table point
        let w = weights(s, speed_rad_s);
        let mut out = BearingCoefficients::default();
        for (c, wi) in self.coefficients.iter().zip(&w) {
            out.stiffness_n_m += c.stiffness_n_m * *wi;
            out.damping_ns_m += c.damping_ns_m * *wi;
        }
        // the curve through the table can leave the physical range although every table
        // value is inside it (table speeds 1e-12 rpm apart bend a parabola to 1e23 N/m);
        // a ramp calls this every step, so the message is built only when a value is out
        let out_of_range =
            |m: &Matrix2<f64>, max: f64| m.iter().any(|v| !(v.is_finite() && v.abs() <= max));
        if !out_of_range(
            &out.stiffness_n_m,
            crate::physical_ranges::MAX_BEARING_STIFFNESS_N_M,
        ) && !out_of_range(
            &out.damping_ns_m,
            crate::physical_ranges::MAX_BEARING_DAMPING_N_S_M,
        ) {
            return Ok(out);
        }
        let rpm = crate::units::readable(speed_rad_s * 30.0 / std::f64::consts::PI);
        let bounds = [
            (
                "stiffness",
                out.stiffness_n_m,
                crate::physical_ranges::MAX_BEARING_STIFFNESS_N_M,
                "N/m",
            ),
            (
                "damping",
                out.damping_ns_m,
                crate::physical_ranges::MAX_BEARING_DAMPING_N_S_M,
                "N s/m",
            ),
        ];
        for (name, m, max, unit) in bounds {
            for v in m.iter() {
                crate::physical_ranges::magnitude_at_most(
                    format!(
                        "bearing {name} interpolated at {rpm} rpm (the curve through its speed \
                         table)"
                    ),
                    *v,
                    max,
                    unit,
                )?;
            }
        }
        Ok(out)
    }
}

/// Weights $w_i(x)$ with $f(x) = \sum_i w_i f_i$ for the interpolant through the points
/// $(s_i, f_i)$: linear (2 points), quadratic (3) or the not-a-knot cubic spline (≥ 4), which is
/// linear in the data.
fn weights(s: &[f64], x: f64) -> Vec<f64> {
    let n = s.len();
    match n {
        2 => {
            let t = (x - s[0]) / (s[1] - s[0]);
            vec![1.0 - t, t]
        }
        3 => (0..3)
            .map(|i| {
                (0..3)
                    .filter(|&j| j != i)
                    .map(|j| (x - s[j]) / (s[i] - s[j]))
                    .product()
            })
            .collect(),
        _ => not_a_knot_weights(s, x),
    }
}

/// Weights at `x` of the cubic spline through the points `s` (n ≥ 4) with not-a-knot end
/// conditions; outside the data the end cubics continue. The spline is linear in the data, so
/// the second derivatives for all n unit data sets come from one elimination with n
/// right-hand sides.
fn not_a_knot_weights(s: &[f64], x: f64) -> Vec<f64> {
    let n = s.len();
    let h: Vec<f64> = s.windows(2).map(|w| w[1] - w[0]).collect();
    // unknown second derivatives M_0 … M_{n-1}; interior rows
    // h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (Δ_i − Δ_{i-1}),
    // and for the data e_j the right-hand side of row i is 6 (Δ_i − Δ_{i-1}) of e_j
    // row-major n × n matrix and n right-hand sides (row i, column j: data e_j)
    let mut a = vec![0.0; n * n];
    let mut m = vec![0.0; n * n];
    for i in 1..n - 1 {
        a[i * n + i - 1] = h[i - 1];
        a[i * n + i] = 2.0 * (h[i - 1] + h[i]);
        a[i * n + i + 1] = h[i];
        m[i * n + i - 1] = 6.0 / h[i - 1];
        m[i * n + i] = -6.0 / h[i - 1] - 6.0 / h[i];
        m[i * n + i + 1] = 6.0 / h[i];
    }
    // not-a-knot: the third derivative is continuous at s_1 and s_{n-2}
    a[0] = h[1];
    a[1] = -(h[0] + h[1]);
    a[2] = h[0];
    a[(n - 1) * n + n - 3] = h[n - 2];
    a[(n - 1) * n + n - 2] = -(h[n - 3] + h[n - 2]);
    a[(n - 1) * n + n - 1] = h[n - 3];
    // the table's speeds are strictly increasing (checked when the bearing is made), which
    // makes this system non-singular; should it fail all the same, the weights are NaN, which
    // every factorisation downstream refuses as a non-finite entry
    if solve_in_place(&mut a, &mut m, n, "bearing table spline").is_err() {
        return vec![f64::NAN; n];
    }
    let i = s[1..n - 1].partition_point(|&v| v <= x).min(n - 2);
    let (hi, t0, t1) = (h[i], x - s[i], s[i + 1] - x);
    (0..n)
        .map(|j| {
            let (fi, fi1) = (f64::from(u8::from(j == i)), f64::from(u8::from(j == i + 1)));
            let (mi, mi1) = (m[i * n + j], m[(i + 1) * n + j]);
            mi * t1.powi(3) / (6.0 * hi)
                + mi1 * t0.powi(3) / (6.0 * hi)
                + (fi / hi - mi * hi / 6.0) * t1
                + (fi1 / hi - mi1 * hi / 6.0) * t0
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(speeds: &[f64], k: impl Fn(f64) -> f64) -> Bearing {
        Bearing {
            speeds_rad_s: speeds.to_vec(),
            coefficients: speeds
                .iter()
                .map(|&s| BearingCoefficients {
                    stiffness_n_m: Matrix2::new(k(s), 0.0, 0.0, k(s)),
                    damping_ns_m: Matrix2::zeros(),
                })
                .collect(),
            mass_kg: Matrix2::zeros(),
            mass_table_kg: Vec::new(),
        }
    }

    #[test]
    fn exact_at_the_table_points_and_exact_for_cubics() {
        let cubic = |s: f64| 1e7 + 3e4 * s - 20.0 * s * s + 0.01 * s.powi(3);
        let speeds = [100.0, 250.0, 300.0, 500.0, 700.0, 1000.0];
        let b = table(&speeds, cubic);
        for &s in &speeds {
            assert_eq!(b.at(s).unwrap().stiffness_n_m[(0, 0)], cubic(s));
        }
        // a not-a-knot spline reproduces a cubic everywhere, extrapolation included
        for x in [0.0, 120.0, 433.3, 999.0, 1300.0] {
            let got = b.at(x).unwrap().stiffness_n_m[(0, 0)];
            assert!((got - cubic(x)).abs() < 1e-7 * cubic(x).abs(), "{x}: {got}");
        }
        assert!(b.outside_table(1300.0) && b.outside_table(0.0) && !b.outside_table(433.3));
    }

    #[test]
    fn two_and_three_points_are_linear_and_quadratic() {
        let lin = table(&[0.0, 100.0], |s| 1e6 + 10.0 * s);
        assert!((lin.at(30.0).unwrap().stiffness_n_m[(0, 0)] - 1.0003e6).abs() < 1e-6);
        let quad = table(&[0.0, 100.0, 300.0], |s| 1e6 + 10.0 * s + 0.5 * s * s);
        let x = 170.0;
        let want = 1e6 + 10.0 * x + 0.5 * x * x;
        assert!((quad.at(x).unwrap().stiffness_n_m[(0, 0)] - want).abs() < 1e-6 * want);
    }
}
