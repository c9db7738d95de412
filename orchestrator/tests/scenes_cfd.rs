//! End to end with the CFD unit: the short variants of scenes A, C, D and E
//! (scenes/short/) run through the orchestrator with the electrostatics
//! unit, and their physics is checked: solids mass conserved, volume
//! fractions bounded, the charge off before its start time (scene A), a
//! closed box without charge at rest (scene C), the halves of scene D
//! approach with opposite charges and separate with the same charge.

mod common;
use common::*;
use fmu_cfd::vr;
use orchestrator::algorithm::{RunOptions, RunSummary, Simulation};
use orchestrator::unit::registry::Registry;
use std::path::{Path, PathBuf};

fn short(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../scenes/short")
        .join(name)
}

/// Runs a scene file (optionally with its text edited) and returns the
/// summary, the CFD unit's final `alpha_s` and the output folder.
fn run_scene(
    name: &str,
    tag: &str,
    edit: impl Fn(String) -> String,
    n_alpha: usize,
) -> (RunSummary, Vec<f64>, PathBuf) {
    let dir = temp_dir(tag);
    let text = edit(std::fs::read_to_string(short(name)).unwrap());
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    let registry = Registry::builtin();
    let plan = orchestrator::scene::check_file_with(&path, &registry).unwrap();
    let options = RunOptions {
        out_dir: Some(dir.join("out")),
        ..Default::default()
    };
    let mut sim = Simulation::new(plan, &registry, &options).unwrap();
    let summary = sim.run(false).unwrap();
    let cfd = sim.units().iter_mut().find(|u| u.name == "cfd").unwrap();
    let mut alpha = vec![0.0; n_alpha];
    cfd.unit.get_float64(vr::ALPHA_S, &mut alpha).unwrap();
    (summary, alpha, dir)
}

fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

fn check_mass_and_bounds(csv: &Path, phases: usize) {
    let (h, rows) = read_csv(csv);
    let amin = column(&h, "cfd.alpha_s_min");
    let atot = column(&h, "cfd.alpha_total_max");
    for row in &rows {
        for s in 0..phases {
            let e = row[column(&h, &format!("cfd.mass_error[{s}]"))];
            assert!(e <= 1e-10, "t = {}: mass error of phase {s} {e}", row[0]);
        }
        assert!(row[amin] >= 0.0, "t = {}: a_s min {}", row[0], row[amin]);
        assert!(
            row[atot] < 0.64,
            "t = {}: sum a_s max {}",
            row[0],
            row[atot]
        );
    }
}

#[test]
fn short_scene_a_bubbling_bed_with_the_charge_on_late() {
    let (summary, _, dir) = run_scene("permanent_regime.toml", "cfd-a", |s| s, 400);
    assert!((summary.t_end - 0.3).abs() < 1e-12);
    assert_eq!(summary.starts, vec![("electrostatics".to_string(), 0.1)]);
    assert!(summary.to_string().contains("not stepped before t = 0.1 s"));
    let csv = dir.join("out/bed.csv");
    check_mass_and_bounds(&csv, 1);
    // The heat map of the solids fraction and its animation (4 snapshots).
    let png = std::fs::read(dir.join("out/alpha.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    let gif = std::fs::read(dir.join("out/alpha.gif")).unwrap();
    assert_eq!(&gif[..6], b"GIF89a");
    assert_eq!(
        gif.windows(3).filter(|w| w == &[0x21, 0xF9, 0x04]).count(),
        4
    );
    assert!(summary.files.iter().any(|f| f.ends_with("alpha.gif")));
    let (h, rows) = read_csv(&csv);
    let (phi, fz) = (
        column(&h, "electrostatics.phi:min"),
        column(&h, "electrostatics.f_es_z:min"),
    );
    let (dp, hb) = (
        column(&h, "cfd.pressure_drop"),
        column(&h, "cfd.bed_height"),
    );
    for row in &rows {
        if row[0] < 0.1 - 1e-12 {
            // Not stepped yet: no potential, no force.
            assert_eq!((row[phi], row[fz]), (0.0, 0.0), "t = {}", row[0]);
        } else if row[0] > 0.1 + 1e-9 {
            // A negatively charged bed in a grounded column.
            assert!(row[phi] < 0.0, "t = {}: phi min {}", row[0], row[phi]);
        }
    }
    if std::env::var("CFD_TEST_PRINT").is_ok() {
        println!("{h:?}");
        for r in rows.iter().step_by(5) {
            println!("{r:?}");
        }
    }
    // A row lands exactly on the start time (the macro step is cut there).
    assert!(rows.iter().any(|r| (r[0] - 0.1).abs() < 1e-12));
    // The bed is supported by the gas: from 0.1 s on, the pressure drop
    // carries its buoyant weight per area (2 kg on the 0.1 m column: a_s
    // 0.4164 up to a flat surface at 0.247 m) within 10 %.
    let w = 0.4164 * (2476.1 - 1.18) * 9.81 * 0.247;
    for r in rows.iter().filter(|r| r[0] >= 0.1) {
        assert!(
            (r[dp] / w - 1.0).abs() < 0.1,
            "t = {}: dP {} vs W/A {w}",
            r[0],
            r[dp]
        );
        // The bed stays in the column (it settles from a_s 0.4164 first).
        assert!(
            r[hb] > 0.15 && r[hb] < 0.4,
            "t = {}: bed height {}",
            r[0],
            r[hb]
        );
    }
    // The off-centre 3x jet disturbs the bed: the a_s variance inside it
    // grows far above that of the +-1 % seeded noise it started with,
    // (0.4164 x 0.01)^2 / 3 for a uniform r in [-1, 1). (The first row's
    // variance also holds the partly filled surface row, so it is not the
    // noise's.)
    let var = column(&h, "cfd.alpha_variance");
    let last = rows.last().unwrap();
    let noise_variance = (0.4164f64 * 0.01).powi(2) / 3.0;
    assert!(
        last[var] > 100.0 * noise_variance,
        "variance {} against the seeded noise's {noise_variance}",
        last[var]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn short_scene_c_without_charge_stays_at_rest_and_with_charge_moves() {
    let n = 3 * 144;
    let zero = |s: String| s.replace("charge = [0.1081, -0.001, -0.00115]", "charge = 0.0");
    let (_, rest, dir0) = run_scene("segregation.toml", "cfd-c0", zero, n);
    check_mass_and_bounds(&dir0.join("out/box.csv"), 3);
    let (h, rows) = read_csv(&dir0.join("out/box.csv"));
    for row in &rows {
        for c in ["cfd.w_s:max", "cfd.w_s:min", "cfd.u_s:max", "cfd.u_s:min"] {
            let v = row[column(&h, c)];
            assert!(v.abs() < 1e-9, "t = {}: {c} = {v}", row[0]);
        }
    }
    // The initial uniform fractions, unchanged to 1e-9: the Theta solve
    // stops at outer.theta_solver_tolerance (1e-4), so its iterate is not
    // exactly uniform next to the walls, and the resulting solids-pressure
    // differences move the fractions by round-off-sized amounts (8e-12
    // measured here; 2.2e-10 in two_fluid_bed's zero-gravity box, which
    // measures the scaling with the tolerance).
    for (s, a0) in [0.00453, 0.1943, 0.31].iter().enumerate() {
        for a in &rest[s * 144..(s + 1) * 144] {
            assert!((a - a0).abs() < 1e-9, "phase {s}: {a} vs {a0}");
        }
    }
    let (_, moved, dir1) = run_scene("segregation.toml", "cfd-c1", |s| s, n);
    check_mass_and_bounds(&dir1.join("out/box.csv"), 3);
    // The small, positive phase gathers at the centre (phi < 0 inside draws it in).
    let centre = |a: &[f64]| (a[5 * 12 + 5] + a[5 * 12 + 6] + a[6 * 12 + 5] + a[6 * 12 + 6]) / 4.0;
    if std::env::var("CFD_TEST_PRINT").is_ok() {
        println!(
            "scene C centre a_s: small {} medium {} large {}",
            centre(&moved[..144]),
            centre(&moved[144..288]),
            centre(&moved[288..])
        );
    }
    assert!(
        centre(&moved[..144]) > 0.00453,
        "small phase at the centre: {}",
        centre(&moved[..144])
    );
    let _ = std::fs::remove_dir_all(&dir0);
    let _ = std::fs::remove_dir_all(&dir1);
}

/// x of the centroid of each phase [cells].
fn centroids(alpha: &[f64], nx: usize, phases: usize) -> Vec<f64> {
    let n = alpha.len() / phases;
    (0..phases)
        .map(|s| {
            let a = &alpha[s * n..(s + 1) * n];
            let m: f64 = a.iter().sum();
            a.iter()
                .enumerate()
                .map(|(c, x)| x * ((c % nx) as f64 + 0.5))
                .sum::<f64>()
                / m
        })
        .collect()
}

#[test]
fn short_scene_d_halves_attract_with_opposite_and_repel_with_same_charges() {
    let n = 2 * 256;
    let start = centroids(
        &(0..n)
            .map(|c| {
                let (s, i) = (c / 256, c % 16);
                if (s == 0) == (i < 8) {
                    0.25
                } else {
                    0.0
                }
            })
            .collect::<Vec<_>>(),
        16,
        2,
    );
    let gap0 = start[1] - start[0];
    assert_eq!(gap0, 8.0);
    let (_, opposite, d1) = run_scene("attraction.toml", "cfd-d1", |s| s, n);
    check_mass_and_bounds(&d1.join("out/box.csv"), 2);
    let same = |s: String| s.replace("charge = [-0.1, 0.1]", "charge = [0.1, 0.1]");
    let (_, repel, d2) = run_scene("attraction.toml", "cfd-d2", same, n);
    check_mass_and_bounds(&d2.join("out/box.csv"), 2);
    let g1 = centroids(&opposite, 16, 2);
    let g2 = centroids(&repel, 16, 2);
    let (gap1, gap2) = (g1[1] - g1[0], g2[1] - g2[0]);
    if std::env::var("CFD_TEST_PRINT").is_ok() {
        println!("scene D centroid gap [cells]: start {gap0}, opposite {gap1}, same {gap2}");
    }
    assert!(
        gap1 < gap0 - 0.01,
        "opposite charges: centroid gap {gap1} cells (from {gap0})"
    );
    assert!(
        gap2 > gap0 + 0.01,
        "same charges: centroid gap {gap2} cells (from {gap0})"
    );
    let _ = std::fs::remove_dir_all(&d1);
    let _ = std::fs::remove_dir_all(&d2);
}

#[test]
fn short_scene_e_three_charged_phases_run_in_one_bed() {
    let (summary, alpha, dir) = run_scene("rokkam2013.toml", "cfd-e", |s| s, 3 * 800);
    assert!((summary.t_end - 0.05).abs() < 1e-12);
    check_mass_and_bounds(&dir.join("out/bed.csv"), 3);
    for s in 0..3 {
        let m: f64 = alpha[s * 800..(s + 1) * 800].iter().sum();
        assert!(m > 0.0, "phase {s} present");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
