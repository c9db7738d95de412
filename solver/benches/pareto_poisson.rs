//! Time/error front of the Poisson solve (issue 9, item 5): every combination
//! of mesh, tolerance, cycle type and backend, timed and compared with the
//! exact (manufactured) solution in one run.
//!
//! Run with `cargo xtask bench pareto-poisson` (or `cargo bench -p solver
//! --bench pareto_poisson -- --out DIR`; `--quick` stops at 256^2). Writes
//! `DIR/pareto-poisson.csv` and `DIR/pareto-poisson.png` (DIR defaults to
//! `report/`; a relative DIR is taken from the workspace root).
//!
//! Problem: as benches/poisson.rs, `div grad u = f` on the unit square, `u = 0`
//! on the walls, `u = e^x sin(pi x) e^(z/2) sin(pi z)`. Error: relative L2
//! norm of `u_h - u` over the cells. Time: thread CPU time of the solve from
//! zero (hierarchy / factorisation built beforehand, as when the operator is
//! kept between solves), best of repetitions. A point is on the front when no
//! other point has both a smaller time and a smaller error. The CSV marks
//! - `default`: the electrostatics unit's default (`Backend::MultigridFmg`,
//!   [`MultigridConfig::f_solve`]: an FMG pass of V(1,1) cycles on the
//!   defect, then V(1,2) cycles with the red cells over-relaxed by 1.35, to
//!   rel_tol 1e-6, "MG F+V(1,2) w1.35"); `previous-default`: the F-solve
//!   with V(2,2) cycles to 1e-6 (the default until 2026-12-18);
//!   `former-default`: V(2,2) to 1e-10 (until 2026-12-17);
//! - `converged`: the fastest point whose algebraic error (its distance to
//!   the discrete solution, faer's) is at most 1 % of the discretisation
//!   error: an algebraically converged solve, whose error is the
//!   discretisation's whatever the problem (the electrostatics default is
//!   chosen among these);
//! - `recommended`: the fastest point on the front whose error is at most
//!   1.01 times the discretisation error (it may lie below it: on this smooth
//!   problem the algebraic error of one FMG pass partly cancels the
//!   discretisation error, which a default should not rely on).
//!
//! Then a warm-started series (what the electrostatics unit does in a coupled
//! run): 20 solves, each from the previous solution, of a source that moves
//! by 2 % of the domain per solve; per backend the mean time per solve and
//! the largest algebraic error (against the direct solve of each step)
//! relative to the discretisation error.

mod common;

use common::{best_time, rel_diff, unit_square_poisson, UnitSquarePoisson};
use solver::linear::cg::Cg;
use solver::linear::direct::Direct;
use solver::linear::multigrid::{Cycle, Multigrid, MultigridConfig};
use solver::linear::{LinearSolver, SolveOptions};
use solver::Field;
use std::fmt::Write as _;
use std::path::PathBuf;

struct Point {
    n: usize,
    method: String,
    tolerance: f64,
    time: f64,
    error: f64,
    /// Relative L2 distance to the discrete solution (faer's).
    algebraic: f64,
    iterations: usize,
    front: bool,
    /// Marks joined by `+` (see the module doc).
    mark: String,
}

/// Adds `mark` to a point's marks.
fn add_mark(marks: &mut String, mark: &str) {
    if !marks.is_empty() {
        marks.push('+');
    }
    marks.push_str(mark);
}

/// Solves of the warm-started series (module doc).
const WARM_STEPS: usize = 20;

/// The warm-started series of the module doc on `n x n` cells: per solver,
/// the mean time per solve [s] and the largest relative algebraic error
/// `||x - x_direct|| / ||x_direct||` over the series.
fn warm_series(n: usize, e_disc: f64) {
    let UnitSquarePoisson { grid: g, op, .. } = unit_square_poisson(n);
    // A Gaussian charge that rises by 2 % of the domain per solve.
    let rhs = |step: usize| {
        let z0 = 0.3 + 0.02 * step as f64;
        let f = Field::from_fn_cells(&g, |x, z| {
            (-((x - 0.45).powi(2) + (z - z0).powi(2)) / (2.0 * 0.1f64.powi(2))).exp()
        });
        op.rhs(&f).unwrap()
    };
    let rhs: Vec<Vec<f64>> = (0..=WARM_STEPS).map(rhs).collect();
    let mut direct = Direct::new();
    let exact: Vec<Vec<f64>> = rhs
        .iter()
        .map(|b| {
            let mut x = vec![0.0; op.len()];
            direct
                .solve(&op, b, &mut x, &SolveOptions::default())
                .unwrap();
            x
        })
        .collect();
    let fmg = |tol| {
        (
            MultigridConfig {
                cycle: Cycle::F,
                ..Default::default()
            },
            tol,
        )
    };
    let cases = [
        (
            "MG V(2,2) 1e-10 (former default)",
            (MultigridConfig::default(), 1e-10),
        ),
        ("MG F+V(2,2) 1e-6 (former default)", fmg(1e-6)),
        (
            "MG F+V(1,2) w1.35 1e-6 (default)",
            (MultigridConfig::f_solve(), 1e-6),
        ),
        ("MG F+V(1,2) w1.35 1e-4", (MultigridConfig::f_solve(), 1e-4)),
        ("MG F+V(2,2) 1e-4", fmg(1e-4)),
        ("MG F+V(2,2) 1e-2", fmg(1e-2)),
    ];
    for (name, (config, tol)) in cases {
        let o = SolveOptions {
            rel_tol: tol,
            abs_tol: 0.0,
            max_iterations: 100,
        };
        let mut mg = Multigrid::new(config);
        let mut x = vec![0.0; op.len()];
        mg.solve(&op, &rhs[0], &mut x, &o).unwrap();
        let (mut time, mut cycles, mut worst) = (0.0, 0, 0.0f64);
        for step in 1..=WARM_STEPS {
            let t = common::thread_seconds();
            let s = mg.solve(&op, &rhs[step], &mut x, &o).unwrap();
            time += common::thread_seconds() - t;
            cycles += s.iterations;
            worst = worst.max(rel_diff(&x, &exact[step]));
        }
        println!(
            "{n:>5}^2  {name:<34} {:>9.3} ms/solve {:>5.2} cycles/solve  algebraic error {:.2e} ({:.1e} of the discretisation error {:.2e})",
            time / WARM_STEPS as f64 * 1e3,
            cycles as f64 / WARM_STEPS as f64,
            worst,
            worst / e_disc,
            e_disc
        );
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let quick = args.iter().any(|a| a == "--quick");
    // `cargo bench` runs this in the package's folder: a relative --out is
    // taken from the workspace root, where the command is typed.
    let workspace = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let out = args
        .iter()
        .position(|a| a == "--out")
        .and_then(|i| args.get(i + 1))
        .map(|d| workspace.join(d))
        .unwrap_or_else(|| workspace.join("report"));
    faer::set_global_parallelism(faer::Par::Seq);
    let sizes: Vec<usize> = if quick {
        vec![32, 64, 128, 256]
    } else {
        vec![32, 64, 128, 256, 512]
    };
    let tolerances = [1e-2, 1e-4, 1e-6, 1e-8, 1e-10];
    let mut points = Vec::new();
    let mut disc_error = Vec::new();
    for &n in &sizes {
        let UnitSquarePoisson { op, b, exact, .. } = unit_square_poisson(n);
        let error = |x: &[f64]| rel_diff(x, exact.as_slice());
        // The discrete solution (faer, exact to rounding) and the algebraic
        // error of an iterate against it.
        let mut xd = vec![0.0; op.len()];
        Direct::new()
            .solve(&op, &b, &mut xd, &SolveOptions::default())
            .unwrap();
        let discrete = xd.clone();
        let algebraic = |x: &[f64]| rel_diff(x, &discrete);
        let budget = 0.3;
        let mut run = |name: &str, tol: f64, solver: &mut dyn LinearSolver, cap: usize| {
            let o = SolveOptions {
                rel_tol: tol,
                abs_tol: 0.0,
                max_iterations: cap,
            };
            let mut x = vec![0.0; op.len()];
            let Ok(s) = solver.solve(&op, &b, &mut x, &o) else {
                return;
            };
            let t = best_time(budget, 2, || {
                x.iter_mut().for_each(|v| *v = 0.0);
                solver.solve(&op, &b, &mut x, &o).unwrap();
            });
            points.push(Point {
                n,
                method: name.into(),
                tolerance: tol,
                time: t,
                error: error(&x),
                algebraic: algebraic(&x),
                iterations: s.iterations,
                front: false,
                mark: String::new(),
            });
        };
        for &tol in &tolerances {
            let v22 = MultigridConfig::default();
            let v11 = MultigridConfig {
                pre_sweeps: 1,
                post_sweeps: 1,
                ..Default::default()
            };
            let fmg = MultigridConfig {
                cycle: Cycle::F,
                ..Default::default()
            };
            run("MG V(2,2)", tol, &mut Multigrid::new(v22.clone()), 100);
            run("MG V(1,1)", tol, &mut Multigrid::new(v11.clone()), 100);
            run("MG F+V(2,2)", tol, &mut Multigrid::new(fmg), 100);
            run(
                "MG F+V(1,2) w1.35",
                tol,
                &mut Multigrid::new(MultigridConfig::f_solve()),
                100,
            );
            run("MG-PCG V(2,2)", tol, &mut Cg::with_multigrid(v22), 100);
            run("MG-PCG V(1,1)", tol, &mut Cg::with_multigrid(v11), 100);
            if n <= 128 {
                run("CG", tol, &mut Cg::plain(), 20_000);
            }
        }
        // One FMG pass (no tolerance; of V(2,2) cycles and of the default's
        // V(1,1) w1.35) and the direct solve (exact to rounding).
        for (method, config) in [
            ("FMG pass", MultigridConfig::default()),
            ("FMG pass V(1,1) w1.35", MultigridConfig::f_solve()),
        ] {
            let mut mg = Multigrid::new(config);
            let mut x = vec![0.0; op.len()];
            mg.full_multigrid(&op, &b, &mut x).unwrap();
            let t = best_time(budget, 2, || mg.full_multigrid(&op, &b, &mut x).unwrap());
            points.push(Point {
                n,
                method: method.into(),
                tolerance: f64::NAN,
                time: t,
                error: error(&x),
                algebraic: algebraic(&x),
                iterations: 1,
                front: false,
                mark: String::new(),
            });
        }
        let t = best_time(budget, 2, || {
            let mut fresh = Direct::new();
            fresh
                .solve(&op, &b, &mut xd, &SolveOptions::default())
                .unwrap();
        });
        let e = error(&xd);
        disc_error.push((n, e));
        points.push(Point {
            n,
            method: "faer (factor + solve)".into(),
            tolerance: 0.0,
            time: t,
            error: e,
            algebraic: algebraic(&xd),
            iterations: 1,
            front: false,
            mark: String::new(),
        });
        eprintln!("{n}^2 done");
    }
    // The front and the marks.
    for i in 0..points.len() {
        let (t, e) = (points[i].time, points[i].error);
        points[i].front = !points
            .iter()
            .any(|q| (q.time < t && q.error <= e) || (q.time <= t && q.error < e));
    }
    for p in points.iter_mut() {
        if p.method == "MG V(2,2)" && p.tolerance == 1e-10 {
            add_mark(&mut p.mark, "former-default");
        }
        if p.method == "MG F+V(2,2)" && p.tolerance == 1e-6 {
            add_mark(&mut p.mark, "previous-default");
        }
        if p.method == "MG F+V(1,2) w1.35" && p.tolerance == 1e-6 {
            add_mark(&mut p.mark, "default");
        }
    }
    for &(n, e_disc) in &disc_error {
        let converged = points
            .iter()
            .enumerate()
            .filter(|(_, p)| p.n == n && p.algebraic <= 0.01 * e_disc)
            .min_by(|a, b| a.1.time.total_cmp(&b.1.time))
            .map(|(i, _)| i);
        if let Some(i) = converged {
            add_mark(&mut points[i].mark, "converged");
        }
    }
    for &(n, e_disc) in &disc_error {
        let best = points
            .iter()
            .enumerate()
            .filter(|(_, p)| p.n == n && p.front && p.error <= 1.01 * e_disc)
            .min_by(|a, b| a.1.time.total_cmp(&b.1.time))
            .map(|(i, _)| i);
        if let Some(i) = best {
            add_mark(&mut points[i].mark, "recommended");
        }
    }
    std::fs::create_dir_all(&out).unwrap();
    let mut csv = String::from(
        "n,cells,method,rel_tol,time_ms,error_l2,algebraic_error_l2,iterations,on_front,mark\n",
    );
    for p in &points {
        writeln!(
            csv,
            "{},{},\"{}\",{},{:.6},{:.6e},{:.3e},{},{},{}",
            p.n,
            p.n * p.n,
            p.method,
            p.tolerance,
            p.time * 1e3,
            p.error,
            p.algebraic,
            p.iterations,
            p.front,
            p.mark
        )
        .unwrap();
    }
    let csv_path = out.join("pareto-poisson.csv");
    std::fs::write(&csv_path, &csv).unwrap();
    // PNG: every point by method, the front as a line, the marks as series.
    let mut series = Vec::new();
    let mut methods: Vec<&str> = points.iter().map(|p| p.method.as_str()).collect();
    methods.dedup();
    methods.sort();
    methods.dedup();
    for m in methods {
        let pts: Vec<&Point> = points.iter().filter(|p| p.method == m).collect();
        series.push(viz::Series {
            label: m.into(),
            x: pts.iter().map(|p| p.time * 1e3).collect(),
            y: pts.iter().map(|p| p.error).collect(),
            y_err: None,
            style: viz::SeriesStyle::Points,
        });
    }
    let mut front: Vec<&Point> = points.iter().filter(|p| p.front).collect();
    front.sort_by(|a, b| a.time.total_cmp(&b.time));
    series.push(viz::Series {
        label: "front".into(),
        x: front.iter().map(|p| p.time * 1e3).collect(),
        y: front.iter().map(|p| p.error).collect(),
        y_err: None,
        style: viz::SeriesStyle::Line,
    });
    for (label, mark) in [
        ("former default (V(2,2), 1e-10)", "former-default"),
        ("previous default (FMG + V(2,2), 1e-6)", "previous-default"),
        ("default (FMG V(1,1) + V(1,2) w1.35, 1e-6)", "default"),
        ("fastest converged per mesh", "converged"),
        ("recommended per mesh", "recommended"),
    ] {
        let pts: Vec<&Point> = points
            .iter()
            .filter(|p| p.mark.split('+').any(|m| m == mark))
            .collect();
        if !pts.is_empty() {
            series.push(viz::Series {
                label: label.into(),
                x: pts.iter().map(|p| p.time * 1e3).collect(),
                y: pts.iter().map(|p| p.error).collect(),
                y_err: None,
                style: viz::SeriesStyle::LineAndPoints,
            });
        }
    }
    let png_path = out.join("pareto-poisson.png");
    viz::write_xy_png(
        &png_path,
        &viz::XyPlot {
            title: "Poisson solve: time vs error against the manufactured solution".into(),
            x_label: "solve time [ms] (thread CPU)".into(),
            y_label: "relative L2 error".into(),
            series,
            log_x: true,
            log_y: true,
        },
    )
    .unwrap();
    println!("{csv}");
    println!("wrote {} and {}", csv_path.display(), png_path.display());
    println!("\nwarm-started series ({WARM_STEPS} solves, each from the last solution, a Gaussian charge rising 2 % of the domain per solve):");
    for &(n, e_disc) in &disc_error {
        if n >= 64 {
            warm_series(n, e_disc);
        }
    }
}
