//! Error type shared by the whole library.
//!
//! Every fallible constructor or analysis returns [`Result`]. Messages name the offending field
//! and value so that a command-line user can fix the model file without reading code.

use thiserror::Error;

/// Everything that can go wrong when building or analysing a rotor.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum Error {
    /// A model parameter is outside its physical range.
    #[error("invalid value for `{field}`: {value} ({reason})")]
    InvalidParameter {
        /// Dotted path of the parameter, e.g. `shaft.length_m` or `disk[0].position`.
        field: String,
        /// The rejected value, printed as given.
        value: String,
        /// Why it was rejected, including the admissible range.
        reason: String,
    },
    /// The model file could not be parsed (syntax error, unknown key, wrong type).
    #[error("cannot read model file: {}{message}", in_file(file))]
    ModelFile {
        /// The file it was read from (None: text given directly).
        file: Option<String>,
        /// What is wrong, in the parser's or the format's words.
        message: String,
    },
    /// A measurement file (or a spectrum's JSON read as one) could not be parsed or holds
    /// nothing identification can use.
    #[error("cannot read measurement file: {0}")]
    MeasurementFile(String),
    /// An input/output failure, with the path involved.
    #[error("{path}: {source}")]
    Io {
        /// File that could not be read or written.
        path: String,
        /// The operating system's error (or the reader's, for a file's content).
        #[source]
        source: std::io::Error,
    },
    /// The model is well formed but the requested analysis cannot be carried out on it.
    #[error("cannot analyse this model: {reason}")]
    Unsolvable {
        /// Why, in words a user can act on.
        reason: String,
        /// The error of the component that refused, where there is one.
        #[source]
        source: Option<Box<dyn std::error::Error + Send + Sync>>,
    },
    /// A numerical routine did not converge or met a singular matrix.
    #[error("numerical failure in {routine}: {message}")]
    Numerical {
        /// Name of the routine that failed.
        routine: &'static str,
        /// What happened.
        message: String,
    },
    /// A plot could not be drawn.
    #[error("plotting failed: {message}")]
    Plot {
        /// What failed.
        message: String,
        /// The drawing library's error, where there is one.
        #[source]
        source: Option<Box<dyn std::error::Error + Send + Sync>>,
    },
}

/// `"FILE: "` when the model text came from a file, else nothing.
fn in_file(file: &Option<String>) -> String {
    file.as_deref()
        .map(|f| format!("{f}: "))
        .unwrap_or_default()
}

impl Error {
    /// Shorthand for [`Error::InvalidParameter`].
    pub fn invalid(
        field: impl Into<String>,
        value: impl ToString,
        reason: impl Into<String>,
    ) -> Self {
        // a number as people read it: 1e21, not twenty-two digits
        let value = value.to_string();
        let value = match value.parse::<f64>() {
            Ok(v) if value.len() > 12 => crate::units::readable(v),
            _ => value,
        };
        Error::InvalidParameter {
            field: field.into(),
            value,
            reason: reason.into(),
        }
    }

    /// [`Error::ModelFile`] of text not (yet) tied to a file.
    pub fn model_file(message: impl Into<String>) -> Self {
        Error::ModelFile {
            file: None,
            message: message.into(),
        }
    }

    /// [`Error::Unsolvable`] without an underlying error.
    pub fn unsolvable(reason: impl Into<String>) -> Self {
        Error::Unsolvable {
            reason: reason.into(),
            source: None,
        }
    }

    /// [`Error::Plot`] without an underlying error.
    pub fn plot(message: impl Into<String>) -> Self {
        Error::Plot {
            message: message.into(),
            source: None,
        }
    }

    /// Shorthand for [`Error::Numerical`].
    pub fn numerical(routine: &'static str, message: impl Into<String>) -> Self {
        Error::Numerical {
            routine,
            message: message.into(),
        }
    }
}

/// Result alias used throughout the crate.
pub type Result<T> = std::result::Result<T, Error>;
