//! Poisson benchmark: multigrid vs faer sparse Cholesky vs CG (issue 2).
//!
//! Run with `cargo xtask bench poisson` (or `cargo bench -p solver --bench poisson`;
//! pass `-- --quick` to stop at 256^2, `-- --sizes 512,1024` for chosen grids). Prints tables; every time is the best of
//! several repetitions on the same machine in the same run, and every multigrid
//! cost is also given in "sweep equivalents": solve time divided by the time of
//! one red-black Gauss-Seidel sweep of the fine grid, measured here.
//!
//! Problem: `div grad u = f` on the unit square (planar), `u = 0` on all four
//! sides, manufactured `u = X(x) Z(z)`, `X = e^x sin(pi x)`, `Z = e^(z/2) sin(pi z)`
//! (not an eigenfunction of the discrete operator, which would let CG finish in
//! one iteration), `f = X'' Z + X Z''`; every solve
//! starts from zero and stops at `||b - A x|| <= 1e-8 ||b||`. The coefficient-jump
//! rows use eps = 5 below a "bed surface" at z = 0.4 and 1 above (harmonic face
//! averages), walls `u = 0` at x = 0, 1 and zero gradient at the bottom and top,
//! as the electrostatics unit.

use solver::linear::cg::Cg;
use solver::linear::direct::Direct;
use solver::linear::multigrid::{Cycle, Multigrid, MultigridConfig};
use solver::linear::{norm2, LinearSolver, SolveOptions, SolveStats};
use solver::operators::{harmonic_face_coefficients, DiffusionOperator, ScalarBc, SideBc};
use solver::{Boundaries, Field, Geometry, Grid};
mod common;

use common::{
    best_time, grid_sizes, opts, refresh_time, rel_diff, unit_square_poisson, UnitSquarePoisson,
};

fn operator(grid: &Grid, eps: impl Fn(f64, f64) -> f64, bc: ScalarBc) -> DiffusionOperator {
    let cell = Field::from_fn_cells(grid, eps);
    let (kx, kz) = harmonic_face_coefficients(grid, &cell).unwrap();
    DiffusionOperator::assemble(grid, kx, kz, bc).unwrap()
}

/// Times a solve from zero; returns (best time, stats of the last solve).
fn time_solve(
    solver: &mut dyn LinearSolver,
    op: &DiffusionOperator,
    b: &[f64],
    o: &SolveOptions,
    budget: f64,
) -> (f64, Result<SolveStats, String>) {
    let mut x = vec![0.0; op.len()];
    // Warm-up: builds the hierarchy / factorisation, which later solves reuse
    // (skipped with a zero budget: then one timed solve).
    let mut last = Err("not run".to_string());
    if budget > 0.0 {
        last = solver.solve(op, b, &mut x, o).map_err(|e| e.to_string());
    }
    let t = best_time(budget, if budget > 0.0 { 2 } else { 1 }, || {
        x.iter_mut().for_each(|v| *v = 0.0);
        last = solver.solve(op, b, &mut x, o).map_err(|e| e.to_string());
    });
    (t, last)
}

/// Last-cycle residual ratio of a multigrid solve (the asymptotic factor).
fn last_ratio(mg: &Multigrid) -> f64 {
    let h = mg.residual_history();
    let n = h.len();
    if n >= 2 {
        h[n - 1] / h[n - 2]
    } else {
        f64::NAN
    }
}

/// One configuration of the cycle-mix table, measured.
struct MixRow {
    name: &'static str,
    t_solve: f64,
    stats: SolveStats,
    t_pass: f64,
    e_pass: f64,
    v_last: f64,
}

/// The F-solve configurations the cycle-mix table compares (issue 9,
/// docs/multigrid.md "Issue 9 targets").
fn cycle_mixes() -> Vec<(&'static str, MultigridConfig)> {
    let f = MultigridConfig {
        cycle: Cycle::F,
        ..Default::default()
    };
    vec![
        ("V(2,2) (V(2,2))", f.clone()),
        (
            "V(2,2) w1.3 (V(2,2) w1.3)",
            MultigridConfig {
                red_over_relaxation: 1.3,
                ..f.clone()
            },
        ),
        (
            "V(1,1) w1.3 (V(1,1) w1.3)",
            MultigridConfig {
                pre_sweeps: 1,
                post_sweeps: 1,
                red_over_relaxation: 1.3,
                ..f.clone()
            },
        ),
        (
            "V(1,2) w1.35 (V(1,1) w1.35)",
            MultigridConfig {
                pre_sweeps: 1,
                post_sweeps: 2,
                red_over_relaxation: 1.35,
                fmg_sweeps: Some((1, 1)),
                ..f.clone()
            },
        ),
        (
            "V(1,1) w1.3 (V(1,1), fin V(2,1))",
            MultigridConfig {
                pre_sweeps: 1,
                post_sweeps: 1,
                red_over_relaxation: 1.3,
                fmg_finest_sweeps: Some((2, 1)),
                ..f
            },
        ),
    ]
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    // Compare single-threaded codes: multigrid runs on one core.
    faer::set_global_parallelism(faer::Par::Seq);
    let sizes = grid_sizes(&args);
    let cg_cap = 4000;
    println!("Poisson benchmark (planar unit square, u = 0 on walls, from zero to 1e-8 relative residual)");
    println!(
        "times: thread CPU time, best of repeated runs [ms]; sweq = time / one red-black GS sweep of the fine grid"
    );
    println!("MG = V(2,2) cycles (the default), MG1 = V(1,1), PCG = CG preconditioned by one symmetric V(2,2)");
    println!("faer = sparse Cholesky, sequential: analyse + factor + solve (and the solve alone, factor reused)");
    println!();
    println!(
        "{:>6} {:>9} {:>8} | {:>8} {:>3} {:>6} {:>6} {:>5} | {:>8} {:>3} {:>6} {:>5} | {:>8} {:>3} {:>5} | {:>9} {:>5} {:>7} | {:>9} {:>8} {:>6} | {:>7}",
        "n", "cells", "sweep", "MG", "cyc", "factor", "last", "sweq", "MG1", "cyc", "factor", "sweq",
        "PCG", "it", "sweq", "CG", "it", "sweq", "faer", "solve", "sweq", "faer/MG"
    );
    println!(
        "{:>6} {:>9} {:>8} | {:>8} {:>3} {:>6} {:>6} {:>5} | {:>8} {:>3} {:>6} {:>5} | {:>8} {:>3} {:>5} | {:>9} {:>5} {:>7} | {:>9} {:>8} {:>6} | {:>7}",
        "", "", "ns/cell", "ms", "", "mean", "cycle", "", "ms", "", "mean", "", "ms", "", "", "ms", "", "", "ms", "ms", "", ""
    );
    let mut fmg_rows = Vec::new();
    let mut setup_rows = Vec::new();
    let mut jump_rows = Vec::new();
    let mut omega_rows = Vec::new();
    let mut mix_rows = Vec::new();
    for &n in &sizes {
        let UnitSquarePoisson { op, b, exact, .. } = unit_square_poisson(n);
        let cells = op.len();
        let budget = 1.0;

        // One fine-grid red-black sweep: (21 sweeps - 1 sweep) / 20, so the
        // copies in and out of the solver's padded arrays cancel.
        let mut mg = Multigrid::new(MultigridConfig::default());
        let mut x = vec![0.0; cells];
        mg.smooth(&op, &b, &mut x, 1).unwrap();
        let t1 = best_time(0.3, 3, || mg.smooth(&op, &b, &mut x, 1).unwrap());
        let t21 = best_time(0.5, 3, || mg.smooth(&op, &b, &mut x, 21).unwrap());
        let sweep = ((t21 - t1) / 20.0).max(1e-12);

        let (t_mg, s_mg) = time_solve(&mut mg, &op, &b, &opts(100), budget);
        let s_mg = s_mg.unwrap();
        let last_mg = last_ratio(&mg);
        // Hierarchy build (levels, coarse operators, transfer weights, coarsest
        // factorisation): paid again whenever the operator changes.
        let t_setup = best_time(budget, 2, || mg.setup(&op).unwrap());
        // In-place refresh for new coefficients on the same grid.
        let t_refresh = refresh_time(&mut mg, &op, budget);
        setup_rows.push((
            n,
            t_setup,
            t_setup / sweep,
            t_mg,
            t_refresh,
            t_refresh / sweep,
        ));
        let mut mg3 = Multigrid::new(MultigridConfig {
            pre_sweeps: 1,
            post_sweeps: 1,
            ..Default::default()
        });
        let (t_mg3, s_mg3) = time_solve(&mut mg3, &op, &b, &opts(100), budget);
        let s_mg3 = s_mg3.unwrap();
        let mut pcg = Cg::with_multigrid(MultigridConfig::default());
        let (t_pcg, s_pcg) = time_solve(&mut pcg, &op, &b, &opts(100), budget);
        let s_pcg = s_pcg.unwrap();
        let mut cg = Cg::plain();
        let (t_cg, s_cg) = time_solve(
            &mut cg,
            &op,
            &b,
            &opts(cg_cap),
            if n >= 512 { 0.0 } else { budget },
        );
        let (cg_its, cg_note) = match &s_cg {
            Ok(s) => (s.iterations.to_string(), ""),
            Err(_) => (format!(">{cg_cap}"), "*"),
        };
        // faer: analyse + factor + solve with a fresh solver each time, then solve-only.
        let mut xd = vec![0.0; cells];
        let t_faer = best_time(
            if n >= 512 { 0.0 } else { budget },
            if n >= 1024 { 1 } else { 2 },
            || {
                let mut d = Direct::new();
                d.solve(&op, &b, &mut xd, &opts(1)).unwrap();
            },
        );
        let mut d = Direct::new();
        d.solve(&op, &b, &mut xd, &opts(1)).unwrap();
        let t_faer_solve = best_time(0.3, 2, || {
            d.solve(&op, &b, &mut xd, &opts(1)).unwrap();
        });
        println!(
            "{:>6} {:>9} {:>8.2} | {:>8.2} {:>3} {:>6.3} {:>6.3} {:>5.1} | {:>8.2} {:>3} {:>6.3} {:>5.1} | {:>8.2} {:>3} {:>5.1} | {:>9.1} {:>5} {:>6.0}{} | {:>9.1} {:>8.2} {:>6.0} | {:>7.1}",
            format!("{n}^2"),
            cells,
            sweep / cells as f64 * 1e9,
            t_mg * 1e3,
            s_mg.iterations,
            s_mg.convergence_factor(),
            last_mg,
            t_mg / sweep,
            t_mg3 * 1e3,
            s_mg3.iterations,
            s_mg3.convergence_factor(),
            t_mg3 / sweep,
            t_pcg * 1e3,
            s_pcg.iterations,
            t_pcg / sweep,
            t_cg * 1e3,
            cg_its,
            t_cg / sweep,
            cg_note,
            t_faer * 1e3,
            t_faer_solve * 1e3,
            t_faer / sweep,
            t_faer / t_mg,
        );

        // Full multigrid: one pass from the coarsest grid.
        let mut fmg = Multigrid::new(MultigridConfig {
            cycle: Cycle::F,
            ..Default::default()
        });
        let mut xf = vec![0.0; cells];
        fmg.full_multigrid(&op, &b, &mut xf).unwrap();
        let t_fmg = best_time(budget, 2, || fmg.full_multigrid(&op, &b, &mut xf).unwrap());
        let e_disc = rel_diff(&xd, exact.as_slice());
        let e_fmg = rel_diff(&xf, exact.as_slice());
        let e_alg = rel_diff(&xf, &xd);
        let mut r = vec![0.0; cells];
        op.residual(&xf, &b, &mut r);
        // F-cycle solve to 1e-8: FMG, then V-cycles.
        let (t_fsolve, s_fsolve) = time_solve(&mut fmg, &op, &b, &opts(100), budget);
        let s_fsolve = s_fsolve.unwrap();
        // The same with the red cells over-relaxed (omega 1.3).
        let mut fmg_w = Multigrid::new(MultigridConfig {
            cycle: Cycle::F,
            red_over_relaxation: 1.3,
            ..Default::default()
        });
        let (t_fsolve_w, s_fsolve_w) = time_solve(&mut fmg_w, &op, &b, &opts(100), budget);
        let s_fsolve_w = s_fsolve_w.unwrap();
        let mut mg_w = Multigrid::new(MultigridConfig {
            red_over_relaxation: 1.3,
            ..Default::default()
        });
        let (t_mg_w, s_mg_w) = time_solve(&mut mg_w, &op, &b, &opts(100), budget);
        let s_mg_w = s_mg_w.unwrap();
        omega_rows.push((
            n,
            [
                (t_mg_w, s_mg_w.iterations, s_mg_w.convergence_factor()),
                (
                    t_fsolve_w,
                    s_fsolve_w.iterations,
                    s_fsolve_w.convergence_factor(),
                ),
            ],
            sweep,
            t_faer,
        ));
        // Cycle mixes (issue 9): the F-solve to 1e-8 and the FMG pass of
        // each, side by side in this run.
        let mut mix = Vec::new();
        for (name, config) in cycle_mixes() {
            let mut m = Multigrid::new(config.clone());
            let (t_solve, s) = time_solve(&mut m, &op, &b, &opts(100), budget / 2.0);
            let s = s.unwrap();
            let mut xm = vec![0.0; cells];
            let t_pass = best_time(budget / 2.0, 2, || {
                m.full_multigrid(&op, &b, &mut xm).unwrap()
            });
            let e_pass = rel_diff(&xm, &xd);
            // The cycles' own factor: the last cycle of V-cycles from zero.
            let mut v = Multigrid::new(MultigridConfig {
                cycle: Cycle::V,
                ..config
            });
            xm.iter_mut().for_each(|v| *v = 0.0);
            v.solve(&op, &b, &mut xm, &opts(100)).unwrap();
            mix.push(MixRow {
                name,
                t_solve,
                stats: s,
                t_pass,
                e_pass,
                v_last: last_ratio(&v),
            });
        }
        mix_rows.push((n, mix, sweep, t_faer, e_disc));
        fmg_rows.push((
            n,
            t_fmg,
            t_fmg / sweep,
            e_fmg,
            e_disc,
            e_alg,
            norm2(&r) / norm2(&b),
            t_fsolve,
            s_fsolve.iterations,
            t_fsolve / sweep,
            t_faer / t_fsolve,
        ));

        // Convergence factors: constant eps vs a 5:1 jump at a bed surface.
        let gc = Grid::uniform(Geometry::Planar, n, n, 1.0, 1.0, Boundaries::column()).unwrap();
        let column = ScalarBc {
            west: SideBc::zero_value(),
            east: SideBc::zero_value(),
            south: SideBc::zero_gradient(),
            north: SideBc::zero_gradient(),
        };
        let source = Field::from_fn_cells(&gc, |x, z| 1.0 + x - z * z);
        let mut row = vec![n as f64];
        for jump in [1.0, 5.0] {
            let opj = operator(&gc, |_, z| if z < 0.4 { jump } else { 1.0 }, column.clone());
            let bj = opj.rhs(&source).unwrap();
            for nu in [2, 1] {
                let mut m = Multigrid::new(MultigridConfig {
                    pre_sweeps: nu,
                    post_sweeps: nu,
                    ..Default::default()
                });
                let mut xj = vec![0.0; cells];
                let s = m.solve(&opj, &bj, &mut xj, &opts(100)).unwrap();
                row.push(s.convergence_factor());
                row.push(last_ratio(&m));
                row.push(s.iterations as f64);
            }
            let mut xj = vec![0.0; cells];
            let s = Cg::with_multigrid(MultigridConfig::default())
                .solve(&opj, &bj, &mut xj, &opts(100))
                .unwrap();
            row.push(s.convergence_factor());
            row.push(f64::NAN);
            row.push(s.iterations as f64);
        }
        jump_rows.push(row);
    }
    println!("(at 512^2 and 1024^2 CG and faer are timed once; * = CG stopped at {cg_cap} iterations without reaching 1e-8)");
    println!();
    println!("Full multigrid (one F-cycle pass from the coarsest grid, V(2,2) per level), error vs the manufactured solution");
    println!(
        "{:>6} | {:>8} {:>5} | {:>10} {:>10} {:>6} | {:>10} {:>10} | {:>9} {:>4} {:>5} | {:>7}",
        "n",
        "FMG ms",
        "sweq",
        "|e_FMG|",
        "|e_disc|",
        "ratio",
        "|u-u_h|",
        "resid",
        "F-solve",
        "it",
        "sweq",
        "faer/F"
    );
    for (n, t, sweq, e_fmg, e_disc, e_alg, res, t_fs, it_fs, sweq_fs, faer_ratio) in fmg_rows {
        println!(
            "{:>6} | {:>8.2} {:>5.1} | {:>10.3e} {:>10.3e} {:>6.3} | {:>10.2e} {:>10.2e} | {:>9.2} {:>4} {:>5.1} | {:>7.1}",
            format!("{n}^2"),
            t * 1e3,
            sweq,
            e_fmg,
            e_disc,
            e_fmg / e_disc,
            e_alg,
            res,
            t_fs * 1e3,
            it_fs,
            sweq_fs,
            faer_ratio
        );
    }
    println!("(|e| relative L2 errors: e_FMG of the FMG result, e_disc of the exact discrete solution (faer);");
    println!(" |u-u_h|: FMG vs the exact discrete solution; resid: relative algebraic residual after FMG;");
    println!(" F-solve: solve to 1e-8 starting with FMG, then V(2,2) cycles: ms, iterations, sweep equivalents;");
    println!(
        " faer/F: faer's analyse + factor + solve of the first table over the F-solve, same run)"
    );
    println!();
    println!("Red cells over-relaxed (MultigridConfig::red_over_relaxation = 1.3; black cells Gauss-Seidel), to 1e-8 from zero");
    println!(
        "{:>6} | {:>9} {:>3} {:>6} {:>5} {:>7} | {:>9} {:>3} {:>6} {:>5} {:>7}",
        "n",
        "V(2,2) ms",
        "cyc",
        "factor",
        "sweq",
        "faer/V",
        "F ms",
        "it",
        "factor",
        "sweq",
        "faer/F"
    );
    for (n, [(t_v, it_v, f_v), (t_f, it_f, f_f)], sweep, t_faer) in omega_rows {
        println!(
            "{:>6} | {:>9.2} {:>3} {:>6.3} {:>5.1} {:>7.1} | {:>9.2} {:>3} {:>6.3} {:>5.1} {:>7.1}",
            format!("{n}^2"),
            t_v * 1e3,
            it_v,
            f_v,
            t_v / sweep,
            t_faer / t_v,
            t_f * 1e3,
            it_f,
            f_f,
            t_f / sweep,
            t_faer / t_f
        );
    }
    println!("(faer/V, faer/F: faer's analyse + factor + solve of the first table over these solves, same run)");
    println!();
    println!(
        "Cycle mixes (issue 9): F-solve from zero to 1e-8 and one FMG pass of each configuration"
    );
    println!(
        "{:>6} | {:>33} | {:>8} {:>3} {:>8} {:>6} {:>6} {:>5} {:>7} | {:>7} {:>5} {:>9} {:>8}",
        "n",
        "cycles (FMG pass)",
        "F ms",
        "it",
        "resid",
        "mean",
        "V last",
        "sweq",
        "faer/F",
        "FMG ms",
        "sweq",
        "|u-u_h|",
        "/|e_disc|"
    );
    for (n, mix, sweep, t_faer, e_disc) in mix_rows {
        for r in mix {
            println!(
                "{:>6} | {:>33} | {:>8.2} {:>3} {:>8.1e} {:>6.3} {:>6.3} {:>5.1} {:>7.1} | {:>7.2} {:>5.1} {:>9.2e} {:>8.3}",
                format!("{n}^2"),
                r.name,
                r.t_solve * 1e3,
                r.stats.iterations,
                r.stats.relative_residual(),
                r.stats.convergence_factor(),
                r.v_last,
                r.t_solve / sweep,
                t_faer / r.t_solve,
                r.t_pass * 1e3,
                r.t_pass / sweep,
                r.e_pass,
                r.e_pass / e_disc
            );
        }
    }
    println!("(resid: final relative residual; mean: its mean factor per iteration, the FMG pass counting as one;");
    println!(" V last: last-cycle residual ratio of the same cycles as V-cycles from zero (the cycle's own factor);");
    println!(" |u-u_h|: the FMG pass's result vs the exact discrete solution (faer), relative, and over |e_disc|)");
    println!();
    println!("Multigrid setup: hierarchy build (new grid), and in-place refresh (new coefficients, same grid: what a coefficient change costs)");
    println!(
        "{:>6} | {:>9} {:>6} | {:>16} | {:>10} {:>6}",
        "n", "setup ms", "sweq", "setup + V solve", "refresh ms", "sweq"
    );
    for (n, t, sweq, t_mg, t_refresh, sweq_refresh) in setup_rows {
        println!(
            "{:>6} | {:>9.2} {:>6.1} | {:>13.2} ms | {:>10.3} {:>6.1}",
            format!("{n}^2"),
            t * 1e3,
            sweq,
            (t + t_mg) * 1e3,
            t_refresh * 1e3,
            sweq_refresh
        );
    }
    println!();
    println!("Convergence factor per V-cycle, constant eps vs 5:1 jump at z = 0.4 (walls u = 0, inlet/outlet zero gradient)");
    println!("mean = (r_final / r_0)^(1/cycles) to 1e-8; last = residual ratio of the last cycle (asymptotic)");
    println!(
        "{:>6} | {:>20} {:>20} {:>14} | {:>20} {:>20} {:>14}",
        "n",
        "const V(2,2)",
        "const V(1,1)",
        "const PCG",
        "5:1 jump V(2,2)",
        "5:1 jump V(1,1)",
        "5:1 jump PCG"
    );
    for row in jump_rows {
        let cell = |j: usize| {
            if row[j + 1].is_nan() {
                format!("{:.3} ({:>2})", row[j], row[j + 2] as usize)
            } else {
                format!(
                    "{:.3} / {:.3} ({:>2})",
                    row[j],
                    row[j + 1],
                    row[j + 2] as usize
                )
            }
        };
        println!(
            "{:>6} | {:>20} {:>20} {:>14} | {:>20} {:>20} {:>14}",
            format!("{}^2", row[0] as usize),
            cell(1),
            cell(4),
            cell(7),
            cell(10),
            cell(13),
            cell(16)
        );
    }
    println!("(entries: mean / last (cycles); PCG: mean reduction per iteration, each one symmetric V(2,2) cycle)");
}
