//! Physical constants used by the tribocharge unit (physics.md, header): the
//! `materials` crate's, re-exported.

pub use materials::{GRAVITY, VACUUM_PERMITTIVITY};
