//! The electrostatics unit through the glue's state machine (no C layer):
//! the skip flag, parameter checks, and the physics it wraps (uncharged box
//! gives phi = 0; charge gives a potential obeying Gauss's law).

use fmu_electrostatics::{vr, ElectrostaticsUnit};
use fmu_glue::Instance;

fn ready(skip_tolerance: f64, q: f64) -> Instance<ElectrostaticsUnit> {
    let mut i = Instance::<ElectrostaticsUnit>::new();
    i.set_uint64(&[vr::NX, vr::NZ], &[8, 8]).unwrap();
    i.set_float64(&[vr::SKIP_TOLERANCE], &[skip_tolerance])
        .unwrap();
    i.enter_initialization_mode(0.0).unwrap();
    i.set_float64(
        &[vr::ALPHA_S, vr::Q_S],
        &[vec![0.3; 64], vec![q; 64]].concat(),
    )
    .unwrap();
    i.exit_initialization_mode().unwrap();
    i
}

fn skipped_and_iterations(i: &Instance<ElectrostaticsUnit>) -> (bool, u64) {
    let (mut s, mut n) = ([false], [0]);
    i.get_boolean(&[vr::SKIPPED], &mut s).unwrap();
    i.get_uint64(&[vr::ITERATIONS], &mut n).unwrap();
    (s[0], n[0])
}

#[test]
fn unchanged_inputs_skip_the_solve_when_allowed() {
    let mut i = ready(1e-6, -0.01);
    assert!(
        !skipped_and_iterations(&i).0,
        "first solve is never skipped"
    );
    let mut phi0 = vec![0.0; 64];
    i.get_float64(&[vr::PHI], &mut phi0).unwrap();
    assert!(i.do_step(0.0, 1e-3).unwrap(), "same inputs: skipped");
    assert_eq!(skipped_and_iterations(&i), (true, 0));
    let mut phi1 = vec![0.0; 64];
    i.get_float64(&[vr::PHI], &mut phi1).unwrap();
    assert_eq!(phi0, phi1);
    // A real change is solved again.
    i.set_float64(&[vr::Q_S], &vec![-0.02; 64]).unwrap();
    assert!(!i.do_step(1e-3, 1e-3).unwrap());
    let (s, n) = skipped_and_iterations(&i);
    assert!(!s && n > 0);
    // skip_tolerance 0 never skips.
    let mut j = ready(0.0, -0.01);
    assert!(!j.do_step(0.0, 1e-3).unwrap());
}

#[test]
fn charge_makes_a_potential_that_obeys_gauss_and_no_charge_none() {
    let i = ready(0.0, -0.01);
    let mut phi = vec![0.0; 64];
    i.get_float64(&[vr::PHI], &mut phi).unwrap();
    // Negative charge, grounded walls: phi < 0 inside (cases.md scene C).
    assert!(phi.iter().all(|p| *p < 0.0));
    let mut g = [0.0];
    i.get_float64(&[vr::GAUSS_RESIDUAL], &mut g).unwrap();
    assert!(g[0] < 1e-8, "Gauss residual {}", g[0]);
    // Symmetric box and charge: the west and east wall fields are equal.
    let (mut w, mut e) = (vec![0.0; 8], vec![0.0; 8]);
    i.get_float64(&[vr::E_WALL_WEST], &mut w).unwrap();
    i.get_float64(&[vr::E_WALL_EAST], &mut e).unwrap();
    for (a, b) in w.iter().zip(&e) {
        assert!((a - b).abs() <= 1e-9 * a.abs().max(1.0), "{a} vs {b}");
    }
    let z = ready(0.0, 0.0);
    z.get_float64(&[vr::PHI], &mut phi).unwrap();
    assert!(phi.iter().all(|p| *p == 0.0));
}

#[test]
fn bad_parameters_and_inputs_are_refused() {
    let mut i = Instance::<ElectrostaticsUnit>::new();
    assert!(i.set_float64(&[vr::LZ], &[0.0]).is_err());
    assert!(i.set_float64(&[vr::REL_TOL], &[1.5]).is_err());
    assert!(i.set_float64(&[vr::EPS_GAS], &[-1.0]).is_err());
    assert!(i.set_uint64(&[vr::N_PHASES], &[17]).is_err());
    assert!(i.set_uint64(&[vr::NX], &[5000]).is_err());
    i.enter_initialization_mode(0.0).unwrap();
    assert!(i.set_float64(&[vr::ALPHA_S], &vec![-0.1; 256]).is_err());
    // Two phases summing above one in a cell: the model refuses the solve,
    // and the instance stays usable.
    let mut two = Instance::<ElectrostaticsUnit>::new();
    two.set_uint64(&[vr::N_PHASES], &[2]).unwrap();
    two.enter_initialization_mode(0.0).unwrap();
    two.set_float64(&[vr::ALPHA_S], &vec![0.6; 512]).unwrap();
    assert!(two.exit_initialization_mode().is_err());
    two.set_float64(&[vr::ALPHA_S], &vec![0.3; 512]).unwrap();
    two.exit_initialization_mode().unwrap();
}

mod permittivity_models {
    //! The permittivity model as unit parameters (physics.md sec. 2): the
    //! unit's phi equals the library's for each model, and in the slab limit
    //! the wall field follows |E.n| = D q_v / (2 eps_m eps0), so the ratio of
    //! two models' wall fields is the inverse ratio of their eps_m.

    use electrostatics::{ElectrostaticsConfig, ElectrostaticsModel, PermittivityModel};
    use fmu_electrostatics::{vr, ElectrostaticsUnit};
    use fmu_glue::Instance;
    use solver::{Boundaries, Geometry, Grid};

    const EPS0: f64 = 8.8541878128e-12;
    const EPS_P: f64 = 7.0; // a test value, not a material claim
    const EPS_G: f64 = 1.0006;
    const EPS_C: f64 = 3.0;
    const LX: f64 = 0.1;
    const LZ: f64 = 0.5;

    /// (value reference, value) of a Float64 parameter.
    type Setting = (u32, f64);

    /// (permittivity_model code, extra Float64 parameters, the library model).
    fn models() -> Vec<(u64, Vec<Setting>, PermittivityModel)> {
        vec![
            (0, vec![], PermittivityModel::LinearFit),
            (
                1,
                vec![(vr::EPS_PARTICLE, EPS_P), (vr::EPS_GAS, EPS_G)],
                PermittivityModel::Bruggeman {
                    eps_particle: EPS_P,
                    eps_gas: EPS_G,
                },
            ),
            (
                2,
                vec![(vr::EPS_CONSTANT, EPS_C)],
                PermittivityModel::Constant(EPS_C),
            ),
        ]
    }

    /// A column (walls west/east) of nx x nz cells: the unit's phi and west-wall E.n.
    fn through_unit(
        code: u64,
        params: &[Setting],
        nx: usize,
        nz: usize,
        alpha: &[f64],
        q: &[f64],
    ) -> (Vec<f64>, Vec<f64>) {
        let mut i = Instance::<ElectrostaticsUnit>::new();
        i.set_uint64(&[vr::NX, vr::NZ], &[nx as u64, nz as u64])
            .unwrap();
        i.set_uint64(&[vr::PERMITTIVITY_MODEL], &[code]).unwrap();
        i.set_float64(&[vr::LX, vr::LZ, vr::REL_TOL], &[LX, LZ, 1e-12])
            .unwrap();
        i.set_boolean(&[vr::COLUMN], &[true]).unwrap();
        for (r, x) in params {
            i.set_float64(&[*r], &[*x]).unwrap();
        }
        i.enter_initialization_mode(0.0).unwrap();
        i.set_float64(&[vr::ALPHA_S, vr::Q_S], &[alpha, q].concat())
            .unwrap();
        i.exit_initialization_mode().unwrap();
        let mut phi = vec![0.0; nx * nz];
        let mut west = vec![0.0; nz];
        i.get_float64(&[vr::PHI], &mut phi).unwrap();
        i.get_float64(&[vr::E_WALL_WEST], &mut west).unwrap();
        (phi, west)
    }

    fn through_library(
        model: PermittivityModel,
        nx: usize,
        nz: usize,
        alpha: &[f64],
        q: &[f64],
    ) -> Vec<f64> {
        let grid = Grid::uniform(Geometry::Planar, nx, nz, LX, LZ, Boundaries::column()).unwrap();
        let config = ElectrostaticsConfig {
            permittivity: model,
            rel_tol: 1e-12,
            ..ElectrostaticsConfig::default()
        };
        let mut m = ElectrostaticsModel::new(grid, config).unwrap();
        m.solve(&[alpha], &[q]).unwrap().phi.clone()
    }

    #[test]
    fn each_model_through_the_unit_gives_the_library_phi() {
        let (nx, nz) = (12, 20);
        let mut alpha = vec![0.0; nx * nz];
        let mut q = vec![0.0; nx * nz];
        for k in 0..nz {
            for i in 0..nx {
                let (x, z) = ((i as f64 + 0.5) / nx as f64, (k as f64 + 0.5) / nz as f64);
                // A bed to z/lz = 0.5 with a bubble, and a freeboard of a_p 0.01.
                let bubble = ((x - 0.4).powi(2) + (z - 0.25).powi(2)) < 0.01;
                alpha[i + nx * k] = if z < 0.5 && !bubble { 0.45 } else { 0.01 };
                q[i + nx * k] = -5.5e-4 * (1.0 + 0.5 * x);
            }
        }
        let mut phis = Vec::new();
        for (code, params, model) in models() {
            let (unit, _) = through_unit(code, &params, nx, nz, &alpha, &q);
            let lib = through_library(model, nx, nz, &alpha, &q);
            let scale = lib.iter().fold(0.0f64, |m, p| m.max(p.abs()));
            assert!(scale > 0.0);
            for (c, (a, b)) in unit.iter().zip(&lib).enumerate() {
                assert!(
                    (a - b).abs() <= 1e-13 * scale,
                    "model {code}, cell {c}: unit {a} vs library {b}"
                );
            }
            phis.push(unit);
        }
        // The models really differ (else the test could not tell them apart).
        for (a, b) in [(0, 1), (0, 2), (1, 2)] {
            let d = phis[a]
                .iter()
                .zip(&phis[b])
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
            assert!(d > 1e-3 * phis[a].iter().fold(0.0f64, |m, p| m.max(p.abs())));
        }
    }

    #[test]
    fn slab_limit_wall_field_is_inversely_proportional_to_eps_m() {
        // Scene A's bed (cases.md): MGB at a_s 0.4164, 100 % charge q_s = -5.5e-4
        // C/m3, uniform over the column: grounded walls west/east, zero
        // gradient south/north, so phi depends on x only (a 1-D slab of width
        // D = lx) and the wall field is D q_v / (2 eps_m eps0), q_v = a_s q_s.
        let (nx, nz, a_s, q_s) = (16, 4, 0.4164, -5.5e-4);
        let alpha = vec![a_s; nx * nz];
        let q = vec![q_s; nx * nz];
        let mut fields = Vec::new();
        for (code, params, model) in models() {
            let (_, west) = through_unit(code, &params, nx, nz, &alpha, &q);
            let eps_m = model.mixture_permittivity(a_s).unwrap();
            let slab = LX * a_s * q_s / (2.0 * eps_m * EPS0);
            for e in &west {
                // Negative bed, grounded walls: E points from the wall to the
                // centre, against the outward normal (physics.md sec. 2 sign check).
                assert!(*e < 0.0, "model {code}: E.n {e}");
                assert!(
                    (e.abs() - slab.abs()).abs() <= 1e-9 * slab.abs(),
                    "model {code}: |E.n| {e} vs slab {slab}"
                );
            }
            fields.push((west[0], eps_m));
        }
        // Linear fit vs Bruggeman (and vs constant): E_a / E_b = eps_b / eps_a.
        let (e_lin, eps_lin) = fields[0];
        for &(e, eps) in &fields[1..] {
            let ratio = e_lin / e;
            assert!(
                (ratio - eps / eps_lin).abs() <= 1e-9 * ratio.abs(),
                "wall field ratio {ratio} vs eps_m ratio {}",
                eps / eps_lin
            );
        }
        // The formulas themselves: Tan's fit at 0.4164, and Bruggeman's relation.
        assert!((eps_lin - (4.2264 * a_s + 0.7976)).abs() < 1e-15);
        let eps_b = fields[1].1;
        let a_g = (EPS_P - eps_b) / (EPS_P - EPS_G) * (EPS_G / eps_b).cbrt();
        assert!((a_g - (1.0 - a_s)).abs() < 1e-12);
    }

    #[test]
    fn default_is_the_linear_fit_and_bad_choices_are_refused() {
        let u = ElectrostaticsUnit::default();
        assert_eq!(
            u.permittivity().unwrap(),
            PermittivityModel::Linear {
                slope: 4.2264,
                intercept: 0.7976
            }
        );
        let mut i = Instance::<ElectrostaticsUnit>::new();
        let e = i.set_uint64(&[vr::PERMITTIVITY_MODEL], &[3]).unwrap_err();
        assert!(e.to_string().contains("permittivity_model"), "{e}");
        assert!(i.set_float64(&[vr::LINEAR_INTERCEPT], &[0.0]).is_err());
        assert!(i.set_float64(&[vr::LINEAR_SLOPE], &[f64::NAN]).is_err());
        assert!(i.set_float64(&[vr::EPS_CONSTANT], &[-1.0]).is_err());
        assert!(i.set_float64(&[vr::EPS_PARTICLE], &[f64::NAN]).is_err());
        // The start values (0 = not set) may be set back.
        i.set_float64(&[vr::EPS_PARTICLE, vr::EPS_CONSTANT], &[0.0, 0.0])
            .unwrap();
        // Bruggeman without eps_particle: refused at initialization, naming it.
        i.set_uint64(&[vr::PERMITTIVITY_MODEL], &[1]).unwrap();
        let e = i.enter_initialization_mode(0.0).unwrap_err();
        assert!(e.to_string().contains("eps_particle"), "{e}");
        // eps_particle below eps_gas: the library's check, naming both.
        i.set_float64(&[vr::EPS_PARTICLE], &[0.5]).unwrap();
        let e = i.enter_initialization_mode(0.0).unwrap_err();
        assert!(e.to_string().contains("eps_particle"), "{e}");
        // Constant without eps_constant, and a linear law negative at a_p = 1.
        let mut c = Instance::<ElectrostaticsUnit>::new();
        c.set_uint64(&[vr::PERMITTIVITY_MODEL], &[2]).unwrap();
        let e = c.enter_initialization_mode(0.0).unwrap_err();
        assert!(e.to_string().contains("eps_constant"), "{e}");
        let mut l = Instance::<ElectrostaticsUnit>::new();
        l.set_float64(&[vr::LINEAR_SLOPE], &[-2.0]).unwrap();
        let e = l.enter_initialization_mode(0.0).unwrap_err();
        assert!(e.to_string().contains("linear_slope"), "{e}");
    }
}
