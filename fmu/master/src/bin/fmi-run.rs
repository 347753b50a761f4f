//! `fmi-run FMU STOP STEP [--library PATH] [NAME=VALUE …]`: step an FMI 2.0 co-simulation FMU
//! from 0 to STOP seconds at communication step STEP, after setting each NAME to VALUE before
//! initialisation, and write every output after each step as CSV on stdout (time first; numbers
//! in Rust's shortest round-trip form, so a reader gets the same f64 back).
//!
//! `--library PATH` loads that binary instead of the FMU's one for this platform: the
//! cross-platform tests run the ARM Linux binary, which FMI 2.0 has no folder for, this way.
//! Errors go to stderr with exit code 1; a usage error exits 2.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use fmi_master::{Fmu, Run};

const USAGE: &str = "usage: fmi-run FMU STOP_S STEP_S [--library PATH] [NAME=VALUE ...]";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut positional = Vec::new();
    let mut library = None;
    let mut settings = Vec::new();
    let mut it = args.into_iter();
    while let Some(a) = it.next() {
        if a == "--library" {
            match it.next() {
                Some(p) => library = Some(PathBuf::from(p)),
                None => return usage("--library takes a path"),
            }
        } else if let Some((name, value)) = a.split_once('=') {
            settings.push((name.to_string(), value.to_string()));
        } else {
            positional.push(a);
        }
    }
    let [fmu, stop, step] = positional.as_slice() else {
        return usage("give the FMU, the stop time and the step");
    };
    let (Ok(stop), Ok(step)) = (stop.parse::<f64>(), step.parse::<f64>()) else {
        return usage("STOP_S and STEP_S are numbers of seconds");
    };
    match run(fmu, stop, step, library, &settings) {
        Ok(run) => {
            let mut out = std::io::BufWriter::new(std::io::stdout().lock());
            let header = std::iter::once("time".to_string())
                .chain(run.names.iter().cloned())
                .collect::<Vec<_>>()
                .join(",");
            let mut text = header + "\n";
            for row in &run.rows {
                let line: Vec<String> = row.iter().map(|v| v.to_string()).collect();
                text.push_str(&line.join(","));
                text.push('\n');
            }
            if out
                .write_all(text.as_bytes())
                .and_then(|_| out.flush())
                .is_err()
            {
                eprintln!("error: cannot write to stdout");
                return ExitCode::FAILURE;
            }
            for message in run.log {
                eprintln!("{message}");
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn usage(why: &str) -> ExitCode {
    eprintln!("error: {why}\n{USAGE}");
    ExitCode::from(2)
}

fn run(
    fmu: &str,
    stop: f64,
    step: f64,
    library: Option<PathBuf>,
    settings: &[(String, String)],
) -> Result<Run, fmi_master::Error> {
    let fmu = Fmu::open(std::path::Path::new(fmu))?;
    fmi_master::simulate_with(&fmu, library.as_deref(), stop, step, settings)
}
