//! Checkpoint and restart: a run interrupted and continued from a checkpoint
//! writes exactly the same files, byte for byte, as an uninterrupted run.

mod common;
use common::*;
use orchestrator::algorithm::RunOptions;
use std::path::Path;

/// The scene's units and connections: a field source read by a relay that
/// steps every third macro step, beside the feedback loop (outputs and
/// checkpoints are added by each test).
fn units() -> String {
    format!(
        "\n{}{}{}",
        scene_head("restartable", "1.0", "rokkam", "0.01"),
        source_relay_units(
            "parameters = { nx = 4, nz = 3, rate = 0.5, offset = 0.1 }",
            "every = 3\nparameters = { nx = 4, nz = 3, gain = -2.0 }"
        ),
        feedback_units("{ x0 = 1.0 }", "{ k = 3.0 }")
    )
}

/// The scene with the field outputs (snapshots, profile) and without the
/// stiff unit.
fn field_scene() -> String {
    let head = units();
    format!("{head}{FIELD_SCENE_TAIL}").replace(", \"stiff.x\"", "")
}

fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| {
            let e = e.unwrap();
            e.file_type().unwrap().is_file().then(|| {
                (
                    e.file_name().to_string_lossy().into_owned(),
                    std::fs::read(e.path()).unwrap(),
                )
            })
        })
        .collect();
    out.sort();
    out
}

const FIELD_SCENE_TAIL: &str = r#"
[output]
dir = "@OUT@"
progress = false

[[output.csv]]
file = "series.csv"
variables = ["integrator.x", "gain.rate", "relay.output[5]", "relay.output:mean", "source.total", "stiff.x"]

[[output.vtk]]
name = "relay"
variables = ["relay.output", "source.value"]
spacing = [0.01, 0.02]
every = 0.1

[[output.profile]]
file = "profile.csv"
variable = "relay.output"
weight = "source.value"
heights = [0.01, 0.05]
spacing = [0.01, 0.02]
start = 0.2

[output.snapshots]
times = [0.3, 0.8]

[checkpoint]
every = 0.25
keep = 3
"#;

#[test]
fn restart_from_a_checkpoint_reproduces_the_uninterrupted_run_bit_for_bit() {
    let dir = temp_dir("restart2");
    let head = units();
    let scene = format!(
        "{head}\n[[unit]]\nname = \"stiff\"\nnative = \"mock_stiff\"\nevery = 2\nparameters = {{ lambda = 5.0 }}\n{FIELD_SCENE_TAIL}"
    );
    let full_out = dir.join("full");
    let full_scene = write_scene(&dir, "full.toml", &scene, &full_out);
    let full = run(&full_scene, RunOptions::default()).unwrap();
    assert_eq!(full.checkpoints.len(), 3);

    // The same scene stopped at 0.6 s (after the checkpoints at 0.25 and 0.5 s) ...
    let part_out = dir.join("part");
    let part_scene = write_scene(&dir, "part.toml", &scene, &part_out);
    let part = run_until(&part_scene, 0.6).unwrap();
    let ckpt = part.checkpoints.last().unwrap().clone();
    assert!(
        ckpt.to_string_lossy()
            .contains("checkpoint_00000000000500000000.ckpt"),
        "{}",
        ckpt.display()
    );
    // ... continued from the 0.5 s checkpoint to the end.
    let cont = run_from(&part_scene, ckpt).unwrap();
    assert_eq!(cont.macro_steps, full.macro_steps);
    for (u, v) in cont.skip.units.iter().zip(&full.skip.units) {
        assert_eq!(u.steps, v.steps, "unit {}", u.name);
    }
    let (a, b) = (files(&full_out), files(&part_out));
    // The snapshot PNGs at 0.3 s (before the checkpoint) and 0.8 s (after) are compared too.
    for t in ["0.3", "0.8"] {
        let name = format!("snapshot_relay_output_t{t}s.png");
        assert!(b.iter().any(|f| f.0 == name), "no {name}");
    }
    assert_eq!(a.len(), b.len());
    for ((na, ba), (nb, bb)) in a.iter().zip(&b) {
        assert_eq!(na, nb);
        assert!(ba == bb, "{na} differs after restart");
    }
    // And the final checkpoint states agree too.
    let (ca, cb) = (
        files(&full_out.join("checkpoints")),
        files(&part_out.join("checkpoints")),
    );
    assert_eq!(ca.last().unwrap(), cb.last().unwrap());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn keep_counts_the_checkpoints_of_the_run_before_a_restart() {
    let dir = temp_dir("restart-keep");
    let scene = field_scene().replace("keep = 3", "keep = 2");
    // Uninterrupted: checkpoints at 0.25, 0.5 and 0.75 s, the last two kept.
    let full_out = dir.join("full");
    let full = write_scene(&dir, "full.toml", &scene, &full_out);
    run(&full, RunOptions::default()).unwrap();
    // Stopped at 0.6 s (0.25 and 0.5 s written), continued from 0.5 s.
    let part_out = dir.join("part");
    let part = write_scene(&dir, "part.toml", &scene, &part_out);
    let first = run_until(&part, 0.6).unwrap();
    run_from(&part, first.checkpoints.last().cloned().unwrap()).unwrap();
    let names = |d: &Path| -> Vec<String> {
        files(&d.join("checkpoints"))
            .into_iter()
            .map(|f| f.0)
            .collect()
    };
    assert_eq!(names(&full_out).len(), 2, "{:?}", names(&full_out));
    assert_eq!(names(&part_out), names(&full_out));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_restart_that_stops_sooner_leaves_no_stale_snapshots() {
    let dir = temp_dir("restart-sooner");
    let scene = field_scene();
    // A finished run to 1 s, then continued again from its first kept
    // checkpoint (0.5 s) but stopped at 0.6 s: the folder must hold the
    // snapshots a run to 0.6 s writes.
    let out = dir.join("out");
    let path = write_scene(&dir, "a.toml", &scene, &out);
    let full = run(&path, RunOptions::default()).unwrap();
    let vti = |d: &Path| -> Vec<(String, Vec<u8>)> {
        files(d)
            .into_iter()
            .filter(|f| f.0.ends_with(".vti") || f.0.ends_with(".pvd"))
            .collect()
    };
    let before = vti(&out).len();
    run(
        &path,
        RunOptions {
            restart: Some(full.checkpoints[0].clone()),
            stop_time: Some(0.6),
            ..Default::default()
        },
    )
    .unwrap();
    let short_out = dir.join("short");
    let short = write_scene(&dir, "b.toml", &scene, &short_out);
    run_until(&short, 0.6).unwrap();
    let (got, want) = (vti(&out), vti(&short_out));
    assert!(before > want.len(), "{before} vs {}", want.len());
    assert_eq!(
        got.iter().map(|f| &f.0).collect::<Vec<_>>(),
        want.iter().map(|f| &f.0).collect::<Vec<_>>()
    );
    assert!(got == want, "snapshot contents differ");
    // And every other output (CSV series, profile) is the shorter run's.
    let (all_got, all_want) = (files(&out), files(&short_out));
    assert_eq!(all_got.len(), all_want.len());
    for ((na, ba), (nb, bb)) in all_got.iter().zip(&all_want) {
        assert_eq!(na, nb);
        assert!(ba == bb, "{na} differs");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_checkpoint_of_another_scene_is_refused() {
    let dir = temp_dir("restart-other");
    let scene = field_scene();
    let out = dir.join("out");
    let path = write_scene(&dir, "a.toml", &scene, &out);
    let s = run_until(&path, 0.3).unwrap();
    let ckpt = s.checkpoints[0].clone();
    let other = write_scene(&dir, "b.toml", &scene.replace("k = 3.0", "k = 4.0"), &out);
    let err = run_from(&other, ckpt.clone()).unwrap_err().to_string();
    assert!(err.contains("written by a different scene"), "{err}");
    // Other CSV columns would mix two column sets into one file: refused too.
    let fewer = write_scene(
        &dir,
        "c.toml",
        &scene.replace(", \"source.total\"", ""),
        &out,
    );
    let err = run_from(&fewer, ckpt.clone()).unwrap_err().to_string();
    assert!(err.contains("written by a different scene"), "{err}");
    // A corrupt checkpoint is an error, not a panic.
    let bytes = std::fs::read(&ckpt).unwrap();
    std::fs::write(&ckpt, &bytes[..bytes.len() / 2]).unwrap();
    let err = run_from(&path, ckpt).unwrap_err().to_string();
    assert!(err.contains("truncated"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
