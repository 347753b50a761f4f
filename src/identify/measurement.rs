//! Measured natural frequencies (the `--measured` file, JSON):
//!
//! ```json
//! {"speed_rpm": 0, "relative_std": 0.001, "healthy_hz": [82.3, 82.3, 175.6, 175.6],
//!  "cracked_hz": [81.0, 81.9, 175.0, 175.4]}
//! ```
//!
//! `cracked_hz` (ascending) are matched to the model's lowest modes in order; `healthy_hz`
//! (optional, same length) is the measured baseline of the same rotor, without which the model's
//! own healthy frequencies are the baseline; `relative_std` is the standard deviation of each
//! measured frequency relative to its value.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// The measurement file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Measurements {
    /// Spin speed of the measurement [rpm] (only standstill, 0, is supported so far).
    #[serde(default)]
    pub speed_rpm: f64,
    /// Standard deviation of a measured frequency relative to its value.
    pub relative_std: f64,
    /// Measured frequencies of the healthy rotor [Hz], ascending (optional).
    #[serde(default)]
    pub healthy_hz: Option<Vec<f64>>,
    /// Measured frequencies of the cracked rotor [Hz], ascending.
    pub cracked_hz: Vec<f64>,
}

fn check_list(field: &str, list: &[f64]) -> Result<()> {
    if list.is_empty() {
        return Err(Error::invalid(field, "[]", "give at least one frequency"));
    }
    for (i, f) in list.iter().enumerate() {
        if !(f.is_finite() && *f > 0.0) {
            return Err(Error::invalid(
                format!("{field}[{i}]"),
                f,
                "a frequency must be positive and finite [Hz]",
            ));
        }
        if i > 0 && *f < list[i - 1] {
            return Err(Error::invalid(
                format!("{field}[{i}]"),
                f,
                format!("frequencies must be ascending ({} before it)", list[i - 1]),
            ));
        }
    }
    Ok(())
}

impl Measurements {
    /// Parse JSON text.
    pub fn from_json(text: &str) -> Result<Self> {
        serde_json::from_str(text).map_err(|e| Error::ModelFile(format!("measurements: {e}")))
    }

    /// Read a file.
    pub fn from_path(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::from_json(&text).map_err(|e| match e {
            Error::ModelFile(m) => Error::ModelFile(format!("{}: {m}", path.display())),
            other => other,
        })
    }

    /// Check the values for `unknowns` fitted parameters; returns warnings (a cracked frequency
    /// above the healthy one beyond three standard deviations).
    pub fn validate(&self, unknowns: usize) -> Result<Vec<String>> {
        if !(self.relative_std.is_finite() && self.relative_std > 0.0 && self.relative_std < 1.0) {
            return Err(Error::invalid(
                "relative_std",
                self.relative_std,
                "must lie in (0, 1)",
            ));
        }
        if self.speed_rpm != 0.0 {
            return Err(Error::invalid(
                "speed_rpm",
                self.speed_rpm,
                "only standstill frequencies (speed_rpm = 0) are supported so far",
            ));
        }
        check_list("cracked_hz", &self.cracked_hz)?;
        if self.cracked_hz.len() < unknowns {
            return Err(Error::invalid(
                "cracked_hz",
                format!("{} frequencies", self.cracked_hz.len()),
                format!("at least {unknowns} are needed for {unknowns} unknowns"),
            ));
        }
        let mut warnings = Vec::new();
        if let Some(h) = &self.healthy_hz {
            check_list("healthy_hz", h)?;
            if h.len() != self.cracked_hz.len() {
                return Err(Error::invalid(
                    "healthy_hz",
                    format!("{} frequencies", h.len()),
                    format!("must match cracked_hz ({})", self.cracked_hz.len()),
                ));
            }
            for (i, (c, hh)) in self.cracked_hz.iter().zip(h).enumerate() {
                let sigma = self.relative_std * hh * 2f64.sqrt();
                if c - hh > 3.0 * sigma {
                    warnings.push(format!(
                        "cracked_hz[{i}] = {c} Hz is above healthy_hz[{i}] = {hh} Hz by more \
                         than three standard deviations: a crack never raises a frequency"
                    ));
                }
            }
        }
        Ok(warnings)
    }
}
