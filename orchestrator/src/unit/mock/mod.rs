//! Mock units with known behaviour, for testing the orchestrator without any
//! physics unit. They implement `fmu_glue::CoSimUnit` like a real unit and are
//! registered as native units named `mock_*` (see [`super::registry`]).
//!
//! - [`source::Source`] (`mock_source`): publishes an array `value[n]` that is a
//!   known function of time;
//! - [`relay::Relay`] (`mock_relay`): `output = gain * input`, may skip when its
//!   input changed less than a tolerance;
//! - [`integrator::Integrator`] (`mock_integrator`) and [`gain::Gain`]
//!   (`mock_gain`): coupled, they solve dx/dt = -k x (known solution);
//! - [`cfd::MockCfd`] (`mock_cfd`): the CFD unit's coupling interface with
//!   realistic array sizes (coupling bench, Rokkam order);
//! - [`bed::MockBed`] (`mock_bed`): steady bubbling-bed fields (a_s, solid face
//!   velocities of a divergence-free circulation, Theta) under the CFD unit's
//!   output names, for the tribocharge field unit;
//! - [`counter::Counter`] (`mock_counter`): counts its steps (multirate checks);
//! - [`stiff::Stiff`] (`mock_stiff`): explicit Euler decay that fails above its
//!   stability limit, publishes its largest stable step, and can fail on demand.

pub mod bed;
pub mod cfd;
pub mod counter;
pub mod field_size;
pub mod gain;
pub mod integrator;
pub mod relay;
pub mod source;
pub mod stiff;

use fmu_glue::{Causality, Dimension, Initial, Start, VarType, Variability, Variable};

/// Largest array a mock unit accepts (values).
pub const MAX_MOCK_LEN: u64 = 1 << 26;

/// A Float64 variable of a mock unit.
pub(crate) fn float_var(
    name: &str,
    vr: u32,
    causality: Causality,
    start: Option<f64>,
    dimensions: Vec<Dimension>,
    unit: Option<&str>,
    description: &str,
) -> Variable {
    let (variability, initial) = match causality {
        Causality::Parameter => (Variability::Fixed, Some(Initial::Exact)),
        Causality::Input => (Variability::Continuous, None),
        Causality::Output | Causality::Local => {
            (Variability::Continuous, Some(Initial::Calculated))
        }
        _ => (Variability::Fixed, None),
    };
    Variable {
        name: name.to_string(),
        vr,
        causality,
        variability,
        initial,
        ty: VarType::Float64,
        unit: unit.map(str::to_string),
        description: description.to_string(),
        start: start.map_or(Start::None, |s| Start::Float64(vec![s])),
        dimensions,
    }
}

/// A UInt64 structural parameter of a mock unit ([`Variable::structural`]).
pub(crate) fn size_var(name: &str, vr: u32, start: u64, description: &str) -> Variable {
    Variable::structural(vr, name, start, description)
}

/// A finite value, or the reason it is refused.
pub(crate) fn finite(name: &str, x: f64) -> Result<f64, fmu_glue::UnitError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(fmu_glue::UnitError::InvalidValue {
            name: name.to_string(),
            reason: format!("{x} is not finite"),
        })
    }
}

/// Inside `impl CoSimUnit`: `serialize_state` and `deserialize_state` of a
/// mock unit whose state is the named `f64` fields, in order.
macro_rules! scalar_state {
    ($($field:ident),+) => {
        fn serialize_state(&self) -> Vec<u8> {
            fmu_glue::state_bytes::scalars_state(&[$(self.$field),+])
        }
        fn deserialize_state(&mut self, state: &[u8]) -> Result<(), fmu_glue::UnitError> {
            [$(self.$field),+] = fmu_glue::state_bytes::read_scalars(state)?;
            Ok(())
        }
    };
}
pub(crate) use scalar_state;
