//! `tribobed check scene.toml`: validates a scene without running it and
//! prints what a run would do.

use anyhow::Result;
use std::path::PathBuf;

/// Arguments.
#[derive(clap::Args)]
pub struct Args {
    /// The scene file (TOML).
    pub scene: PathBuf,
}

/// Runs the subcommand.
pub fn exec(args: Args) -> Result<()> {
    let plan = orchestrator::check_file(&args.scene)?;
    out!("{plan}");
    outln!("scene OK");
    Ok(())
}
