//! How the orchestrator reaches a unit: one [`Unit`] trait, two backends.
//!
//! - [`native::NativeUnit`]: a `Box<dyn CoSimUnit>` in-process (the same code the
//!   FMU wraps, for tests and overhead measurements);
//! - [`fmu::FmuUnit`]: a .fmu file loaded through the `fmi` crate;
//! - [`configure`]: setting a unit's parameters from its plan, in the one
//!   order `check` and the run share;
//! - [`mock`]: small units with known behaviour that make the orchestrator
//!   testable without any physics unit (libcosim's habit).
//!
//! Unlike `CoSimUnit`, [`Unit`] is not `Send`: an FMU instance must live on the
//! thread that created it, and the orchestrator steps every unit on one thread.

pub mod configure;
pub mod fmu;
pub mod mock;
pub mod native;
pub mod registry;

use fmu_glue::{StepReport, UnitError, UnitInfo, ValueRef};

/// A unit as the master algorithm sees it (FMI 3.0 Co-Simulation life cycle,
/// see `fmu_glue::unit`).
pub trait Unit {
    /// The variable table and model facts (array lengths from the current
    /// structural parameters).
    fn info(&self) -> &UnitInfo;
    /// Sets Float64 variables (scalars have length 1; arrays row-major).
    fn set_float64(&mut self, vr: ValueRef, values: &[f64]) -> Result<(), UnitError>;
    /// Reads Float64 variables into `out`.
    fn get_float64(&mut self, vr: ValueRef, out: &mut [f64]) -> Result<(), UnitError>;
    /// Sets a UInt64 variable.
    fn set_uint64(&mut self, vr: ValueRef, value: u64) -> Result<(), UnitError>;
    /// Sets a Boolean variable.
    fn set_boolean(&mut self, vr: ValueRef, value: bool) -> Result<(), UnitError>;
    /// Enters initialization mode at `start_time` [s].
    fn enter_initialization(&mut self, start_time: f64) -> Result<(), UnitError>;
    /// Leaves initialization mode: outputs become valid.
    fn exit_initialization(&mut self) -> Result<(), UnitError>;
    /// Advances from `t` to `t + dt` [s].
    fn do_step(&mut self, t: f64, dt: f64) -> Result<StepReport, UnitError>;
    /// The complete internal state, as bytes.
    fn save_state(&mut self) -> Result<Vec<u8>, UnitError>;
    /// Restores a state from [`Unit::save_state`].
    fn restore_state(&mut self, state: &[u8]) -> Result<(), UnitError>;
    /// Refreshes [`Unit::info`] after structural parameters changed.
    fn refresh_info(&mut self);
}

use crate::error::RunError;
use crate::scene::plan::{UnitPlan, UnitSource};
use registry::Registry;

/// Creates a unit of a plan (not yet configured). The unit lives on the
/// calling thread.
pub fn instantiate(plan: &UnitPlan, registry: &Registry) -> Result<Box<dyn Unit>, RunError> {
    match &plan.source {
        UnitSource::Native(model) => {
            let ctor = registry.get(model).ok_or_else(|| RunError::Fmu {
                unit: plan.name.clone(),
                message: format!("native unit '{model}' is not in the registry"),
            })?;
            Ok(Box::new(native::NativeUnit::new(ctor())))
        }
        UnitSource::Fmu(path) => Ok(Box::new(fmu::FmuUnit::load(path, &plan.name)?)),
    }
}
