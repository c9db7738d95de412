//! The CLI under hostile conditions (issue 12): a broken stdout (closed pipe,
//! full disk) neither panics nor costs the results files; an output folder in
//! use by another process is refused, naming that process; every message is
//! said once, with its path, and numbers stay compact.

mod common;

use common::{root, TempDir};

use orchestrator::observer::output_lock::OutputLock;
use std::path::Path;
use std::process::{Command, Output, Stdio};

fn tribobed() -> Command {
    Command::new(env!("CARGO_BIN_EXE_tribobed"))
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Runs with stdout connected to a pipe whose reading end is closed before
/// the command writes anything.
fn with_closed_stdout(cmd: &mut Command) -> Output {
    let mut child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    child.wait_with_output().unwrap()
}

/// Runs with stdout on /dev/full (every write fails with ENOSPC).
fn with_full_stdout(cmd: &mut Command) -> Output {
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    cmd.stdout(full).stderr(Stdio::piped()).output().unwrap()
}

/// The folder's files (name, bytes), sorted; the lock file and the run
/// manifest (its times, paths and command line are the run's own) left out.
fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap())
        .filter(|e| e.file_type().unwrap().is_file())
        .map(|e| (e.file_name().to_string_lossy().into_owned(), e.path()))
        .filter(|(n, _)| n != ".tribobed.lock" && n != "manifest.json")
        .map(|(n, p)| (n, std::fs::read(p).unwrap()))
        .collect();
    v.sort();
    v
}

fn charging(out: &Path) -> Command {
    let mut c = tribobed();
    c.args(["run", "--quiet", "--out"])
        .arg(out)
        .arg(root().join("scenes/charging_kinetics.toml"));
    c
}

fn fit_kinetics(out: &Path) -> Command {
    let mut c = tribobed();
    c.arg("fit-kinetics")
        .arg(root().join("data/lab/charge_kinetics.csv"))
        .arg("--out")
        .arg(out);
    c
}

// ---- Class 2: a broken stdout ----

#[test]
fn a_closed_stdout_costs_neither_the_run_nor_its_files() {
    let d = TempDir::new("pipe");
    let reference = d.0.join("reference");
    let o = charging(&reference).output().unwrap();
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(text(&o.stdout).contains("reached t = 1200 s"));
    let want = files(&reference);
    assert!(want.iter().any(|(n, _)| n == "charge.csv"), "{want:?}");

    let out = d.0.join("closed");
    let o = with_closed_stdout(&mut charging(&out));
    let err = text(&o.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_ne!(o.status.code(), Some(101), "{err}");
    // The reader went away: not an error (as for any filter in a pipe).
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert_eq!(files(&out), want, "outputs differ from a run with a stdout");

    // fit-kinetics prints its table before it writes its files.
    let reference = d.0.join("fit-reference");
    assert!(fit_kinetics(&reference).output().unwrap().status.success());
    let out = d.0.join("fit-closed");
    let o = with_closed_stdout(&mut fit_kinetics(&out));
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert_eq!(files(&out), files(&reference));
    assert!(files(&out).iter().any(|(n, _)| n == "fit_kinetics.csv"));
}

#[test]
fn a_full_stdout_is_reported_and_the_files_are_written() {
    let d = TempDir::new("full");
    let reference = d.0.join("reference");
    assert!(charging(&reference).output().unwrap().status.success());
    let out = d.0.join("full");
    let o = with_full_stdout(&mut charging(&out));
    let err = text(&o.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("tribobed: error: writing to standard output: No space left on device"),
        "{err}"
    );
    assert!(
        err.contains("the command's files, if any, were written in full"),
        "{err}"
    );
    assert_eq!(files(&out), files(&reference));

    let reference = d.0.join("fit-reference");
    assert!(fit_kinetics(&reference).output().unwrap().status.success());
    let out = d.0.join("fit-full");
    let o = with_full_stdout(&mut fit_kinetics(&out));
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stderr));
    assert_eq!(files(&out), files(&reference));
}

// ---- Class 3: an output folder in use ----

#[test]
fn a_folder_held_by_another_process_is_refused_with_its_pid() {
    let d = TempDir::new("lock");
    let out = d.0.join("out");
    std::fs::create_dir_all(&out).unwrap();
    // This test process holds the folder as a running `tribobed run` would.
    let held = OutputLock::acquire(&out).unwrap();
    let o = charging(&out).output().unwrap();
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    let expected = format!(
        "tribobed: error: output folder {} is in use by another run (process {})",
        out.display(),
        std::process::id()
    );
    assert!(err.contains(&expected), "expected {expected}\ngot {err}");
    // Refused before writing anything.
    assert!(files(&out).is_empty(), "{:?}", files(&out));
    // The other commands that write a folder hold it the same way.
    let mut umf = tribobed();
    umf.arg("umf")
        .arg(root().join("data/lab/umf_pressure_drop.csv"))
        .arg("--out")
        .arg(&out);
    let mut demo = tribobed();
    demo.args(["demo", "--nx", "8", "--nz", "8", "--out"])
        .arg(&out);
    for mut cmd in [fit_kinetics(&out), umf, demo] {
        let o = cmd.output().unwrap();
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert!(err.contains(&expected), "expected {expected}\ngot {err}");
        assert!(files(&out).is_empty(), "{:?}", files(&out));
    }
    drop(held);
    let o = charging(&out).output().unwrap();
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(out.join("charge.csv").exists());
}

// ---- Class 8: messages ----

#[test]
fn run_says_each_scene_error_once() {
    let d = TempDir::new("twice");
    let scene = d.0.join("bad.toml");
    let good = std::fs::read_to_string(root().join("scenes/charging_kinetics.toml")).unwrap();
    std::fs::write(&scene, good.replace("step = 1.0", "step = \"one\"")).unwrap();
    for sub in ["check", "run"] {
        let o = tribobed().arg(sub).arg(&scene).output().unwrap();
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert_eq!(
            err.matches("invalid type: string \"one\"").count(),
            1,
            "{sub}: {err}"
        );
        assert_eq!(err.matches("scene has 1 error").count(), 1, "{sub}: {err}");
    }
}

#[test]
fn os_errors_name_their_path_once() {
    let d = TempDir::new("oserr");
    let dir = d.0.join("a-folder");
    std::fs::create_dir_all(&dir).unwrap();
    let file = d.0.join("a-file");
    std::fs::write(&file, "x").unwrap();
    let cases: Vec<(Command, String)> = vec![
        {
            let mut c = tribobed();
            c.arg("fit-kinetics").arg(&dir);
            (
                c,
                format!("{}: Is a directory (os error 21)", dir.display()),
            )
        },
        {
            let mut c = tribobed();
            c.arg("umf").arg(&dir);
            (
                c,
                format!("{}: Is a directory (os error 21)", dir.display()),
            )
        },
        (
            charging(&file),
            format!("{}: File exists (os error 17)", file.display()),
        ),
        {
            let mut c = fit_kinetics(&file);
            c.arg("--plot");
            (
                c,
                format!(
                    "creating output folder {}: File exists (os error 17)",
                    file.display()
                ),
            )
        },
    ];
    for (mut cmd, expected) in cases {
        let o = cmd.output().unwrap();
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert!(err.contains(&expected), "expected {expected}\ngot {err}");
        assert_eq!(err.matches("(os error").count(), 1, "{err}");
    }
}

#[test]
fn huge_numbers_are_printed_compactly() {
    let d = TempDir::new("huge");
    let scene = d.0.join("huge.toml");
    let good = std::fs::read_to_string(root().join("scenes/charging_kinetics.toml")).unwrap();
    std::fs::write(
        &scene,
        good.replace("stop_time = 1200.0", "stop_time = 1e300"),
    )
    .unwrap();
    let o = tribobed().arg("check").arg(&scene).output().unwrap();
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("1e300 s is too long"), "{err}");
    assert!(!err.contains("0000000000"), "{err}");
    let o = tribobed()
        .args([
            "demo", "--nx", "8", "--nz", "8", "--alpha", "1e300", "--out",
        ])
        .arg(d.0.join("demo"))
        .output()
        .unwrap();
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("got 1e300"), "{err}");
    assert!(!err.contains("0000000000"), "{err}");
    // A valid huge value in the report printed on stdout.
    let o = tribobed()
        .args([
            "demo",
            "--nx",
            "8",
            "--nz",
            "8",
            "--bed-height",
            "1e300",
            "--out",
        ])
        .arg(d.0.join("demo"))
        .output()
        .unwrap();
    let out = text(&o.stdout);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(out.contains("up to 1e300 m"), "{out}");
    assert!(!out.contains("0000000000"), "{out}");
}
