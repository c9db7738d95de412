//! `cargo xtask test`: every test, as CI runs them.

use crate::util::{cargo, run_cmd};
use anyhow::Result;

/// Formatting check, the whole workspace's tests in release (the numerics need
/// optimisation to run in reasonable time), then the FMU build and fmpy checks.
pub fn test(args: &[String]) -> Result<()> {
    run_cmd(cargo().args(["fmt", "--all", "--check"]))?;
    crate::fmus::build_all()?;
    run_cmd(
        cargo()
            .args(["test", "--workspace", "--release"])
            .args(args),
    )?;
    crate::fmus::fmpy_checks()?;
    Ok(())
}
