//! `rotorcrack spectrum`: resonance peaks of measured signals (CSV: time, then one column per
//! sensor), with an interpolated frequency and an uncertainty per peak.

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
    /// Draw the spectra with the peaks marked to this .png or .svg file.
    #[arg(long)]
    plot: Option<PathBuf>,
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
        message: e.to_string(),
    })?;
    let file = path.display().to_string();
    let bad = |line: usize, why: String| Error::Io {
        path: format!("{file}:{line}"),
        message: why,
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
    let mut per_sensor: Vec<(String, rotorcrack::signal::Spectrum, Vec<Peak>)> = Vec::new();
    for (name, column) in signals.names.iter().zip(&signals.columns) {
        let (spectrum, peaks) = find_peaks(column, signals.dt, &options)?;
        per_sensor.push((name.clone(), spectrum, peaks));
    }
    let resolution_hz = 1.0 / (signals.dt * signals.columns[0].len() as f64);
    if let Some(path) = &a.plot {
        let mut curves = Vec::new();
        for (name, spectrum, peaks) in &per_sensor {
            curves.push(Profile {
                label: name.clone(),
                points: spectrum
                    .frequencies_hz
                    .iter()
                    .zip(&spectrum.amplitudes)
                    .map(|(f, v)| (*f, v.max(1e-300).log10()))
                    .collect(),
            });
            curves.push(Profile {
                label: format!("{name} peaks"),
                points: peaks
                    .iter()
                    .map(|p| (p.frequency_hz, p.amplitude.max(1e-300).log10()))
                    .collect(),
            });
        }
        plot::panels(
            vec![Panel {
                title: format!("Spectra of {}", a.file.display()),
                x_label: "frequency [Hz]".into(),
                y_label: "log10 amplitude".into(),
                curves,
            }],
            path,
        )?;
    }
    if a.json {
        let sensors: Vec<_> = per_sensor
            .iter()
            .map(|(name, _, peaks)| json!({"name": name, "peaks": peaks}))
            .collect();
        print_json(&json!({
            "file": a.file.display().to_string(),
            "samples": signals.columns[0].len(),
            "sample_interval_s": signals.dt,
            "resolution_hz": resolution_hz,
            "sensors": sensors,
        }));
        return Ok(());
    }
    let mut out = std::io::stdout().lock();
    let _ = writeln!(
        out,
        "{}: {} samples every {} s; resolution {resolution_hz:.4} Hz",
        a.file.display(),
        signals.columns[0].len(),
        signals.dt
    );
    for (name, _, peaks) in &per_sensor {
        let _ = writeln!(out, "{name}:");
        let _ = writeln!(
            out,
            "  {:>14} {:>12} {:>12} {:>10}",
            "frequency_hz", "std_hz", "amplitude", "snr"
        );
        for p in peaks {
            let _ = writeln!(
                out,
                "  {:>14.5} {:>12.2e} {:>12.4e} {:>10.3e}",
                p.frequency_hz, p.std_hz, p.amplitude, p.snr
            );
        }
    }
    Ok(())
}
