//! The work estimate of a scene (macro steps, output bytes) and its warnings:
//! close to what a run really writes, silent for ordinary scenes, a warning
//! naming the count and the outputs for huge ones.

mod common;
use common::*;
use orchestrator::algorithm::RunOptions;
use orchestrator::scene::check_str;
use orchestrator::scene::estimate::Workload;
use std::path::Path;

fn scene(stop: &str, step: &str, outputs: &str) -> String {
    format!(
        r#"
{}
[[unit]]
name = "source"
native = "mock_source"
parameters = {{ nx = 20, nz = 10, rate = 0.5, offset = 0.1 }}

{}
{OUTPUT_HEAD}{outputs}
"#,
        scene_head("estimated", stop, "rokkam", step),
        feedback_units("{ x0 = 1.0 }", "{ k = 3.0 }")
    )
}

const CSV_AND_VTK: &str = r#"
[[output.csv]]
file = "series.csv"
variables = ["integrator.x", "gain.rate", "source.value:mean", "source.value[3]"]

[[output.vtk]]
name = "field"
variables = ["source.value"]
spacing = [0.01, 0.01]
every = 0.1
"#;

fn size(p: &Path) -> f64 {
    std::fs::metadata(p).unwrap().len() as f64
}

#[test]
fn estimate_is_close_to_what_a_run_writes() {
    let dir = temp_dir("estimate");
    let out = dir.join("out");
    let text = scene("1.0", "0.01", CSV_AND_VTK);
    let plan = check_str(Path::new("estimated.toml"), &text).unwrap();
    let w = Workload::of(&plan);
    assert_eq!(w.macro_steps, 100);
    assert!(!w.adaptive);
    assert!(w.warnings().is_empty(), "{:?}", w.warnings());
    assert_eq!(w.outputs.len(), 2);
    assert_eq!(w.outputs[0].records, 101.0);
    assert_eq!(w.outputs[1].records, 11.0);

    let path = write_scene(&dir, "estimated.toml", &text, &out);
    let summary = run(&path, RunOptions::default()).unwrap();
    assert_eq!(summary.macro_steps, 100);
    let csv = size(&out.join("series.csv"));
    let vtk: f64 = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().contains("field"))
        .map(|p| size(&p))
        .sum();
    // An upper estimate, within a factor of two of the real sizes.
    for (est, real) in [(w.outputs[0].bytes, csv), (w.outputs[1].bytes, vtk)] {
        assert!(
            est >= real && est < 2.0 * real,
            "estimated {est} B, wrote {real} B"
        );
    }
    let shown = w.to_string();
    assert!(
        shown.starts_with("estimate: 100 macro steps, outputs about "),
        "{shown}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_scene_of_1e18_macro_steps_is_warned_about() {
    let text = scene("1e9", "1e-9", "");
    let plan = check_str(Path::new("long.toml"), &text).unwrap();
    let w = Workload::of(&plan);
    assert_eq!(w.macro_steps, 1_000_000_000_000_000_000);
    let warnings = w.warnings();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(
        warnings[0].starts_with(
            "this run takes 1.00e18 macro steps (1000000000 s of simulated time), above the 1.00e7"
        ) && warnings[0].ends_with("check stop_time and algorithm.step"),
        "{}",
        warnings[0]
    );
    // A --stop-time or a restart shortens the run and the estimate with it.
    let short = Workload::between(&plan, plan.start, 1_000_000);
    assert_eq!(short.macro_steps, 1_000_000);
    assert!(short.warnings().is_empty());
}

#[test]
fn a_scene_writing_tens_of_gigabytes_is_warned_about() {
    // 1e7 steps (the threshold, no step warning yet), a 200-value snapshot and a CSV
    // row every step.
    let outputs = CSV_AND_VTK.replace("every = 0.1", "every = 1e-4");
    let text = scene("1000.0", "1e-4", &outputs);
    let plan = check_str(Path::new("big.toml"), &text).unwrap();
    let w = Workload::of(&plan);
    assert_eq!(w.macro_steps, 10_000_000);
    assert!(w.output_bytes() > 1e10 && w.output_bytes() < 1e11);
    let warnings = w.warnings();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    let msg = &warnings[0];
    assert!(msg.starts_with("the outputs would write about "), "{msg}");
    assert!(
        msg.contains("GB, above the 10.0 GB this warning starts at (field_*.vti + field.pvd "),
        "{msg}"
    );
    assert!(msg.contains("in 1.00e7 records, series.csv "), "{msg}");
    assert!(msg.ends_with("check the outputs' `every`"), "{msg}");
}

#[test]
fn an_adaptive_step_is_counted_at_its_largest() {
    let text = scene("1e9", "1e-9", "").replace(
        "step = 1e-9\n",
        "step = 1e-9\nadaptive = { from = \"gain.rate\", max_step = 1e-6 }\n",
    );
    let plan = check_str(Path::new("adaptive.toml"), &text).unwrap();
    let w = Workload::of(&plan);
    assert!(w.adaptive);
    assert_eq!(w.macro_steps, 1_000_000_000_000_000);
    let warnings = w.warnings();
    assert!(
        warnings[0].starts_with("this run takes at least 1.00e15 macro steps")
            && warnings[0].ends_with("algorithm.adaptive.max_step"),
        "{warnings:?}"
    );
}
