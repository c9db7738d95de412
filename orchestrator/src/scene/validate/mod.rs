//! Validation before any step: unknown units, variables and keys; causality;
//! unconnected inputs; types and array shapes; cycles the algorithm cannot
//! order; times that are not whole ticks. Every problem is collected (not just
//! the first) and names the file, line, column and key.
//!
//! One file per concern, in the order a scene is checked:
//! - [`header`]: `[scene]` (name, start and stop times) and the algorithm's
//!   kind and step;
//! - [`units`]: each `[[unit]]` (name, source, rate, start) and what the
//!   units need together; its [`parameters`] (types, sizes, memory, and the
//!   values a native unit refuses) and its [`inputs`] (default values), with
//!   [`values`] for Float64 numbers and arrays and [`draft`] for array shapes;
//! - [`references`]: `"unit.variable"` strings resolved with their causality;
//! - [`connections`]: `[[connection]]` and inputs left unconnected;
//! - [`order`]: the stepping order and the cycles it cannot break;
//! - [`step_control`]: the adaptive step and the retry policy;
//! - [`outputs`]: CSV, VTK and profile outputs, and the checkpoints.
//!
//! Which units the run instantiates is [`crate::skipping::read_units`].

mod connections;
mod draft;
mod header;
mod inputs;
mod order;
mod outputs;
mod parameters;
mod references;
mod step_control;
mod units;
mod values;

use super::load;
use super::location::{SceneError, SceneErrors, SourceText};
use super::plan::*;
use super::schema::SceneFile;
use crate::skipping;
use crate::time::{seconds_to_ticks, Ticks};
use crate::unit::registry::Registry;
use draft::{Draft, Drafts};
use fmu_glue::{Causality, UnitInfo};
use std::collections::BTreeSet;
use std::ops::Range;
use toml::Spanned;

/// Largest array any variable may have (values); larger is a scene error
/// (protects against structural parameters such as nx = 1e12).
pub const MAX_ARRAY_VALUES: u64 = 1 << 27;

/// Above this estimated memory need [bytes], `check` does not build a
/// native unit at the scene's sizes to try its parameter values (see
/// `parameters.rs`): it validates the sizes without allocating the fields.
pub const PROBE_BYTES: u64 = 256 << 20;

/// Validates a scene and resolves it into a [`Plan`].
pub fn validate(source: &SourceText, registry: &Registry) -> Result<Plan, SceneErrors> {
    let file = load::parse(source)?;
    let mut v = Validator {
        source,
        errors: Vec::new(),
        unavailable: BTreeSet::new(),
    };
    let plan = v.scene(&file, registry);
    if v.errors.is_empty() {
        if let Some(plan) = plan {
            return Ok(plan);
        }
    }
    v.errors.sort_by_key(|e| (e.line, e.column));
    Err(SceneErrors(v.errors))
}

struct Validator<'a> {
    source: &'a SourceText,
    errors: Vec<SceneError>,
    /// Units declared but not usable (their error is already reported):
    /// references to them are not reported again.
    unavailable: BTreeSet<String>,
}

fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "a parameter",
        Causality::StructuralParameter => "a structural parameter",
        Causality::Input => "an input",
        Causality::Output => "an output",
        Causality::Local => "a local variable",
        Causality::Independent => "the independent variable",
    }
}

fn list(names: impl Iterator<Item = String>) -> String {
    let v: Vec<String> = names.collect();
    if v.is_empty() {
        "none".to_string()
    } else {
        v.join(", ")
    }
}

impl Validator<'_> {
    fn err(&mut self, span: Range<usize>, key: &str, message: impl Into<String>) {
        let e = self.source.error(span, key, message);
        self.errors.push(e);
    }

    fn time(&mut self, value: &Spanned<f64>, key: &str) -> Option<Ticks> {
        match seconds_to_ticks(*value.get_ref()) {
            Ok(t) => Some(t),
            Err(m) => {
                self.err(value.span(), key, m);
                None
            }
        }
    }

    fn positive_time(&mut self, value: &Spanned<f64>, key: &str) -> Option<Ticks> {
        let t = self.time(value, key)?;
        if t == 0 {
            self.err(value.span(), key, "must be at least 1 ns");
            return None;
        }
        Some(t)
    }

    fn scene(&mut self, file: &SceneFile, registry: &Registry) -> Option<Plan> {
        let header = self.header(file);
        let alg = file.algorithm.get_ref();
        let drafts = Drafts::new(self.units(file, registry, &header, alg.adaptive.is_some()));
        let wiring = self.connections(file, &drafts);
        self.unconnected_inputs(&drafts, &wiring);
        let order = header
            .kind
            .and_then(|k| self.order(k, alg, &drafts, &wiring.connections));
        let adaptive = alg
            .adaptive
            .as_ref()
            .and_then(|a| self.adaptive(a.get_ref(), &drafts, header.step));
        let retry = self.retry(alg.retry.as_ref().map(|r| r.get_ref()));
        let outputs = self.outputs(
            file.output.as_ref().map(|o| o.get_ref()),
            &header.name,
            &drafts,
        );
        let checkpoint = file
            .checkpoint
            .as_ref()
            .and_then(|c| self.checkpoint(c.get_ref()));
        if !self.errors.is_empty() {
            return None;
        }
        let plan = Plan {
            name: header.name,
            file: self.source.path.clone(),
            start: header.start?,
            stop: header.stop?,
            step: header.step?,
            algorithm: header.kind?,
            order: order?,
            adaptive,
            retry: retry.unwrap_or(RetryPlan {
                max_retries: 0,
                factor: 0.5,
            }),
            units: drafts.into_plans(),
            connections: wiring.connections.into_iter().map(|(c, _)| c).collect(),
            outputs: outputs?,
            checkpoint,
            skipped_units: Vec::new(),
        };
        let plan = skipping::skip_unread(plan);
        self.output_paths(file, &plan);
        Some(plan)
    }

    /// The outputs' paths must all be writable at once below the scene's
    /// folder (`run` checks again on the folder it writes).
    fn output_paths(&mut self, file: &SceneFile, plan: &Plan) {
        let problems = super::output_paths::problems(plan, &plan.outputs.dir, false);
        for (key, message) in problems {
            let span = match (&file.checkpoint, &file.output) {
                (Some(c), _) if key.starts_with("checkpoint") => c.span(),
                (_, Some(o)) => o.span(),
                _ => file.scene.span(),
            };
            self.err(span, &key, message);
        }
    }
}

/// The UnitInfo of a native unit by registry name (for `check` summaries).
pub fn native_info(registry: &Registry, name: &str) -> Option<UnitInfo> {
    registry.get(name).map(|c| c().info())
}
