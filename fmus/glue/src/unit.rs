//! The co-simulation unit interface every physics unit implements.
//!
//! The same trait is used inside an FMU (behind the fmi3 C entry points) and
//! natively by the orchestrator, so the FMU and native backends run the same
//! code. Life cycle (mirrors FMI 3.0 Co-Simulation):
//!
//! 1. `U::default()`-like construction with built-in defaults equal to the XML
//!    start values;
//! 2. `set_*` of structural parameters and parameters (configuration);
//! 3. [`CoSimUnit::enter_initialization`]: structural parameters are now fixed,
//!    arrays are allocated; inputs and tunable parameters may be set;
//! 4. [`CoSimUnit::exit_initialization`]: outputs become valid;
//! 5. repeated `set` inputs / [`CoSimUnit::do_step`] / `get` outputs;
//! 6. state save/restore with [`CoSimUnit::serialize_state`] /
//!    [`CoSimUnit::deserialize_state`] at any point after initialization.

use crate::error::UnitError;
use crate::variable::{ValueRef, Variable};

/// Static facts about a unit, for modelDescription.xml and scene checks.
#[derive(Debug, Clone, PartialEq)]
pub struct UnitInfo {
    /// Model name, e.g. "electrostatics".
    pub model_name: String,
    /// FMI instantiation token (a fixed GUID-like string per model version).
    pub instantiation_token: String,
    /// One-line description.
    pub description: String,
    /// Default communication step [s].
    pub default_step: f64,
    /// Every variable, in value-reference order.
    pub variables: Vec<Variable>,
}

/// What a step did, beyond its outputs.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepReport {
    /// True when the unit decided its inputs changed less than its tolerance
    /// and reused the previous solution instead of solving again.
    pub skipped: bool,
}

/// A physics model as a co-simulation unit.
pub trait CoSimUnit: Send {
    /// The variable table and model facts. Array lengths follow from the
    /// `dimensions` and the current structural parameter values.
    fn info(&self) -> UnitInfo;

    /// Sets Float64 variables (scalars have length 1; arrays row-major).
    fn set_float64(&mut self, vr: ValueRef, values: &[f64]) -> Result<(), UnitError>;
    /// Reads Float64 variables into `out` (must have the variable's length).
    fn get_float64(&self, vr: ValueRef, out: &mut [f64]) -> Result<(), UnitError>;
    /// Sets a UInt64 variable (structural parameters: grid sizes, phase counts).
    fn set_uint64(&mut self, vr: ValueRef, value: u64) -> Result<(), UnitError>;
    /// Reads a UInt64 variable.
    fn get_uint64(&self, vr: ValueRef) -> Result<u64, UnitError>;
    /// Sets a Boolean variable. Default: no Boolean variables.
    fn set_boolean(&mut self, vr: ValueRef, _value: bool) -> Result<(), UnitError> {
        Err(UnitError::UnknownValueReference(vr))
    }
    /// Reads a Boolean variable. Default: no Boolean variables.
    fn get_boolean(&self, vr: ValueRef) -> Result<bool, UnitError> {
        Err(UnitError::UnknownValueReference(vr))
    }

    /// Structural parameters and parameters are final: validate them and
    /// allocate the model. `start_time` in s.
    fn enter_initialization(&mut self, start_time: f64) -> Result<(), UnitError>;
    /// Inputs are set: compute the initial outputs. Default: nothing to
    /// do (a unit whose outputs follow from its state alone).
    fn exit_initialization(&mut self) -> Result<(), UnitError> {
        Ok(())
    }
    /// Advances from `t` to `t + dt` [s] with the inputs as currently set.
    /// On error the unit's state must be unchanged or restorable from a saved
    /// state (the orchestrator retries smaller from a saved state).
    fn do_step(&mut self, t: f64, dt: f64) -> Result<StepReport, UnitError>;

    /// Estimated bytes the unit holds once initialized with the structural
    /// parameter values `size(vr)` (its arrays, model and solver work
    /// space). [`crate::Instance`] checks it against the memory budget
    /// ([`crate::memory_budget`]) before a structural parameter changes and
    /// when initialization starts. Default:
    /// [`crate::memory_budget::DEFAULT_WORKING_SET_FACTOR`] times the
    /// declared Float64 variables; a unit that knows better overrides it.
    fn memory_need(&self, size: &dyn Fn(ValueRef) -> Option<u64>) -> u64 {
        crate::memory_budget::declared_bytes(&self.info(), size)
            .saturating_mul(crate::memory_budget::DEFAULT_WORKING_SET_FACTOR)
    }

    /// The complete internal state (everything `do_step` depends on), as bytes.
    fn serialize_state(&self) -> Vec<u8>;
    /// Restores a state produced by [`CoSimUnit::serialize_state`] of a unit
    /// with the same structural parameters.
    fn deserialize_state(&mut self, state: &[u8]) -> Result<(), UnitError>;
}

/// A boxed unit is a unit (so [`crate::Instance`] can wrap any unit chosen at
/// run time, as the orchestrator's native backend does).
impl CoSimUnit for Box<dyn CoSimUnit> {
    fn info(&self) -> UnitInfo {
        (**self).info()
    }
    fn set_float64(&mut self, vr: ValueRef, values: &[f64]) -> Result<(), UnitError> {
        (**self).set_float64(vr, values)
    }
    fn get_float64(&self, vr: ValueRef, out: &mut [f64]) -> Result<(), UnitError> {
        (**self).get_float64(vr, out)
    }
    fn set_uint64(&mut self, vr: ValueRef, value: u64) -> Result<(), UnitError> {
        (**self).set_uint64(vr, value)
    }
    fn get_uint64(&self, vr: ValueRef) -> Result<u64, UnitError> {
        (**self).get_uint64(vr)
    }
    fn set_boolean(&mut self, vr: ValueRef, value: bool) -> Result<(), UnitError> {
        (**self).set_boolean(vr, value)
    }
    fn get_boolean(&self, vr: ValueRef) -> Result<bool, UnitError> {
        (**self).get_boolean(vr)
    }
    fn enter_initialization(&mut self, start_time: f64) -> Result<(), UnitError> {
        (**self).enter_initialization(start_time)
    }
    fn exit_initialization(&mut self) -> Result<(), UnitError> {
        (**self).exit_initialization()
    }
    fn do_step(&mut self, t: f64, dt: f64) -> Result<StepReport, UnitError> {
        (**self).do_step(t, dt)
    }
    fn memory_need(&self, size: &dyn Fn(ValueRef) -> Option<u64>) -> u64 {
        (**self).memory_need(size)
    }
    fn serialize_state(&self) -> Vec<u8> {
        (**self).serialize_state()
    }
    fn deserialize_state(&mut self, state: &[u8]) -> Result<(), UnitError> {
        (**self).deserialize_state(state)
    }
}
