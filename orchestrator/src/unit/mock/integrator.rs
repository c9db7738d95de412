//! `mock_integrator`: x(t + dt) = x(t) + dt * rate, with `rate` [1/s] held
//! over the step (exact for a constant input). Coupled to [`super::gain::Gain`]
//! (rate = -k x) it solves dx/dt = -k x.

use super::{finite, float_var};
use fmu_glue::{Causality, CoSimUnit, ModelFacts, Place, StepReport, UnitError};

/// Integrates its input.
#[derive(Default)]
pub struct Integrator {
    x0: f64,
    rate: f64,
    x: f64,
}

fmu_glue::variables! {
    unit Integrator, facts ModelFacts {
        model_name: "mock_integrator",
        instantiation_token: "{mock-integrator-1}",
        description: "dx/dt = rate",
        default_step: 1e-3,
    };
    X0 = 0 => custom(
        |r| float_var("x0", r, Causality::Parameter, Some(0.0), vec![], None, "initial x"),
        Place::Float64(|u| Ok(u.x0), Some(|u, x| { u.x0 = finite("x0", x)?; Ok(()) })),
    );
    RATE = 1 => custom(
        |r| float_var("rate", r, Causality::Input, None, vec![], Some("1/s"), "dx/dt"),
        Place::Float64(|u| Ok(u.rate), Some(|u, x| { u.rate = finite("rate", x)?; Ok(()) })),
    );
    X = 2 => custom(
        |r| float_var("x", r, Causality::Output, None, vec![], None, "state"),
        Place::Float64(|u| Ok(u.x), None),
    );
}

impl CoSimUnit for Integrator {
    fmu_glue::dispatch_variables!();
    fn enter_initialization(&mut self, _start_time: f64) -> Result<(), UnitError> {
        self.x = self.x0;
        Ok(())
    }
    fn do_step(&mut self, _t: f64, dt: f64) -> Result<StepReport, UnitError> {
        self.x += dt * self.rate;
        Ok(StepReport::default())
    }
    super::scalar_state!(x, rate);
}
