//! `[checkpoint]`: when the run saves the units' states, where, how many.

use super::Validator;
use crate::scene::plan::{CheckpointPlan, DEFAULT_CHECKPOINT_DIR};
use crate::scene::schema;

impl Validator<'_> {
    /// `[checkpoint]`: every so often the units' states, `keep` of them.
    pub(in crate::scene::validate) fn checkpoint(
        &mut self,
        c: &schema::CheckpointSection,
    ) -> Option<CheckpointPlan> {
        let every = self.positive_time(&c.every, "checkpoint.every")?;
        let dir = match &c.dir {
            Some(d) => self.file_name(d, "checkpoint.dir")?,
            None => DEFAULT_CHECKPOINT_DIR.to_string(),
        };
        let keep = c.keep.as_ref().map_or(2, |k| *k.get_ref());
        if keep == 0 {
            self.err(
                c.keep.as_ref().map(|k| k.span()).unwrap_or(c.every.span()),
                "checkpoint.keep",
                "keep at least 1 checkpoint",
            );
            return None;
        }
        Some(CheckpointPlan { every, dir, keep })
    }
}
