//! Whole processes of this binary, timed from outside: start-up (loading, relocation, argument
//! parsing), the model, the solve and the output, as a user waits for them. Each sample starts
//! the command once (its output thrown away) and waits for it; a failing command is an error.
//! The first row is the floor: `rotorcrack --version`, which loads the binary and parses the
//! arguments but builds no model.

use std::process::{Command, Stdio};

use rotorcrack::model::rotor::Rotor;
use rotorcrack::{Error, Result};

use super::Job;

const MILLISECOND: f64 = 1e-3;

/// Run this binary with `args` once and wait for it.
fn run_once(exe: &std::path::Path, args: &[&str]) -> Result<()> {
    let status = Command::new(exe)
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .map_err(|e| Error::unsolvable(format!("cannot start {}: {e}", exe.display())))?;
    if status.success() {
        Ok(())
    } else {
        Err(Error::unsolvable(format!(
            "`rotorcrack {}` failed ({status})",
            args.join(" ")
        )))
    }
}

/// The whole-process jobs: the floor, the unbalance response and the Campbell diagram of the
/// comparison with ROSS (docs/performance.md), on the embedded rotor whatever the bench's model.
pub fn whole_processes(_rotor: &Rotor) -> Result<Vec<Job<'_>>> {
    let exe = std::env::current_exe()
        .map_err(|e| Error::unsolvable(format!("cannot find this binary: {e}")))?;
    let job = |name: &str, target_ms: Option<f64>, args: &'static [&'static str]| {
        let exe = exe.clone();
        Job::new(
            format!("whole process: rotorcrack {}", name),
            target_ms.map(|t| t * MILLISECOND),
            move || run_once(&exe, args),
        )
    };
    Ok(vec![
        job(
            "--version (the floor: load and parse)",
            None,
            &["--version"],
        ),
        job(
            "unbalance --speeds-rpm 500:15000:200",
            Some(4.5),
            &["unbalance", "--speeds-rpm", "500:15000:200"],
        ),
        job("campbell (50 speeds, 8 modes)", Some(8.0), &["campbell"]).in_every_run(),
    ])
}
