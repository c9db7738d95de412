//! The tribobed orchestrator: reads a scene (TOML coupling graph), checks it,
//! and runs it (architecture.md, "orchestrator/").
//!
//! - [`scene`]: the schema, loading with line/column errors, validation into a
//!   [`scene::Plan`] (the system structure: configuration, not execution);
//! - [`unit`]: the [`unit::Unit`] trait with the `native`, `fmu` and mock backends;
//! - [`algorithm`]: the master algorithms (`rokkam`, `jacobi`), multirate with
//!   integer ticks, step rejection and adaptive steps, and the run loop;
//! - [`observer`]: CSV, VTK, profiles, plots, progress, checkpoints (observers
//!   watch, they do not steer);
//! - [`skipping`]: what the run did not need to compute;
//! - [`number`]: numbers in messages, compact and exact.

pub mod algorithm;
pub mod error;
pub mod interrupt;
pub mod number;
pub mod observer;
pub mod scene;
pub mod skipping;
pub mod time;
pub mod unit;

pub use error::RunError;
pub use scene::{check_file, check_str, Plan};
