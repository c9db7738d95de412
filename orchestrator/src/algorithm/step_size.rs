//! The macro step: fixed (realigned to the step grid after a rejected step) or
//! adaptive (from a unit's published largest stable step), always ending at or
//! before the stop time, in integer ticks.

use crate::scene::plan::{AdaptivePlan, RetryPlan};
use crate::time::{Ticks, TICKS_PER_SECOND};

/// The next fixed macro step at time `t`: back on the grid start + k*step.
pub fn fixed(t: Ticks, start: Ticks, step: Ticks, stop: Ticks) -> Ticks {
    let into = (t - start) % step;
    (step - into).min(stop - t)
}

/// The next adaptive macro step from the published stable step [s].
pub fn adaptive(
    t: Ticks,
    stop: Ticks,
    plan: &AdaptivePlan,
    published: f64,
) -> Result<Ticks, String> {
    if published.is_nan() || published <= 0.0 {
        return Err(format!(
            "'{}' published {} s as its largest stable step",
            plan.from.name,
            crate::number::num(published)
        ));
    }
    let want = published * plan.safety * TICKS_PER_SECOND as f64;
    let ticks = if want >= plan.max_step as f64 {
        plan.max_step
    } else {
        (want.floor() as Ticks).max(plan.min_step)
    };
    Ok(ticks
        .clamp(plan.min_step, plan.max_step)
        .min(stop - t)
        .max(1))
}

/// The step to retry with after a failure, or None when no retry is left.
pub fn retry(h: Ticks, attempt: u32, plan: &RetryPlan, min_step: Ticks) -> Option<Ticks> {
    if attempt >= plan.max_retries || h <= min_step.max(1) {
        return None;
    }
    let smaller = ((h as f64) * plan.factor).floor() as Ticks;
    Some(smaller.max(min_step.max(1)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::plan::VarRef;

    #[test]
    fn fixed_realigns_and_stops_exactly() {
        assert_eq!(fixed(0, 0, 10, 100), 10);
        assert_eq!(fixed(5, 0, 10, 100), 5);
        assert_eq!(fixed(95, 0, 10, 100), 5);
        assert_eq!(fixed(17, 2, 10, 25), 5);
    }

    #[test]
    fn adaptive_clamps() {
        let plan = AdaptivePlan {
            from: VarRef {
                unit: 0,
                vr: 0,
                name: "u.h".into(),
                shape: vec![],
            },
            safety: 0.5,
            min_step: 1_000,
            max_step: 1_000_000,
        };
        assert_eq!(adaptive(0, u64::MAX, &plan, 1e-4).unwrap(), 50_000);
        assert_eq!(adaptive(0, u64::MAX, &plan, 1.0).unwrap(), 1_000_000);
        assert_eq!(adaptive(0, u64::MAX, &plan, 1e-12).unwrap(), 1_000);
        assert_eq!(adaptive(0, 300, &plan, 1.0).unwrap(), 300);
        assert!(matches!(
            adaptive(0, 300, &plan, f64::NAN),
            Err(e) if e.to_string().contains("published NaN s as its largest stable step")
        ));
        assert!(matches!(
            adaptive(0, 300, &plan, -1.0),
            Err(e) if e.to_string().contains("published -1 s as its largest stable step")
        ));
    }

    #[test]
    fn retry_halves_until_exhausted() {
        let plan = RetryPlan {
            max_retries: 2,
            factor: 0.5,
        };
        assert_eq!(retry(100, 0, &plan, 1), Some(50));
        assert_eq!(retry(50, 1, &plan, 1), Some(25));
        assert_eq!(retry(25, 2, &plan, 1), None);
        assert_eq!(retry(1, 0, &plan, 1), None);
    }
}
