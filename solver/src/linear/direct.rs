//! faer sparse direct solve (placeholder: to be implemented, see issue 2).

use super::{LinearSolver, SolveOptions, SolveStats};
use crate::error::SolverError;
use crate::operators::DiffusionOperator;

/// Sparse Cholesky of the assembled operator.
#[derive(Default)]
pub struct Direct {}

impl Direct {
    /// A new direct solver.
    pub fn new() -> Self {
        Self {}
    }
}

impl LinearSolver for Direct {
    fn name(&self) -> String {
        "faer-cholesky".into()
    }
    fn solve(
        &mut self,
        _op: &DiffusionOperator,
        _b: &[f64],
        _x: &mut [f64],
        _opts: &SolveOptions,
    ) -> Result<SolveStats, SolverError> {
        Err(SolverError::InvalidValue(
            "direct solver not implemented yet".into(),
        ))
    }
}
