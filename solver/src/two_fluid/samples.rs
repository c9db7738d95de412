//! Real pressure-correction systems of scene A's bed (cases.md: 0.1 x 0.5 m
//! planar column, MGB at a_s 0.4164 to 0.247 m, U0 0.1417 m/s, the +-1 %
//! seeded a_s noise), for the linear-solver benches and tests (issue 9,
//! item 3): what the CFD's pressure solve really meets, beside the synthetic
//! fields of [`crate::linear::bubbling_bed`].

use super::config::{ClosureUpdate, TwoFluidConfig};
use super::error::TwoFluidError;
use super::model::{InitialState, TwoFluidModel};
use crate::boundary::Boundaries;
use crate::grid::{Geometry, Grid};
use crate::operators::DiffusionOperator;

/// One sampled system `A p' = b` of the last outer iteration of the step
/// that reached `time`.
#[derive(Debug, Clone)]
pub struct PressureSample {
    /// Simulated time of the sample [s].
    pub time: f64,
    /// The operator (face coefficients `A_f sum_k a_k d_k / dist`, Neumann
    /// on walls and inlet, p' = 0 at the outlet).
    pub operator: DiffusionOperator,
    /// Its right-hand side, minus the net volume outflow [m^3/s].
    pub rhs: Vec<f64>,
}

impl PressureSample {
    /// The largest ratio between the transmissibilities of two faces of
    /// one cell (boundary faces without a neighbour left out): how sharply
    /// the coefficients jump.
    pub fn cell_contrast(&self) -> f64 {
        let op = &self.operator;
        (0..op.len())
            .map(|p| {
                let t = [op.west[p], op.east[p], op.south[p], op.north[p]];
                let hi = t.iter().fold(0.0f64, |m, v| m.max(*v));
                let lo = t
                    .iter()
                    .filter(|v| **v > 0.0)
                    .fold(f64::INFINITY, |m, v| m.min(*v));
                if hi > 0.0 {
                    hi / lo
                } else {
                    1.0
                }
            })
            .fold(1.0, f64::max)
    }
}

/// Runs scene A's bed (default closures, but every closure re-evaluated in
/// every outer iteration, `ClosureUpdate::EveryIteration`, so that the
/// sampled systems stay those the multigrid benches and tests were measured
/// on when the CFD's default moved on) on `nx x nz` cells and takes the
/// pressure-correction system at each of `times` [s] (positive,
/// increasing; anything else is an input error naming `times`).
pub fn scene_a_pressure_samples(
    nx: usize,
    nz: usize,
    times: &[f64],
) -> Result<Vec<PressureSample>, TwoFluidError> {
    let increasing = times.windows(2).all(|w| w[0] < w[1]);
    if !(times.first().is_none_or(|t| *t > 0.0) && increasing) {
        return Err(TwoFluidError::input(
            "times",
            format!("sample times must be positive and increasing, got {times:?}"),
        ));
    }
    let grid = Grid::uniform(Geometry::Planar, nx, nz, 0.1, 0.5, Boundaries::column())?;
    let init = InitialState::layered(&grid, &[0.4164], 0.247, 1e-4).with_noise(1, 0.01);
    let mut cfg = TwoFluidConfig::bubbling_bed();
    cfg.outer.closure_update = ClosureUpdate::EveryIteration;
    let mut model = TwoFluidModel::new(grid, cfg, init)?;
    let mut out = Vec::with_capacity(times.len());
    for &t in times {
        while model.time() < t {
            model.step(t - model.time())?;
        }
        let (op, rhs) = model
            .pressure_correction_system()
            .expect("a step solved a pressure correction");
        out.push(PressureSample {
            time: model.time(),
            operator: op.clone(),
            rhs: rhs.to_vec(),
        });
    }
    Ok(out)
}
