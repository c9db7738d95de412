//! The scenes in scenes/: B and F validate and run with the units that exist
//! (checked against physics facts); A, C, D and E validate (their short
//! variants run in scenes_cfd.rs).

mod common;
use common::*;
use orchestrator::algorithm::RunOptions;
use std::path::PathBuf;

fn scene(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("scenes")
        .join(name)
}

#[test]
fn poisson_scene_b_runs_and_satisfies_gauss_and_the_sign_check() {
    let dir = temp_dir("scene-b");
    let summary = run(
        &scene("poisson.toml"),
        RunOptions {
            out_dir: Some(dir.clone()),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(summary.t_end, 0.05);
    let (header, rows) = read_csv(&dir.join("poisson.csv"));
    assert_eq!(header[1], "electrostatics.phi:min");
    for row in &rows {
        let (phi_min, phi_max, gauss, q) = (row[1], row[2], row[3], row[4]);
        // A negatively charged bed in grounded walls: phi < 0 inside, 0 at most.
        assert!(phi_min < 0.0 && phi_max <= 0.0, "{row:?}");
        assert!(gauss.abs() < 1e-6, "Gauss residual {gauss}");
        // Total charge (per m depth): q_v * area = -2.2e-4 * 0.01.
        assert!((q - (-2.2e-4 * 0.01)).abs() < 1e-12, "total charge {q}");
    }
    // The square's centre potential lies below the 1-D slab value
    // |q_v| D^2 / (8 eps_m eps0) (side walls lower it; eps_m >= 1 here), and
    // above a tenth of the square's series value 0.0737 |q_v| D^2 / eps0.
    let (q_v, d, eps0) = (2.2e-4, 0.1f64, 8.8541878128e-12);
    let phi_min = rows.last().unwrap()[1].abs();
    assert!(phi_min < q_v * d * d / (8.0 * eps0), "|phi_min| {phi_min}");
    assert!(
        phi_min > 0.0737 * q_v * d * d / eps0 / 10.0,
        "|phi_min| {phi_min}"
    );
    assert!(dir.join("phi.pvd").exists() && dir.join("phi_000000.vti").exists());
    assert!(dir.join("phi_profiles.csv").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn charging_kinetics_scene_f_approaches_the_measured_equilibrium() {
    let dir = temp_dir("scene-f");
    let summary = run(
        &scene("charging_kinetics.toml"),
        RunOptions {
            out_dir: Some(dir.clone()),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(summary.t_end, 1200.0);
    let (_, rows) = read_csv(&dir.join("charge.csv"));
    assert_eq!(rows[0][1], 0.0);
    // Q(t) = Q_eq (1 - exp(-t/tau)), tau = 225 s, Q_eq = -0.222 uC/kg (physics.md 3.7).
    for row in &rows {
        let (t, chi) = (row[0], row[1]);
        let expected = -0.222e-6 * (1.0 - (-t / 225.0).exp());
        assert!(
            (chi - expected).abs() <= 1e-3 * 0.222e-6,
            "t = {t}: {chi} vs {expected}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_cfd_scenes_validate() {
    for name in [
        "permanent_regime.toml",
        "permanent_regime_rz.toml",
        "segregation.toml",
        "attraction.toml",
        "repulsion.toml",
        "rokkam2013.toml",
        "short/permanent_regime.toml",
        "short/segregation.toml",
        "short/attraction.toml",
        "short/rokkam2013.toml",
        "short/bubbling_demo.toml",
    ] {
        let plan = orchestrator::check_file(&scene(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(plan.units.iter().all(|u| u.active), "{name}");
    }
    // Scene A: 40 x 167 cells, the charge on at 10 s, no cap of the exchange
    // step below the CFD's own largest step.
    let plan = orchestrator::check_file(&scene("permanent_regime.toml")).unwrap();
    let es = plan
        .units
        .iter()
        .find(|u| u.name == "electrostatics")
        .unwrap();
    assert_eq!(es.start, Some(10_000_000_000));
    let a = plan.adaptive.as_ref().unwrap();
    assert_eq!(a.max_step, 10_000_000);
}
