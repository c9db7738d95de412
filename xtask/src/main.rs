//! Project tasks, the cargo-xtask way: `cargo xtask <task>`.
//!
//! - `run`      run the default scene (the front door's first command)
//! - `test`     every test: the Rust workspace in release, then the FMUs and fmpy checks
//! - `fmus`     build and zip every FMU into target/fmus/<name>.fmu
//! - `fmpy`     build the FMUs, then validate and simulate each one with fmpy
//!   against its committed regression reference
//! - `references` rewrite each FMU crate's regression reference (tests/data/*.csv)
//! - `bench`    benchmarks (`cargo xtask bench poisson`, ...)
//! - `validate` long validations against the spec's cases (not part of CI)
//! - `fuzz`     random mutations of a valid scene through check and a short run (not CI)
//! - `doctor`   what the build found on this machine (libclang, gcc, python3) and where
//!
//! Every task that builds the FMI crates first makes sure a libclang exists
//! (setup.rs): the system's, or a project-local copy from PyPI.

mod bench;
mod fmus;
mod fuzz;
mod run;
mod setup;
mod test;
mod util;

use anyhow::{bail, Result};

const USAGE: &str =
    "usage: cargo xtask <run|test|fmus|fmpy|references|bench [name]|validate|fuzz|doctor> [args...]";

fn main() {
    if let Err(e) = real_main() {
        eprintln!("xtask: error: {e:#}");
        std::process::exit(1);
    }
}

/// `cargo xtask validate [scene-a|umf|mms] [args...]`: the long validations (not CI).
fn validate(args: &[String]) -> Result<()> {
    let (name, rest) = match args.split_first() {
        Some((n, r)) if !n.starts_with('-') => (n.as_str(), r),
        _ => ("scene-a", args),
    };
    match name {
        "scene-a" => util::run_cmd(
            util::cargo()
                .args(["run", "--release", "-p", "solver", "--example", "validate_scene_a", "--"])
                .args(rest),
        ),
        "umf" => util::run_cmd(
            util::cargo()
                .args(["run", "--release", "-p", "solver", "--example", "umf_sweep", "--"])
                .args(rest),
        ),
        // The two-fluid manufactured solution up to 128^2, planar and r-z.
        "mms" => util::run_cmd(util::cargo().args([
            "test",
            "--release",
            "-p",
            "solver",
            "--test",
            "two_fluid_manufactured",
            "--",
            "--ignored",
            "--nocapture",
        ])),
        other => bail!("unknown validation '{other}' (available: scene-a [--quick] [--t-end S] [--t-avg S] [--mesh NXxNZ]; umf; mms)"),
    }
}

fn real_main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some((task, rest)) = args.split_first() else {
        bail!("{USAGE}");
    };
    if matches!(
        task.as_str(),
        "run" | "test" | "fmus" | "fmpy" | "references" | "bench" | "fuzz"
    ) {
        let clang = setup::ensure_libclang()?;
        if clang.source == setup::Source::Wheel {
            eprintln!(
                "xtask: using the project-local libclang {}",
                clang.library.display()
            );
        }
    }
    match task.as_str() {
        "run" => run::run(rest),
        "doctor" => setup::doctor(),
        "test" => test::test(rest),
        "fmus" => fmus::build_all().map(|_| ()),
        "fmpy" => fmus::build_all().and_then(|_| fmus::fmpy_checks()),
        "references" => fmus::write_references(),
        "bench" => bench::bench(rest),
        "validate" => validate(rest),
        "fuzz" => fuzz::fuzz(rest),
        "-h" | "--help" | "help" => {
            println!("{USAGE}");
            Ok(())
        }
        other => bail!("unknown task '{other}'\n{USAGE}"),
    }
}
