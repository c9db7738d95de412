//! `cargo xtask bench <name>` (placeholder, see issue 2).

use anyhow::{bail, Result};

/// Runs the named benchmark.
pub fn bench(args: &[String]) -> Result<()> {
    bail!("no benchmarks yet (asked for {args:?})")
}
