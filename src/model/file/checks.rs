//! Range checks of the model file's numbers and stations, shared by its tables.

use crate::error::{Error, Result};

pub(super) fn positive(field: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(field, v, "must be positive and finite"))
    }
}

/// A station's axial position \[m\] from `position` (a fraction of `length_m`) or `position_m`.
pub(super) fn station(
    field: &str,
    fraction_of_length: Option<f64>,
    metres: Option<f64>,
    length_m: f64,
) -> Result<f64> {
    match (fraction_of_length, metres) {
        (Some(f), None) => {
            fraction(&format!("{field}.position"), f)?;
            Ok(f * length_m)
        }
        (None, Some(x)) if x.is_finite() && (0.0..=length_m).contains(&x) => Ok(x),
        (None, Some(x)) => Err(Error::invalid(
            format!("{field}.position_m"),
            x,
            format!("must lie on the shaft, in [0, {length_m}] m"),
        )),
        _ => Err(Error::invalid(
            format!("{field}.position"),
            "missing or twice",
            "give position (a fraction of the length) or position_m, once",
        )),
    }
}

fn fraction(field: &str, v: f64) -> Result<()> {
    if v.is_finite() && (0.0..=1.0).contains(&v) {
        Ok(())
    } else {
        Err(Error::invalid(
            field,
            v,
            "positions are fractions of the shaft length, in [0, 1]",
        ))
    }
}
