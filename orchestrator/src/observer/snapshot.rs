//! Field snapshots as PNG heat maps (`[output.snapshots]`): each chosen field
//! (each phase of a 3-D field) drawn with a colour bar labelled with its
//! unit, at each chosen time (the first sample at or after it) and/or at the
//! run's last sample, beside the VTK files. Each PNG is written when its
//! time is reached (atomically, through `viz`); a PNG that cannot be drawn
//! (e.g. a field holding NaN) is a warning in the run summary, never a
//! failed run.

use super::{Observer, Sample};
use crate::error::RunError;
use crate::scene::plan::{GridPlan, SnapshotPlan, SnapshotTime};
use crate::time::{ticks_to_seconds, Ticks};
use fmu_glue::state_bytes::{StateReader, StateWriter};
use std::path::{Path, PathBuf};

/// The heat map of one layer of a field at time `t`: cells on `grid`,
/// title `<name> at t = ... s`, colour bar `<name> [<unit>]`.
pub fn field_heatmap(
    grid: &GridPlan,
    name: &str,
    unit: Option<&str>,
    t: Ticks,
    values: &[f64],
) -> viz::Heatmap {
    viz::Heatmap {
        title: format!("{name} at t = {:.4} s", ticks_to_seconds(t)),
        x_label: "x [m]".into(),
        z_label: "z [m]".into(),
        value_label: super::plot::axis_label(name, unit),
        x_faces: (0..=grid.nx)
            .map(|i| grid.x0 + i as f64 * grid.dx)
            .collect(),
        z_faces: (0..=grid.nz)
            .map(|k| grid.z0 + k as f64 * grid.dz)
            .collect(),
        values: values.to_vec(),
    }
}

/// The snapshot writer.
pub struct SnapshotObserver {
    dir: PathBuf,
    plan: SnapshotPlan,
    /// The exchange slot of each field.
    slots: Vec<usize>,
    /// Whether each of `plan.times` was drawn.
    taken: Vec<bool>,
    /// The files written (names in the output folder).
    written: Vec<String>,
    warnings: Vec<String>,
}

impl SnapshotObserver {
    /// A writer for `plan` in `dir`; `slots` are the fields' exchange slots.
    pub fn new(plan: &SnapshotPlan, dir: &Path, slots: Vec<usize>) -> Self {
        Self {
            dir: dir.to_path_buf(),
            taken: vec![false; plan.times.len()],
            plan: plan.clone(),
            slots,
            written: vec![],
            warnings: vec![],
        }
    }

    /// Draws every field at the time `plan.times[j]`, from sample `s`.
    fn draw(&mut self, j: usize, s: &Sample) {
        self.taken[j] = true;
        let time = self.plan.times[j];
        for (field, &slot) in self.plan.fields.iter().zip(&self.slots) {
            let values = s.exchange.get(slot);
            let cells = field.grid.nx * field.grid.nz;
            for (layer, phase) in SnapshotPlan::phase_indices(field).into_iter().enumerate() {
                let file = SnapshotPlan::file_name(field, phase, time);
                let path = self.dir.join(&file);
                let name = match phase {
                    Some(p) => format!("{} (phase {p})", field.variable.name),
                    None => field.variable.name.clone(),
                };
                let Some(layer_values) = values.get(layer * cells..(layer + 1) * cells) else {
                    self.warnings.push(format!(
                        "{}: '{}' holds {} values, fewer than {} phases of {cells} cells",
                        path.display(),
                        field.variable.name,
                        values.len(),
                        field.phases()
                    ));
                    continue;
                };
                let map =
                    field_heatmap(&field.grid, &name, field.unit.as_deref(), s.t, layer_values);
                match viz::write_heatmap_png(&path, &map) {
                    Ok(()) => self.written.push(file),
                    Err(e) => self.warnings.push(format!("{}: {e}", path.display())),
                }
            }
        }
    }

    /// Draws what is due at sample `s`: the times reached, and the end at
    /// the last sample (times not reached by then are warnings).
    fn due(&mut self, s: &Sample) {
        for j in 0..self.plan.times.len() {
            if self.taken[j] {
                continue;
            }
            match self.plan.times[j] {
                SnapshotTime::At(t) if s.t >= t => self.draw(j, s),
                SnapshotTime::End if s.last => self.draw(j, s),
                SnapshotTime::At(t) if s.last => {
                    self.taken[j] = true;
                    self.warnings.push(format!(
                        "snapshots at t = {} s not drawn: the run ended at {} s",
                        ticks_to_seconds(t),
                        ticks_to_seconds(s.t)
                    ));
                }
                _ => {}
            }
        }
    }
}

impl Observer for SnapshotObserver {
    fn start(&mut self, s: &Sample) -> Result<(), RunError> {
        self.due(s);
        Ok(())
    }
    fn observe(&mut self, s: &Sample) -> Result<(), RunError> {
        self.due(s);
        Ok(())
    }
    fn finish(&mut self) -> Result<(Vec<PathBuf>, Vec<String>), RunError> {
        let files = self.written.iter().map(|f| self.dir.join(f)).collect();
        Ok((files, std::mem::take(&mut self.warnings)))
    }
    fn save(&mut self) -> Result<Vec<u8>, RunError> {
        let mut w = StateWriter::new();
        w.u64(self.taken.len() as u64);
        for &t in &self.taken {
            w.u64(u64::from(t));
        }
        for list in [&self.written, &self.warnings] {
            w.u64(list.len() as u64);
            for f in list {
                w.str(f);
            }
        }
        Ok(w.finish())
    }
    fn restore(&mut self, state: &[u8]) -> Result<(), RunError> {
        let path = self.dir.join("snapshot_*.png");
        let bad = |e: fmu_glue::UnitError| RunError::Checkpoint {
            path: path.clone(),
            message: e.to_string(),
        };
        let mut r = StateReader::new(state);
        let n = r.u64().map_err(bad)? as usize;
        if n != self.plan.times.len() {
            return Err(RunError::Checkpoint {
                path: path.clone(),
                message: format!(
                    "the checkpoint has {n} snapshot times, the scene {}",
                    self.plan.times.len()
                ),
            });
        }
        let mut taken = Vec::with_capacity(n);
        for _ in 0..n {
            taken.push(r.u64().map_err(bad)? != 0);
        }
        let mut lists = [Vec::new(), Vec::new()];
        for list in &mut lists {
            let k = r.u64().map_err(bad)?;
            for _ in 0..k {
                list.push(r.str().map_err(bad)?);
            }
        }
        r.finish().map_err(bad)?;
        let [written, warnings] = lists;
        // Snapshots not drawn by the checkpoint belong to the earlier run's
        // later part: the continued run draws those it reaches, and none may
        // stay stale if it stops sooner.
        for (&time, _) in self.plan.times.iter().zip(&taken).filter(|(_, t)| !**t) {
            for field in &self.plan.fields {
                for phase in SnapshotPlan::phase_indices(field) {
                    let _ = std::fs::remove_file(
                        self.dir.join(SnapshotPlan::file_name(field, phase, time)),
                    );
                }
            }
        }
        self.taken = taken;
        self.written = written;
        self.warnings = warnings;
        Ok(())
    }
}
