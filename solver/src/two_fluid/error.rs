//! Errors of the two-fluid model.

use thiserror::Error;

/// Everything that can go wrong building or stepping a [`super::TwoFluidModel`].
#[derive(Debug, Error, Clone, PartialEq)]
pub enum TwoFluidError {
    /// A configuration value is impossible; names the key.
    #[error("invalid two-fluid input `{key}`: {message}")]
    InvalidInput { key: String, message: String },
    /// The time step fell below its minimum while retrying a failing step.
    #[error("two-fluid step failed at t = {time} s: dt {dt:e} s fell below dt_min {dt_min:e} s; last failure: {diagnosis}")]
    StepFailed {
        time: f64,
        dt: f64,
        dt_min: f64,
        diagnosis: String,
    },
    /// A linear solver or grid error from the `solver` crate.
    #[error(transparent)]
    Solver(#[from] crate::error::SolverError),
}

impl TwoFluidError {
    pub(crate) fn input(key: impl Into<String>, message: impl Into<String>) -> Self {
        Self::InvalidInput {
            key: key.into(),
            message: message.into(),
        }
    }
}
