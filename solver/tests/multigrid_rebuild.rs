//! Multigrid (and MG-PCG) follow coefficient updates of an operator made with
//! `DiffusionOperator::set_face_coefficients`: the hierarchy is refreshed in
//! place for a new revision, reused for the same one, and every solve agrees
//! with the faer direct solution of the current operator.

use solver::linear::cg::Cg;
use solver::linear::direct::Direct;
use solver::linear::multigrid::{Multigrid, MultigridConfig, SetupCounts};
use solver::linear::{norm2, LinearSolver, SolveOptions};
use solver::operators::{harmonic_face_coefficients, DiffusionOperator, ScalarBc, SideBc};
use solver::{Boundaries, Field, Geometry, Grid};

fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    norm2(&d) / norm2(b)
}

fn tight() -> SolveOptions {
    SolveOptions {
        rel_tol: 1e-12,
        abs_tol: 0.0,
        max_iterations: 200,
    }
}

/// Face coefficients of a cell field `k(x, z)` (harmonic face averages).
fn faces(g: &Grid, k: impl Fn(f64, f64) -> f64) -> (Vec<f64>, Vec<f64>) {
    let (kx, kz) = harmonic_face_coefficients(g, &Field::from_fn_cells(g, k)).unwrap();
    (kx.into_vec(), kz.into_vec())
}

/// Pressure-outlet-like boundary conditions: Neumann everywhere but the top.
fn outlet_bc() -> ScalarBc {
    ScalarBc {
        west: SideBc::zero_gradient(),
        east: SideBc::zero_gradient(),
        south: SideBc::zero_gradient(),
        north: SideBc::zero_value(),
    }
}

#[test]
fn coefficient_updates_refresh_the_hierarchy_in_place_and_stay_exact() {
    // The re-discretised hierarchy and the Galerkin one (GalerkinCg's).
    for config in [MultigridConfig::default(), MultigridConfig::galerkin()] {
        let g = Grid::uniform(Geometry::Planar, 40, 67, 0.1, 0.25, Boundaries::column()).unwrap();
        let (kx, kz) = faces(&g, |_, _| 1.0);
        let mut op = DiffusionOperator::assemble(
            &g,
            Field::from_vec(&g, solver::Location::FaceX, kx).unwrap(),
            Field::from_vec(&g, solver::Location::FaceZ, kz).unwrap(),
            outlet_bc(),
        )
        .unwrap();
        // A mass-imbalance-like right-hand side: rough, of small mean (a large
        // mean would make the Neumann-dominated solution, and with it the
        // rounding floor of the residual, large).
        let b: Vec<f64> = (0..op.len())
            .map(|p| ((p * 37) % 11) as f64 - 5.0 + (0.05 * p as f64).sin())
            .collect();
        let mut mg = Multigrid::new(config.clone());
        let mut pcg = Cg::with_multigrid(config.clone());
        let mut x = vec![0.0; op.len()];
        let mut xp = vec![0.0; op.len()];
        // A sequence of bed-like fields: a dense region with a moving low-coefficient bubble.
        for step in 0..4 {
            let zb = 0.05 + 0.03 * step as f64;
            let contrast = [1e2, 1e3, 1e4, 1e1][step];
            let (kx, kz) = faces(&g, move |x, z| {
                let r2 = (x - 0.05).powi(2) + (z - zb).powi(2);
                if r2 < 0.015f64.powi(2) {
                    1.0
                } else if z < 0.18 {
                    contrast
                } else {
                    1.0
                }
            });
            op.set_face_coefficients(&kx, &kz).unwrap();
            let mut xd = vec![0.0; op.len()];
            let sd = Direct::new().solve(&op, &b, &mut xd, &tight()).unwrap();
            // 1e-12 relative, or as far as rounding lets any solver go (faer's own
            // residual is 2e-11 of ||b|| at contrast 1e4).
            let opts = SolveOptions {
                abs_tol: 10.0 * sd.final_residual,
                ..tight()
            };
            // Warm starts from the previous step's solution, as in the CFD.
            mg.solve(&op, &b, &mut x, &opts).unwrap();
            pcg.solve(&op, &b, &mut xp, &opts).unwrap();
            let (e, ep) = (rel_diff(&x, &xd), rel_diff(&xp, &xd));
            println!("step {step} (contrast {contrast:e}): MG {e:.2e}, MG-PCG {ep:.2e}");
            assert!(e < 1e-9 && ep < 1e-9, "step {step}: {e:e} {ep:e}");
            // Same revision again: the hierarchy is reused, neither built nor refreshed.
            mg.solve(&op, &b, &mut x, &opts).unwrap();
            assert_eq!(
                mg.setup_counts(),
                SetupCounts {
                    builds: 1,
                    refreshes: step,
                    finest_refreshes: 0
                }
            );
            assert_eq!(
                pcg.multigrid().unwrap().setup_counts(),
                SetupCounts {
                    builds: 1,
                    refreshes: step,
                    finest_refreshes: 0
                }
            );
        }
        // A refreshed hierarchy equals a freshly built one: same iterates, bit for bit.
        let mut fresh = Multigrid::new(config.clone());
        let (mut x1, mut x2) = (vec![0.0; op.len()], vec![0.0; op.len()]);
        let opts = SolveOptions {
            rel_tol: 1e-9,
            ..tight()
        };
        let s1 = mg.solve(&op, &b, &mut x1, &opts).unwrap();
        let s2 = fresh.solve(&op, &b, &mut x2, &opts).unwrap();
        assert_eq!(s1.iterations, s2.iterations);
        assert_eq!(x1, x2);
        assert_eq!(mg.residual_history(), fresh.residual_history());
    }
}

#[test]
fn mg_pcg_keeping_the_coarse_levels_solves_the_new_operator() {
    use solver::linear::bubbling_bed::{mass_imbalance, BubblingBed};
    // Scene A's column, 40 x 167, a bubbling bed of contrast 1e4, and the
    // CFD's per-outer-iteration solve (a reduction of 1e-1, from zero).
    let g = Grid::uniform(Geometry::Planar, 40, 167, 0.1, 0.5, Boundaries::column()).unwrap();
    let bed = |rise: f64| BubblingBed {
        rise,
        ..BubblingBed::default()
    };
    let b = mass_imbalance(&g, 3);
    let (kx0, kz0) = bed(0.0).face_coefficients(&g).unwrap();
    let mut op = bed(0.0).operator(&g).unwrap();
    let mut kept = Cg::with_multigrid(MultigridConfig::default());
    let mut x = vec![0.0; op.len()];
    kept.solve(&op, &b, &mut x, &tight()).unwrap();
    kept.reuse_coarse_levels(true);
    let opts = SolveOptions::default();
    let counts = |cg: &Cg| cg.multigrid().unwrap().setup_counts();
    // (1) The coefficients changed smoothly by up to 5 %, as between two
    // outer iterations of a CFD step: the kept coarse levels serve, in as
    // many iterations as a fresh hierarchy.
    let wobble = |k: &[f64]| -> Vec<f64> {
        k.iter()
            .enumerate()
            .map(|(f, v)| v * (1.0 + 0.05 * (0.37 * f as f64).sin()))
            .collect()
    };
    op.set_face_coefficients(&wobble(&kx0), &wobble(&kz0))
        .unwrap();
    let solve = |cg: &mut Cg, op: &DiffusionOperator| {
        let mut x = vec![0.0; op.len()];
        let s = cg.solve_reduction(op, &b, &mut x, 1e-1, &opts).unwrap();
        let r: Vec<f64> = {
            let mut r = vec![0.0; op.len()];
            op.residual(&x, &b, &mut r);
            r
        };
        (s.iterations, norm2(&r) / norm2(&b))
    };
    let (it_fresh, r_fresh) = solve(&mut Cg::with_multigrid(MultigridConfig::default()), &op);
    let (it_kept, r_kept) = solve(&mut kept, &op);
    println!("5 % change, 1e-1: kept coarse levels {it_kept} iterations (residual {r_kept:.2e}), fresh {it_fresh} ({r_fresh:.2e})");
    assert!(r_kept <= 0.1 + 1e-12 && it_kept <= it_fresh + 1);
    assert_eq!(
        counts(&kept),
        SetupCounts {
            builds: 1,
            refreshes: 0,
            finest_refreshes: 1
        }
    );
    // (2) The bubbles risen by 1 cm, a change the coarse levels no longer
    // describe (a bubble edge crossing a cell changes its coefficient
    // 1e4-fold; without the fallback this CG diverged, relative residual
    // 6.9 after 200 iterations): CG renews the whole hierarchy after 10
    // iterations (cg.rs KEPT_ITERATIONS) and restarts, and solves the new
    // operator exactly.
    let (kx2, kz2) = bed(1e-2).face_coefficients(&g).unwrap();
    op.set_face_coefficients(&kx2, &kz2).unwrap();
    let mut xd = vec![0.0; op.len()];
    let sd = Direct::new().solve(&op, &b, &mut xd, &tight()).unwrap();
    let tight_here = SolveOptions {
        abs_tol: 10.0 * sd.final_residual,
        ..tight()
    };
    let mut fresh = Cg::with_multigrid(MultigridConfig::default());
    let mut xf = vec![0.0; op.len()];
    let sf = fresh.solve(&op, &b, &mut xf, &tight_here).unwrap();
    x.iter_mut().for_each(|v| *v = 0.0);
    let sk = kept.solve(&op, &b, &mut x, &tight_here).unwrap();
    let e = rel_diff(&x, &xd);
    println!(
        "1 cm rise, 1e-12: kept coarse levels {} iterations (with the fallback), fresh {}, error {e:.2e}",
        sk.iterations, sf.iterations
    );
    assert!(e < 1e-9, "{e:e}");
    assert!(sk.iterations <= sf.iterations + 10);
    assert_eq!(
        (counts(&kept).refreshes, counts(&kept).finest_refreshes),
        (1, 2)
    );
    // Without the flag the next change refreshes the whole hierarchy.
    kept.reuse_coarse_levels(false);
    op.set_face_coefficients(&kx0, &kz0).unwrap();
    kept.solve(&op, &b, &mut x, &tight()).unwrap();
    assert_eq!(
        (counts(&kept).refreshes, counts(&kept).finest_refreshes),
        (2, 2)
    );
}
