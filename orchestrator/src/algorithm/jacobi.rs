//! The Jacobi algorithm: every due unit reads the outputs of the previous
//! exchange (all inputs are set before any unit steps), then all step, then
//! all publish. Order does not change the result.

use super::exchange::Exchange;
use super::simulation::{StepFailure, UnitRuntime};
use crate::time::Ticks;

/// One macro step ending at `end`; `due[i]` says which units step.
pub fn macro_step(
    units: &mut [UnitRuntime],
    exchange: &mut Exchange,
    due: &[bool],
    end: Ticks,
) -> Result<(), StepFailure> {
    for (i, u) in units.iter_mut().enumerate() {
        if due[i] {
            u.write_inputs(exchange)
                .map_err(|e| StepFailure { unit: i, error: e })?;
        }
    }
    for (i, u) in units.iter_mut().enumerate() {
        if due[i] {
            u.step(end).map_err(|e| StepFailure { unit: i, error: e })?;
        }
    }
    for (i, u) in units.iter_mut().enumerate() {
        if due[i] {
            u.read_outputs(exchange)
                .map_err(|e| StepFailure { unit: i, error: e })?;
        }
    }
    Ok(())
}
