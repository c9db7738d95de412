//! What a master algorithm's macro step works on, and the pass over the due
//! units that [`super::rokkam`] and [`super::jacobi`] are made of.

use super::exchange::Exchange;
use super::simulation::{StepFailure, UnitRuntime};
use crate::time::Ticks;
use fmu_glue::UnitError;

/// One macro step: the units in stepping order, the values between them,
/// which units step (`due[i]`), and the end of the step.
pub struct MacroStep<'a> {
    pub units: &'a mut [UnitRuntime],
    pub exchange: &'a mut Exchange,
    pub due: &'a [bool],
    pub end: Ticks,
}

/// Calls `f` on each due unit in order; the first error stops the pass and
/// names its unit.
pub fn each_due(
    units: &mut [UnitRuntime],
    due: &[bool],
    mut f: impl FnMut(&mut UnitRuntime) -> Result<(), UnitError>,
) -> Result<(), StepFailure> {
    for (i, u) in units.iter_mut().enumerate() {
        if due[i] {
            f(u).map_err(|error| StepFailure { unit: i, error })?;
        }
    }
    Ok(())
}
