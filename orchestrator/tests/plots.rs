//! Plots people can read: scene B's time-series plot has one panel per unit
//! and magnitude (the potential, the charge and the energy each on its own axis), and the
//! snapshot observer draws heat maps of the asked fields at the asked times
//! (by default every VTK field at the end), sized to the grid; bad snapshot
//! keys are refused with file:line:col.

mod common;
use common::*;
use orchestrator::scene::check_str;
use orchestrator::scene::plan::SnapshotTime;
use std::path::{Path, PathBuf};

fn scene_b() -> String {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes/poisson.toml");
    std::fs::read_to_string(path).unwrap()
}

/// Width and height from a PNG's IHDR chunk.
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "{} is not a PNG",
        path.display()
    );
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    (be(&bytes[16..20]), be(&bytes[20..24]))
}

fn run_in(dir: &Path, text: &str) -> orchestrator::algorithm::RunSummary {
    let path = write_scene(dir, "scene.toml", text, &dir.join("out"));
    run_into(&path, dir.join("out")).unwrap()
}

/// The PNG names in `dir` that start with `snapshot_`, sorted.
fn snapshots_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("snapshot_"))
        .collect();
    names.sort();
    names
}

#[test]
fn scene_b_plots_each_unit_on_its_own_panel_and_snapshots_every_vtk_field_at_the_end() {
    let dir = temp_dir("plots-b");
    let plan = check_str(Path::new("poisson.toml"), &scene_b()).unwrap();
    let summary = run_in(&dir, &scene_b());
    assert!(summary.warnings.is_empty(), "{:?}", summary.warnings);
    let out = dir.join("out");
    // Columns phi:min (-7351 V), phi:max (-69 V, a hundred times smaller:
    // its own panel), gauss_residual [-], total_charge [C], field_energy
    // [J]: five panels of 300 pixels under a 40-pixel title.
    assert_eq!(png_size(&out.join("poisson.png")), (900, 40 + 5 * 300));
    // Default snapshots: the VTK output's three fields, at the end.
    assert_eq!(plan.outputs.snapshots.times, vec![SnapshotTime::End]);
    assert_eq!(
        snapshots_in(&out),
        [
            "snapshot_electrostatics_ex_end.png",
            "snapshot_electrostatics_ez_end.png",
            "snapshot_electrostatics_phi_end.png"
        ]
    );
    // Sized for the 32 x 32 grid of the VTK output (square cells).
    let f = &plan.outputs.snapshots.fields[0];
    assert_eq!((f.grid.nx, f.grid.nz), (32, 32));
    let map = orchestrator::observer::snapshot::field_heatmap(&f.grid, "phi", Some("V"), 0, &[]);
    let want = viz::heatmap::image_size(&map, &viz::HeatmapOptions::default());
    assert_eq!(
        png_size(&out.join("snapshot_electrostatics_phi_end.png")),
        want
    );
    assert!(summary
        .files
        .contains(&out.join("snapshot_electrostatics_phi_end.png")));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn snapshots_are_drawn_at_the_asked_times_only() {
    let dir = temp_dir("plots-times");
    let text = scene_b()
        + "\n[output.snapshots]\nfields = [\"electrostatics.phi\"]\ntimes = [0.0, 0.02]\n";
    run_in(&dir, &text);
    assert_eq!(
        snapshots_in(&dir.join("out")),
        [
            "snapshot_electrostatics_phi_t0.02s.png",
            "snapshot_electrostatics_phi_t0s.png"
        ]
    );
    // An empty field list: no snapshots.
    let dir2 = temp_dir("plots-none");
    run_in(&dir2, &(scene_b() + "\n[output.snapshots]\nfields = []\n"));
    assert!(snapshots_in(&dir2.join("out")).is_empty());
    std::fs::remove_dir_all(&dir).unwrap();
    std::fs::remove_dir_all(&dir2).unwrap();
}

/// The one error of a scene B variant with `extra` appended, as text.
fn error_of(extra: &str) -> String {
    let text = scene_b() + extra;
    let errs = check_str(Path::new("scenes/b.toml"), &text).unwrap_err().0;
    assert_eq!(errs.len(), 1, "{errs:?}");
    errs[0].to_string()
}

#[test]
fn bad_snapshot_keys_are_refused_with_file_line_and_column() {
    let lines = scene_b().lines().count();
    let e = error_of(
        "\n[output.snapshots]\nfields = [\"electrostatics.phi\", \"electrostatics.phy\"]\n",
    );
    let want = format!(
        "scenes/b.toml:{}:33: `output.snapshots.fields[1]`: unknown field 'electrostatics.phy': snapshots draw the fields an [[output.vtk]] writes (electrostatics.phi, electrostatics.ex, electrostatics.ez)",
        lines + 3
    );
    assert_eq!(e, want);
    let e = error_of("\n[output.snapshots]\ntimes = [0.01, 0.5]\n");
    assert!(
        e.starts_with(&format!("scenes/b.toml:{}:16: `output.snapshots.times[1]`: 0.5 s is outside the run (0 s to 0.05 s)", lines + 3)),
        "{e}"
    );
    let e = error_of("\n[output.snapshots]\ntimes = [0.01, 0.01]\n");
    assert!(
        e.contains("`output.snapshots.times[1]`: 0.01 s is listed twice"),
        "{e}"
    );
    let e = error_of("\n[output.snapshots]\ntimes = []\n");
    assert!(
        e.contains("`output.snapshots.times`: no times given"),
        "{e}"
    );
    let e =
        error_of("\n[output.snapshots]\nfields = [\"electrostatics.ex\", \"electrostatics.ex\"]\n");
    assert!(e.contains("'electrostatics.ex' is listed twice"), "{e}");
    // An unknown key in the table is a schema error like any other.
    let e = error_of("\n[output.snapshots]\nevery = 0.01\n");
    assert!(e.contains("`every`") && e.contains("unknown field"), "{e}");
}
