//! How the macro step is controlled: the adaptive step (`[algorithm.adaptive]`)
//! and the retry of failed steps (`[algorithm.retry]`).

use super::{Drafts, Validator};
use crate::scene::plan::{AdaptivePlan, RetryPlan};
use crate::scene::schema;
use crate::scene::var_ref::Selector;
use crate::time::Ticks;
use fmu_glue::{Causality, VarType};

impl Validator<'_> {
    /// `[algorithm.adaptive]`: the macro step follows a unit's scalar output
    /// (its largest stable step [s]) times `safety`, within [min_step, max_step].
    pub(super) fn adaptive(
        &mut self,
        a: &schema::AdaptiveSection,
        drafts: &Drafts,
        step: Option<Ticks>,
    ) -> Option<AdaptivePlan> {
        let key = "algorithm.adaptive.from";
        let ((from, ty), sel) =
            self.resolve_any(drafts, &a.from, key, &[Causality::Output], "an output")?;
        if sel != Selector::Whole || !from.shape.is_empty() || ty != VarType::Float64 {
            self.err(
                a.from.span(),
                key,
                format!(
                    "'{}' must be a scalar Float64 output [s] (the largest stable step)",
                    from.name
                ),
            );
            return None;
        }
        let safety = a.safety.as_ref().map_or(1.0, |s| *s.get_ref());
        if !(safety > 0.0 && safety <= 1.0) {
            let span = a.safety.as_ref().map(|s| s.span()).unwrap_or(a.from.span());
            self.err(span, "algorithm.adaptive.safety", "safety is in (0, 1]");
        }
        let min_step = match &a.min_step {
            Some(s) => self.positive_time(s, "algorithm.adaptive.min_step")?,
            None => 1,
        };
        let max_step = match &a.max_step {
            Some(s) => self.positive_time(s, "algorithm.adaptive.max_step")?,
            None => step?,
        };
        if min_step > max_step {
            let span = a
                .min_step
                .as_ref()
                .map(|s| s.span())
                .unwrap_or(a.from.span());
            self.err(
                span,
                "algorithm.adaptive.min_step",
                "min_step is larger than max_step",
            );
            return None;
        }
        Some(AdaptivePlan {
            from,
            safety,
            min_step,
            max_step,
        })
    }

    /// `[algorithm.retry]`: a failed macro step is retried `factor` times
    /// smaller, at most `max_retries` times.
    pub(super) fn retry(&mut self, r: Option<&schema::RetrySection>) -> Option<RetryPlan> {
        let r = r?;
        let max_retries = r.max_retries.as_ref().map_or(4, |m| *m.get_ref());
        if max_retries > 60 {
            self.err(
                r.max_retries.as_ref().map(|m| m.span()).unwrap_or(0..0),
                "algorithm.retry.max_retries",
                "at most 60 retries",
            );
        }
        let factor = r.factor.as_ref().map_or(0.5, |f| *f.get_ref());
        if !(factor > 0.0 && factor < 1.0) {
            self.err(
                r.factor.as_ref().map(|f| f.span()).unwrap_or(0..0),
                "algorithm.retry.factor",
                "the retry factor is in (0, 1)",
            );
        }
        Some(RetryPlan {
            max_retries,
            factor,
        })
    }
}
