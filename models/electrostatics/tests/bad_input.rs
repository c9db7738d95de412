//! Bad input is an error, never a panic: non-positive sizes, NaN volume
//! fractions, alpha outside [0, 1], sum of alpha_s above 1, wrong lengths,
//! bad permittivities and settings.

mod common;

use common::config;
use electrostatics::{
    Backend, ElectrostaticsConfig, ElectrostaticsError, ElectrostaticsModel, PermittivityModel,
};
use solver::{Boundaries, BoundaryKind, Geometry, Grid};

fn grid() -> Grid {
    Grid::uniform(Geometry::Planar, 4, 5, 0.1, 0.5, Boundaries::column()).unwrap()
}

fn model() -> ElectrostaticsModel {
    ElectrostaticsModel::new(grid(), ElectrostaticsConfig::default()).unwrap()
}

#[test]
fn non_positive_sizes_are_errors() {
    let b = Boundaries::column();
    for (nx, nz, lx, lz) in [
        (0, 5, 0.1, 0.5),
        (4, 0, 0.1, 0.5),
        (4, 5, 0.0, 0.5),
        (4, 5, 0.1, -0.5),
        (4, 5, f64::NAN, 0.5),
    ] {
        let r =
            Grid::uniform(Geometry::Planar, nx, nz, lx, lz, b).map_err(ElectrostaticsError::from);
        assert!(
            matches!(r, Err(ElectrostaticsError::Solver(_))),
            "{nx} {nz} {lx} {lz}"
        );
    }
}

#[test]
fn bad_volume_fractions_are_errors() {
    let mut m = model();
    let n = 20;
    let q = vec![vec![-1e-4; n]];
    let mut cases: Vec<Vec<Vec<f64>>> = Vec::new();
    let mut a = vec![0.4; n];
    a[3] = f64::NAN;
    cases.push(vec![a]);
    let mut a = vec![0.4; n];
    a[7] = -0.01;
    cases.push(vec![a]);
    let mut a = vec![0.4; n];
    a[0] = 1.2;
    cases.push(vec![a]);
    cases.push(vec![vec![0.4; n - 1]]);
    for (j, a) in cases.iter().enumerate() {
        let r = m.solve(a, &q);
        assert!(
            matches!(r, Err(ElectrostaticsError::InvalidInput(_))),
            "case {j}: {r:?}"
        );
    }
    // Two phases that together exceed 1.
    let r = m.solve(&[vec![0.6; n], vec![0.5; n]], &[vec![0.0; n], vec![0.0; n]]);
    assert!(matches!(r, Err(ElectrostaticsError::InvalidInput(e)) if e.contains("sum")));
    // One charge array for two phases.
    let r = m.solve(&[vec![0.2; n], vec![0.2; n]], &q);
    assert!(matches!(r, Err(ElectrostaticsError::InvalidInput(_))));
    // Non-finite charge.
    let mut qq = vec![0.0; n];
    qq[2] = f64::INFINITY;
    assert!(matches!(
        m.solve(&[vec![0.2; n]], &[qq]),
        Err(e) if e.to_string().contains("invalid electrostatics input: phase 0: charge density in cell (2, 0) is not finite")
    ));
    // The model still works after the errors.
    let ok = m.solve(&[vec![0.4; n]], &q).unwrap();
    assert!(ok.phi.iter().all(|p| *p < 0.0));
}

#[test]
fn bad_permittivities_and_settings_are_errors() {
    let bad_perm = [
        PermittivityModel::Constant(0.0),
        PermittivityModel::Constant(f64::NAN),
        PermittivityModel::Bruggeman {
            eps_particle: 6.0,
            eps_gas: -1.0,
        },
        PermittivityModel::Bruggeman {
            eps_particle: 0.5,
            eps_gas: 1.0,
        },
    ];
    for p in bad_perm {
        let r = ElectrostaticsModel::new(grid(), config(p, Backend::Cg, 1e-10));
        assert!(
            matches!(r, Err(ElectrostaticsError::InvalidPermittivity(_))),
            "{p:?}"
        );
    }
    for cfg in [
        config(PermittivityModel::LinearFit, Backend::Cg, 0.0),
        config(PermittivityModel::LinearFit, Backend::Cg, f64::NAN),
        ElectrostaticsConfig {
            max_iterations: 0,
            ..ElectrostaticsConfig::default()
        },
        ElectrostaticsConfig {
            skip_tolerance: -1.0,
            ..ElectrostaticsConfig::default()
        },
    ] {
        assert!(matches!(
            ElectrostaticsModel::new(grid(), cfg),
            Err(ElectrostaticsError::InvalidConfig(_))
        ));
    }
    // No grounded wall anywhere: the potential is undetermined.
    let open = Boundaries {
        west: BoundaryKind::Symmetry,
        east: BoundaryKind::Symmetry,
        south: BoundaryKind::Inlet,
        north: BoundaryKind::Outlet,
    };
    let g = Grid::uniform(Geometry::Planar, 4, 4, 0.1, 0.1, open).unwrap();
    assert!(matches!(
        ElectrostaticsModel::new(g, ElectrostaticsConfig::default()),
        Err(ElectrostaticsError::InvalidConfig(_))
    ));
}

#[test]
fn an_unconverged_solve_is_an_error_and_keeps_the_old_potential() {
    let g = Grid::uniform(Geometry::Planar, 30, 30, 0.1, 0.1, Boundaries::closed_box()).unwrap();
    let n = g.n_cells();
    let cfg = ElectrostaticsConfig {
        max_iterations: 3,
        ..config(PermittivityModel::LinearFit, Backend::Cg, 1e-12)
    };
    let mut m = ElectrostaticsModel::new(g, cfg).unwrap();
    let r = m.solve(&[vec![0.4; n]], &[vec![-1e-4; n]]);
    assert!(matches!(r, Err(ElectrostaticsError::Solver(_))), "{r:?}");
    assert!(m.state().phi.iter().all(|p| *p == 0.0));
}

/// A charge so large that the solve or its result overflows f64 is an
/// error naming the quantity (never phi = 0 with a NaN residual), on every
/// backend; the state stays that of the last good solve, so the next
/// solve with sane inputs warm-starts as before.
#[test]
fn overflowing_charge_is_an_error_and_keeps_the_state() {
    let n = 20;
    let alpha = vec![vec![0.3; n]];
    for backend in [
        Backend::Multigrid,
        Backend::MultigridCg,
        Backend::Cg,
        Backend::Direct,
    ] {
        let cfg = ElectrostaticsConfig {
            backend,
            ..ElectrostaticsConfig::default()
        };
        let mut m = ElectrostaticsModel::new(grid(), cfg).unwrap();
        m.solve(&alpha, &[vec![-1e-4; n]]).unwrap();
        let good = m.state().clone();
        // 1e200: the right-hand side's squares overflow; 1e152: phi is
        // about 1e160 V, so the force q alpha E overflows (or, with MG-PCG,
        // already the preconditioned residual's inner products).
        for (q, what) in [(1e200, "right-hand side"), (1e152, "force F_")] {
            let r = m.solve(&alpha, &[vec![q; n]]);
            match r {
                Err(ElectrostaticsError::NonFinite(msg)) => {
                    assert!(msg.contains(what), "{backend:?}, q = {q}: {msg}")
                }
                Err(ElectrostaticsError::Solver(solver::SolverError::InvalidValue(msg)))
                    if q < 1e200 =>
                {
                    assert!(msg.contains("too large for f64"), "{backend:?}: {msg}")
                }
                other => panic!("{backend:?}, q = {q:e}: expected NonFinite, got {other:?}"),
            }
            assert_eq!(m.state(), &good, "{backend:?}, q = {q}: state changed");
        }
    }
}
