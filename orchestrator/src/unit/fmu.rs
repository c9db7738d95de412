//! The FMU backend: a .fmu loaded through the `fmi` crate (FMI 3.0).

use fmu_glue::UnitInfo;
use std::path::Path;

/// Reads an FMU's variable table (modelDescription.xml) without instantiating it.
pub fn describe(path: &Path) -> Result<UnitInfo, String> {
    Err(format!(
        "{}: the fmu backend is not built yet",
        path.display()
    ))
}

use super::Unit;
use crate::error::RunError;
use fmu_glue::{StepReport, UnitError, ValueRef};

/// An FMU instance (placeholder).
pub struct FmuUnit {
    info: UnitInfo,
}

impl FmuUnit {
    /// Loads an FMU.
    pub fn load(path: &Path, name: &str) -> Result<Self, RunError> {
        Err(RunError::Fmu {
            unit: name.to_string(),
            message: describe(path).err().unwrap_or_default(),
        })
    }
}

impl Unit for FmuUnit {
    fn info(&self) -> &UnitInfo {
        &self.info
    }
    fn set_float64(&mut self, vr: ValueRef, _values: &[f64]) -> Result<(), UnitError> {
        Err(UnitError::UnknownValueReference(vr))
    }
    fn get_float64(&mut self, vr: ValueRef, _out: &mut [f64]) -> Result<(), UnitError> {
        Err(UnitError::UnknownValueReference(vr))
    }
    fn set_uint64(&mut self, vr: ValueRef, _value: u64) -> Result<(), UnitError> {
        Err(UnitError::UnknownValueReference(vr))
    }
    fn set_boolean(&mut self, vr: ValueRef, _value: bool) -> Result<(), UnitError> {
        Err(UnitError::UnknownValueReference(vr))
    }
    fn enter_initialization(&mut self, _start_time: f64) -> Result<(), UnitError> {
        Ok(())
    }
    fn exit_initialization(&mut self) -> Result<(), UnitError> {
        Ok(())
    }
    fn do_step(&mut self, _t: f64, _dt: f64) -> Result<StepReport, UnitError> {
        Ok(StepReport::default())
    }
    fn save_state(&mut self) -> Result<Vec<u8>, UnitError> {
        Ok(vec![])
    }
    fn restore_state(&mut self, _state: &[u8]) -> Result<(), UnitError> {
        Ok(())
    }
    fn refresh_info(&mut self) {}
}
