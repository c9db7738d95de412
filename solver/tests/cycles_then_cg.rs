//! The CFD's pressure solver (`Backend::MultigridCyclesCg`): standalone
//! V(2,2) cycles, and MG-PCG where they do not converge; and standalone
//! multigrid keeping the coarse levels of an earlier operator.

use solver::linear::bubbling_bed::{mass_imbalance, BubblingBed};
use solver::linear::cycles_then_cg::{CyclesThenCg, MAX_CYCLES};
use solver::linear::direct::Direct;
use solver::linear::multigrid::{Multigrid, MultigridConfig, SetupCounts};
use solver::linear::{norm2, LinearSolver, SolveOptions};
use solver::operators::DiffusionOperator;
use solver::{Boundaries, Geometry, Grid};

fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    norm2(&d) / norm2(b)
}

fn tight() -> SolveOptions {
    SolveOptions {
        rel_tol: 1e-13,
        abs_tol: 0.0,
        max_iterations: 400,
    }
}

/// Scene A's column, 40 x 167, with the seeded bubbling bed of `contrast`
/// (bubbles risen by `rise` [m]) and the mass imbalance of seed 3.
fn column(contrast: f64, rise: f64) -> (Grid, DiffusionOperator, Vec<f64>) {
    let g = Grid::uniform(Geometry::Planar, 40, 167, 0.1, 0.5, Boundaries::column()).unwrap();
    let bed = BubblingBed {
        contrast,
        rise,
        ..BubblingBed::default()
    };
    let op = bed.operator(&g).unwrap();
    let b = mass_imbalance(&g, 3);
    (g, op, b)
}

fn relative_residual(op: &DiffusionOperator, x: &[f64], b: &[f64]) -> f64 {
    let mut r = vec![0.0; op.len()];
    op.residual(x, b, &mut r);
    norm2(&r) / norm2(b)
}

/// Where the standalone cycles converge (a mild bed, contrast 10, like the
/// CFD's own operators: 3-57 within a cell), the solve is the standalone
/// multigrid's to the bit, with no CG; where they cannot (contrast 1e4,
/// docs/multigrid.md "Why the standalone V(2,2) diverges"), CG takes over
/// after MAX_CYCLES and the result agrees with faer's.
#[test]
fn the_cycles_serve_where_they_converge_and_cg_where_they_do_not() {
    let (_, op, b) = column(10.0, 0.0);
    let opts = SolveOptions {
        rel_tol: 1e-1,
        ..SolveOptions::default()
    };
    let mut hybrid = CyclesThenCg::new(MultigridConfig::default());
    let mut mg = Multigrid::new(MultigridConfig::default());
    let (mut x1, mut x2) = (vec![0.0; op.len()], vec![0.0; op.len()]);
    let s1 = hybrid.solve(&op, &b, &mut x1, &opts).unwrap();
    let s2 = mg.solve(&op, &b, &mut x2, &opts).unwrap();
    println!(
        "contrast 10, 1e-1: {} cycles, residual {:.2e}",
        s1.iterations,
        s1.relative_residual()
    );
    assert_eq!(s1.iterations, s2.iterations);
    assert!(s1.relative_residual() <= 0.1);
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&x1), bits(&x2));
    assert_eq!(hybrid.fallbacks(), 0);

    for contrast in [1e4, 1e6] {
        let (_, op, b) = column(contrast, 0.0);
        let mut xd = vec![0.0; op.len()];
        Direct::new().solve(&op, &b, &mut xd, &tight()).unwrap();
        let opts = tight();
        // The standalone cycles alone do not converge here.
        let mut mg = Multigrid::new(MultigridConfig::default());
        let mut x = vec![0.0; op.len()];
        assert!(mg.solve(&op, &b, &mut x, &opts).is_err());
        let mut hybrid = CyclesThenCg::new(MultigridConfig::default());
        x.iter_mut().for_each(|v| *v = 0.0);
        let s = hybrid.solve(&op, &b, &mut x, &opts).unwrap();
        let e = rel_diff(&x, &xd);
        println!(
            "contrast {contrast:.0e}, 1e-13: {} iterations ({MAX_CYCLES} cycles, then CG), error against faer {e:.2e}",
            s.iterations
        );
        assert_eq!(hybrid.fallbacks(), 1);
        assert!(s.iterations > MAX_CYCLES);
        // CG's recursive residual met 1e-13; the true one, formed anew,
        // carries the round-off of the operator's products on top, as
        // MG-PCG's does alone.
        // MG-PCG alone, for comparison.
        let mut pcg = solver::linear::cg::Cg::with_multigrid(MultigridConfig::default());
        let mut xp = vec![0.0; op.len()];
        let sp = pcg.solve(&op, &b, &mut xp, &opts).unwrap();
        let (r, rp) = (
            relative_residual(&op, &x, &b),
            relative_residual(&op, &xp, &b),
        );
        let ep = rel_diff(&xp, &xd);
        println!(
            "  true relative residual {r:.2e}; MG-PCG alone: {} iterations, {rp:.2e}, error against faer {ep:.2e}",
            sp.iterations,
        );
        // As close to faer's solution as MG-PCG alone gets (1e-10 at
        // contrast 1e4; the conditioning of contrast 1e6 leaves ~1e-8).
        assert!(e <= 1e-9_f64.max(2.0 * ep), "{e:e} against MG-PCG's {ep:e}");
        assert!(r <= 2.0 * rp.max(1e-12), "{r:e} against MG-PCG's {rp:e}");
    }
}

/// A reduction asked of the hybrid is relative to the start, also when CG
/// continues from the cycles' iterate: the result meets it, and CG does not
/// solve further than a solve from the start needs (it stops at the same
/// absolute residual).
#[test]
fn a_reduction_is_relative_to_the_start_through_the_fallback() {
    let (_, op, b) = column(1e4, 0.0);
    let opts = SolveOptions {
        rel_tol: 0.0,
        abs_tol: 0.0,
        max_iterations: 200,
    };
    // A warm start: the solution of the same bed 1 cm earlier.
    let (_, op_before, _) = column(1e4, -1e-2);
    let mut x0 = vec![0.0; op.len()];
    Direct::new()
        .solve(&op_before, &b, &mut x0, &tight())
        .unwrap();
    let r0 = relative_residual(&op, &x0, &b);
    let mut hybrid = CyclesThenCg::new(MultigridConfig::default());
    let mut x = x0.clone();
    let s = hybrid
        .solve_reduction(&op, &b, &mut x, 1e-2, &opts)
        .unwrap();
    let r = relative_residual(&op, &x, &b);
    println!(
        "warm start {r0:.2e}, 1e-2 reduction: {} iterations, {r:.2e} ({} fallbacks)",
        s.iterations,
        hybrid.fallbacks()
    );
    assert!(r <= 1e-2 * r0 * (1.0 + 1e-9), "{r:e} against {r0:e}");
    assert!((s.initial_residual / norm2(&b) - r0).abs() <= 1e-9 * r0);
}

/// Standalone multigrid with `reuse_coarse_levels`: after a smooth 5 %
/// change of a mild operator it renews only the finest level and solves
/// the new operator; after a change its coarse levels no longer describe
/// (bubbles risen by 1 cm at contrast 1e4), a poor cycle makes it renew
/// the whole hierarchy, and it still solves the new operator.
#[test]
fn standalone_multigrid_keeping_the_coarse_levels_solves_the_new_operator() {
    let (_, mut op, b) = column(10.0, 0.0);
    let mut mg = Multigrid::new(MultigridConfig::default());
    let mut x = vec![0.0; op.len()];
    mg.solve(&op, &b, &mut x, &tight()).unwrap();
    mg.reuse_coarse_levels(true);
    let (kx, kz) = (
        op.coeff_x().as_slice().to_vec(),
        op.coeff_z().as_slice().to_vec(),
    );
    let wobble = |k: &[f64]| -> Vec<f64> {
        k.iter()
            .enumerate()
            .map(|(f, v)| v * (1.0 + 0.05 * (0.37 * f as f64).sin()))
            .collect()
    };
    op.set_face_coefficients(&wobble(&kx), &wobble(&kz))
        .unwrap();
    let opts = SolveOptions {
        rel_tol: 1e-8,
        ..SolveOptions::default()
    };
    x.iter_mut().for_each(|v| *v = 0.0);
    let s = mg.solve(&op, &b, &mut x, &opts).unwrap();
    let mut fresh = Multigrid::new(MultigridConfig::default());
    let mut xf = vec![0.0; op.len()];
    let sf = fresh.solve(&op, &b, &mut xf, &opts).unwrap();
    println!(
        "5 % change, 1e-8: kept coarse levels {} cycles, fresh {}",
        s.iterations, sf.iterations
    );
    assert!(relative_residual(&op, &x, &b) <= 1e-8);
    assert!(s.iterations <= sf.iterations + 1);
    assert_eq!(
        mg.setup_counts(),
        SetupCounts {
            builds: 1,
            refreshes: 0,
            finest_refreshes: 1
        }
    );
    // Now the high-contrast bed, twice: its own hierarchy, then the bubbles
    // risen by 1 cm with that hierarchy's coarse levels kept.
    let (_, op1, b1) = column(1e4, 0.0);
    let (_, op2, _) = column(1e4, 1e-2);
    let mut mg = Multigrid::new(MultigridConfig {
        cycle_index: 2,
        ..MultigridConfig::galerkin()
    });
    let mut x = vec![0.0; op1.len()];
    let opts = SolveOptions {
        rel_tol: 1e-10,
        ..tight()
    };
    mg.solve(&op1, &b1, &mut x, &opts).unwrap();
    mg.reuse_coarse_levels(true);
    x.iter_mut().for_each(|v| *v = 0.0);
    let opts = SolveOptions {
        rel_tol: 1e-10,
        ..tight()
    };
    let s = mg.solve(&op2, &b1, &mut x, &opts).unwrap();
    let r = relative_residual(&op2, &x, &b1);
    let counts = mg.setup_counts();
    println!(
        "1 cm rise, 1e-10: {} cycles, residual {r:.2e}, {counts:?} (history {:?})",
        s.iterations,
        &mg.residual_history()[..4]
    );
    assert!(r <= 1e-10, "{r:e}");
    // The finest level was renewed first; the whole hierarchy after a poor
    // cycle.
    assert_eq!((counts.finest_refreshes, counts.refreshes), (1, 1));
}
