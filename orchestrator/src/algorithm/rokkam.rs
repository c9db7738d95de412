//! The Rokkam algorithm (physics.md sec. 2): ordered Gauss-Seidel. In one
//! macro step the due units step in the scene's order, each setting its inputs
//! from the newest values in the exchange and publishing its outputs before
//! the next unit steps. With the order cfd, tribocharging, electrostatics:
//! the CFD step gives the volume fractions, the charges follow, Poisson is
//! solved with both, and the force (a `lagged` connection back to the CFD
//! unit) is applied in the next CFD step.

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
        if !due[i] {
            continue;
        }
        u.write_inputs(exchange)
            .map_err(|e| StepFailure { unit: i, error: e })?;
        u.step(end).map_err(|e| StepFailure { unit: i, error: e })?;
        u.read_outputs(exchange)
            .map_err(|e| StepFailure { unit: i, error: e })?;
    }
    Ok(())
}
