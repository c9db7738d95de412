//! The linear backend is a choice, not a different answer: multigrid,
//! multigrid-preconditioned CG and plain CG agree with the faer direct solve to
//! 1e-9 relative on the same electrostatics problem (a bed surface with an
//! eps_m jump, planar and axisymmetric, non-power-of-two grids).
//!
//! Run: `cargo test --release -p electrostatics --test backends -- --nocapture`

mod common;

use common::{cells, config};
use electrostatics::{Backend, ElectrostaticsModel, PermittivityModel};
use solver::{Boundaries, Geometry, Grid};

fn relative_max_difference(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

fn compare(geometry: Geometry, boundaries: Boundaries, nx: usize, nz: usize, lx: f64) {
    let g = Grid::uniform(geometry, nx, nz, lx, 0.5, boundaries).unwrap();
    let alpha = cells(&g, |x, z| {
        if z < 0.247 {
            0.4164 + 0.1 * (x / lx - 0.5)
        } else {
            0.0
        }
    });
    let q = cells(&g, |x, _| -5.5e-4 * (1.0 + x / lx));
    let solve = |backend: Backend| {
        let mut m = ElectrostaticsModel::new(
            g.clone(),
            config(PermittivityModel::LinearFit, backend, 1e-12),
        )
        .unwrap();
        m.solve(&[&alpha], &[&q]).unwrap().clone()
    };
    let direct = solve(Backend::Direct);
    assert!(direct.diagnostics.gauss_residual < 1e-9);
    for backend in [Backend::Multigrid, Backend::MultigridCg, Backend::Cg] {
        let s = solve(backend);
        let diff = relative_max_difference(&s.phi, &direct.phi);
        let wall = relative_max_difference(
            &s.wall.faces.iter().map(|f| f.e_normal).collect::<Vec<_>>(),
            &direct
                .wall
                .faces
                .iter()
                .map(|f| f.e_normal)
                .collect::<Vec<_>>(),
        );
        println!(
            "{geometry:?} {nx}x{nz}: {} ({} it) vs {}: max |dphi|/max|phi| = {diff:.2e}, wall E.n {wall:.2e}",
            s.diagnostics.method, s.diagnostics.iterations, direct.diagnostics.method
        );
        assert!(diff < 1e-9, "{backend:?}: {diff:e}");
        assert!(wall < 1e-9, "{backend:?}: wall field {wall:e}");
        assert!(s.diagnostics.gauss_residual < 1e-9);
    }
}

#[test]
fn backends_agree_on_a_planar_bed() {
    compare(Geometry::Planar, Boundaries::column(), 37, 141, 0.1);
}

#[test]
fn backends_agree_on_an_axisymmetric_bed() {
    compare(
        Geometry::Axisymmetric,
        Boundaries::axisymmetric_column(),
        24,
        96,
        0.05,
    );
}
