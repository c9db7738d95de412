//! A restart says what it replaces, and a run cleans up after interrupted
//! writers (issue 12, class 4): continuing a finished run from an earlier
//! checkpoint names the finished results it rewrites; temporary files that
//! a killed run left in the output folder are removed at the start, those
//! of a process that still runs are not.

mod common;

use common::{run, temp_dir, write_scene};
use orchestrator::algorithm::{RunOptions, Simulation};
use orchestrator::unit::registry::Registry;

/// The loop scene with its outputs.
fn scene() -> String {
    common::checkpointed_loop_scene("notice", 4)
}

#[test]
fn a_restart_names_the_finished_results_it_replaces() {
    let dir = temp_dir("notice");
    let out = dir.join("out");
    let scene = write_scene(&dir, "s.toml", &scene(), &out);
    let summary = run(&scene, RunOptions::default()).unwrap();
    let first = summary.checkpoints.first().cloned().unwrap();
    let registry = Registry::builtin();
    let plan = orchestrator::scene::check_file_with(&scene, &registry).unwrap();
    let sim = Simulation::new(
        plan,
        &registry,
        &RunOptions {
            restart: Some(first),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(sim.replaced_results(), &[out.join("s.csv")]);
    drop(sim);
    // A fresh run replaces nothing it continues from.
    let plan = orchestrator::scene::check_file_with(&scene, &registry).unwrap();
    let sim = Simulation::new(plan, &registry, &RunOptions::default()).unwrap();
    assert!(sim.replaced_results().is_empty());
    drop(sim);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn temporary_files_of_dead_writers_are_removed_at_the_start() {
    let dir = temp_dir("sweep");
    let out = dir.join("out");
    let scene = write_scene(&dir, "s.toml", &scene(), &out);
    std::fs::create_dir_all(out.join("checkpoints")).unwrap();
    // pid 4294967 is above Linux's largest pid (4194304): no such process.
    let dead = [
        out.join("s.png.tmp4294967"),
        out.join("checkpoints")
            .join("checkpoint_00000000000000000001.ckpt.tmp4294967"),
    ];
    for p in &dead {
        std::fs::write(p, "half written").unwrap();
    }
    // Ours (a live process) stays.
    let live = out.join(format!("other.tmp{}", std::process::id()));
    std::fs::write(&live, "in progress").unwrap();
    let registry = Registry::builtin();
    let plan = orchestrator::scene::check_file_with(&scene, &registry).unwrap();
    let sim = Simulation::new(plan, &registry, &RunOptions::default()).unwrap();
    let mut want = dead.to_vec();
    want.sort();
    assert_eq!(sim.swept_temporaries(), want.as_slice());
    assert!(dead.iter().all(|p| !p.exists()));
    assert!(live.exists());
    drop(sim);
    std::fs::remove_dir_all(&dir).unwrap();
}
