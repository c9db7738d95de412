//! Pressure-correction-like operators (issue 9, item 3): bubbling-bed
//! coefficient fields ([`solver::linear::bubbling_bed`]) with contrasts 1e4 and
//! 1e6, planar and r-z with the axis, a column grid and stretched
//! (aspect ratio 10 at the wall) grids, Neumann on all sides but the outlet.
//!
//! Every backend that converges, solved to 1e-12 (or as far as rounding lets
//! the faer reference itself go), agrees with faer's solution to 1e-9, or to
//! 100 times faer's own forward error where the conditioning (about
//! contrast x n^2) makes 1e-9 unreachable in double precision. The
//! convergence factors are recorded with margin (see the asserts' comments).
//! The re-discretised hierarchy is far from the 0.2: its standalone
//! V-cycles diverge on these operators and its MG-PCG needs tens of
//! iterations (hundreds on the stretched grid); line relaxation
//! ([`Smoother::Lines`]) roughly halves its MG-PCG factor (0.15-0.42
//! measured). The Galerkin hierarchy ([`MultigridConfig::galerkin`], the
//! `GalerkinCg` backend) meets it on every grid here, planar and r-z, at
//! both contrasts (0.03-0.09 per PCG iteration), and its standalone W-cycles
//! converge (0.05-0.2); on stretched grids it relaxes by lines
//! ([`Smoother::Auto`]), and the factor stays flat as the stretched grids
//! are refined (`galerkin_pcg_is_flat_under_refinement_of_stretched_beds`).

use solver::linear::bubbling_bed::{self, mass_imbalance, BubblingBed};
use solver::linear::cg::Cg;
use solver::linear::direct::Direct;
use solver::linear::multigrid::{Multigrid, MultigridConfig, Smoother};
use solver::linear::{norm2, LinearSolver, SolveOptions};
use solver::{Boundaries, Geometry, Grid};

fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    norm2(&d) / norm2(b)
}

/// The grids, each with its bed height [m].
fn grids() -> Vec<(&'static str, Grid, f64)> {
    vec![
        (
            // The bench's square box: at contrast 1e6 it caught Galerkin
            // interpolation weights stored in f32 (0.26 per iteration).
            "square 64^2",
            Grid::uniform(Geometry::Planar, 64, 64, 0.25, 0.25, Boundaries::column()).unwrap(),
            0.18,
        ),
        (
            "planar 40x167",
            Grid::uniform(Geometry::Planar, 40, 167, 0.12, 0.5, Boundaries::column()).unwrap(),
            0.3,
        ),
        (
            "r-z 40x167",
            Grid::uniform(
                Geometry::Axisymmetric,
                40,
                167,
                0.06,
                0.5,
                Boundaries::axisymmetric_column(),
            )
            .unwrap(),
            0.3,
        ),
        ("stretched AR10 39x167", stretched_column(1, false), 0.3),
        ("stretched r-z AR10 39x167", stretched_column(1, true), 0.3),
    ]
}

/// [`solver::linear::bubbling_bed::stretched_column`] (valid `m`).
fn stretched_column(m: usize, rz: bool) -> Grid {
    bubbling_bed::stretched_column(m, rz).expect("a valid refinement")
}

#[test]
fn all_backends_agree_with_faer_on_bubbling_beds() {
    for (name, g, bed_height) in grids() {
        for contrast in [1e4, 1e6] {
            // On the stretched grids the re-discretised MG-PCG needs 155
            // iterations at 1e4 and more than 400 at 1e6 (points) or fails
            // its factor bound (lines): the Galerkin backends only at 1e6.
            let rediscretised = !(name.starts_with("stretched") && contrast > 1e4);
            let bed = BubblingBed {
                contrast,
                bed_height,
                ..Default::default()
            };
            let op = bed.operator(&g).unwrap();
            let b = mass_imbalance(&g, 3);
            let mut xd = vec![0.0; op.len()];
            let mut direct = Direct::new();
            let sd = direct
                .solve(&op, &b, &mut xd, &SolveOptions::default())
                .unwrap();
            // faer's own forward error, estimated by one refinement step
            // (the conditioning grows with the contrast: ~1e10 at 1e6).
            let mut r = vec![0.0; op.len()];
            op.residual(&xd, &b, &mut r);
            let mut delta = vec![0.0; op.len()];
            direct
                .solve(&op, &r, &mut delta, &SolveOptions::default())
                .unwrap();
            let faer_error = norm2(&delta) / norm2(&xd);
            let tol = 1e-9f64.max(100.0 * faer_error);
            let opts = SolveOptions {
                rel_tol: 1e-12,
                abs_tol: 10.0 * sd.final_residual,
                max_iterations: 400,
            };
            if rediscretised {
                let mut x = vec![0.0; op.len()];
                let mut pcg = Cg::with_multigrid(MultigridConfig::default());
                let s = pcg.solve(&op, &b, &mut x, &opts).unwrap();
                let e = rel_diff(&x, &xd);
                println!(
                    "{name} contrast {contrast:e}: MG-PCG {} iterations (factor {:.3}), vs faer {e:.1e}; faer residual {:.1e}, forward error {faer_error:.1e}",
                    s.iterations,
                    s.convergence_factor(),
                    sd.relative_residual()
                );
                assert!(e < tol, "{name} {contrast:e}: MG-PCG differs by {e:e}");
                // Measured 0.30-0.87 per iteration with red-black points (target 0.2: missed).
                assert!(
                    s.convergence_factor() < 0.9,
                    "{name} {contrast:e}: MG-PCG factor {}",
                    s.convergence_factor()
                );
                // MG-PCG with line relaxation: fewer iterations.
                let lines = MultigridConfig {
                    smoother: Smoother::Lines,
                    ..Default::default()
                };
                let mut xl = vec![0.0; op.len()];
                let sl = Cg::with_multigrid(lines)
                    .solve(&op, &b, &mut xl, &opts)
                    .unwrap();
                let e = rel_diff(&xl, &xd);
                println!(
                    "  MG-PCG (lines): {} iterations (factor {:.3}), vs faer {e:.1e}",
                    sl.iterations,
                    sl.convergence_factor()
                );
                assert!(
                    e < tol,
                    "{name} {contrast:e}: MG-PCG (lines) differs by {e:e}"
                );
                assert!(
                    sl.convergence_factor() < 0.75 * s.convergence_factor(),
                    "{name} {contrast:e}: lines {} vs points {}",
                    sl.convergence_factor(),
                    s.convergence_factor()
                );
            }
            // MG-PCG with the Galerkin hierarchy and W-cycles (the GalerkinCg
            // backend): flat in the contrast on the uniform grids.
            let mut xg = vec![0.0; op.len()];
            let sg = Cg::with_multigrid(MultigridConfig::galerkin())
                .solve(&op, &b, &mut xg, &opts)
                .unwrap();
            let e = rel_diff(&xg, &xd);
            println!(
                "  MG-PCG (Galerkin W): {} iterations (factor {:.3}), vs faer {e:.1e}",
                sg.iterations,
                sg.convergence_factor()
            );
            assert!(
                e < tol,
                "{name} {contrast:e}: MG-PCG (Galerkin) differs by {e:e}"
            );
            // Measured 0.04-0.07 on the uniform grids, 0.05 on the
            // stretched one (target 0.2); 0.63-0.71 on the stretched grid
            // before the Galerkin hierarchy relaxed its levels by lines.
            assert!(
                sg.convergence_factor() < 0.12,
                "{name} {contrast:e}: Galerkin factor {}",
                sg.convergence_factor()
            );
            // Standalone Galerkin W(2,2) cycles agree too.
            let mut xw = vec![0.0; op.len()];
            let sw = Multigrid::new(MultigridConfig::galerkin()).solve(&op, &b, &mut xw, &opts);
            match sw {
                Ok(s) => {
                    let e = rel_diff(&xw, &xd);
                    println!(
                        "  Galerkin W(2,2): {} cycles (factor {:.3}), vs faer {e:.1e}",
                        s.iterations,
                        s.convergence_factor()
                    );
                    assert!(
                        e < tol,
                        "{name} {contrast:e}: Galerkin W-cycles differ by {e:e}"
                    );
                }
                Err(err) => println!("  Galerkin W(2,2): {err}"),
            }
            // Standalone V(2,2): converges at 1e4 on the column grids, diverges at 1e6;
            // where it converges it must agree too.
            let mut mg = Multigrid::new(MultigridConfig::default());
            let mut xm = vec![0.0; op.len()];
            match mg.solve(&op, &b, &mut xm, &opts) {
                Ok(s) => {
                    let e = rel_diff(&xm, &xd);
                    println!("  V(2,2): {} cycles, vs faer {e:.1e}", s.iterations);
                    assert!(e < tol, "{name} {contrast:e}: V-cycles differ by {e:e}");
                }
                Err(err) => println!("  V(2,2): {err}"),
            }
        }
    }
}

/// The Galerkin MG-PCG factor on the stretched columns (planar and r-z) at
/// both contrasts, on the bench's grid and its refinement (twice the cells
/// each way, same wall aspect ratio): below 0.15 on both, and not more than
/// 0.04 worse on the finer one. Measured planar 0.053 / 0.073 (1e4) and
/// 0.053 / 0.084 (1e6). Before the interpolation lumped the wrong-sign
/// couplings of the nine-point levels, the refinement took 0.53 (1e4) and
/// 0.67 (1e6): the first coarse levels' weights were the weak point, which
/// only a grid with three or more levels of stretched cells shows.
#[test]
fn galerkin_pcg_is_flat_under_refinement_of_stretched_beds() {
    let opts = SolveOptions {
        rel_tol: 1e-10,
        abs_tol: 0.0,
        max_iterations: 60,
    };
    for rz in [false, true] {
        for contrast in [1e4, 1e6] {
            let factors: Vec<f64> = [1, 2]
                .iter()
                .map(|&m| {
                    let g = stretched_column(m, rz);
                    let bed = BubblingBed {
                        contrast,
                        ..Default::default()
                    };
                    let op = bed.operator(&g).unwrap();
                    let b = mass_imbalance(&g, 3);
                    let mut x = vec![0.0; op.len()];
                    let s = Cg::with_multigrid(MultigridConfig::galerkin())
                        .solve(&op, &b, &mut x, &opts)
                        .unwrap();
                    println!(
                        "stretched (r-z {rz}) x{m} contrast {contrast:e}: {} iterations, factor {:.3}",
                        s.iterations,
                        s.convergence_factor()
                    );
                    s.convergence_factor()
                })
                .collect();
            assert!(
                factors.iter().all(|f| *f < 0.15) && factors[1] < factors[0] + 0.04,
                "r-z {rz}, contrast {contrast:e}: factors {factors:?}"
            );
        }
    }
}
