//! `tribobed`: the command-line front end.
//!
//! Each subcommand lives in its own file under `src/cli/`.

mod cli;

use clap::{Parser, Subcommand};

/// Electrostatic charging in gas-solid fluidized beds.
#[derive(Parser)]
#[command(name = "tribobed", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scene (TOML coupling graph).
    Run(cli::run::Args),
    /// Check a scene file without running it.
    Check(cli::check::Args),
    /// Electrostatics demo: a charged bed of glass beads, phi and E to CSV and PNG.
    Demo(cli::demo::Args),
    /// Fit Q = Q_eq (1 - exp(-t/tau)) to the charging-kinetics measurements.
    FitKinetics(cli::fit_kinetics::Args),
    /// Minimum fluidization velocity from pressure-drop curves, beside correlations.
    Umf(cli::umf::Args),
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(a) => cli::run::exec(a),
        Command::Check(a) => cli::check::exec(a),
        Command::Demo(a) => cli::demo::exec(a),
        Command::FitKinetics(a) => cli::fit_kinetics::exec(a),
        Command::Umf(a) => cli::umf::exec(a),
    };
    // The results files are written whatever happened to stdout; a broken
    // stdout is reported after the command (cli::output).
    let stdout = cli::output::finish();
    if let Err(e) = result {
        cli::output::warn(format_args!("tribobed: error: {e:#}"));
        std::process::exit(1);
    }
    if let cli::output::Stdout::Failed(e) = stdout {
        cli::output::warn(format_args!(
            "tribobed: error: writing to standard output: {e} (the output files were written; only the printed report is incomplete)"
        ));
        std::process::exit(1);
    }
}
