//! Tabulated compliance of a fully open crack over the depth for one material, for loops that
//! evaluate it many times (identification, sweeps). Only the fully open crack is tabulated: the
//! partly open compliance has kinks in the depth where the closure line meets the crack front,
//! which polynomial interpolation does not resolve (2e-4 error with 48 points); it is computed
//! directly.
//!
//! The compliance grows like $\bar\alpha^{5/2}$ for shallow cracks, so the table interpolates
//! $C(\bar\alpha)/\bar\alpha^2$ in $u = \sqrt{\bar\alpha}$ (smooth in $u$) on Chebyshev points of
//! $u \in [0, 1]$ with the barycentric formula. The interpolation error is tested against the
//! direct quadrature.

use super::flexibility::{CrackCompliance, FlexibilityOptions, Opening, crack_compliance};
use crate::error::{Error, Result};
use crate::quadrature::{barycentric, chebyshev_points};
use crate::section::ShaftMaterial;

/// Compliance of a fully open crack in one material, tabulated over α/R ∈ [0, 1].
#[derive(Debug, Clone)]
pub struct ComplianceTable {
    nodes: Vec<f64>,
    weights: Vec<f64>,
    /// C/α² at the nodes, per component (c11, c22, c33, c34, c44)
    values: Vec<[f64; 5]>,
}

impl ComplianceTable {
    /// Tabulate with `points` Chebyshev points (48 give a relative error below 1e-6).
    pub fn open(
        material: &ShaftMaterial,
        radius_m: f64,
        options: &FlexibilityOptions,
        points: usize,
    ) -> Result<Self> {
        let opening = Opening::Full;
        if !(4..=200).contains(&points) {
            return Err(Error::invalid("table points", points, "must be in 4..=200"));
        }
        // Chebyshev points of the second kind on u ∈ [0, 1], with barycentric weights
        let (nodes, weights) = chebyshev_points(points, 0.0, 1.0);
        let values = nodes
            .iter()
            .map(|&u| {
                // at u = 0 the ratio C/α² → 0 (C ~ α^{5/2})
                let alpha = (u * u).max(1e-12);
                let c = crack_compliance(material, radius_m, alpha, opening, options)?;
                let s = 1.0 / (alpha * alpha);
                Ok([c.c11 * s, c.c22 * s, c.c33 * s, c.c34 * s, c.c44 * s])
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Self {
            nodes,
            weights,
            values,
        })
    }

    /// Interpolated compliance at depth ratio `depth_ratio` ∈ [0, 1].
    pub fn at(&self, depth_ratio: f64) -> Result<CrackCompliance> {
        if !(depth_ratio.is_finite() && (0.0..=1.0).contains(&depth_ratio)) {
            return Err(Error::invalid(
                "depth_ratio",
                depth_ratio,
                "α/R must lie in [0, 1]",
            ));
        }
        if depth_ratio == 0.0 {
            return Ok(CrackCompliance::default());
        }
        let v = barycentric(&self.nodes, &self.weights, &self.values, depth_ratio.sqrt());
        let a2 = depth_ratio * depth_ratio;
        let f = |k: usize| v[k] * a2;
        Ok(CrackCompliance {
            c11: f(0),
            c22: f(1),
            c33: f(2),
            c34: f(3),
            c44: f(4),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_error_is_small() {
        let m = crate::crack::test_support::graded();
        let o = FlexibilityOptions::default();
        {
            let opening = Opening::Full;
            let table = ComplianceTable::open(&m, 0.05, &o, 48).unwrap();
            let mut worst: f64 = 0.0;
            for i in 1..60 {
                let a = i as f64 / 60.0;
                let exact = crack_compliance(&m, 0.05, a, opening, &o).unwrap();
                let t = table.at(a).unwrap();
                for (x, y) in [
                    (t.c11, exact.c11),
                    (t.c22, exact.c22),
                    (t.c33, exact.c33),
                    (t.c44, exact.c44),
                ] {
                    worst = worst.max((x - y).abs() / y.abs());
                }
            }
            assert!(
                worst < 1e-6,
                "{opening:?}: worst relative interpolation error {worst:e}"
            );
        }
    }
}
