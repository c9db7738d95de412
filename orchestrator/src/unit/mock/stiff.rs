//! `mock_stiff`: dx/dt = -lambda x by explicit Euler, x <- (1 - lambda dt) x.
//! Euler is unstable for dt > 2/lambda, so a step longer than that fails with
//! `StepFailed` and leaves the state unchanged (the orchestrator may retry
//! smaller). It publishes `max_stable_step` = `safety_fraction` * 2/lambda [s]
//! for the adaptive communication step. `fail_at` [s] >= 0 makes every step
//! that ends after that time fail (a unit that fails on demand).

use super::state::{read_scalars, scalars_state};
use super::{copy_out, float_var, no_uint64_var, scalar};
use fmu_glue::{Causality, CoSimUnit, StepReport, UnitError, UnitInfo, ValueRef};

const VR_LAMBDA: u32 = 0;
const VR_X0: u32 = 1;
const VR_X: u32 = 2;
const VR_MAX_STEP: u32 = 3;
const VR_FAIL_AT: u32 = 4;
const VR_STEPS: u32 = 5;
const VR_SAFETY: u32 = 6;

/// A stiff decay with a stability limit.
pub struct Stiff {
    lambda: f64,
    x0: f64,
    x: f64,
    fail_at: f64,
    safety_fraction: f64,
    steps: f64,
}

impl Default for Stiff {
    fn default() -> Self {
        Self {
            lambda: 100.0,
            x0: 1.0,
            x: 1.0,
            fail_at: -1.0,
            safety_fraction: 0.9,
            steps: 0.0,
        }
    }
}

impl CoSimUnit for Stiff {
    fn info(&self) -> UnitInfo {
        UnitInfo {
            model_name: "mock_stiff".into(),
            instantiation_token: "{mock-stiff-1}".into(),
            description: "explicit Euler decay, fails above 2/lambda".into(),
            default_step: 1e-3,
            variables: vec![
                float_var(
                    "lambda",
                    VR_LAMBDA,
                    Causality::Parameter,
                    Some(100.0),
                    vec![],
                    Some("1/s"),
                    "decay rate",
                ),
                float_var(
                    "x0",
                    VR_X0,
                    Causality::Parameter,
                    Some(1.0),
                    vec![],
                    None,
                    "initial x",
                ),
                float_var("x", VR_X, Causality::Output, None, vec![], None, "state"),
                float_var(
                    "max_stable_step",
                    VR_MAX_STEP,
                    Causality::Output,
                    None,
                    vec![],
                    Some("s"),
                    "largest stable step",
                ),
                float_var(
                    "fail_at",
                    VR_FAIL_AT,
                    Causality::Parameter,
                    Some(-1.0),
                    vec![],
                    Some("s"),
                    "steps ending after this time fail (< 0: never)",
                ),
                float_var(
                    "steps",
                    VR_STEPS,
                    Causality::Output,
                    None,
                    vec![],
                    None,
                    "accepted steps",
                ),
                float_var(
                    "safety_fraction",
                    VR_SAFETY,
                    Causality::Parameter,
                    Some(0.9),
                    vec![],
                    None,
                    "max_stable_step / (2/lambda)",
                ),
            ],
        }
    }
    fn set_float64(&mut self, vr: ValueRef, values: &[f64]) -> Result<(), UnitError> {
        match vr {
            VR_LAMBDA => {
                let l = scalar("lambda", vr, values)?;
                if l <= 0.0 {
                    return Err(UnitError::InvalidValue {
                        name: "lambda".into(),
                        reason: "must be > 0".into(),
                    });
                }
                self.lambda = l;
            }
            VR_X0 => self.x0 = scalar("x0", vr, values)?,
            VR_FAIL_AT => self.fail_at = scalar("fail_at", vr, values)?,
            VR_SAFETY => self.safety_fraction = scalar("safety_fraction", vr, values)?,
            VR_X | VR_MAX_STEP | VR_STEPS => {
                return Err(UnitError::NotAllowed("outputs cannot be set".into()))
            }
            _ => return Err(UnitError::UnknownValueReference(vr)),
        }
        Ok(())
    }
    fn get_float64(&self, vr: ValueRef, out: &mut [f64]) -> Result<(), UnitError> {
        match vr {
            VR_LAMBDA => copy_out("lambda", vr, &[self.lambda], out),
            VR_X0 => copy_out("x0", vr, &[self.x0], out),
            VR_X => copy_out("x", vr, &[self.x], out),
            VR_MAX_STEP => copy_out(
                "max_stable_step",
                vr,
                &[self.safety_fraction * 2.0 / self.lambda],
                out,
            ),
            VR_FAIL_AT => copy_out("fail_at", vr, &[self.fail_at], out),
            VR_STEPS => copy_out("steps", vr, &[self.steps], out),
            VR_SAFETY => copy_out("safety_fraction", vr, &[self.safety_fraction], out),
            _ => Err(UnitError::UnknownValueReference(vr)),
        }
    }
    fn set_uint64(&mut self, vr: ValueRef, _value: u64) -> Result<(), UnitError> {
        no_uint64_var(vr)
    }
    fn get_uint64(&self, vr: ValueRef) -> Result<u64, UnitError> {
        no_uint64_var(vr)
    }
    fn enter_initialization(&mut self, _start_time: f64) -> Result<(), UnitError> {
        self.x = self.x0;
        Ok(())
    }
    fn exit_initialization(&mut self) -> Result<(), UnitError> {
        Ok(())
    }
    fn do_step(&mut self, t: f64, dt: f64) -> Result<StepReport, UnitError> {
        if self.fail_at >= 0.0 && t + dt > self.fail_at {
            return Err(UnitError::StepFailed(format!(
                "asked to fail after t = {} s",
                self.fail_at
            )));
        }
        if dt > 2.0 / self.lambda {
            return Err(UnitError::StepFailed(format!(
                "dt = {dt} s exceeds the explicit Euler limit 2/lambda = {} s",
                2.0 / self.lambda
            )));
        }
        self.x *= 1.0 - self.lambda * dt;
        self.steps += 1.0;
        Ok(StepReport::default())
    }
    fn serialize_state(&self) -> Vec<u8> {
        scalars_state(&[self.x, self.steps])
    }
    fn deserialize_state(&mut self, state: &[u8]) -> Result<(), UnitError> {
        [self.x, self.steps] = read_scalars(state)?;
        Ok(())
    }
}
