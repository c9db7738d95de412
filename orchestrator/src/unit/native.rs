//! The native backend: a `CoSimUnit` called in-process.

use super::Unit;
use fmu_glue::{CoSimUnit, StepReport, UnitError, UnitInfo, ValueRef};

/// A `CoSimUnit` run in-process.
pub struct NativeUnit {
    inner: Box<dyn CoSimUnit>,
    info: UnitInfo,
}

impl NativeUnit {
    /// Wraps a unit.
    pub fn new(inner: Box<dyn CoSimUnit>) -> Self {
        let info = inner.info();
        Self { inner, info }
    }
}

impl Unit for NativeUnit {
    fn info(&self) -> &UnitInfo {
        &self.info
    }
    fn set_float64(&mut self, vr: ValueRef, values: &[f64]) -> Result<(), UnitError> {
        self.inner.set_float64(vr, values)
    }
    fn get_float64(&mut self, vr: ValueRef, out: &mut [f64]) -> Result<(), UnitError> {
        self.inner.get_float64(vr, out)
    }
    fn set_uint64(&mut self, vr: ValueRef, value: u64) -> Result<(), UnitError> {
        self.inner.set_uint64(vr, value)
    }
    fn set_boolean(&mut self, vr: ValueRef, value: bool) -> Result<(), UnitError> {
        self.inner.set_boolean(vr, value)
    }
    fn enter_initialization(&mut self, start_time: f64) -> Result<(), UnitError> {
        self.inner.enter_initialization(start_time)?;
        self.info = self.inner.info();
        Ok(())
    }
    fn exit_initialization(&mut self) -> Result<(), UnitError> {
        self.inner.exit_initialization()
    }
    fn do_step(&mut self, t: f64, dt: f64) -> Result<StepReport, UnitError> {
        self.inner.do_step(t, dt)
    }
    fn save_state(&mut self) -> Result<Vec<u8>, UnitError> {
        Ok(self.inner.serialize_state())
    }
    fn restore_state(&mut self, state: &[u8]) -> Result<(), UnitError> {
        self.inner.deserialize_state(state)
    }
    fn refresh_info(&mut self) {
        self.info = self.inner.info();
    }
}
