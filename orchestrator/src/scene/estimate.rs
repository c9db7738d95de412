//! What a scene will cost, from its plan alone (no unit instantiated, nothing
//! allocated): the number of macro steps and the size of the files its outputs
//! write. `tribobed check` prints it and `tribobed run` warns before its first
//! step when it exceeds [`WARN_MACRO_STEPS`] or [`WARN_OUTPUT_BYTES`]
//! (docs/scene-format.md, "Estimated work").
//!
//! - Macro steps: (stop - start) / step, rounded up; with an adaptive step the
//!   fewest possible, every step at `max_step` (retries add more).
//! - CSV: a header, a row at the start and one per sample (every macro step, or
//!   each `every` seconds, not more often than the macro step), about
//!   [`BYTES_PER_VALUE`] bytes per value (the time and every column, full
//!   precision as written) and a line end.
//! - VTK: one snapshot at the start and at the end, or each `every` seconds;
//!   [`BYTES_PER_VALUE`] bytes per value of every variable plus the XML
//!   around it, and the .pvd collection.
//! - Profiles: one CSV at the end, a row per cell column.
//!
//! Checkpoints (at most `keep` kept, their size is the units' state) and images
//! are not counted.

use super::plan::Plan;
use crate::time::{ticks_to_seconds, Ticks};

/// Above this many macro steps `check` and `run` warn (1e7: a day of wall time
/// at 10 ms a step; the ready scenes take at most 8000).
pub const WARN_MACRO_STEPS: u64 = 10_000_000;

/// Above this many bytes of output files `check` and `run` warn (10 GB).
pub const WARN_OUTPUT_BYTES: f64 = 1e10;

/// Bytes of one value in a CSV row or a VTK array: a full-precision number in
/// Rust's shortest round-trip form (e.g. `-1.2345678901234567e-5`) and its
/// separator.
pub const BYTES_PER_VALUE: f64 = 23.0;

/// One output's share of the estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputEstimate {
    /// The file (or file pattern) in the output folder.
    pub file: String,
    /// Rows (CSV) or snapshots (VTK) written.
    pub records: f64,
    /// Bytes written.
    pub bytes: f64,
}

/// The work of a run from `start` to `stop`.
#[derive(Debug, Clone, PartialEq)]
pub struct Workload {
    /// Simulated time span [ticks].
    pub span: Ticks,
    /// Macro steps (the fewest possible when `adaptive`).
    pub macro_steps: u64,
    /// The macro step is adaptive (`macro_steps` is then a lower bound).
    pub adaptive: bool,
    /// Per output file.
    pub outputs: Vec<OutputEstimate>,
}

/// Samples taken by an observer sampling every `every` (None: every macro step)
/// over `span`, never more than one per macro step.
fn samples(span: Ticks, every: Option<Ticks>, steps: u64) -> f64 {
    match every {
        Some(e) if e > 0 => ((span / e) as f64).min(steps as f64),
        _ => steps as f64,
    }
}

impl Workload {
    /// The work of running `plan` from `start` to `stop` [ticks] (the scene's,
    /// or a restart's time and `--stop-time`).
    pub fn between(plan: &Plan, start: Ticks, stop: Ticks) -> Self {
        let span = stop.saturating_sub(start);
        let step = match &plan.adaptive {
            Some(a) => a.max_step.max(1),
            None => plan.step.max(1),
        };
        let steps = span.div_ceil(step);
        let mut outputs = Vec::new();
        for c in &plan.outputs.csv {
            let rows = 1.0 + samples(span, c.every, steps);
            let header: usize = 5 + c.columns.iter().map(|(h, _)| h.len() + 1).sum::<usize>();
            let row = BYTES_PER_VALUE * (1 + c.columns.len()) as f64;
            outputs.push(OutputEstimate {
                file: c.file.clone(),
                records: rows,
                bytes: header as f64 + rows * row,
            });
        }
        for v in &plan.outputs.vtk {
            let snapshots = match v.every {
                Some(_) => 1.0 + samples(span, v.every, steps),
                None => 2.0,
            };
            let values: usize = v.variables.iter().map(|x| x.len()).sum();
            // Per array: its XML lines, an indent and a line end per grid row.
            let arrays: usize = v
                .variables
                .iter()
                .map(|x| x.len() / (v.grid.nx * v.grid.nz).max(1))
                .sum();
            let per_snapshot =
                600.0 + values as f64 * BYTES_PER_VALUE + (arrays * (100 + 11 * v.grid.nz)) as f64;
            outputs.push(OutputEstimate {
                file: format!("{}_*.vti + {}.pvd", v.name, v.name),
                records: snapshots,
                bytes: snapshots * (per_snapshot + 80.0) + 100.0,
            });
        }
        for p in &plan.outputs.profiles {
            let bytes = (p.grid.nx + 1) as f64 * BYTES_PER_VALUE * (1 + p.heights.len()) as f64;
            outputs.push(OutputEstimate {
                file: p.file.clone(),
                records: p.grid.nx as f64,
                bytes,
            });
        }
        Self {
            span,
            macro_steps: steps,
            adaptive: plan.adaptive.is_some(),
            outputs,
        }
    }

    /// The work of running `plan` from its start to its stop time.
    pub fn of(plan: &Plan) -> Self {
        Self::between(plan, plan.start, plan.stop)
    }

    /// Bytes of all outputs.
    pub fn output_bytes(&self) -> f64 {
        self.outputs.iter().map(|o| o.bytes).sum()
    }

    /// The warnings for the thresholds exceeded (empty when none is).
    pub fn warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        if self.macro_steps > WARN_MACRO_STEPS {
            w.push(format!(
                "this run takes {}{} macro steps ({} s of simulated time), above the {} this warning starts at: check stop_time and algorithm.{}",
                if self.adaptive { "at least " } else { "" },
                count(self.macro_steps as f64),
                ticks_to_seconds(self.span),
                count(WARN_MACRO_STEPS as f64),
                if self.adaptive { "adaptive.max_step" } else { "step" },
            ));
        }
        let total = self.output_bytes();
        if total > WARN_OUTPUT_BYTES {
            let mut parts: Vec<&OutputEstimate> = self.outputs.iter().collect();
            parts.sort_by(|a, b| b.bytes.total_cmp(&a.bytes));
            let largest: Vec<String> = parts
                .iter()
                .take(3)
                .map(|o| {
                    format!(
                        "{} {} in {} records",
                        o.file,
                        bytes(o.bytes),
                        count(o.records)
                    )
                })
                .collect();
            w.push(format!(
                "the outputs would write {}{}, above the {} this warning starts at ({}): check the outputs' `every`",
                if self.adaptive { "at least " } else { "about " },
                bytes(total),
                bytes(WARN_OUTPUT_BYTES),
                largest.join(", ")
            ));
        }
        w
    }
}

/// A count: exact below a million, else in scientific notation.
fn count(x: f64) -> String {
    if x < 1e6 {
        format!("{x:.0}")
    } else {
        format!("{x:.2e}")
    }
}

/// A size in B, kB, MB, GB, TB (powers of 1000), beyond that in scientific notation.
fn bytes(x: f64) -> String {
    const UNITS: [(f64, &str); 4] = [(1e12, "TB"), (1e9, "GB"), (1e6, "MB"), (1e3, "kB")];
    if x >= 1e15 {
        return format!("{x:.2e} bytes");
    }
    for (scale, unit) in UNITS {
        if x >= scale {
            return format!("{:.1} {unit}", x / scale);
        }
    }
    format!("{x:.0} B")
}

impl std::fmt::Display for Workload {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "estimate: {}{} macro steps, outputs {}{}",
            if self.adaptive { "at least " } else { "" },
            count(self.macro_steps as f64),
            if self.adaptive { "at least " } else { "about " },
            bytes(self.output_bytes())
        )?;
        for o in &self.outputs {
            writeln!(
                f,
                "  {}: {} records, {}",
                o.file,
                count(o.records),
                bytes(o.bytes)
            )?;
        }
        Ok(())
    }
}
