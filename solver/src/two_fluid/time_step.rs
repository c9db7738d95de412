//! The time-step policy (cfd-algorithm.md, "Time-step control"): a Courant
//! target, growth after quick convergence, and shrinking on a rejected step.

use super::error::TwoFluidError;

/// The time discretisation of the momentum equations' transient term
/// rho a_f (u^(n+1) - u^n) / dt (the volume fractions stay explicit-TVD,
/// first order, volume_fraction.rs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MomentumTimeScheme {
    /// Implicit (backward) Euler: first order; its damping of the solids'
    /// motion grows with dt (the default: the scenes' measured baseline).
    #[default]
    ImplicitEuler,
    /// Second-order backward differences with the step ratio
    /// omega = dt_n / dt_(n-1) (variable-step BDF2):
    ///
    /// ```text
    /// rho a_f ((1 + 2 omega) / (1 + omega) u^(n+1) - (1 + omega) u^n
    ///          + omega^2 / (1 + omega) u^(n-1)) / dt_n
    /// ```
    ///
    /// The first step of a run, and the first after a restart from a
    /// snapshot without step n - 1, are implicit Euler. Zero-stable for
    /// omega < 1 + sqrt 2 (the policy grows dt by at most `growth` <= 2 per
    /// step).
    Bdf2,
}

/// How the model chooses and retries its time step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeStepPolicy {
    /// Target outflow Courant number (max over cells of dt sum_out |u| A / V)
    /// of the solid phases, whose volume fractions are advanced explicitly
    /// (of the gas in a gas-only run) [-] (default 0.5).
    pub courant_target: f64,
    /// A converged step whose Courant number exceeds this is rejected (the
    /// explicit volume-fraction update is positive only below 1, so with solid
    /// phases it must be <= 1; gas-only runs may go higher) [-] (default 0.9).
    pub courant_max: f64,
    /// Target outflow Courant number of the gas where solid phases exist [-]
    /// (default 0.5). The gas fraction is 1 - sum a_s and its momentum is
    /// implicit, so no bound depends on it: this limit is for accuracy only
    /// and a step above it is never rejected. At 1.0 the noise-triggered
    /// bed of scene A bubbles too weakly (dP std 40 % below the Courant-0.1
    /// run on 20 x 84, 30 % on 40 x 167; docs/two-fluid.md "Run time", its
    /// "Defaults" part).
    pub gas_courant_target: f64,
    /// First step [s] (default 1e-4).
    pub dt_initial: f64,
    /// Largest step [s] (default 0.01).
    pub dt_max: f64,
    /// Below this the run stops with a diagnosis [s] (default 1e-7).
    pub dt_min: f64,
    /// Growth factor per accepted step (default 1.15).
    pub growth: f64,
    /// Factor applied to dt on a rejected step (default 0.5).
    pub shrink: f64,
    /// Outer iterations per step to aim at: after a step that took more,
    /// the next one is shortened in proportion, dt * target / iterations
    /// (so the moments where the iteration struggles, a bubble erupting,
    /// are resolved more finely); None: no such limit (default).
    pub iteration_target: Option<usize>,
    /// Time discretisation of the momentum equations (default implicit
    /// Euler; docs/two-fluid.md "Time step" has what BDF2 does on scene A).
    pub momentum_scheme: MomentumTimeScheme,
}

impl Default for TimeStepPolicy {
    fn default() -> Self {
        Self {
            courant_target: 0.5,
            courant_max: 0.9,
            gas_courant_target: 0.5,
            dt_initial: 1e-4,
            dt_max: 1e-2,
            dt_min: 1e-7,
            growth: 1.15,
            shrink: 0.5,
            iteration_target: None,
            momentum_scheme: MomentumTimeScheme::default(),
        }
    }
}

impl TimeStepPolicy {
    /// Checks the policy, naming the bad key.
    pub fn validate(&self) -> Result<(), TwoFluidError> {
        let bad =
            |key: &str, msg: String| Err(TwoFluidError::input(format!("time_step.{key}"), msg));
        if !(self.courant_target > 0.0 && self.courant_target <= self.courant_max) {
            return bad(
                "courant_target",
                format!(
                    "must lie in (0, courant_max = {}], got {}",
                    self.courant_max, self.courant_target
                ),
            );
        }
        if !(self.courant_max > 0.0 && self.courant_max.is_finite()) {
            return bad(
                "courant_max",
                format!("must be positive, got {}", self.courant_max),
            );
        }
        if !(self.gas_courant_target > 0.0 && self.gas_courant_target.is_finite()) {
            return bad(
                "gas_courant_target",
                format!(
                    "must be positive and finite, got {}",
                    self.gas_courant_target
                ),
            );
        }
        let ordered = self.dt_min > 0.0
            && self.dt_min <= self.dt_initial
            && self.dt_initial <= self.dt_max
            && self.dt_max.is_finite();
        if !ordered {
            return bad(
                "dt_min / dt_initial / dt_max",
                format!(
                    "need 0 < dt_min <= dt_initial <= dt_max < inf, got {} / {} / {}",
                    self.dt_min, self.dt_initial, self.dt_max
                ),
            );
        }
        if !(self.growth >= 1.0 && self.growth <= 2.0) {
            return bad("growth", format!("must lie in [1, 2], got {}", self.growth));
        }
        if !(self.shrink > 0.0 && self.shrink < 1.0) {
            return bad("shrink", format!("must lie in (0, 1), got {}", self.shrink));
        }
        if self.iteration_target == Some(0) {
            return bad(
                "iteration_target",
                "must be at least 1 outer iteration, got 0".into(),
            );
        }
        Ok(())
    }

    /// The next step after an accepted one of size `dt` with Courant number
    /// `courant` (of the solids; of the gas in a gas-only run), gas Courant
    /// number `gas_courant` (0 in a gas-only run) and `iterations` outer
    /// iterations, within `dt_max`.
    pub fn next(&self, dt: f64, courant: f64, gas_courant: f64, iterations: usize) -> f64 {
        self.limited(dt, dt * self.growth, courant, gas_courant, iterations)
    }

    /// The next step after an accepted one that the caller's bound cut
    /// short (`dt` < `proposal`, the step the policy had proposed: the end
    /// of an `advance_to`, an FMU communication point, an exchange step).
    /// It grows from the proposal, as if the step had been the proposal,
    /// within what the cut step's Courant numbers allow (they scale with
    /// the step). With `proposal == dt` (a step that was not cut) it is
    /// [`TimeStepPolicy::next`]. Growing from the cut step instead, 1.15x per step, made a
    /// run coupled every 10 ms take 3.1x the steps and 1.9x the outer
    /// iterations of an uncut one (scene A 20 x 84 to 2 s; 5 ms: 5.8x and
    /// 2.9x), since the step never recovered within an exchange window.
    pub fn next_after_cut(
        &self,
        dt: f64,
        proposal: f64,
        courant: f64,
        gas_courant: f64,
        iterations: usize,
    ) -> f64 {
        self.limited(dt, proposal * self.growth, courant, gas_courant, iterations)
    }

    /// `grown`, within the Courant targets (from the Courant numbers of a
    /// step `dt`), the iteration target and `dt_max`.
    fn limited(
        &self,
        dt: f64,
        grown: f64,
        courant: f64,
        gas_courant: f64,
        iterations: usize,
    ) -> f64 {
        let by_iterations = match self.iteration_target {
            Some(target) if iterations > target => dt * target as f64 / iterations as f64,
            _ => f64::INFINITY,
        };
        let by = |co: f64, target: f64| {
            if co > 0.0 {
                dt * target / co
            } else {
                f64::INFINITY
            }
        };
        grown
            .min(by(courant, self.courant_target))
            .min(by(gas_courant, self.gas_courant_target))
            .min(by_iterations)
            .min(self.dt_max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_step_cut_short_grows_from_the_proposal() {
        let p = TimeStepPolicy::default();
        // A 1e-4 s step cut from a 2e-3 s proposal at Courant 0.01 (0.2 at
        // the proposal): the next grows from the proposal (2.3e-3 s), where
        // growing from the cut step would give 1.15e-4 s.
        assert!((p.next_after_cut(1e-4, 2e-3, 0.01, 0.02, 3) - 2.3e-3).abs() < 1e-15);
        assert!((p.next(1e-4, 0.01, 0.02, 3) - 1.15e-4).abs() < 1e-18);
        // Its Courant numbers still bound the next step (0.1 at 1e-4 s:
        // 0.5 at 5e-4 s).
        assert!((p.next_after_cut(1e-4, 2e-3, 0.1, 0.0, 3) - 5e-4).abs() < 1e-15);
        assert!((p.next_after_cut(1e-4, 2e-3, 0.0, 0.1, 3) - 5e-4).abs() < 1e-15);
        // And dt_max.
        assert_eq!(p.next_after_cut(1e-4, 1.0, 0.0, 0.0, 3), p.dt_max);
        // Steps cut every time (an exchange step at 0.9 of the proposal, or
        // one ulp short of it) still grow 1.15x per step.
        assert!((p.next_after_cut(0.9e-3, 1e-3, 0.0, 0.0, 3) - 1.15e-3).abs() < 1e-15);
        let short = 1e-3 * (1.0 - f64::EPSILON);
        assert!((p.next_after_cut(short, 1e-3, 0.0, 0.0, 3) - 1.15e-3).abs() < 1e-15);
    }

    #[test]
    fn grows_slowly_and_respects_courant() {
        let p = TimeStepPolicy::default();
        assert!((p.next(1e-3, 0.0, 0.0, 3) - 1.15e-3).abs() < 1e-15);
        assert!((p.next(1e-3, 1.0, 0.0, 3) - 0.5e-3).abs() < 1e-15);
        assert_eq!(p.next(9.9e-3, 0.01, 0.0, 3), 1e-2);
        // The gas limits only through its own target (0.5).
        assert!((p.next(1e-3, 0.1, 2.0, 3) - 0.25e-3).abs() < 1e-15);
        assert!((p.next(1e-3, 0.4, 0.4, 3) - 1.15e-3).abs() < 1e-15);
    }

    /// With an iteration target, a step that took more outer iterations
    /// shortens the next in proportion; fewer leave the other limits alone.
    #[test]
    fn an_iteration_target_shortens_the_step_after_a_hard_one() {
        let p = TimeStepPolicy {
            iteration_target: Some(8),
            ..Default::default()
        };
        assert!((p.next(1e-3, 0.1, 0.1, 16) - 0.5e-3).abs() < 1e-15);
        assert!((p.next(1e-3, 0.1, 0.1, 8) - 1.15e-3).abs() < 1e-15);
        // The Courant limit still wins where it is tighter.
        assert!((p.next(1e-3, 2.0, 0.1, 10) - 0.25e-3).abs() < 1e-15);
        let off = TimeStepPolicy::default();
        assert!((off.next(1e-3, 0.1, 0.1, 30) - 1.15e-3).abs() < 1e-15);
        let zero = TimeStepPolicy {
            iteration_target: Some(0),
            ..Default::default()
        };
        let e = zero.validate().unwrap_err().to_string();
        assert!(e.contains("time_step.iteration_target"), "{e}");
    }

    #[test]
    fn bad_policies_are_named() {
        let p = TimeStepPolicy {
            dt_min: 0.0,
            ..Default::default()
        };
        let e = p.validate().unwrap_err().to_string();
        assert!(e.contains("time_step.dt_min"), "{e}");
        let p = TimeStepPolicy {
            courant_target: 2.0,
            ..Default::default()
        };
        assert!(p
            .validate()
            .unwrap_err()
            .to_string()
            .contains("courant_target"));
    }
}
