//! Stiffness of a shaft element containing cracks, by the flexibility method (docs/physics.md §4;
//! Papadopoulos & Dimarogonas 1987, Sekhar 1999).
//!
//! With node 1 clamped, the displacements of node 2 under its loads $P_2 = (F_v, F_w, M_\beta, M_\Gamma)$
//! are $C_e P_2$ with $C_e = C_0 + \sum_c B(d_c)^T C_c B(d_c)$: $C_0$ is the Timoshenko cantilever
//! flexibility, $C_c$ a crack compliance in the fixed frame and $B(d)$ carries the node-2 loads to
//! the crack section at distance $d$ from node 2. Equilibrium $[P_1; P_2] = \mathcal T P_2$ then gives
//! $K_e = \mathcal T C_e^{-1} \mathcal T^T$. Because $d$ is continuous, a crack may sit anywhere
//! inside the element and the stiffness varies smoothly with its position.

use nalgebra::{Matrix4, SMatrix};

use crate::element::shaft::{ElementMatrix, ShaftElement};
use crate::error::{Error, Result};

/// A crack inside one element: compliance in the fixed frame and distance from node 2.
#[derive(Debug, Clone, Copy)]
pub struct CrackInElement {
    /// Compliance on $(F_Y, F_Z, M_Y, M_Z)$ at the crack section.
    pub compliance: Matrix4<f64>,
    /// Distance from the element's right node \[m\], in $[0, \ell]$.
    pub distance_from_node2_m: f64,
}

/// Load transfer from node-2 loads to the section at distance `d` from node 2.
pub(crate) fn transfer(d: f64) -> Matrix4<f64> {
    #[rustfmt::skip]
    let b = Matrix4::new(
        1.0, 0.0, 0.0, 0.0,
        0.0, 1.0, 0.0, 0.0,
        0.0, -d, 1.0, 0.0,
        d, 0.0, 0.0, 1.0,
    );
    b
}

/// Flexibility of the uncracked element as a cantilever from node 1.
fn cantilever_flexibility(el: &ShaftElement) -> Matrix4<f64> {
    let l = el.length_m;
    let ei = el.section.ei_n_m2;
    let a = l.powi(3) / (3.0 * ei) + l / el.section.kappa_ga_n();
    let b = l * l / (2.0 * ei);
    let c = l / ei;
    #[rustfmt::skip]
    let c0 = Matrix4::new(
        a, 0.0, 0.0, b,
        0.0, a, -b, 0.0,
        0.0, -b, c, 0.0,
        b, 0.0, 0.0, c,
    );
    c0
}

/// Flexibility $C_e = C_0 + \sum_c B(d_c)^T C_c B(d_c)$ of `el` as a cantilever from node 1,
/// on the node-2 loads $(F_v, F_w, M_\beta, M_\Gamma)$.
pub fn cracked_flexibility(el: &ShaftElement, cracks: &[CrackInElement]) -> Result<Matrix4<f64>> {
    flexibility_of(el, cracks.iter().copied())
}

/// [`cracked_flexibility`] of cracks given one by one (no slice needed).
pub fn flexibility_of(
    el: &ShaftElement,
    cracks: impl IntoIterator<Item = CrackInElement>,
) -> Result<Matrix4<f64>> {
    let l = el.length_m;
    let mut flex = cantilever_flexibility(el);
    for c in cracks {
        let d = c.distance_from_node2_m;
        if !(d.is_finite() && d >= -1e-12 * l && d <= l * (1.0 + 1e-12)) {
            return Err(Error::invalid(
                "crack position",
                d,
                "must lie inside its element",
            ));
        }
        let b = transfer(d.clamp(0.0, l));
        flex += b.transpose() * c.compliance * b;
    }
    Ok(flex)
}

/// The equilibrium matrix $\mathcal T$ (8×4) with $[P_1; P_2] = \mathcal T P_2$: every element
/// stiffness of the flexibility method is $\mathcal T X \mathcal T^T$ with a 4×4 kernel $X$
/// ($X = C_e^{-1}$ for one flexibility), so a change of the crack state is a rank-4 change of $K$.
pub fn equilibrium_matrix(length_m: f64) -> SMatrix<f64, 8, 4> {
    let l = length_m;
    #[rustfmt::skip]
    let t = SMatrix::<f64, 8, 4>::from_row_slice(&[
        -1.0, 0.0, 0.0, 0.0,
        0.0, -1.0, 0.0, 0.0,
        0.0, l, -1.0, 0.0,
        -l, 0.0, 0.0, -1.0,
        1.0, 0.0, 0.0, 0.0,
        0.0, 1.0, 0.0, 0.0,
        0.0, 0.0, 1.0, 0.0,
        0.0, 0.0, 0.0, 1.0,
    ]);
    t
}

/// Stiffness kernel $X = C_e^{-1}$ (4×4) of `el` with the given cracks.
pub fn cracked_kernel(el: &ShaftElement, cracks: &[CrackInElement]) -> Result<Matrix4<f64>> {
    kernel_of(el, cracks.iter().copied())
}

/// [`cracked_kernel`] of cracks given one by one.
pub fn kernel_of(
    el: &ShaftElement,
    cracks: impl IntoIterator<Item = CrackInElement>,
) -> Result<Matrix4<f64>> {
    flexibility_of(el, cracks)?
        .try_inverse()
        .ok_or_else(|| Error::numerical("cracked element", "element flexibility is singular"))
}

/// Stiffness matrix of `el` with the given cracks (none gives Nelson's stiffness).
pub fn cracked_stiffness(el: &ShaftElement, cracks: &[CrackInElement]) -> Result<ElementMatrix> {
    let t = equilibrium_matrix(el.length_m);
    let k = t * cracked_kernel(el, cracks)? * t.transpose();
    // exact symmetry (the product is symmetric up to rounding)
    Ok(0.5 * (k + k.transpose()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn element() -> ShaftElement {
        crate::element::shaft::test_support::steel_element(0.05)
    }

    /// docs/physics.md §4 gate: with no crack the flexibility method gives Nelson's K.
    #[test]
    fn uncracked_equals_nelson() {
        let e = element();
        let k = cracked_stiffness(&e, &[]).unwrap();
        let n = e.stiffness();
        assert!(
            (k - n).norm() <= 1e-12 * n.norm(),
            "{}",
            (k - n).norm() / n.norm()
        );
    }

    #[test]
    fn crack_softens_and_keeps_rigid_body_modes() {
        let e = element();
        let mut c = Matrix4::zeros();
        c[(3, 3)] = 1e-7;
        let k = cracked_stiffness(
            &e,
            &[CrackInElement {
                compliance: c,
                distance_from_node2_m: 0.02,
            }],
        )
        .unwrap();
        let n = e.stiffness();
        let l = e.length_m;
        let rot =
            nalgebra::SVector::<f64, 8>::from_column_slice(&[0.0, 0.0, 0.0, 1.0, l, 0.0, 0.0, 1.0]);
        assert!((k * rot).norm() < 1e-9 * k.norm());
        // K_uncracked − K_cracked is positive semi-definite
        let diff = n - k;
        let eig = diff.symmetric_eigen();
        assert!(
            eig.eigenvalues.iter().all(|v| *v > -1e-9 * n.norm()),
            "{:?}",
            eig.eigenvalues
        );
        // only the V plane (M_Γ ↔ Γ, v) is affected by a pure M_Z compliance
        assert!((k[(1, 1)] - n[(1, 1)]).abs() < 1e-9 * n[(1, 1)]);
        assert!(k[(0, 0)] < n[(0, 0)]);
    }
}
