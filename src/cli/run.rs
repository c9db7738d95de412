//! `tribobed run scene.toml`: checks a scene and runs it, with a progress bar,
//! outputs, plots and checkpoints, and the run manifest (`manifest.json`,
//! [`super::manifest`]) in the output folder.

use super::manifest::{took_folder, Exit, Manifest};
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
    let out_dir = options.out_dir_for(&plan);
    let manifest = Manifest::begin(&args.scene, &plan, &options, &out_dir);
    let mut sim = match Simulation::new(plan, &registry, &options) {
        Ok(sim) => sim,
        Err(e) => {
            if took_folder(&e) {
                write_manifest(&manifest, &Exit::from_error(&e));
            }
            return Err(e.into());
        }
    };
    // "running" until the end: a run killed by SIGKILL is told by that.
    write_manifest(&manifest, &Exit::Running);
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
    let result = sim.run(options.progress);
    // Written while the folder is still this run's (the lock goes with sim).
    let written = manifest.write(&Exit::of(&result));
    let summary = match (result, written) {
        (Ok(summary), Ok(())) => summary,
        (Ok(_), Err(e)) => return Err(e.into()),
        (Err(e), written) => {
            if let Err(w) = written {
                warnln!("tribobed: warning: writing the run manifest: {w}");
            }
            return Err(e.into());
        }
    };
    out!("{summary}");
    Ok(())
}

/// Writes the manifest; a failure is a warning (the run's own error, if
/// any, is the one to report).
fn write_manifest(manifest: &Manifest, exit: &Exit) {
    if let Err(e) = manifest.write(exit) {
        warnln!("tribobed: warning: writing the run manifest: {e}");
    }
}
