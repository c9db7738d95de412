//! `cargo xtask fmus`: build and zip every FMU (placeholder, see issue 4).

use anyhow::Result;
use std::path::PathBuf;

/// Builds every FMU into target/fmus/<name>.fmu and returns their paths.
pub fn build_all() -> Result<Vec<PathBuf>> {
    eprintln!("xtask: no FMUs are packaged yet");
    Ok(Vec::new())
}

/// Runs fmpy validation and simulation checks on every FMU.
pub fn fmpy_checks() -> Result<()> {
    eprintln!("xtask: no fmpy checks yet");
    Ok(())
}
