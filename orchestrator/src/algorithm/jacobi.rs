//! The Jacobi algorithm: every due unit reads the outputs of the previous
//! exchange (all inputs are set before any unit steps), then all step, then
//! all publish. Order does not change the result.

use super::macro_step::{each_due, MacroStep};
use super::simulation::StepFailure;

/// One macro step: all due units read, then all step, then all publish.
pub fn macro_step(s: MacroStep<'_>) -> Result<(), StepFailure> {
    each_due(s.units, s.due, |u| u.write_inputs(s.exchange))?;
    each_due(s.units, s.due, |u| u.step(s.end))?;
    each_due(s.units, s.due, |u| u.read_outputs(s.exchange))
}
