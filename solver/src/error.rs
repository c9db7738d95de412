//! The error type of the `solver` crate.

use thiserror::Error;

/// Everything that can go wrong in grid construction, field handling or a solve.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SolverError {
    /// A grid was asked for with an impossible size or spacing.
    #[error("invalid grid: {0}")]
    InvalidGrid(String),
    /// Two arrays that must match in length (or location) do not.
    #[error("size mismatch for {what}: expected {expected}, got {got}")]
    SizeMismatch {
        what: String,
        expected: usize,
        got: usize,
    },
    /// A value is NaN, infinite or outside its allowed range.
    #[error("invalid value: {0}")]
    InvalidValue(String),
    /// A boundary condition cannot be applied to this grid/side.
    #[error("invalid boundary condition: {0}")]
    InvalidBoundary(String),
    /// An iterative solve did not reach its tolerance.
    #[error("solver did not converge: {method} after {iterations} iterations, relative residual {relative_residual:e}")]
    NotConverged {
        method: String,
        iterations: usize,
        relative_residual: f64,
    },
    /// The direct backend failed (singular or not positive definite matrix).
    #[error("direct solve failed: {0}")]
    Direct(String),
}
