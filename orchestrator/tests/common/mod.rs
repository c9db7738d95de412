//! Helpers shared by the orchestrator's integration tests.
#![allow(dead_code)]

use orchestrator::algorithm::{RunOptions, RunSummary, Simulation};
use orchestrator::unit::registry::Registry;
use std::path::{Path, PathBuf};

/// A fresh temporary folder for one test.
pub fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tribobed-orch-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The feedback loop most orchestrator tests run: a mock integrator and a
/// mock gain (rate = -k x, lagged back), Rokkam with a 0.01 s step to
/// t = 1 s, outputs in `@OUT@` without a progress bar; `tail` adds the
/// output files, checkpoints and the like (TOML sections).
pub fn loop_scene(name: &str, tail: &str) -> String {
    format!(
        "{}{}\n{OUTPUT_HEAD}\n{tail}",
        scene_head(name, "1.0", "rokkam", "0.01"),
        feedback_units("", "")
    )
}

/// [`loop_scene`] writing x and the rate to `s.csv`, with a checkpoint
/// every 0.25 s of which the last `keep` are kept.
pub fn checkpointed_loop_scene(name: &str, keep: u32) -> String {
    loop_scene(
        name,
        &format!(
            r#"[[output.csv]]
file = "s.csv"
variables = ["integrator.x", "gain.rate"]

[checkpoint]
every = 0.25
keep = {keep}
"#
        ),
    )
}

/// A field source read by a relay, as TOML: `source` (mock_source) and
/// `relay` (mock_relay) with `source.value` connected to `relay.input`;
/// `source` and `relay` are the lines of each unit after its `native` key
/// (e.g. `"parameters = { nx = 4, nz = 2 }"`).
pub fn source_relay_units(source: &str, relay: &str) -> String {
    format!(
        r#"
[[unit]]
name = "source"
native = "mock_source"
{source}

[[unit]]
name = "relay"
native = "mock_relay"
{relay}

[[connection]]
from = "source.value"
to = "relay.input"
"#
    )
}

/// The two units of the feedback loop and their connections, as TOML:
/// `integrator` (mock_integrator) and `gain` (mock_gain), integrator.x to
/// gain.x and gain.rate lagged back to integrator.rate. `integrator` and
/// `gain` are their parameter tables (e.g. `"{ x0 = 1.0 }"`), empty for the
/// defaults (x0 = 0, k = 1 1/s).
pub fn feedback_units(integrator: &str, gain: &str) -> String {
    let parameters = |table: &str| {
        if table.is_empty() {
            String::new()
        } else {
            format!("parameters = {table}\n")
        }
    };
    format!(
        r#"
[[unit]]
name = "integrator"
native = "mock_integrator"
{}
[[unit]]
name = "gain"
native = "mock_gain"
{}
[[connection]]
from = "integrator.x"
to = "gain.x"

[[connection]]
from = "gain.rate"
to = "integrator.rate"
lagged = true
"#,
        parameters(integrator),
        parameters(gain)
    )
}

/// The coupling of a `cfd` unit (mock_cfd or the CFD FMU) with an
/// `electrostatics` unit, as TOML: the solids' volume fractions and charges
/// to the Poisson solve, its Lorentz forces lagged back.
pub const CFD_ELECTROSTATICS_CONNECTIONS: &str = r#"[[connection]]
from = "cfd.alpha_s"
to = "electrostatics.alpha_s"

[[connection]]
from = "cfd.q_s"
to = "electrostatics.q_s"

[[connection]]
from = "electrostatics.f_es_x"
to = "cfd.f_es_x"
lagged = true

[[connection]]
from = "electrostatics.f_es_z"
to = "cfd.f_es_z"
lagged = true
"#;

/// The `[output]` table of the test scenes: files in `@OUT@`, no progress bar.
pub const OUTPUT_HEAD: &str = r#"[output]
dir = "@OUT@"
progress = false
"#;

/// The `[scene]` and `[algorithm]` tables of a test scene: `name`, the stop
/// time (s), the master algorithm's kind and its step (s); the caller adds
/// any further algorithm keys on the lines that follow.
pub fn scene_head(
    name: &str,
    stop_time: impl std::fmt::Display,
    kind: &str,
    step: impl std::fmt::Display,
) -> String {
    format!(
        r#"[scene]
name = "{name}"
stop_time = {stop_time}

[algorithm]
kind = "{kind}"
step = {step}
"#
    )
}

/// Writes a scene (with `@OUT@` replaced by `out`) and returns its path.
pub fn write_scene(dir: &Path, name: &str, text: &str, out: &Path) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text.replace("@OUT@", &out.display().to_string())).unwrap();
    p
}

/// Checks and runs a scene file.
pub fn run(path: &Path, options: RunOptions) -> Result<RunSummary, orchestrator::RunError> {
    let registry = Registry::builtin();
    let plan = orchestrator::scene::check_file_with(path, &registry)?;
    let mut sim = Simulation::new(plan, &registry, &options)?;
    sim.run(false)
}

/// [`run`] to `stop_time` (s) instead of the scene's own stop time.
pub fn run_until(path: &Path, stop_time: f64) -> Result<RunSummary, orchestrator::RunError> {
    run(
        path,
        RunOptions {
            stop_time: Some(stop_time),
            ..Default::default()
        },
    )
}

/// [`run`] continued from the checkpoint file `checkpoint`.
pub fn run_from(path: &Path, checkpoint: PathBuf) -> Result<RunSummary, orchestrator::RunError> {
    run(
        path,
        RunOptions {
            restart: Some(checkpoint),
            ..Default::default()
        },
    )
}

/// [`run`] with the outputs in `out_dir` instead of the scene's folder.
pub fn run_into(path: &Path, out_dir: PathBuf) -> Result<RunSummary, orchestrator::RunError> {
    run(
        path,
        RunOptions {
            out_dir: Some(out_dir),
            ..Default::default()
        },
    )
}

/// Reads a CSV (with the `csv` crate) into its header and rows of f64.
pub fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let fail = |e: csv::Error| format!("{}: {e}", path.display());
    let mut r = csv::Reader::from_path(path).map_err(fail).unwrap();
    let header = r
        .headers()
        .map_err(fail)
        .unwrap()
        .iter()
        .map(str::to_string)
        .collect();
    let rows = r
        .records()
        .map(|rec| {
            let rec = rec.map_err(fail).unwrap();
            rec.iter().map(|v| v.parse::<f64>().unwrap()).collect()
        })
        .collect();
    (header, rows)
}
