//! `ROTORCRACK_TIMINGS=1`: where one command's process spends its time, printed to standard
//! error at the end as one line per phase (wall time since the previous mark, and since `main`
//! began). The phases are marked by the commands (`mark`); with the variable unset a mark costs
//! one check of a flag read once.

use std::sync::{Mutex, OnceLock};
use std::time::Instant;

static START: OnceLock<Instant> = OnceLock::new();
static ENABLED: OnceLock<bool> = OnceLock::new();
static MARKS: Mutex<Vec<(&'static str, Instant)>> = Mutex::new(Vec::new());

fn enabled() -> bool {
    *ENABLED.get_or_init(|| std::env::var_os("ROTORCRACK_TIMINGS").is_some_and(|v| v != "0"))
}

/// The time origin: called first thing in `main`.
pub fn start() {
    if enabled() {
        START.get_or_init(Instant::now);
    }
}

/// The phase `name` ends now.
pub fn mark(name: &'static str) {
    if enabled() {
        let now = Instant::now();
        if let Ok(mut marks) = MARKS.lock() {
            marks.push((name, now));
        }
    }
}

/// Print the phases (called once at the end of `main`).
pub fn report() {
    let (Some(start), true) = (START.get(), enabled()) else {
        return;
    };
    let end = Instant::now();
    let Ok(marks) = MARKS.lock() else { return };
    let mut previous = *start;
    eprintln!("timings (wall, from the start of main):");
    for (name, at) in marks.iter().chain(std::iter::once(&("exit", end))) {
        eprintln!(
            "  {name:<24} {:>9.3} ms  (at {:>8.3} ms)",
            at.duration_since(previous).as_secs_f64() * 1e3,
            at.duration_since(*start).as_secs_f64() * 1e3
        );
        previous = *at;
    }
}
