//! `mock_counter`: counts its steps and remembers the time it reached, for
//! multirate and time-drift checks. `calls` is the number of `do_step` calls,
//! `time` [s] the end of the last step (t + dt as passed), `gaps` the number
//! of steps whose start t differed from the previous step's end by more
//! than rounding.

use super::{finite, float_var};
use fmu_glue::state_bytes::{StateReader, StateWriter};
use fmu_glue::{Causality, CoSimUnit, ModelFacts, Place, StepReport, UnitError};

/// Counts steps.
#[derive(Default)]
pub struct Counter {
    calls: u64,
    time: f64,
    gaps: u64,
    input: f64,
}

fmu_glue::variables! {
    unit Counter, facts ModelFacts {
        model_name: "mock_counter",
        instantiation_token: "{mock-counter-1}",
        description: "counts steps",
        default_step: 1e-3,
    };
    CALLS = 0 => custom(
        |r| float_var("calls", r, Causality::Output, None, vec![], None, "number of steps"),
        Place::Float64(|u| Ok(u.calls as f64), None),
    );
    TIME = 1 => custom(
        |r| float_var("time", r, Causality::Output, None, vec![], Some("s"), "time reached"),
        Place::Float64(|u| Ok(u.time), None),
    );
    GAPS = 2 => custom(
        |r| float_var("gaps", r, Causality::Output, None, vec![], None, "steps not starting where the last ended"),
        Place::Float64(|u| Ok(u.gaps as f64), None),
    );
    INPUT = 3 => custom(
        |r| float_var("input", r, Causality::Input, Some(0.0), vec![], None, "ignored input"),
        Place::Float64(|u| Ok(u.input), Some(|u, x| { u.input = finite("input", x)?; Ok(()) })),
    );
}

impl CoSimUnit for Counter {
    fmu_glue::dispatch_variables!();
    fn enter_initialization(&mut self, start_time: f64) -> Result<(), UnitError> {
        self.time = start_time;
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
        let mut w = StateWriter::new();
        w.u64(self.calls)
            .f64(self.time)
            .u64(self.gaps)
            .f64(self.input);
        w.finish()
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
