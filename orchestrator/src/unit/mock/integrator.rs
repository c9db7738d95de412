//! `mock_integrator`: x(t + dt) = x(t) + dt * rate, with `rate` [1/s] held
//! over the step (exact for a constant input). Coupled to [`super::gain::Gain`]
//! (rate = -k x) it solves dx/dt = -k x.

use super::state::{read_scalars, scalars_state};
use super::{copy_out, float_var, no_uint64_var, scalar};
use fmu_glue::{Causality, CoSimUnit, StepReport, UnitError, UnitInfo, ValueRef};

const VR_X0: u32 = 0;
const VR_RATE: u32 = 1;
const VR_X: u32 = 2;

/// Integrates its input.
#[derive(Default)]
pub struct Integrator {
    x0: f64,
    rate: f64,
    x: f64,
}

impl CoSimUnit for Integrator {
    fn info(&self) -> UnitInfo {
        UnitInfo {
            model_name: "mock_integrator".into(),
            instantiation_token: "{mock-integrator-1}".into(),
            description: "dx/dt = rate".into(),
            default_step: 1e-3,
            variables: vec![
                float_var(
                    "x0",
                    VR_X0,
                    Causality::Parameter,
                    Some(0.0),
                    vec![],
                    None,
                    "initial x",
                ),
                float_var(
                    "rate",
                    VR_RATE,
                    Causality::Input,
                    None,
                    vec![],
                    Some("1/s"),
                    "dx/dt",
                ),
                float_var("x", VR_X, Causality::Output, None, vec![], None, "state"),
            ],
        }
    }
    fn set_float64(&mut self, vr: ValueRef, values: &[f64]) -> Result<(), UnitError> {
        match vr {
            VR_X0 => self.x0 = scalar("x0", vr, values)?,
            VR_RATE => self.rate = scalar("rate", vr, values)?,
            VR_X => return Err(UnitError::NotAllowed("x is an output".into())),
            _ => return Err(UnitError::UnknownValueReference(vr)),
        }
        Ok(())
    }
    fn get_float64(&self, vr: ValueRef, out: &mut [f64]) -> Result<(), UnitError> {
        match vr {
            VR_X0 => copy_out("x0", vr, &[self.x0], out),
            VR_RATE => copy_out("rate", vr, &[self.rate], out),
            VR_X => copy_out("x", vr, &[self.x], out),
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
    fn do_step(&mut self, _t: f64, dt: f64) -> Result<StepReport, UnitError> {
        self.x += dt * self.rate;
        Ok(StepReport::default())
    }
    fn serialize_state(&self) -> Vec<u8> {
        scalars_state(&[self.x, self.rate])
    }
    fn deserialize_state(&mut self, state: &[u8]) -> Result<(), UnitError> {
        [self.x, self.rate] = read_scalars(state)?;
        Ok(())
    }
}
