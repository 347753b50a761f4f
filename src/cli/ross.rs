//! `rotorcrack import-ross` and `export-ross`: ROSS saved rotors in and out.

use std::path::PathBuf;

use clap::Args;

use rotorcrack::model::file::ModelFile;
use rotorcrack::{Error, Result};

use super::common::*;

#[derive(Args)]
pub struct ImportArgs {
    /// A rotor saved by ROSS 2.x (`Rotor.save`), .toml or .json.
    file: PathBuf,
    /// Write the rotorcrack model file (TOML) here; without it, print it.
    #[arg(short, long)]
    output: Option<PathBuf>,
}

#[derive(Args)]
pub struct ExportArgs {
    #[command(flatten)]
    model: ModelArg,
    /// Write the ROSS file (TOML, for `ross.Rotor.load`) here; without it, print it.
    #[arg(short, long)]
    output: Option<PathBuf>,
}

fn emit(text: &str, output: &Option<PathBuf>) -> Result<()> {
    match output {
        Some(p) => write_text(p, text),
        None => {
            print!("{text}");
            Ok(())
        }
    }
}

pub fn import(a: ImportArgs) -> Result<()> {
    let file = ModelFile::from_path(&a.file)?;
    // check that it builds before writing anything
    let rotor = file.build()?;
    let text = toml::to_string(&file)
        .map_err(|e| Error::unsolvable(format!("the model cannot be written as TOML: {e}")))?;
    let header = format!(
        "# Imported from the ROSS file {} by rotorcrack import-ross: {} segments, {} disks, {} \
         bearings/seals; {} mesh nodes.\n\n",
        a.file.display(),
        file.shaft.segments.len(),
        file.disks.len(),
        file.bearings.len(),
        rotor.nodes_m.len()
    );
    for w in &rotor.warnings {
        eprintln!("warning: {w}");
    }
    emit(&(header + &text), &a.output)
}

pub fn export(a: ExportArgs) -> Result<()> {
    let (file, _) = load(&a.model)?;
    emit(&rotorcrack::model::ross::to_toml(&file)?, &a.output)
}
