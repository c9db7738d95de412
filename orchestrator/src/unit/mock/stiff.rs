//! `mock_stiff`: dx/dt = -lambda x by explicit Euler, x <- (1 - lambda dt) x.
//! Euler is unstable for dt > 2/lambda, so a step longer than that fails with
//! `StepFailed` and leaves the state unchanged (the orchestrator may retry
//! smaller). It publishes `max_stable_step` = `safety_fraction` * 2/lambda [s]
//! for the adaptive communication step. `fail_at` [s] >= 0 makes every step
//! that ends after that time fail (a unit that fails on demand).

use super::{finite, float_var};
use fmu_glue::{Causality, CoSimUnit, ModelFacts, Place, StepReport, UnitError};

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

fmu_glue::variables! {
    unit Stiff, facts ModelFacts {
        model_name: "mock_stiff",
        instantiation_token: "{mock-stiff-1}",
        description: "explicit Euler decay, fails above 2/lambda",
        default_step: 1e-3,
    };
    LAMBDA = 0 => custom(
        |r| float_var("lambda", r, Causality::Parameter, Some(100.0), vec![], Some("1/s"), "decay rate"),
        Place::Float64(|u| Ok(u.lambda), Some(|u, l| {
            if finite("lambda", l)? <= 0.0 {
                return Err(UnitError::InvalidValue {
                    name: "lambda".into(),
                    reason: "must be > 0".into(),
                });
            }
            u.lambda = l;
            Ok(())
        })),
    );
    X0 = 1 => custom(
        |r| float_var("x0", r, Causality::Parameter, Some(1.0), vec![], None, "initial x"),
        Place::Float64(|u| Ok(u.x0), Some(|u, x| { u.x0 = finite("x0", x)?; Ok(()) })),
    );
    X = 2 => custom(
        |r| float_var("x", r, Causality::Output, None, vec![], None, "state"),
        Place::Float64(|u| Ok(u.x), None),
    );
    MAX_STEP = 3 => custom(
        |r| float_var("max_stable_step", r, Causality::Output, None, vec![], Some("s"), "largest stable step"),
        Place::Float64(|u| Ok(u.safety_fraction * 2.0 / u.lambda), None),
    );
    FAIL_AT = 4 => custom(
        |r| float_var("fail_at", r, Causality::Parameter, Some(-1.0), vec![], Some("s"), "steps ending after this time fail (< 0: never)"),
        Place::Float64(|u| Ok(u.fail_at), Some(|u, x| { u.fail_at = finite("fail_at", x)?; Ok(()) })),
    );
    STEPS = 5 => custom(
        |r| float_var("steps", r, Causality::Output, None, vec![], None, "accepted steps"),
        Place::Float64(|u| Ok(u.steps), None),
    );
    SAFETY = 6 => custom(
        |r| float_var("safety_fraction", r, Causality::Parameter, Some(0.9), vec![], None, "max_stable_step / (2/lambda)"),
        Place::Float64(|u| Ok(u.safety_fraction), Some(|u, x| { u.safety_fraction = finite("safety_fraction", x)?; Ok(()) })),
    );
}

impl CoSimUnit for Stiff {
    fmu_glue::dispatch_variables!();
    fn enter_initialization(&mut self, _start_time: f64) -> Result<(), UnitError> {
        self.x = self.x0;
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
    super::scalar_state!(x, steps);
}
