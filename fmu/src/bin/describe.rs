//! `describe DIR`: write what the FMU archives hold besides the shared library, from the FMU
//! crate itself (the variable table, the descriptions written from it, the embedded default
//! model), so that the packager (`cargo xtask fmu`) needs none of the crates: it zips these
//! files with the library this crate's build produced.
//!
//! Written under DIR: `model_identifier.txt`, `fmi2/modelDescription.xml`,
//! `fmi2/documentation/index.html`, the same under `fmi3/`, and `resources/paper_rotor.toml`.

use std::path::Path;
use std::process::ExitCode;

use rotorcrack_fmu::model_description::{documentation, model_description, model_description3};
use rotorcrack_fmu::variables::MODEL_IDENTIFIER;

fn write(dir: &Path, name: &str, text: &str) -> Result<(), String> {
    let path = dir.join(name);
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).map_err(|e| format!("{}: {e}", parent.display()))?;
    }
    std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))
}

fn main() -> ExitCode {
    let Some(dir) = std::env::args_os().nth(1) else {
        eprintln!("usage: describe DIR");
        return ExitCode::FAILURE;
    };
    let dir = Path::new(&dir);
    let files = [
        ("model_identifier.txt", MODEL_IDENTIFIER.to_string()),
        ("fmi2/modelDescription.xml", model_description()),
        ("fmi2/documentation/index.html", documentation(false)),
        ("fmi3/modelDescription.xml", model_description3()),
        ("fmi3/documentation/index.html", documentation(true)),
        (
            "resources/paper_rotor.toml",
            rotorcrack::model::load::DEFAULT_MODEL_TOML.to_string(),
        ),
    ];
    for (name, text) in files {
        if let Err(e) = write(dir, name, &text) {
            eprintln!("describe: {e}");
            return ExitCode::FAILURE;
        }
    }
    ExitCode::SUCCESS
}
