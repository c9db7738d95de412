//! The skip tolerance (reuse phi while the inputs barely change), the warm
//! start, and saving / restoring the state.

mod common;

use common::{cells, config};
use electrostatics::{Backend, ElectrostaticsConfig, ElectrostaticsModel, PermittivityModel};
use solver::{Boundaries, Geometry, Grid};

fn setup() -> (Grid, Vec<f64>, Vec<f64>, ElectrostaticsConfig) {
    let g = Grid::uniform(Geometry::Planar, 20, 50, 0.1, 0.5, Boundaries::column()).unwrap();
    let a = cells(&g, |x, z| if z < 0.247 { 0.4 + 0.1 * x } else { 0.0 });
    let q = vec![-5.5e-4; g.n_cells()];
    let cfg = ElectrostaticsConfig {
        skip_tolerance: 1e-6,
        ..config(
            PermittivityModel::bruggeman_glass_in_air(),
            Backend::Cg,
            1e-10,
        )
    };
    (g, a, q, cfg)
}

#[test]
fn small_changes_are_skipped_large_ones_solved() {
    let (g, a, q, cfg) = setup();
    let mut m = ElectrostaticsModel::new(g, cfg).unwrap();
    let first = m.solve(&[&a], &[&q]).unwrap().clone();
    assert!(!first.diagnostics.skipped);
    assert!(first.diagnostics.iterations > 0);
    assert!(first.diagnostics.input_change.is_infinite());

    // Same inputs: skipped, same potential, zero iterations.
    let again = m.solve(&[&a], &[&q]).unwrap().clone();
    assert!(again.diagnostics.skipped);
    assert_eq!(again.diagnostics.iterations, 0);
    assert_eq!(again.phi, first.phi);

    // A 1e-8 relative change of the charge: still skipped, but the force uses
    // the new charge (F = q alpha E with the reused E).
    let q2: Vec<f64> = q.iter().map(|v| v * (1.0 + 1e-8)).collect();
    let s = m.solve(&[&a], &[&q2]).unwrap();
    assert!(s.diagnostics.skipped);
    assert!(s.diagnostics.input_change > 0.0 && s.diagnostics.input_change <= 1e-6);
    let p = 5;
    let expect = q2[p] * a[p] * s.field.ex.as_slice()[p];
    assert_eq!(s.forces[0].fx[p], expect);

    // A 1e-3 change: solved again, warm-started, phi scales with the charge.
    let q3: Vec<f64> = q.iter().map(|v| v * 1.001).collect();
    let s = m.solve(&[&a], &[&q3]).unwrap();
    assert!(!s.diagnostics.skipped);
    assert!(s.diagnostics.iterations > 0);
    assert!(
        s.diagnostics.iterations < first.diagnostics.iterations,
        "warm start did not help"
    );
    for (p3, p1) in s.phi.iter().zip(&first.phi) {
        assert!((p3 - 1.001 * p1).abs() < 1e-7 * p1.abs().max(1.0));
    }
}

#[test]
fn restored_state_reproduces_the_run() {
    let (g, a, q, cfg) = setup();
    let mut m1 = ElectrostaticsModel::new(g.clone(), cfg.clone()).unwrap();
    let s1 = m1.solve(&[&a], &[&q]).unwrap().clone();
    let saved = m1.state().clone();
    assert_eq!(saved.phi, s1.phi);

    let mut m2 = ElectrostaticsModel::new(g.clone(), cfg).unwrap();
    m2.set_state(saved.clone()).unwrap();
    let s2 = m2.solve(&[&a], &[&q]).unwrap();
    assert!(s2.diagnostics.skipped);
    assert_eq!(s2.phi, s1.phi);
    assert_eq!(s2.forces, s1.forces);

    // Without skipping, the restored phi is a converged warm start: no iterations.
    let mut m3 = ElectrostaticsModel::new(
        g,
        config(
            PermittivityModel::bruggeman_glass_in_air(),
            Backend::Cg,
            1e-10,
        ),
    )
    .unwrap();
    m3.set_state(saved.clone()).unwrap();
    let s3 = m3.solve(&[&a], &[&q]).unwrap();
    assert!(!s3.diagnostics.skipped);
    assert_eq!(s3.diagnostics.iterations, 0);

    // A state of the wrong size or with NaN is refused.
    let mut bad = saved.clone();
    bad.phi.pop();
    assert!(matches!(
        m3.set_state(bad),
        Err(e) if e.to_string().contains("invalid electrostatics input: state arrays do not")
    ));
    let mut bad = saved;
    bad.phi[0] = f64::NAN;
    assert!(matches!(
        m3.set_state(bad),
        Err(e) if e.to_string().contains("invalid electrostatics input: state contains NaN or")
    ));
}

#[test]
fn uncharged_bed_has_zero_potential_without_a_solve() {
    let (g, a, _, cfg) = setup();
    let mut m = ElectrostaticsModel::new(g.clone(), cfg).unwrap();
    let s = m.solve(&[&a], &[vec![0.0; g.n_cells()]]).unwrap();
    assert!(s.phi.iter().all(|p| *p == 0.0));
    assert_eq!(s.diagnostics.iterations, 0);
    assert_eq!(s.diagnostics.gauss_residual, 0.0);
    assert_eq!(s.wall.max_abs(), 0.0);
    // No phases at all is pure gas.
    let none: [Vec<f64>; 0] = [];
    let s = m.solve(&none, &none).unwrap();
    assert!(s.phi.iter().all(|p| *p == 0.0));
}
