//! Functionally graded circular sections (paper Eqs. 2–3) and their effective beam properties.
//!
//! A property $P$ (E, ν or ρ) varies with the radius as $P(r,T) = P_m(T) + [P_c(T) - P_m(T)]\,V_c(r)$
//! (power and sigmoid laws) or geometrically between the core and surface values (exponential law).
//! Effective section properties are radial integrals (docs/physics.md §2), evaluated with adaptive
//! Gauss–Kronrod quadrature to a relative tolerance of 1e-13.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::material::{Constituent, IsotropicProperties, REFERENCE_TEMPERATURE_K};
use crate::quadrature::integrate_adaptive;

/// Radial gradation law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GradationLaw {
    /// Power law, paper Eq. 3: $V_c = (1 - r/R)^k$ (ceramic core) or $(r/R)^k$ (ceramic surface).
    Power,
    /// Exponential law: $P(r) = P_{core}\,(P_{surface}/P_{core})^{r/R}$ for every property; no index.
    Exponential,
    /// Sigmoid (S-FGM) law: two power laws of index $k$ meeting at $r = R/2$ with a 50 % mixture.
    Sigmoid,
}

/// Which constituent sits at the shaft axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CeramicAt {
    /// Ceramic at the axis, metal at the surface: the paper's Eq. 3 as printed (docs/physics.md §2, convention A). Default.
    Core,
    /// Ceramic at the surface, metal at the axis (usual thermal-barrier layout, convention B).
    Surface,
}

/// Shear coefficient of the solid circular section.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ShearCoefficient {
    /// Cowper (1966): $\kappa = 6(1+\bar\nu)/(7+6\bar\nu)$ with the area-averaged $\bar\nu$. Default.
    Cowper,
    /// Hutchinson (2001): $\kappa = 6(1+\bar\nu)^2/(7+12\bar\nu+4\bar\nu^2)$.
    Hutchinson,
    /// A fixed value given by the user.
    Value(f64),
}

impl ShearCoefficient {
    /// Shear coefficient of a tube with bore ratio `m` = r_i/r_o ∈ [0, 1) for an area-averaged
    /// Poisson ratio `nu`; `m = 0` is [`ShearCoefficient::evaluate`] exactly.
    ///
    /// Cowper (1966), hollow circle: $\kappa = 6(1+\nu)(1+m^2)^2 / ((7+6\nu)(1+m^2)^2 + (20+12\nu)m^2)$
    /// (the formula ROSS uses). Hutchinson (2001), hollow circle with $a = r_o$, $b = r_i$:
    /// $\kappa = 6(a^2+b^2)^2(1+\nu)^2 / (7a^4+34a^2b^2+7b^4 + \nu(12a^4+48a^2b^2+12b^4) + \nu^2(4a^4+16a^2b^2+4b^4))$.
    /// Both reduce to their solid forms at m = 0 and give 1/2 for a thin wall at ν = 0.
    /// For graded tubes the area-averaged ν is used, as for graded solid sections: the formulas
    /// are for homogeneous sections, and the averaged ν keeps a graded section's κ between
    /// those of its two constituents.
    pub fn evaluate_tube(&self, nu: f64, m: f64) -> f64 {
        if m == 0.0 {
            return self.evaluate(nu);
        }
        match *self {
            ShearCoefficient::Cowper => {
                let q = (1.0 + m * m).powi(2);
                6.0 * (1.0 + nu) * q / ((7.0 + 6.0 * nu) * q + (20.0 + 12.0 * nu) * m * m)
            }
            ShearCoefficient::Hutchinson => {
                let b2 = m * m;
                let b4 = b2 * b2;
                6.0 * (1.0 + b2).powi(2) * (1.0 + nu).powi(2)
                    / (7.0
                        + 34.0 * b2
                        + 7.0 * b4
                        + nu * (12.0 + 48.0 * b2 + 12.0 * b4)
                        + nu * nu * (4.0 + 16.0 * b2 + 4.0 * b4))
            }
            ShearCoefficient::Value(k) => k,
        }
    }

    /// Shear coefficient for an area-averaged Poisson ratio `nu`.
    pub fn evaluate(&self, nu: f64) -> f64 {
        match *self {
            ShearCoefficient::Cowper => 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu),
            ShearCoefficient::Hutchinson => {
                6.0 * (1.0 + nu).powi(2) / (7.0 + 12.0 * nu + 4.0 * nu * nu)
            }
            ShearCoefficient::Value(k) => k,
        }
    }
}

/// A metal/ceramic shaft material graded through the radius, at a uniform temperature.
#[derive(Debug, Clone, PartialEq)]
pub struct GradedMaterial {
    /// Metal constituent (SUS304 in the paper).
    pub metal: Constituent,
    /// Ceramic constituent (ZrO2 in the paper).
    pub ceramic: Constituent,
    /// Gradation law.
    pub law: GradationLaw,
    /// Gradient index $k \ge 0$ (power and sigmoid laws; ignored by the exponential law).
    pub gradient_index: f64,
    /// Which constituent is at the axis.
    pub ceramic_at: CeramicAt,
    /// Uniform absolute temperature \[K\] ($T_0 + \Delta T$, the paper's conservative choice).
    pub temperature_k: f64,
}

/// Shaft material: homogeneous isotropic or graded.
#[derive(Debug, Clone, PartialEq)]
pub enum ShaftMaterial {
    /// One isotropic material.
    Homogeneous(IsotropicProperties),
    /// Radially graded metal/ceramic.
    Graded(Box<GradedMaterial>),
}

impl GradedMaterial {
    /// Validate the index and temperature and check both constituents are physical at the temperature.
    pub fn validate(&self) -> Result<()> {
        let k = self.gradient_index;
        if self.law != GradationLaw::Exponential && !(k.is_finite() && k >= 0.0) {
            return Err(Error::invalid(
                "material.gradient_index",
                k,
                "must be finite and >= 0",
            ));
        }
        let max = crate::physical_ranges::MAX_TEMPERATURE_K;
        if !(self.temperature_k.is_finite()
            && self.temperature_k > 0.0
            && self.temperature_k <= max)
        {
            return Err(Error::invalid(
                "material.temperature_rise_k",
                self.temperature_k - REFERENCE_TEMPERATURE_K,
                format!("the absolute temperature 300 K + rise must lie in (0, {max}] K"),
            ));
        }
        self.metal.at(self.temperature_k)?;
        self.ceramic.at(self.temperature_k)?;
        Ok(())
    }

    /// Ceramic volume fraction at normalised radius `s = r/R` ∈ [0, 1] (power and sigmoid laws).
    pub fn ceramic_fraction(&self, s: f64) -> f64 {
        let k = self.gradient_index;
        // distance coordinate measured from the ceramic-rich side
        let from_ceramic = match self.ceramic_at {
            CeramicAt::Core => s,
            CeramicAt::Surface => 1.0 - s,
        };
        match self.law {
            // Eq. 3: V_c = (1 - from_ceramic)^k; k = 0 is all ceramic (0^0 = 1 by convention).
            GradationLaw::Power => (1.0 - from_ceramic).powf(k),
            GradationLaw::Sigmoid => {
                let t = 1.0 - from_ceramic; // 1 at the ceramic side, 0 at the metal side
                if t >= 0.5 {
                    1.0 - 0.5 * (2.0 - 2.0 * t).powf(k)
                } else {
                    0.5 * (2.0 * t).powf(k)
                }
            }
            GradationLaw::Exponential => f64::NAN,
        }
    }

    /// Local E, ν, ρ at normalised radius `s = r/R` ∈ [0, 1].
    pub fn local(&self, s: f64) -> IsotropicProperties {
        let t = self.temperature_k;
        let m = raw(&self.metal, t);
        let c = raw(&self.ceramic, t);
        match self.law {
            GradationLaw::Exponential => {
                let (core, surf) = match self.ceramic_at {
                    CeramicAt::Core => (c, m),
                    CeramicAt::Surface => (m, c),
                };
                let geo = |a: f64, b: f64| a * (b / a).powf(s);
                IsotropicProperties {
                    youngs_modulus_pa: geo(core.youngs_modulus_pa, surf.youngs_modulus_pa),
                    poisson_ratio: geo(core.poisson_ratio, surf.poisson_ratio),
                    density_kg_m3: geo(core.density_kg_m3, surf.density_kg_m3),
                }
            }
            _ => {
                let v = self.ceramic_fraction(s);
                let mix = |pm: f64, pc: f64| pm + (pc - pm) * v;
                IsotropicProperties {
                    youngs_modulus_pa: mix(m.youngs_modulus_pa, c.youngs_modulus_pa),
                    poisson_ratio: mix(m.poisson_ratio, c.poisson_ratio),
                    density_kg_m3: mix(m.density_kg_m3, c.density_kg_m3),
                }
            }
        }
    }
}

fn raw(c: &Constituent, t: f64) -> IsotropicProperties {
    IsotropicProperties {
        youngs_modulus_pa: c.youngs_modulus_pa.at(t),
        poisson_ratio: c.poisson_ratio.at(t),
        density_kg_m3: c.density_kg_m3.at(t),
    }
}

/// A material with its constituent properties evaluated once at the temperature, for fast
/// repeated evaluation through the radius (crack-face integrals).
#[derive(Debug, Clone, Copy)]
pub struct RadialProfile {
    law: Option<GradationLaw>,
    ceramic_at: CeramicAt,
    index: f64,
    metal: IsotropicProperties,
    ceramic: IsotropicProperties,
}

impl RadialProfile {
    /// Every parameter as bits, for exact-match caches of results that depend on the material.
    pub fn key_bits(&self) -> [u64; 9] {
        let law = match self.law {
            None => 0,
            Some(GradationLaw::Power) => 1,
            Some(GradationLaw::Exponential) => 2,
            Some(GradationLaw::Sigmoid) => 3,
        };
        let at = match self.ceramic_at {
            CeramicAt::Core => 0,
            CeramicAt::Surface => 1,
        };
        [
            law * 2 + at,
            self.index.to_bits(),
            self.metal.youngs_modulus_pa.to_bits(),
            self.metal.poisson_ratio.to_bits(),
            self.metal.density_kg_m3.to_bits(),
            self.ceramic.youngs_modulus_pa.to_bits(),
            self.ceramic.poisson_ratio.to_bits(),
            self.ceramic.density_kg_m3.to_bits(),
            0,
        ]
    }

    /// $x^k$, with integer and half-integer indices taken exactly and fast (libm's `pow` is the
    /// dominant cost of the crack-face integrals otherwise).
    #[inline]
    fn power(&self, x: f64) -> f64 {
        let k = self.index;
        if k == 0.0 {
            1.0
        } else if k.fract() == 0.0 && k <= 64.0 {
            x.powi(k as i32)
        } else if (2.0 * k).fract() == 0.0 && k <= 64.0 {
            x.powi((k - 0.5) as i32) * x.sqrt()
        } else {
            x.powf(k)
        }
    }

    /// Local E, ν, ρ at normalised radius `s = r/R` (same values as [`ShaftMaterial::local`]).
    #[inline]
    pub fn at(&self, s: f64) -> IsotropicProperties {
        match self.law {
            None => self.metal,
            Some(GradationLaw::Exponential) => {
                let (core, surf) = match self.ceramic_at {
                    CeramicAt::Core => (self.ceramic, self.metal),
                    CeramicAt::Surface => (self.metal, self.ceramic),
                };
                let geo = |a: f64, b: f64| a * (b / a).powf(s);
                IsotropicProperties {
                    youngs_modulus_pa: geo(core.youngs_modulus_pa, surf.youngs_modulus_pa),
                    poisson_ratio: geo(core.poisson_ratio, surf.poisson_ratio),
                    density_kg_m3: geo(core.density_kg_m3, surf.density_kg_m3),
                }
            }
            Some(law) => {
                let from_ceramic = match self.ceramic_at {
                    CeramicAt::Core => s,
                    CeramicAt::Surface => 1.0 - s,
                };
                let t = 1.0 - from_ceramic;
                let v = match law {
                    GradationLaw::Power => self.power(t),
                    _ if t >= 0.5 => 1.0 - 0.5 * self.power(2.0 - 2.0 * t),
                    _ => 0.5 * self.power(2.0 * t),
                };
                let (m, c) = (self.metal, self.ceramic);
                IsotropicProperties {
                    youngs_modulus_pa: m.youngs_modulus_pa
                        + (c.youngs_modulus_pa - m.youngs_modulus_pa) * v,
                    poisson_ratio: m.poisson_ratio + (c.poisson_ratio - m.poisson_ratio) * v,
                    density_kg_m3: m.density_kg_m3 + (c.density_kg_m3 - m.density_kg_m3) * v,
                }
            }
        }
    }
}

impl ShaftMaterial {
    /// Pre-evaluated radial profile (constituents at the temperature).
    pub fn profile(&self) -> RadialProfile {
        match self {
            ShaftMaterial::Homogeneous(p) => RadialProfile {
                law: None,
                ceramic_at: CeramicAt::Core,
                index: 0.0,
                metal: *p,
                ceramic: *p,
            },
            ShaftMaterial::Graded(g) => RadialProfile {
                law: Some(g.law),
                ceramic_at: g.ceramic_at,
                index: g.gradient_index,
                metal: raw(&g.metal, g.temperature_k),
                ceramic: raw(&g.ceramic, g.temperature_k),
            },
        }
    }

    /// Local properties at normalised radius `s = r/R`.
    pub fn local(&self, s: f64) -> IsotropicProperties {
        match self {
            ShaftMaterial::Homogeneous(p) => *p,
            ShaftMaterial::Graded(g) => g.local(s),
        }
    }

    /// Reference E and ρ of the frequency parameter $\varpi$ (paper §4.3): the metal at 300 K for a
    /// graded shaft, the material itself for a homogeneous one.
    pub fn reference(&self) -> Result<IsotropicProperties> {
        match self {
            ShaftMaterial::Homogeneous(p) => Ok(*p),
            ShaftMaterial::Graded(g) => g.metal.at(REFERENCE_TEMPERATURE_K),
        }
    }

    /// Validate parameters.
    pub fn validate(&self) -> Result<()> {
        match self {
            // (the model file checks ν against (−1, 0.5) where a user types it; here the
            // elastic constants only need to be positive)
            ShaftMaterial::Homogeneous(p) => p.validate_elastic("material"),
            ShaftMaterial::Graded(g) => g.validate(),
        }
    }
}

fn positive_shear_coefficient(kappa: f64) -> Result<()> {
    if kappa.is_finite() && kappa > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            "shaft.shear_coefficient",
            kappa,
            "must be positive",
        ))
    }
}

/// Effective properties of a circular section, solid or a tube (docs/physics.md §2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SectionProperties {
    /// Outer radius \[m\].
    pub radius_m: f64,
    /// Axial rigidity $EA$ \[N\].
    pub ea_n: f64,
    /// Bending rigidity $EI$ [N m²].
    pub ei_n_m2: f64,
    /// Shear rigidity without the shear coefficient, $GA$ \[N\].
    pub ga_n: f64,
    /// Shear coefficient $\kappa$ [-].
    pub shear_coefficient: f64,
    /// Mass per unit length $\rho A$ [kg/m].
    pub mass_per_length_kg_m: f64,
    /// Diametral rotary inertia per unit length $\rho I_d$ [kg m].
    pub diametral_inertia_per_length_kg_m: f64,
    /// Area-averaged Poisson ratio $\bar\nu$ [-].
    pub mean_poisson_ratio: f64,
}

impl SectionProperties {
    /// Integrate the section of radius `radius_m` made of `material`.
    pub fn new(material: &ShaftMaterial, radius_m: f64, shear: ShearCoefficient) -> Result<Self> {
        if !(radius_m.is_finite() && radius_m > 0.0) {
            return Err(Error::invalid(
                "shaft.diameter_m",
                2.0 * radius_m,
                "must be positive and finite",
            ));
        }
        material.validate()?;
        let r = radius_m;
        let pi = std::f64::consts::PI;
        // integrals over s = r/R in [0, 1]; dA = 2π R² s ds, I-weight r² = R² s²
        let quad = |f: &dyn Fn(f64) -> f64| integrate_adaptive(f, 0.0, 1.0, 1e-13, 1e-300);
        let e_s = quad(&|s| material.local(s).youngs_modulus_pa * s)?;
        let e_s3 = quad(&|s| material.local(s).youngs_modulus_pa * s.powi(3))?;
        let g_s = quad(&|s| material.local(s).shear_modulus_pa() * s)?;
        let rho_s = quad(&|s| material.local(s).density_kg_m3 * s)?;
        let rho_s3 = quad(&|s| material.local(s).density_kg_m3 * s.powi(3))?;
        let nu_s = quad(&|s| material.local(s).poisson_ratio * s)?;
        let mean_nu = 2.0 * nu_s;
        let kappa = shear.evaluate(mean_nu);
        positive_shear_coefficient(kappa)?;
        Ok(Self {
            radius_m: r,
            ea_n: 2.0 * pi * r * r * e_s,
            ei_n_m2: pi * r.powi(4) * e_s3,
            ga_n: 2.0 * pi * r * r * g_s,
            shear_coefficient: kappa,
            mass_per_length_kg_m: 2.0 * pi * r * r * rho_s,
            diametral_inertia_per_length_kg_m: pi * r.powi(4) * rho_s3,
            mean_poisson_ratio: mean_nu,
        })
    }

    /// Integrate a tube of outer radius `outer_radius_m` and bore `inner_radius_m` (0: solid,
    /// the same numbers as [`SectionProperties::new`]) made of `material`. A graded material
    /// follows its law through the wall: its normalised radius runs from 0 at the bore to 1 at
    /// the surface, so "ceramic at the core" puts the ceramic at the bore.
    pub fn tube(
        material: &ShaftMaterial,
        outer_radius_m: f64,
        inner_radius_m: f64,
        shear: ShearCoefficient,
    ) -> Result<Self> {
        if inner_radius_m == 0.0 {
            return Self::new(material, outer_radius_m, shear);
        }
        let (ro, ri) = (outer_radius_m, inner_radius_m);
        if !(ro.is_finite() && ro > 0.0) {
            return Err(Error::invalid(
                "outer_diameter_m",
                2.0 * ro,
                "must be positive and finite",
            ));
        }
        if !(ri.is_finite() && ri > 0.0 && ri < ro) {
            return Err(Error::invalid(
                "inner_diameter_m",
                2.0 * ri,
                format!("must lie in [0, {}) m, below the outer diameter", 2.0 * ro),
            ));
        }
        material.validate()?;
        let pi = std::f64::consts::PI;
        let wall = ro - ri;
        // integrals over the wall coordinate w ∈ [0, 1], r = ri + w (ro − ri), dA = 2π r dr
        let r_of = |w: f64| ri + w * wall;
        let quad = |f: &dyn Fn(f64) -> f64| integrate_adaptive(f, 0.0, 1.0, 1e-13, 1e-300);
        let e_r = quad(&|w| material.local(w).youngs_modulus_pa * r_of(w))?;
        let e_r3 = quad(&|w| material.local(w).youngs_modulus_pa * r_of(w).powi(3))?;
        let g_r = quad(&|w| material.local(w).shear_modulus_pa() * r_of(w))?;
        let rho_r = quad(&|w| material.local(w).density_kg_m3 * r_of(w))?;
        let rho_r3 = quad(&|w| material.local(w).density_kg_m3 * r_of(w).powi(3))?;
        let nu_r = quad(&|w| material.local(w).poisson_ratio * r_of(w))?;
        let area = pi * (ro * ro - ri * ri);
        let mean_nu = 2.0 * pi * wall * nu_r / area;
        let kappa = shear.evaluate_tube(mean_nu, ri / ro);
        positive_shear_coefficient(kappa)?;
        Ok(Self {
            radius_m: ro,
            ea_n: 2.0 * pi * wall * e_r,
            ei_n_m2: pi * wall * e_r3,
            ga_n: 2.0 * pi * wall * g_r,
            shear_coefficient: kappa,
            mass_per_length_kg_m: 2.0 * pi * wall * rho_r,
            diametral_inertia_per_length_kg_m: pi * wall * rho_r3,
            mean_poisson_ratio: mean_nu,
        })
    }

    /// $\kappa G A$ \[N\].
    pub fn kappa_ga_n(&self) -> f64 {
        self.shear_coefficient * self.ga_n
    }

    /// Polar rotary inertia per unit length $\rho I_p = 2\rho I_d$ [kg m] (axisymmetric section).
    pub fn polar_inertia_per_length_kg_m(&self) -> f64 {
        2.0 * self.diametral_inertia_per_length_kg_m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn graded(k: f64, at: CeramicAt, dt: f64, law: GradationLaw) -> ShaftMaterial {
        ShaftMaterial::Graded(Box::new(GradedMaterial {
            metal: Constituent::sus304(),
            ceramic: Constituent::zro2(),
            law,
            gradient_index: k,
            ceramic_at: at,
            temperature_k: 300.0 + dt,
        }))
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn pure_limits_equal_homogeneous_sections() {
        let r: f64 = 0.05;
        for (at, t) in [(CeramicAt::Core, 300.0), (CeramicAt::Surface, 600.0)] {
            let dt = t - 300.0;
            // k = 0: all ceramic
            let ceramic = ShaftMaterial::Homogeneous(Constituent::zro2().at(t).unwrap());
            let metal = ShaftMaterial::Homogeneous(Constituent::sus304().at(t).unwrap());
            for (fg, hom) in [
                (graded(0.0, at, dt, GradationLaw::Power), &ceramic),
                (graded(1e9, at, dt, GradationLaw::Power), &metal),
            ] {
                let a = SectionProperties::new(&fg, r, ShearCoefficient::Cowper).unwrap();
                let b = SectionProperties::new(hom, r, ShearCoefficient::Cowper).unwrap();
                for (x, y) in [
                    (a.ei_n_m2, b.ei_n_m2),
                    (a.ea_n, b.ea_n),
                    (a.kappa_ga_n(), b.kappa_ga_n()),
                    (a.mass_per_length_kg_m, b.mass_per_length_kg_m),
                    (
                        a.diametral_inertia_per_length_kg_m,
                        b.diametral_inertia_per_length_kg_m,
                    ),
                ] {
                    assert!(rel(x, y) < 1e-10, "{x} vs {y}");
                }
            }
        }
        // homogeneous closed forms
        let p = IsotropicProperties {
            youngs_modulus_pa: 2.1e11,
            poisson_ratio: 0.3,
            density_kg_m3: 7800.0,
        };
        let s = SectionProperties::new(&ShaftMaterial::Homogeneous(p), r, ShearCoefficient::Cowper)
            .unwrap();
        let pi = std::f64::consts::PI;
        assert!(rel(s.ei_n_m2, 2.1e11 * pi * r.powi(4) / 4.0) < 1e-12);
        assert!(rel(s.mass_per_length_kg_m, 7800.0 * pi * r * r) < 1e-12);
        assert!(rel(s.shear_coefficient, 6.0 * 1.3 / 8.8) < 1e-12);
    }

    /// Closed forms of the power-law integrals: ∫ u^k (1-u) du = 1/((k+1)(k+2)),
    /// ∫ u^k (1-u)^3 du = 6/((k+1)(k+2)(k+3)(k+4)) (convention A, u = 1 - r/R).
    #[test]
    fn power_law_integrals_match_closed_form() {
        let r: f64 = 0.05;
        let pi = std::f64::consts::PI;
        for k in [0.3, 0.5, 1.0, 3.0, 5.0] {
            let m = graded(k, CeramicAt::Core, 0.0, GradationLaw::Power);
            let s = SectionProperties::new(&m, r, ShearCoefficient::Cowper).unwrap();
            let em = Constituent::sus304().at(300.0).unwrap().youngs_modulus_pa;
            let ec = Constituent::zro2().at(300.0).unwrap().youngs_modulus_pa;
            let b1 = 1.0 / ((k + 1.0) * (k + 2.0));
            let b3 = 6.0 / ((k + 1.0) * (k + 2.0) * (k + 3.0) * (k + 4.0));
            let ea = 2.0 * pi * r * r * (em * 0.5 + (ec - em) * b1);
            let ei = pi * r.powi(4) * (em * 0.25 + (ec - em) * b3);
            assert!(rel(s.ea_n, ea) < 1e-11, "k={k}: EA {} vs {ea}", s.ea_n);
            assert!(
                rel(s.ei_n_m2, ei) < 1e-11,
                "k={k}: EI {} vs {ei}",
                s.ei_n_m2
            );
        }
    }

    /// Ratios EI/(E_SS(300) I) and ρA/(ρ_SS A) of docs/physics.md §2 (independent prototype, 4 digits).
    #[test]
    fn graded_section_ratios_match_physics_table() {
        let r: f64 = 0.05;
        let pi = std::f64::consts::PI;
        let e_ref =
            Constituent::sus304().at(300.0).unwrap().youngs_modulus_pa * pi * r.powi(4) / 4.0;
        let rho_ref = 8166.0 * pi * r * r;
        let table = [
            (CeramicAt::Core, 0.5, [0.9223, 0.8009, 0.6594], 0.8389),
            (CeramicAt::Core, 3.0, [0.9945, 0.9104, 0.7191], 0.9698),
            (CeramicAt::Surface, 0.5, [0.8301, 0.6611, 0.5831], 0.7584),
            (CeramicAt::Surface, 3.0, [0.8908, 0.7531, 0.6333], 0.8792),
        ];
        for (at, k, ei_ratios, rho_ratio) in table {
            for (dt, want) in [0.0, 300.0, 600.0].into_iter().zip(ei_ratios) {
                let s = SectionProperties::new(
                    &graded(k, at, dt, GradationLaw::Power),
                    r,
                    ShearCoefficient::Cowper,
                )
                .unwrap();
                assert!(
                    (s.ei_n_m2 / e_ref - want).abs() < 6e-5,
                    "{at:?} k={k} dT={dt}: {}",
                    s.ei_n_m2 / e_ref
                );
                assert!((s.mass_per_length_kg_m / rho_ref - rho_ratio).abs() < 6e-5);
            }
        }
    }

    #[test]
    fn other_laws_stay_between_constituents() {
        let r: f64 = 0.05;
        let metal = SectionProperties::new(
            &ShaftMaterial::Homogeneous(Constituent::sus304().at(300.0).unwrap()),
            r,
            ShearCoefficient::Cowper,
        )
        .unwrap();
        let ceramic = SectionProperties::new(
            &ShaftMaterial::Homogeneous(Constituent::zro2().at(300.0).unwrap()),
            r,
            ShearCoefficient::Cowper,
        )
        .unwrap();
        for law in [GradationLaw::Exponential, GradationLaw::Sigmoid] {
            let s = SectionProperties::new(
                &graded(2.0, CeramicAt::Core, 0.0, law),
                r,
                ShearCoefficient::Cowper,
            )
            .unwrap();
            let (lo, hi) = (
                ceramic.ei_n_m2.min(metal.ei_n_m2),
                ceramic.ei_n_m2.max(metal.ei_n_m2),
            );
            assert!(s.ei_n_m2 > lo && s.ei_n_m2 < hi, "{law:?}");
            assert!(
                s.mass_per_length_kg_m > ceramic.mass_per_length_kg_m
                    && s.mass_per_length_kg_m < metal.mass_per_length_kg_m
            );
        }
        // sigmoid is continuous at mid-radius and hits the constituents at the ends
        if let ShaftMaterial::Graded(g) = graded(2.0, CeramicAt::Core, 0.0, GradationLaw::Sigmoid) {
            assert!(
                (g.ceramic_fraction(0.5 - 1e-12) - g.ceramic_fraction(0.5 + 1e-12)).abs() < 1e-9
            );
            assert!(
                (g.ceramic_fraction(0.0) - 1.0).abs() < 1e-15
                    && g.ceramic_fraction(1.0).abs() < 1e-15
            );
        }
    }

    #[test]
    fn radial_profile_equals_local() {
        for law in [
            GradationLaw::Power,
            GradationLaw::Exponential,
            GradationLaw::Sigmoid,
        ] {
            for at in [CeramicAt::Core, CeramicAt::Surface] {
                let m = graded(1.7, at, 300.0, law);
                let p = m.profile();
                for s in [0.0, 0.2, 0.5, 0.77, 1.0] {
                    let (a, b) = (m.local(s), p.at(s));
                    assert!(
                        (a.youngs_modulus_pa - b.youngs_modulus_pa).abs() <= 1e-6
                            && (a.poisson_ratio - b.poisson_ratio).abs() < 1e-15,
                        "{law:?} {at:?} {s}"
                    );
                }
            }
        }
    }

    #[test]
    fn negative_index_is_rejected() {
        let m = graded(-1.0, CeramicAt::Core, 0.0, GradationLaw::Power);
        let err = SectionProperties::new(&m, 0.05, ShearCoefficient::Cowper).unwrap_err();
        assert!(err.to_string().contains("gradient_index"), "{err}");
    }
}
