//! Time-averaged profiles at chosen heights (physics.md 1.7): the
//! phase-weighted average of a field phi of phase k over the macro steps i
//! after `start`,
//!     <phi>_k = sum_i a_k^i phi^i dt^i / sum_i a_k^i dt^i,
//! and the plain time average sum_i phi^i dt^i / sum_i dt^i without a weight
//! (volume fraction, pressure). The values at the end of each macro step stand
//! for the whole step. Written as CSV (atomically, through the `csv` crate):
//! `x` [m] (cell centres) and one column per height.

use super::{Observer, Sample};
use crate::error::RunError;
use crate::scene::plan::ProfilePlan;
use crate::time::{ticks_to_seconds, Ticks};
use atomic_write::csv_file;
use fmu_glue::state_bytes::{StateReader, StateWriter};
use std::path::{Path, PathBuf};

/// Accumulates phase-weighted time averages over the whole field.
pub struct ProfileObserver {
    plan: ProfilePlan,
    path: PathBuf,
    plot: Option<PathBuf>,
    /// The averaged variable's unit (its declaration), for the plot's axis.
    unit: Option<String>,
    slot: usize,
    weight_slot: Option<usize>,
    /// sum a phi dt and sum a dt per cell of the chosen phase.
    numerator: Vec<f64>,
    denominator: Vec<f64>,
}

impl ProfileObserver {
    /// An averager for `plan` in `dir`; `unit` is the averaged variable's.
    pub fn new(
        plan: &ProfilePlan,
        dir: &Path,
        slot: usize,
        weight_slot: Option<usize>,
        unit: Option<String>,
    ) -> Self {
        let cells = plan.grid.nx * plan.grid.nz;
        Self {
            path: dir.join(&plan.file),
            plot: plan.plot.as_ref().map(|p| dir.join(p)),
            plan: plan.clone(),
            unit,
            slot,
            weight_slot,
            numerator: vec![0.0; cells],
            denominator: vec![0.0; cells],
        }
    }

    /// The averaged field of the chosen phase (NaN where nothing was averaged).
    pub fn average(&self) -> Vec<f64> {
        self.numerator
            .iter()
            .zip(&self.denominator)
            .map(|(n, d)| if *d > 0.0 { n / d } else { f64::NAN })
            .collect()
    }

    /// Writes the averages to the CSV file.
    fn write_csv(&self) -> Result<(), RunError> {
        let g = &self.plan.grid;
        let avg = self.average();
        let mut out = csv_file::create(&self.path)?;
        let header = std::iter::once("x".to_string())
            .chain(self.plan.heights.iter().map(|z| format!("z={z}")));
        csv_file::record(&mut out, header)?;
        for i in 0..g.nx {
            let x = g.x0 + (i as f64 + 0.5) * g.dx;
            let row = std::iter::once(x)
                .chain(self.plan.rows.iter().map(|&row| avg[row * g.nx + i]))
                .map(|v| format!("{v:e}"));
            csv_file::record(&mut out, row)?;
        }
        Ok(csv_file::commit(out)?)
    }
}

impl Observer for ProfileObserver {
    fn start(&mut self, _s: &Sample) -> Result<(), RunError> {
        Ok(())
    }
    fn observe(&mut self, s: &Sample) -> Result<(), RunError> {
        // The step ending at s.t counts if it lies after the averaging start.
        if s.t <= self.plan.start || s.dt == 0 {
            return Ok(());
        }
        let step_start = s.t - s.dt;
        let dt: Ticks = s.t - step_start.max(self.plan.start);
        let dt = ticks_to_seconds(dt);
        let cells = self.numerator.len();
        let off = self.plan.phase * cells;
        let phi = &s.exchange.get(self.slot)[off..off + cells];
        match self.weight_slot {
            Some(w) => {
                let a = &s.exchange.get(w)[off..off + cells];
                for (c, (a, phi)) in a.iter().zip(phi).enumerate() {
                    self.numerator[c] += a * phi * dt;
                    self.denominator[c] += a * dt;
                }
            }
            None => {
                for (c, phi) in phi.iter().enumerate() {
                    self.numerator[c] += phi * dt;
                    self.denominator[c] += dt;
                }
            }
        }
        Ok(())
    }
    fn finish(&mut self) -> Result<(Vec<PathBuf>, Vec<String>), RunError> {
        self.write_csv()?;
        let mut files = vec![self.path.clone()];
        let mut warnings = vec![];
        if let Some(png) = &self.plot {
            match super::plot::profiles(
                &self.path,
                png,
                &self.plan.variable.name,
                self.unit.as_deref(),
            ) {
                Ok(()) => files.push(png.clone()),
                Err(w) => warnings.push(w),
            }
        }
        Ok((files, warnings))
    }
    fn save(&mut self) -> Result<Vec<u8>, RunError> {
        let mut w = StateWriter::new();
        w.f64s(&self.numerator);
        w.f64s(&self.denominator);
        Ok(w.finish())
    }
    fn restore(&mut self, state: &[u8]) -> Result<(), RunError> {
        let bad = |e: fmu_glue::UnitError| RunError::Checkpoint {
            path: self.path.clone(),
            message: e.to_string(),
        };
        let mut r = StateReader::new(state);
        let n = r.f64s(None).map_err(bad)?;
        let d = r.f64s(None).map_err(bad)?;
        r.finish().map_err(bad)?;
        if n.len() != self.numerator.len() || d.len() != self.denominator.len() {
            return Err(bad(fmu_glue::UnitError::InvalidState(
                "profile accumulators have the wrong size".into(),
            )));
        }
        self.numerator = n;
        self.denominator = d;
        Ok(())
    }
}
