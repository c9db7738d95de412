//! Physical constants and material properties, in one place for every crate
//! of the house (solver, models, FMUs, analysis, CLI). No dependencies, no
//! logic: values with their units and their source.
//!
//! - [`constants`]: eps0, g (physics.md, header)
//! - [`air`], [`glass`], [`pmma`]: the substances of the lab pilot (cases.md, physics.md)
//! - [`powders`]: the four lab powders SGB, MGB, CGB, CB (cases.md "Materials")
//! - [`facility`]: the lab column (cases.md "Facility")

pub mod air;
pub mod constants;
pub mod facility;
pub mod glass;
pub mod pmma;
pub mod powders;

pub use constants::{GRAVITY, VACUUM_PERMITTIVITY};
pub use powders::{powder, Powder, POWDERS};
