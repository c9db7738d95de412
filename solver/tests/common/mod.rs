//! Set-ups shared by the two-fluid integration tests (a module of each test
//! crate that declares `mod common;`, not a test of its own).

use solver::two_fluid::{InitialState, TwoFluidConfig};
use solver::{Boundaries, Geometry, Grid};

/// The gas-only lid-driven cavity at Re = rho U L / mu = 100: the unit
/// square in a closed box on `n` x `n` cells, gas of density 1 kg/m^3 and
/// viscosity 0.01 Pa s, lid at 1 m/s, no gravity, no inlet, no solids. The
/// time step and the outer iterations are the caller's to set.
pub fn re100_cavity(n: usize) -> (Grid, TwoFluidConfig, InitialState) {
    let grid = Grid::uniform(Geometry::Planar, n, n, 1.0, 1.0, Boundaries::closed_box()).unwrap();
    let mut cfg = TwoFluidConfig::bubbling_bed();
    cfg.solids.clear();
    cfg.inlet = None;
    cfg.gravity = 0.0;
    cfg.gas.density = 1.0;
    cfg.gas.viscosity = 0.01;
    cfg.lid_velocity = 1.0;
    let init = InitialState {
        alpha_s: vec![],
        theta: vec![],
    };
    (grid, cfg, init)
}
