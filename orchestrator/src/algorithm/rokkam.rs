//! The Rokkam algorithm (physics.md sec. 2): ordered Gauss-Seidel. In one
//! macro step the due units step in the scene's order, each setting its inputs
//! from the newest values in the exchange and publishing its outputs before
//! the next unit steps. With the order cfd, tribocharging, electrostatics:
//! the CFD step gives the volume fractions, the charges follow, Poisson is
//! solved with both, and the force (a `lagged` connection back to the CFD
//! unit) is applied in the next CFD step.

use super::macro_step::{each_due, MacroStep};
use super::simulation::StepFailure;

/// One macro step: each due unit in turn reads the newest values, steps and
/// publishes.
pub fn macro_step(s: MacroStep<'_>) -> Result<(), StepFailure> {
    each_due(s.units, s.due, |u| {
        u.write_inputs(s.exchange)?;
        u.step(s.end)?;
        u.read_outputs(s.exchange)
    })
}
