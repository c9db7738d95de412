//! `mock_gain`: rate = -k x [1/s], from the input x as set before the step
//! (and at the end of initialization).

use super::{finite, float_var};
use fmu_glue::{Causality, CoSimUnit, ModelFacts, Place, StepReport, UnitError};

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

fmu_glue::variables! {
    unit Gain, facts ModelFacts {
        model_name: "mock_gain",
        instantiation_token: "{mock-gain-1}",
        description: "rate = -k x",
        default_step: 1e-3,
    };
    K = 0 => custom(
        |r| float_var("k", r, Causality::Parameter, Some(1.0), vec![], Some("1/s"), "decay rate"),
        Place::Float64(|u| Ok(u.k), Some(|u, k| { u.k = finite("k", k)?; Ok(()) })),
    );
    X = 1 => custom(
        |r| float_var("x", r, Causality::Input, None, vec![], None, "state of the integrator"),
        Place::Float64(|u| Ok(u.x), Some(|u, x| { u.x = finite("x", x)?; Ok(()) })),
    );
    RATE = 2 => custom(
        |r| float_var("rate", r, Causality::Output, None, vec![], Some("1/s"), "-k x"),
        Place::Float64(|u| Ok(u.rate), None),
    );
}

impl CoSimUnit for Gain {
    fmu_glue::dispatch_variables!();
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
    super::scalar_state!(x, rate);
}
