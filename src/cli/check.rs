//! Placeholder subcommand (being implemented).

use anyhow::{bail, Result};

/// Arguments.
#[derive(clap::Args)]
pub struct Args {}

/// Runs the subcommand.
pub fn exec(_args: Args) -> Result<()> {
    bail!("not implemented yet")
}
