//! Rigid disk (Nelson & McVaugh 1976): mass and diametral inertia in $M$, polar inertia in $G$.

use nalgebra::SMatrix;

/// A rigid disk attached to one node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disk {
    /// Mass $m_d$ \[kg\].
    pub mass_kg: f64,
    /// Polar mass moment of inertia $I_p$ [kg m²].
    pub polar_inertia_kg_m2: f64,
    /// Diametral mass moment of inertia $I_d$ [kg m²].
    pub diametral_inertia_kg_m2: f64,
}

impl Disk {
    /// Mass matrix on the node's $(v, w, \beta, \Gamma)$: diag$(m, m, I_d, I_d)$.
    pub fn mass(&self) -> SMatrix<f64, 4, 4> {
        let (m, id) = (self.mass_kg, self.diametral_inertia_kg_m2);
        SMatrix::<f64, 4, 4>::from_diagonal(&nalgebra::Vector4::new(m, m, id, id))
    }

    /// Gyroscopic matrix (times $\Omega$): $G[\beta,\Gamma] = +I_p$, $G[\Gamma,\beta] = -I_p$.
    pub fn gyroscopic(&self) -> SMatrix<f64, 4, 4> {
        let mut g = SMatrix::<f64, 4, 4>::zeros();
        g[(2, 3)] = self.polar_inertia_kg_m2;
        g[(3, 2)] = -self.polar_inertia_kg_m2;
        g
    }
}
