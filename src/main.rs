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
    if let Err(e) = result {
        eprintln!("tribobed: error: {e:#}");
        std::process::exit(1);
    }
}
