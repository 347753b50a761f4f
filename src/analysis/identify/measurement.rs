//! Measured natural frequencies (the `--measured` file, JSON), in one of three forms.
//!
//! **Minimal** (frequencies of the lowest modes at one speed, one relative uncertainty):
//! ```json
//! {"speed_rpm": 0, "relative_std": 0.001, "healthy_hz": [82.3, 82.3, 175.6, 175.6],
//!  "cracked_hz": [81.0, 81.9, 175.0, 175.4]}
//! ```
//! `cracked_hz` (ascending) are matched to the model's lowest modes in order; `healthy_hz`
//! (optional, same length) is the measured baseline of the same rotor, without which the model's
//! own healthy frequencies are the baseline.
//!
//! **Full** (each peak on its own: its uncertainty, the bending plane or whirl it was seen in,
//! the speed it was measured at):
//! ```json
//! {"relative_std": 0.001,
//!  "peaks": [{"cracked_hz": 81.0, "healthy_hz": 82.3, "std_hz": 0.05, "plane": "V"},
//!            {"cracked_hz": 81.9, "plane": "H"},
//!            {"cracked_hz": 80.1, "speed_rpm": 3000, "whirl": "backward"}]}
//! ```
//! `std_hz` (optional, else `relative_std` × the frequency) applies to `cracked_hz` and to
//! `healthy_hz`. At each speed the peaks carrying a `plane` (`"V"`: motion along Y, `"H"`: along
//! Z) or a `whirl` (`"forward"`/`"backward"`, spinning only) are matched in ascending order to the
//! model's modes with that label; the peaks without a label to the lowest modes in order. A
//! speed's peaks must be all labelled or all unlabelled. A peak's `mode` (1-based, among the
//! modes of its label) pins it to that mode; without it, the peaks are paired with the healthy
//! model's modes of their label nearest in frequency, in order (so a mode the test missed, e.g.
//! one with a node where the rotor was struck, is skipped rather than shifting every later
//! pairing).
//!
//! **Spectrum**: the JSON that `rotorcrack spectrum --json` prints (`sensors[].peaks[]` with
//! `frequency_hz` and `std_hz`). Sensors named `v`/`y` (or ending in `.v…`, `_v`, `_y`) give
//! V-plane peaks, `w`/`z` H-plane peaks; otherwise the peaks of all sensors are merged (one
//! resonance seen by two sensors counts once). A spectrum is taken to be of the standing rotor
//! (an impact or free-decay test).

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::analysis::modal::{Plane, Whirl};
use crate::error::{Error, Result};

/// One measured resonance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeasuredPeak {
    /// Frequency of the cracked rotor \[Hz\].
    pub cracked_hz: f64,
    /// Frequency of the healthy rotor \[Hz\], if measured.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub healthy_hz: Option<f64>,
    /// Standard deviation of the frequencies \[Hz\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub std_hz: Option<f64>,
    /// Bending plane of the mode (standstill).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plane: Option<PlaneLabel>,
    /// Whirl direction of the mode (spinning).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub whirl: Option<WhirlLabel>,
    /// Spin speed of the measurement \[rpm\].
    #[serde(default)]
    pub speed_rpm: f64,
    /// Which mode of its kind the peak is (1-based: the n-th V-plane mode for a `"V"` peak, the
    /// n-th mode overall for an unlabelled one). Absent: each peak is paired with the healthy
    /// model's mode of its kind nearest in frequency, keeping the peaks' order (a mode the test
    /// did not excite is skipped).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mode: Option<usize>,
}

/// Bending plane of a measured peak.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum PlaneLabel {
    /// Motion along Y.
    V,
    /// Motion along Z.
    H,
}

/// Whirl direction of a measured peak.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WhirlLabel {
    /// With the spin.
    Forward,
    /// Against the spin.
    Backward,
}

/// The measurement file (minimal or full form; see the module documentation).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Measurements {
    /// Spin speed of the minimal form's frequencies \[rpm\].
    #[serde(default)]
    pub speed_rpm: f64,
    /// Standard deviation of a measured frequency relative to its value (the default of
    /// peaks without `std_hz`).
    pub relative_std: f64,
    /// Measured frequencies of the healthy rotor \[Hz\], ascending (minimal form, optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub healthy_hz: Option<Vec<f64>>,
    /// Measured frequencies of the cracked rotor \[Hz\], ascending (minimal form).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub cracked_hz: Vec<f64>,
    /// The peaks one by one (full form).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub peaks: Vec<MeasuredPeak>,
    /// What reading the file left out and why (not part of the file).
    #[serde(skip)]
    pub notes: Vec<String>,
}

/// What the `spectrum --json` output holds that identification reads.
#[derive(Debug, Deserialize)]
struct SpectrumFile {
    sensors: Vec<SpectrumSensor>,
    #[serde(default)]
    speed_rpm: Option<f64>,
    #[serde(default)]
    speed_rpm_range: Option<[f64; 2]>,
}

#[derive(Debug, Deserialize)]
struct SpectrumSensor {
    name: String,
    peaks: Vec<SpectrumPeak>,
}

#[derive(Debug, Deserialize)]
struct SpectrumPeak {
    frequency_hz: f64,
    std_hz: f64,
    #[serde(default)]
    order: Option<u32>,
}

/// Plane of a sensor from its name, if the name says: one of its `.`/`_`-separated words is
/// `v`/`y` or their derivatives `vdot`/`vddot` (V), or `w`/`z`/`wdot`/`wddot` (H), and not
/// both: `disk.v_m`, `disk1_vdot_m_s`, `bearing2_force_w_n`.
fn sensor_plane(name: &str) -> Option<PlaneLabel> {
    let n = name.trim().to_ascii_lowercase();
    let mut plane = None;
    for word in n.split(['.', '_']) {
        let this = match word {
            "v" | "y" | "vdot" | "vddot" => PlaneLabel::V,
            "w" | "z" | "wdot" | "wddot" => PlaneLabel::H,
            _ => continue,
        };
        if plane.is_some_and(|p| p != this) {
            return None;
        }
        plane = Some(this);
    }
    plane
}

impl Measurements {
    /// Parse JSON text: a measurement file (minimal or full form) or `spectrum --json` output.
    pub fn from_json(text: &str) -> Result<Self> {
        let value: serde_json::Value =
            serde_json::from_str(text).map_err(|e| Error::MeasurementFile(e.to_string()))?;
        if value.get("sensors").is_some() {
            let spectrum: SpectrumFile = serde_json::from_value(value)
                .map_err(|e| Error::MeasurementFile(format!("(spectrum output) {e}")))?;
            return Self::from_spectrum(spectrum);
        }
        serde_json::from_value(value).map_err(|e| Error::MeasurementFile(e.to_string()))
    }

    fn from_spectrum(s: SpectrumFile) -> Result<Self> {
        if let Some([lo, hi]) = s.speed_rpm_range {
            return Err(Error::MeasurementFile(format!(
                "the spectrum was taken while the speed changed ({lo:.1}…{hi:.1} rpm): its peaks \
                 belong to no one speed; use a record at constant speed or at rest (a tap test: \
                 `rotorcrack simulate --tap`)"
            )));
        }
        let speed_rpm = s.speed_rpm.unwrap_or(0.0);
        if !(0.0..=crate::physical_ranges::MAX_SPEED_RPM).contains(&speed_rpm) {
            return Err(Error::MeasurementFile(format!(
                "speed_rpm {} {SPEED_RANGE}",
                crate::units::readable(speed_rpm)
            )));
        }
        let mut orders: Vec<u32> = Vec::new();
        let mut total = 0;
        let sensors: Vec<(String, Vec<(f64, f64)>)> = s
            .sensors
            .into_iter()
            .map(|x| {
                total += x.peaks.len();
                let mut kept = Vec::new();
                for p in &x.peaks {
                    match p.order {
                        Some(n) => orders.push(n),
                        None => kept.push((p.frequency_hz, p.std_hz)),
                    }
                }
                (x.name, kept)
            })
            .collect();
        orders.sort_unstable();
        orders.dedup();
        let listed = || {
            orders
                .iter()
                .map(|n| format!("{n}X"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let mut out = Self::from_sensor_peaks(&sensors);
        if out.peaks.is_empty() {
            return Err(Error::MeasurementFile(if orders.is_empty() {
                "the spectrum has no peaks".to_string()
            } else {
                format!(
                    "all {total} peaks of the spectrum sit on orders of the running speed \
                     ({}): they are the forced response to unbalance and breathing, not \
                     resonances, and say nothing identification can fit; record a tap test \
                     (`rotorcrack simulate --tap`, or an impact test on the machine) or a \
                     coast-down's resonances",
                    listed()
                )
            }));
        }
        if speed_rpm > 0.0 {
            for p in &mut out.peaks {
                p.plane = None;
                p.speed_rpm = speed_rpm;
            }
        }
        if !orders.is_empty() {
            out.notes.push(format!(
                "left out the spectrum's peaks on orders of the running speed ({}): forced \
                 response, not resonances",
                listed()
            ));
        }
        Ok(out)
    }

    /// Standstill measurements from the resonance peaks of several sensors: (sensor name,
    /// [(frequency \[Hz\], standard deviation \[Hz\])]). Sensor names give the plane as in a
    /// spectrum file (see the module documentation); one resonance seen by several sensors of a
    /// plane (or of all, when unlabelled) counts once.
    pub fn from_sensor_peaks(sensors: &[(String, Vec<(f64, f64)>)]) -> Self {
        let mut peaks: Vec<MeasuredPeak> = Vec::new();
        let labelled = sensors.iter().all(|(name, _)| sensor_plane(name).is_some());
        for (name, found) in sensors {
            let plane = if labelled { sensor_plane(name) } else { None };
            for &(frequency_hz, std_hz) in found {
                let duplicate = peaks.iter().any(|q| {
                    q.plane == plane
                        && (q.cracked_hz - frequency_hz).abs()
                            <= 3.0 * (q.std_hz.unwrap_or(0.0).hypot(std_hz))
                });
                if !duplicate {
                    peaks.push(MeasuredPeak {
                        cracked_hz: frequency_hz,
                        healthy_hz: None,
                        std_hz: Some(std_hz),
                        plane,
                        whirl: None,
                        speed_rpm: 0.0,
                        mode: None,
                    });
                }
            }
        }
        peaks.sort_by(|a, b| a.cracked_hz.total_cmp(&b.cracked_hz));
        Self {
            relative_std: 1e-3,
            peaks,
            ..Self::default()
        }
    }

    /// Read a file.
    pub fn from_path(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: path.display().to_string(),
            source: e,
        })?;
        Self::from_json(&text).map_err(|e| match e {
            Error::MeasurementFile(m) => Error::MeasurementFile(format!("{}: {m}", path.display())),
            other => other,
        })
    }

    /// Every peak, the minimal form's lists turned into unlabelled peaks at `speed_rpm`.
    pub fn all_peaks(&self) -> Vec<MeasuredPeak> {
        let mut out: Vec<MeasuredPeak> = self
            .cracked_hz
            .iter()
            .enumerate()
            .map(|(i, c)| MeasuredPeak {
                cracked_hz: *c,
                healthy_hz: self.healthy_hz.as_ref().and_then(|h| h.get(i).copied()),
                std_hz: None,
                plane: None,
                whirl: None,
                speed_rpm: self.speed_rpm,
                mode: None,
            })
            .collect();
        out.extend(self.peaks.iter().cloned());
        out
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
        if !self.cracked_hz.is_empty() {
            check_list("cracked_hz", &self.cracked_hz)?;
        }
        if let Some(h) = &self.healthy_hz {
            check_list("healthy_hz", h)?;
            if h.len() != self.cracked_hz.len() {
                return Err(Error::invalid(
                    "healthy_hz",
                    format!("{} frequencies", h.len()),
                    format!("must match cracked_hz ({})", self.cracked_hz.len()),
                ));
            }
        }
        for (i, p) in self.peaks.iter().enumerate() {
            let field = |name: &str| format!("peaks[{i}].{name}");
            for (name, v) in [
                ("cracked_hz", Some(p.cracked_hz)),
                ("healthy_hz", p.healthy_hz),
            ] {
                if let Some(v) = v {
                    crate::physical_ranges::measured_frequency(&field(name), v)?;
                }
            }
            if let Some(s) = p.std_hz
                && !(s.is_finite() && s > 0.0)
            {
                return Err(Error::invalid(field("std_hz"), s, "must be positive"));
            }
            if !(0.0..=crate::physical_ranges::MAX_SPEED_RPM).contains(&p.speed_rpm) {
                return Err(Error::invalid(field("speed_rpm"), p.speed_rpm, SPEED_RANGE));
            }
            if p.whirl.is_some() && p.speed_rpm == 0.0 {
                return Err(Error::invalid(
                    field("whirl"),
                    "forward/backward",
                    "a whirl direction needs a spinning rotor (speed_rpm > 0)",
                ));
            }
            if p.plane.is_some() && p.whirl.is_some() {
                return Err(Error::invalid(
                    field("plane"),
                    "both plane and whirl",
                    "give one label per peak",
                ));
            }
        }
        if !(0.0..=crate::physical_ranges::MAX_SPEED_RPM).contains(&self.speed_rpm) {
            return Err(Error::invalid("speed_rpm", self.speed_rpm, SPEED_RANGE));
        }
        let peaks = self.all_peaks();
        if peaks.is_empty() {
            return Err(Error::invalid(
                "cracked_hz",
                "[]",
                "give at least one frequency (cracked_hz or peaks)",
            ));
        }
        if peaks.len() < unknowns {
            return Err(Error::invalid(
                "cracked_hz",
                format!("{} frequencies", peaks.len()),
                format!("at least {unknowns} are needed for {unknowns} unknowns"),
            ));
        }
        // one speed: all labelled or none
        for p in &peaks {
            let same: Vec<&MeasuredPeak> = peaks
                .iter()
                .filter(|q| q.speed_rpm == p.speed_rpm)
                .collect();
            let labelled = same
                .iter()
                .filter(|q| q.plane.is_some() || q.whirl.is_some())
                .count();
            if labelled != 0 && labelled != same.len() {
                return Err(Error::invalid(
                    "peaks",
                    format!("{} rpm", p.speed_rpm),
                    "label every peak of a speed (plane or whirl) or none",
                ));
            }
        }
        // mode numbers: from 1, one peak per mode of a kind at a speed
        for (i, p) in peaks.iter().enumerate() {
            let Some(m) = p.mode else { continue };
            if m == 0 {
                return Err(Error::invalid(
                    format!("peaks[{i}].mode"),
                    0,
                    "mode numbers count from 1 (the lowest mode of the peak's kind)",
                ));
            }
            if peaks[..i].iter().any(|q| {
                q.mode == Some(m)
                    && q.speed_rpm == p.speed_rpm
                    && q.plane == p.plane
                    && q.whirl == p.whirl
            }) {
                return Err(Error::invalid(
                    format!("peaks[{i}].mode"),
                    m,
                    "another peak of the same kind and speed is already that mode",
                ));
            }
        }
        let mut warnings = self.notes.clone();
        let minimal = self.cracked_hz.len();
        for (i, p) in peaks.iter().enumerate() {
            if let Some(h) = p.healthy_hz {
                let sigma = self.std_of(p) * 2f64.sqrt();
                if p.cracked_hz - h > 3.0 * sigma {
                    let (c, hh) = if i < minimal {
                        (format!("cracked_hz[{i}]"), format!("healthy_hz[{i}]"))
                    } else {
                        let j = i - minimal;
                        (
                            format!("peaks[{j}].cracked_hz"),
                            format!("peaks[{j}].healthy_hz"),
                        )
                    };
                    warnings.push(format!(
                        "{c} = {} Hz is above {hh} = {h} Hz by more than three standard \
                         deviations: a crack never raises a frequency",
                        p.cracked_hz
                    ));
                }
            }
        }
        Ok(warnings)
    }

    /// Standard deviation of a peak's frequency \[Hz\].
    pub fn std_of(&self, p: &MeasuredPeak) -> f64 {
        p.std_hz.unwrap_or(self.relative_std * p.cracked_hz)
    }
}

/// The reason a measurement's speed is refused.
const SPEED_RANGE: &str = "must lie in [0, 1e6] rpm";

fn check_list(field: &str, list: &[f64]) -> Result<()> {
    for (i, f) in list.iter().enumerate() {
        crate::physical_ranges::measured_frequency(&format!("{field}[{i}]"), *f)?;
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

/// A model mode's labels for matching: does it count as a V-plane / H-plane mode, and its whirl.
pub(crate) fn plane_of(plane: Option<Plane>, polarisation_deg: Option<f64>) -> Option<PlaneLabel> {
    match (plane, polarisation_deg) {
        (Some(Plane::V), _) => Some(PlaneLabel::V),
        (Some(Plane::H), _) => Some(PlaneLabel::H),
        (_, Some(deg)) => {
            // nearer to Y (0°/180°) than to Z (90°)
            let d = deg.rem_euclid(180.0);
            Some(if !(45.0..135.0).contains(&d) {
                PlaneLabel::V
            } else {
                PlaneLabel::H
            })
        }
        _ => None,
    }
}

/// Whirl label of a model mode.
pub(crate) fn whirl_of(w: Whirl) -> Option<WhirlLabel> {
    match w {
        Whirl::Forward => Some(WhirlLabel::Forward),
        Whirl::Backward => Some(WhirlLabel::Backward),
        Whirl::None => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sensor_names_give_planes() {
        for (n, p) in [
            ("v", Some(PlaneLabel::V)),
            ("disk.v_m", Some(PlaneLabel::V)),
            ("Y", Some(PlaneLabel::V)),
            ("w", Some(PlaneLabel::H)),
            ("disk.w_m", Some(PlaneLabel::H)),
            ("z", Some(PlaneLabel::H)),
            ("accel1", None),
            ("velocity", None),
        ] {
            assert_eq!(sensor_plane(n), p, "{n}");
        }
    }

    #[test]
    fn spectrum_output_is_read_with_planes_and_duplicates_merged() {
        let text = r#"{"file": "x.csv", "samples": 100, "sensors": [
            {"name": "disk.v_m", "peaks": [{"frequency_hz": 80.0, "std_hz": 0.01, "amplitude": 1, "snr": 9}]},
            {"name": "disk.w_m", "peaks": [{"frequency_hz": 81.0, "std_hz": 0.01, "amplitude": 1, "snr": 9},
                                           {"frequency_hz": 300.0, "std_hz": 0.05, "amplitude": 1, "snr": 9}]}]}"#;
        let m = Measurements::from_json(text).unwrap();
        assert_eq!(m.peaks.len(), 3);
        assert_eq!(m.peaks[0].plane, Some(PlaneLabel::V));
        assert_eq!(m.peaks[1].plane, Some(PlaneLabel::H));
        let unlabelled = text.replace("disk.v_m", "a").replace("disk.w_m", "b");
        let text2 = unlabelled.replace("81.0", "80.005");
        let m = Measurements::from_json(&text2).unwrap();
        assert_eq!(m.peaks.len(), 2, "{:?}", m.peaks);
        assert!(m.peaks.iter().all(|p| p.plane.is_none()));
    }
}
