//! `check` accepts only outputs that `run` can write (issue 12, class 5):
//! names that collide as file and folder, or are too long for the file
//! system, are scene errors naming the key; and `run` finds what is in the
//! way on disk before its first step, never after it.

mod common;

use common::{run, temp_dir, write_scene};
use orchestrator::algorithm::RunOptions;
use orchestrator::RunError;

/// The loop scene with two CSV outputs named `csv` and `csv2`.
fn scene(csv: &str, csv2: &str) -> String {
    common::loop_scene(
        "paths",
        r#"[[output.csv]]
file = "@CSV@"
variables = ["integrator.x", "gain.rate"]

[[output.csv]]
file = "@CSV2@"
variables = ["integrator.x"]

[checkpoint]
every = 0.25
"#,
    )
    .replace("@CSV@", csv)
    .replace("@CSV2@", csv2)
}

fn check_error(tag: &str, text: &str) -> String {
    let dir = temp_dir(tag);
    let p = write_scene(&dir, "s.toml", text, &dir.join("out"));
    let e = orchestrator::check_file(&p).unwrap_err().to_string();
    assert!(
        !dir.join("out").exists(),
        "check wrote into the output folder"
    );
    std::fs::remove_dir_all(&dir).unwrap();
    e
}

#[test]
fn a_csv_named_like_the_checkpoints_folder_is_a_scene_error() {
    let e = check_error("ckpt", &scene("checkpoints", "b.csv"));
    assert!(
        e.contains("`output.csv[0].file`: 'checkpoints' is written as a file here, but checkpoint (folder 'checkpoints') needs a folder of that name"),
        "{e}"
    );
}

#[test]
fn a_file_where_another_output_needs_a_folder_is_a_scene_error() {
    let e = check_error("folder", &scene("a", "a/b.csv"));
    assert!(
        e.contains("`output.csv[0].file`: 'a' is written as a file here, but output.csv[1].file needs a folder of that name"),
        "{e}"
    );
}

#[test]
fn names_and_paths_too_long_for_the_file_system_are_scene_errors() {
    // 250 bytes: within NAME_MAX alone, not with the atomic writer's
    // `.` + `.tmp-<pid>.<random>` (1 + 19 bytes).
    let long = "x".repeat(250);
    let e = check_error("name", &scene(&long, "b.csv"));
    assert!(
        e.contains("`output.csv[0].file`: 'xxxx") && e.contains("is 250 bytes long (with the 20 bytes the writer appends): a file name may have at most 255"),
        "{e}"
    );
    // Twenty-one folders of 200 bytes: every name fits, the whole path does not.
    let deep = vec!["d".repeat(200); 21].join("/") + "/s.csv";
    let e = check_error("path", &scene("a.csv", &deep));
    assert!(
        e.contains("`output.csv[1].file`: the path")
            && e.contains("bytes long: paths may have at most 4095"),
        "{e}"
    );
}

#[test]
fn run_refuses_what_is_in_the_way_before_the_first_step() {
    let dir = temp_dir("way");
    let out = dir.join("out");
    // The scene is fine; on disk, `checkpoints` is a file (an earlier
    // user's), so the first checkpoint could not be written.
    let p = write_scene(&dir, "s.toml", &scene("a.csv", "b.csv"), &out);
    orchestrator::check_file(&p).unwrap();
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("checkpoints"), "not a folder").unwrap();
    let e = run(&p, RunOptions::default()).unwrap_err();
    assert!(matches!(e, RunError::OutputPaths { .. }), "{e}");
    let m = e.to_string();
    assert!(
        m.contains("checkpoints exists and is not a folder, but this run writes a folder there"),
        "{m}"
    );
    // Nothing was written: no step was taken.
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, vec!["checkpoints".to_string()]);
    std::fs::remove_dir_all(&dir).unwrap();
}
