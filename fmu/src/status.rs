//! What a call returns: the FMI status codes, a failure with its message, the log lines
//! collected for the master, and numbers written for messages.

/// FMI 2.0 status codes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
#[repr(i32)]
pub enum Status {
    /// `fmi2OK`.
    Ok = 0,
    /// `fmi2Warning`.
    Warning = 1,
    /// `fmi2Discard`.
    Discard = 2,
    /// `fmi2Error`.
    Error = 3,
    /// `fmi2Fatal`.
    Fatal = 4,
}

/// A failed call: the status to return and the message to log.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// Status (Error or Discard).
    pub status: Status,
    /// What went wrong, for the master's logger.
    pub message: String,
}

impl Failure {
    /// An `fmi2Error`.
    pub fn error(message: impl Into<String>) -> Self {
        Self {
            status: Status::Error,
            message: message.into(),
        }
    }

    /// An `fmi2Discard`: the call could not be completed, the instance's state is intact.
    pub fn discard(message: impl Into<String>) -> Self {
        Self {
            status: Status::Discard,
            message: message.into(),
        }
    }
}

/// Result of an instance call.
pub type CallResult<T = ()> = Result<T, Failure>;

/// A log line for the master: status, category, text.
pub type LogLine = (Status, &'static str, String);

/// A number for a message: plain where that reads well, else in exponent form (1e300 is not
/// written as 301 digits).
pub fn shown(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-4..1e7).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}
