//! The physical ranges every model quantity must lie in. The library checks them when a rotor
//! is built from its definition, so model files, ROSS files, Python rotors and the FMU refuse the
//! same typos with the same message: the field, the value and the bound. The hard bounds are
//! wide: they admit the idealisations closed-form checks use (a shaft 10⁴ times stiffer than
//! steel for a rigid rotor, a density of 1e-4 kg/m³ for a massless one) but keep the assembly's
//! arithmetic in range (a modulus of 1e308 Pa overflows a stiffness matrix, 1e30 Pa gives modes
//! of 1e12 Hz, a length of 1e-30 m modes of 1e20 Hz). Inside them, a value outside the range
//! of real machines is a warning ([`Rotor::warnings`](crate::model::rotor::Rotor)).
//!
//! | quantity | error outside | warning outside |
//! |---|---|---|
//! | Young's and shear modulus | 1e3 – 1e17 Pa | 1e6 – 1e13 Pa |
//! | density | 1e-6 – 1e6 kg/m³ | 10 – 1e5 kg/m³ |
//! | Poisson's ratio | (−1, 0.5) (model files; ROSS's E and G only need G in range) | |
//! | lengths and diameters | 1e-5 – 1e3 m (a bore may be 0) | |
//! | shaft elements (all segments) | 1 – 32 000 | |
//! | shaft length / thickest diameter | | below 2 (no beam) |
//! | spin speed (every analysis, measurement files) | \|Ω\| ≤ 1e6 rpm | |
//! | measured frequencies | (0, 1e6] Hz | |
//! | absolute temperature of a graded shaft (300 K + rise) | (0, 3000] K | |
//! | disk mass / inertias | 0 – 1e8 kg / 0 – 1e8 kg m² | |
//! | bearing stiffness, damping, added mass | \|k\| ≤ 1e13 N/m, \|c\| ≤ 1e10 N s/m, \|m\| ≤ 1e8 kg | |

use crate::error::{Error, Result};

/// Young's and shear modulus \[Pa\]: an error outside.
pub const MODULUS_PA: (f64, f64) = (1e3, 1e17);
/// Young's and shear modulus of real materials \[Pa\]: a warning outside.
pub const TYPICAL_MODULUS_PA: (f64, f64) = (1e6, 1e13);
/// Density \[kg/m³\]: an error outside.
pub const DENSITY_KG_M3: (f64, f64) = (1e-6, 1e6);
/// Density of real materials \[kg/m³\]: a warning outside.
pub const TYPICAL_DENSITY_KG_M3: (f64, f64) = (10.0, 1e5);
/// Lengths and diameters \[m\].
pub const LENGTH_M: (f64, f64) = (1e-5, 1e3);
/// Most shaft elements of a model (all segments together): at 25 600 a modal analysis takes
/// 0.2–0.7 s and a Campbell speed about 0.7 s; finer meshes only cost time.
pub const MAX_ELEMENTS: usize = 32_000;
/// Shortest shaft, in diameters of its thickest part, that a beam model describes: a warning
/// below.
pub const MIN_SLENDERNESS: f64 = 2.0;
/// Fastest spin speed \[rpm\] (about 1.05e5 rad/s): beyond the fastest turbomachines and
/// dental drills; a typo such as 1e19 rpm would otherwise run the solvers at speeds where the
/// gyroscopic terms swamp everything.
pub const MAX_SPEED_RPM: f64 = 1e6;
/// Highest measured frequency \[Hz\] an identification takes.
pub const MAX_MEASURED_FREQUENCY_HZ: f64 = 1e6;
/// Largest absolute temperature of a graded shaft \[K\] (300 K + rise): above the melting
/// points of the metals and at that of zirconia; the property fits end far below.
pub const MAX_TEMPERATURE_K: f64 = 3000.0;
/// Largest disk mass \[kg\].
pub const MAX_MASS_KG: f64 = 1e8;
/// Largest disk inertia \[kg m²\].
pub const MAX_INERTIA_KG_M2: f64 = 1e8;
/// Largest bearing stiffness coefficient magnitude \[N/m\].
pub const MAX_BEARING_STIFFNESS_N_M: f64 = 1e13;
/// Largest bearing damping coefficient magnitude \[N s/m\].
pub const MAX_BEARING_DAMPING_N_S_M: f64 = 1e10;
/// Largest bearing added-mass coefficient magnitude \[kg\].
pub const MAX_BEARING_MASS_KG: f64 = 1e8;

/// A spin speed \[rad/s\] finite and within ±[`MAX_SPEED_RPM`].
pub fn speed(field: &str, speed_rad_s: f64) -> Result<()> {
    let max = MAX_SPEED_RPM * std::f64::consts::PI / 30.0;
    if speed_rad_s.is_finite() && speed_rad_s.abs() <= max {
        Ok(())
    } else {
        Err(Error::invalid(
            field,
            format!("{} rad/s", crate::units::readable(speed_rad_s)),
            format!("must be finite with magnitude at most {MAX_SPEED_RPM:e} rpm ({max:.0} rad/s)"),
        ))
    }
}

/// A measured frequency \[Hz\] positive, finite and at most [`MAX_MEASURED_FREQUENCY_HZ`].
pub fn measured_frequency(field: &str, frequency_hz: f64) -> Result<()> {
    if frequency_hz.is_finite() && frequency_hz > 0.0 && frequency_hz <= MAX_MEASURED_FREQUENCY_HZ {
        Ok(())
    } else {
        Err(Error::invalid(
            field,
            crate::units::readable(frequency_hz),
            format!("a frequency must lie in (0, {MAX_MEASURED_FREQUENCY_HZ:e}] Hz"),
        ))
    }
}

/// `value` of `field` in `[lo, hi]` `unit`, else the error that names all three.
pub fn within(
    field: impl std::fmt::Display,
    value: f64,
    (lo, hi): (f64, f64),
    unit: &str,
) -> Result<()> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(Error::invalid(
            field.to_string(),
            crate::units::readable(value),
            format!("must lie in [{lo:e}, {hi:e}] {unit}"),
        ))
    }
}

/// `value` of `field` finite with |value| ≤ `max` `unit`.
pub fn magnitude_at_most(
    field: impl std::fmt::Display,
    value: f64,
    max: f64,
    unit: &str,
) -> Result<()> {
    if value.is_finite() && value.abs() <= max {
        Ok(())
    } else {
        Err(Error::invalid(
            field.to_string(),
            crate::units::readable(value),
            format!("must be finite with magnitude at most {max:e} {unit}"),
        ))
    }
}

/// `value` of `field` finite in `[0, max]` `unit`.
pub fn at_most(field: impl std::fmt::Display, value: f64, max: f64, unit: &str) -> Result<()> {
    within(field, value, (0.0, max), unit)
}

/// A warning when `value` of `field` lies outside the `typical` range (`unit`).
pub fn typical(field: &str, value: f64, (lo, hi): (f64, f64), unit: &str) -> Option<String> {
    (!(lo..=hi).contains(&value)).then(|| {
        format!(
            "{field} = {} {unit} lies outside the range of real materials, [{lo:e}, {hi:e}] \
             {unit} (an idealisation?)",
            crate::units::readable(value)
        )
    })
}
