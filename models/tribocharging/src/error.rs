//! The error type of the tribocharge unit (physics.md sec. 3).
//!
//! One enum for the physics modules of this crate; the lab-data analysis keeps
//! its own error enum in `analysis/`.

use solver::SolverError;
use thiserror::Error;

/// Everything that can go wrong in the tribocharge physics: bad parameters,
/// a law used outside its validity range, or a failed linear solve.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum TribochargingError {
    /// A parameter is NaN, infinite or outside its physical range.
    #[error("invalid parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// Name of the parameter as in the physics (e.g. `particle_diameter`).
        name: &'static str,
        /// The offending value.
        value: f64,
        /// What the value must satisfy.
        reason: &'static str,
    },
    /// A law is used where physics.md says it does not hold.
    #[error("outside the validity range: {0}")]
    OutOfValidity(String),
    /// An input field has the wrong location/size or bad values.
    #[error("grid or field error: {0}")]
    Solver(#[from] SolverError),
    /// The sparse LU factorisation or solve of the implicit transport step failed.
    #[error("linear solve failed: {0}")]
    LinearSolve(String),
}

/// Shorthand result type of this crate's physics modules.
pub type Result<T> = std::result::Result<T, TribochargingError>;
