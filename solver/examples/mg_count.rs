//! Instruction-count driver for the multigrid Poisson solve (callgrind):
//! `mg_count [n] [solves] [omega] [f|v] [refreshes] [pre,post]` builds the n^2 Poisson
//! problem of the poisson bench and runs `solves` solves to 1e-8 from zero
//! (V(2,2), or the F-solve with `f`), printing the iterations and a checksum
//! of the result (the same checksum before and after a change means the
//! same bits); then `refreshes` in-place refreshes of the hierarchy for a
//! changed operator (what the bench's refresh column times). `pre,post`:
//! the sweeps of every cycle, the FMG pass's included (default 2,2).

use solver::linear::multigrid::{Cycle, Multigrid, MultigridConfig};
use solver::linear::{LinearSolver, SolveOptions};
use solver::operators::{DiffusionOperator, ScalarBc, SideBc};
use solver::{Boundaries, Field, Geometry, Grid};
use std::f64::consts::PI;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let n: usize = a.get(1).map_or(512, |s| s.parse().expect("n"));
    let solves: usize = a.get(2).map_or(2, |s| s.parse().expect("solves"));
    let omega: f64 = a.get(3).map_or(1.0, |s| s.parse().expect("omega"));
    let f_cycle = a.get(4).is_some_and(|s| s == "f");
    let refreshes: usize = a.get(5).map_or(0, |s| s.parse().expect("refreshes"));
    let (pre, post) = a.get(6).map_or((2, 2), |s| {
        let (p, q) = s.split_once(',').expect("pre,post");
        (p.parse().expect("pre"), q.parse().expect("post"))
    });
    let g = Grid::uniform(Geometry::Planar, n, n, 1.0, 1.0, Boundaries::closed_box()).unwrap();
    let ones = Field::from_fn_cells(&g, |_, _| 1.0);
    let (kx, kz) = solver::operators::harmonic_face_coefficients(&g, &ones).unwrap();
    let op = DiffusionOperator::assemble(&g, kx, kz, ScalarBc::all(SideBc::zero_value())).unwrap();
    let src = Field::from_fn_cells(&g, |x, z| {
        let m = |a: f64, s: f64| {
            let e = (a * s).exp();
            let (sn, cs) = ((PI * s).sin(), (PI * s).cos());
            (e * sn, e * ((a * a - PI * PI) * sn + 2.0 * a * PI * cs))
        };
        let ((xv, xpp), (zv, zpp)) = (m(1.0, x), m(0.5, z));
        xpp * zv + xv * zpp
    });
    let b = op.rhs(&src).unwrap();
    let mut mg = Multigrid::new(MultigridConfig {
        cycle: if f_cycle { Cycle::F } else { Cycle::V },
        red_over_relaxation: omega,
        pre_sweeps: pre,
        post_sweeps: post,
        ..Default::default()
    });
    let o = SolveOptions {
        rel_tol: 1e-8,
        abs_tol: 0.0,
        max_iterations: 100,
    };
    let mut x = vec![0.0; op.len()];
    let mut it = 0;
    for _ in 0..solves {
        x.iter_mut().for_each(|v| *v = 0.0);
        it = mg.solve(&op, &b, &mut x, &o).unwrap().iterations;
    }
    let sum = x.iter().fold(0u64, |h, v| h.rotate_left(5) ^ v.to_bits());
    println!("n {n} iterations {it} checksum {sum:016x}");
    let mut changed = op.clone();
    for r in 0..refreshes {
        if r % 2 == 0 {
            changed.mark_modified();
            mg.update(&changed).unwrap();
        } else {
            mg.update(&op).unwrap();
        }
    }
}
