//! `mock_source`: publishes the field `value[nz, nx]` with flat index i,
//! `value[i] = offset + rate * (i + 1) * t` at its current time t [s], and
//! `total = sum_i value[i]`.

use super::field_size::FieldSize;
use super::state::{read_scalars, scalars_state};
use super::{copy_out, float_var, scalar};
use fmu_glue::{Causality, CoSimUnit, StepReport, UnitError, UnitInfo, ValueRef};

const VR_N: u32 = 0;
const VR_OFFSET: u32 = 1;
const VR_RATE: u32 = 2;
const VR_VALUE: u32 = 3;
const VR_TOTAL: u32 = 4;
const VR_NZ: u32 = 5;

/// A unit publishing a known array as a function of time.
pub struct Source {
    size: FieldSize,
    offset: f64,
    rate: f64,
    time: f64,
    value: Vec<f64>,
    initialized: bool,
}

impl Default for Source {
    fn default() -> Self {
        Self {
            size: FieldSize::new(VR_N, VR_NZ),
            offset: 0.0,
            rate: 1.0,
            time: 0.0,
            value: vec![],
            initialized: false,
        }
    }
}

impl Source {
    fn update(&mut self) {
        for (i, v) in self.value.iter_mut().enumerate() {
            *v = self.offset + self.rate * (i as f64 + 1.0) * self.time;
        }
    }
}

impl CoSimUnit for Source {
    fn info(&self) -> UnitInfo {
        UnitInfo {
            model_name: "mock_source".into(),
            instantiation_token: "{mock-source-1}".into(),
            description: "publishes value[i] = offset + rate (i+1) t".into(),
            default_step: 1e-3,
            variables: self
                .size
                .vars()
                .into_iter()
                .chain([
                    float_var(
                        "offset",
                        VR_OFFSET,
                        Causality::Parameter,
                        Some(0.0),
                        vec![],
                        None,
                        "value at t = 0",
                    ),
                    float_var(
                        "rate",
                        VR_RATE,
                        Causality::Parameter,
                        Some(1.0),
                        vec![],
                        Some("1/s"),
                        "growth rate",
                    ),
                    float_var(
                        "value",
                        VR_VALUE,
                        Causality::Output,
                        None,
                        self.size.dimensions(),
                        None,
                        "the published array [nz, nx]",
                    ),
                    float_var(
                        "total",
                        VR_TOTAL,
                        Causality::Output,
                        None,
                        vec![],
                        None,
                        "sum of value",
                    ),
                ])
                .collect(),
        }
    }
    fn set_float64(&mut self, vr: ValueRef, values: &[f64]) -> Result<(), UnitError> {
        match vr {
            VR_OFFSET => self.offset = scalar("offset", vr, values)?,
            VR_RATE => self.rate = scalar("rate", vr, values)?,
            VR_VALUE | VR_TOTAL => {
                return Err(UnitError::NotAllowed("outputs cannot be set".into()))
            }
            _ => return Err(UnitError::UnknownValueReference(vr)),
        }
        Ok(())
    }
    fn get_float64(&self, vr: ValueRef, out: &mut [f64]) -> Result<(), UnitError> {
        match vr {
            VR_OFFSET => copy_out("offset", vr, &[self.offset], out),
            VR_RATE => copy_out("rate", vr, &[self.rate], out),
            VR_VALUE => copy_out("value", vr, &self.value, out),
            VR_TOTAL => copy_out("total", vr, &[self.value.iter().sum()], out),
            _ => Err(UnitError::UnknownValueReference(vr)),
        }
    }
    fn set_uint64(&mut self, vr: ValueRef, value: u64) -> Result<(), UnitError> {
        self.size.set(vr, value, self.initialized)
    }
    fn get_uint64(&self, vr: ValueRef) -> Result<u64, UnitError> {
        self.size.get(vr)
    }
    fn enter_initialization(&mut self, start_time: f64) -> Result<(), UnitError> {
        self.time = start_time;
        self.value = vec![0.0; self.size.n_values()];
        self.initialized = true;
        self.update();
        Ok(())
    }
    fn exit_initialization(&mut self) -> Result<(), UnitError> {
        self.update();
        Ok(())
    }
    fn do_step(&mut self, t: f64, dt: f64) -> Result<StepReport, UnitError> {
        self.time = t + dt;
        self.update();
        Ok(StepReport::default())
    }
    fn serialize_state(&self) -> Vec<u8> {
        scalars_state(&[self.time, self.offset, self.rate])
    }
    fn deserialize_state(&mut self, state: &[u8]) -> Result<(), UnitError> {
        [self.time, self.offset, self.rate] = read_scalars(state)?;
        self.update();
        Ok(())
    }
}
