//! `tribobed run scene.toml`: checks a scene and runs it, with a progress bar,
//! outputs, plots and checkpoints.

use anyhow::Result;
use orchestrator::algorithm::{RunOptions, Simulation};
use orchestrator::scene::estimate::Workload;
use orchestrator::unit::registry::Registry;
use orchestrator::RunError;
use std::path::PathBuf;

/// Arguments.
#[derive(clap::Args)]
pub struct Args {
    /// The scene file (TOML), e.g. scenes/poisson.toml.
    pub scene: PathBuf,
    /// Continue from this checkpoint (written by an earlier run of the same scene).
    #[arg(long)]
    pub restart: Option<PathBuf>,
    /// Output folder (default: the scene's `output.dir`, else out/<scene name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Stop at this time [s] instead of the scene's stop_time.
    #[arg(long)]
    pub stop_time: Option<f64>,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs the subcommand.
pub fn exec(args: Args) -> Result<()> {
    let options = RunOptions {
        out_dir: args.out,
        restart: args.restart,
        progress: !args.quiet,
        stop_time: args.stop_time,
    };
    // As `orchestrator::algorithm::run_file`, with the work estimate's warnings
    // before the first step (from the restart's time to the stop time).
    let registry = Registry::builtin();
    let plan =
        orchestrator::scene::check_file_with(&args.scene, &registry).map_err(RunError::from)?;
    let mut sim = Simulation::new(plan, &registry, &options)?;
    // SIGINT/SIGTERM stop the run after the step in progress, so that what
    // it holds (an FMU's unpacked folder) is cleaned up.
    orchestrator::interrupt::install();
    let list = |paths: &[std::path::PathBuf]| {
        paths
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    if !sim.replaced_results().is_empty() {
        warnln!(
            "tribobed: notice: this restart replaces the finished results of the earlier run from t = {} s on: {}",
            orchestrator::number::num(orchestrator::time::ticks_to_seconds(sim.time())),
            list(sim.replaced_results())
        );
    }
    if !sim.swept_temporaries().is_empty() {
        warnln!(
            "tribobed: notice: removed temporary files of interrupted runs: {}",
            list(sim.swept_temporaries())
        );
    }
    for w in Workload::between(sim.plan(), sim.time(), sim.stop()).warnings() {
        warnln!("tribobed: warning: {w}");
    }
    let summary = sim.run(options.progress)?;
    out!("{summary}");
    Ok(())
}
