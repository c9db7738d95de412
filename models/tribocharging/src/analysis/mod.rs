//! Analysis of the lab measurements (physics.md 1.8, 3.7): charging-kinetics
//! fits and minimum fluidization velocity.

pub mod atomic_write;
pub mod csv;
pub mod error;
pub mod instrument_error;
pub mod kinetics_fit;
pub mod levenberg_marquardt;
pub mod materials;
pub mod umf;
pub mod umf_correlations;

pub use error::AnalysisError;
