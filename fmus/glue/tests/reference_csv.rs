//! The regression references (reference_csv.rs): the glue's own reference
//! unit reproduces its committed result, and the comparison catches what it
//! must: a drifted output (also one of small magnitude), a changed scenario,
//! a missing file, a changed set of outputs.

use fmu_glue::reference::{reference_scenario, Decay};
use fmu_glue::reference_csv::{
    assert_reproduced, check, compare, inputs_path, read_table, reference_path, write, write_table,
    Table,
};
use std::path::PathBuf;

fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("glue-refcsv-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn the_committed_decay_reference_is_reproduced() {
    let c = assert_reproduced::<Decay>(env!("CARGO_MANIFEST_DIR"), "decay", &reference_scenario());
    // time, x[0..3], x_sum, steps, skipped at 21 communication points.
    assert_eq!(c.values, 21 * 7);
}

#[test]
fn a_drifted_output_a_changed_scenario_and_a_missing_file_are_caught() {
    let dir = scratch("drift");
    let s = reference_scenario();
    let files = write::<Decay>(&dir, "decay", &s).unwrap();
    assert_eq!(
        files,
        [inputs_path(&dir, "decay"), reference_path(&dir, "decay")]
    );
    let exact = check::<Decay>(&dir, "decay", &s).unwrap();
    assert_eq!((exact.failed, exact.max_relative), (0, 0.0));

    // x[1] moved by 100 times the tolerance at one row: caught, named.
    let path = reference_path(&dir, "decay");
    let clean = read_table(&path).unwrap();
    let col = clean.header.iter().position(|h| h == "x[1]").unwrap();
    let mut t = clean.clone();
    t.rows[7][col] *= 1.0 + 100.0 * s.tolerance;
    write_table(&path, &t).unwrap();
    let e = check::<Decay>(&dir, "decay", &s).unwrap_err();
    assert!(
        e.contains("1 of 147 values differ") && e.contains("x[1] at t = 0.35"),
        "{e}"
    );
    assert!(e.contains("cargo xtask references"), "{e}");
    // Moved by a tenth of the tolerance: passes.
    let mut t = clean.clone();
    t.rows[7][col] *= 1.0 + 0.1 * s.tolerance;
    write_table(&path, &t).unwrap();
    check::<Decay>(&dir, "decay", &s).unwrap();

    // A scenario that is not the committed one.
    let mut other = s.clone();
    other.parameters[0].1 = 3.0;
    let e = check::<Decay>(&dir, "decay", &other).unwrap_err();
    assert!(
        e.contains("inputs are not those committed") && e.contains("k at t = 0"),
        "{e}"
    );

    std::fs::remove_file(inputs_path(&dir, "decay")).unwrap();
    let e = check::<Decay>(&dir, "decay", &s).unwrap_err();
    assert!(
        e.contains("decay_in.csv") && e.contains("cargo xtask references"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

fn table(header: &[&str], rows: Vec<Vec<f64>>) -> Table {
    Table {
        header: header.iter().map(|h| h.to_string()).collect(),
        rows,
    }
}

#[test]
fn each_variable_is_held_to_its_own_magnitude() {
    // A potential of 1e3 V and a charge of 1e-9 C: a 1e-6 relative change of
    // the charge is far below 1e-9 * 1e3, but it is caught.
    let reference = table(
        &["time", "phi[0]", "phi[1]", "q"],
        vec![vec![0.0, 1e3, -5e2, 1e-9], vec![1.0, 9e2, -4e2, 2e-9]],
    );
    let mut run = reference.clone();
    run.rows[1][3] *= 1.0 + 1e-6;
    let c = compare(&reference, &run, 1e-9).unwrap();
    assert_eq!(c.failed, 1, "{c:?}");
    assert!(c.failures[0].starts_with("q at t = 1 (row 1)"), "{c:?}");
    assert!((c.max_relative - 1e-6).abs() < 1e-12);
    // phi[1]'s scale is the variable's largest magnitude (1e3, from phi[0]).
    let mut run = reference.clone();
    run.rows[0][2] += 0.5e-6;
    assert_eq!(compare(&reference, &run, 1e-9).unwrap().failed, 0);
    // A column added or lost is an error, not a pass.
    let fewer = table(&["time", "phi[0]", "phi[1]"], vec![vec![0.0; 3]; 2]);
    let e = compare(&reference, &fewer, 1e-9).unwrap_err();
    assert!(e.contains("lacks [\"q\"]"), "{e}");
}
