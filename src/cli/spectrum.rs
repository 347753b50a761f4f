//! `rotorcrack spectrum`: resonance peaks of measured signals (CSV: time, then one column per
//! sensor), with an interpolated frequency and an uncertainty per peak. Peaks at a whole
//! multiple of the running speed are labelled as orders (forced response, not resonances).

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use serde_json::json;

use rotorcrack::plot::{self, Panel, Profile};
use rotorcrack::signal::{Peak, PeakOptions, find_peaks};
use rotorcrack::{Error, Result};

use super::common::*;

#[derive(Args)]
pub struct SpectrumArgs {
    /// CSV file: a header row, then rows of time [s] and one column per sensor (uniform sampling).
    file: PathBuf,
    /// Ignore peaks lower than this fraction of the sensor's largest peak.
    #[arg(long, default_value_t = 0.05)]
    min_relative: f64,
    /// Ignore peaks below this frequency [Hz].
    #[arg(long, default_value_t = 1.0)]
    min_frequency_hz: f64,
    /// Keep at most this many peaks per sensor.
    #[arg(long, default_value_t = 16)]
    max_peaks: usize,
    /// Print one JSON document instead of a table.
    #[arg(long)]
    json: bool,
    /// Read only these columns, comma-separated (default: every sensor column: displacement,
    /// velocity, acceleration and force, i.e. every column but speed, angle, phase, crack
    /// opening and other non-sensor columns).
    #[arg(long, value_delimiter = ',')]
    columns: Vec<String>,
    /// Running speed [rpm] for labelling orders (default: the file's `speed_rad_s` or
    /// `speed_rpm` column, if any; 0: at rest, no orders).
    #[arg(long)]
    speed_rpm: Option<f64>,
    /// Label peaks up to this multiple of the running speed as orders.
    #[arg(long, default_value_t = 10)]
    max_order: u32,
    /// Draw the spectra with the peaks marked to this .png or .svg file (one panel per
    /// quantity).
    #[arg(long)]
    plot: Option<PathBuf>,
}

/// Whether a column holds a sensor signal (displacement, velocity, acceleration, force) rather
/// than the running state (speed, angle, phase, a tacho, a crack's opening, time).
pub fn is_sensor_column(name: &str) -> bool {
    let n = name.trim().to_ascii_lowercase();
    let state = ["speed", "angle", "phase", "opening", "rpm", "tacho", "time"];
    !(state.iter().any(|w| n.contains(w))
        || n.ends_with("_rad")
        || n.ends_with("_rad_s")
        || n.ends_with("_hz"))
}

/// The physical quantity of a sensor column from its unit suffix: (name, unit), e.g.
/// ("displacement", "m") for `disk1_v_m`.
fn quantity(name: &str) -> (&'static str, &'static str) {
    let n = name.trim().to_ascii_lowercase();
    if n.ends_with("_m_s2") {
        ("acceleration", "m/s²")
    } else if n.ends_with("_m_s") {
        ("velocity", "m/s")
    } else if n.ends_with("_m") {
        ("displacement", "m")
    } else if n.ends_with("_n") {
        ("force", "N")
    } else {
        ("signal", "unit of the column")
    }
}

/// The running speed in a signal file: (least, largest) over the record [rpm], from a column
/// `speed_rad_s` (rad/s) or `speed_rpm`.
fn speed_from_columns(signals: &Signals) -> Option<(f64, f64)> {
    signals
        .names
        .iter()
        .zip(&signals.columns)
        .find_map(|(name, column)| {
            let n = name.trim().to_ascii_lowercase();
            let scale = if n == "speed_rad_s" {
                1.0 / RAD_S_PER_RPM
            } else if n == "speed_rpm" {
                1.0
            } else {
                return None;
            };
            let (lo, hi) = column
                .iter()
                .fold((f64::MAX, f64::MIN), |(l, h), v| (l.min(*v), h.max(*v)));
            Some((lo * scale, hi * scale))
        })
}

/// The order of the running speed a peak sits on, if any: n ≥ 1 with |f − n·f_run| within
/// three standard deviations or one bin, widened by n times half the speed's spread.
fn order_of(peak: &Peak, speed_rpm: (f64, f64), resolution_hz: f64, max_order: u32) -> Option<u32> {
    let (lo, hi) = (speed_rpm.0 / 60.0, speed_rpm.1 / 60.0);
    let mid = 0.5 * (lo + hi);
    if mid <= 0.0 {
        return None;
    }
    let n = (peak.frequency_hz / mid).round();
    if !(1.0..=max_order as f64).contains(&n) {
        return None;
    }
    let tolerance = (3.0 * peak.std_hz).max(resolution_hz) + n * 0.5 * (hi - lo);
    ((peak.frequency_hz - n * mid).abs() <= tolerance).then_some(n as u32)
}

/// A parsed signal file: names of the sensors, the sample interval and the columns.
pub struct Signals {
    /// Column names after the time column.
    pub names: Vec<String>,
    /// Sample interval [s].
    pub dt: f64,
    /// One column per sensor.
    pub columns: Vec<Vec<f64>>,
}

/// Read a CSV of time and sensor columns; every failure names the line and column.
pub fn read_signals(path: &PathBuf) -> Result<Signals> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
        path: path.display().to_string(),
        source: e,
    })?;
    let file = path.display().to_string();
    let bad = |line: usize, why: String| Error::Io {
        path: format!("{file}:{line}"),
        // the content, not the reading, is wrong: an invalid-data error with the reason
        source: std::io::Error::new(std::io::ErrorKind::InvalidData, why),
    };
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines
        .next()
        .ok_or_else(|| bad(1, "the file is empty".into()))?;
    let names: Vec<String> = header
        .split(',')
        .skip(1)
        .map(|s| s.trim().to_string())
        .collect();
    if names.is_empty() {
        return Err(bad(
            1,
            "need a time column and at least one sensor column".into(),
        ));
    }
    let mut time = Vec::new();
    let mut columns = vec![Vec::new(); names.len()];
    for (i, line) in lines {
        let cells: Vec<&str> = line.split(',').collect();
        if cells.len() != names.len() + 1 {
            return Err(bad(
                i + 1,
                format!("{} values, the header has {}", cells.len(), names.len() + 1),
            ));
        }
        for (c, cell) in cells.iter().enumerate() {
            let v: f64 = cell
                .trim()
                .parse()
                .map_err(|_| bad(i + 1, format!("column {}: {cell:?} is not a number", c + 1)))?;
            if !v.is_finite() {
                return Err(bad(i + 1, format!("column {}: {v} is not finite", c + 1)));
            }
            if c == 0 {
                time.push(v);
            } else {
                columns[c - 1].push(v);
            }
        }
    }
    if time.len() < 16 {
        return Err(bad(
            1,
            format!("{} samples: at least 16 are needed", time.len()),
        ));
    }
    let dt = (time[time.len() - 1] - time[0]) / (time.len() - 1) as f64;
    if dt.is_nan() || dt <= 0.0 {
        return Err(bad(2, "time must increase".into()));
    }
    for (k, pair) in time.windows(2).enumerate() {
        if ((pair[1] - pair[0]) - dt).abs() > 1e-6 * dt + 1e-12 * pair[1].abs() {
            return Err(bad(
                k + 3,
                format!(
                    "sampling is not uniform: step {} s against a mean of {dt} s",
                    pair[1] - pair[0]
                ),
            ));
        }
    }
    Ok(Signals { names, dt, columns })
}

pub fn run(a: SpectrumArgs) -> Result<()> {
    let signals = read_signals(&a.file)?;
    let options = PeakOptions {
        min_relative: a.min_relative,
        min_frequency_hz: a.min_frequency_hz,
        max_peaks: a.max_peaks,
    };
    for name in &a.columns {
        if !signals.names.iter().any(|n| n == name.trim()) {
            return Err(Error::invalid(
                "--columns",
                name,
                format!("the file's columns are {}", signals.names.join(", ")),
            ));
        }
    }
    let chosen: Vec<usize> = (0..signals.names.len())
        .filter(|&i| {
            let name = &signals.names[i];
            if a.columns.is_empty() {
                is_sensor_column(name)
            } else {
                a.columns.iter().any(|c| c.trim() == name)
            }
        })
        .collect();
    if chosen.is_empty() {
        return Err(Error::invalid(
            "columns",
            signals.names.join(", "),
            "none is a sensor column (displacement, velocity, acceleration, force); choose with --columns",
        ));
    }
    let speed_rpm = match a.speed_rpm {
        Some(s) => {
            check_speed_rpm("--speed-rpm", s)?;
            Some((s, s))
        }
        None => speed_from_columns(&signals),
    };
    let samples = signals.columns[0].len();
    let resolution_hz = 1.0 / (signals.dt * samples as f64);
    struct Sensor {
        name: String,
        spectrum: rotorcrack::signal::Spectrum,
        peaks: Vec<(Peak, Option<u32>)>,
    }
    let mut sensors: Vec<Sensor> = Vec::new();
    for &i in &chosen {
        let (spectrum, peaks) = find_peaks(&signals.columns[i], signals.dt, &options)?;
        let peaks = peaks
            .into_iter()
            .map(|p| {
                let order = speed_rpm.and_then(|s| order_of(&p, s, resolution_hz, a.max_order));
                (p, order)
            })
            .collect();
        sensors.push(Sensor {
            name: signals.names[i].clone(),
            spectrum,
            peaks,
        });
    }
    let skipped: Vec<&str> = (0..signals.names.len())
        .filter(|i| !chosen.contains(i))
        .map(|i| signals.names[i].as_str())
        .collect();
    if let Some(path) = &a.plot {
        // one panel per quantity; the x range ends a little above the highest peak
        let top_hz = sensors
            .iter()
            .flat_map(|s| s.peaks.iter().map(|(p, _)| p.frequency_hz))
            .fold(0.0, f64::max);
        let top_hz = if top_hz > 0.0 {
            (1.25 * top_hz).min(0.5 / signals.dt)
        } else {
            0.5 / signals.dt
        };
        let mut panels: Vec<Panel> = Vec::new();
        let mut kinds: Vec<(&str, &str)> = Vec::new();
        let mut peak_marks: Vec<Vec<(f64, f64)>> = Vec::new();
        for s in &sensors {
            let kind = quantity(&s.name);
            let k = match kinds.iter().position(|q| *q == kind) {
                Some(k) => k,
                None => {
                    kinds.push(kind);
                    panels.push(Panel {
                        title: format!("{} spectra", kind.0),
                        x_label: "frequency [Hz]".into(),
                        y_label: format!("log10 amplitude [{}]", kind.1),
                        curves: Vec::new(),
                    });
                    peak_marks.push(Vec::new());
                    kinds.len() - 1
                }
            };
            let log = |v: f64| v.max(1e-300).log10();
            panels[k].curves.push(Profile {
                markers: false,
                look: None,
                label: s.name.clone(),
                points: s
                    .spectrum
                    .frequencies_hz
                    .iter()
                    .zip(&s.spectrum.amplitudes)
                    .filter(|(f, _)| **f <= top_hz)
                    .map(|(f, v)| (*f, log(*v)))
                    .collect(),
            });
            for (p, _) in &s.peaks {
                peak_marks[k].push((p.frequency_hz, log(p.amplitude)));
            }
        }
        // one marker series per panel for the peaks of all its sensors
        for (panel, marks) in panels.iter_mut().zip(peak_marks) {
            if !marks.is_empty() {
                panel.curves.push(Profile {
                    markers: true,
                    look: None,
                    label: "peaks found".into(),
                    points: marks,
                });
            }
        }
        plot::panels(panels, path)?;
    }
    let speed_json = speed_rpm.map(|(lo, hi)| {
        if hi - lo <= 0.01 * hi.max(1e-300) {
            json!({"speed_rpm": 0.5 * (lo + hi)})
        } else {
            json!({"speed_rpm_range": [lo, hi]})
        }
    });
    if a.json {
        let out: Vec<_> = sensors
            .iter()
            .map(|s| {
                let peaks: Vec<_> = s
                    .peaks
                    .iter()
                    .map(|(p, order)| {
                        let mut v = serde_json::to_value(p).unwrap_or_default();
                        if let (Some(n), Some(map)) = (order, v.as_object_mut()) {
                            map.insert("order".into(), json!(n));
                        }
                        v
                    })
                    .collect();
                json!({"name": s.name, "peaks": peaks})
            })
            .collect();
        let mut doc = json!({
            "file": a.file.display().to_string(),
            "samples": samples,
            "sample_interval_s": signals.dt,
            "resolution_hz": resolution_hz,
            "columns_skipped": skipped,
            "sensors": out,
        });
        if let (Some(extra), Some(map)) = (
            speed_json.as_ref().and_then(|v| v.as_object()),
            doc.as_object_mut(),
        ) {
            for (k, v) in extra {
                map.insert(k.clone(), v.clone());
            }
        }
        print_json(&doc);
        return Ok(());
    }
    let mut out = std::io::stdout().lock();
    let _ = writeln!(
        out,
        "{}: {samples} samples every {:.6e} s; resolution {resolution_hz:.4} Hz",
        a.file.display(),
        signals.dt
    );
    match speed_rpm {
        Some((lo, hi)) if hi > 0.0 => {
            let range = if hi - lo <= 0.01 * hi {
                format!("{:.1} rpm", 0.5 * (lo + hi))
            } else {
                format!("{lo:.1}…{hi:.1} rpm (changing)")
            };
            let _ = writeln!(
                out,
                "running speed {range}: peaks at n × running speed are orders (forced response), not resonances"
            );
        }
        _ => {}
    }
    if !skipped.is_empty() {
        let why = if a.columns.is_empty() {
            "not sensor columns, left out"
        } else {
            "not chosen by --columns"
        };
        let _ = writeln!(out, "{why}: {}", skipped.join(", "));
    }
    for s in &sensors {
        let _ = writeln!(out, "{}:", s.name);
        let _ = writeln!(
            out,
            "  {:>14} {:>12} {:>12} {:>10}  kind",
            "frequency_hz", "std_hz", "amplitude", "snr"
        );
        for (p, order) in &s.peaks {
            let kind = match order {
                Some(n) => format!("order {n} ({n}X)"),
                None => "resonance".into(),
            };
            let _ = writeln!(
                out,
                "  {:>14.5} {:>12.2e} {:>12.4e} {:>10.3e}  {kind}",
                p.frequency_hz, p.std_hz, p.amplitude, p.snr
            );
        }
    }
    Ok(())
}
