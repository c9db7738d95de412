//! Errors a co-simulation unit reports.

use thiserror::Error;

/// What can go wrong when a unit is configured, read, written or stepped.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum UnitError {
    /// No variable has this value reference (or it has another type).
    #[error("unknown value reference {0} for this call")]
    UnknownValueReference(u32),
    /// An array was given with the wrong number of values.
    #[error("variable '{name}' (vr {vr}) has {expected} values, got {got}")]
    WrongLength {
        name: String,
        vr: u32,
        expected: usize,
        got: usize,
    },
    /// A parameter or input value is impossible (NaN, out of range, ...).
    #[error("invalid value for '{name}': {reason}")]
    InvalidValue { name: String, reason: String },
    /// The variable may not be set (or read) in the current state.
    #[error("not allowed now: {0}")]
    NotAllowed(String),
    /// The model failed to take the step (the caller may retry smaller).
    #[error("step failed: {0}")]
    StepFailed(String),
    /// A serialized state could not be restored.
    #[error("invalid state: {0}")]
    InvalidState(String),
}
