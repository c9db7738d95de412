//! The error type of the `electrostatics` crate.

use solver::SolverError;
use thiserror::Error;

/// Everything that can go wrong when configuring or solving the electrostatics unit.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ElectrostaticsError {
    /// A volume fraction, charge density or array length is unusable
    /// (NaN, alpha outside [0, 1], sum of alpha_s above 1, wrong length, ...).
    #[error("invalid electrostatics input: {0}")]
    InvalidInput(String),
    /// A permittivity (or permittivity model parameter) is unusable.
    #[error("invalid permittivity: {0}")]
    InvalidPermittivity(String),
    /// A configuration value is unusable (tolerance, grid without a wall, ...).
    #[error("invalid electrostatics configuration: {0}")]
    InvalidConfig(String),
    /// A solve gave a non-finite value (its inputs are too large for f64):
    /// the result is refused and the state stays that of the last good solve.
    #[error("electrostatics solve gave a non-finite result: {0}")]
    NonFinite(String),
    /// The grid, the operator or the linear solve failed.
    #[error(transparent)]
    Solver(#[from] SolverError),
}
