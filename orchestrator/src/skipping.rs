//! What the run did not compute: units that were not instantiated because
//! nothing reads their outputs, and steps a unit skipped because its inputs
//! changed less than its tolerance (`StepReport::skipped`), with the wall time
//! that saved (estimated from the unit's mean time per solved step).

use std::fmt;
use std::time::Duration;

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
