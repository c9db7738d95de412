//! `cargo xtask run`: the default scene.

use crate::util::{cargo, run_cmd};
use anyhow::Result;

/// Runs the default scene; extra arguments go to `tribobed`.
pub fn run(args: &[String]) -> Result<()> {
    let mut cmd = cargo();
    cmd.args([
        "run",
        "--release",
        "--quiet",
        "--bin",
        "tribobed",
        "--",
        "demo",
    ]);
    cmd.args(args);
    run_cmd(&mut cmd)
}
