//! Aborts on allocation (issue 12, class 1): sizes that pass every limit but
//! exceed the memory this process can get are refused up front, with the
//! memory they would need, by `check`, `run` and `demo` (under a 3 GB
//! address-space limit, `ulimit -v`, so the test is the same on every
//! machine), and the process ends with an error, not SIGABRT.

mod common;

use common::{root, TempDir};

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// `tribobed args...` under `ulimit -v 3000000` (3 GB of address space).
fn tribobed_in_3gb(args: &[&str]) -> Output {
    let mut line = String::from("ulimit -v 3000000 && exec \"$0\"");
    for i in 0..args.len() {
        line += &format!(" \"${}\"", i + 1);
    }
    Command::new("sh")
        .arg("-c")
        .arg(line)
        .arg(env!("CARGO_BIN_EXE_tribobed"))
        .args(args)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Scene B on a 4096 x 4096 grid with 8 phases: within the unit's limits
/// (4096 per side, 16 phases) and every array limit, about 20 GiB of memory.
fn big_scene(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(root().join("scenes/poisson.toml")).unwrap();
    let from = "nx = 32, nz = 32, n_phases = 1,";
    assert!(text.contains(from));
    let text = text
        .replace(from, "nx = 4096, nz = 4096, n_phases = 8,")
        .replace(
            "spacing = [0.003125, 0.003125]",
            "spacing = [2.44140625e-5, 2.44140625e-5]",
        );
    let p = dir.join("big.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn assert_refused(o: &Output, what: &str) {
    let e = stderr(o);
    // An error exit, not a signal (SIGABRT) or a panic (101).
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains(what), "{e}");
    assert!(
        e.contains("GiB of memory, more than the") && e.contains("this process can get"),
        "{e}"
    );
    assert!(!e.contains("memory allocation of"), "{e}");
}

#[test]
fn check_refuses_a_scene_the_memory_cannot_hold() {
    let d = TempDir::new("check");
    let scene = big_scene(&d.0);
    let o = tribobed_in_3gb(&["check", scene.to_str().unwrap()]);
    assert_refused(
        &o,
        "unit 'electrostatics' (nx = 4096, nz = 4096, n_phases = 8) needs about",
    );
    assert!(
        stderr(&o).contains("`unit.electrostatics`"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn run_refuses_it_before_writing_anything() {
    let d = TempDir::new("run");
    let scene = big_scene(&d.0);
    let out = d.0.join("out");
    let o = tribobed_in_3gb(&[
        "run",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
        scene.to_str().unwrap(),
    ]);
    assert_refused(
        &o,
        "unit 'electrostatics' (nx = 4096, nz = 4096, n_phases = 8)",
    );
    assert!(!out.exists(), "the run created its output folder");
}

#[test]
fn demo_has_a_grid_limit_and_a_memory_budget() {
    let d = TempDir::new("demo");
    let out = d.0.to_str().unwrap();
    let o = tribobed_in_3gb(&["demo", "--nx", "4096", "--nz", "4096", "--out", out]);
    assert_refused(&o, "demo on 4096 x 4096 cells needs about");
    let o = tribobed_in_3gb(&["demo", "--nx", "100000", "--out", out]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("--nx must be in 1..=4096, got 100000"),
        "{}",
        stderr(&o)
    );
    assert!(!d.0.join("phi.csv").exists());
}
