//! Random mutations of a valid scene (deleted, inserted and duplicated
//! text, strange numbers, dropped lines): none may panic; every rejection
//! names a position inside the mutated file (file:line:col, a key and a
//! message); every accepted scene runs (to a few macro steps). Run in CI
//! with 3000 mutations and by `cargo xtask fuzz` with 10^4 or more.

use orchestrator::algorithm::{RunOptions, Simulation};
use orchestrator::scene::{check_str, Plan, SceneError};
use orchestrator::time::ticks_to_seconds;
use orchestrator::unit::registry::Registry;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use std::collections::BTreeMap;
use std::fmt;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Macro steps an accepted scene runs.
const RUN_STEPS: u64 = 5;

/// The scene file name the mutations are checked as.
const FILE: &str = "fuzz.toml";

/// What the mutations did.
#[derive(Debug, Default)]
pub struct Counts {
    pub mutations: u64,
    pub accepted: u64,
    /// Accepted scenes that ran their macro steps.
    pub ran: u64,
    /// Rejected scenes by the key (first part) of their first error.
    pub rejected: BTreeMap<String, u64>,
    pub panics: u64,
    /// Defects: an error without a usable position, an accepted scene
    /// that did not run (each with the scene text's error or run error).
    pub defects: Vec<String>,
    pub wall: Duration,
}

impl Counts {
    /// Fails unless no mutation panicked, every rejection named its
    /// position and every accepted scene ran; and some of each happened.
    pub fn assert_sound(&self) {
        assert_eq!(self.panics, 0, "{self}");
        assert!(self.defects.is_empty(), "{self}");
        assert!(self.accepted > 0 && self.ran == self.accepted, "{self}");
        assert!(self.rejected.values().sum::<u64>() > 0, "{self}");
    }
}

impl fmt::Display for Counts {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let rejected: u64 = self.rejected.values().sum();
        writeln!(
            f,
            "{} mutations in {:.1} s: {} accepted ({} ran {RUN_STEPS} macro steps), {rejected} rejected, {} panics, {} defects",
            self.mutations,
            self.wall.as_secs_f64(),
            self.accepted,
            self.ran,
            self.panics,
            self.defects.len()
        )?;
        for (kind, n) in &self.rejected {
            writeln!(f, "  rejected at {kind}: {n}")?;
        }
        for d in self.defects.iter().take(10) {
            writeln!(f, "  defect: {d}")?;
        }
        Ok(())
    }
}

/// Runs `n` mutations of `valid` from `seed`.
pub fn run(valid: &str, n: u64, seed: u64) -> Counts {
    let mut rng = StdRng::seed_from_u64(seed);
    let out = std::env::temp_dir().join(format!("tribobed-fuzz-{}", std::process::id()));
    let registry = Registry::builtin();
    let mut counts = Counts::default();
    let t0 = Instant::now();
    for _ in 0..n {
        let text = mutate(&mut rng, valid);
        let outcome = catch_unwind(AssertUnwindSafe(|| one(&text, &registry, &out)));
        counts.mutations += 1;
        match outcome {
            Err(_) => counts.panics += 1,
            Ok(Outcome::Ran) => {
                counts.accepted += 1;
                counts.ran += 1;
            }
            Ok(Outcome::DidNotRun(why)) => {
                counts.accepted += 1;
                counts.defects.push(format!("accepted but {why}:\n{text}"));
            }
            Ok(Outcome::Rejected(errors)) => {
                let kind = errors.first().map_or("(none)".to_string(), kind_of);
                *counts.rejected.entry(kind).or_default() += 1;
                if errors.is_empty() {
                    counts
                        .defects
                        .push(format!("rejected with no error:\n{text}"));
                }
                for e in &errors {
                    if let Some(why) = unplaced(e, &text) {
                        counts.defects.push(format!("{e}: {why}"));
                    }
                }
            }
        }
    }
    counts.wall = t0.elapsed();
    let _ = std::fs::remove_dir_all(&out);
    counts
}

enum Outcome {
    Ran,
    DidNotRun(String),
    Rejected(Vec<SceneError>),
}

/// Checks one mutated scene and runs it if accepted.
fn one(text: &str, registry: &Registry, out: &Path) -> Outcome {
    match check_str(Path::new(FILE), text) {
        Ok(plan) => match run_briefly(plan, registry, out.to_path_buf()) {
            Ok(()) => Outcome::Ran,
            Err(why) => Outcome::DidNotRun(why),
        },
        Err(errors) => Outcome::Rejected(errors.0),
    }
}

/// Runs an accepted plan for a few macro steps (or to its stop time).
fn run_briefly(plan: Plan, registry: &Registry, out: PathBuf) -> Result<(), String> {
    if plan.stop <= plan.start {
        return Err(format!("stop {} <= start {}", plan.stop, plan.start));
    }
    let stop = plan
        .stop
        .min(plan.start.saturating_add(RUN_STEPS * plan.step));
    let options = RunOptions {
        out_dir: Some(out),
        stop_time: Some(ticks_to_seconds(stop)),
        ..Default::default()
    };
    let mut sim = Simulation::new(plan, registry, &options).map_err(|e| e.to_string())?;
    sim.run(false).map(|_| ()).map_err(|e| e.to_string())
}

/// The section an error's key names (`unit`, `connection`, `output`, ...),
/// or "syntax" for a key that is none (TOML syntax, a mangled key).
fn kind_of(e: &SceneError) -> String {
    let first = e.key.split(['.', '[']).next().unwrap_or_default();
    let sections = [
        "scene",
        "algorithm",
        "unit",
        "connection",
        "output",
        "checkpoint",
    ];
    if sections.contains(&first) {
        first.to_string()
    } else {
        "syntax".to_string()
    }
}

/// Why an error does not name a usable position in `text` (None if it does).
fn unplaced(e: &SceneError, text: &str) -> Option<String> {
    if e.file != Path::new(FILE) {
        return Some(format!("names file {}", e.file.display()));
    }
    if e.key.is_empty() || e.message.is_empty() {
        return Some("names no key or has no message".into());
    }
    let lines: Vec<&str> = text.split('\n').collect();
    let Some(line) = e.line.checked_sub(1).and_then(|l| lines.get(l)) else {
        return Some(format!(
            "line {} is not in the {}-line file",
            e.line,
            lines.len()
        ));
    };
    if e.column == 0 || e.column > line.chars().count() + 1 {
        return Some(format!("column {} is not on line {}", e.column, e.line));
    }
    None
}

/// One to three random edits of `valid`.
fn mutate(rng: &mut StdRng, valid: &str) -> String {
    let pieces = [
        "=",
        "\"",
        "[",
        "]",
        "{",
        "}",
        ",",
        ".",
        "\n",
        "0",
        "-1",
        "1e400",
        "nan",
        "inf",
        "[[unit]]",
        "x",
        "é",
        "#",
        "'",
        "4000000000000",
    ];
    let lines: Vec<&str> = valid.lines().collect();
    let mut text = valid.to_string();
    for _ in 0..rng.random_range(1..4) {
        match rng.random_range(0..5) {
            0 => {
                // Delete a range of characters (on char boundaries).
                let chars: Vec<char> = text.chars().collect();
                let a = rng.random_range(0..chars.len());
                let b = (a + rng.random_range(1..20)).min(chars.len());
                text = chars[..a].iter().chain(&chars[b..]).collect();
            }
            1 => {
                let chars: Vec<char> = text.chars().collect();
                let a = rng.random_range(0..=chars.len());
                let p = pieces[rng.random_range(0..pieces.len())];
                text = chars[..a].iter().collect::<String>()
                    + p
                    + &chars[a..].iter().collect::<String>();
            }
            2 => {
                // Duplicate a line somewhere.
                let mut ls: Vec<&str> = text.lines().collect();
                if !ls.is_empty() {
                    let l = ls[rng.random_range(0..ls.len())];
                    ls.insert(rng.random_range(0..=ls.len()), l);
                }
                text = ls.join("\n");
            }
            3 => text = strange_number(rng, &text),
            _ => {
                // Drop a random line of the valid scene.
                let mut ls: Vec<&str> = lines.clone();
                ls.remove(rng.random_range(0..ls.len()));
                text = ls.join("\n");
            }
        }
    }
    text
}

/// Replaces some numbers of the scene with strange ones.
fn strange_number(rng: &mut StdRng, text: &str) -> String {
    let strange = [
        "0",
        "-3",
        "1e300",
        "0.0000000001",
        "3.5",
        "18446744073709551615",
        "nan",
        "\"2\"",
    ];
    let s = strange[rng.random_range(0..strange.len())];
    let mut text = text.to_string();
    for n in ["0.1", "0.01", "2.0", "= 4", "= 2 "] {
        if rng.random_bool(0.3) {
            text = text.replacen(
                n,
                &n.replace(|c: char| c.is_ascii_digit() || c == '.', "")
                    .replace("= ", &format!("= {s}")),
                1,
            );
        }
    }
    text
}
