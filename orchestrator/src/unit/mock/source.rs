//! `mock_source`: publishes the field `value[nz, nx]` with flat index i,
//! `value[i] = offset + rate * (i + 1) * t` at its current time t [s], and
//! `total = sum_i value[i]`.

use super::field_size::FieldSize;
use super::{finite, float_var, size_var};
use fmu_glue::state_bytes::{read_scalars, scalars_state};
use fmu_glue::{Causality, CoSimUnit, ModelFacts, Place, StepReport, UnitError};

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
            size: FieldSize::new(vr::N, vr::NZ),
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

fmu_glue::variables! {
    unit Source, facts ModelFacts {
        model_name: "mock_source",
        instantiation_token: "{mock-source-1}",
        description: "publishes value[i] = offset + rate (i+1) t",
        default_step: 1e-3,
    };
    N = 0 => custom(
        |r| size_var("nx", r, 4, "cells along x"),
        Place::UInt64(|u| Ok(u.size.nx), Some(|u, n| u.size.set(vr::N, n, u.initialized))),
    );
    OFFSET = 1 => custom(
        |r| float_var("offset", r, Causality::Parameter, Some(0.0), vec![], None, "value at t = 0"),
        Place::Float64(|u| Ok(u.offset), Some(|u, x| { u.offset = finite("offset", x)?; Ok(()) })),
    );
    RATE = 2 => custom(
        |r| float_var("rate", r, Causality::Parameter, Some(1.0), vec![], Some("1/s"), "growth rate"),
        Place::Float64(|u| Ok(u.rate), Some(|u, x| { u.rate = finite("rate", x)?; Ok(()) })),
    );
    VALUE = 3 => custom(
        |r| float_var("value", r, Causality::Output, None, FieldSize::dimensions(vr::N, vr::NZ), None, "the published array [nz, nx]"),
        Place::Float64Array(|u| Ok(&u.value), None),
    );
    TOTAL = 4 => custom(
        |r| float_var("total", r, Causality::Output, None, vec![], None, "sum of value"),
        Place::Float64(|u| Ok(u.value.iter().sum()), None),
    );
    NZ = 5 => custom(
        |r| size_var("nz", r, 1, "cells along z"),
        Place::UInt64(|u| Ok(u.size.nz), Some(|u, n| u.size.set(vr::NZ, n, u.initialized))),
    );
}

impl CoSimUnit for Source {
    fmu_glue::dispatch_variables!();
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
