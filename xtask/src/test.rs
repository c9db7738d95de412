//! `cargo xtask test`: every test, as CI runs them.

use crate::util::cargo;
use anyhow::{bail, Context, Result};
use std::io::{BufRead, BufReader};
use std::process::Stdio;

/// Formatting check, the FMU build (the FMU tests load the packaged .fmu
/// files), the whole workspace's tests in release (the numerics need
/// optimisation to run in reasonable time), then the fmpy checks. Ends with
/// one summary line `xtask: N passed, M failed`.
pub fn test(args: &[String]) -> Result<()> {
    crate::util::run_cmd(cargo().args(["fmt", "--all", "--check"]))?;
    let fmus = crate::fmus::build_all()?;
    let (passed, failed, ignored) = cargo_test(args)?;
    crate::fmus::fmpy_checks()?;
    // Each FMU passed fmpy's validation and its simulation comparison.
    let passed = passed + 2 * fmus.len();
    println!("xtask: {passed} passed, {failed} failed, {ignored} skipped");
    if failed > 0 {
        bail!("{failed} tests failed");
    }
    Ok(())
}

/// Runs `cargo test --workspace --release`, echoing its output, and adds up
/// the `test result:` lines. Errors if cargo fails.
fn cargo_test(args: &[String]) -> Result<(usize, usize, usize)> {
    let mut cmd = cargo();
    cmd.args(["test", "--workspace", "--release"]).args(args);
    eprintln!("xtask: running {cmd:?}");
    let mut child = cmd
        .stdout(Stdio::piped())
        .spawn()
        .with_context(|| format!("could not start {cmd:?}"))?;
    let stdout = child.stdout.take().context("no stdout from cargo test")?;
    let (mut passed, mut failed, mut ignored) = (0, 0, 0);
    for line in BufReader::new(stdout).lines() {
        let line = line.context("reading cargo test output")?;
        println!("{line}");
        if let Some(rest) = line.trim().strip_prefix("test result: ") {
            passed += count(rest, "passed");
            failed += count(rest, "failed");
            ignored += count(rest, "ignored");
        }
    }
    let status = child.wait()?;
    if !status.success() {
        bail!("{cmd:?} failed with {status} ({passed} passed, {failed} failed)");
    }
    Ok((passed, failed, ignored))
}

/// The number before `word` in a `test result:` line (`ok. 5 passed; 0 failed; ...`).
fn count(line: &str, word: &str) -> usize {
    let words: Vec<&str> = line
        .split(|c: char| c.is_whitespace() || c == ';' || c == '.')
        .filter(|w| !w.is_empty())
        .collect();
    words
        .windows(2)
        .find(|w| w[1] == word)
        .and_then(|w| w[0].parse().ok())
        .unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::count;

    #[test]
    fn counts_a_cargo_test_result_line() {
        let l = "ok. 12 passed; 1 failed; 3 ignored; 0 measured; 0 filtered out; finished in 0.01s";
        assert_eq!(count(l, "passed"), 12);
        assert_eq!(count(l, "failed"), 1);
        assert_eq!(count(l, "ignored"), 3);
        assert_eq!(count("FAILED. 0 passed; 2 failed;", "failed"), 2);
    }
}
