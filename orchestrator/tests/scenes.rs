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
    let summary = run_into(&scene("poisson.toml"), dir.clone()).unwrap();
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
    let summary = run_into(&scene("charging_kinetics.toml"), dir.clone()).unwrap();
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

/// The permittivity model is a scene key (physics.md sec. 2): scenes A and E
/// (and their variants) state the linear fit; a slab-like scene run with the
/// linear fit and with Bruggeman gives wall fields D q_v / (2 eps_m eps0), in
/// the ratio of the eps_m; a bad model or a Bruggeman without eps_particle is
/// refused naming the key.
#[test]
fn the_permittivity_model_is_a_scene_key() {
    use fmu_electrostatics::vr;
    for name in [
        "permanent_regime.toml",
        "permanent_regime_rz.toml",
        "rokkam2013.toml",
        "short/permanent_regime.toml",
        "short/rokkam2013.toml",
    ] {
        let plan = orchestrator::check_file(&scene(name)).unwrap();
        let es = plan
            .units
            .iter()
            .find(|u| u.name == "electrostatics")
            .unwrap();
        assert!(
            es.uint_params.contains(&(vr::PERMITTIVITY_MODEL, 0)),
            "{name} does not state permittivity_model = 0"
        );
    }
    let (a_s, q_s, d, eps0) = (0.4164, -5.5e-4, 0.1, 8.8541878128e-12);
    let slab = |model: &str| {
        format!(
            r#"
[scene]
name = "slab"
stop_time = 0.01

[algorithm]
kind = "rokkam"
step = 0.01

[[unit]]
name = "electrostatics"
native = "electrostatics"
parameters = {{ {model}, nx = 16, nz = 4, n_phases = 1, lx = 0.1, lz = 0.04, column = true, rel_tol = 1e-12 }}
inputs = {{ alpha_s = {a_s}, q_s = {q_s} }}

[output]
dir = "@OUT@"

[[output.csv]]
file = "wall.csv"
variables = ["electrostatics.e_wall_west:mean", "electrostatics.e_wall_west:min", "electrostatics.e_wall_west:max"]
"#
        )
    };
    let dir = temp_dir("permittivity");
    let mut fields = Vec::new();
    for (tag, model, eps_m) in [
        (
            "linear",
            "permittivity_model = 0".to_string(),
            4.2264 * a_s + 0.7976,
        ),
        (
            "bruggeman",
            "permittivity_model = 1, eps_particle = 7.0, eps_gas = 1.0006".to_string(),
            bruggeman_by_cardano(a_s, 7.0, 1.0006),
        ),
    ] {
        let out = dir.join(tag);
        let path = write_scene(&dir, &format!("{tag}.toml"), &slab(&model), &out);
        run(&path, RunOptions::default()).unwrap();
        let (_, rows) = read_csv(&out.join("wall.csv"));
        let row = rows.last().unwrap();
        let expect = d * a_s * q_s / (2.0 * eps_m * eps0);
        for e in &row[1..] {
            assert!(
                (e.abs() - expect.abs()).abs() <= 1e-9 * expect.abs(),
                "{tag}: {e} vs {expect}"
            );
        }
        fields.push((row[1], eps_m));
    }
    let ((e_lin, eps_lin), (e_b, eps_b)) = (fields[0], fields[1]);
    assert!(((e_lin / e_b) - eps_b / eps_lin).abs() <= 1e-9 * eps_b / eps_lin);
    // Refusals, naming the key.
    let bad = write_scene(
        &dir,
        "bad.toml",
        &slab("permittivity_model = 5"),
        &dir.join("bad"),
    );
    let e = orchestrator::check_file(&bad).unwrap_err().to_string();
    assert!(e.contains("permittivity_model"), "{e}");
    let unset = write_scene(
        &dir,
        "unset.toml",
        &slab("permittivity_model = 1"),
        &dir.join("unset"),
    );
    let e = run(&unset, RunOptions::default()).unwrap_err().to_string();
    assert!(e.contains("eps_particle"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Bruggeman's a_g = ((eps_p - eps_m)/(eps_p - eps_g)) (eps_g/eps_m)^(1/3)
/// (physics.md sec. 2) solved by Cardano: y = eps_m^(1/3) is the real root of
/// y^3 + c y - eps_p = 0, c = a_g (eps_p - eps_g) / eps_g^(1/3).
fn bruggeman_by_cardano(alpha_p: f64, eps_p: f64, eps_g: f64) -> f64 {
    let c = (1.0 - alpha_p) * (eps_p - eps_g) / eps_g.cbrt();
    let half = 0.5 * eps_p;
    let u = (half + (half * half + c * c * c / 27.0).sqrt()).cbrt();
    let y = u - c / (3.0 * u);
    let eps_m = y * y * y;
    let a_g = (eps_p - eps_m) / (eps_p - eps_g) * (eps_g / eps_m).cbrt();
    assert!((a_g - (1.0 - alpha_p)).abs() < 1e-12);
    eps_m
}
