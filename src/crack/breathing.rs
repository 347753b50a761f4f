//! Breathing of a crack as the shaft turns (paper Eq. 7 and alternatives).
//!
//! The crack's angle is $\theta(t) = \theta_0 + \Omega t$ (from the closed position, see
//! [`super::flexibility`]). A [`BreathingLaw`] maps it to the element stiffness used at that
//! instant. Paper Eq. 7 reads $K(t) = K_{uc} - f(t)K^c$; the $K^c$ there must be the stiffness
//! *loss* $\Delta K_c = K_{uc} - K_{open}$ (docs/physics.md §4), which is what [`blend`] implements.

use nalgebra::Matrix4;
use serde::{Deserialize, Serialize};

use super::element::{CrackInElement, kernel_of};
use super::flexibility::{CrackCompliance, fixed_frame};
use crate::element::shaft::ShaftElement;
use crate::error::Result;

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

/// One crack of an element at its current orientation, as the breathing laws need it.
#[derive(Debug, Clone, Copy)]
pub struct CrackState {
    /// Current orientation θ \[rad\] (θ₀ plus the shaft's rotation).
    pub orientation_rad: f64,
    /// Distance from the element's right node \[m\].
    pub distance_from_node2_m: f64,
    /// Fully open compliance, crack frame.
    pub open: CrackCompliance,
    /// Compliance of the part open at `orientation_rad`, crack frame (read by
    /// [`BreathingLaw::Partial`] only).
    pub partial: CrackCompliance,
}

/// Stiffness kernel $X$ (4×4, element stiffness $\mathcal T X \mathcal T^T$, see
/// [`super::element::equilibrium_matrix`]) of `el` with `cracks` under `law`:
/// * `Partial` and `Open`: $X = C_e^{-1}$ with each crack's compliance (partial or open) turned
///   into the fixed frame by θ;
/// * `Mayes` and `Switching` (paper Eq. 7 per crack): $X = X_{uc} - \sum_c f(\theta_c)(X_{uc} - X_{open,c})$.
pub fn element_kernel<I>(el: &ShaftElement, law: BreathingLaw, cracks: I) -> Result<Matrix4<f64>>
where
    I: IntoIterator<Item = CrackState>,
{
    let in_element = |c: &CrackState, cc: &CrackCompliance| CrackInElement {
        compliance: fixed_frame(cc, c.orientation_rad),
        distance_from_node2_m: c.distance_from_node2_m,
    };
    match law {
        BreathingLaw::Open => kernel_of(el, cracks.into_iter().map(|c| in_element(&c, &c.open))),
        BreathingLaw::Partial => {
            kernel_of(el, cracks.into_iter().map(|c| in_element(&c, &c.partial)))
        }
        BreathingLaw::Mayes | BreathingLaw::Switching => {
            let x_uc = kernel_of(el, [])?;
            let mut x = x_uc;
            for c in cracks {
                let f = law.opening_fraction(c.orientation_rad).unwrap_or(1.0);
                if f != 0.0 {
                    x -= (x_uc - kernel_of(el, [in_element(&c, &c.open)])?) * f;
                }
            }
            Ok(x)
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
