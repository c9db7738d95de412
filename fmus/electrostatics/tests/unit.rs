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
    assert!(matches!(
        i.set_float64(&[vr::LZ], &[0.0]),
        Err(e) if e.to_string().contains("invalid value for 'lz'")
    ));
    assert!(matches!(
        i.set_float64(&[vr::REL_TOL], &[1.5]),
        Err(e) if e.to_string().contains("invalid value for 'rel_tol'")
    ));
    assert!(matches!(
        i.set_float64(&[vr::EPS_GAS], &[-1.0]),
        Err(e) if e.to_string().contains("invalid value for 'eps_gas'")
    ));
    assert!(matches!(
        i.set_uint64(&[vr::N_PHASES], &[17]),
        Err(e) if e.to_string().contains("invalid value for 'n_phases'")
    ));
    assert!(matches!(
        i.set_uint64(&[vr::NX], &[5000]),
        Err(e) if e.to_string().contains("invalid value for 'nx'")
    ));
    i.enter_initialization_mode(0.0).unwrap();
    assert!(matches!(
        i.set_float64(&[vr::ALPHA_S], &vec![-0.1; 256]),
        Err(e) if e.to_string().contains("invalid value for 'alpha_s'")
    ));
    // Two phases summing above one in a cell: the model refuses the solve,
    // and the instance stays usable.
    let mut two = Instance::<ElectrostaticsUnit>::new();
    two.set_uint64(&[vr::N_PHASES], &[2]).unwrap();
    two.enter_initialization_mode(0.0).unwrap();
    two.set_float64(&[vr::ALPHA_S], &vec![0.6; 512]).unwrap();
    assert!(matches!(
        two.exit_initialization_mode(),
        Err(e) if e.to_string().contains("step failed: invalid electrostatics input: sum of solid volume fractions")
    ));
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
        assert!(matches!(
            i.set_float64(&[vr::LINEAR_INTERCEPT], &[0.0]),
            Err(e) if e.to_string().contains("invalid value for 'linear_intercept'")
        ));
        assert!(matches!(
            i.set_float64(&[vr::LINEAR_SLOPE], &[f64::NAN]),
            Err(e) if e.to_string().contains("'linear_slope'[0] = NaN is not a finite number")
        ));
        assert!(matches!(
            i.set_float64(&[vr::EPS_CONSTANT], &[-1.0]),
            Err(e) if e.to_string().contains("invalid value for 'eps_constant'")
        ));
        assert!(matches!(
            i.set_float64(&[vr::EPS_PARTICLE], &[f64::NAN]),
            Err(e) if e.to_string().contains("'eps_particle'[0] = NaN is not a finite number")
        ));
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

mod insulating_wall {
    //! The insulating wall as unit parameters and inputs (wall_model 1,
    //! wall_thickness, wall_permittivity, sigma_wall_*): the unit equals the
    //! library's model bit for bit, the wall charge reaches the potential, and
    //! bad settings are refused naming the parameter.

    use electrostatics::{
        ElectrostaticsConfig, ElectrostaticsModel, PermittivityModel, WallCharge, WallModel,
    };
    use fmu_electrostatics::{vr, ElectrostaticsUnit};
    use fmu_glue::Instance;
    use solver::{Boundaries, Geometry, Grid, Side};

    const NX: usize = 6;
    const NZ: usize = 10;
    const T: f64 = 3e-3;
    const EPS_W: f64 = 3.5;

    fn inputs() -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
        let n = NX * NZ;
        let alpha: Vec<f64> = (0..n)
            .map(|c| 0.1 + 0.3 * (c % NX) as f64 / NX as f64)
            .collect();
        let q: Vec<f64> = (0..n)
            .map(|c| -2e-4 * (1.0 + (c / NX) as f64 / NZ as f64))
            .collect();
        let west: Vec<f64> = (0..NZ).map(|k| -1e-6 * (1.0 + k as f64)).collect();
        let east: Vec<f64> = (0..NZ).map(|k| 0.5e-6 * k as f64).collect();
        (alpha, q, west, east)
    }

    fn unit(wall_model: u64, sigma: bool) -> Instance<ElectrostaticsUnit> {
        let (alpha, q, west, east) = inputs();
        let mut i = Instance::<ElectrostaticsUnit>::new();
        i.set_uint64(
            &[vr::NX, vr::NZ, vr::WALL_MODEL],
            &[NX as u64, NZ as u64, wall_model],
        )
        .unwrap();
        i.set_float64(
            &[
                vr::LX,
                vr::LZ,
                vr::REL_TOL,
                vr::WALL_THICKNESS,
                vr::WALL_PERMITTIVITY,
            ],
            &[0.1, 0.4, 1e-12, T, EPS_W],
        )
        .unwrap();
        i.set_boolean(&[vr::COLUMN], &[true]).unwrap();
        i.enter_initialization_mode(0.0).unwrap();
        i.set_float64(&[vr::ALPHA_S, vr::Q_S], &[alpha, q].concat())
            .unwrap();
        if sigma {
            i.set_float64(
                &[vr::SIGMA_WALL_WEST, vr::SIGMA_WALL_EAST],
                &[west, east].concat(),
            )
            .unwrap();
        }
        i.exit_initialization_mode().unwrap();
        i
    }

    fn get(i: &Instance<ElectrostaticsUnit>, r: u32, n: usize) -> Vec<f64> {
        let mut v = vec![0.0; n];
        i.get_float64(&[r], &mut v).unwrap();
        v
    }

    #[test]
    fn the_unit_equals_the_library_and_the_wall_charge_acts() {
        let (alpha, q, west, east) = inputs();
        let grid = Grid::uniform(Geometry::Planar, NX, NZ, 0.1, 0.4, Boundaries::column()).unwrap();
        let config = ElectrostaticsConfig {
            permittivity: PermittivityModel::LinearFit,
            rel_tol: 1e-12,
            wall: WallModel::Insulating {
                thickness: T,
                permittivity: EPS_W,
            },
            ..ElectrostaticsConfig::default()
        };
        let mut m = ElectrostaticsModel::new(grid, config).unwrap();
        m.set_wall_charge(WallCharge {
            west,
            east,
            ..WallCharge::default()
        })
        .unwrap();
        let lib = m.solve(&[&alpha], &[&q]).unwrap().clone();
        let u = unit(1, true);
        assert_eq!(get(&u, vr::PHI, NX * NZ), lib.phi);
        assert_eq!(
            get(&u, vr::E_WALL_WEST, NZ),
            lib.wall.normal_field_on(Side::West)
        );
        assert_eq!(
            get(&u, vr::PHI_WALL_EAST, NZ),
            lib.wall.surface_potential_on(Side::East)
        );
        assert_eq!(get(&u, vr::WALL_CHARGE, 1)[0], lib.diagnostics.wall_charge);
        assert!(lib.diagnostics.wall_charge != 0.0);
        // The wall charge acts on an insulating wall, not on a grounded one.
        let uncharged = unit(1, false);
        assert_ne!(get(&uncharged, vr::PHI, NX * NZ), lib.phi);
        let (g_charged, g_plain) = (unit(0, true), unit(0, false));
        assert_eq!(
            get(&g_charged, vr::PHI, NX * NZ),
            get(&g_plain, vr::PHI, NX * NZ)
        );
        assert!(get(&g_charged, vr::PHI_WALL_WEST, NZ)
            .iter()
            .all(|p| *p == 0.0));
        assert_eq!(get(&g_charged, vr::WALL_CHARGE, 1)[0], 0.0);
    }

    #[test]
    fn bad_wall_settings_are_refused_naming_the_parameter() {
        let mut i = Instance::<ElectrostaticsUnit>::new();
        let e = i.set_uint64(&[vr::WALL_MODEL], &[2]).unwrap_err();
        assert!(e.contains("wall_model"), "{e}");
        for (r, x, key) in [
            (vr::WALL_THICKNESS, -1e-3, "wall_thickness"),
            (vr::WALL_THICKNESS, f64::NAN, "wall_thickness"),
            (vr::WALL_PERMITTIVITY, f64::INFINITY, "wall_permittivity"),
            (vr::WALL_PERMITTIVITY, -3.0, "wall_permittivity"),
        ] {
            let e = i.set_float64(&[r], &[x]).unwrap_err();
            assert!(e.contains(key), "{e}");
        }
        // Insulating without its constants: refused at initialization, naming them.
        for (set, missing) in [
            (Some(vr::WALL_PERMITTIVITY), "wall_thickness"),
            (Some(vr::WALL_THICKNESS), "wall_permittivity"),
            (None, "wall_thickness"),
        ] {
            let mut i = Instance::<ElectrostaticsUnit>::new();
            i.set_uint64(&[vr::WALL_MODEL], &[1]).unwrap();
            if let Some(r) = set {
                i.set_float64(&[r], &[2.0]).unwrap();
            }
            let e = i.enter_initialization_mode(0.0).unwrap_err();
            assert!(e.contains(missing), "{e}");
        }
        let mut i = unit(1, true);
        let e = i
            .set_float64(
                &[vr::SIGMA_WALL_NORTH],
                &[0.0, 0.0, f64::NAN, 0.0, 0.0, 0.0],
            )
            .unwrap_err();
        assert!(e.contains("sigma_wall_north"), "{e}");
        assert!(matches!(
            i.set_float64(&[vr::SIGMA_WALL_WEST], &[0.0; 3]),
            Err(e) if e.to_string().contains("hold 10 values")
        ));
        i.do_step(0.0, 1.0).unwrap();
    }

    /// Save after two steps, run four with changing wall charge (skipping on,
    /// so the saved last wall charge matters), restore through bytes, replay:
    /// the same phi and phi_wall bit for bit.
    #[test]
    fn state_round_trip_with_wall_charge_is_bit_exact() {
        let mut i = Instance::<ElectrostaticsUnit>::new();
        i.set_uint64(
            &[vr::NX, vr::NZ, vr::WALL_MODEL],
            &[NX as u64, NZ as u64, 1],
        )
        .unwrap();
        i.set_float64(
            &[
                vr::WALL_THICKNESS,
                vr::WALL_PERMITTIVITY,
                vr::SKIP_TOLERANCE,
            ],
            &[T, EPS_W, 1e-9],
        )
        .unwrap();
        i.enter_initialization_mode(0.0).unwrap();
        let (alpha, q, west, _) = inputs();
        i.set_float64(&[vr::ALPHA_S, vr::Q_S], &[alpha, q].concat())
            .unwrap();
        i.exit_initialization_mode().unwrap();
        let run = |i: &mut Instance<ElectrostaticsUnit>, from: usize, to: usize| -> Vec<u64> {
            let mut out = Vec::new();
            for m in from..to {
                // Steps 3 and 4 repeat the same sigma: the second is a skip.
                let scale = (m.min(3)) as f64;
                let w: Vec<f64> = west.iter().map(|s| s * scale).collect();
                i.set_float64(&[vr::SIGMA_WALL_WEST], &w).unwrap();
                i.do_step(m as f64, 1.0).unwrap();
                for r in [vr::PHI, vr::PHI_WALL_WEST] {
                    let n = if r == vr::PHI { NX * NZ } else { NZ };
                    out.extend(get(i, r, n).iter().map(|x| x.to_bits()));
                }
                let mut sk = [false];
                i.get_boolean(&[vr::SKIPPED], &mut sk).unwrap();
                out.push(sk[0] as u64);
            }
            out
        };
        run(&mut i, 0, 2);
        let saved = i.get_state().unwrap();
        let bytes = i.serialize(&saved);
        let original = run(&mut i, 2, 6);
        let restored = i.deserialize(&bytes).unwrap();
        i.set_state(&restored).unwrap();
        assert_eq!(run(&mut i, 2, 6), original);
        let skips: Vec<u64> = original
            .chunks(NX * NZ + NZ + 1)
            .map(|c| c[c.len() - 1])
            .collect();
        assert_eq!(
            skips,
            vec![0, 0, 1, 1],
            "unchanged sigma is skipped, changed is not"
        );
    }
}
