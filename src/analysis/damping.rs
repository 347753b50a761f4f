//! Structural (Rayleigh) damping $C_s = a M + b K$, for time and frequency responses of rotors
//! that have no damping of their own (the paper's rotor has none).
//!
//! The two coefficients give the damping ratio ζ exactly at two natural frequencies of the
//! rotor at rest, $\zeta(\omega) = a/(2\omega) + b\omega/2$: at the lowest one, $\omega_a$, and at the
//! lowest one with $\omega \ge 1.5\,\omega_a$ (the next bending mode, not the other member of a
//! repeated or split pair), so $a = 2\zeta\omega_a\omega_b/(\omega_a+\omega_b)$ and
//! $b = 2\zeta/(\omega_a+\omega_b)$. Between the two the ratio dips slightly below ζ; above
//! $\omega_b$ it grows linearly, which also damps the mesh's high modes.

//! Where it comes from: a damping ratio given to an analysis (`--damping-ratio`, the FMU's and
//! the Python package's `damping_ratio`) when positive, else the model file's `[damping]`
//! section ([`crate::model::definition::ModelDamping`]), else none ([`structural_matrix`]).

use crate::analysis::modal::{self, Solver};
use crate::error::{Error, Result};
use crate::linalg::banded::Banded;
use crate::model::definition::ModelDamping;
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

/// The structural damping matrix of an analysis given `damping_ratio` (module docs): a positive
/// ratio is fitted and overrides the model's section; 0 takes the section (None without one).
/// A negative or non-finite ratio is an error.
pub fn structural_matrix(rotor: &Rotor, damping_ratio: f64) -> Result<Option<Banded>> {
    if !(damping_ratio.is_finite() && damping_ratio >= 0.0) {
        return Err(Error::invalid(
            "damping_ratio",
            damping_ratio,
            "must lie in [0, 1] (0: the model file's [damping] section, if any)",
        ));
    }
    if damping_ratio > 0.0 {
        return Ok(Some(
            RayleighDamping::fit(rotor, damping_ratio)?.matrix(rotor)?,
        ));
    }
    match rotor.definition.damping {
        None => Ok(None),
        Some(ModelDamping::Ratio { ratio: 0.0 }) => Ok(None),
        Some(ModelDamping::Ratio { ratio }) => {
            Ok(Some(RayleighDamping::fit(rotor, ratio)?.matrix(rotor)?))
        }
        Some(ModelDamping::Coefficients {
            alpha_per_s,
            beta_s,
        }) => {
            let (k, _) = rotor.stiffness_damping_band(0.0)?;
            Ok(Some(Banded::combination(&[
                (alpha_per_s, rotor.mass_band()),
                (beta_s, &k),
            ])?))
        }
    }
}

/// Whether an analysis given `damping_ratio` has any damping besides the bearings'.
pub fn has_structural(rotor: &Rotor, damping_ratio: f64) -> bool {
    damping_ratio > 0.0
        || match rotor.definition.damping {
            None => false,
            Some(ModelDamping::Ratio { ratio }) => ratio > 0.0,
            Some(ModelDamping::Coefficients {
                alpha_per_s,
                beta_s,
            }) => alpha_per_s > 0.0 || beta_s > 0.0,
        }
}
