//! A run owns its output folder (issue 12, class 3): while one simulation
//! holds the folder, a second run into it is refused before it writes
//! anything, naming the process that holds it, and the first run's outputs
//! come out as if it had been alone.

mod common;

use common::{run, run_into, temp_dir, write_scene};
use orchestrator::algorithm::{RunOptions, Simulation};
use orchestrator::observer::output_lock::LOCK_FILE;
use orchestrator::unit::registry::Registry;
use orchestrator::RunError;
use std::path::Path;

/// The loop scene with its outputs.
fn scene() -> String {
    common::checkpointed_loop_scene("owned", 2)
}

/// Every file under `dir` (relative name, bytes), sorted; the lock file left out.
fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let e = e.unwrap();
            if e.file_type().unwrap().is_dir() {
                stack.push(e.path());
            } else if e.file_name() != LOCK_FILE {
                let name = e.path().strip_prefix(dir).unwrap().display().to_string();
                out.push((name, std::fs::read(e.path()).unwrap()));
            }
        }
    }
    out.sort();
    out
}

#[test]
fn a_second_run_into_a_held_folder_is_refused_and_the_first_is_intact() {
    let dir = temp_dir("owned");
    let out = dir.join("out");
    let scene = write_scene(&dir, "s.toml", &scene(), &out);
    let alone = dir.join("alone");
    run_into(&scene, alone.clone()).unwrap();
    let want = files(&alone);
    assert!(want.iter().any(|(n, _)| n == "s.csv"), "{want:?}");
    assert!(
        want.iter().any(|(n, _)| n.starts_with("checkpoints")),
        "{want:?}"
    );

    // The first run holds the folder from its start to its end.
    let registry = Registry::builtin();
    let plan = orchestrator::scene::check_file_with(&scene, &registry).unwrap();
    let mut first = Simulation::new(plan, &registry, &RunOptions::default()).unwrap();
    first.macro_step().unwrap();
    let second = run(&scene, RunOptions::default());
    match &second {
        Err(RunError::OutputInUse { dir: d, pid }) => {
            assert_eq!(d, &out);
            assert_eq!(*pid, Some(std::process::id()));
        }
        other => panic!("the second run was not refused: {other:?}"),
    }
    let message = second.unwrap_err().to_string();
    let expected = format!(
        "output folder {} is in use by another run (process {})",
        out.display(),
        std::process::id()
    );
    assert!(message.starts_with(&expected), "{message}");
    drop(first);

    // Undisturbed, the first run's outputs equal a run alone.
    let plan = orchestrator::scene::check_file_with(&scene, &registry).unwrap();
    let mut first = Simulation::new(plan, &registry, &RunOptions::default()).unwrap();
    assert!(matches!(
        run(&scene, RunOptions::default()),
        Err(RunError::OutputInUse { .. })
    ));
    first.run(false).unwrap();
    drop(first);
    assert_eq!(files(&out), want);
    // Released at the end: the next run may use the folder.
    run(&scene, RunOptions::default()).unwrap();
    assert_eq!(files(&out), want);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A scene whose CSV is named `name` is refused, the message saying `says`.
fn refused_name(name: &str, says: &str) {
    let bad = scene().replace("file = \"s.csv\"", &format!("file = \"{name}\""));
    let errs = orchestrator::scene::check_str(Path::new("bad.toml"), &bad)
        .unwrap_err()
        .0;
    assert_eq!(errs.len(), 1, "{errs:?}");
    assert_eq!(errs[0].key, "output.csv[0].file");
    assert!(errs[0].message.contains(says), "{}", errs[0]);
}

#[test]
fn no_output_may_take_the_lock_files_name() {
    refused_name(
        ".tribobed.lock",
        "the name of the output folder's lock file",
    );
}

#[test]
fn no_output_may_take_the_run_manifests_name() {
    refused_name("manifest.json", "the name of the run manifest");
}
