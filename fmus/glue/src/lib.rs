//! The FMI 3.0 Co-Simulation layer every tribobed FMU shares.
//!
//! - [`unit`](mod@unit): the [`CoSimUnit`] trait a physics model implements to become a
//!   co-simulation unit (in an FMU, or natively in the orchestrator).
//! - [`variable`]: the typed variable table from which modelDescription.xml is
//!   generated (never written by hand).
//! - [`model_description`]: the table -> modelDescription.xml (fmi-schema's
//!   typed FMI 3.0 structs), with [`validate_info`] checking the FMI rules.
//! - [`table`](mod@table) + [`variables!`] + [`dispatch_variables!`]: each variable
//!   declared once (FMI facts and where its value lives), from which come the
//!   value references, the variable table and the get/set dispatch
//!   (fmus/glue/VARIABLES.md).
//! - [`instance`]: the FMI 3.0 Co-Simulation state machine around a unit (the
//!   exported FMU and the orchestrator's native backend both run it).
//! - [`ffi`] + [`export_fmu!`]: the 75 fmi3 C entry points of an FMU crate.
//! - [`reference`](mod@reference): a small exact unit ([`reference::Decay`]) that proves the
//!   C API, the XML, the packaging and the fmpy path independently of the
//!   physics.
//! - [`error`]: the [`UnitError`] enum; [`checks`]: the value checks every
//!   shell makes (finite, positive, fixed after initialization, sizes);
//!   [`grid`](mod@grid): the uniform grid of a shell's domain parameters.
//!
//! # Making an FMU crate
//! 1. implement [`CoSimUnit`] + `Default` (defaults = XML start values) for the
//!    unit type in the crate's rlib, its variables declared once with
//!    [`variables!`] and dispatched with [`dispatch_variables!`];
//! 2. a cdylib example (`[[example]] crate-type = ["cdylib"]`) whose only line
//!    is `fmu_glue::export_fmu!(the_crate::TheUnit);` — kept out of the rlib so
//!    several FMU crates can be linked into one program without duplicate
//!    `fmi3*` symbols;
//! 3. a `describe-<name>` binary calling [`describe_main`] with the model
//!    identifier and the fmpy [`Scenario`];
//! 4. an entry in `xtask/src/fmus.rs` (`FMUS`).
//!
//! The [`CoSimUnit`] trait itself is unchanged by this crate's FMI layer: the
//! state machine ([`Instance`]) enforces the FMI call order, checks value
//! references, types, array lengths (from the structural parameters' current
//! values) and finiteness before the unit sees a call, and answers reads of
//! the independent variable `time` itself.

pub mod checks;
pub mod describe;
pub mod error;
pub mod export;
pub mod ffi;
pub mod grid;
pub mod instance;
pub mod logger;
pub mod memory_budget;
pub mod model_description;
pub mod reference;
pub mod reference_csv;
pub mod scenario;
pub mod si_unit;
pub mod state_bytes;
pub mod table;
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
pub use table::{Declared, ModelFacts, Place, Scalar, Table};
