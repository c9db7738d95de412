//! `[[output.profile]]`: rows of a field (one phase of it) at chosen
//! heights, optionally weighted by another field, written as CSV profiles.

use super::{Claims, Drafts, Validator};
use crate::number::num;
use crate::scene::plan::{GridPlan, ProfilePlan, VarRef};
use crate::scene::schema;

impl Validator<'_> {
    pub(super) fn profile(
        &mut self,
        p: &schema::ProfileSection,
        key: &str,
        claims: &mut Claims,
        drafts: &Drafts,
    ) -> Option<ProfilePlan> {
        let file = claims.claim(self, &p.file, &format!("{key}.file"));
        let var = self.field(drafts, &p.variable, &format!("{key}.variable"))?;
        let weight = match &p.weight {
            Some(w) => {
                let wv = self.field(drafts, w, &format!("{key}.weight"))?;
                if wv.shape != var.shape {
                    self.err(
                        w.span(),
                        &format!("{key}.weight"),
                        format!(
                            "array shape mismatch: weight '{}' is {:?}, variable '{}' is {:?}",
                            wv.name, wv.shape, var.name, var.shape
                        ),
                    );
                    return None;
                }
                Some(wv)
            }
            None => None,
        };
        let phase = self.phase(p, key, &var)?;
        let grid = self.grid(&var.shape, &p.spacing, p.origin.as_ref(), key)?;
        let rows = self.rows(p, key, &grid);
        let start = match &p.start {
            Some(s) => self.time(s, &format!("{key}.start")),
            None => Some(0),
        };
        let plot = p
            .plot
            .as_ref()
            .and_then(|x| claims.claim(self, x, &format!("{key}.plot")));
        Some(ProfilePlan {
            file: file?,
            variable: var,
            weight,
            phase,
            heights: p.heights.get_ref().clone(),
            rows,
            grid,
            start: start?,
            plot,
        })
    }

    /// The phase recorded: 0 for a field [nz, nx], below nphase for a field
    /// [nphase, nz, nx].
    fn phase(&mut self, p: &schema::ProfileSection, key: &str, var: &VarRef) -> Option<usize> {
        let phase = p.phase.as_ref().map_or(0, |x| *x.get_ref() as usize);
        let nphase = if var.shape.len() == 3 {
            var.shape[0]
        } else {
            1
        };
        if phase >= nphase {
            self.err(
                p.phase
                    .as_ref()
                    .map(|x| x.span())
                    .unwrap_or(p.variable.span()),
                &format!("{key}.phase"),
                format!("phase {phase} is out of range: '{}' has {nphase}", var.name),
            );
            return None;
        }
        Some(phase)
    }

    /// The grid row of each height [m], all inside the grid.
    fn rows(&mut self, p: &schema::ProfileSection, key: &str, grid: &GridPlan) -> Vec<usize> {
        let mut rows = Vec::new();
        for &z in p.heights.get_ref() {
            let row = (z - grid.z0) / grid.dz;
            if !(row.is_finite() && row >= 0.0 && row < grid.nz as f64) {
                self.err(
                    p.heights.span(),
                    &format!("{key}.heights"),
                    format!(
                        "height {} m is outside the grid ({} to {} m)",
                        num(z),
                        num(grid.z0),
                        num(grid.z0 + grid.nz as f64 * grid.dz)
                    ),
                );
                continue;
            }
            rows.push(row.floor() as usize);
        }
        if p.heights.get_ref().is_empty() {
            self.err(
                p.heights.span(),
                &format!("{key}.heights"),
                "no heights given",
            );
        }
        rows
    }
}
