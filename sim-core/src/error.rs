//! Typed errors of the model library. Binaries wrap them with `anyhow`.

use std::path::PathBuf;

/// A malformed lookup table.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TableError {
    #[error("needs at least 2 breakpoints, found {0}")]
    TooShort(usize),
    #[error("breakpoints must increase strictly: entry {index} is {value} after {prev}")]
    NotIncreasing { index: usize, prev: f64, value: f64 },
    #[error("expected {expected} values to match the breakpoints, found {found}")]
    SizeMismatch { expected: usize, found: usize },
    #[error("value {index} is not a finite number")]
    NotFinite { index: usize },
}

/// A configuration problem, naming the file, the field and the reason.
#[derive(Debug, thiserror::Error)]
#[error("{}: field `{field}`: {reason}", file.display())]
pub struct ConfigError {
    pub file: PathBuf,
    pub field: String,
    pub reason: String,
}

impl ConfigError {
    pub fn new(
        file: impl Into<PathBuf>,
        field: impl Into<String>,
        reason: impl Into<String>,
    ) -> Self {
        ConfigError {
            file: file.into(),
            field: field.into(),
            reason: reason.into(),
        }
    }
}

/// Errors from stepping the model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepError {
    #[error("control input `{field}` is not a finite number ({value})")]
    NonFiniteInput { field: &'static str, value: f64 },
    #[error(
        "state diverged at t = {time_s:.3} s: {reason}; the step was rejected and the last valid state kept"
    )]
    Diverged { time_s: f64, reason: String },
}
