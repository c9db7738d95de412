//! Physical constants: the `materials` crate's, re-exported.

pub use materials::VACUUM_PERMITTIVITY;
