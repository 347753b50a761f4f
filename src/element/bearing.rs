//! Linear bearing: full 2×2 stiffness and damping on the node's translations $(v, w)$, either
//! constant or tabulated against spin speed (linear interpolation inside the table; outside it is
//! an error, never an extrapolation).

use nalgebra::Matrix2;

use crate::error::{Error, Result};

/// Eight bearing coefficients at one speed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BearingCoefficients {
    /// Stiffness $[k_{vv}, k_{vw}; k_{wv}, k_{ww}]$ [N/m].
    pub stiffness_n_m: Matrix2<f64>,
    /// Damping $[c_{vv}, c_{vw}; c_{wv}, c_{ww}]$ [N s/m].
    pub damping_ns_m: Matrix2<f64>,
}

/// A bearing: one set of coefficients, or a table of coefficients against speed.
#[derive(Debug, Clone, PartialEq)]
pub struct Bearing {
    /// Speeds of the table [rad/s], strictly increasing; empty for constant coefficients.
    pub speeds_rad_s: Vec<f64>,
    /// Coefficients, one per table speed (exactly one if the table is empty).
    pub coefficients: Vec<BearingCoefficients>,
}

impl Bearing {
    /// Speed-independent bearing.
    pub fn constant(c: BearingCoefficients) -> Self {
        Self {
            speeds_rad_s: Vec::new(),
            coefficients: vec![c],
        }
    }

    /// Coefficients at spin speed `speed_rad_s`.
    pub fn at(&self, speed_rad_s: f64) -> Result<BearingCoefficients> {
        if self.speeds_rad_s.is_empty() {
            return Ok(self.coefficients[0]);
        }
        let s = &self.speeds_rad_s;
        let (lo, hi) = (s[0], s[s.len() - 1]);
        // allow a rounding-level overshoot at the ends of the table
        let tol = 1e-9 * hi.abs().max(1.0);
        if speed_rad_s < lo - tol || speed_rad_s > hi + tol {
            return Err(Error::Unsolvable(format!(
                "speed {:.6} rpm is outside the bearing coefficient table ({:.6}..{:.6} rpm)",
                speed_rad_s * 30.0 / std::f64::consts::PI,
                lo * 30.0 / std::f64::consts::PI,
                hi * 30.0 / std::f64::consts::PI
            )));
        }
        if s.len() == 1 {
            return Ok(self.coefficients[0]);
        }
        let x = speed_rad_s.clamp(lo, hi);
        let j = s.partition_point(|&v| v <= x).clamp(1, s.len() - 1);
        let t = (x - s[j - 1]) / (s[j] - s[j - 1]);
        let (a, b) = (&self.coefficients[j - 1], &self.coefficients[j]);
        Ok(BearingCoefficients {
            stiffness_n_m: a.stiffness_n_m * (1.0 - t) + b.stiffness_n_m * t,
            damping_ns_m: a.damping_ns_m * (1.0 - t) + b.damping_ns_m * t,
        })
    }
}
