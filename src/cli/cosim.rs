//! `rotorcrack cosim`: run any FMI 2.0 co-simulation FMU (ours or another's) with the project's
//! own master (`fmu/master`, libloading), without Python.

use std::path::PathBuf;

use clap::Args;

use rotorcrack::{Error, Result};

use super::common::*;

#[derive(Args)]
pub struct CosimArgs {
    /// The .fmu file.
    fmu: PathBuf,
    /// Stop time [s] (default: the FMU's DefaultExperiment).
    #[arg(long)]
    stop_time: Option<f64>,
    /// Communication step [s] (default: the FMU's DefaultExperiment).
    #[arg(long)]
    step: Option<f64>,
    /// Spin speed [rpm]: sets the input `speed_rad_s` (an error if the FMU has none).
    #[arg(long)]
    speed_rpm: Option<f64>,
    /// Set a parameter or input before initialisation, NAME=VALUE (repeat for several).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
    /// Write time and every output as CSV (`-`: to standard output). Without it, a summary of
    /// each output (final value, least, largest) is printed.
    #[arg(long)]
    csv: Option<PathBuf>,
}

fn fmi_err(e: fmi_master::Error) -> Error {
    Error::Unsolvable {
        reason: e.to_string(),
        source: Some(Box::new(e)),
    }
}

pub fn run(a: CosimArgs) -> Result<()> {
    let fmu = fmi_master::Fmu::open(&a.fmu).map_err(fmi_err)?;
    let (_, de_stop, de_step) = fmu.description.default_experiment;
    let stop = a.stop_time.or(de_stop).ok_or_else(|| {
        Error::invalid(
            "--stop-time",
            "missing",
            "the FMU has no DefaultExperiment stopTime",
        )
    })?;
    let step = a.step.or(de_step).unwrap_or(stop / 500.0);
    for (name, v) in [("--stop-time", stop), ("--step", step)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(Error::invalid(name, v, "must be positive and finite"));
        }
    }
    let mut settings = Vec::new();
    if let Some(rpm) = a.speed_rpm {
        check_speed_rpm("--speed-rpm", rpm)?;
        settings.push(("speed_rad_s".to_string(), (rpm * RAD_S_PER_RPM).to_string()));
    }
    for s in &a.set {
        let (n, v) = s
            .split_once('=')
            .ok_or_else(|| Error::invalid("--set", s, "expected NAME=VALUE"))?;
        settings.push((n.trim().to_string(), v.to_string()));
    }
    // every communication point keeps a row of the outputs, then a CSV line of ~25 bytes each
    let rows = (stop / step).round() + 1.0;
    let columns = fmu.description.variables.len() as f64 + 1.0;
    rotorcrack::memory::check(
        "--step",
        step,
        &format!("{rows:e} communication points"),
        rows * columns * 33.0,
    )?;
    let run = fmi_master::simulate(&fmu, stop, step, &settings).map_err(fmi_err)?;
    for line in &run.log {
        eprintln!("{line}");
    }
    match &a.csv {
        Some(path) => {
            let mut text = String::from("time");
            for n in &run.names {
                text.push(',');
                text.push_str(n);
            }
            text.push('\n');
            for row in &run.rows {
                let cells: Vec<String> = row.iter().map(|v| format!("{v:?}")).collect();
                text.push_str(&cells.join(","));
                text.push('\n');
            }
            write_text(path, &text)?;
        }
        None => {
            let width = run.names.iter().map(|n| n.len()).max().unwrap_or(6).max(6);
            println!(
                "{:<width$} {:>14} {:>14} {:>14}",
                "output", "final", "least", "largest"
            );
            for (k, name) in run.names.iter().enumerate() {
                // column 0 of a row is the time
                let column = run.rows.iter().map(|r| r[k + 1]);
                let (lo, hi) = column
                    .clone()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
                        (l.min(v), h.max(v))
                    });
                let last = run.rows.last().map_or(f64::NAN, |r| r[k + 1]);
                println!("{name:<width$} {last:>14.6e} {lo:>14.6e} {hi:>14.6e}");
            }
            println!("(--csv FILE writes every communication point)");
        }
    }
    eprintln!(
        "{}: {} steps of {step} s to {stop} s, {} outputs",
        fmu.description.model_name,
        run.rows.len() - 1,
        run.names.len()
    );
    Ok(())
}
