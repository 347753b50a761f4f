//! Any argument vector (the input split at NUL bytes): the command-line grammar of the binary
//! (clap, with every command's options) and the value parsers the commands apply to their
//! arguments (ranges START:STOP:COUNT, cracks POSITION:DEPTH:ORIENTATION, ramps) must end in a
//! parse or an error, never a panic.
#![no_main]

use clap::Parser;
use libfuzzer_sys::fuzz_target;

#[allow(dead_code, unused_imports)]
#[path = "../../src/cli/mod.rs"]
mod cli;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let args: Vec<&str> = std::iter::once("rotorcrack").chain(text.split('\0')).collect();
    let _ = cli::Cli::try_parse_from(&args);
    for arg in &args[1..] {
        let _ = cli::common::parse_range("--fuzz", arg, 0.0);
        let _ = cli::common::parse_range("--fuzz", arg, f64::NEG_INFINITY);
        let _ = cli::simulate::parse_crack(arg, 1.25);
        let _ = cli::simulate::parse_ramp(arg);
    }
});
