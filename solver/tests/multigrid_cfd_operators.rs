//! The CFD's own pressure-correction operators (issue 9, item 3): systems
//! taken from scene A's bed (20 x 84, +-1 % noise) at three times of its
//! start-up (0.1, 0.3, 0.6 s), as the bed expands. Every backend, solved to
//! 1e-12, agrees with faer's solution to 1e-9, and each converges at the
//! factor measured here, with margin (measured: MG-PCG, the CFD's default,
//! 0.052-0.073 per iteration; Galerkin PCG 0.025-0.030; standalone V(2,2)
//! 0.086-0.172; Galerkin W(2,2) 0.021-0.037; plain CG 1500-2200
//! iterations). The face transmissibilities of one cell differ by a factor
//! of 17-53 at most here (the drag-coupled bed against the gas-only
//! freeboard), far below the 1e4-1e6 of the synthetic bubbling beds, which
//! is why the re-discretised hierarchy converges on the CFD's operators
//! while it diverges on those.

use solver::linear::cg::Cg;
use solver::linear::cycles_then_cg::CyclesThenCg;
use solver::linear::direct::Direct;
use solver::linear::multigrid::{Multigrid, MultigridConfig};
use solver::linear::{norm2, LinearSolver, SolveOptions};
use solver::two_fluid::samples::scene_a_pressure_samples;

fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    norm2(&d) / norm2(b)
}

#[test]
fn every_backend_solves_the_cfds_own_pressure_corrections() {
    let samples = scene_a_pressure_samples(20, 84, &[0.1, 0.3, 0.6]).unwrap();
    for s in &samples {
        let (op, b) = (&s.operator, &s.rhs);
        // Real jumps (bed against freeboard), not a smooth field.
        assert!(
            s.cell_contrast() > 10.0,
            "t = {:.2}: contrast {}",
            s.time,
            s.cell_contrast()
        );
        let tight = SolveOptions {
            rel_tol: 1e-12,
            abs_tol: 0.0,
            max_iterations: 3000,
        };
        let mut xd = vec![0.0; op.len()];
        let sd = Direct::new().solve(op, b, &mut xd, &tight).unwrap();
        let opts = SolveOptions {
            abs_tol: 10.0 * sd.final_residual,
            ..tight
        };
        let backends: Vec<(&str, Box<dyn LinearSolver>, f64)> = vec![
            // (name, backend, bound on its mean factor per iteration)
            (
                "mg-pcg",
                Box::new(Cg::with_multigrid(MultigridConfig::default())),
                0.15,
            ),
            (
                "galerkin-pcg",
                Box::new(Cg::with_multigrid(MultigridConfig::galerkin())),
                0.08,
            ),
            (
                "multigrid V(2,2)",
                Box::new(Multigrid::new(MultigridConfig::default())),
                0.3,
            ),
            (
                "galerkin W(2,2)",
                Box::new(Multigrid::new(MultigridConfig::galerkin())),
                0.1,
            ),
            // The CFD's default: the V(2,2) cycles above, CG only where
            // they do not converge.
            (
                "cycles, then pcg",
                Box::new(CyclesThenCg::new(MultigridConfig::default())),
                0.3,
            ),
            // Plain CG for comparison (hundreds of iterations: no bound).
            ("cg", Box::new(Cg::plain()), 1.0),
        ];
        for (name, mut solver, bound) in backends {
            let mut x = vec![0.0; op.len()];
            let st = solver
                .solve(op, b, &mut x, &opts)
                .unwrap_or_else(|e| panic!("t = {:.2}: {name}: {e}", s.time));
            let e = rel_diff(&x, &xd);
            println!(
                "t = {:.2} s, contrast {:.1e}: {name:>16} {:>3} iterations, factor {:.3}, off faer {e:.1e}",
                s.time,
                s.cell_contrast(),
                st.iterations,
                st.convergence_factor()
            );
            assert!(e < 1e-9, "t = {:.2}: {name} off faer by {e:e}", s.time);
            assert!(
                st.convergence_factor() < bound,
                "t = {:.2}: {name} factor {} above {bound}",
                s.time,
                st.convergence_factor()
            );
        }
    }
}
