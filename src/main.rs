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

/// The error and its causes, `a: b: c`, each said once: a cause whose text its
/// error already shows (`#[error("{path}: {source}")]` with `#[source]`, or
/// `{0}` of a wrapped error) is not repeated.
fn report(e: &anyhow::Error) -> String {
    let mut text = e.to_string();
    for cause in e.chain().skip(1) {
        let c = cause.to_string();
        if !text.contains(&c) {
            text.push_str(": ");
            text.push_str(&c);
        }
    }
    text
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
        cli::output::warn(format_args!("tribobed: error: {}", report(&e)));
        std::process::exit(1);
    }
    if let cli::output::Stdout::Failed(e) = stdout {
        cli::output::warn(format_args!(
            "tribobed: error: writing to standard output: {e} (the report printed on stdout is incomplete; the command's files, if any, were written in full)"
        ));
        std::process::exit(1);
    }
}

#[cfg(test)]
mod tests {
    use super::report;

    #[test]
    fn a_cause_is_said_once() {
        let io = || std::io::Error::from_raw_os_error(21);
        // `{path}: {source}` with `#[source]`: shown and chained.
        let e = anyhow::Error::new(lab_analysis::error::AnalysisError::Io {
            path: "data/x".into(),
            source: io(),
        });
        let text = report(&e);
        assert_eq!(text.matches("os error 21").count(), 1, "{text}");
        assert!(text.starts_with("data/x: "), "{text}");
        // A context that does not show its cause still gets it.
        let e = anyhow::Error::new(io()).context("creating out/x");
        assert_eq!(report(&e), format!("creating out/x: {}", io()));
    }
}
