//! `mock_gain`: rate = -k x [1/s], from the input x as set before the step
//! (and at the end of initialization).

use super::state::{read_scalars, scalars_state};
use super::{copy_out, float_var, no_uint64_var, scalar};
use fmu_glue::{Causality, CoSimUnit, StepReport, UnitError, UnitInfo, ValueRef};

const VR_K: u32 = 0;
const VR_X: u32 = 1;
const VR_RATE: u32 = 2;

/// rate = -k x.
pub struct Gain {
    k: f64,
    x: f64,
    rate: f64,
}

impl Default for Gain {
    fn default() -> Self {
        Self {
            k: 1.0,
            x: 0.0,
            rate: 0.0,
        }
    }
}

impl CoSimUnit for Gain {
    fn info(&self) -> UnitInfo {
        UnitInfo {
            model_name: "mock_gain".into(),
            instantiation_token: "{mock-gain-1}".into(),
            description: "rate = -k x".into(),
            default_step: 1e-3,
            variables: vec![
                float_var(
                    "k",
                    VR_K,
                    Causality::Parameter,
                    Some(1.0),
                    vec![],
                    Some("1/s"),
                    "decay rate",
                ),
                float_var(
                    "x",
                    VR_X,
                    Causality::Input,
                    None,
                    vec![],
                    None,
                    "state of the integrator",
                ),
                float_var(
                    "rate",
                    VR_RATE,
                    Causality::Output,
                    None,
                    vec![],
                    Some("1/s"),
                    "-k x",
                ),
            ],
        }
    }
    fn set_float64(&mut self, vr: ValueRef, values: &[f64]) -> Result<(), UnitError> {
        match vr {
            VR_K => self.k = scalar("k", vr, values)?,
            VR_X => self.x = scalar("x", vr, values)?,
            VR_RATE => return Err(UnitError::NotAllowed("rate is an output".into())),
            _ => return Err(UnitError::UnknownValueReference(vr)),
        }
        Ok(())
    }
    fn get_float64(&self, vr: ValueRef, out: &mut [f64]) -> Result<(), UnitError> {
        match vr {
            VR_K => copy_out("k", vr, &[self.k], out),
            VR_X => copy_out("x", vr, &[self.x], out),
            VR_RATE => copy_out("rate", vr, &[self.rate], out),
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
        Ok(())
    }
    fn exit_initialization(&mut self) -> Result<(), UnitError> {
        self.rate = -self.k * self.x;
        Ok(())
    }
    fn do_step(&mut self, _t: f64, _dt: f64) -> Result<StepReport, UnitError> {
        self.rate = -self.k * self.x;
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
