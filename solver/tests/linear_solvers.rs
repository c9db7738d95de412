//! Linear solvers on the assembled diffusion operator: multigrid against the
//! faer sparse Cholesky reference, multigrid convergence factors, MG-PCG, full
//! multigrid reaching discretisation accuracy, and error reporting.

use solver::linear::cg::Cg;
use solver::linear::direct::Direct;
use solver::linear::multigrid::{Cycle, Multigrid, MultigridConfig, Smoother};
use solver::linear::{is_singular, norm2, Backend, LinearSolver, SolveOptions, SolveStats};
use solver::operators::{
    harmonic_face_coefficients, BcValues, DiffusionOperator, ScalarBc, SideBc,
};
use solver::{Boundaries, Field, Geometry, Grid, SolverError};
use std::f64::consts::PI;

/// A test problem: operator and right-hand side.
struct Problem {
    name: String,
    op: DiffusionOperator,
    b: Vec<f64>,
}

/// Permittivity-like coefficient with a 5:1 jump at the "bed surface" z = z_bed.
fn bed_jump(z_bed: f64) -> impl Fn(f64, f64) -> f64 {
    move |_, z| if z < z_bed { 5.0 } else { 1.0 }
}

fn operator(grid: &Grid, k: impl Fn(f64, f64) -> f64, bc: ScalarBc) -> DiffusionOperator {
    let cell = Field::from_fn_cells(grid, k);
    let (kx, kz) = harmonic_face_coefficients(grid, &cell).unwrap();
    DiffusionOperator::assemble(grid, kx, kz, bc).unwrap()
}

/// An axisymmetric column (axis west) with cells stretched geometrically in
/// both directions: `(cells, length [m], ratio)` along r, then z.
fn stretched_rz(r: (usize, f64, f64), z: (usize, f64, f64)) -> Grid {
    Grid::from_faces(
        Geometry::Axisymmetric,
        Grid::stretched_faces(r.0, r.1, r.2).unwrap(),
        Grid::stretched_faces(z.0, z.1, z.2).unwrap(),
        Boundaries::axisymmetric_column(),
    )
    .unwrap()
}

fn walls_zero() -> ScalarBc {
    ScalarBc::all(SideBc::zero_value())
}

/// Walls Dirichlet (phi = 0) at west/east, Neumann at inlet/outlet, as the electrostatics unit.
fn column_bc() -> ScalarBc {
    ScalarBc {
        west: SideBc::zero_value(),
        east: SideBc::zero_value(),
        south: SideBc::zero_gradient(),
        north: SideBc::zero_gradient(),
    }
}

/// A smooth, non-symmetric source so no solver gets lucky.
fn source(grid: &Grid) -> Field {
    Field::from_fn_cells(grid, |x, z| {
        let (x, z) = (x / grid.lx(), z / grid.lz());
        1.0 + 3.0 * x - 2.0 * z * z + (5.0 * x * z).sin()
    })
}

fn problems() -> Vec<Problem> {
    let mut out = Vec::new();
    let mut push = |name: &str, op: DiffusionOperator| {
        let b = op.rhs(&source(op.grid())).unwrap();
        out.push(Problem {
            name: name.into(),
            op,
            b,
        });
    };
    // Planar, odd sizes, Dirichlet everywhere.
    let g = Grid::uniform(
        Geometry::Planar,
        37,
        23,
        0.37,
        0.23,
        Boundaries::closed_box(),
    )
    .unwrap();
    push(
        "planar 37x23 dirichlet",
        operator(&g, |_, _| 1.0, walls_zero()),
    );
    // Planar, 5:1 jump, mixed Dirichlet/Neumann with non-zero boundary data.
    let g = Grid::uniform(Geometry::Planar, 41, 64, 0.1, 0.3, Boundaries::column()).unwrap();
    let bc = ScalarBc {
        west: SideBc::Dirichlet(BcValues::Uniform(1.5)),
        east: SideBc::Dirichlet(BcValues::PerFace(
            (0..64).map(|k| (k as f64 * 0.1).cos()).collect(),
        )),
        south: SideBc::Neumann(BcValues::Uniform(-2.0)),
        north: SideBc::zero_gradient(),
    };
    push("planar 41x64 jump mixed", operator(&g, bed_jump(0.113), bc));
    // Axisymmetric, stretched in both directions, variable coefficient with a jump.
    let g = stretched_rz((29, 0.05, 0.97), (45, 0.4, 1.03));
    push(
        "axisymmetric 29x45 stretched jump",
        operator(
            &g,
            |r, z| (1.0 + 40.0 * r) * if z < 0.15 { 5.0 } else { 1.0 },
            column_bc(),
        ),
    );
    // Axisymmetric off-axis annulus (no axis: Dirichlet on both radial sides).
    let mut xf = Grid::stretched_faces(20, 0.03, 1.05).unwrap();
    xf.iter_mut().for_each(|r| *r += 0.01);
    let b = Boundaries {
        west: solver::BoundaryKind::Wall,
        ..Boundaries::column()
    };
    let g = Grid::from_faces(
        Geometry::Axisymmetric,
        xf,
        Grid::stretched_faces(17, 0.1, 1.0).unwrap(),
        b,
    )
    .unwrap();
    push(
        "axisymmetric annulus 20x17",
        operator(&g, |r, _| 1.0 + 50.0 * r, column_bc()),
    );
    // Degenerate shapes: one row, one column, a single cell, tiny grids.
    for (nx, nz) in [(1, 1), (2, 3), (1, 17), (33, 1), (3, 2)] {
        let g =
            Grid::uniform(Geometry::Planar, nx, nz, 1.0, 2.0, Boundaries::closed_box()).unwrap();
        push(
            &format!("planar {nx}x{nz}"),
            operator(&g, |x, z| 1.0 + x + z, walls_zero()),
        );
    }
    out
}

fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    norm2(&d) / norm2(b)
}

/// Asserts the mean residual reduction per iteration of a solve.
fn assert_factor_below(s: &SolveStats, bound: f64, what: &str) {
    let f = s.convergence_factor();
    assert!(f < bound, "{what}: factor {f} (bound {bound})");
}

/// Every backend: the tests that check all of them loop over this list.
const BACKENDS: [Backend; 7] = [
    Backend::Multigrid,
    Backend::MultigridFmg,
    Backend::MultigridCg,
    Backend::MultigridCyclesCg,
    Backend::GalerkinCg,
    Backend::Cg,
    Backend::Direct,
];

fn tight() -> SolveOptions {
    SolveOptions {
        rel_tol: 1e-13,
        abs_tol: 0.0,
        max_iterations: 100,
    }
}

#[test]
fn multigrid_and_pcg_agree_with_faer_cholesky() {
    for p in problems() {
        let n = p.op.len();
        let mut x_direct = vec![0.0; n];
        let sd = Direct::new()
            .solve(&p.op, &p.b, &mut x_direct, &tight())
            .unwrap();
        assert!(
            sd.relative_residual() < 1e-12,
            "{}: direct residual {}",
            p.name,
            sd.relative_residual()
        );
        // The re-discretised hierarchy and the Galerkin one (W(2,2) cycles):
        // V and FMG.
        for (label, base) in [
            ("", MultigridConfig::default()),
            ("Galerkin ", MultigridConfig::galerkin()),
        ] {
            for cycle in [Cycle::V, Cycle::F] {
                let mut mg = Multigrid::new(MultigridConfig {
                    cycle,
                    ..base.clone()
                });
                let mut x = vec![0.0; n];
                let s = mg.solve(&p.op, &p.b, &mut x, &tight()).unwrap();
                let e = rel_diff(&x, &x_direct);
                println!(
                    "{:36} {label}{:?}: {:2} cycles, factor {:.3}, |x_mg - x_direct| / |x_direct| = {e:.2e}",
                    p.name,
                    cycle,
                    s.iterations,
                    s.convergence_factor()
                );
                assert!(
                    e < 1e-9,
                    "{} ({label}{cycle:?}): relative difference {e:e}",
                    p.name
                );
            }
        }
        for (what, config) in [
            ("MG-PCG", MultigridConfig::default()),
            ("MG-PCG Galerkin", MultigridConfig::galerkin()),
        ] {
            let mut x = vec![0.0; n];
            let s = Cg::with_multigrid(config)
                .solve(&p.op, &p.b, &mut x, &tight())
                .unwrap();
            let e = rel_diff(&x, &x_direct);
            println!(
                "{:36} {what}: {:2} iterations, difference {e:.2e}",
                p.name, s.iterations
            );
            assert!(e < 1e-9, "{} ({what}): relative difference {e:e}", p.name);
            assert!(
                s.iterations <= 20,
                "{}: {what} took {} iterations",
                p.name,
                s.iterations
            );
        }
    }
}

/// Asymptotic V-cycle convergence factor: geometric mean of the residual
/// reduction over the cycles after the first two, from a random-like start.
fn measured_factor(op: &DiffusionOperator) -> f64 {
    let n = op.len();
    let b = vec![0.0; n];
    // Zero right-hand side, rough initial guess: the residual is the error's image.
    let mut x: Vec<f64> = (0..n)
        .map(|p| (((p * 2654435761) % 1000) as f64) / 500.0 - 1.0)
        .collect();
    let mut mg = Multigrid::new(MultigridConfig::default());
    let opts = SolveOptions {
        rel_tol: 0.0,
        abs_tol: 1e-13 * norm2(&x),
        max_iterations: 12,
    };
    let _ = mg.solve(op, &b, &mut x, &opts);
    let h = mg.residual_history();
    let k0 = 2.min(h.len() - 1);
    let k1 = h.len() - 1;
    (h[k1] / h[k0]).powf(1.0 / (k1 - k0) as f64)
}

#[test]
fn v_cycle_convergence_factors_meet_targets() {
    let g = Grid::uniform(
        Geometry::Planar,
        128,
        128,
        1.0,
        1.0,
        Boundaries::closed_box(),
    )
    .unwrap();
    let constant = measured_factor(&operator(&g, |_, _| 1.0, walls_zero()));
    // Bed surface at z = 0.4 (not on a coarse-grid face), column boundary conditions.
    let g2 = Grid::uniform(Geometry::Planar, 128, 128, 1.0, 1.0, Boundaries::column()).unwrap();
    let jump = measured_factor(&operator(&g2, bed_jump(0.4), column_bc()));
    // The jump factor must not degrade with the grid size.
    let g4 = Grid::uniform(Geometry::Planar, 384, 384, 1.0, 1.0, Boundaries::column()).unwrap();
    let jump_fine = measured_factor(&operator(&g4, bed_jump(0.4), column_bc()));
    let g3 = stretched_rz((96, 0.05, 0.99), (150, 0.3, 1.0));
    let axi = measured_factor(&operator(&g3, bed_jump(0.13), column_bc()));
    println!("V(2,2) convergence factor: constant {constant:.4}, 5:1 jump {jump:.4} (384^2: {jump_fine:.4}), axisymmetric stretched jump {axi:.4}");
    assert!(constant <= 0.1, "constant-coefficient factor {constant}");
    assert!(jump <= 0.2, "5:1 jump factor {jump}");
    assert!(jump_fine <= 0.2, "5:1 jump factor at 384^2 {jump_fine}");
    assert!(axi <= 0.2, "axisymmetric jump factor {axi}");
}

/// `e^(a s) sin(pi s)` and its second derivative (not a discrete eigenfunction).
fn mode(a: f64, s: f64) -> (f64, f64) {
    let e = (a * s).exp();
    let (sn, cs) = ((PI * s).sin(), (PI * s).cos());
    (e * sn, e * ((a * a - PI * PI) * sn + 2.0 * a * PI * cs))
}

#[test]
fn full_multigrid_reaches_discretisation_accuracy() {
    // u = X(x) Z(z) = e^x sin(pi x) e^(z/2) sin(pi z) on the unit square, u = 0 on
    // the walls, k = 1: div grad u = X'' Z + X Z''. One FMG pass must land within
    // the discretisation error of the exact discrete solution.
    let mut last_e = f64::NAN;
    for n in [32, 64, 128, 256] {
        let (op, b, exact) = manufactured_poisson(n);
        let mut x_discrete = vec![0.0; op.len()];
        Direct::new()
            .solve(&op, &b, &mut x_discrete, &tight())
            .unwrap();
        let mut x = vec![0.0; op.len()];
        Multigrid::new(MultigridConfig::default())
            .full_multigrid(&op, &b, &mut x)
            .unwrap();
        let err = |v: &[f64]| rel_diff(v, exact.as_slice());
        let (e_disc, e_fmg) = (err(&x_discrete), err(&x));
        let algebraic = rel_diff(&x, &x_discrete);
        println!(
            "FMG {n}x{n}: discretisation error {e_disc:.3e}, FMG error {e_fmg:.3e} (ratio {:.3}), FMG vs discrete {algebraic:.2e}",
            e_fmg / e_disc
        );
        // Discretisation accuracy: the algebraic error left by FMG is below the
        // discretisation error, and so is the total error.
        assert!(
            algebraic <= e_disc,
            "{n}: FMG algebraic error {algebraic} vs discretisation {e_disc}"
        );
        assert!(
            e_fmg <= 1.5 * e_disc,
            "{n}: FMG error {e_fmg} vs discretisation {e_disc}"
        );
        // Second order: the FMG error itself falls by about 4 per refinement.
        if last_e.is_finite() {
            assert!(
                last_e / e_fmg > 3.3,
                "{n}: FMG error ratio {}",
                last_e / e_fmg
            );
        }
        last_e = e_fmg;
    }
}

#[test]
fn not_converged_is_reported() {
    let g = Grid::uniform(Geometry::Planar, 64, 64, 1.0, 1.0, Boundaries::closed_box()).unwrap();
    let op = operator(&g, |_, _| 1.0, walls_zero());
    // A rough right-hand side: a smooth one (close to an eigenvector) lets
    // Galerkin MG-PCG reach rounding in two iterations.
    let b: Vec<f64> = (0..op.len())
        .map(|p| ((p * 37) % 11) as f64 - 5.0)
        .collect();
    let opts = SolveOptions {
        rel_tol: 1e-14,
        abs_tol: 0.0,
        max_iterations: 2,
    };
    // A direct solve has no iterations to run out of.
    for backend in BACKENDS.into_iter().filter(|b| *b != Backend::Direct) {
        let mut x = vec![0.0; op.len()];
        match backend.build().solve(&op, &b, &mut x, &opts) {
            Err(SolverError::NotConverged {
                iterations,
                relative_residual,
                ..
            }) => {
                assert_eq!(iterations, 2, "{backend:?}");
                assert!(relative_residual > 1e-14 && relative_residual.is_finite());
            }
            other => panic!("{backend:?}: expected NotConverged, got {other:?}"),
        }
    }
}

/// A right-hand side whose squares overflow f64 (finite values near 1e200)
/// is an error on every backend, never an untouched initial guess reported
/// as converged (inf <= inf) with a NaN relative residual.
#[test]
fn overflowing_right_hand_side_is_an_error_not_a_converged_zero() {
    let g = Grid::uniform(Geometry::Planar, 16, 16, 1.0, 1.0, Boundaries::closed_box()).unwrap();
    let op = operator(&g, |_, _| 1.0, walls_zero());
    let b = vec![1e200; op.len()];
    for backend in BACKENDS {
        let mut x = vec![0.0; op.len()];
        match backend
            .build()
            .solve(&op, &b, &mut x, &SolveOptions::default())
        {
            Err(SolverError::InvalidValue(m)) => {
                assert!(m.contains("too large for f64"), "{backend:?}: {m}")
            }
            other => panic!("{backend:?}: expected InvalidValue, got {other:?}"),
        }
    }
}

#[test]
fn bad_inputs_are_errors() {
    let g = Grid::uniform(Geometry::Planar, 8, 6, 1.0, 1.0, Boundaries::closed_box()).unwrap();
    let op = operator(&g, |_, _| 1.0, walls_zero());
    let n = op.len();
    for backend in BACKENDS {
        let mut s = backend.build();
        let opts = SolveOptions::default();
        let mut x = vec![0.0; n];
        assert!(matches!(
            s.solve(&op, &vec![1.0; n - 1], &mut x, &opts),
            Err(SolverError::SizeMismatch { .. })
        ));
        let mut short = vec![0.0; n + 2];
        assert!(matches!(
            s.solve(&op, &vec![1.0; n], &mut short, &opts),
            Err(SolverError::SizeMismatch { .. })
        ));
        let mut b = vec![1.0; n];
        b[7] = f64::NAN;
        assert!(matches!(
            s.solve(&op, &b, &mut x, &opts),
            Err(SolverError::InvalidValue(_))
        ));
        let mut xi = vec![0.0; n];
        xi[3] = f64::INFINITY;
        assert!(matches!(
            s.solve(&op, &vec![1.0; n], &mut xi, &opts),
            Err(SolverError::InvalidValue(_))
        ));
    }
    let mut mg = Multigrid::new(MultigridConfig::default());
    assert!(matches!(
        mg .precondition(&op, &vec![1.0; n], &mut vec![0.0; n - 1]),
        Err(e) if e.to_string().contains("size mismatch for preconditioner vectors")
    ));
}

#[test]
fn pure_neumann_is_solved_up_to_a_constant_by_multigrid_and_rejected_by_direct() {
    let g = Grid::uniform(Geometry::Planar, 30, 21, 1.0, 0.7, Boundaries::closed_box()).unwrap();
    let op = operator(&g, bed_jump(0.3), ScalarBc::all(SideBc::zero_gradient()));
    assert!(is_singular(&op));
    // Compatible right-hand side: zero sum.
    let mut b = op.rhs(&source(&g)).unwrap();
    let mean = b.iter().sum::<f64>() / b.len() as f64;
    b.iter_mut().for_each(|v| *v -= mean);
    let mut x = vec![0.0; op.len()];
    let s = Multigrid::new(MultigridConfig::default())
        .solve(&op, &b, &mut x, &tight())
        .unwrap();
    let mut r = vec![0.0; op.len()];
    op.residual(&x, &b, &mut r);
    println!(
        "pure Neumann: {} cycles, factor {:.3}",
        s.iterations,
        s.convergence_factor()
    );
    assert!(norm2(&r) <= 1e-12 * norm2(&b));
    assert!(
        x.iter().sum::<f64>().abs() <= 1e-10 * norm2(&x),
        "zero-mean solution"
    );
    let mut xd = vec![0.0; op.len()];
    assert!(matches!(
        Direct::new().solve(&op, &b, &mut xd, &tight()),
        Err(SolverError::Direct(_))
    ));
}

#[test]
fn hierarchy_and_factorisation_follow_operator_changes() {
    let g = Grid::uniform(Geometry::Planar, 40, 30, 1.0, 1.0, Boundaries::column()).unwrap();
    let op1 = operator(&g, |_, _| 1.0, column_bc());
    let op2 = operator(&g, bed_jump(0.5), column_bc());
    let mut mg = Multigrid::new(MultigridConfig::default());
    let mut direct = Direct::new();
    for op in [&op1, &op2, &op1, &op1] {
        let b = op.rhs(&source(&g)).unwrap();
        let (mut x, mut xd) = (vec![0.0; op.len()], vec![0.0; op.len()]);
        mg.solve(op, &b, &mut x, &tight()).unwrap();
        direct.solve(op, &b, &mut xd, &tight()).unwrap();
        let mut reference = vec![0.0; op.len()];
        Cg::plain()
            .solve(
                op,
                &b,
                &mut reference,
                &SolveOptions {
                    max_iterations: 5000,
                    ..tight()
                },
            )
            .unwrap();
        assert!(rel_diff(&x, &reference) < 1e-9);
        assert!(rel_diff(&xd, &reference) < 1e-9);
    }
    // A diagonal term added to the operator (e.g. V / dt) is seen and carried to the coarse grids.
    let mut op3 = op1.clone();
    op3.diag.iter_mut().for_each(|d| *d += 50.0);
    // A hand edit of the stencil must be announced (solvers track the revision).
    op3.mark_modified();
    let b = op3.rhs(&source(&g)).unwrap();
    let (mut x, mut xd) = (vec![0.0; op3.len()], vec![0.0; op3.len()]);
    let s = mg.solve(&op3, &b, &mut x, &tight()).unwrap();
    direct.solve(&op3, &b, &mut xd, &tight()).unwrap();
    assert!(rel_diff(&x, &xd) < 1e-9);
    assert_factor_below(&s, 0.1, "V(2,2)");
}

#[test]
fn warm_started_reduction_solve_reduces_the_initial_residual() {
    let g = Grid::uniform(Geometry::Planar, 48, 80, 0.1, 0.3, Boundaries::column()).unwrap();
    let op = operator(&g, bed_jump(0.11), column_bc());
    let b = op.rhs(&source(&g)).unwrap();
    let mut exact = vec![0.0; op.len()];
    Direct::new().solve(&op, &b, &mut exact, &tight()).unwrap();
    // Warm start: the exact solution plus a smooth and a rough perturbation.
    let start: Vec<f64> = exact
        .iter()
        .enumerate()
        .map(|(p, v)| v * (1.0 + 0.05 * (p as f64 * 0.01).sin()) + 1e-3 * ((p * 7919) % 17) as f64)
        .collect();
    for backend in BACKENDS {
        let mut x = start.clone();
        let s = backend
            .build()
            .solve_reduction(&op, &b, &mut x, 1e-2, &SolveOptions::default())
            .unwrap();
        let mut r = vec![0.0; op.len()];
        op.residual(&x, &b, &mut r);
        let r = norm2(&r);
        println!(
            "{backend:?}: 1e-2 reduction in {} iterations, {:.2e} of the initial residual",
            s.iterations,
            r / s.initial_residual
        );
        assert!(r <= 1e-2 * s.initial_residual * (1.0 + 1e-9), "{backend:?}");
        assert!((r - s.final_residual).abs() <= 1e-6 * r.max(1e-300));
        // About two digits per V(2,2) cycle: at most three cycles.
        if backend != Backend::Cg {
            assert!(
                s.iterations <= 3,
                "{backend:?}: {} iterations",
                s.iterations
            );
        }
    }
    // Already converged to rel_tol: nothing to do.
    let mut x = exact.clone();
    let s = Backend::Multigrid
        .build()
        .solve_reduction(
            &op,
            &b,
            &mut x,
            1e-2,
            &SolveOptions {
                rel_tol: 1e-9,
                ..Default::default()
            },
        )
        .unwrap();
    assert_eq!(s.iterations, 0);
    for bad in [-0.1, 1.5, f64::NAN] {
        let mut x = start.clone();
        assert!(matches!(
            Backend::Multigrid.build().solve_reduction(
                &op,
                &b,
                &mut x,
                bad,
                &SolveOptions::default()
            ),
            Err(SolverError::InvalidValue(_))
        ));
    }
}

#[test]
fn w_cycles_converge_faster_and_agree_with_faer() {
    let g = Grid::uniform(Geometry::Planar, 96, 80, 0.1, 0.3, Boundaries::column()).unwrap();
    let op = operator(&g, bed_jump(0.11), column_bc());
    let b = op.rhs(&source(&g)).unwrap();
    let o = SolveOptions {
        rel_tol: 1e-11,
        ..tight()
    };
    let mut xd = vec![0.0; op.len()];
    Direct::new().solve(&op, &b, &mut xd, &tight()).unwrap();
    let w = MultigridConfig {
        cycle_index: 2,
        ..Default::default()
    };
    let mut x = vec![0.0; op.len()];
    let s = Multigrid::new(w.clone())
        .solve(&op, &b, &mut x, &o)
        .unwrap();
    let mut xv = vec![0.0; op.len()];
    let sv = Multigrid::new(MultigridConfig::default())
        .solve(&op, &b, &mut xv, &o)
        .unwrap();
    let mut xp = vec![0.0; op.len()];
    let sp = Cg::with_multigrid(w).solve(&op, &b, &mut xp, &o).unwrap();
    println!(
        "W(2,2) factor {:.3} ({} cycles), V(2,2) {:.3}, W-PCG {:.3}",
        s.convergence_factor(),
        s.iterations,
        sv.convergence_factor(),
        sp.convergence_factor()
    );
    assert!(rel_diff(&x, &xd) < 1e-9 && rel_diff(&xp, &xd) < 1e-9);
    // Measured 0.019 (W) vs 0.124 (V) on this 5:1 jump.
    assert!(s.convergence_factor() < 0.9 * sv.convergence_factor());
    assert_factor_below(&s, 0.05, "W(2,2)");
}

#[test]
fn line_relaxation_is_robust_on_stretched_grids() {
    // x cells stretched 1.1x and 1.2x from the wall: aspect ratio dz/dx 10 and
    // 30 at the wall, about 1:4 the other way at the far side.
    for (n, ratio, max_rb) in [(39, 1.1, 0.9), (30, 1.2, 1.1)] {
        let g = Grid::from_faces(
            Geometry::Planar,
            Grid::stretched_faces(n, 0.12, ratio).unwrap(),
            Grid::stretched_faces(167, 0.5, 1.0).unwrap(),
            Boundaries::column(),
        )
        .unwrap();
        let op = operator(&g, bed_jump(0.2), column_bc());
        let b = op.rhs(&source(&g)).unwrap();
        let mut xd = vec![0.0; op.len()];
        Direct::new().solve(&op, &b, &mut xd, &tight()).unwrap();
        let lines = MultigridConfig {
            smoother: Smoother::Lines,
            ..Default::default()
        };
        let o = SolveOptions {
            rel_tol: 1e-11,
            ..tight()
        };
        let mut x = vec![0.0; op.len()];
        let s = Multigrid::new(lines.clone())
            .solve(&op, &b, &mut x, &o)
            .unwrap();
        let mut xp = vec![0.0; op.len()];
        let sp = Cg::with_multigrid(lines)
            .solve(&op, &b, &mut xp, &o)
            .unwrap();
        let rb = measured_factor(&op);
        println!(
            "stretch {ratio}: lines V(2,2) {:.3} ({} cycles), lines PCG {:.3}, red-black V(2,2) {rb:.3}",
            s.convergence_factor(),
            s.iterations,
            sp.convergence_factor()
        );
        assert!(rel_diff(&x, &xd) < 1e-9 && rel_diff(&xp, &xd) < 1e-9);
        // Measured 0.036-0.040 (lines V), 0.027 (lines PCG); red-black points 0.57-0.65.
        assert_factor_below(&s, 0.06, "lines V");
        assert_factor_below(&sp, 0.06, "lines PCG");
        assert!(rb > 0.5 && rb < max_rb, "red-black factor {rb}");
    }
}

/// The residual a multigrid solve reports (summed inside the cycle's last
/// pass where it can be, the FMG pass's included) is the true `||b - A x||`
/// of the returned `x`, for every sweep count and colour order, V- and
/// F-solves with and without over-relaxation and with their own FMG sweeps
/// ([`MultigridConfig::fmg_sweeps`], [`MultigridConfig::fmg_finest_sweeps`]),
/// even and odd grid sizes.
#[test]
fn reported_multigrid_residual_is_the_true_residual() {
    for (nx, nz) in [(33, 20), (16, 45)] {
        let g = Grid::uniform(Geometry::Planar, nx, nz, 1.0, 0.8, Boundaries::column()).unwrap();
        let op = operator(&g, bed_jump(0.4), column_bc());
        let b = op.rhs(&source(&g)).unwrap();
        let fmg_mixes = [
            (None, None, 1.0),
            (None, None, 1.3),
            (Some((1, 1)), None, 1.35),
            (None, Some((1, 0)), 1.0),
            (Some((1, 1)), Some((0, 1)), 1.3),
        ];
        for ((pre, post, symmetric), cycle, (fmg, fin, omega)) in [
            (2, 2, false),
            (2, 2, true),
            (1, 0, false),
            (0, 1, false),
            (1, 3, true),
        ]
        .into_iter()
        .flat_map(|s| {
            [(s, Cycle::V, fmg_mixes[0])]
                .into_iter()
                .chain(fmg_mixes.map(|m| (s, Cycle::F, m)))
        }) {
            let mut mg = Multigrid::new(MultigridConfig {
                cycle,
                pre_sweeps: pre,
                post_sweeps: post,
                symmetric_smoothing: symmetric,
                red_over_relaxation: omega,
                fmg_sweeps: fmg,
                fmg_finest_sweeps: fin,
                ..Default::default()
            });
            // 0 cycles: the initial residual (from zero, the right-hand
            // side's norm, not computed again); 1 with F: the FMG pass.
            for max_iterations in [0, 1, 2, 3] {
                let mut x = vec![0.0; op.len()];
                let o = SolveOptions {
                    rel_tol: 1e-14,
                    abs_tol: 0.0,
                    max_iterations,
                };
                let reported = match mg.solve(&op, &b, &mut x, &o) {
                    Ok(s) => s.final_residual,
                    Err(_) => *mg.residual_history().last().unwrap(),
                };
                let mut r = vec![0.0; op.len()];
                op.residual(&x, &b, &mut r);
                let truth = norm2(&r);
                // Cells left at zero residual by their last update hold
                // rounding-level residuals the fused norm skips: an
                // absolute floor far below any real omission.
                assert!(
                    (reported - truth).abs() <= 1e-9 * truth + 1e-14 * norm2(&b),
                    "{nx}x{nz} {cycle:?} V({pre},{post}) symmetric {symmetric}, FMG {fmg:?} / {fin:?}, omega {omega}, {max_iterations} cycles: reported {reported:e}, true {truth:e}"
                );
            }
        }
    }
}

/// Over-relaxed red cells (`red_over_relaxation` 1.3): a faster V(2,2) on
/// Poisson and across the 5:1 jump (measured 0.058 / 0.087 per cycle on
/// Poisson at 512^2 and 1024^2 in the bench), the same solution as faer,
/// and a symmetric preconditioner (PCG converges); factors outside (0, 2)
/// are refused.
#[test]
fn over_relaxed_red_cells_converge_faster_and_agree_with_faer() {
    let g = Grid::uniform(Geometry::Planar, 96, 80, 1.0, 1.0, Boundaries::column()).unwrap();
    for (what, op) in [
        ("constant", operator(&g, |_, _| 1.0, walls_zero())),
        ("5:1 jump", operator(&g, bed_jump(0.4), column_bc())),
    ] {
        let b = op.rhs(&source(&g)).unwrap();
        let o = SolveOptions {
            rel_tol: 1e-12,
            ..tight()
        };
        let mut xd = vec![0.0; op.len()];
        Direct::new().solve(&op, &b, &mut xd, &tight()).unwrap();
        let solve = |omega: f64, pcg: bool| {
            let config = MultigridConfig {
                red_over_relaxation: omega,
                ..Default::default()
            };
            let mut x = vec![0.0; op.len()];
            let s = if pcg {
                Cg::with_multigrid(config).solve(&op, &b, &mut x, &o)
            } else {
                Multigrid::new(config).solve(&op, &b, &mut x, &o)
            }
            .unwrap();
            (s.convergence_factor(), rel_diff(&x, &xd))
        };
        let (plain, _) = solve(1.0, false);
        let (over, e) = solve(1.3, false);
        let (pcg, e_pcg) = solve(1.3, true);
        println!("{what}: V(2,2) factor {plain:.3} -> {over:.3} (omega 1.3), PCG {pcg:.3}");
        assert!(over < 0.8 * plain, "{what}: omega 1.3 {over} vs {plain}");
        assert!(
            e < 1e-9 && e_pcg < 1e-9,
            "{what}: differs from faer by {e:e} / {e_pcg:e}"
        );
        assert!(pcg < 0.1, "{what}: PCG factor {pcg}");
    }
    let op = operator(&g, |_, _| 1.0, walls_zero());
    for omega in [0.0, 2.0, f64::NAN] {
        let mut mg = Multigrid::new(MultigridConfig {
            red_over_relaxation: omega,
            ..Default::default()
        });
        assert!(
            matches!(mg.setup(&op), Err(SolverError::InvalidValue(m)) if m.contains("over-relaxation")),
            "omega {omega} accepted"
        );
    }
}

/// The manufactured unit-square Poisson problem of the poisson bench
/// (`u = 0` on the walls): operator, right-hand side, exact solution.
fn manufactured_poisson(n: usize) -> (DiffusionOperator, Vec<f64>, Field) {
    let g = Grid::uniform(Geometry::Planar, n, n, 1.0, 1.0, Boundaries::closed_box()).unwrap();
    let op = operator(&g, |_, _| 1.0, walls_zero());
    let exact = Field::from_fn_cells(&g, |x, z| mode(1.0, x).0 * mode(0.5, z).0);
    let f = Field::from_fn_cells(&g, |x, z| {
        let ((xv, xpp), (zv, zpp)) = (mode(1.0, x), mode(0.5, z));
        xpp * zv + xv * zpp
    });
    let b = op.rhs(&f).unwrap();
    (op, b, exact)
}

/// The cycle mixes of issue 9's constant-coefficient targets (the poisson
/// bench's "Cycle mixes" table, docs/multigrid.md "Issue 9 targets"):
/// F-solves with V(1,1) cycles and red over-relaxation 1.3, with V(1,2)
/// cycles at 1.35 after an FMG pass of V(1,1) ([`MultigridConfig::fmg_sweeps`];
/// [`MultigridConfig::f_solve`], the `MultigridFmg` backend's),
/// and with a V(2,1) finest FMG cycle ([`MultigridConfig::fmg_finest_sweeps`]).
/// Each reaches 1e-8 from zero in at most 7 iterations (measured 5-7 at
/// 128^2 and 256^2), agrees with faer to 1e-9 solved to 1e-12 from zero and
/// from a warm start, and its FMG pass alone is within the discretisation
/// error (algebraic error 0.64-0.73 of it).
#[test]
fn issue_9_cycle_mixes_converge_and_agree_with_faer() {
    let v11 = MultigridConfig {
        cycle: Cycle::F,
        pre_sweeps: 1,
        post_sweeps: 1,
        red_over_relaxation: 1.3,
        ..Default::default()
    };
    let mixes = [
        ("F V(1,1) w1.3", v11.clone()),
        // The MultigridFmg backend's (the electrostatics default).
        ("F V(1,2) w1.35, FMG V(1,1)", MultigridConfig::f_solve()),
        (
            "F V(1,1) w1.3, finest FMG V(2,1)",
            MultigridConfig {
                fmg_finest_sweeps: Some((2, 1)),
                ..v11
            },
        ),
    ];
    for n in [128, 256] {
        let (op, b, exact) = manufactured_poisson(n);
        let mut xd = vec![0.0; op.len()];
        Direct::new().solve(&op, &b, &mut xd, &tight()).unwrap();
        let e_disc = rel_diff(&xd, exact.as_slice());
        for (what, config) in &mixes {
            let mut mg = Multigrid::new(config.clone());
            let mut x = vec![0.0; op.len()];
            let s = mg
                .solve(
                    &op,
                    &b,
                    &mut x,
                    &SolveOptions {
                        rel_tol: 1e-8,
                        abs_tol: 0.0,
                        max_iterations: 100,
                    },
                )
                .unwrap();
            let mut r = vec![0.0; op.len()];
            op.residual(&x, &b, &mut r);
            assert!(
                s.iterations <= 7 && norm2(&r) <= 1e-8 * norm2(&b),
                "{n}^2 {what}: {} iterations, residual {:e}",
                s.iterations,
                norm2(&r) / norm2(&b)
            );
            let o = SolveOptions {
                rel_tol: 1e-12,
                ..tight()
            };
            x.iter_mut().for_each(|v| *v = 0.0);
            mg.solve(&op, &b, &mut x, &o).unwrap();
            let e = rel_diff(&x, &xd);
            // Warm start (the FMG pass on the defect): from a perturbed faer solution.
            let mut xw: Vec<f64> = xd
                .iter()
                .enumerate()
                .map(|(i, v)| v * (1.0 + 0.1 * ((i % 7) as f64 - 3.0)))
                .collect();
            mg.solve(&op, &b, &mut xw, &o).unwrap();
            let e_warm = rel_diff(&xw, &xd);
            let mut xf = vec![0.0; op.len()];
            mg.full_multigrid(&op, &b, &mut xf).unwrap();
            let ratio = rel_diff(&xf, &xd) / e_disc;
            println!(
                "{n}^2 {what}: {} iterations to 1e-8, vs faer {e:.1e} (warm {e_warm:.1e}), FMG algebraic / discretisation error {ratio:.3}",
                s.iterations
            );
            assert!(
                e < 1e-9 && e_warm < 1e-9,
                "{n}^2 {what}: differs from faer by {e:e} / warm {e_warm:e}"
            );
            assert!(
                ratio <= 0.8,
                "{n}^2 {what}: FMG algebraic error {ratio} of e_disc"
            );
        }
    }
}

/// [`MultigridConfig::fmg_sweeps`] and [`MultigridConfig::fmg_finest_sweeps`]
/// equal to the cycle's own sweeps change no bit of an FMG pass or an
/// F-solve; fewer sweeps below the finest level, then on it too, leave a
/// larger algebraic error (`fmg_finest_sweeps` unset follows `fmg_sweeps`).
#[test]
fn fmg_sweeps_default_to_the_cycle_sweeps() {
    let (op, b, _) = manufactured_poisson(96);
    let base = MultigridConfig {
        cycle: Cycle::F,
        ..Default::default()
    };
    let run = |config: MultigridConfig| {
        let mut mg = Multigrid::new(config);
        let mut pass = vec![0.0; op.len()];
        mg.full_multigrid(&op, &b, &mut pass).unwrap();
        let mut x = vec![0.0; op.len()];
        let o = SolveOptions {
            rel_tol: 1e-12,
            ..tight()
        };
        mg.solve(&op, &b, &mut x, &o).unwrap();
        (pass, x)
    };
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let (pass, x) = run(base.clone());
    let (pass_same, x_same) = run(MultigridConfig {
        fmg_sweeps: Some((2, 2)),
        fmg_finest_sweeps: Some((2, 2)),
        ..base.clone()
    });
    assert_eq!(bits(&pass), bits(&pass_same));
    assert_eq!(bits(&x), bits(&x_same));
    let mut xd = vec![0.0; op.len()];
    Direct::new().solve(&op, &b, &mut xd, &tight()).unwrap();
    let (coarse_only, _) = run(MultigridConfig {
        fmg_sweeps: Some((1, 1)),
        fmg_finest_sweeps: Some((2, 2)),
        ..base.clone()
    });
    let (cheap, _) = run(MultigridConfig {
        fmg_sweeps: Some((1, 1)),
        ..base
    });
    let (e_pass, e_coarse_only, e_cheap) = (
        rel_diff(&pass, &xd),
        rel_diff(&coarse_only, &xd),
        rel_diff(&cheap, &xd),
    );
    println!("FMG algebraic error: V(2,2) {e_pass:.2e}, V(1,1) below the finest {e_coarse_only:.2e}, V(1,1) {e_cheap:.2e}");
    assert!(e_pass < e_coarse_only && e_coarse_only < e_cheap);
}
