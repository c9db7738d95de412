//! Helpers shared by the electrostatics integration tests.
#![allow(dead_code)]

use electrostatics::{
    Backend, ElectrostaticsConfig, ElectrostaticsModel, ElectrostaticsSolution, PermittivityModel,
};
use solver::Grid;

/// A config with an explicit backend and a tight tolerance.
pub fn config(
    permittivity: PermittivityModel,
    backend: Backend,
    rel_tol: f64,
) -> ElectrostaticsConfig {
    ElectrostaticsConfig {
        permittivity,
        backend,
        rel_tol,
        max_iterations: 100_000,
        skip_tolerance: 0.0,
        wall: electrostatics::WallModel::Grounded,
    }
}

/// Solves one phase with per-cell alpha and q on `grid`.
pub fn solve_one_phase(
    grid: &Grid,
    cfg: ElectrostaticsConfig,
    alpha: Vec<f64>,
    q: Vec<f64>,
) -> ElectrostaticsSolution {
    let mut m = ElectrostaticsModel::new(grid.clone(), cfg).unwrap();
    m.solve(&[alpha], &[q]).unwrap().clone()
}

/// Cell values of `f(x, z)` in row-major order.
pub fn cells(grid: &Grid, f: impl Fn(f64, f64) -> f64) -> Vec<f64> {
    let mut v = Vec::with_capacity(grid.n_cells());
    for k in 0..grid.nz() {
        for i in 0..grid.nx() {
            v.push(f(grid.xc(i), grid.zc(k)));
        }
    }
    v
}

/// (volume-weighted L2, max) norms of `a - b`.
pub fn error_norms(grid: &Grid, a: &[f64], b: &[f64]) -> (f64, f64) {
    let (mut s, mut vol, mut mx) = (0.0, 0.0, 0.0f64);
    for k in 0..grid.nz() {
        for i in 0..grid.nx() {
            let p = grid.idx(i, k);
            let e = a[p] - b[p];
            let v = grid.cell_volume(i, k);
            s += e * e * v;
            vol += v;
            mx = mx.max(e.abs());
        }
    }
    ((s / vol).sqrt(), mx)
}

/// Observed orders log2(e_n / e_2n) of a sequence of errors on grids refined by 2.
pub fn orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}
