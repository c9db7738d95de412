//! The FMI 3.0 Co-Simulation layer every tribobed FMU shares.
//!
//! - [`unit`]: the [`CoSimUnit`] trait a physics model implements to become a
//!   co-simulation unit (in an FMU, or natively in the orchestrator).
//! - [`variable`]: the typed variable table from which modelDescription.xml is
//!   generated (never written by hand).
//! - [`error`]: [`UnitError`].

pub mod error;
pub mod unit;
pub mod variable;

pub use error::UnitError;
pub use unit::{CoSimUnit, StepReport, UnitInfo};
pub use variable::{
    Causality, Dimension, Initial, Start, ValueRef, VarType, Variability, Variable,
};
