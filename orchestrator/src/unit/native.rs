//! The native backend: a `CoSimUnit` called in-process, behind the same FMI
//! state machine ([`fmu_glue::Instance`]) as the exported FMU, so a native
//! run refuses every call order, type, length and non-finite value that the
//! FMU refuses.

use super::Unit;
use fmu_glue::{CoSimUnit, Instance, MachineState, StepReport, UnitError, UnitInfo, ValueRef};
use std::sync::Mutex;

/// A unit that remembers the last error it returned, so that the native
/// backend reports the unit's own [`UnitError`] (a failed step stays
/// `StepFailed` and may be retried) rather than its text; an error the state
/// machine raises without calling the unit becomes [`UnitError::NotAllowed`].
struct Recording {
    inner: Box<dyn CoSimUnit>,
    last_error: Mutex<Option<UnitError>>,
}

impl Recording {
    fn record<T>(&self, result: Result<T, UnitError>) -> Result<T, UnitError> {
        if let Err(e) = &result {
            if let Ok(mut slot) = self.last_error.lock() {
                *slot = Some(e.clone());
            }
        }
        result
    }
}

impl CoSimUnit for Recording {
    fn info(&self) -> UnitInfo {
        self.inner.info()
    }
    fn set_float64(&mut self, vr: ValueRef, values: &[f64]) -> Result<(), UnitError> {
        let r = self.inner.set_float64(vr, values);
        self.record(r)
    }
    fn get_float64(&self, vr: ValueRef, out: &mut [f64]) -> Result<(), UnitError> {
        self.record(self.inner.get_float64(vr, out))
    }
    fn set_uint64(&mut self, vr: ValueRef, value: u64) -> Result<(), UnitError> {
        let r = self.inner.set_uint64(vr, value);
        self.record(r)
    }
    fn get_uint64(&self, vr: ValueRef) -> Result<u64, UnitError> {
        self.record(self.inner.get_uint64(vr))
    }
    fn set_boolean(&mut self, vr: ValueRef, value: bool) -> Result<(), UnitError> {
        let r = self.inner.set_boolean(vr, value);
        self.record(r)
    }
    fn get_boolean(&self, vr: ValueRef) -> Result<bool, UnitError> {
        self.record(self.inner.get_boolean(vr))
    }
    fn enter_initialization(&mut self, start_time: f64) -> Result<(), UnitError> {
        let r = self.inner.enter_initialization(start_time);
        self.record(r)
    }
    fn exit_initialization(&mut self) -> Result<(), UnitError> {
        let r = self.inner.exit_initialization();
        self.record(r)
    }
    fn do_step(&mut self, t: f64, dt: f64) -> Result<StepReport, UnitError> {
        let r = self.inner.do_step(t, dt);
        self.record(r)
    }
    fn serialize_state(&self) -> Vec<u8> {
        self.inner.serialize_state()
    }
    fn deserialize_state(&mut self, state: &[u8]) -> Result<(), UnitError> {
        let r = self.inner.deserialize_state(state);
        self.record(r)
    }
}

/// A `CoSimUnit` run in-process through the FMI state machine.
pub struct NativeUnit {
    instance: Instance<Recording>,
}

impl NativeUnit {
    /// Wraps a unit in its freshly constructed state.
    pub fn new(inner: Box<dyn CoSimUnit>) -> Self {
        let unit = Recording {
            inner,
            last_error: Mutex::new(None),
        };
        Self {
            instance: Instance::from_unit(unit),
        }
    }

    /// Runs one state-machine call; its error is the unit's own error if
    /// the unit raised one, else the state machine's refusal.
    fn call<T>(
        &mut self,
        f: impl FnOnce(&mut Instance<Recording>) -> Result<T, String>,
    ) -> Result<T, UnitError> {
        if let Ok(mut slot) = self.instance.unit().last_error.lock() {
            *slot = None;
        }
        f(&mut self.instance).map_err(|refusal| {
            let own = self
                .instance
                .unit()
                .last_error
                .lock()
                .ok()
                .and_then(|mut slot| slot.take());
            own.unwrap_or(UnitError::NotAllowed(refusal))
        })
    }
}

impl Unit for NativeUnit {
    fn info(&self) -> &UnitInfo {
        self.instance.info()
    }
    fn set_float64(&mut self, vr: ValueRef, values: &[f64]) -> Result<(), UnitError> {
        self.call(|i| i.set_float64(&[vr], values))
    }
    fn get_float64(&mut self, vr: ValueRef, out: &mut [f64]) -> Result<(), UnitError> {
        self.call(|i| i.get_float64(&[vr], out))
    }
    fn set_uint64(&mut self, vr: ValueRef, value: u64) -> Result<(), UnitError> {
        self.call(|i| i.set_uint64(&[vr], &[value]))
    }
    fn set_boolean(&mut self, vr: ValueRef, value: bool) -> Result<(), UnitError> {
        self.call(|i| i.set_boolean(&[vr], &[value]))
    }
    fn enter_initialization(&mut self, start_time: f64) -> Result<(), UnitError> {
        self.call(|i| i.enter_initialization_mode(start_time))
    }
    fn exit_initialization(&mut self) -> Result<(), UnitError> {
        self.call(|i| i.exit_initialization_mode())
    }
    fn do_step(&mut self, t: f64, dt: f64) -> Result<StepReport, UnitError> {
        let skipped = self.call(|i| i.do_step(t, dt)).map_err(|e| {
            // A step the state machine rejected after the unit ran it (a
            // non-finite result) is a failed step, retried like the unit's own.
            match (e, self.instance.state()) {
                (UnitError::NotAllowed(m), MachineState::Error) => UnitError::StepFailed(m),
                (e, _) => e,
            }
        })?;
        Ok(StepReport { skipped })
    }
    fn save_state(&mut self) -> Result<Vec<u8>, UnitError> {
        self.call(|i| i.save_unit_state())
    }
    fn restore_state(&mut self, state: &[u8]) -> Result<(), UnitError> {
        self.call(|i| i.restore_unit_state(state))
    }
    fn refresh_info(&mut self) {}
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::unit::mock::stiff::Stiff;

    #[test]
    fn refuses_what_the_fmu_state_machine_refuses() {
        let mut u = NativeUnit::new(Box::new(Stiff::default()));
        // A step before initialization: the state machine refuses, the unit
        // never sees it.
        let e = u.do_step(0.0, 1e-3).unwrap_err();
        assert!(
            matches!(&e, UnitError::NotAllowed(m) if m.contains("fmi3DoStep is not allowed in state Instantiated")),
            "{e}"
        );
        // A non-finite parameter is refused as by the FMU.
        let e = u.set_float64(0, &[f64::NAN]).unwrap_err();
        assert!(
            matches!(&e, UnitError::NotAllowed(m) if m.contains("not a finite number")),
            "{e}"
        );
        // Outputs cannot be set.
        let e = u.set_float64(2, &[1.0]).unwrap_err();
        assert!(
            matches!(&e, UnitError::NotAllowed(m) if m.contains("can never be set")),
            "{e}"
        );
        u.enter_initialization(0.0).unwrap();
        u.exit_initialization().unwrap();
        // Saving a state works in step mode and restores bit for bit.
        let saved = u.save_state().unwrap();
        u.do_step(0.0, 1e-3).unwrap();
        u.restore_state(&saved).unwrap();
        assert_eq!(u.save_state().unwrap(), saved);
        // Initialization twice is refused.
        let e = u.enter_initialization(0.0).unwrap_err();
        assert!(
            matches!(&e, UnitError::NotAllowed(m) if m.contains("fmi3EnterInitializationMode")),
            "{e}"
        );
    }

    #[test]
    fn keeps_the_units_own_errors() {
        let mut u = NativeUnit::new(Box::new(Stiff::default()));
        u.enter_initialization(0.0).unwrap();
        u.exit_initialization().unwrap();
        // lambda = 100 1/s: Euler is unstable above 0.02 s; the unit's
        // StepFailed comes through as StepFailed (the orchestrator retries it).
        let e = u.do_step(0.0, 0.1).unwrap_err();
        assert!(matches!(e, UnitError::StepFailed(_)), "{e}");
        // A state the unit rejects stays InvalidState.
        let e = u.restore_state(b"garbage").unwrap_err();
        assert!(matches!(e, UnitError::InvalidState(_)), "{e}");
    }
}
