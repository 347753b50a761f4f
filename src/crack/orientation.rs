//! Compliance of a partly open crack as a function of its orientation θ, tabulated once per
//! crack for loops that evaluate it at every time step (breathing in the time domain) or at every
//! iterate (identification).
//!
//! With the closure line on the neutral axis $Y = 0$ (see [`super::flexibility`]) and
//! $\varphi_c = \arccos(1 - \bar\alpha)$ the half-angle under which the crack front is seen from the
//! centre, the open part of the face changes its shape only where the closure line passes through
//! an end of the crack front, at $\theta = \pi/2 \mp \varphi_c$ and $3\pi/2 \pm \varphi_c$. Between
//! these four kinks the compliance is smooth in θ:
//!
//! | θ | state |
//! |---|---|
//! | $[0, \pi/2 - \varphi_c]$ and $[3\pi/2 + \varphi_c, 2\pi)$ | closed: zero compliance |
//! | $(\pi/2 - \varphi_c, \pi/2 + \varphi_c)$ | partly open: Chebyshev interpolant |
//! | $[\pi/2 + \varphi_c, 3\pi/2 - \varphi_c]$ | fully open: constant |
//! | $(3\pi/2 - \varphi_c, 3\pi/2 + \varphi_c)$ | partly open: mirror image of the first piece |
//!
//! The mirror image follows from the reflection $\bar x \to -\bar x$ of the strip coordinate,
//! which maps θ to −θ: every compliance is even in $\bar x$ except the moment coupling $C_{34}$,
//! which changes sign. Interpolating on each smooth piece, with the kinks as end points, is what
//! makes a modest number of points accurate to 1e-7 (tested against the direct quadrature).

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use super::flexibility::{CrackCompliance, FlexibilityOptions, Opening, crack_compliance_tube};
use crate::error::{Error, Result};
use crate::quadrature::{barycentric, chebyshev_points};
use crate::section::ShaftMaterial;

/// Sub-intervals of the partly open piece and Chebyshev points in each, for a crack of depth
/// `depth_ratio`: deeper cracks have a wider piece and need more points (tested: error < 1e-7 of
/// the open value up to α/R = 0.95). Measured on the graded k = 0.5 shaft at α/R = 0.8, one
/// interval: 28 points 1.3e-5, 40 points 1.0e-6, 60 points 2.9e-8, 72 points 3.0e-9; four equal
/// sub-intervals of 21 points: 8.3e-7, worse than one of 91 (the compliance varies fastest near
/// the kinks, where equal sub-intervals add no resolution), so one interval it is.
pub fn default_resolution(depth_ratio: f64) -> (usize, usize) {
    (
        1,
        24 + (84.0 * depth_ratio.clamp(0.0, 1.0)).round() as usize,
    )
}

/// Compliance of one crack (given depth) against its orientation.
#[derive(Debug, Clone)]
pub struct OrientationTable {
    /// Half-angle $\varphi_c$ [rad].
    half_angle_rad: f64,
    open: CrackCompliance,
    /// equal sub-intervals of the first partly open piece
    segments: Vec<Segment>,
}

/// One sub-interval: Chebyshev nodes, barycentric weights and the compliance there.
#[derive(Debug, Clone)]
struct Segment {
    hi: f64,
    nodes: Vec<f64>,
    weights: Vec<f64>,
    /// crack-frame compliance (c11, c22, c33, c34, c44) at the nodes
    values: Vec<[f64; 5]>,
}

impl OrientationTable {
    /// Tabulate the crack of depth `depth_ratio` (α/R ∈ [0, 1]) on the partly open piece cut
    /// into `resolution.0` equal sub-intervals of `resolution.1` Chebyshev points each (costs
    /// about their product of direct compliance evaluations).
    pub fn new(
        material: &ShaftMaterial,
        radius_m: f64,
        depth_ratio: f64,
        options: &FlexibilityOptions,
        resolution: (usize, usize),
    ) -> Result<Self> {
        Self::for_tube(material, radius_m, 0.0, depth_ratio, options, resolution)
    }

    /// [`OrientationTable::for_tube`] with a memo of the tables made so far (keyed by every
    /// input's bits, at most 256 kept): an identification builds the same crack's table again
    /// for every position and orientation it tries at one depth.
    pub fn for_tube_cached(
        material: &ShaftMaterial,
        radius_m: f64,
        bore_ratio: f64,
        depth_ratio: f64,
        options: &FlexibilityOptions,
        resolution: (usize, usize),
    ) -> Result<Self> {
        use std::collections::HashMap;
        use std::sync::{Mutex, OnceLock};
        type Key = [u64; 16];
        static MEMO: OnceLock<Mutex<HashMap<Key, OrientationTable>>> = OnceLock::new();
        let m = material.profile().key_bits();
        let plane = match options.plane {
            crate::crack::flexibility::PlaneCondition::Stress => 0u64,
            crate::crack::flexibility::PlaneCondition::Strain => 1,
        };
        let key: Key = [
            m[0],
            m[1],
            m[2],
            m[3],
            m[4],
            m[5],
            m[6],
            m[7],
            radius_m.to_bits(),
            bore_ratio.to_bits(),
            depth_ratio.to_bits(),
            plane,
            options.shear_factor.to_bits(),
            options.compliance_scale.to_bits(),
            options.quadrature_points as u64,
            ((resolution.0 as u64) << 32) | resolution.1 as u64,
        ];
        let memo = MEMO.get_or_init(|| Mutex::new(HashMap::new()));
        if let Some(t) = memo.lock().unwrap_or_else(|e| e.into_inner()).get(&key) {
            return Ok(t.clone());
        }
        let table = Self::for_tube(
            material,
            radius_m,
            bore_ratio,
            depth_ratio,
            options,
            resolution,
        )?;
        let mut map = memo.lock().unwrap_or_else(|e| e.into_inner());
        if map.len() >= 256 {
            map.clear();
        }
        map.insert(key, table.clone());
        Ok(table)
    }

    /// As [`OrientationTable::new`] for a crack in a tube of bore ratio `bore_ratio` = r_i/R
    /// (the crack face, and so the kinks of the opening, are those of the solid section).
    pub fn for_tube(
        material: &ShaftMaterial,
        radius_m: f64,
        bore_ratio: f64,
        depth_ratio: f64,
        options: &FlexibilityOptions,
        resolution: (usize, usize),
    ) -> Result<Self> {
        let (count, points) = resolution;
        if !(4..=200).contains(&points) || !(1..=64).contains(&count) {
            return Err(Error::invalid(
                "table resolution",
                format!("{count} × {points}"),
                "needs 1..=64 sub-intervals of 4..=200 points",
            ));
        }
        let at = |theta: f64| {
            crack_compliance_tube(
                material,
                radius_m,
                bore_ratio,
                depth_ratio,
                Opening::Partial {
                    orientation_rad: theta,
                },
                options,
            )
        };
        let open = at(PI)?;
        let half_angle_rad = (1.0 - depth_ratio).clamp(-1.0, 1.0).acos();
        let (lo, width) = (
            FRAC_PI_2 - half_angle_rad,
            2.0 * half_angle_rad / count as f64,
        );
        let segments = (0..count)
            .map(|i| {
                let (a, b) = (lo + i as f64 * width, lo + (i + 1) as f64 * width);
                let (nodes, weights) = chebyshev_points(points, a, b);
                let values = if half_angle_rad > 0.0 {
                    nodes
                        .iter()
                        .map(|&t| at(t).map(|c| c.to_array()))
                        .collect::<Result<Vec<_>>>()?
                } else {
                    vec![[0.0; 5]; points]
                };
                Ok(Segment {
                    hi: b,
                    nodes,
                    weights,
                    values,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Self {
            half_angle_rad,
            open,
            segments,
        })
    }

    /// Interpolated compliance at θ inside the first partly open piece.
    fn interpolate(&self, t: f64) -> [f64; 5] {
        let seg = self
            .segments
            .iter()
            .find(|s| t <= s.hi)
            .unwrap_or_else(|| self.segments.last().expect("at least one segment"));
        barycentric(&seg.nodes, &seg.weights, &seg.values, t)
    }

    /// Fully open compliance (crack frame).
    pub fn open(&self) -> CrackCompliance {
        self.open
    }

    /// Crack-frame compliance at orientation `orientation_rad` (any real angle).
    pub fn at(&self, orientation_rad: f64) -> CrackCompliance {
        let t = orientation_rad.rem_euclid(TAU);
        let h = self.half_angle_rad;
        if t <= FRAC_PI_2 - h || t >= 1.5 * PI + h {
            CrackCompliance::default()
        } else if t < FRAC_PI_2 + h {
            CrackCompliance::from_array(self.interpolate(t))
        } else if t <= 1.5 * PI - h {
            self.open
        } else {
            let mut c = CrackCompliance::from_array(self.interpolate(TAU - t));
            c.c34 = -c.c34;
            c
        }
    }

    /// Opening fraction in [0, 1]: the mode-I (opening-moment) compliance relative to the fully
    /// open crack; 0 for a crack of zero depth.
    pub fn opening(&self, orientation_rad: f64) -> f64 {
        if self.open.c44 > 0.0 {
            (self.at(orientation_rad).c44 / self.open.c44).clamp(0.0, 1.0)
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::crack::flexibility::crack_compliance;
    use crate::crack::test_support::graded;

    /// The table against the direct quadrature at angles all round, for shallow to deep cracks;
    /// the error is measured relative to the fully open value of each component.
    #[test]
    fn table_matches_direct_quadrature_all_round() {
        let m = graded();
        let o = FlexibilityOptions {
            quadrature_points: 16,
            ..FlexibilityOptions::default()
        };
        for depth in [0.1, 0.45, 0.8, 0.95] {
            let table =
                OrientationTable::new(&m, 0.05, depth, &o, default_resolution(depth)).unwrap();
            let open = table.open().to_array();
            let scale = [open[0], open[1], open[2], open[4], open[4]];
            let mut worst: f64 = 0.0;
            for i in 0..181 {
                let theta = -PI + TAU * (i as f64 + 0.37) / 181.0;
                let direct = crack_compliance(
                    &m,
                    0.05,
                    depth,
                    Opening::Partial {
                        orientation_rad: theta,
                    },
                    &o,
                )
                .unwrap();
                let t = table.at(theta).to_array();
                for (k, d) in direct.to_array().iter().enumerate() {
                    worst = worst.max((t[k] - d).abs() / scale[k]);
                }
            }
            assert!(worst < 1e-7, "α/R = {depth}: worst error {worst:e}");
        }
    }

    #[test]
    fn closed_open_and_opening_fraction() {
        let table = OrientationTable::new(
            &graded(),
            0.05,
            0.5,
            &FlexibilityOptions::default(),
            default_resolution(0.5),
        )
        .unwrap();
        assert_eq!(table.at(0.0), CrackCompliance::default());
        assert_eq!(table.opening(0.1), 0.0);
        assert_eq!(table.opening(PI), 1.0);
        assert_eq!(table.at(3.0 * PI), table.open());
        let half = table.opening(FRAC_PI_2);
        assert!(half > 0.05 && half < 0.95, "{half}");
        // symmetric opening: θ and −θ open equally, the coupling changes sign
        let (a, b) = (table.at(1.4), table.at(-1.4));
        assert!((a.c44 - b.c44).abs() <= 1e-12 * a.c44.abs());
        assert!((a.c34 + b.c34).abs() <= 1e-12 * a.c34.abs());
    }
}
