//! Memory budget checks: allocations whose size follows from user input are checked here first,
//! so that a model too large for the machine is refused with the memory it needs instead of
//! aborting the process inside the allocator.

use crate::error::{Error, Result};

/// Bytes of physical memory available now (Linux `MemAvailable`); 8 GiB when the system does
/// not say.
pub fn available_bytes() -> f64 {
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|text| {
            let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
            let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
            Some(kib * 1024.0)
        })
        .unwrap_or(8.0 * 1024f64.powi(3))
}

/// Fraction of the available memory one job may claim.
pub const BUDGET_FRACTION: f64 = 0.5;

/// GiB, for messages.
pub fn gib(bytes: f64) -> f64 {
    bytes / 1024f64.powi(3)
}

/// Requests this small pass without asking the system: reading `/proc/meminfo` costs tens of
/// microseconds, more than a reduced model's whole refactorisation, and no machine that runs
/// the process at all lacks 16 MiB.
pub const ALWAYS_FITS_BYTES: f64 = 16.0 * 1024.0 * 1024.0;

/// `Ok` when `bytes` fit in [`BUDGET_FRACTION`] of the available memory (or are below
/// [`ALWAYS_FITS_BYTES`]); otherwise an error for `field` = `value` that says how much `what`
/// would need.
pub fn check(field: &str, value: impl ToString, what: &str, bytes: f64) -> Result<()> {
    if bytes.is_finite() && (0.0..ALWAYS_FITS_BYTES).contains(&bytes) {
        return Ok(());
    }
    let available = available_bytes();
    if bytes.is_finite() && bytes <= BUDGET_FRACTION * available {
        return Ok(());
    }
    Err(Error::invalid(
        field,
        value,
        format!(
            "{what} would need {:.1} GiB, more than half of the {:.1} GiB of memory available",
            gib(bytes),
            gib(available)
        ),
    ))
}
