//! CSV time series: a `time` column [s] and one column per probe, one row at
//! the start and then every `every` seconds of simulated time (default every
//! macro step). Values are written with Rust's shortest round-trip format, so
//! the file holds the exact f64 values. Records go through the `csv` crate
//! (quoting a header only where it needs it), streamed to `<file>.partial`.

use super::{due, partial_path, Observer, Sample};
use crate::algorithm::exchange::Exchange;
use crate::error::RunError;
use crate::scene::plan::{CsvPlan, Probe};
use crate::time::{ticks_to_seconds, Ticks};
use fmu_glue::state_bytes::{StateReader, StateWriter};
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::PathBuf;

/// A file that counts the bytes written to it (the stream's length at a
/// checkpoint, to cut it back there on a restart).
struct Counted {
    file: File,
    bytes: u64,
}

impl Write for Counted {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.file.write(buf)?;
        self.bytes += n as u64;
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

/// A CSV time-series writer.
pub struct CsvObserver {
    path: PathBuf,
    /// `time` and the column titles.
    header: Vec<String>,
    /// Slot and what to take from it, per column.
    columns: Vec<(usize, Probe)>,
    every: Option<Ticks>,
    next: Option<Ticks>,
    writer: Option<::csv::Writer<Counted>>,
    /// The record being written and the text of one field.
    record: ::csv::ByteRecord,
    field: String,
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
            .collect();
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
            record: ::csv::ByteRecord::new(),
            field: String::new(),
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
        self.record.clear();
        self.field.clear();
        let _ = write!(self.field, "{}", ticks_to_seconds(t));
        self.record.push_field(self.field.as_bytes());
        for (slot, probe) in &self.columns {
            let v = ex.get(*slot);
            let x = match probe {
                Probe::Element(_, i) => v[*i],
                Probe::Reduce(_, r) => r.apply(v),
            };
            self.field.clear();
            let _ = write!(self.field, "{x:e}");
            self.record.push_field(self.field.as_bytes());
        }
        let w = self
            .writer
            .as_mut()
            .ok_or_else(|| RunError::io(&self.path, "not open"))?;
        w.write_byte_record(&self.record)
            .map_err(|e| RunError::io(&self.path, e))
    }

    /// A CSV writer appending to `file`, which holds `bytes` already.
    fn open(file: File, bytes: u64) -> ::csv::Writer<Counted> {
        ::csv::Writer::from_writer(Counted { file, bytes })
    }
}

impl Observer for CsvObserver {
    fn start(&mut self, s: &Sample) -> Result<(), RunError> {
        let partial = partial_path(&self.path);
        if let Some(d) = partial.parent() {
            std::fs::create_dir_all(d).map_err(|e| RunError::io(d, e))?;
        }
        let f = File::create(&partial).map_err(|e| RunError::io(&partial, e))?;
        let mut w = Self::open(f, 0);
        w.write_record(&self.header)
            .map_err(|e| RunError::io(&partial, e))?;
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
        if let Some(w) = self.writer.take() {
            let counted = w
                .into_inner()
                .map_err(|e| RunError::io(&partial, e.error()))?;
            counted
                .file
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
        let written = match self.writer.as_mut() {
            Some(w) => {
                w.flush().map_err(|e| RunError::io(&self.path, e))?;
                w.get_ref().bytes
            }
            None => 0,
        };
        let mut out = StateWriter::new();
        out.u64(written);
        out.u64(self.next.unwrap_or(u64::MAX));
        Ok(out.finish())
    }

    fn restore(&mut self, state: &[u8]) -> Result<(), RunError> {
        let bad = |e: fmu_glue::UnitError| RunError::Checkpoint {
            path: self.path.clone(),
            message: e.to_string(),
        };
        let mut r = StateReader::new(state);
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
        self.writer = Some(Self::open(f, written));
        self.next = if next == u64::MAX { None } else { Some(next) };
        Ok(())
    }
}
