//! Pressure-correction benchmark (issue 9, items 2 to 4): multigrid on
//! bubbling-bed coefficient fields, its in-place refresh after a coefficient
//! change, and the warm-started 1e-2 reduction solve of every outer iteration.
//!
//! Run with `cargo xtask bench pressure` (or `cargo bench -p solver --bench
//! pressure_correction`; `-- --quick` stops the square grids at 256^2,
//! `-- --sizes 64,1024` picks them). Times are thread CPU time, best of
//! repetitions; "sweq" = time / one red-black Gauss-Seidel sweep of the fine
//! grid, measured here for each grid (as in the Poisson bench).
//!
//! Operators: [`solver::linear::bubbling_bed`] (seed 9: dense bed at
//! alpha_s 0.6, bubbles of 1-2 cm at 0.05 covering 20% of the bed, gas
//! freeboard; face coefficients with the given bubble/bed contrast), zero
//! gradient on all sides but the top (p' = 0, the outlet). Grids: square
//! 0.25 m planar boxes (bed 0.18 m) from 64^2 up; the 0.12 x 0.5 m column
//! (bed 0.3 m) at 40 x 167 and 80 x 334, planar and r-z with the axis
//! (radius 0.06 m); the column with x cells stretched 1.1x from a 0.3 mm wall
//! cell (aspect ratio dz/dx = 10 at the wall), planar and r-z (small cells
//! at the outer wall), and its refinements 78x334 and 156x668 (stretched
//! 1.1^(1/2) and 1.1^(1/4), the same wall aspect ratio); square 0.25 m boxes
//! with x cells stretched from an aspect-ratio-10 wall cell, one per size.
//!
//! Columns: V(2,2) cycles from zero to 1e-8 (mean and last factor, or "div"
//! when the residual grows); standalone Galerkin W(2,2) cycles from zero
//! (`G W(2,2)`: cycles, mean factor); MG-PCG (CG with one symmetric V(2,2)) to 1e-8,
//! with red-black point and with alternating line relaxation (`PCG lines`),
//! and with one W(2,2) cycle of the Galerkin hierarchy (`PCG Galerkin W`,
//! [`MultigridConfig::galerkin`], the `GalerkinCg` backend); hierarchy
//! build and in-place refresh (re-discretised, then Galerkin: `G bld`,
//! `G refr`); warm 1e-2: the bubbles rise 2 mm
//! (the next outer iteration), the operator is updated with
//! `set_face_coefficients`, and the solve starts from the previous solution
//! and stops at 1e-2 of its initial residual (`solve_reduction`): MG-PCG
//! (points, lines, Galerkin W(2,2), Galerkin V(2,2) and V(1,1): `PCG-G V22`,
//! `PCG-G V11`) and V(2,2), each including its refresh. faer: sparse Cholesky refactorised for
//! the new coefficients (symbolic analysis kept) and solved, single-threaded.
//! A last table splits the `PCG-G V22` warm solve into its parts: the
//! coefficient update, the refresh, one preconditioner cycle and one operator
//! application (each timed alone), and the rest of CG.
//!
//! `-- --diagnosis` prints only a table that takes the standalone V(2,2)
//! apart on the 40 x 167 column (two- and three-grid cycles, the coarse-grid
//! correction alone, all sides Dirichlet): why it diverges there.
//!
//! `-- --cfd [--cfd-mesh 40x167] [--cfd-times 1,2,3]` prints only a table on
//! the CFD's own operators: scene A's bed run with the two-fluid model
//! ([`solver::two_fluid::samples`]) and its pressure-correction system taken
//! at the given times: the largest transmissibility ratio within a cell,
//! V(2,2), MG-PCG (the CFD's backend) and Galerkin PCG from zero to 1e-8,
//! the CFD's own solve (p' from zero to 1e-2, the refresh included), and
//! faer's refactorisation and solve; then the CFD's solve by other
//! preconditioner cycles (V(2,2), V(1,1), each with red over-relaxation
//! 1.3 too): CG iterations and sweq with and without the refresh.

// Shared with benches/cfd.rs and the examples; not every helper is used here.
#[allow(dead_code)]
#[path = "../examples/support/args.rs"]
mod args;
mod common;
use args::{fail, Args};

use common::{best_time, grid_sizes, opts, refresh_time, thread_seconds};
use solver::linear::bubbling_bed::{self, mass_imbalance, BubblingBed};
use solver::linear::cg::Cg;
use solver::linear::cycles_then_cg::CyclesThenCg;
use solver::linear::direct::Direct;
use solver::linear::multigrid::{Multigrid, MultigridConfig, Smoother};
use solver::linear::LinearSolver;
use solver::operators::DiffusionOperator;
use solver::two_fluid::samples::scene_a_pressure_samples;
use solver::{Boundaries, Geometry, Grid};

struct Case {
    name: String,
    grid: Grid,
    bed_height: f64,
}

fn cases(sizes: &[usize]) -> Vec<Case> {
    let mut out = Vec::new();
    for &n in sizes {
        out.push(Case {
            name: format!("square {n}^2"),
            grid: Grid::uniform(Geometry::Planar, n, n, 0.25, 0.25, Boundaries::column()).unwrap(),
            bed_height: 0.18,
        });
    }
    for (nx, nz) in [(40, 167), (80, 334)] {
        out.push(Case {
            name: format!("column {nx}x{nz}"),
            grid: Grid::uniform(Geometry::Planar, nx, nz, 0.12, 0.5, Boundaries::column()).unwrap(),
            bed_height: 0.3,
        });
        out.push(Case {
            name: format!("r-z {nx}x{nz}"),
            grid: Grid::uniform(
                Geometry::Axisymmetric,
                nx,
                nz,
                0.06,
                0.5,
                Boundaries::axisymmetric_column(),
            )
            .unwrap(),
            bed_height: 0.3,
        });
    }
    for m in [1, 2, 4] {
        for rz in [false, true] {
            if rz && m == 4 {
                continue;
            }
            out.push(Case {
                name: format!(
                    "stretched {}AR10 {}x{}",
                    if rz { "r-z " } else { "" },
                    39 * m,
                    167 * m
                ),
                grid: stretched_column(m, rz),
                bed_height: 0.3,
            });
        }
    }
    for &n in sizes {
        out.push(Case {
            name: format!("stretched AR10 {n}^2"),
            grid: Grid::from_faces(
                Geometry::Planar,
                Grid::stretched_faces(n, 0.25, ratio_for_wall_aspect(n, 10.0)).unwrap(),
                Grid::stretched_faces(n, 0.25, 1.0).unwrap(),
                Boundaries::column(),
            )
            .unwrap(),
            bed_height: 0.18,
        });
    }
    out
}

/// [`solver::linear::bubbling_bed::stretched_column`] (valid `m`).
fn stretched_column(m: usize, rz: bool) -> Grid {
    bubbling_bed::stretched_column(m, rz).expect("a valid refinement")
}

/// The growth ratio of `n` geometric cells whose first one is `1 / aspect`
/// of the mean width (a square n^2 box whose wall cells have dz/dx = aspect).
fn ratio_for_wall_aspect(n: usize, aspect: f64) -> f64 {
    let (mut lo, mut hi) = (1.0f64, 2.0f64);
    for _ in 0..100 {
        let r = 0.5 * (lo + hi);
        // First width / mean width = n (r - 1) / (r^n - 1), falling in r.
        if n as f64 * (r - 1.0) / (r.powi(n as i32) - 1.0) > 1.0 / aspect {
            lo = r;
        } else {
            hi = r;
        }
    }
    0.5 * (lo + hi)
}

/// The Galerkin hierarchy with one V(nu, nu) cycle as the CG preconditioner.
fn galerkin_v(nu: usize) -> MultigridConfig {
    MultigridConfig {
        pre_sweeps: nu,
        post_sweeps: nu,
        cycle_index: 1,
        ..MultigridConfig::galerkin()
    }
}

/// Mean and last-cycle factor of the last multigrid solve; None if it diverged.
fn factors(mg: &Multigrid) -> Option<(f64, f64)> {
    let h = mg.residual_history();
    let n = h.len();
    if n < 2 || !h[n - 1].is_finite() || h[n - 1] > h[0] {
        return None;
    }
    Some((
        (h[n - 1] / h[0]).powf(1.0 / (n - 1) as f64),
        h[n - 1] / h[n - 2],
    ))
}

/// Mean residual factor per cycle of the last multigrid solve, up to the
/// cycle where the residual fell below 1e-6 of the start (at contrast 1e6
/// rounding stalls the residual near 1e-8 of the right-hand side); the
/// factor is above 1 where it diverged.
fn mean_factor(mg: &Multigrid) -> f64 {
    let h = mg.residual_history();
    let n = h
        .iter()
        .position(|v| *v < 1e-6 * h[0])
        .unwrap_or(h.len() - 1);
    (h[n] / h[0]).powf(1.0 / n.max(1) as f64)
}

/// Why the standalone V(2,2) of the re-discretised hierarchy diverges on
/// bubbling beds: the 40 x 167 column at contrasts 1e2 to 1e6, the cycle
/// taken apart. A two-grid cycle solves the first coarse level exactly
/// (`coarsest_cells` above its size), so what is left is the coarse-grid
/// correction itself (V(0,0): no smoothing) and the smoother with it;
/// three grids add one inexact level. The same for the Galerkin hierarchy,
/// whose coarse-grid correction is an energy projection.
fn standalone_diagnosis() {
    use solver::operators::{harmonic_face_coefficients, ScalarBc, SideBc};
    let g = Grid::uniform(Geometry::Planar, 40, 167, 0.12, 0.5, Boundaries::column()).unwrap();
    let two = g.n_cells() / 4 + 100;
    let three = g.n_cells() / 16 + 50;
    let o = solver::linear::SolveOptions {
        rel_tol: 1e-11,
        abs_tol: 0.0,
        max_iterations: 30,
    };
    let rd = MultigridConfig::default();
    let ga = MultigridConfig::galerkin();
    let configs = [
        (
            "2-grid V(0,0)",
            MultigridConfig {
                coarsest_cells: two,
                pre_sweeps: 0,
                post_sweeps: 0,
                ..rd.clone()
            },
        ),
        (
            "2-grid V(2,2)",
            MultigridConfig {
                coarsest_cells: two,
                ..rd.clone()
            },
        ),
        (
            "2-grid V(8,8)",
            MultigridConfig {
                coarsest_cells: two,
                pre_sweeps: 8,
                post_sweeps: 8,
                ..rd.clone()
            },
        ),
        (
            "3-grid V(2,2)",
            MultigridConfig {
                coarsest_cells: three,
                ..rd.clone()
            },
        ),
        ("V(2,2)", rd.clone()),
        (
            "G 2-grid V(0,0)",
            MultigridConfig {
                coarsest_cells: two,
                pre_sweeps: 0,
                post_sweeps: 0,
                ..ga.clone()
            },
        ),
        (
            "G 3-grid V(2,2)",
            MultigridConfig {
                coarsest_cells: three,
                cycle_index: 1,
                ..ga.clone()
            },
        ),
        ("G W(2,2)", ga.clone()),
    ];
    println!("Why the standalone V(2,2) diverges: column 40x167, mean residual factor per cycle (to 1e-6 or 30 cycles; > 1: diverges)");
    println!("re-discretised hierarchy (RD) and Galerkin (G); 2-grid = first coarse level solved exactly; V(0,0) = the coarse-grid correction alone");
    print!("{:>30}", "contrast / boundaries");
    for (name, _) in &configs {
        print!(" {name:>15}");
    }
    println!();
    for dirichlet_all in [false, true] {
        for contrast in [1e2, 1e4, 1e6] {
            let bed = BubblingBed {
                contrast,
                ..Default::default()
            };
            let op = if dirichlet_all {
                let (kx, kz) = harmonic_face_coefficients(&g, &bed.cell_coefficients(&g)).unwrap();
                DiffusionOperator::assemble(&g, kx, kz, ScalarBc::all(SideBc::zero_value()))
                    .unwrap()
            } else {
                bed.operator(&g).unwrap()
            };
            let b = mass_imbalance(&g, 1);
            print!(
                "{:>30}",
                format!(
                    "{contrast:.0e} {}",
                    if dirichlet_all {
                        "all Dirichlet"
                    } else {
                        "outlet only"
                    }
                )
            );
            for (_, config) in &configs {
                let mut mg = Multigrid::new(config.clone());
                let mut x = vec![0.0; op.len()];
                let _ = mg.solve(&op, &b, &mut x, &o);
                print!(" {:>15.3}", mean_factor(&mg));
            }
            println!();
        }
    }
    println!();
}

/// `--cfd`: the table on the two-fluid model's own pressure corrections.
fn cfd_operators() {
    faer::set_global_parallelism(faer::Par::Seq);
    let args = Args::from_env();
    let mesh = args.text("--cfd-mesh").unwrap_or_else(|| "40x167".into());
    let (nx, nz) = match args.meshes("--cfd-mesh", "40x167")[..] {
        [one] => one,
        _ => fail("--cfd-mesh: one mesh NXxNZ"),
    };
    // Positive and increasing: checked by scene_a_pressure_samples.
    let times: Vec<f64> = args
        .list("--cfd-times", "1,2,3")
        .iter()
        .map(|t| {
            t.parse::<f64>()
                .unwrap_or_else(|_| fail(&format!("--cfd-times: '{t}' is not a time [s]")))
        })
        .collect();
    println!(
        "The CFD's own pressure corrections: scene A's bed, {mesh}, +-1 % noise, default closures"
    );
    println!("(run with the two-fluid model to each time; the system of that step's last outer iteration)");
    let samples = match scene_a_pressure_samples(nx, nz, &times) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("the scene A run failed: {e}");
            std::process::exit(1);
        }
    };
    println!(
        "{:>7} {:>9} {:>8} | {:>13} | {:>17} | {:>17} | {:>7} {:>7} | {:>11} | {:>7}",
        "t [s]",
        "contrast",
        "sweep",
        "V(2,2)",
        "MG-PCG to 1e-8",
        "G-PCG to 1e-8",
        "refresh",
        "G refr",
        "CFD: 1e-2",
        "faer"
    );
    println!(
        "{:>7} {:>9} {:>8} | {:>13} | {:>17} | {:>17} | {:>7} {:>7} | {:>11} | {:>7}",
        "",
        "in a cell",
        "ns/cell",
        "cyc  mean",
        "it  mean   sweq",
        "it  mean   sweq",
        "sweq",
        "sweq",
        "it   sweq",
        "sweq"
    );
    for s in &samples {
        let (op, b) = (&s.operator, s.rhs.as_slice());
        let cells = op.len();
        let mut mg = Multigrid::new(MultigridConfig::default());
        let sweep = sweep_time(op, b);
        let mut x = vec![0.0; cells];
        let v_cell = match mg.solve(op, b, &mut x, &opts(100)) {
            Ok(st) => format!("{:>4} {:>8.3}", st.iterations, st.convergence_factor()),
            Err(_) => format!("{:>13}", "fail"),
        };
        let pcg_row = |config: MultigridConfig| {
            let mut pcg = Cg::with_multigrid(config);
            let mut x = vec![0.0; cells];
            match pcg.solve(op, b, &mut x, &opts(200)) {
                Ok(st) => {
                    let t = best_time(0.3, 2, || {
                        x.iter_mut().for_each(|v| *v = 0.0);
                        pcg.solve(op, b, &mut x, &opts(200)).unwrap();
                    });
                    format!(
                        "{:>3} {:>6.3} {:>6.1}",
                        st.iterations,
                        st.convergence_factor(),
                        t / sweep
                    )
                }
                Err(_) => format!("{:>17}", "fail"),
            }
        };
        let (pcg_cell, gal_cell) = (
            pcg_row(MultigridConfig::default()),
            pcg_row(MultigridConfig::galerkin()),
        );
        let t_refresh = refresh_time(&mut mg, op, 0.3);
        let mut mg_g = Multigrid::new(MultigridConfig::galerkin());
        let t_refresh_g = refresh_time(&mut mg_g, op, 0.3);
        // The CFD's solve: a new revision of the operator (refresh
        // included), p' from zero to 1e-2 of ||b||.
        let cfd = cfd_solve(
            op,
            b,
            Box::new(Cg::with_multigrid(MultigridConfig::default())),
        );
        let (its, t_cfd) = (cfd.iterations, cfd.with_refresh);
        let mut direct = Direct::new();
        let mut xd = vec![0.0; cells];
        direct.solve(op, b, &mut xd, &opts(1)).unwrap();
        // Refactorised every solve: two operators alternate (faer keeps a
        // factorisation while the values stay the same).
        let mut op_d = op.clone();
        let scaled = |f: &[f64]| f.iter().map(|v| v * (1.0 + 1e-9)).collect::<Vec<f64>>();
        op_d.set_face_coefficients(
            &scaled(op.coeff_x().as_slice()),
            &scaled(op.coeff_z().as_slice()),
        )
        .unwrap();
        let t_faer = best_time(0.3, 2, || {
            direct.solve(&op_d, b, &mut xd, &opts(1)).unwrap();
            direct.solve(op, b, &mut xd, &opts(1)).unwrap();
        }) / 2.0;
        println!(
            "{:>7.2} {:>9.1e} {:>8.2} | {v_cell} | {pcg_cell} | {gal_cell} | {:>7.1} {:>7.1} | {:>3} {:>6.1} | {:>7.1}",
            s.time,
            s.cell_contrast(),
            sweep / cells as f64 * 1e9,
            t_refresh / sweep,
            t_refresh_g / sweep,
            its.map_or("fail".to_string(), |i| i.to_string()),
            t_cfd / sweep,
            t_faer / sweep,
        );
    }
    cfd_preconditioners(&samples);
}

/// The CFD's 1e-2 solve (p' from zero to 1e-2 of ||b||) with other
/// preconditioner cycles: CG iterations, and the cost in sweq with the
/// refresh of a new operator revision included and without it (the same
/// hierarchy, solved again).
fn cfd_preconditioners(samples: &[solver::two_fluid::samples::PressureSample]) {
    let variants: Vec<(&str, MultigridConfig)> = vec![
        ("V(2,2)", MultigridConfig::default()),
        (
            "V(1,1)",
            MultigridConfig {
                pre_sweeps: 1,
                post_sweeps: 1,
                ..MultigridConfig::default()
            },
        ),
        (
            "V(1,1) w1.3",
            MultigridConfig {
                pre_sweeps: 1,
                post_sweeps: 1,
                red_over_relaxation: 1.3,
                ..MultigridConfig::default()
            },
        ),
        (
            "V(2,2) w1.3",
            MultigridConfig {
                red_over_relaxation: 1.3,
                ..MultigridConfig::default()
            },
        ),
    ];
    cfd_table(
        "The CFD's 1e-2 solve by preconditioner: CG iterations, sweq with the refresh / without it",
        samples,
        &variants,
        |config| Box::new(Cg::with_multigrid(config)),
    );
    cfd_standalone(samples);
}

/// The CFD's 1e-2 solve by standalone multigrid cycles (no CG): cycles,
/// and sweq with the refresh / without it.
fn cfd_standalone(samples: &[solver::two_fluid::samples::PressureSample]) {
    let mix = |pre, post, omega| MultigridConfig {
        pre_sweeps: pre,
        post_sweeps: post,
        red_over_relaxation: omega,
        ..MultigridConfig::default()
    };
    let variants: Vec<(&str, MultigridConfig)> = vec![
        ("V(2,2)", MultigridConfig::default()),
        ("V(1,1)", mix(1, 1, 1.0)),
        ("V(1,1) w1.3", mix(1, 1, 1.3)),
        ("V(1,2) w1.35", mix(1, 2, 1.35)),
        ("V(2,1) w1.3", mix(2, 1, 1.3)),
    ];
    cfd_table(
        "The CFD's 1e-2 solve by standalone multigrid: cycles, sweq with the refresh / without it",
        samples,
        &variants,
        |config| Box::new(Multigrid::new(config)),
    );
    cfd_default_backends(samples);
}

/// The CFD's own solve, to its default `outer.pressure_tolerance` 1e-1:
/// MG-PCG (its backend until 2026-12-18) against the standalone V(2,2)
/// cycles with the CG fallback (its backend since), side by side.
fn cfd_default_backends(samples: &[solver::two_fluid::samples::PressureSample]) {
    let v22 = [("V(2,2)", MultigridConfig::default())];
    for (title, hybrid) in [
        ("MG-PCG", false),
        ("standalone cycles, CG where they miss (the default)", true),
    ] {
        cfd_table_to(
            &format!(
                "The CFD's 1e-1 solve by {title}: iterations, sweq with the refresh / without it"
            ),
            samples,
            &v22,
            |config| -> Box<dyn LinearSolver> {
                if hybrid {
                    Box::new(CyclesThenCg::new(config))
                } else {
                    Box::new(Cg::with_multigrid(config))
                }
            },
            1e-1,
        );
    }
}

/// One row per sample and a column per variant: the CFD's 1e-2 solve by
/// the solver `build` makes of the variant's multigrid configuration
/// (iterations, sweq with the refresh / without it).
fn cfd_table(
    title: &str,
    samples: &[solver::two_fluid::samples::PressureSample],
    variants: &[(&str, MultigridConfig)],
    build: impl Fn(MultigridConfig) -> Box<dyn LinearSolver>,
) {
    cfd_table_to(title, samples, variants, build, 1e-2);
}

/// [`cfd_table`] with the solves to `rel_tol` of ||b||.
fn cfd_table_to(
    title: &str,
    samples: &[solver::two_fluid::samples::PressureSample],
    variants: &[(&str, MultigridConfig)],
    build: impl Fn(MultigridConfig) -> Box<dyn LinearSolver>,
    rel_tol: f64,
) {
    println!();
    println!("{title}");
    print!("{:>7}", "t [s]");
    for (name, _) in variants {
        print!(" | {:>18}", name);
    }
    println!();
    for s in samples {
        let (op, b) = (&s.operator, s.rhs.as_slice());
        let sweep = sweep_time(op, b);
        print!("{:>7.2}", s.time);
        for (_, config) in variants {
            let cfd = cfd_solve_to(op, b, build(config.clone()), rel_tol);
            print!(
                " | {:>4} {:>6.1} {:>6.1}",
                cfd.iterations.map_or("fail".to_string(), |i| i.to_string()),
                cfd.with_refresh / sweep,
                cfd.without_refresh / sweep
            );
        }
        println!();
    }
}

/// Best time [s] of one red-black sweep of `op`'s fine grid (the sweq
/// unit): 21 sweeps minus one, over 20.
fn sweep_time(op: &DiffusionOperator, b: &[f64]) -> f64 {
    let mut mg = Multigrid::new(MultigridConfig::default());
    let mut x = vec![0.0; op.len()];
    mg.smooth(op, b, &mut x, 1).unwrap();
    let t1 = best_time(0.2, 3, || mg.smooth(op, b, &mut x, 1).unwrap());
    let t21 = best_time(0.3, 3, || mg.smooth(op, b, &mut x, 21).unwrap());
    ((t21 - t1) / 20.0).max(1e-12)
}

/// The CFD's pressure solve, p' from zero to 1e-2 of ||b||, by one
/// solver (MG-PCG or standalone multigrid): [`cfd_solve`].
struct CfdSolve {
    /// CG iterations or cycles (an error if it did not converge; then the
    /// times are NaN).
    iterations: Result<usize, solver::SolverError>,
    /// Best time [s] with a new operator revision each time (refresh included).
    with_refresh: f64,
    /// Best time [s] of the solve alone (the same hierarchy).
    without_refresh: f64,
}

fn cfd_solve(op: &DiffusionOperator, b: &[f64], lin: Box<dyn LinearSolver>) -> CfdSolve {
    cfd_solve_to(op, b, lin, 1e-2)
}

/// [`cfd_solve`] to a relative residual `rel_tol` of ||b||.
fn cfd_solve_to(
    op: &DiffusionOperator,
    b: &[f64],
    mut lin: Box<dyn LinearSolver>,
    rel_tol: f64,
) -> CfdSolve {
    let opts = solver::linear::SolveOptions {
        rel_tol,
        abs_tol: 1e-300,
        max_iterations: 100,
    };
    let mut op_c = op.clone();
    let mut x = vec![0.0; op.len()];
    let iterations = lin.solve(&op_c, b, &mut x, &opts).map(|st| st.iterations);
    if iterations.is_err() {
        return CfdSolve {
            iterations,
            with_refresh: f64::NAN,
            without_refresh: f64::NAN,
        };
    }
    let with_refresh = best_time(0.3, 5, || {
        op_c.mark_modified();
        x.iter_mut().for_each(|v| *v = 0.0);
        lin.solve(&op_c, b, &mut x, &opts).unwrap();
    });
    let without_refresh = best_time(0.3, 5, || {
        x.iter_mut().for_each(|v| *v = 0.0);
        lin.solve(&op_c, b, &mut x, &opts).unwrap();
    });
    CfdSolve {
        iterations,
        with_refresh,
        without_refresh,
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let sizes = grid_sizes(&args);
    if args.iter().any(|a| a == "--diagnosis") {
        standalone_diagnosis();
        return;
    }
    if args.iter().any(|a| a == "--cfd") {
        cfd_operators();
        return;
    }
    // Compare single-threaded codes: multigrid runs on one core.
    faer::set_global_parallelism(faer::Par::Seq);
    println!("Pressure-correction benchmark: bubbling-bed coefficients, Neumann on all sides but the outlet (top)");
    println!("times: thread CPU time, best of repeated runs; sweq = time / one red-black GS sweep of the fine grid");
    println!();
    println!(
        "{:>26} {:>8} {:>8} | {:>6} {:>13} | {:>13} | {:>17} | {:>17} | {:>17} | {:>6} {:>7} | {:>6} {:>7} | {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} | {:>7} | {:>16}",
        "operator", "contrast", "sweep", "V(2,2)", "factor", "G W(2,2)", "PCG points", "PCG lines", "PCG Galerkin W", "build", "refresh", "G bld", "G refr",
        "warm PCG", "warm PCG-L", "warm PCG-G", "PCG-G V22", "PCG-G V11", "warm V", "faer", "cold PCG / V ms"
    );
    println!(
        "{:>26} {:>8} {:>8} | {:>6} {:>13} | {:>13} | {:>17} | {:>17} | {:>17} | {:>6} {:>7} | {:>6} {:>7} | {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} | {:>7} | {:>16}",
        "", "", "ns/cell", "cycles", "mean / last", "cyc  mean", "it  mean   sweq", "it  mean   sweq", "it  mean   sweq", "sweq", "sweq", "sweq", "sweq", "it sweq", "it sweq", "it sweq", "it sweq", "it sweq", "it sweq", "sweq", ""
    );
    let mut breakdown_rows = Vec::new();
    for case in cases(&sizes) {
        let g = &case.grid;
        let cells = g.n_cells();
        let budget = if cells > 300_000 { 0.5 } else { 0.3 };
        for contrast in [1e4, 1e6] {
            let bed = BubblingBed {
                bed_height: case.bed_height,
                contrast,
                ..Default::default()
            };
            let op = bed.operator(g).unwrap();
            let b = mass_imbalance(g, 1);
            let mut mg = Multigrid::new(MultigridConfig::default());
            // One sweep: (21 sweeps - 1 sweep) / 20, copies in and out cancel.
            let mut x = vec![0.0; cells];
            mg.smooth(&op, &b, &mut x, 1).unwrap();
            let t1 = best_time(0.2, 3, || mg.smooth(&op, &b, &mut x, 1).unwrap());
            let t21 = best_time(0.3, 3, || mg.smooth(&op, &b, &mut x, 21).unwrap());
            let sweep = ((t21 - t1) / 20.0).max(1e-12);

            // Standalone V(2,2) from zero (may diverge at high contrast).
            let mut x = vec![0.0; cells];
            let v = mg.solve(&op, &b, &mut x, &opts(60));
            let v_cell = match (v.as_ref().ok(), factors(&mg)) {
                (Some(s), Some((mean, last))) => (
                    format!("{:>6}", s.iterations),
                    format!("{mean:.3} / {last:.3}"),
                ),
                _ => ("   div".into(), "-".into()),
            };
            let v_ok = v.is_ok();
            let t_v = if v_ok {
                best_time(budget, 2, || {
                    x.iter_mut().for_each(|v| *v = 0.0);
                    mg.solve(&op, &b, &mut x, &opts(60)).unwrap();
                })
            } else {
                f64::NAN
            };
            // MG-PCG from zero.
            let mut pcg = Cg::with_multigrid(MultigridConfig::default());
            let mut xp = vec![0.0; cells];
            let sp = pcg.solve(&op, &b, &mut xp, &opts(200));
            let t_pcg = if sp.is_ok() {
                best_time(budget, 2, || {
                    xp.iter_mut().for_each(|v| *v = 0.0);
                    pcg.solve(&op, &b, &mut xp, &opts(200)).unwrap();
                })
            } else {
                f64::NAN
            };
            let pcg_cell = match &sp {
                Ok(s) => format!(
                    "{:>3} {:>6.3} {:>6.1}",
                    s.iterations,
                    s.convergence_factor(),
                    t_pcg / sweep
                ),
                Err(_) => format!("{:>17}", "fail"),
            };
            // MG-PCG with line relaxation from zero.
            let lines = MultigridConfig {
                smoother: Smoother::Lines,
                ..Default::default()
            };
            let mut pcg_l = Cg::with_multigrid(lines);
            let mut xl = vec![0.0; cells];
            let sl = pcg_l.solve(&op, &b, &mut xl, &opts(200));
            let t_pcg_l = if sl.is_ok() {
                best_time(budget, 2, || {
                    xl.iter_mut().for_each(|v| *v = 0.0);
                    pcg_l.solve(&op, &b, &mut xl, &opts(200)).unwrap();
                })
            } else {
                f64::NAN
            };
            // MG-PCG with the Galerkin hierarchy (the GalerkinCg backend).
            let mut pcg_g = Cg::with_multigrid(MultigridConfig::galerkin());
            let mut xg = vec![0.0; cells];
            let sg = pcg_g.solve(&op, &b, &mut xg, &opts(200));
            let t_pcg_g = if sg.is_ok() {
                best_time(budget, 2, || {
                    xg.iter_mut().for_each(|v| *v = 0.0);
                    pcg_g.solve(&op, &b, &mut xg, &opts(200)).unwrap();
                })
            } else {
                f64::NAN
            };
            let gal_cell = match &sg {
                Ok(s) => format!(
                    "{:>3} {:>6.3} {:>6.1}",
                    s.iterations,
                    s.convergence_factor(),
                    t_pcg_g / sweep
                ),
                Err(_) => format!("{:>17}", "fail"),
            };
            // Standalone Galerkin W(2,2) cycles from zero.
            let mut mg_g = Multigrid::new(MultigridConfig::galerkin());
            let mut xs = vec![0.0; cells];
            // Where rounding stalls the residual above 1e-8 (contrast 1e6 on
            // the larger grids, near 2e-8), ">100" and the factor to 1e-6.
            let gw_cell = match mg_g.solve(&op, &b, &mut xs, &opts(100)) {
                Ok(s) => format!("{:>4} {:>8.3}", s.iterations, s.convergence_factor()),
                Err(_) => format!("{:>4} {:>8.3}", ">100", mean_factor(&mg_g)),
            };
            let t_build_g = best_time(budget, 2, || mg_g.setup(&op).unwrap());
            let t_refresh_g = refresh_time(&mut mg_g, &op, budget);
            let lines_cell = match &sl {
                Ok(s) => format!(
                    "{:>3} {:>6.3} {:>6.1}",
                    s.iterations,
                    s.convergence_factor(),
                    t_pcg_l / sweep
                ),
                Err(_) => format!("{:>17}", "fail"),
            };
            // Build and refresh of the hierarchy.
            let t_build = best_time(budget, 2, || mg.setup(&op).unwrap());
            let t_refresh = refresh_time(&mut mg, &op, budget);
            // Warm 1e-2: bubbles rise 2 mm; start from the old solution.
            let risen = BubblingBed {
                rise: 0.002,
                ..bed.clone()
            };
            let (kx0, kz0) = (
                op.coeff_x().as_slice().to_vec(),
                op.coeff_z().as_slice().to_vec(),
            );
            let (kx1, kz1) = risen.face_coefficients(g).unwrap();
            let mut op_w: DiffusionOperator = op.clone();
            // The warm solves start from the cold solution (Galerkin PCG's
            // where the re-discretised PCG failed).
            let xp = if sp.is_ok() { xp } else { xg.clone() };
            let warm = |solver: &mut dyn LinearSolver, op_w: &mut DiffusionOperator| {
                let (mut best, mut its) = (f64::INFINITY, 0);
                for _ in 0..5 {
                    op_w.set_face_coefficients(&kx0, &kz0).unwrap();
                    let mut xw = xp.clone();
                    let t0 = thread_seconds();
                    op_w.set_face_coefficients(&kx1, &kz1).unwrap();
                    let s = solver.solve_reduction(op_w, &b, &mut xw, 1e-2, &opts(100));
                    best = best.min(thread_seconds() - t0);
                    its = s.map(|s| s.iterations).unwrap_or(usize::MAX);
                }
                (
                    if its == usize::MAX { f64::NAN } else { best },
                    its.min(999),
                )
            };
            let (t_wp, it_wp) = warm(&mut pcg, &mut op_w);
            let (t_wl, it_wl) = warm(&mut pcg_l, &mut op_w);
            let (t_wg, it_wg) = warm(&mut pcg_g, &mut op_w);
            // Cheaper Galerkin preconditioners: one V(2,2) or V(1,1) cycle.
            let (t_wv2, it_wv2) = warm(&mut Cg::with_multigrid(galerkin_v(2)), &mut op_w);
            // Where the PCG-G V22 warm solve spends its time (op_w now holds
            // the risen bed): the coefficient update, the refresh, one
            // preconditioner cycle and one operator application.
            let t_set = best_time(budget, 5, || {
                op_w.set_face_coefficients(&kx1, &kz1).unwrap();
            });
            let mut mg_v2 = Multigrid::new(galerkin_v(2));
            let t_refresh_v2 = refresh_time(&mut mg_v2, &op_w, budget);
            let mut r = vec![0.0; cells];
            op_w.residual(&xp, &b, &mut r);
            let mut z = vec![0.0; cells];
            let t_cycle = best_time(budget, 5, || mg_v2.precondition(&op_w, &r, &mut z).unwrap());
            let mut az = vec![0.0; cells];
            let t_apply = best_time(budget, 5, || op_w.apply(&z, &mut az));
            breakdown_rows.push((
                format!("{} {contrast:.0e}", case.name),
                it_wv2,
                t_wv2 / sweep,
                [t_set, t_refresh_v2, t_cycle, t_apply].map(|t| t / sweep),
            ));
            let (t_wv1, it_wv1) = warm(&mut Cg::with_multigrid(galerkin_v(1)), &mut op_w);
            // faer: numeric refactorisation (symbolic analysis kept) + solve,
            // what a direct pressure solve costs per outer iteration.
            let mut direct = Direct::new();
            let mut op_r = op.clone();
            op_r.set_face_coefficients(&kx1, &kz1).unwrap();
            let mut xd = vec![0.0; cells];
            direct.solve(&op, &b, &mut xd, &opts(1)).unwrap();
            let t_faer = best_time(budget, 2, || {
                direct.solve(&op_r, &b, &mut xd, &opts(1)).unwrap();
                direct.solve(&op, &b, &mut xd, &opts(1)).unwrap();
            }) / 2.0;
            let warm_v = if v_ok {
                let (t, it) = warm(&mut mg, &mut op_w);
                format!("{it:>2} {:>6.1}", t / sweep)
            } else {
                "div".into()
            };
            println!(
                "{:>26} {:>8.0e} {:>8.2} | {} {:>13} | {:>13} | {} | {} | {} | {:>6.1} {:>7.1} | {:>6.1} {:>7.1} | {:>2} {:>6.1} {:>2} {:>6.1} {:>2} {:>6.1} {:>2} {:>6.1} {:>2} {:>6.1} {:>9} | {:>7.1} | {:>7.2} / {:>6.2}",
                case.name,
                contrast,
                sweep / cells as f64 * 1e9,
                v_cell.0,
                v_cell.1,
                gw_cell,
                pcg_cell,
                lines_cell,
                gal_cell,
                t_build / sweep,
                t_refresh / sweep,
                t_build_g / sweep,
                t_refresh_g / sweep,
                it_wp,
                t_wp / sweep,
                it_wl,
                t_wl / sweep,
                it_wg,
                t_wg / sweep,
                it_wv2,
                t_wv2 / sweep,
                it_wv1,
                t_wv1 / sweep,
                warm_v,
                t_faer / sweep,
                t_pcg * 1e3,
                t_v * 1e3,
            );
        }
    }
    println!("(warm columns: iterations and sweq of set_face_coefficients + hierarchy refresh + the 1e-2 solve, best of 5;");
    println!(" faer: numeric Cholesky refactorisation for the risen bed + exact solve, symbolic analysis reused)");
    println!();
    println!("Warm 1e-2 PCG-G V22, where it goes [sweq]: set_face_coefficients, hierarchy refresh, one preconditioner cycle, one operator application;");
    println!("rest = warm - set - refresh - it * (cycle + apply): CG's initial residual, norms, vector updates, copies");
    println!(
        "{:>28} | {:>2} {:>6} | {:>6} {:>7} {:>6} {:>6} | {:>6}",
        "operator", "it", "warm", "set", "refresh", "cycle", "apply", "rest"
    );
    for (name, it, warm, [set, refresh, cycle, apply]) in breakdown_rows {
        println!(
            "{name:>28} | {it:>2} {warm:>6.1} | {set:>6.1} {refresh:>7.1} {cycle:>6.1} {apply:>6.2} | {:>6.1}",
            warm - set - refresh - it as f64 * (cycle + apply)
        );
    }
}
