//! Profiling driver for the CFD's pressure solve (`perf record`):
//! `pcg_profile [solves] [NXxNZ] [t]` runs scene A's bed (the bench's
//! `--cfd` set-up) to `t` s (default 1) on NX x NZ cells (default 40x167),
//! takes that step's pressure-correction system, and solves it `solves`
//! times (default 20000) from zero to 1e-2 of ||b|| by MG-PCG with the
//! default V(2,2) preconditioner, the hierarchy kept (what one outer
//! iteration does, less the refresh); `pcg_profile N MESH T mg`: by
//! standalone V(1,1) cycles with red over-relaxation 1.3 instead. Prints
//! the time per solve and the iterations (CG iterations or cycles); the
//! scene run before the solves shows in a profile too.

use solver::linear::cg::Cg;
use solver::linear::multigrid::{Multigrid, MultigridConfig};
use solver::linear::{LinearSolver, SolveOptions};

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let solves: usize = a.get(1).map_or(20000, |s| s.parse().expect("solves"));
    let (nx, nz) = a.get(2).map_or((40, 167), |s| {
        let (x, z) = s.split_once('x').expect("mesh NXxNZ");
        (x.parse().expect("NX"), z.parse().expect("NZ"))
    });
    let t: f64 = a.get(3).map_or(1.0, |s| s.parse().expect("t [s]"));
    let samples = solver::two_fluid::samples::scene_a_pressure_samples(nx, nz, &[t])
        .unwrap_or_else(|e| panic!("the scene A run failed: {e}"));
    let (op, b) = (&samples[0].operator, samples[0].rhs.as_slice());
    let opts = SolveOptions {
        rel_tol: 1e-2,
        abs_tol: 1e-300,
        max_iterations: 100,
    };
    let standalone = a.get(4).is_some_and(|m| m == "mg");
    let mut pcg: Box<dyn LinearSolver> = if standalone {
        Box::new(Multigrid::new(MultigridConfig {
            pre_sweeps: 1,
            post_sweeps: 1,
            red_over_relaxation: 1.3,
            ..MultigridConfig::default()
        }))
    } else {
        Box::new(Cg::with_multigrid(MultigridConfig::default()))
    };
    let mut x = vec![0.0; op.len()];
    let iterations = pcg.solve(op, b, &mut x, &opts).expect("solve").iterations;
    let start = std::time::Instant::now();
    for _ in 0..solves {
        x.iter_mut().for_each(|v| *v = 0.0);
        pcg.solve(op, b, &mut x, &opts).expect("solve");
    }
    let per_solve = start.elapsed().as_secs_f64() / solves.max(1) as f64;
    println!(
        "{nx}x{nz} at t = {t} s: {iterations} {}, {:.2} us per solve",
        if standalone {
            "cycles"
        } else {
            "CG iterations"
        },
        per_solve * 1e6
    );
}
