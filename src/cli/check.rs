//! `tribobed check scene.toml`: validates a scene without running it and
//! prints what a run would do, with an estimate of its macro steps and output
//! size (warned about above the thresholds of `orchestrator::scene::estimate`).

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
    let work = orchestrator::scene::estimate::Workload::of(&plan);
    out!("{work}");
    for w in work.warnings() {
        warnln!("tribobed: warning: {w}");
    }
    outln!("scene OK");
    Ok(())
}
