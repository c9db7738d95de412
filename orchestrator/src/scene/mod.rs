//! Scenes: the TOML schema ([`schema`]), loading with positions ([`load`]),
//! validation ([`validate`]) into a [`Plan`] ([`plan`]), whose field
//! snapshots ([`snapshots`]) are resolved last, from the other outputs.

pub mod estimate;
pub mod load;
pub mod location;
pub mod output_paths;
pub mod plan;
pub mod schema;
pub mod snapshots;
pub mod validate;
pub mod var_ref;

pub use location::{SceneError, SceneErrors, SourceText};
pub use plan::Plan;

use crate::unit::registry::Registry;
use std::path::Path;

/// Loads and validates a scene file with the built-in units.
pub fn check_file(path: &Path) -> Result<Plan, SceneErrors> {
    check_file_with(path, &Registry::builtin())
}

/// Loads and validates a scene file with the given native units.
pub fn check_file_with(path: &Path, registry: &Registry) -> Result<Plan, SceneErrors> {
    let source = load::read(path)?;
    snapshots::complete(&source, validate::validate(&source, registry)?)
}

/// Validates scene text (as if read from `path`) with the built-in units.
pub fn check_str(path: &Path, text: &str) -> Result<Plan, SceneErrors> {
    let source = SourceText::new(path, text.to_string());
    snapshots::complete(&source, validate::validate(&source, &Registry::builtin())?)
}
