//! `cargo xtask run`: the default scene, scene B (Poisson check,
//! scenes/poisson.toml), through `tribobed run` (outputs in out/poisson).
//! The electrostatics demo stays available as `tribobed demo`.

use crate::util::{cargo, run_cmd};
use anyhow::Result;

/// The scene `cargo xtask run` runs.
pub const DEFAULT_SCENE: &str = "scenes/poisson.toml";

/// Runs the default scene; extra arguments go to `tribobed run`.
pub fn run(args: &[String]) -> Result<()> {
    let mut cmd = cargo();
    cmd.args([
        "run",
        "--release",
        "--quiet",
        "--bin",
        "tribobed",
        "--",
        "run",
        DEFAULT_SCENE,
    ]);
    cmd.args(args);
    run_cmd(&mut cmd)
}
