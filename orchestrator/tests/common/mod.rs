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
        r#"[scene]
name = "{name}"
stop_time = 1.0

[algorithm]
kind = "rokkam"
step = 0.01

[[unit]]
name = "integrator"
native = "mock_integrator"

[[unit]]
name = "gain"
native = "mock_gain"

[[connection]]
from = "integrator.x"
to = "gain.x"

[[connection]]
from = "gain.rate"
to = "integrator.rate"
lagged = true

[output]
dir = "@OUT@"
progress = false

{tail}"#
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
