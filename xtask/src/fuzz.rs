//! `cargo xtask fuzz [--mutations N] [--seed S]`: random mutations of a
//! valid scene through `check` and, where accepted, a short run (the
//! orchestrator's `many_random_mutations` test, outside CI). It prints the
//! counts (accepted and run, rejected by the key of their first error,
//! panics) and fails on any panic, any rejection without a file:line:col
//! inside the scene, or any accepted scene that does not run.

use crate::util;
use anyhow::{bail, Context, Result};

/// Mutations when `--mutations` is not given.
const DEFAULT_MUTATIONS: u64 = 10_000;

pub fn fuzz(args: &[String]) -> Result<()> {
    let mut mutations = DEFAULT_MUTATIONS;
    let mut seed = 1u64;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut value = |name: &str| -> Result<u64> {
            let v = it.next().with_context(|| format!("{name} needs a value"))?;
            v.parse()
                .with_context(|| format!("{name} {v}: not a whole number"))
        };
        match a.as_str() {
            "--mutations" => mutations = value("--mutations")?,
            "--seed" => seed = value("--seed")?,
            other => bail!(
                "unknown argument '{other}' (usage: cargo xtask fuzz [--mutations N] [--seed S])"
            ),
        }
    }
    util::run_cmd(
        util::cargo()
            .args([
                "test",
                "--release",
                "-p",
                "orchestrator",
                "--test",
                "validation",
            ])
            .args([
                "--",
                "--ignored",
                "--exact",
                "many_random_mutations",
                "--nocapture",
            ])
            .env("TRIBOBED_FUZZ_MUTATIONS", mutations.to_string())
            .env("TRIBOBED_FUZZ_SEED", seed.to_string()),
    )
}
