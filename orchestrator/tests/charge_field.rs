//! Scene F's field variant: the tribocharge field unit on the mock bed with
//! the electrostatics unit (scenes/short/charging_field.toml): the charge
//! of particles and wall is conserved to round-off, the steady bed's mirror
//! symmetry is kept, and the scene with the CFD unit validates.

mod common;
use common::*;
use std::path::PathBuf;

fn scene(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("scenes")
        .join(path)
}

#[test]
fn scene_f_field_conserves_charge_and_keeps_the_beds_symmetry() {
    let dir = temp_dir("charge-field");
    // The short scene, with mirror pairs of chi in row k = 3 (nx = 6) and
    // k = 10 logged as well.
    let pairs = [(18, 23), (19, 22), (20, 21), (60, 65), (61, 64)];
    let extra: Vec<String> = pairs
        .iter()
        .flat_map(|(a, b)| {
            [
                format!("\"charge.chi[{a}]\""),
                format!("\"charge.chi[{b}]\""),
            ]
        })
        .collect();
    let text = std::fs::read_to_string(scene("short/charging_field.toml"))
        .unwrap()
        .replace(
            "\"electrostatics.phi:min\"]",
            &format!("\"electrostatics.phi:min\", {}]", extra.join(", ")),
        );
    let path = write_scene(&dir, "scene.toml", &text, &dir);
    let summary = run_into(&path, dir.clone()).unwrap();
    assert_eq!(summary.t_end, 60.0);
    let (header, rows) = read_csv(&dir.join("charge.csv"));
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (bulk, layer, wall, total, err) = (
        col("charge.q_bulk"),
        col("charge.q_wall_layer"),
        col("charge.q_wall_surface"),
        col("charge.q_total"),
        col("charge.charge_balance_error"),
    );
    let mut worst: f64 = 0.0;
    for row in &rows[1..] {
        let particles = row[bulk] + row[layer];
        assert!(particles < 0.0 && row[wall] > 0.0, "{row:?}");
        let rel = row[total].abs() / particles.abs();
        worst = worst.max(rel);
        assert!(
            rel < 1e-12,
            "t = {}: total {:e}, particles {particles:e}",
            row[0],
            row[total]
        );
        assert!(row[err].abs() < 1e-12 * particles.abs());
    }
    eprintln!("scene F field (short): worst |q_total| / |particle charge| = {worst:e}");
    let last = rows.last().unwrap();
    // No breakdown in this weakly charged bed.
    assert_eq!(last[col("charge.breakdown_time")], -1.0);
    for (a, b) in pairs {
        let (x, y) = (
            last[col(&format!("charge.chi[{a}]"))],
            last[col(&format!("charge.chi[{b}]"))],
        );
        assert!(
            x < 0.0 && ((x - y) / x).abs() < 1e-9,
            "chi[{a}] {x} vs chi[{b}] {y}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn scene_f_with_the_cfd_unit_and_the_full_field_variant_validate() {
    let registry = orchestrator::unit::registry::Registry::builtin();
    for name in [
        "charging_bed.toml",
        "charging_field.toml",
        "charging_field_insulating.toml",
    ] {
        orchestrator::scene::check_file_with(&scene(name), &registry)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

/// Runs a short scene into a fresh directory; returns the charge CSV.
fn run_short(name: &str, tag: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let dir = temp_dir(tag);
    let text = std::fs::read_to_string(scene(name)).unwrap();
    let path = write_scene(&dir, "scene.toml", &text, &dir);
    let summary = run_into(&path, dir.clone()).unwrap();
    assert_eq!(summary.t_end, 60.0);
    let csv = read_csv(&dir.join("charge.csv"));
    std::fs::remove_dir_all(&dir).unwrap();
    csv
}

/// The insulating-wall variant (scenes/short/charging_field_insulating.toml):
/// the charge unit's sigma_wall_* reach the electrostatics unit, whose wall
/// charge equals the charge unit's q_wall_surface and, with the bed's, sums
/// to the conserved total (zero); the wall surface potential is no longer 0,
/// and the potential differs from the grounded scene's while the charging
/// (which the field does not feed back here) is the same.
#[test]
fn scene_f_field_with_insulating_walls_feels_the_wall_charge() {
    let (h, rows) = run_short("short/charging_field_insulating.toml", "charge-field-ins");
    let (hg, grounded) = run_short("short/charging_field.toml", "charge-field-gr");
    let col = |h: &[String], name: &str| h.iter().position(|x| x == name).unwrap();
    let c = |name: &str| col(&h, name);
    assert_eq!(rows.len(), grounded.len());
    for (row, g) in rows[1..].iter().zip(&grounded[1..]) {
        let particles = row[c("charge.q_bulk")] + row[c("charge.q_wall_layer")];
        let wall = row[c("charge.q_wall_surface")];
        assert!(particles < 0.0 && wall > 0.0, "{row:?}");
        // The same wall charge in both units, and charge conservation across them.
        let es_wall = row[c("electrostatics.wall_charge")];
        assert!(
            (es_wall - wall).abs() <= 1e-12 * wall,
            "{es_wall} vs {wall}"
        );
        let es_bed = row[c("electrostatics.total_charge")];
        assert!((es_bed - particles).abs() <= 1e-12 * particles.abs());
        assert!((es_bed + es_wall).abs() <= 1e-12 * particles.abs());
        // The wall's surface potential is not zero (grounded: phi_wall = 0).
        let phi_s = row[c("electrostatics.phi_wall_west:min")]
            .abs()
            .max(row[c("electrostatics.phi_wall_west:max")].abs());
        assert!(
            phi_s > 1e-3 * row[c("electrostatics.phi:min")].abs(),
            "{row:?}"
        );
        // Same charging, different potential.
        assert_eq!(
            row[c("charge.chi_bulk[0]")],
            g[col(&hg, "charge.chi_bulk[0]")]
        );
        let (pi, pg) = (
            row[c("electrostatics.phi:min")],
            g[col(&hg, "electrostatics.phi:min")],
        );
        assert!(pi < 0.0 && ((pi - pg) / pg).abs() > 1e-3, "{pi} vs {pg}");
    }
    let last = rows.last().unwrap();
    eprintln!(
        "insulating walls (short): phi min {:.1} V (grounded {:.1} V), phi_wall_west in [{:.2}, {:.2}] V",
        last[c("electrostatics.phi:min")],
        grounded.last().unwrap()[col(&hg, "electrostatics.phi:min")],
        last[c("electrostatics.phi_wall_west:min")],
        last[c("electrostatics.phi_wall_west:max")]
    );
}
