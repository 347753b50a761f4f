//! Compliance of a crack as a function of both its depth and its orientation, tabulated once
//! per shaft for fits that move both (identification of partly open cracks): a first-time
//! direct evaluation costs a 2-D quadrature (0.3–0.5 ms), an evaluation here a few µs.
//!
//! The partly open piece of the orientation range, between the kinks $\pi/2 \mp \varphi_c(\alpha)$
//! (see [`super::orientation`]), moves with the depth. In the coordinates
//! $u = \sqrt{\bar\alpha}$ and $s = (\theta - \pi/2 + \varphi_c)/(2\varphi_c) \in [0, 1]$ the
//! compliance is smooth on the whole piece (the kinks sit at $s = 0, 1$ for every depth, and the
//! square root takes out the $\varphi_c \sim \sqrt{2\bar\alpha}$ behaviour of shallow cracks), so a
//! tensor Chebyshev interpolant in $(u, s)$ converges fast; the fully open range is a Chebyshev
//! interpolant in $u$ alone, the closed range is zero, and the second partly open piece is the
//! mirror image of the first ($C_{34}$ changes sign).

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use rayon::prelude::*;

use super::flexibility::{CrackCompliance, FlexibilityOptions, Opening, crack_compliance};
use crate::error::{Error, Result};
use crate::quadrature::chebyshev_points;
use crate::section::ShaftMaterial;

/// Depths covered by default (α/R).
pub const DEFAULT_DEPTH_RANGE: (f64, f64) = (0.02, 0.95);

/// Default resolution (u nodes, s nodes): error < 2e-7 of the open value (tested), 3 280 direct
/// evaluations to build.
pub const DEFAULT_RESOLUTION: (usize, usize) = (40, 80);

/// Compliance against depth and orientation for one shaft.
#[derive(Debug, Clone)]
pub struct DepthOrientationTable {
    /// Chebyshev nodes in u = sqrt(α/R) and their barycentric weights
    u_nodes: Vec<f64>,
    u_weights: Vec<f64>,
    /// nodes in s ∈ [0, 1] on the partly open piece and their weights
    s_nodes: Vec<f64>,
    s_weights: Vec<f64>,
    /// fully open compliance at each u node
    open: Vec<[f64; 5]>,
    /// partly open compliance, `partial[i * s_nodes.len() + j]` at (u_i, s_j)
    partial: Vec<[f64; 5]>,
    depth_range: (f64, f64),
}

/// Barycentric factors t_j = w_j / (x − x_j) and their sum, or the index of a hit node.
fn factors(
    nodes: &[f64],
    weights: &[f64],
    x: f64,
    out: &mut Vec<f64>,
) -> std::result::Result<f64, usize> {
    out.clear();
    let mut sum = 0.0;
    for (j, (&xj, &wj)) in nodes.iter().zip(weights).enumerate() {
        let d = x - xj;
        if d == 0.0 {
            return Err(j);
        }
        let t = wj / d;
        sum += t;
        out.push(t);
    }
    Ok(sum)
}

/// Half-angle under which the crack front is seen from the centre [rad].
fn half_angle(depth_ratio: f64) -> f64 {
    (1.0 - depth_ratio).clamp(-1.0, 1.0).acos()
}

impl DepthOrientationTable {
    /// Tabulate depths in `depth_range` (α/R, within (0, 1)) with `resolution` = (Chebyshev
    /// nodes in u, nodes in s); costs (u nodes) × (s nodes + 1) direct evaluations, on all
    /// cores.
    pub fn new(
        material: &ShaftMaterial,
        radius_m: f64,
        options: &FlexibilityOptions,
        depth_range: (f64, f64),
        resolution: (usize, usize),
    ) -> Result<Self> {
        let (lo, hi) = depth_range;
        if !(lo.is_finite() && hi.is_finite() && 0.0 < lo && lo < hi && hi < 1.0) {
            return Err(Error::invalid(
                "table depth range",
                format!("{lo}..{hi}"),
                "needs 0 < low < high < 1",
            ));
        }
        let (nu, ns) = resolution;
        if !(4..=200).contains(&nu) || !(4..=200).contains(&ns) {
            return Err(Error::invalid(
                "table resolution",
                format!("{nu} × {ns}"),
                "needs 4..=200 points in each direction",
            ));
        }
        let (u_nodes, u_weights) = chebyshev_points(nu, lo.sqrt(), hi.sqrt());
        let (s_nodes, s_weights) = chebyshev_points(ns, 0.0, 1.0);
        let at = |depth: f64, theta: f64| {
            crack_compliance(
                material,
                radius_m,
                depth,
                Opening::Partial {
                    orientation_rad: theta,
                },
                options,
            )
            .map(|c| c.to_array())
        };
        let open = u_nodes
            .par_iter()
            .map(|&u| at(u * u, PI))
            .collect::<Result<Vec<_>>>()?;
        let partial = (0..nu * ns)
            .into_par_iter()
            .map(|k| {
                let depth = u_nodes[k / ns].powi(2);
                let h = half_angle(depth);
                let s = s_nodes[k % ns];
                // the end points are the kinks themselves: closed (s = 0) and fully open (s = 1)
                if s == 0.0 {
                    Ok([0.0; 5])
                } else if s == 1.0 {
                    Ok(open[k / ns])
                } else {
                    at(depth, FRAC_PI_2 - h + 2.0 * h * s)
                }
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Self {
            u_nodes,
            u_weights,
            s_nodes,
            s_weights,
            open,
            partial,
            depth_range,
        })
    }

    /// Depths the table covers (α/R).
    pub fn depth_range(&self) -> (f64, f64) {
        self.depth_range
    }

    /// Crack-frame compliance at depth `depth_ratio` (inside the table's range) and orientation
    /// `orientation_rad` (any real angle).
    pub fn at(&self, depth_ratio: f64, orientation_rad: f64) -> Result<CrackCompliance> {
        let (lo, hi) = self.depth_range;
        if !(depth_ratio >= lo && depth_ratio <= hi) {
            return Err(Error::invalid(
                "depth_ratio",
                depth_ratio,
                format!("outside the table's range [{lo}, {hi}]"),
            ));
        }
        if !orientation_rad.is_finite() {
            return Err(Error::invalid(
                "orientation",
                orientation_rad,
                "must be finite",
            ));
        }
        let t = orientation_rad.rem_euclid(TAU);
        let h = half_angle(depth_ratio);
        let u = depth_ratio.sqrt();
        let mut tu = Vec::with_capacity(self.u_nodes.len());
        let u_sum = factors(&self.u_nodes, &self.u_weights, u, &mut tu);
        // interpolate rows of values (one per u node) at u
        let in_u = |row: &dyn Fn(usize) -> [f64; 5]| -> [f64; 5] {
            match u_sum {
                Err(i) => row(i),
                Ok(sum) => {
                    let mut acc = [0.0; 5];
                    for (i, ti) in tu.iter().enumerate() {
                        let v = row(i);
                        for k in 0..5 {
                            acc[k] += ti * v[k];
                        }
                    }
                    acc.map(|a| a / sum)
                }
            }
        };
        if t <= FRAC_PI_2 - h || t >= 1.5 * PI + h {
            return Ok(CrackCompliance::default());
        }
        if (FRAC_PI_2 + h..=1.5 * PI - h).contains(&t) {
            return Ok(CrackCompliance::from_array(in_u(&|i| self.open[i])));
        }
        let (theta, mirrored) = if t < FRAC_PI_2 + h {
            (t, false)
        } else {
            (TAU - t, true)
        };
        let s = ((theta - (FRAC_PI_2 - h)) / (2.0 * h)).clamp(0.0, 1.0);
        let ns = self.s_nodes.len();
        let mut ts = Vec::with_capacity(ns);
        let s_sum = factors(&self.s_nodes, &self.s_weights, s, &mut ts);
        let in_s = |i: usize| -> [f64; 5] {
            let row = &self.partial[i * ns..(i + 1) * ns];
            match s_sum {
                Err(j) => row[j],
                Ok(sum) => {
                    let mut acc = [0.0; 5];
                    for (tj, v) in ts.iter().zip(row) {
                        for k in 0..5 {
                            acc[k] += tj * v[k];
                        }
                    }
                    acc.map(|a| a / sum)
                }
            }
        };
        let mut c = CrackCompliance::from_array(in_u(&in_s));
        if mirrored {
            c.c34 = -c.c34;
        }
        Ok(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::crack::test_support::graded;

    /// Against the direct quadrature at depths and angles off the nodes, all round; the error
    /// relative to the fully open value of each component at that depth. Measured (worst of
    /// 333 points): 24 × 48 nodes 4.3e-4 (at α/R = 0.07, u-limited), 40 × 64 7.3e-7 (at 0.93,
    /// s-limited), 40 × 80 1.8e-7, 48 × 96 1.0e-8.
    #[test]
    fn table_matches_direct_quadrature() {
        let m = graded();
        let o = FlexibilityOptions::default();
        let table =
            DepthOrientationTable::new(&m, 0.05, &o, DEFAULT_DEPTH_RANGE, DEFAULT_RESOLUTION)
                .unwrap();
        let mut worst: f64 = 0.0;
        for (i, depth) in [0.07, 0.13, 0.27, 0.41, 0.58, 0.66, 0.79, 0.87, 0.93]
            .iter()
            .enumerate()
        {
            let open = crack_compliance(&m, 0.05, *depth, Opening::Full, &o)
                .unwrap()
                .to_array();
            let scale = [open[0], open[1], open[2], open[4], open[4]];
            for k in 0..37 {
                let theta = TAU * (k as f64 + 0.31 + 0.1 * i as f64) / 37.0;
                let direct = crack_compliance(
                    &m,
                    0.05,
                    *depth,
                    Opening::Partial {
                        orientation_rad: theta,
                    },
                    &o,
                )
                .unwrap()
                .to_array();
                let t = table.at(*depth, theta).unwrap().to_array();
                for c in 0..5 {
                    worst = worst.max((t[c] - direct[c]).abs() / scale[c]);
                }
            }
        }
        eprintln!("worst relative error {worst:e}");
        assert!(worst < 1e-6, "{worst:e}");
        assert!(table.at(0.99, 1.0).is_err());
    }
}
