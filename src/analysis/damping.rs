//! Structural (Rayleigh) damping $C_s = a M + b K$, for time and frequency responses of rotors
//! that have no damping of their own (the paper's rotor has none).
//!
//! The two coefficients give the damping ratio ζ exactly at two natural frequencies of the
//! rotor at rest, $\zeta(\omega) = a/(2\omega) + b\omega/2$: at the lowest one, $\omega_a$, and at the
//! lowest one with $\omega \ge 1.5\,\omega_a$ (the next bending mode, not the other member of a
//! repeated or split pair), so $a = 2\zeta\omega_a\omega_b/(\omega_a+\omega_b)$ and
//! $b = 2\zeta/(\omega_a+\omega_b)$. Between the two the ratio dips slightly below ζ; above
//! $\omega_b$ it grows linearly, which also damps the mesh's high modes.

use crate::analysis::modal::{self, Solver};
use crate::error::{Error, Result};
use crate::linalg::banded::Banded;
use crate::model::rotor::Rotor;

/// Rayleigh damping fitted to one damping ratio.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RayleighDamping {
    /// Damping ratio ζ at the two fitting frequencies.
    pub damping_ratio: f64,
    /// The two natural frequencies the ratio is fitted at [rad/s].
    pub frequencies_rad_s: [f64; 2],
    /// Mass-proportional coefficient $a$ [1/s].
    pub mass_coefficient_1_s: f64,
    /// Stiffness-proportional coefficient $b$ \[s\].
    pub stiffness_coefficient_s: f64,
}

impl RayleighDamping {
    /// Fit to `damping_ratio` ∈ [0, 1] at the natural frequencies of `rotor` at rest.
    pub fn fit(rotor: &Rotor, damping_ratio: f64) -> Result<Self> {
        if !(damping_ratio.is_finite() && (0.0..=1.0).contains(&damping_ratio)) {
            return Err(Error::invalid(
                "damping_ratio",
                damping_ratio,
                "must lie in [0, 1]",
            ));
        }
        let modes = modal::analyse(rotor, 0.0, 8, Solver::Krylov)?.modes;
        let wa = modes
            .first()
            .map(|m| m.frequency_rad_s)
            .ok_or_else(|| Error::unsolvable("no natural frequency to fit damping to"))?;
        let wb = modes
            .iter()
            .map(|m| m.frequency_rad_s)
            .find(|w| *w >= 1.5 * wa)
            .unwrap_or(3.0 * wa);
        Ok(Self {
            damping_ratio,
            frequencies_rad_s: [wa, wb],
            mass_coefficient_1_s: 2.0 * damping_ratio * wa * wb / (wa + wb),
            stiffness_coefficient_s: 2.0 * damping_ratio / (wa + wb),
        })
    }

    /// Damping ratio at frequency `omega_rad_s`.
    pub fn ratio_at(&self, omega_rad_s: f64) -> f64 {
        0.5 * (self.mass_coefficient_1_s / omega_rad_s + self.stiffness_coefficient_s * omega_rad_s)
    }

    /// $C_s = aM + bK$ with the rotor's stiffness at rest (cracks at their orientation).
    pub fn matrix(&self, rotor: &Rotor) -> Result<Banded> {
        let (k, _) = rotor.stiffness_damping_band(0.0)?;
        Banded::combination(&[
            (self.mass_coefficient_1_s, rotor.mass_band()),
            (self.stiffness_coefficient_s, &k),
        ])
    }
}
