//! `mock_counter`: counts its steps and remembers the time it reached, for
//! multirate and time-drift checks. `calls` is the number of `do_step` calls,
//! `time` [s] the end of the last step (t + dt as passed), `gaps` the number
//! of steps whose start t differed from the previous step's end by more
//! than rounding.

use super::state::{StateReader, StateWriter};
use super::{copy_out, float_var, no_uint64_var};
use fmu_glue::{Causality, CoSimUnit, StepReport, UnitError, UnitInfo, ValueRef};

const VR_CALLS: u32 = 0;
const VR_TIME: u32 = 1;
const VR_GAPS: u32 = 2;
const VR_INPUT: u32 = 3;

/// Counts steps.
#[derive(Default)]
pub struct Counter {
    calls: u64,
    time: f64,
    gaps: u64,
    input: f64,
}

impl CoSimUnit for Counter {
    fn info(&self) -> UnitInfo {
        UnitInfo {
            model_name: "mock_counter".into(),
            instantiation_token: "{mock-counter-1}".into(),
            description: "counts steps".into(),
            default_step: 1e-3,
            variables: vec![
                float_var(
                    "calls",
                    VR_CALLS,
                    Causality::Output,
                    None,
                    vec![],
                    None,
                    "number of steps",
                ),
                float_var(
                    "time",
                    VR_TIME,
                    Causality::Output,
                    None,
                    vec![],
                    Some("s"),
                    "time reached",
                ),
                float_var(
                    "gaps",
                    VR_GAPS,
                    Causality::Output,
                    None,
                    vec![],
                    None,
                    "steps not starting where the last ended",
                ),
                float_var(
                    "input",
                    VR_INPUT,
                    Causality::Input,
                    Some(0.0),
                    vec![],
                    None,
                    "ignored input",
                ),
            ],
        }
    }
    fn set_float64(&mut self, vr: ValueRef, values: &[f64]) -> Result<(), UnitError> {
        match vr {
            VR_INPUT => self.input = super::scalar("input", vr, values)?,
            VR_CALLS | VR_TIME | VR_GAPS => {
                return Err(UnitError::NotAllowed("outputs cannot be set".into()))
            }
            _ => return Err(UnitError::UnknownValueReference(vr)),
        }
        Ok(())
    }
    fn get_float64(&self, vr: ValueRef, out: &mut [f64]) -> Result<(), UnitError> {
        match vr {
            VR_CALLS => copy_out("calls", vr, &[self.calls as f64], out),
            VR_TIME => copy_out("time", vr, &[self.time], out),
            VR_GAPS => copy_out("gaps", vr, &[self.gaps as f64], out),
            VR_INPUT => copy_out("input", vr, &[self.input], out),
            _ => Err(UnitError::UnknownValueReference(vr)),
        }
    }
    fn set_uint64(&mut self, vr: ValueRef, _value: u64) -> Result<(), UnitError> {
        no_uint64_var(vr)
    }
    fn get_uint64(&self, vr: ValueRef) -> Result<u64, UnitError> {
        no_uint64_var(vr)
    }
    fn enter_initialization(&mut self, start_time: f64) -> Result<(), UnitError> {
        self.time = start_time;
        Ok(())
    }
    fn exit_initialization(&mut self) -> Result<(), UnitError> {
        Ok(())
    }
    fn do_step(&mut self, t: f64, dt: f64) -> Result<StepReport, UnitError> {
        // A gap is more than rounding: the orchestrator converts integer ticks
        // to seconds once per call, so t and the previous end agree to ~1 ulp.
        if (t - self.time).abs() > 4.0 * f64::EPSILON * t.abs().max(1.0) {
            self.gaps += 1;
        }
        self.calls += 1;
        self.time = t + dt;
        Ok(StepReport::default())
    }
    fn serialize_state(&self) -> Vec<u8> {
        let mut w = StateWriter::default();
        w.u64(self.calls)
            .f64(self.time)
            .u64(self.gaps)
            .f64(self.input);
        w.0
    }
    fn deserialize_state(&mut self, state: &[u8]) -> Result<(), UnitError> {
        let mut r = StateReader::new(state);
        let (calls, time, gaps, input) = (r.u64()?, r.f64()?, r.u64()?, r.f64()?);
        r.finish()?;
        *self = Self {
            calls,
            time,
            gaps,
            input,
        };
        Ok(())
    }
}
