//! `[[bearing]]`: linear bearings and seals, constant or tabulated over speed, and their
//! conversion to a [`Bearing`].

use nalgebra::Matrix2;
use serde::{Deserialize, Serialize};

use crate::element::bearing::{Bearing, BearingCoefficients};
use crate::error::{Error, Result};
use crate::units::rad_s_of_rpm;

/// A bearing coefficient: one number, or one number per entry of `speeds_rpm`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Coefficient {
    /// Speed-independent value.
    Value(f64),
    /// Values at the speeds of `speeds_rpm`.
    Table(Vec<f64>),
}

impl Default for Coefficient {
    fn default() -> Self {
        Coefficient::Value(0.0)
    }
}

/// `[[bearing]]`; omitted coefficients are 0.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BearingSpec {
    /// Position as a fraction of the shaft length (or `position_m`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<f64>,
    /// Position from the left end \[m\] (instead of `position`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position_m: Option<f64>,
    /// Speeds \[rpm\] of a coefficient table (strictly increasing); coefficients given as arrays
    /// are interpolated as ROSS does (linear, quadratic, then a cubic spline through the
    /// points) and extrapolated outside the table, with a warning.
    #[serde(default)]
    pub speeds_rpm: Option<Vec<f64>>,
    /// $k_{vv}$ [N/m].
    #[serde(default)]
    pub kvv_n_m: Coefficient,
    /// $k_{vw}$ [N/m].
    #[serde(default)]
    pub kvw_n_m: Coefficient,
    /// $k_{wv}$ [N/m].
    #[serde(default)]
    pub kwv_n_m: Coefficient,
    /// $k_{ww}$ [N/m].
    #[serde(default)]
    pub kww_n_m: Coefficient,
    /// $c_{vv}$ [N s/m].
    #[serde(default)]
    pub cvv_ns_m: Coefficient,
    /// $c_{vw}$ [N s/m].
    #[serde(default)]
    pub cvw_ns_m: Coefficient,
    /// $c_{wv}$ [N s/m].
    #[serde(default)]
    pub cwv_ns_m: Coefficient,
    /// $c_{ww}$ [N s/m].
    #[serde(default)]
    pub cww_ns_m: Coefficient,
    /// Added mass $m_{vv}$ \[kg\] (one value, or one per table speed).
    #[serde(default)]
    pub mvv_kg: Coefficient,
    /// Added mass $m_{vw}$ \[kg\].
    #[serde(default)]
    pub mvw_kg: Coefficient,
    /// Added mass $m_{wv}$ \[kg\].
    #[serde(default)]
    pub mwv_kg: Coefficient,
    /// Added mass $m_{ww}$ \[kg\].
    #[serde(default)]
    pub mww_kg: Coefficient,
    /// `"bearing"` (default) or `"seal"`: the same element (coefficients to a rigid casing);
    /// the kind is kept for output and export.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kind: Option<String>,
}

impl BearingSpec {
    pub(super) fn build(&self, i: usize) -> Result<Bearing> {
        let names = [
            "kvv_n_m", "kvw_n_m", "kwv_n_m", "kww_n_m", "cvv_ns_m", "cvw_ns_m", "cwv_ns_m",
            "cww_ns_m",
        ];
        let coefs = [
            &self.kvv_n_m,
            &self.kvw_n_m,
            &self.kwv_n_m,
            &self.kww_n_m,
            &self.cvv_ns_m,
            &self.cvw_ns_m,
            &self.cwv_ns_m,
            &self.cww_ns_m,
        ];
        let rows = match &self.speeds_rpm {
            None => 1,
            Some(s) => {
                if s.is_empty() {
                    return Err(Error::invalid(
                        format!("bearing[{i}].speeds_rpm"),
                        "[]",
                        "give at least one speed",
                    ));
                }
                for w in s.windows(2) {
                    if w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater) {
                        return Err(Error::invalid(
                            format!("bearing[{i}].speeds_rpm"),
                            format!("{s:?}"),
                            "must be strictly increasing",
                        ));
                    }
                }
                if s.iter().any(|v| !v.is_finite() || *v < 0.0) {
                    return Err(Error::invalid(
                        format!("bearing[{i}].speeds_rpm"),
                        format!("{s:?}"),
                        "speeds must be finite and >= 0",
                    ));
                }
                s.len()
            }
        };
        let mut table = vec![[0.0f64; 8]; rows];
        for (c, (name, coef)) in names.iter().zip(coefs).enumerate() {
            match coef {
                Coefficient::Value(v) => {
                    if !v.is_finite() {
                        return Err(Error::invalid(
                            format!("bearing[{i}].{name}"),
                            v,
                            "must be finite",
                        ));
                    }
                    table.iter_mut().for_each(|row| row[c] = *v);
                }
                Coefficient::Table(vals) => {
                    if self.speeds_rpm.is_none() {
                        return Err(Error::invalid(
                            format!("bearing[{i}].{name}"),
                            format!("{vals:?}"),
                            "an array needs `speeds_rpm` of the same length",
                        ));
                    }
                    if vals.len() != rows {
                        return Err(Error::invalid(
                            format!("bearing[{i}].{name}"),
                            format!("{} values", vals.len()),
                            format!("needs {rows} values, one per entry of speeds_rpm"),
                        ));
                    }
                    if let Some(bad) = vals.iter().find(|v| !v.is_finite()) {
                        return Err(Error::invalid(
                            format!("bearing[{i}].{name}"),
                            bad,
                            "must be finite",
                        ));
                    }
                    table.iter_mut().zip(vals).for_each(|(row, v)| row[c] = *v);
                }
            }
        }
        let coefficients: Vec<BearingCoefficients> = table
            .iter()
            .map(|r| BearingCoefficients {
                stiffness_n_m: Matrix2::new(r[0], r[1], r[2], r[3]),
                damping_ns_m: Matrix2::new(r[4], r[5], r[6], r[7]),
            })
            .collect();
        let speeds_rad_s = self
            .speeds_rpm
            .as_ref()
            .map(|s| s.iter().map(|&v| rad_s_of_rpm(v)).collect())
            .unwrap_or_default();
        // added mass: constant, or one value per table speed
        let mut mass = [0.0; 4];
        let mut mass_table: Vec<[f64; 4]> = Vec::new();
        for (k, (name, coef)) in [
            ("mvv_kg", &self.mvv_kg),
            ("mvw_kg", &self.mvw_kg),
            ("mwv_kg", &self.mwv_kg),
            ("mww_kg", &self.mww_kg),
        ]
        .into_iter()
        .enumerate()
        {
            let values: Vec<f64> = match coef {
                Coefficient::Value(v) => vec![*v],
                Coefficient::Table(vals) => {
                    if self.speeds_rpm.is_none() || vals.len() != rows {
                        return Err(Error::invalid(
                            format!("bearing[{i}].{name}"),
                            format!("{} values", vals.len()),
                            format!("an array needs speeds_rpm and {rows} values, one per speed"),
                        ));
                    }
                    vals.clone()
                }
            };
            if let Some(bad) = values.iter().find(|v| !v.is_finite()) {
                return Err(Error::invalid(
                    format!("bearing[{i}].{name}"),
                    bad,
                    "must be finite",
                ));
            }
            if values.windows(2).all(|w| w[0] == w[1]) {
                mass[k] = values[0];
            } else {
                if mass_table.is_empty() {
                    mass_table = vec![[0.0; 4]; rows];
                }
                for (row, v) in mass_table.iter_mut().zip(&values) {
                    row[k] = *v;
                }
            }
        }
        // a table holds every entry: the constant ones repeat
        for row in mass_table.iter_mut() {
            for k in 0..4 {
                if mass[k] != 0.0 {
                    row[k] = mass[k];
                }
            }
        }
        if let Some(kind) = &self.kind
            && kind != "bearing"
            && kind != "seal"
        {
            return Err(Error::invalid(
                format!("bearing[{i}].kind"),
                kind,
                "expected \"bearing\" or \"seal\"",
            ));
        }
        Ok(Bearing {
            speeds_rad_s,
            coefficients,
            mass_kg: Matrix2::new(mass[0], mass[1], mass[2], mass[3]),
            mass_table_kg: mass_table
                .iter()
                .map(|m| Matrix2::new(m[0], m[1], m[2], m[3]))
                .collect(),
        })
    }
}
