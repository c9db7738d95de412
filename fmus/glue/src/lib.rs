//! The FMI 3.0 Co-Simulation layer every tribobed FMU shares.
//!
//! - [`unit`]: the [`CoSimUnit`] trait a physics model implements to become a
//!   co-simulation unit (in an FMU, or natively in the orchestrator).
//! - [`variable`]: the typed variable table from which modelDescription.xml is
//!   generated (never written by hand).
//! - [`model_description`]: the table -> modelDescription.xml (fmi-schema's
//!   typed FMI 3.0 structs), with [`validate_info`] checking the FMI rules.
//! - [`instance`]: the FMI 3.0 Co-Simulation state machine around a unit.
//! - [`ffi`] + [`export_fmu!`]: the 75 fmi3 C entry points of an FMU crate.
//! - [`reference`]: a small exact unit ([`reference::Decay`]) that proves the
//!   C API, the XML, the packaging and the fmpy path independently of the
//!   physics.
//! - [`error`]: the [`UnitError`] enum.

pub mod describe;
pub mod error;
pub mod export;
pub mod ffi;
pub mod instance;
pub mod logger;
pub mod model_description;
pub mod reference;
pub mod scenario;
pub mod si_unit;
pub mod state_bytes;
pub mod unit;
pub mod variable;

/// Re-exported so that [`export_fmu!`] works without a direct dependency.
pub use fmi_sys;

pub use error::UnitError;
pub use instance::{Instance, MachineState};
pub use model_description::{model_description_xml, validate_info, DescriptionError};
pub use unit::{CoSimUnit, StepReport, UnitInfo};
pub use variable::{
    Causality, Dimension, Initial, Start, ValueRef, VarType, Variability, Variable,
};

pub use describe::{describe_main, documentation_html};
pub use scenario::Scenario;
