//! Skipping: units nobody reads are not instantiated; a unit whose inputs
//! did not change beyond its tolerance reports skipped steps, and the summary
//! accounts for them.

mod common;
use common::*;
use fmu_glue::CoSimUnit;
use orchestrator::algorithm::{RunOptions, RunSummary, Simulation};
use orchestrator::unit::mock::relay::Relay;
use orchestrator::unit::registry::Registry;
use std::sync::atomic::{AtomicUsize, Ordering};

static BUILT: AtomicUsize = AtomicUsize::new(0);

fn counted_relay() -> Box<dyn CoSimUnit> {
    BUILT.fetch_add(1, Ordering::SeqCst);
    Box::new(Relay::default())
}

const SCENE: &str = r#"
[scene]
name = "skipping"
stop_time = 0.1

[algorithm]
kind = "rokkam"
step = 0.001

[[unit]]
name = "source"
native = "mock_source"
parameters = { rate = 0.0, offset = 2.0 }

[[unit]]
name = "used"
native = "mock_relay"
parameters = { tolerance = 1e-12, work = 20000.0 }

[[unit]]
name = "unread"
native = "counted_relay"

[[connection]]
from = "source.value"
to = "used.input"

[[connection]]
from = "source.value"
to = "unread.input"

[output]
dir = "@OUT@"
progress = false

[[output.csv]]
file = "s.csv"
variables = ["used.output:sum", "used.solves"]
"#;

#[test]
fn unread_units_are_not_instantiated_and_unchanged_inputs_skip_the_solve() {
    let dir = temp_dir("skip");
    let out = dir.join("out");
    let path = write_scene(&dir, "s.toml", SCENE, &out);
    let mut registry = Registry::builtin();
    registry.register("counted_relay", counted_relay);
    let plan = orchestrator::scene::check_file_with(&path, &registry).unwrap();
    // Validation builds one instance of each native unit to read its table.
    let after_check = BUILT.load(Ordering::SeqCst);
    assert_eq!(after_check, 1);
    assert_eq!(plan.skipped_units.len(), 1);
    assert_eq!(plan.skipped_units[0].0, "unread");
    let mut sim = Simulation::new(plan, &registry, &RunOptions::default()).unwrap();
    let summary = sim.run(false).unwrap();
    // The run never built the unread unit.
    assert_eq!(BUILT.load(Ordering::SeqCst), after_check);
    assert_eq!(summary.skip.not_instantiated[0].0, "unread");
    // The source is constant (rate 0): the relay solves once at initialization,
    // then skips all 100 steps; its output (gain 1) sums to 4 x 2.0.
    assert_eq!(steps_and_skips(&summary, "used"), (100, 100));
    let (_, rows) = read_csv(&out.join("s.csv"));
    assert!(rows.iter().all(|r| r[1] == 8.0 && r[2] == 1.0), "{rows:?}");
    let text = summary.to_string();
    assert!(text.contains("not instantiated: unread"), "{text}");
    assert!(text.contains("used: skipped 100 of 100 steps"), "{text}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The steps and skipped steps of the unit `name` in a run.
fn steps_and_skips(summary: &RunSummary, name: &str) -> (u64, u64) {
    let unit = summary.skip.units.iter().find(|u| u.name == name).unwrap();
    (unit.steps, unit.skipped)
}

#[test]
fn a_changing_input_is_solved_every_step() {
    let dir = temp_dir("noskip");
    let out = dir.join("out");
    let path = write_scene(
        &dir,
        "s.toml",
        &SCENE.replace("rate = 0.0", "rate = 1.0"),
        &out,
    );
    let mut registry = Registry::builtin();
    registry.register("counted_relay", || Box::new(Relay::default()));
    let plan = orchestrator::scene::check_file_with(&path, &registry).unwrap();
    let summary = Simulation::new(plan, &registry, &RunOptions::default())
        .unwrap()
        .run(false)
        .unwrap();
    assert_eq!(steps_and_skips(&summary, "used"), (100, 0));
    let (_, rows) = read_csv(&out.join("s.csv"));
    // One solve at initialization plus one per step.
    assert_eq!(rows.last().unwrap()[2], 101.0);
    // sum of gain (offset + rate (i+1) t) over 4 values at t = 0.1 s, gain 1.
    let t: f64 = 0.1;
    let expected: f64 = (0..4).map(|i| 2.0 + (i as f64 + 1.0) * t).sum();
    assert!(
        (rows.last().unwrap()[1] - expected).abs() < 1e-12,
        "{} vs {expected}",
        rows.last().unwrap()[1]
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
