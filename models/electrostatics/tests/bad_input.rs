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
    assert!(m.solve(&[vec![0.2; n]], &[qq]).is_err());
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
