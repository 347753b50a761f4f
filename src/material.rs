//! Constituent materials with temperature-dependent properties (paper Eq. 1).
//!
//! $C(T) = C_0\,(C_{-1}T^{-1} + 1 + C_1T + C_2T^2 + C_3T^3)$ with $T$ in kelvin. The SUS304 and ZrO2
//! coefficient sets are those of the paper's reference \[20\] (Reddy & Chin) as listed in
//! [docs/physics.md](docs/physics.md) §1; the densities are the paper's (8166 and 5700 kg/m³).

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Reference temperature of the property tables and of the paper's ΔT: $T_0 = 300$ K.
pub const REFERENCE_TEMPERATURE_K: f64 = 300.0;

/// Coefficients of the temperature polynomial of Eq. (1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TemperatureLaw {
    /// $C_0$, in the unit of the property.
    pub c0: f64,
    /// $C_{-1}$ \[K\].
    #[serde(default)]
    pub c_minus1: f64,
    /// $C_1$ [1/K].
    #[serde(default)]
    pub c1: f64,
    /// $C_2$ [1/K²].
    #[serde(default)]
    pub c2: f64,
    /// $C_3$ [1/K³].
    #[serde(default)]
    pub c3: f64,
}

impl TemperatureLaw {
    /// A property that does not depend on temperature.
    pub const fn constant(value: f64) -> Self {
        Self {
            c0: value,
            c_minus1: 0.0,
            c1: 0.0,
            c2: 0.0,
            c3: 0.0,
        }
    }

    /// Value at absolute temperature `temperature_k` (Eq. 1).
    pub fn at(&self, temperature_k: f64) -> f64 {
        let t = temperature_k;
        self.c0 * (self.c_minus1 / t + 1.0 + self.c1 * t + self.c2 * t * t + self.c3 * t * t * t)
    }
}

/// A constituent of a graded shaft: Young's modulus, Poisson's ratio and density as functions of
/// temperature. Thermal expansion and conductivity are stored for completeness; the model (uniform
/// temperature, no thermal stress) does not use them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Constituent {
    /// Name used in model files and reports.
    pub name: String,
    /// Young's modulus \[Pa\].
    pub youngs_modulus_pa: TemperatureLaw,
    /// Poisson's ratio [-].
    pub poisson_ratio: TemperatureLaw,
    /// Density [kg/m³].
    pub density_kg_m3: TemperatureLaw,
    /// Thermal expansion coefficient [1/K] (not used by the model).
    #[serde(default)]
    pub thermal_expansion_1_k: Option<TemperatureLaw>,
    /// Thermal conductivity [W/(m K)] (not used by the model).
    #[serde(default)]
    pub conductivity_w_m_k: Option<TemperatureLaw>,
}

/// Properties of an isotropic material at one temperature.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IsotropicProperties {
    /// Young's modulus \[Pa\].
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio [-].
    pub poisson_ratio: f64,
    /// Density [kg/m³].
    pub density_kg_m3: f64,
}

impl IsotropicProperties {
    /// Shear modulus $G = E / (2(1+\nu))$ \[Pa\].
    pub fn shear_modulus_pa(&self) -> f64 {
        self.youngs_modulus_pa / (2.0 * (1.0 + self.poisson_ratio))
    }

    /// Check that the properties are physical; `field` names the source in the error.
    pub fn validate(&self, field: &str) -> Result<()> {
        let e = self.youngs_modulus_pa;
        crate::physical_ranges::within(
            format!("{field}.youngs_modulus_pa"),
            e,
            crate::physical_ranges::MODULUS_PA,
            "Pa",
        )?;
        let nu = self.poisson_ratio;
        if !(nu.is_finite() && nu > -1.0 && nu < 0.5) {
            return Err(Error::invalid(
                format!("{field}.poisson_ratio"),
                nu,
                "must lie in (-1, 0.5)",
            ));
        }
        crate::physical_ranges::within(
            format!("{field}.density_kg_m3"),
            self.density_kg_m3,
            crate::physical_ranges::DENSITY_KG_M3,
            "kg/m³",
        )
    }

    /// Warnings when the properties lie outside real materials
    /// ([`crate::physical_ranges::TYPICAL_MODULUS_PA`], `TYPICAL_DENSITY_KG_M3`); `field`
    /// names the source.
    pub fn typical_warnings(&self, field: &str) -> Vec<String> {
        use crate::physical_ranges::{TYPICAL_DENSITY_KG_M3, TYPICAL_MODULUS_PA, typical};
        [
            typical(
                &format!("{field}.youngs_modulus_pa"),
                self.youngs_modulus_pa,
                TYPICAL_MODULUS_PA,
                "Pa",
            ),
            typical(
                &format!("{field}.density_kg_m3"),
                self.density_kg_m3,
                TYPICAL_DENSITY_KG_M3,
                "kg/m³",
            ),
        ]
        .into_iter()
        .flatten()
        .collect()
    }

    /// The properties of E and G given separately (ROSS files): `poisson_ratio` = E/(2G) − 1
    /// only needs a positive shear modulus, ν > −1. Mass-only layers of ROSS models carry
    /// E = G (ν = −0.5) or E > 3G (ν > 0.5): valid element data, not isotropic solids.
    pub fn validate_elastic(&self, field: &str) -> Result<()> {
        let strict = Self {
            poisson_ratio: 0.0,
            ..*self
        };
        strict.validate(field)?;
        let nu = self.poisson_ratio;
        if !(nu.is_finite() && nu > -1.0) {
            return Err(Error::invalid(
                format!("{field}.shear_modulus_pa"),
                self.shear_modulus_pa(),
                "must be positive and finite",
            ));
        }
        crate::physical_ranges::within(
            format!("{field}.shear_modulus_pa"),
            self.shear_modulus_pa(),
            crate::physical_ranges::MODULUS_PA,
            "Pa (G = E/(2(1 + ν)), from the modulus and Poisson's ratio given)",
        )
    }
}

impl Constituent {
    /// Properties at absolute temperature `temperature_k`, checked for physical sense (the
    /// polynomial fits are only valid over their range; outside it E or ν can become unphysical).
    pub fn at(&self, temperature_k: f64) -> Result<IsotropicProperties> {
        if !(temperature_k.is_finite() && temperature_k > 0.0) {
            return Err(Error::invalid(
                "temperature",
                temperature_k,
                "absolute temperature must be > 0 K",
            ));
        }
        let p = IsotropicProperties {
            youngs_modulus_pa: self.youngs_modulus_pa.at(temperature_k),
            poisson_ratio: self.poisson_ratio.at(temperature_k),
            density_kg_m3: self.density_kg_m3.at(temperature_k),
        };
        p.validate(&format!(
            "{} at {} K",
            self.name,
            crate::units::readable(temperature_k)
        ))?;
        Ok(p)
    }

    /// Stainless steel SUS304 (docs/physics.md §1; density 8166 kg/m³ as in the paper).
    pub fn sus304() -> Self {
        Self {
            name: "SUS304".into(),
            youngs_modulus_pa: TemperatureLaw {
                c0: 201.04e9,
                c_minus1: 0.0,
                c1: 3.079e-4,
                c2: -6.534e-7,
                c3: 0.0,
            },
            poisson_ratio: TemperatureLaw {
                c0: 0.3262,
                c_minus1: 0.0,
                c1: -2.002e-4,
                c2: 3.797e-7,
                c3: 0.0,
            },
            density_kg_m3: TemperatureLaw::constant(8166.0),
            thermal_expansion_1_k: Some(TemperatureLaw {
                c0: 12.330e-6,
                c_minus1: 0.0,
                c1: 8.086e-4,
                c2: 0.0,
                c3: 0.0,
            }),
            conductivity_w_m_k: Some(TemperatureLaw {
                c0: 15.379,
                c_minus1: 0.0,
                c1: -1.264e-3,
                c2: 2.092e-6,
                c3: -7.223e-10,
            }),
        }
    }

    /// Zirconia ZrO2 (docs/physics.md §1, the 244.27 GPa set; density 5700 kg/m³ as in the paper).
    pub fn zro2() -> Self {
        Self {
            name: "ZrO2".into(),
            youngs_modulus_pa: TemperatureLaw {
                c0: 244.27e9,
                c_minus1: 0.0,
                c1: -1.371e-3,
                c2: 1.214e-6,
                c3: -3.681e-10,
            },
            poisson_ratio: TemperatureLaw {
                c0: 0.2882,
                c_minus1: 0.0,
                c1: 1.133e-4,
                c2: 0.0,
                c3: 0.0,
            },
            density_kg_m3: TemperatureLaw::constant(5700.0),
            thermal_expansion_1_k: Some(TemperatureLaw {
                c0: 12.766e-6,
                c_minus1: 0.0,
                c1: -1.491e-3,
                c2: 1.006e-5,
                c3: -6.778e-11,
            }),
            conductivity_w_m_k: Some(TemperatureLaw {
                c0: 1.700,
                c_minus1: 0.0,
                c1: 1.276e-4,
                c2: 6.648e-8,
                c3: 0.0,
            }),
        }
    }

    /// Built-in constituent by name (`"SUS304"` or `"ZrO2"`, case-insensitive).
    pub fn builtin(name: &str) -> Option<Self> {
        match name.to_ascii_lowercase().as_str() {
            "sus304" | "ss" | "ss304" => Some(Self::sus304()),
            "zro2" => Some(Self::zro2()),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Check values of docs/physics.md §1 (re-derived from Eq. 1 with the tabulated coefficients).
    #[test]
    fn property_tables_reproduce_check_values() {
        let ss = Constituent::sus304();
        let zr = Constituent::zro2();
        let cases = [
            (300.0, 207.79, 168.06, 0.3178, 0.2980),
            (600.0, 190.89, 130.67, 0.3316, 0.3078),
            (900.0, 150.35, 117.52, 0.3678, 0.3176),
        ];
        for (t, e_ss, e_zr, nu_ss, nu_zr) in cases {
            let a = ss.at(t).unwrap();
            let b = zr.at(t).unwrap();
            assert!(
                (a.youngs_modulus_pa / 1e9 - e_ss).abs() < 0.006,
                "E_SS({t}) = {}",
                a.youngs_modulus_pa
            );
            assert!(
                (b.youngs_modulus_pa / 1e9 - e_zr).abs() < 0.006,
                "E_Z({t}) = {}",
                b.youngs_modulus_pa
            );
            assert!(
                (a.poisson_ratio - nu_ss).abs() < 6e-5,
                "nu_SS({t}) = {}",
                a.poisson_ratio
            );
            assert!(
                (b.poisson_ratio - nu_zr).abs() < 6e-5,
                "nu_Z({t}) = {}",
                b.poisson_ratio
            );
        }
    }

    #[test]
    fn non_positive_temperature_is_rejected() {
        assert!(Constituent::sus304().at(0.0).is_err());
        assert!(Constituent::sus304().at(-5.0).is_err());
    }
}
