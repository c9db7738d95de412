//! What the run does not compute: units that are not instantiated because
//! nothing reads their outputs ([`read_units`], decided when the scene is
//! checked), and steps a unit skipped because its inputs changed less than
//! its tolerance (`StepReport::skipped`), with the wall time that saved
//! (estimated from the unit's mean time per solved step).

use crate::scene::plan::Plan;
use std::fmt;
use std::time::Duration;

/// Why a unit that nothing reads is not instantiated.
pub const NOT_READ: &str = "no observer reads its outputs, directly or through other units";

/// The units the run needs (true at their index in `plan.units`): those an
/// observer or the adaptive step reads, and the units that feed them,
/// directly or through other units.
pub fn read_units(plan: &Plan) -> Vec<bool> {
    let mut active = vec![false; plan.units.len()];
    let mut stack: Vec<usize> = Vec::new();
    let mut mark = |u: usize, stack: &mut Vec<usize>| {
        if !active[u] {
            active[u] = true;
            stack.push(u);
        }
    };
    let outputs = &plan.outputs;
    for c in &outputs.csv {
        for (_, p) in &c.columns {
            mark(p.var().unit, &mut stack);
        }
    }
    for v in &outputs.vtk {
        for var in &v.variables {
            mark(var.unit, &mut stack);
        }
    }
    for p in &outputs.profiles {
        mark(p.variable.unit, &mut stack);
        if let Some(w) = &p.weight {
            mark(w.unit, &mut stack);
        }
    }
    if let Some(a) = &plan.adaptive {
        mark(a.from.unit, &mut stack);
    }
    while let Some(u) = stack.pop() {
        for c in &plan.connections {
            if c.to.unit == u {
                mark(c.from.unit, &mut stack);
            }
        }
    }
    active
}

/// The plan without the units nothing reads ([`read_units`]): they are
/// marked inactive and listed in `skipped_units` with why, and leave the
/// stepping order and the connections.
pub fn skip_unread(mut plan: Plan) -> Plan {
    let active = read_units(&plan);
    for (u, &a) in plan.units.iter_mut().zip(&active) {
        u.active = a;
        if !a {
            plan.skipped_units
                .push((u.name.clone(), NOT_READ.to_string()));
        }
    }
    plan.order.retain(|u| active[*u]);
    plan.connections.retain(|c| active[c.to.unit]);
    plan
}

/// Step statistics of one unit.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct UnitStats {
    pub name: String,
    /// Accepted steps.
    pub steps: u64,
    /// Of those, steps the unit reported as skipped.
    pub skipped: u64,
    /// Wall time in steps that solved.
    pub solve_wall: Duration,
    /// Wall time in steps that skipped.
    pub skip_wall: Duration,
}

impl UnitStats {
    /// Estimated wall time saved by skipping: skipped steps times the mean
    /// solved-step time, less the time the skipped steps took.
    pub fn saved(&self) -> Duration {
        let solved = self.steps - self.skipped;
        if solved == 0 || self.skipped == 0 {
            return Duration::ZERO;
        }
        let mean = self.solve_wall.as_secs_f64() / solved as f64;
        Duration::from_secs_f64(
            (mean * self.skipped as f64 - self.skip_wall.as_secs_f64()).max(0.0),
        )
    }
}

/// The skipping part of the run summary.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SkipReport {
    /// Units not instantiated, with why.
    pub not_instantiated: Vec<(String, String)>,
    /// Per active unit.
    pub units: Vec<UnitStats>,
}

impl fmt::Display for SkipReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (name, why) in &self.not_instantiated {
            writeln!(f, "  not instantiated: {name} ({why})")?;
        }
        let mut total = Duration::ZERO;
        for u in &self.units {
            if u.skipped > 0 {
                writeln!(
                    f,
                    "  {}: skipped {} of {} steps (inputs within tolerance), saved ~{:.3} s",
                    u.name,
                    u.skipped,
                    u.steps,
                    u.saved().as_secs_f64()
                )?;
                total += u.saved();
            }
        }
        if self.not_instantiated.is_empty() && self.units.iter().all(|u| u.skipped == 0) {
            writeln!(f, "  nothing skipped")?;
        } else {
            writeln!(
                f,
                "  time saved by skipped steps: ~{:.3} s",
                total.as_secs_f64()
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saved_time_estimate() {
        let u = UnitStats {
            name: "p".into(),
            steps: 10,
            skipped: 6,
            solve_wall: Duration::from_millis(40),
            skip_wall: Duration::from_millis(6),
        };
        // mean 10 ms per solve, 6 skipped -> 60 ms, less 6 ms spent skipping.
        assert!((u.saved().as_secs_f64() - 0.054).abs() < 1e-9);
    }
}
