//! Order tracks: the 1X, 2X, 3X … vectors of each sensor against speed, as one file format for
//! what `rotorcrack track` measures from signals, what `rotorcrack orders` predicts by harmonic
//! balance, and what `rotorcrack identify --orders` fits.
//!
//! **Convention.** A sensor's kX component is $A\cos(k\varphi(t) + \phi)$ with A =
//! `amplitude_m` (zero to peak, m; peak to peak is 2A) and φ = `phase_deg`; $\varphi$ is the
//! shaft angle, 0 when the keyphasor mark passes the keyphasor, increasing with the rotation
//! (from +Y towards +Z). Bently Nevada's phase lag is −φ (mod 360°). Directions: `v` along +Y,
//! `w` along +Z, the model's axes (gravity along −Y).
//!
//! **CSV** (`*.csv`): a header, then one row per speed, sensor, direction and order:
//! `speed_rpm,sensor,direction,order,amplitude_m,phase_deg,std_m,position_m,change_m`. `std_m`
//! is the standard deviation of each of the vector's two Cartesian parts (0: exact, a model's
//! prediction); `position_m` is the sensor's axial position from the shaft's left end;
//! `change_m` how much the vector changes across its tracking window. The last two may be left
//! out (or empty) in files written by other tools. Lines starting with `#` are skipped.
//!
//! **JSON** (`*.json`): `{"phase_convention", "source", "sensors": [{"name", "position_m"}],
//! "points": [{"speed_rpm", "sensor", "direction", "order", "amplitude_m", "phase_deg",
//! "std_m", "change_m"}]}` (`change_m` optional; and `stability` from `orders`).

use std::path::Path;

use faer::c64;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// The convention every tracks file states (module docs).
pub const PHASE_CONVENTION: &str = "kX component = amplitude_m * cos(k * phi + phase_deg), \
     phi = shaft angle from the keyphasor mark, increasing with rotation (+Y towards +Z); \
     amplitude zero to peak; Bently Nevada phase lag = -phase_deg";

/// Direction of a displacement sensor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Direction {
    /// Along +Y (up; gravity along −Y).
    #[serde(rename = "v")]
    V,
    /// Along +Z.
    #[serde(rename = "w")]
    W,
}

impl Direction {
    /// `v` or `w`.
    pub fn name(self) -> &'static str {
        match self {
            Direction::V => "v",
            Direction::W => "w",
        }
    }

    /// 0 for v, 1 for w (the model's DOF order).
    pub fn index(self) -> usize {
        match self {
            Direction::V => 0,
            Direction::W => 1,
        }
    }

    fn parse(text: &str) -> Option<Self> {
        match text {
            "v" | "V" => Some(Direction::V),
            "w" | "W" => Some(Direction::W),
            _ => None,
        }
    }
}

/// A sensor of the tracks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sensor {
    /// Name, as in `simulate --csv` (`disk1`, `bearing1`, …).
    pub name: String,
    /// Axial position from the shaft's left end \[m\], if known.
    #[serde(default)]
    pub position_m: Option<f64>,
}

/// One order vector.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackPoint {
    /// Spin speed \[rpm\].
    pub speed_rpm: f64,
    /// Sensor name.
    pub sensor: String,
    /// Direction.
    pub direction: Direction,
    /// Order k ≥ 1 (kX).
    pub order: u32,
    /// Amplitude, zero to peak \[m\].
    pub amplitude_m: f64,
    /// Phase \[deg\] (module docs).
    pub phase_deg: f64,
    /// Standard deviation of each Cartesian part of the vector \[m\] (0: exact).
    #[serde(default)]
    pub std_m: f64,
    /// How much the vector changes across its tracking window \[m\] (`track`'s linear
    /// envelope, less the part the noise alone gives the slope; 0: constant or not known). A run-up's vector lags its steady state by about
    /// this much near a resonance, which is what a steady-state model cannot explain.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub change_m: f64,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

impl TrackPoint {
    /// The vector $X = A e^{i\phi}$ (so that the component is $\mathrm{Re}(X e^{ik\varphi})$).
    pub fn vector(&self) -> c64 {
        let p = self.phase_deg.to_radians();
        c64::new(self.amplitude_m * p.cos(), self.amplitude_m * p.sin())
    }
}

/// A speed range where the periodic solution is unstable (Hill's method).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StabilityFlag {
    /// Spin speed \[rpm\].
    pub speed_rpm: f64,
    /// Largest real part of the Floquet exponents \[1/s\] (> 0: the motion grows).
    pub max_floquet_real_1_s: f64,
    /// The periodic solution is stable.
    pub stable: bool,
}

/// Order tracks of one run-up or coast-down (module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OrderTracks {
    /// [`PHASE_CONVENTION`].
    #[serde(default)]
    pub phase_convention: String,
    /// Where the tracks come from (a file and a method, or the model).
    #[serde(default)]
    pub source: String,
    /// The sensors, in the order of their first point.
    #[serde(default)]
    pub sensors: Vec<Sensor>,
    /// The vectors.
    pub points: Vec<TrackPoint>,
    /// Stability of the periodic solution per speed (from the model, if asked).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub stability: Vec<StabilityFlag>,
}

/// The CSV header.
pub const CSV_HEADER: &str =
    "speed_rpm,sensor,direction,order,amplitude_m,phase_deg,std_m,position_m,change_m";

impl OrderTracks {
    /// Tracks with the convention stated.
    pub fn new(source: impl Into<String>, sensors: Vec<Sensor>, points: Vec<TrackPoint>) -> Self {
        Self {
            phase_convention: PHASE_CONVENTION.into(),
            source: source.into(),
            sensors,
            points,
            stability: Vec::new(),
        }
    }

    /// Check every point: finite values, amplitude and σ ≥ 0, order ≥ 1, speed ≥ 0, a named
    /// sensor; the sensor table is completed from the points.
    pub fn validated(mut self, origin: &str) -> Result<Self> {
        for (i, p) in self.points.iter().enumerate() {
            let bad = |what: &str, value: String, why: &str| {
                file_error(origin, format!("point {}: {what} = {value}: {why}", i + 1))
            };
            if !(p.speed_rpm.is_finite() && p.speed_rpm >= 0.0) {
                return Err(bad(
                    "speed_rpm",
                    p.speed_rpm.to_string(),
                    "must be finite and >= 0",
                ));
            }
            if p.sensor.trim().is_empty() {
                return Err(bad("sensor", "\"\"".into(), "must be named"));
            }
            if p.order == 0 {
                return Err(bad(
                    "order",
                    "0".into(),
                    "orders start at 1 (0X, the probe gap, carries no vector)",
                ));
            }
            if !(p.amplitude_m.is_finite() && p.amplitude_m >= 0.0) {
                return Err(bad(
                    "amplitude_m",
                    p.amplitude_m.to_string(),
                    "must be finite and >= 0",
                ));
            }
            if !p.phase_deg.is_finite() {
                return Err(bad("phase_deg", p.phase_deg.to_string(), "must be finite"));
            }
            if !(p.std_m.is_finite() && p.std_m >= 0.0) {
                return Err(bad("std_m", p.std_m.to_string(), "must be finite and >= 0"));
            }
            if !(p.change_m.is_finite() && p.change_m >= 0.0) {
                return Err(bad(
                    "change_m",
                    p.change_m.to_string(),
                    "must be finite and >= 0",
                ));
            }
        }
        for s in &self.sensors {
            if let Some(x) = s.position_m
                && !x.is_finite()
            {
                return Err(file_error(
                    origin,
                    format!("sensor {}: position_m = {x}: must be finite", s.name),
                ));
            }
        }
        for p in &self.points {
            if !self.sensors.iter().any(|s| s.name == p.sensor) {
                self.sensors.push(Sensor {
                    name: p.sensor.clone(),
                    position_m: None,
                });
            }
        }
        Ok(self)
    }

    /// The track of one sensor, direction and order: (speed \[rpm\], vector, σ) sorted by speed.
    pub fn series(&self, sensor: &str, direction: Direction, order: u32) -> Vec<(f64, c64, f64)> {
        let mut out: Vec<(f64, c64, f64)> = self
            .points
            .iter()
            .filter(|p| p.sensor == sensor && p.direction == direction && p.order == order)
            .map(|p| (p.speed_rpm, p.vector(), p.std_m))
            .collect();
        out.sort_by(|a, b| a.0.total_cmp(&b.0));
        out
    }

    /// The orders present, ascending.
    pub fn orders(&self) -> Vec<u32> {
        let mut o: Vec<u32> = self.points.iter().map(|p| p.order).collect();
        o.sort_unstable();
        o.dedup();
        o
    }

    /// The sensor named `name`.
    pub fn sensor(&self, name: &str) -> Option<&Sensor> {
        self.sensors.iter().find(|s| s.name == name)
    }

    /// The CSV text (module docs), numbers in full precision.
    pub fn to_csv(&self) -> String {
        let mut out = String::with_capacity(64 * (self.points.len() + 1));
        out.push_str(CSV_HEADER);
        out.push('\n');
        for p in &self.points {
            let position = self
                .sensor(&p.sensor)
                .and_then(|s| s.position_m)
                .map_or(String::new(), |x| x.to_string());
            out.push_str(&format!(
                "{},{},{},{},{},{},{},{},{}\n",
                p.speed_rpm,
                p.sensor,
                p.direction.name(),
                p.order,
                p.amplitude_m,
                p.phase_deg,
                p.std_m,
                position,
                p.change_m
            ));
        }
        out
    }

    /// Read the CSV text of `origin` (a file name for messages).
    pub fn from_csv(text: &str, origin: &str) -> Result<Self> {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        let (_, header) = lines.next().ok_or_else(|| {
            file_error(
                origin,
                "empty: expected the header ".to_string() + CSV_HEADER,
            )
        })?;
        let names: Vec<&str> = header.split(',').map(|h| h.trim()).collect();
        let column = |name: &str| names.iter().position(|h| *h == name);
        let required = [
            "speed_rpm",
            "sensor",
            "direction",
            "order",
            "amplitude_m",
            "phase_deg",
        ];
        let mut index = [0usize; 6];
        for (i, name) in required.iter().enumerate() {
            index[i] = column(name).ok_or_else(|| {
                file_error(
                    origin,
                    format!("the header has no column `{name}` (expected {CSV_HEADER})"),
                )
            })?;
        }
        let std_col = column("std_m");
        let position_col = column("position_m");
        let change_col = column("change_m");
        let mut points = Vec::new();
        let mut sensors: Vec<Sensor> = Vec::new();
        for (line_no, line) in lines {
            let fields: Vec<&str> = line.split(',').map(|f| f.trim()).collect();
            let at = |what: &str| format!("line {}: {what}", line_no + 1);
            let get = |i: usize| -> Result<&str> {
                fields.get(i).copied().ok_or_else(|| {
                    file_error(
                        origin,
                        at(&format!(
                            "has {} fields, the header {}",
                            fields.len(),
                            names.len()
                        )),
                    )
                })
            };
            let number = |i: usize, name: &str| -> Result<f64> {
                let f = get(i)?;
                f.parse::<f64>()
                    .map_err(|_| file_error(origin, at(&format!("{name} = `{f}` is not a number"))))
            };
            let direction_text = get(index[2])?;
            let direction = Direction::parse(direction_text).ok_or_else(|| {
                file_error(
                    origin,
                    at(&format!("direction = `{direction_text}`: expected v or w")),
                )
            })?;
            let order_text = get(index[3])?;
            let order = order_text.parse::<u32>().map_err(|_| {
                file_error(
                    origin,
                    at(&format!(
                        "order = `{order_text}`: expected a whole number >= 1"
                    )),
                )
            })?;
            let sensor = get(index[1])?.to_string();
            if let Some(pc) = position_col {
                let text = fields.get(pc).copied().unwrap_or("");
                if !text.is_empty() && !sensors.iter().any(|s| s.name == sensor) {
                    let x = text.parse::<f64>().map_err(|_| {
                        file_error(
                            origin,
                            at(&format!("position_m = `{text}` is not a number")),
                        )
                    })?;
                    sensors.push(Sensor {
                        name: sensor.clone(),
                        position_m: Some(x),
                    });
                }
            }
            points.push(TrackPoint {
                speed_rpm: number(index[0], "speed_rpm")?,
                sensor,
                direction,
                order,
                amplitude_m: number(index[4], "amplitude_m")?,
                phase_deg: number(index[5], "phase_deg")?,
                std_m: match std_col {
                    Some(c) if fields.get(c).is_some_and(|f| !f.is_empty()) => number(c, "std_m")?,
                    _ => 0.0,
                },
                change_m: match change_col {
                    Some(c) if fields.get(c).is_some_and(|f| !f.is_empty()) => {
                        number(c, "change_m")?
                    }
                    _ => 0.0,
                },
            });
        }
        if points.is_empty() {
            return Err(file_error(origin, "holds no track points"));
        }
        Self::new(format!("read from {origin}"), sensors, points).validated(origin)
    }

    /// The JSON text.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("tracks serialise")
    }

    /// Read the JSON text of `origin`.
    pub fn from_json(text: &str, origin: &str) -> Result<Self> {
        let tracks: Self = serde_json::from_str(text)
            .map_err(|e| file_error(origin, format!("not a tracks file: {e}")))?;
        if tracks.points.is_empty() {
            return Err(file_error(origin, "holds no track points"));
        }
        tracks.validated(origin)
    }

    /// Read a tracks file, CSV or JSON by its extension.
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.display().to_string(),
            source,
        })?;
        let origin = path.display().to_string();
        match path.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("csv") => Self::from_csv(&text, &origin),
            Some(e) if e.eq_ignore_ascii_case("json") => Self::from_json(&text, &origin),
            _ => Err(file_error(&origin, "a tracks file ends in .csv or .json")),
        }
    }

    /// The text of a file at `path`: CSV for `.csv`, else JSON.
    pub fn text_for(&self, path: &Path) -> String {
        match path.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("csv") => self.to_csv(),
            _ => self.to_json(),
        }
    }
}

/// A tracks file that cannot be used, named.
fn file_error(origin: &str, message: impl std::fmt::Display) -> Error {
    Error::MeasurementFile(format!("{origin}: {message}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> OrderTracks {
        let point = |rpm: f64, sensor: &str, d: Direction, k: u32, a: f64, p: f64| TrackPoint {
            speed_rpm: rpm,
            sensor: sensor.into(),
            direction: d,
            order: k,
            amplitude_m: a,
            phase_deg: p,
            std_m: 1e-9,
            change_m: if k == 2 { 4e-9 } else { 0.0 },
        };
        OrderTracks::new(
            "test",
            vec![
                Sensor {
                    name: "disk1".into(),
                    position_m: Some(0.625),
                },
                Sensor {
                    name: "bearing1".into(),
                    position_m: Some(0.0),
                },
            ],
            vec![
                point(1000.0, "disk1", Direction::V, 1, 1.25e-6, -35.5),
                point(1000.0, "disk1", Direction::W, 2, 3.0e-7, 170.0),
                point(1010.5, "bearing1", Direction::V, 3, 1.0e-8, 0.1),
            ],
        )
    }

    #[test]
    fn csv_and_json_round_trip() {
        let t = sample();
        let csv = OrderTracks::from_csv(&t.to_csv(), "t.csv").unwrap();
        assert_eq!(csv.points, t.points);
        assert_eq!(csv.sensors, t.sensors);
        let json = OrderTracks::from_json(&t.to_json(), "t.json").unwrap();
        assert_eq!(json, t);
    }

    #[test]
    fn bad_rows_are_named() {
        let head = CSV_HEADER;
        for (row, expect) in [
            ("1000,disk1,x,1,1e-6,0,0,", "direction"),
            ("1000,disk1,v,0,1e-6,0,0,", "order"),
            ("1000,disk1,v,1,-1e-6,0,0,", "amplitude_m"),
            ("1000,disk1,v,1,1e-6,nan,0,", "phase_deg"),
            ("1000,disk1,v,1,1e-6,abc,0,", "phase_deg"),
            ("-5,disk1,v,1,1e-6,0,0,", "speed_rpm"),
            ("1000,disk1,v", "fields"),
        ] {
            let e = OrderTracks::from_csv(&format!("{head}\n{row}\n"), "t.csv")
                .unwrap_err()
                .to_string();
            assert!(e.contains(expect), "{row}: {e}");
        }
        assert!(OrderTracks::from_csv("speed_rpm,sensor\n", "t.csv").is_err());
        assert!(OrderTracks::from_csv(&format!("{head}\n"), "t.csv").is_err());
    }
}
