//! Analysis of the lab measurements (physics.md 1.8, 3.7): charging-kinetics
//! fits, minimum fluidization velocity from the pressure-drop curves, and the
//! instrument error bars. Used by the CLI (`tribobed fit-kinetics`, `tribobed
//! umf`); no FMI. The powders and the facility are in the `materials` crate.

pub mod csv;
pub mod error;
pub mod instrument_error;
pub mod kinetics_fit;
pub mod kinetics_table;
pub mod levenberg_marquardt;
pub mod umf;
pub mod umf_correlations;

pub use error::AnalysisError;
