//! Two-node Timoshenko shaft element with rotary inertia and gyroscopic moments
//! (Nelson 1980, "A finite rotating shaft element using Timoshenko beam theory"; docs/physics.md §3).

use nalgebra::{SMatrix, SVector};

use crate::section::SectionProperties;

/// 8×8 element matrix on $[v_1, w_1, \beta_1, \Gamma_1, v_2, w_2, \beta_2, \Gamma_2]$.
pub type ElementMatrix = SMatrix<f64, 8, 8>;
type Plane = SMatrix<f64, 4, 4>;

/// Positions of the V-plane DOFs $[v_1, \Gamma_1, v_2, \Gamma_2]$ in the element vector.
const V_PLANE: [usize; 4] = [0, 3, 4, 7];
/// Positions of the W-plane DOFs $[w_1, \beta_1, w_2, \beta_2]$ in the element vector.
const W_PLANE: [usize; 4] = [1, 2, 5, 6];

/// A uniform shaft element of length `length_m` with the given section.
#[derive(Debug, Clone, Copy)]
pub struct ShaftElement {
    /// Element length \[m\].
    pub length_m: f64,
    /// Effective section properties.
    pub section: SectionProperties,
}

impl ShaftElement {
    /// Shear parameter $\Phi = 12EI/(\kappa GA\,\ell^2)$.
    pub fn shear_parameter(&self) -> f64 {
        let l = self.length_m;
        12.0 * self.section.ei_n_m2 / (self.section.kappa_ga_n() * l * l)
    }

    /// Stiffness matrix (Nelson's $K_B$ with shear, both planes).
    pub fn stiffness(&self) -> ElementMatrix {
        let l = self.length_m;
        let phi = self.shear_parameter();
        let c = self.section.ei_n_m2 / ((1.0 + phi) * l.powi(3));
        let k = Plane::new(
            12.0,
            6.0 * l,
            -12.0,
            6.0 * l,
            6.0 * l,
            (4.0 + phi) * l * l,
            -6.0 * l,
            (2.0 - phi) * l * l,
            -12.0,
            -6.0 * l,
            12.0,
            -6.0 * l,
            6.0 * l,
            (2.0 - phi) * l * l,
            -6.0 * l,
            (4.0 + phi) * l * l,
        ) * c;
        both_planes(&k)
    }

    /// Translation shape functions at $\xi = x/\ell$ on the V plane's $[v_1, \Gamma_1, v_2, \Gamma_2]$
    /// (the W plane: the same on $[w_1, -\beta_1, w_2, -\beta_2]$); see [`translation_shape`].
    pub fn translation_shape(&self, xi: f64) -> [f64; 4] {
        translation_shape(self.length_m, self.shear_parameter(), xi)
    }

    /// Translational plus rotary mass matrix.
    pub fn mass(&self) -> ElementMatrix {
        let mt = self.translational_mass_plane();
        let mr = self.rotary_mass_plane();
        both_planes(&(mt + mr))
    }

    fn translational_mass_plane(&self) -> Plane {
        let l = self.length_m;
        let p = self.shear_parameter();
        let p2 = p * p;
        let m1 = 13.0 / 35.0 + 7.0 * p / 10.0 + p2 / 3.0;
        let m2 = 9.0 / 70.0 + 3.0 * p / 10.0 + p2 / 6.0;
        let m3 = (1.0 / 105.0 + p / 60.0 + p2 / 120.0) * l * l;
        let m4 = (11.0 / 210.0 + 11.0 * p / 120.0 + p2 / 24.0) * l;
        let m5 = (13.0 / 420.0 + 3.0 * p / 40.0 + p2 / 24.0) * l;
        let m6 = -(1.0 / 140.0 + p / 60.0 + p2 / 120.0) * l * l;
        let c = self.section.mass_per_length_kg_m * l / (1.0 + p).powi(2);
        Plane::new(
            m1, m4, m2, -m5, m4, m3, m5, m6, m2, m5, m1, -m4, -m5, m6, -m4, m3,
        ) * c
    }

    /// Rotary mass of one plane for a rotary inertia per length `inertia`.
    fn rotary_plane(&self, inertia: f64) -> Plane {
        let l = self.length_m;
        let p = self.shear_parameter();
        let g2 = (3.0 - 15.0 * p) * l;
        let g3 = (4.0 + 5.0 * p + 10.0 * p * p) * l * l;
        let g4 = (-1.0 - 5.0 * p + 5.0 * p * p) * l * l;
        let c = inertia / (30.0 * l * (1.0 + p).powi(2));
        Plane::new(
            36.0, g2, -36.0, g2, g2, g3, -g2, g4, -36.0, -g2, 36.0, -g2, g2, g4, -g2, g3,
        ) * c
    }

    fn rotary_mass_plane(&self) -> Plane {
        self.rotary_plane(self.section.diametral_inertia_per_length_kg_m)
    }

    /// Gyroscopic matrix $G$ (skew-symmetric), to be multiplied by the spin speed $\Omega$ [rad/s].
    /// Blocks: $G^{VW} = M_R(\rho I_p) S$, $G^{WV} = -S M_R(\rho I_p)$ with $S = \mathrm{diag}(1,-1,1,-1)$.
    pub fn gyroscopic(&self) -> ElementMatrix {
        let mr = self.rotary_plane(self.section.polar_inertia_per_length_kg_m());
        let s = Plane::from_diagonal(&SVector::<f64, 4>::new(1.0, -1.0, 1.0, -1.0));
        let vw = mr * s;
        let wv = -(s * mr);
        let mut g = ElementMatrix::zeros();
        for a in 0..4 {
            for b in 0..4 {
                g[(V_PLANE[a], W_PLANE[b])] = vw[(a, b)];
                g[(W_PLANE[a], V_PLANE[b])] = wv[(a, b)];
            }
        }
        g
    }
}

/// Translation shape functions of a Timoshenko element of length `length_m` and shear
/// parameter `phi` at $\xi = x/\ell \in [0, 1]$, on $[v_1, \Gamma_1, v_2, \Gamma_2]$ (Nelson 1980,
/// the translation functions behind $K_B$ and $M_T$):
/// $$\psi_1 = \tfrac{1 - 3\xi^2 + 2\xi^3 + \Phi(1 - \xi)}{1 + \Phi},\quad
/// \psi_2 = \ell\,\tfrac{\xi - 2\xi^2 + \xi^3 + \Phi(\xi - \xi^2)/2}{1 + \Phi},$$
/// $$\psi_3 = \tfrac{3\xi^2 - 2\xi^3 + \Phi\xi}{1 + \Phi},\quad
/// \psi_4 = \ell\,\tfrac{-\xi^2 + \xi^3 - \Phi(\xi - \xi^2)/2}{1 + \Phi}.$$
/// They solve the homogeneous Timoshenko equations, so the translation they interpolate between
/// two nodes is exact for loads applied at the nodes.
pub fn translation_shape(length_m: f64, phi: f64, xi: f64) -> [f64; 4] {
    let (x2, x3) = (xi * xi, xi * xi * xi);
    let d = 1.0 + phi;
    [
        (1.0 - 3.0 * x2 + 2.0 * x3 + phi * (1.0 - xi)) / d,
        length_m * (xi - 2.0 * x2 + x3 + 0.5 * phi * (xi - x2)) / d,
        (3.0 * x2 - 2.0 * x3 + phi * xi) / d,
        length_m * (-x2 + x3 - 0.5 * phi * (xi - x2)) / d,
    ]
}

/// Place a V-plane matrix and its W-plane image $S P S$ into the 8×8 element matrix.
fn both_planes(p: &Plane) -> ElementMatrix {
    let sign = [1.0, -1.0, 1.0, -1.0];
    let mut out = ElementMatrix::zeros();
    for a in 0..4 {
        for b in 0..4 {
            out[(V_PLANE[a], V_PLANE[b])] = p[(a, b)];
            out[(W_PLANE[a], W_PLANE[b])] = sign[a] * sign[b] * p[(a, b)];
        }
    }
    out
}

/// A steel element (E = 210 GPa, ν = 0.3, ρ = 7800 kg/m³, D = 0.1 m) for unit tests.
#[cfg(test)]
pub(crate) mod test_support {
    use super::ShaftElement;
    use crate::material::IsotropicProperties;
    use crate::section::{SectionProperties, ShaftMaterial, ShearCoefficient};

    pub(crate) fn steel_element(l: f64) -> ShaftElement {
        let p = IsotropicProperties {
            youngs_modulus_pa: 2.1e11,
            poisson_ratio: 0.3,
            density_kg_m3: 7800.0,
        };
        let section = SectionProperties::new(
            &ShaftMaterial::Homogeneous(p),
            0.05,
            ShearCoefficient::Cowper,
        )
        .unwrap();
        ShaftElement {
            length_m: l,
            section,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use test_support::steel_element as element;

    #[test]
    fn matrices_are_symmetric_and_gyroscopic_is_skew() {
        let e = element(0.05);
        let (k, m, g) = (e.stiffness(), e.mass(), e.gyroscopic());
        assert!((k - k.transpose()).norm() < 1e-12 * k.norm());
        assert!((m - m.transpose()).norm() < 1e-12 * m.norm());
        assert!((g + g.transpose()).norm() < 1e-12 * g.norm());
        // Spot-check two entries of the written-out G of docs/physics.md §3.
        let p = e.shear_parameter();
        let cg =
            e.section.polar_inertia_per_length_kg_m() / (30.0 * e.length_m * (1.0 + p).powi(2));
        assert!((g[(0, 1)] - 36.0 * cg).abs() < 1e-12 * cg * 36.0);
        let g2 = (3.0 - 15.0 * p) * e.length_m;
        assert!((g[(0, 2)] + g2 * cg).abs() < 1e-12 * (g2 * cg).abs());
    }

    #[test]
    fn shape_functions_interpolate_nodes_rigid_motion_and_a_loaded_cantilever_exactly() {
        let e = element(0.06);
        let l = e.length_m;
        let dot = |s: [f64; 4], u: [f64; 4]| s.iter().zip(u).map(|(a, b)| a * b).sum::<f64>();
        assert_eq!(e.translation_shape(0.0), [1.0, 0.0, 0.0, 0.0]);
        let end = e.translation_shape(1.0);
        assert!((end[2] - 1.0).abs() < 1e-15 && end[0].abs() < 1e-15);
        assert!(end[1].abs() < 1e-15 && end[3].abs() < 1e-15);
        for xi in [0.1, 0.37, 0.8] {
            let s = e.translation_shape(xi);
            // rigid translation and rigid rotation v = θ·x (Γ = θ at both nodes)
            assert!((dot(s, [1.0, 0.0, 1.0, 0.0]) - 1.0).abs() < 1e-14);
            assert!((dot(s, [0.0, 1.0, l, 1.0]) - xi * l).abs() < 1e-14 * l);
        }
        // A cantilever clamped at node 1 with a tip load P: solve the element for (v₂, Γ₂) and
        // compare the interpolated deflection with the Timoshenko closed form
        // v(x) = P x² (3ℓ − x) / (6 EI) + P x / (κGA). A thick, short element (Φ > 1) so that
        // the shear part matters.
        let k = e.stiffness();
        let p = 1e3;
        let (a, b, c, d) = (k[(4, 4)], k[(4, 7)], k[(7, 4)], k[(7, 7)]);
        let det = a * d - b * c;
        let (v2, g2) = (d * p / det, -c * p / det);
        assert!(e.shear_parameter() > 1.0, "{}", e.shear_parameter());
        let (ei, kga) = (e.section.ei_n_m2, e.section.kappa_ga_n());
        for xi in [0.25, 0.5, 0.9, 1.0] {
            let x = xi * l;
            let exact = p * x * x * (3.0 * l - x) / (6.0 * ei) + p * x / kga;
            let fe = dot(e.translation_shape(xi), [0.0, 0.0, v2, g2]);
            assert!(
                (fe - exact).abs() < 1e-12 * exact.abs(),
                "ξ = {xi}: {fe} vs {exact}"
            );
        }
    }

    #[test]
    fn stiffness_has_rigid_body_null_space_and_mass_is_total() {
        let e = element(0.1);
        let k = e.stiffness();
        let l = e.length_m;
        // Rigid translation v and rigid rotation in the V plane (v = x·θ, Γ = θ); likewise W with β = -w'.
        let modes = [
            SVector::<f64, 8>::from_column_slice(&[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]),
            SVector::<f64, 8>::from_column_slice(&[0.0, 0.0, 0.0, 1.0, l, 0.0, 0.0, 1.0]),
            SVector::<f64, 8>::from_column_slice(&[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0]),
            SVector::<f64, 8>::from_column_slice(&[0.0, 0.0, -1.0, 0.0, 0.0, l, -1.0, 0.0]),
        ];
        for u in modes {
            assert!(
                (k * u).norm() < 1e-9 * k.norm(),
                "rigid mode not in null space: {}",
                (k * u).norm()
            );
        }
        let m = e.mass();
        let t = SVector::<f64, 8>::from_column_slice(&[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
        let total = (t.transpose() * m * t)[(0, 0)];
        let expected = e.section.mass_per_length_kg_m * l;
        assert!(
            (total - expected).abs() < 1e-12 * expected,
            "{total} vs {expected}"
        );
    }
}
