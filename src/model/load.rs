//! Reading a model: the one loader that picks the format (rotorcrack's TOML/JSON model file,
//! or a ROSS saved rotor recognised by its content), and the embedded default model.

use std::path::Path;

use crate::error::{Error, Result};
use crate::model::file::ModelFile;

/// The embedded default model: the paper's §4.4 rotor with k = 5 (§4.5) and ΔT = 0
/// (`src/model/paper_rotor.toml`).
pub const DEFAULT_MODEL_TOML: &str = include_str!("paper_rotor.toml");

/// How outputs name the embedded default model.
pub const DEFAULT_MODEL_LABEL: &str = "embedded default (paper §4.4 rotor, k = 5, ΔT = 0 K)";

impl ModelFile {
    /// Parse TOML text.
    pub fn from_toml(text: &str) -> Result<Self> {
        toml::from_str(text).or_else(|e| Self::from_ross_or(text, false, e.to_string()))
    }

    /// Parse JSON text.
    pub fn from_json(text: &str) -> Result<Self> {
        serde_json::from_str(text).or_else(|e| Self::from_ross_or(text, true, e.to_string()))
    }

    /// A ROSS saved rotor ([`crate::model::ross`], recognised by its content), else the parse error.
    fn from_ross_or(text: &str, json: bool, error: String) -> Result<Self> {
        match crate::model::ross::parse(text, json) {
            Ok(v) if crate::model::ross::is_ross(&v) => crate::model::ross::from_value(&v),
            _ => Err(Error::model_file(error)),
        }
    }

    /// Read a `.toml` or `.json` file (decided by the extension; anything else is read as TOML).
    pub fn from_path(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: path.display().to_string(),
            source: e,
        })?;
        let parsed = match path.extension().and_then(|e| e.to_str()) {
            Some(ext) if ext.eq_ignore_ascii_case("json") => Self::from_json(&text),
            _ => Self::from_toml(&text),
        };
        parsed.map_err(|e| match e {
            Error::ModelFile {
                file: None,
                message,
            } => Error::ModelFile {
                file: Some(path.display().to_string()),
                message,
            },
            other => other,
        })
    }

    /// The embedded default model.
    pub fn default_model() -> Self {
        Self::from_toml(DEFAULT_MODEL_TOML).expect("the embedded default model is valid")
    }
}
