//! `rotorcrack` command-line interface. Every command runs on the embedded default model (the
//! paper's §4.4 rotor) unless a model file is given.

use std::process::ExitCode;

mod cli;

fn main() -> ExitCode {
    cli::timings::start();
    // Output piped into a program that stops reading (`| head`) is not an error of ours: leave
    // quietly instead of reporting println!'s broken-pipe panic.
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let text = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .unwrap_or("");
        if text.contains("Broken pipe") {
            std::process::exit(0);
        }
        default_hook(info);
    }));
    let cli = cli::parse();
    cli::timings::mark("parse arguments");
    let result = cli::run(cli);
    cli::timings::report();
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
