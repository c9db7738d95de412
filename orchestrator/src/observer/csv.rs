//! CSV time series: a `time` column [s] and one column per probe, one row at
//! the start and then every `every` seconds of simulated time (default every
//! macro step). Values are written with Rust's shortest round-trip format, so
//! the file holds the exact f64 values.

use super::{due, partial_path, Observer, Sample};
use crate::algorithm::exchange::Exchange;
use crate::codec::{Reader, Writer};
use crate::error::RunError;
use crate::scene::plan::{CsvPlan, Probe};
use crate::time::{ticks_to_seconds, Ticks};
use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::PathBuf;

/// A CSV time-series writer.
pub struct CsvObserver {
    path: PathBuf,
    header: String,
    /// Slot and what to take from it, per column.
    columns: Vec<(usize, Probe)>,
    every: Option<Ticks>,
    next: Option<Ticks>,
    writer: Option<BufWriter<File>>,
    written: u64,
    line: String,
    /// Plot requested (PNG path) and column headers.
    pub plot: Option<PathBuf>,
    pub titles: Vec<String>,
    /// The unit of each column (its variable's declaration), for the plot.
    pub units: Vec<Option<String>>,
}

impl CsvObserver {
    /// A writer for `plan` in `dir`; slots are the exchange slots of the
    /// probes, units the units of their variables (one per column).
    pub fn new(
        plan: &CsvPlan,
        dir: &std::path::Path,
        slots: Vec<usize>,
        start: Ticks,
        units: Vec<Option<String>>,
    ) -> Self {
        let titles: Vec<String> = plan.columns.iter().map(|(h, _)| h.clone()).collect();
        let header = std::iter::once("time".to_string())
            .chain(titles.iter().cloned())
            .collect::<Vec<_>>()
            .join(",")
            + "\n";
        Self {
            path: dir.join(&plan.file),
            header,
            columns: slots
                .into_iter()
                .zip(plan.columns.iter().map(|(_, p)| p.clone()))
                .collect(),
            every: plan.every,
            next: plan.every.map(|e| start + e),
            writer: None,
            written: 0,
            line: String::new(),
            plot: plan.plot.as_ref().map(|p| dir.join(p)),
            titles,
            units,
        }
    }

    /// The final CSV path.
    pub fn path(&self) -> &std::path::Path {
        &self.path
    }

    fn row(&mut self, t: Ticks, ex: &Exchange) -> Result<(), RunError> {
        use std::fmt::Write as _;
        self.line.clear();
        let _ = write!(self.line, "{}", ticks_to_seconds(t));
        for (slot, probe) in &self.columns {
            let v = ex.get(*slot);
            let x = match probe {
                Probe::Element(_, i) => v[*i],
                Probe::Reduce(_, r) => r.apply(v),
            };
            let _ = write!(self.line, ",{x:e}");
        }
        self.line.push('\n');
        let w = self
            .writer
            .as_mut()
            .ok_or_else(|| RunError::io(&self.path, "not open"))?;
        w.write_all(self.line.as_bytes())
            .map_err(|e| RunError::io(&self.path, e))?;
        self.written += self.line.len() as u64;
        Ok(())
    }
}

impl Observer for CsvObserver {
    fn start(&mut self, s: &Sample) -> Result<(), RunError> {
        let partial = partial_path(&self.path);
        if let Some(d) = partial.parent() {
            std::fs::create_dir_all(d).map_err(|e| RunError::io(d, e))?;
        }
        let f = File::create(&partial).map_err(|e| RunError::io(&partial, e))?;
        let mut w = BufWriter::new(f);
        w.write_all(self.header.as_bytes())
            .map_err(|e| RunError::io(&partial, e))?;
        self.written = self.header.len() as u64;
        self.writer = Some(w);
        self.row(s.t, s.exchange)
    }

    fn observe(&mut self, s: &Sample) -> Result<(), RunError> {
        if due(&mut self.next, self.every, s.t) {
            self.row(s.t, s.exchange)?;
        }
        Ok(())
    }

    fn finish(&mut self) -> Result<(Vec<PathBuf>, Vec<String>), RunError> {
        let partial = partial_path(&self.path);
        if let Some(mut w) = self.writer.take() {
            w.flush().map_err(|e| RunError::io(&partial, e))?;
            w.get_ref()
                .sync_all()
                .map_err(|e| RunError::io(&partial, e))?;
        }
        std::fs::rename(&partial, &self.path).map_err(|e| RunError::io(&self.path, e))?;
        let mut files = vec![self.path.clone()];
        let mut warnings = vec![];
        if let Some(png) = &self.plot {
            match super::plot::time_series(&self.path, png, &self.units) {
                Ok(()) => files.push(png.clone()),
                Err(w) => warnings.push(w),
            }
        }
        Ok((files, warnings))
    }

    fn save(&mut self) -> Result<Vec<u8>, RunError> {
        if let Some(w) = self.writer.as_mut() {
            w.flush().map_err(|e| RunError::io(&self.path, e))?;
        }
        let mut out = Writer::default();
        out.u64(self.written);
        out.u64(self.next.unwrap_or(u64::MAX));
        Ok(out.0)
    }

    fn restore(&mut self, state: &[u8]) -> Result<(), RunError> {
        let bad = |m: String| RunError::Checkpoint {
            path: self.path.clone(),
            message: m,
        };
        let mut r = Reader::new(state);
        let written = r.u64().map_err(bad)?;
        let next = r.u64().map_err(bad)?;
        r.finish().map_err(bad)?;
        // Continue the stream of the interrupted run: its .partial file, or the
        // completed file of a run that was stopped earlier.
        let partial = partial_path(&self.path);
        if !partial.exists() && self.path.exists() {
            std::fs::rename(&self.path, &partial).map_err(|e| RunError::io(&partial, e))?;
        }
        let len = std::fs::metadata(&partial).map(|m| m.len()).unwrap_or(0);
        if len < written {
            return Err(RunError::Checkpoint {
                path: partial.clone(),
                message: format!("the time series written up to the checkpoint ({written} bytes) is missing or shorter ({len} bytes): restart with the same output folder"),
            });
        }
        let f = OpenOptions::new()
            .write(true)
            .open(&partial)
            .map_err(|e| RunError::io(&partial, e))?;
        f.set_len(written).map_err(|e| RunError::io(&partial, e))?;
        drop(f);
        let f = OpenOptions::new()
            .append(true)
            .open(&partial)
            .map_err(|e| RunError::io(&partial, e))?;
        self.writer = Some(BufWriter::new(f));
        self.written = written;
        self.next = if next == u64::MAX { None } else { Some(next) };
        Ok(())
    }
}
