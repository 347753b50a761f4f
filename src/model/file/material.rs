//! `[material]` and `[materials.NAME]`: homogeneous or graded shaft materials, and their
//! conversion to a [`ShaftMaterial`].

use serde::{Deserialize, Serialize};

use super::checks::positive;
use crate::error::{Error, Result};
use crate::material::{Constituent, IsotropicProperties, REFERENCE_TEMPERATURE_K, TemperatureLaw};
use crate::section::{CeramicAt, GradationLaw, GradedMaterial, ShaftMaterial};

/// Kind of shaft material.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MaterialKind {
    /// One isotropic material.
    Homogeneous,
    /// Metal/ceramic graded through the radius.
    Graded,
}

/// A constituent: a built-in name (`"SUS304"`, `"ZrO2"`) or a full table of coefficients.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ConstituentSpec {
    /// Built-in constituent.
    Named(String),
    /// User-defined constituent (`name`, `youngs_modulus_pa`, `poisson_ratio`, `density_kg_m3`,
    /// each a table `{ c0 = .., c_minus1 = .., c1 = .., c2 = .., c3 = .. }`).
    Custom(Box<Constituent>),
}

/// `[material]`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// `"homogeneous"` or `"graded"`.
    pub kind: MaterialKind,
    /// Homogeneous: Young's modulus \[Pa\].
    pub youngs_modulus_pa: Option<f64>,
    /// Homogeneous: Poisson's ratio [-] (or `shear_modulus_pa`).
    pub poisson_ratio: Option<f64>,
    /// Homogeneous: shear modulus \[Pa\] instead of `poisson_ratio` (ν = E/(2G) − 1, as ROSS
    /// stores materials; any positive G is accepted).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shear_modulus_pa: Option<f64>,
    /// Homogeneous: density [kg/m³].
    pub density_kg_m3: Option<f64>,
    /// Graded: metal constituent.
    pub metal: Option<ConstituentSpec>,
    /// Graded: ceramic constituent.
    pub ceramic: Option<ConstituentSpec>,
    /// Graded: override of the metal density [kg/m³].
    pub metal_density_kg_m3: Option<f64>,
    /// Graded: override of the ceramic density [kg/m³] (the paper: 5700; other work: 3000).
    pub ceramic_density_kg_m3: Option<f64>,
    /// Graded: `"power"` (default), `"exponential"`, `"sigmoid"`.
    pub law: Option<GradationLaw>,
    /// Graded: gradient index k ≥ 0 (power and sigmoid laws).
    pub gradient_index: Option<f64>,
    /// Graded: `"core"` (default) or `"surface"`.
    pub ceramic_at: Option<CeramicAt>,
    /// Graded: uniform temperature rise above 300 K \[K\].
    pub temperature_rise_k: Option<f64>,
}

impl MaterialSpec {
    /// Validate and convert to a shaft material.
    pub fn build(&self) -> Result<ShaftMaterial> {
        match self.kind {
            MaterialKind::Homogeneous => {
                for (name, set) in [
                    ("metal", self.metal.is_some()),
                    ("ceramic", self.ceramic.is_some()),
                    ("metal_density_kg_m3", self.metal_density_kg_m3.is_some()),
                    (
                        "ceramic_density_kg_m3",
                        self.ceramic_density_kg_m3.is_some(),
                    ),
                    ("law", self.law.is_some()),
                    ("gradient_index", self.gradient_index.is_some()),
                    ("ceramic_at", self.ceramic_at.is_some()),
                    ("temperature_rise_k", self.temperature_rise_k.is_some()),
                ] {
                    if set {
                        return Err(Error::invalid(
                            format!("material.{name}"),
                            "given",
                            "does not apply to kind = \"homogeneous\"",
                        ));
                    }
                }
                let need = |name: &str, v: Option<f64>| {
                    v.ok_or_else(|| {
                        Error::invalid(
                            format!("material.{name}"),
                            "missing",
                            "required for kind = \"homogeneous\"",
                        )
                    })
                };
                let e = need("youngs_modulus_pa", self.youngs_modulus_pa)?;
                let density_kg_m3 = need("density_kg_m3", self.density_kg_m3)?;
                let p = match (self.poisson_ratio, self.shear_modulus_pa) {
                    (Some(nu), None) => {
                        let p = IsotropicProperties {
                            youngs_modulus_pa: e,
                            poisson_ratio: nu,
                            density_kg_m3,
                        };
                        p.validate("material")?;
                        p
                    }
                    (None, Some(g)) => {
                        if !(g.is_finite() && g > 0.0) {
                            return Err(Error::invalid(
                                "material.shear_modulus_pa",
                                g,
                                "must be positive and finite",
                            ));
                        }
                        let p = IsotropicProperties {
                            youngs_modulus_pa: e,
                            poisson_ratio: e / (2.0 * g) - 1.0,
                            density_kg_m3,
                        };
                        p.validate_elastic("material")?;
                        p
                    }
                    (None, None) => {
                        return Err(Error::invalid(
                            "material.poisson_ratio",
                            "missing",
                            "required for kind = \"homogeneous\" (or shear_modulus_pa)",
                        ));
                    }
                    (Some(_), Some(_)) => {
                        return Err(Error::invalid(
                            "material.shear_modulus_pa",
                            "given with poisson_ratio",
                            "give poisson_ratio or shear_modulus_pa, not both",
                        ));
                    }
                };
                Ok(ShaftMaterial::Homogeneous(p))
            }
            MaterialKind::Graded => {
                for (name, set) in [
                    ("shear_modulus_pa", self.shear_modulus_pa.is_some()),
                    ("youngs_modulus_pa", self.youngs_modulus_pa.is_some()),
                    ("poisson_ratio", self.poisson_ratio.is_some()),
                    ("density_kg_m3", self.density_kg_m3.is_some()),
                ] {
                    if set {
                        return Err(Error::invalid(
                            format!("material.{name}"),
                            "given",
                            "does not apply to kind = \"graded\" (use metal/ceramic)",
                        ));
                    }
                }
                let mut metal = constituent("material.metal", self.metal.as_ref(), "SUS304")?;
                let mut ceramic = constituent("material.ceramic", self.ceramic.as_ref(), "ZrO2")?;
                if let Some(rho) = self.metal_density_kg_m3 {
                    positive("material.metal_density_kg_m3", rho)?;
                    metal.density_kg_m3 = TemperatureLaw::constant(rho);
                }
                if let Some(rho) = self.ceramic_density_kg_m3 {
                    positive("material.ceramic_density_kg_m3", rho)?;
                    ceramic.density_kg_m3 = TemperatureLaw::constant(rho);
                }
                let law = self.law.unwrap_or(GradationLaw::Power);
                let gradient_index = match (law, self.gradient_index) {
                    (GradationLaw::Exponential, Some(k)) => {
                        return Err(Error::invalid(
                            "material.gradient_index",
                            k,
                            "the exponential law has no index; remove it",
                        ));
                    }
                    (GradationLaw::Exponential, None) => 0.0,
                    (_, Some(k)) => k,
                    (_, None) => {
                        return Err(Error::invalid(
                            "material.gradient_index",
                            "missing",
                            "required for the power and sigmoid laws",
                        ));
                    }
                };
                if !(gradient_index.is_finite() && gradient_index >= 0.0) {
                    return Err(Error::invalid(
                        "material.gradient_index",
                        gradient_index,
                        "must be finite and >= 0",
                    ));
                }
                let rise = self.temperature_rise_k.unwrap_or(0.0);
                let temperature_k = REFERENCE_TEMPERATURE_K + rise;
                let max = crate::physical_ranges::MAX_TEMPERATURE_K;
                if !(rise.is_finite() && temperature_k > 0.0 && temperature_k <= max) {
                    return Err(Error::invalid(
                        "material.temperature_rise_k",
                        rise,
                        format!("the absolute temperature 300 K + rise must lie in (0, {max}] K"),
                    ));
                }
                let g = GradedMaterial {
                    metal,
                    ceramic,
                    law,
                    gradient_index,
                    ceramic_at: self.ceramic_at.unwrap_or(CeramicAt::Core),
                    temperature_k,
                };
                g.validate()?;
                Ok(ShaftMaterial::Graded(Box::new(g)))
            }
        }
    }
}

fn constituent(field: &str, spec: Option<&ConstituentSpec>, default: &str) -> Result<Constituent> {
    match spec {
        None => Ok(Constituent::builtin(default).expect("built-in default exists")),
        Some(ConstituentSpec::Named(n)) => Constituent::builtin(n).ok_or_else(|| {
            Error::invalid(
                field,
                n,
                "unknown constituent; built-ins are \"SUS304\" and \"ZrO2\", or give a table",
            )
        }),
        Some(ConstituentSpec::Custom(c)) => Ok((**c).clone()),
    }
}
