//! Breathing of a crack as the shaft turns (paper Eq. 7 and alternatives).
//!
//! The crack's angle is $\theta(t) = \theta_0 + \Omega t$ (from the closed position, see
//! [`super::flexibility`]). A [`BreathingLaw`] maps it to the element stiffness used at that
//! instant. Paper Eq. 7 reads $K(t) = K_{uc} - f(t)K^c$; the $K^c$ there must be the stiffness
//! *loss* $\Delta K_c = K_{uc} - K_{open}$ (PHYSICS.md §4), which is what [`blend`] implements.

use serde::{Deserialize, Serialize};

/// How much of the crack is open at a given angle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum BreathingLaw {
    /// Physics-based: the compliance is integrated over the part of the face in tension at the
    /// current angle (see [`super::flexibility::Opening::Partial`]). Default.
    #[default]
    Partial,
    /// Mayes' cosine law (paper Eq. 7): $f(\theta) = (1 - \cos\theta)/2$ times the full-open loss.
    Mayes,
    /// Open/closed switching: $f = 1$ when $\cos\theta < 0$ (mouth on the tension side), else 0.
    Switching,
    /// Always fully open (a notch), whatever the angle.
    Open,
}

impl BreathingLaw {
    /// Scalar opening function $f(\theta) \in [0, 1]$ of the scalar laws; `None` for
    /// [`BreathingLaw::Partial`], whose opening is not a scalar blend.
    pub fn opening_fraction(&self, angle_rad: f64) -> Option<f64> {
        match self {
            BreathingLaw::Partial => None,
            BreathingLaw::Mayes => Some(0.5 * (1.0 - angle_rad.cos())),
            BreathingLaw::Switching => Some(if angle_rad.cos() < 0.0 { 1.0 } else { 0.0 }),
            BreathingLaw::Open => Some(1.0),
        }
    }
}

/// $K = K_{uc} - f\,(K_{uc} - K_{open})$.
pub fn blend<const N: usize>(
    uncracked: &nalgebra::SMatrix<f64, N, N>,
    open: &nalgebra::SMatrix<f64, N, N>,
    f: f64,
) -> nalgebra::SMatrix<f64, N, N> {
    uncracked - (uncracked - open) * f
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalar_laws() {
        let pi = std::f64::consts::PI;
        assert_eq!(BreathingLaw::Mayes.opening_fraction(0.0), Some(0.0));
        assert!((BreathingLaw::Mayes.opening_fraction(pi).unwrap() - 1.0).abs() < 1e-15);
        assert_eq!(
            BreathingLaw::Switching.opening_fraction(0.4 * pi),
            Some(0.0)
        );
        assert_eq!(
            BreathingLaw::Switching.opening_fraction(0.6 * pi),
            Some(1.0)
        );
        assert_eq!(BreathingLaw::Partial.opening_fraction(1.0), None);
    }
}
