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
                    refreshes: step
                }
            );
            assert_eq!(
                pcg.multigrid().unwrap().setup_counts(),
                SetupCounts {
                    builds: 1,
                    refreshes: step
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
