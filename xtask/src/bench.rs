//! `cargo xtask bench <name> [args...]`: the project's benchmarks.
//!
//! - `poisson`: multigrid (V, FMG, MG-PCG) vs faer sparse Cholesky vs plain CG
//!   on the 2-D Poisson problem at 64^2 .. 1024^2 cells, printed as tables
//!   (solver/benches/poisson.rs). `cargo xtask bench poisson --quick` stops at 256^2.
//! - `pressure`: multigrid and MG-PCG on bubbling-bed pressure-correction
//!   operators, hierarchy refresh after a coefficient change, warm-started
//!   1e-2 reduction solves (solver/benches/pressure_correction.rs;
//!   `--quick` stops the square grids at 256^2).
//! - `cfd`: the two-fluid unit alone on scene A's bed (solver/benches/cfd.rs):
//!   CPU-s per simulated second, cell-updates per CPU-second, dt/Courant,
//!   outer iterations, regime and breakdown; `--quick`, `--reference` (Courant 0.1 check).
//! - `pareto-poisson`: time vs error (against the manufactured solution) of
//!   every mesh x tolerance x cycle x backend; writes report/pareto-poisson.csv
//!   and .png with the front and the chosen defaults marked
//!   (solver/benches/pareto_poisson.rs).
//! - `coupling`: FMU-backend vs native-backend run time of the same coupled
//!   scene (orchestrator/benches/coupling.rs, criterion); builds the FMUs first
//!   so they come from the same tree as the native units.

use crate::util::{cargo, run_cmd};
use anyhow::{bail, Result};

const BENCHES: &[(&str, &str)] = &[
    (
        "poisson",
        "multigrid vs faer direct vs CG on the Poisson problem, 64^2 .. 1024^2 cells",
    ),
    (
        "pressure",
        "multigrid on bubbling-bed pressure-correction operators: factors, refresh, warm 1e-2 solves",
    ),
    (
        "cfd",
        "the two-fluid unit alone on scene A's bed: CPU-s per simulated second, cell-updates/CPU-s, breakdown",
    ),
    (
        "pareto-poisson",
        "time/error front of the Poisson solve: report/pareto-poisson.csv and .png",
    ),
    (
        "coupling",
        "coupling overhead: FMU backend vs native backend on a 10^4-cell x 3-phase scene",
    ),
];

/// Runs the named benchmark; extra arguments go to the benchmark binary.
pub fn bench(args: &[String]) -> Result<()> {
    let Some((name, rest)) = args.split_first() else {
        let list: Vec<String> = BENCHES
            .iter()
            .map(|(n, what)| format!("  {n}: {what}"))
            .collect();
        bail!(
            "usage: cargo xtask bench <name> [args...]\nbenchmarks:\n{}",
            list.join("\n")
        );
    };
    match name.as_str() {
        "poisson" => run_cmd(
            cargo()
                .args(["bench", "-p", "solver", "--bench", "poisson", "--"])
                .args(rest),
        ),
        "cfd" => run_cmd(
            cargo()
                .args(["bench", "-p", "solver", "--bench", "cfd", "--"])
                .args(rest),
        ),
        "pressure" => run_cmd(
            cargo()
                .args([
                    "bench",
                    "-p",
                    "solver",
                    "--bench",
                    "pressure_correction",
                    "--",
                ])
                .args(rest),
        ),
        "pareto-poisson" => run_cmd(
            cargo()
                .args(["bench", "-p", "solver", "--bench", "pareto_poisson", "--"])
                .args(rest),
        ),
        "coupling" => {
            crate::fmus::build_all()?;
            run_cmd(
                cargo()
                    .env("TRIBOBED_FMUS", crate::fmus::target_dir().join("fmus"))
                    .args(["bench", "-p", "orchestrator", "--bench", "coupling", "--"])
                    .args(rest),
            )
        }
        other => bail!(
            "unknown benchmark '{other}'; known: {}",
            BENCHES
                .iter()
                .map(|(n, _)| *n)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}
