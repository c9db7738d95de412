//! Geometric multigrid (placeholder: to be implemented, see issue 2).

use super::{LinearSolver, SolveOptions, SolveStats};
use crate::error::SolverError;
use crate::operators::DiffusionOperator;

/// Multigrid settings.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MultigridConfig {}

/// Geometric multigrid solver.
pub struct Multigrid {
    #[allow(dead_code)]
    config: MultigridConfig,
}

impl Multigrid {
    /// A solver with the given settings.
    pub fn new(config: MultigridConfig) -> Self {
        Self { config }
    }
    /// One V-cycle from `z = 0` applied to `r` (preconditioner use).
    pub fn precondition(
        &mut self,
        _op: &DiffusionOperator,
        r: &[f64],
        z: &mut [f64],
    ) -> Result<(), SolverError> {
        z.copy_from_slice(r);
        Err(SolverError::InvalidValue(
            "multigrid not implemented yet".into(),
        ))
    }
}

impl LinearSolver for Multigrid {
    fn name(&self) -> String {
        "multigrid".into()
    }
    fn solve(
        &mut self,
        _op: &DiffusionOperator,
        _b: &[f64],
        _x: &mut [f64],
        _opts: &SolveOptions,
    ) -> Result<SolveStats, SolverError> {
        Err(SolverError::InvalidValue(
            "multigrid not implemented yet".into(),
        ))
    }
}
