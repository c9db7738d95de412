//! Validation before any step: unknown units, variables and keys; causality;
//! unconnected inputs; types and array shapes; cycles the algorithm cannot
//! order; times that are not whole ticks. Every problem is collected (not just
//! the first) and names the file, line, column and key.

use super::load;
use super::location::{SceneError, SceneErrors, SourceText};
use super::plan::*;
use super::schema::{self, SceneFile};
use super::var_ref::{self, Selector};
use crate::number::num;
use crate::observer::output_lock::LOCK_FILE;
use crate::time::{seconds_to_ticks, Ticks};
use crate::unit::registry::Registry;
use fmu_glue::{memory_budget, Causality, Dimension, Start, UnitInfo, VarType, Variable};
use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::ops::Range;
use std::path::{Component, Path, PathBuf};
use toml::Spanned;

/// Largest array any variable may have (values); larger is a scene error
/// (protects against structural parameters such as nx = 1e12).
pub const MAX_ARRAY_VALUES: u64 = 1 << 27;

/// Above this estimated memory need [bytes], `check` does not build a
/// native unit at the scene's sizes to try its parameter values (see
/// `Validator::unit`): it validates the sizes without allocating the fields.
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

/// A unit while its scene entry is checked.
struct Draft {
    name: String,
    name_span: Range<usize>,
    plan: UnitPlan,
    /// Resolved structural parameter values (vr -> value).
    sizes: HashMap<u32, u64>,
    /// Estimated bytes the unit needs at these sizes.
    memory_need: u64,
}

/// "unit 'es' (nx = 4096, nz = 4096, n_phases = 8)": a unit and the
/// structural parameters that size it, for memory refusals.
fn describe_sizes(name: &str, info: &UnitInfo, sizes: &HashMap<u32, u64>) -> String {
    let given: Vec<String> = info
        .variables
        .iter()
        .filter(|v| v.causality == Causality::StructuralParameter)
        .filter_map(|v| sizes.get(&v.vr).map(|n| format!("{} = {n}", v.name)))
        .collect();
    if given.is_empty() {
        format!("unit '{name}'")
    } else {
        format!("unit '{name}' ({})", given.join(", "))
    }
}

impl Draft {
    fn var(&self, name: &str) -> Option<&Variable> {
        self.plan.info.variables.iter().find(|v| v.name == name)
    }
    fn shape(&self, var: &Variable) -> Result<Vec<usize>, String> {
        shape_of(var, &self.sizes)
    }
}

/// Array shape of a variable given the structural parameter values.
fn shape_of(var: &Variable, sizes: &HashMap<u32, u64>) -> Result<Vec<usize>, String> {
    let mut shape = Vec::with_capacity(var.dimensions.len());
    let mut total: u64 = 1;
    for d in &var.dimensions {
        let n = match d {
            Dimension::Fixed(n) => *n,
            Dimension::Structural(vr) => *sizes.get(vr).ok_or_else(|| {
                format!(
                    "dimension of '{}' refers to unknown structural parameter vr {vr}",
                    var.name
                )
            })?,
        };
        total = total.saturating_mul(n);
        shape.push(n as usize);
    }
    if total > MAX_ARRAY_VALUES {
        return Err(format!(
            "'{}' would have {total} values (more than the {MAX_ARRAY_VALUES} allowed): check its structural parameters",
            var.name
        ));
    }
    Ok(shape)
}

fn describe_shape(shape: &[usize]) -> String {
    if shape.is_empty() {
        "a scalar".to_string()
    } else {
        format!("an array {shape:?}")
    }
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

/// A relative path that stays inside its folder.
fn safe_relative(name: &str) -> bool {
    let p = Path::new(name);
    !name.is_empty()
        && p.components().all(|c| matches!(c, Component::Normal(_)))
        && !name.contains('\0')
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
        let scene = file.scene.get_ref();
        let name = scene.name.get_ref().clone();
        if name.is_empty()
            || !name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        {
            self.err(
                scene.name.span(),
                "scene.name",
                "a scene name uses only letters, digits, '_' and '-' (it names the output folder)",
            );
        }
        let start = match &scene.start_time {
            Some(s) => self.time(s, "scene.start_time"),
            None => Some(0),
        };
        let stop = self.time(&scene.stop_time, "scene.stop_time");
        if let (Some(a), Some(b)) = (start, stop) {
            if b <= a {
                self.err(
                    scene.stop_time.span(),
                    "scene.stop_time",
                    format!(
                        "stop_time must be after start_time ({} s)",
                        crate::time::ticks_to_seconds(a)
                    ),
                );
            }
        }

        let alg = file.algorithm.get_ref();
        let kind = match alg.kind.get_ref().as_str() {
            "rokkam" => Some(AlgorithmKind::Rokkam),
            "jacobi" => Some(AlgorithmKind::Jacobi),
            other => {
                self.err(
                    alg.kind.span(),
                    "algorithm.kind",
                    format!("unknown algorithm '{other}' (use \"rokkam\" or \"jacobi\")"),
                );
                None
            }
        };
        let step = self.positive_time(&alg.step, "algorithm.step");

        // Units.
        let mut drafts: Vec<Draft> = Vec::new();
        let mut seen: BTreeMap<String, Range<usize>> = BTreeMap::new();
        for (i, u) in file.units.iter().enumerate() {
            let draft = self.unit(
                i,
                u.get_ref(),
                u.span(),
                registry,
                step,
                alg.adaptive.is_some(),
            );
            if draft.is_none() {
                self.unavailable.insert(u.get_ref().name.get_ref().clone());
            }
            if let Some(d) = draft {
                if let Some(first) = seen.get(&d.name) {
                    let (l, c) = self.source.line_column(first.start);
                    self.err(
                        d.name_span.clone(),
                        &format!("unit.{}", d.name),
                        format!("duplicate unit name (first defined at line {l}, column {c})"),
                    );
                    continue;
                }
                seen.insert(d.name.clone(), d.name_span.clone());
                drafts.push(d);
            }
        }
        if file.units.is_empty() {
            self.err(file.scene.span(), "unit", "the scene has no [[unit]]");
        }
        // All units live at once: their needs add up.
        if drafts.len() > 1 {
            let total = drafts
                .iter()
                .fold(0u64, |t, d| t.saturating_add(d.memory_need));
            if let Err(m) = memory_budget::check(
                &format!("the scene's {} units together", drafts.len()),
                total,
            ) {
                if drafts
                    .iter()
                    .all(|d| memory_budget::check("", d.memory_need).is_ok())
                {
                    self.err(file.scene.span(), "unit", m);
                }
            }
        }
        // Per-unit start times lie in [start_time, stop_time).
        if let (Some(a), Some(b)) = (start, stop) {
            for d in &drafts {
                let Some(t) = d.plan.start else { continue };
                let Some(u) = file
                    .units
                    .iter()
                    .find(|u| *u.get_ref().name.get_ref() == d.name)
                else {
                    continue;
                };
                let Some(span) = u.get_ref().start.as_ref().map(|s| s.span()) else {
                    continue;
                };
                if t < a || t >= b {
                    self.err(
                        span,
                        &format!("unit.{}.start", d.name),
                        format!(
                            "a unit's start must lie in [start_time, stop_time) = [{} s, {} s)",
                            crate::time::ticks_to_seconds(a),
                            crate::time::ticks_to_seconds(b)
                        ),
                    );
                }
            }
        }
        let index: HashMap<String, usize> = drafts
            .iter()
            .enumerate()
            .map(|(i, d)| (d.name.clone(), i))
            .collect();

        // Connections.
        let mut connections: Vec<(ConnectionPlan, Range<usize>)> = Vec::new();
        let mut fed: HashMap<(usize, u32), usize> = HashMap::new();
        // Inputs some connection names, valid or not: a refused connection is
        // reported once, not again as an input that is "not connected".
        let mut named: BTreeSet<(usize, u32)> = BTreeSet::new();
        for (i, c) in file.connections.iter().enumerate() {
            let c_ref = c.get_ref();
            let key = format!("connection[{i}]");
            let from = self.resolve(
                &drafts,
                &index,
                &c_ref.from,
                &format!("{key}.from"),
                &[Causality::Output],
                "an output",
            );
            let to = self.resolve(
                &drafts,
                &index,
                &c_ref.to,
                &format!("{key}.to"),
                &[Causality::Input],
                "an input",
            );
            if let Some((to, _)) = &to {
                named.insert((to.unit, to.vr));
            }
            let (Some((from, fty)), Some((to, tty))) = (from, to) else {
                continue;
            };
            if from.unit == to.unit {
                self.err(
                    c_ref.to.span(),
                    &format!("{key}.to"),
                    format!(
                        "connection from '{}' to '{}' links unit '{}' to itself: a unit cannot feed its own input (give the value under [unit.inputs] instead)",
                        c_ref.from.get_ref(),
                        c_ref.to.get_ref(),
                        drafts[to.unit].name
                    ),
                );
                continue;
            }
            if fty != tty {
                self.err(
                    c_ref.to.span(),
                    &format!("{key}.to"),
                    format!(
                        "type mismatch: '{}' is {fty:?} but '{}' is {tty:?}",
                        from.name, to.name
                    ),
                );
                continue;
            }
            if fty != VarType::Float64 {
                self.err(
                    c_ref.from.span(),
                    &format!("{key}.from"),
                    format!(
                        "'{}' is {fty:?}: connections carry Float64 values only",
                        from.name
                    ),
                );
                continue;
            }
            if from.shape != to.shape {
                self.err(
                    c_ref.to.span(),
                    &format!("{key}.to"),
                    format!(
                        "array shape mismatch: '{}' is {} but '{}' is {} (check the units' grid sizes)",
                        from.name, describe_shape(&from.shape), to.name, describe_shape(&to.shape)
                    ),
                );
                continue;
            }
            if let Some(prev) = fed.get(&(to.unit, to.vr)) {
                self.err(
                    c_ref.to.span(),
                    &format!("{key}.to"),
                    format!("input '{}' is already fed by connection[{prev}]", to.name),
                );
                continue;
            }
            fed.insert((to.unit, to.vr), i);
            let lagged = c_ref.lagged.as_ref().is_some_and(|l| *l.get_ref());
            connections.push((ConnectionPlan { from, to, lagged }, c.span()));
        }

        // Every input connected or defaulted.
        for (ui, d) in drafts.iter().enumerate() {
            let defaulted: BTreeSet<u32> =
                d.plan.input_defaults.iter().map(|(vr, _)| *vr).collect();
            let missing: Vec<(String, u32)> = d
                .plan
                .info
                .variables
                .iter()
                .filter(|v| v.causality == Causality::Input)
                .filter(|v| {
                    !fed.contains_key(&(ui, v.vr))
                        && !named.contains(&(ui, v.vr))
                        && !defaulted.contains(&v.vr)
                        && v.start == Start::None
                })
                .map(|v| (v.name.clone(), v.vr))
                .collect();
            for (var, vr) in missing {
                let _ = vr;
                self.err(
                    d.name_span.clone(),
                    &format!("unit.{}.inputs.{var}", d.name),
                    format!(
                        "input '{}.{var}' is not connected and has no default: add a [[connection]] with to = \"{}.{var}\" or set it under [unit.inputs]",
                        d.name, d.name
                    ),
                );
            }
            for (vr, _) in &d.plan.input_defaults {
                if let Some(c) = fed.get(&(ui, *vr)) {
                    let var = d
                        .plan
                        .info
                        .variables
                        .iter()
                        .find(|v| v.vr == *vr)
                        .map_or("?".into(), |v| v.name.clone());
                    self.err(d.name_span.clone(), &format!("unit.{}.inputs.{var}", d.name), format!("input '{var}' has a default but is also fed by connection[{c}]: remove one"));
                }
            }
        }

        // Order.
        let order = kind.and_then(|k| self.order(k, alg, &drafts, &index, &connections));

        // Adaptive and retry.
        let adaptive = alg
            .adaptive
            .as_ref()
            .and_then(|a| self.adaptive(a.get_ref(), &drafts, &index, step));
        let retry = self.retry(alg.retry.as_ref().map(|r| r.get_ref()));

        // Outputs.
        let outputs = self.outputs(
            file.output.as_ref().map(|o| o.get_ref()),
            &name,
            &drafts,
            &index,
        );
        let checkpoint = file
            .checkpoint
            .as_ref()
            .and_then(|c| self.checkpoint(c.get_ref()));

        if !self.errors.is_empty() {
            return None;
        }
        let (kind, step, start, stop, order, outputs) =
            (kind?, step?, start?, stop?, order?, outputs?);

        // Skipping: a unit is instantiated only if an observer (or the adaptive
        // step) reads it, or it feeds a unit that is.
        let mut active = vec![false; drafts.len()];
        let mut stack: Vec<usize> = Vec::new();
        let mut mark = |u: usize, stack: &mut Vec<usize>| {
            if !active[u] {
                active[u] = true;
                stack.push(u);
            }
        };
        for c in &outputs.csv {
            for (_, p) in &c.columns {
                mark(p.var().unit, &mut stack);
            }
        }
        for v in &outputs.vtk {
            for var in &v.variables {
                mark(var.unit, &mut stack);
            }
        }
        for p in &outputs.profiles {
            mark(p.variable.unit, &mut stack);
            if let Some(w) = &p.weight {
                mark(w.unit, &mut stack);
            }
        }
        if let Some(a) = &adaptive {
            mark(a.from.unit, &mut stack);
        }
        while let Some(u) = stack.pop() {
            for (c, _) in &connections {
                if c.to.unit == u {
                    mark(c.from.unit, &mut stack);
                }
            }
        }
        let mut units: Vec<UnitPlan> = drafts.into_iter().map(|d| d.plan).collect();
        let mut skipped_units = Vec::new();
        for (i, u) in units.iter_mut().enumerate() {
            u.active = active[i];
            if !u.active {
                skipped_units.push((
                    u.name.clone(),
                    "no observer reads its outputs, directly or through other units".to_string(),
                ));
            }
        }
        let order: Vec<usize> = order.into_iter().filter(|u| active[*u]).collect();
        let connections: Vec<ConnectionPlan> = connections
            .into_iter()
            .map(|(c, _)| c)
            .filter(|c| active[c.to.unit])
            .collect();
        let plan = Plan {
            name,
            file: self.source.path.clone(),
            start,
            stop,
            step,
            algorithm: kind,
            order,
            adaptive,
            retry: retry.unwrap_or(RetryPlan {
                max_retries: 0,
                factor: 0.5,
            }),
            units,
            connections,
            outputs,
            checkpoint,
            skipped_units,
        };
        // The outputs' paths must all be writable at once below the scene's
        // folder (`run` checks again on the folder it writes).
        let problems = super::output_paths::problems(&plan, &plan.outputs.dir, false);
        for (key, message) in problems {
            let span = match (&file.checkpoint, &file.output) {
                (Some(c), _) if key.starts_with("checkpoint") => c.span(),
                (_, Some(o)) => o.span(),
                _ => file.scene.span(),
            };
            self.err(span, &key, message);
        }
        Some(plan)
    }

    #[allow(clippy::too_many_arguments)]
    fn unit(
        &mut self,
        i: usize,
        u: &schema::UnitSection,
        span: Range<usize>,
        registry: &Registry,
        step: Option<Ticks>,
        adaptive: bool,
    ) -> Option<Draft> {
        let name = u.name.get_ref().clone();
        let key = if name.is_empty() {
            format!("unit[{i}]")
        } else {
            format!("unit.{name}")
        };
        if name.is_empty()
            || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
            || name.starts_with(|c: char| c.is_ascii_digit())
        {
            self.err(
                u.name.span(),
                &format!("{key}.name"),
                "a unit name is an identifier (letters, digits, '_'; no '.')",
            );
            return None;
        }
        // The native unit's constructor, for probes at its default sizes.
        let mut probe_ctor = None;
        let (source, info, native) = match (&u.native, &u.fmu) {
            (Some(n), None) => {
                let model = n.get_ref();
                if let Some(msg) = registry.planned(model) {
                    self.err(
                        n.span(),
                        &format!("{key}.native"),
                        format!("native unit '{model}': {msg}"),
                    );
                    return None;
                }
                let Some(ctor) = registry.get(model) else {
                    self.err(
                        n.span(),
                        &format!("{key}.native"),
                        format!(
                            "unknown native unit '{model}' (available: {})",
                            registry.names().join(", ")
                        ),
                    );
                    return None;
                };
                let unit = ctor();
                probe_ctor = Some(ctor);
                (UnitSource::Native(model.clone()), unit.info(), Some(unit))
            }
            (None, Some(f)) => {
                let dir = self.source.path.parent().unwrap_or(Path::new("."));
                let path: PathBuf = dir.join(f.get_ref());
                match crate::unit::fmu::describe(&path) {
                    Ok(info) => (UnitSource::Fmu(path), info, None),
                    Err(m) => {
                        self.err(f.span(), &format!("{key}.fmu"), m);
                        return None;
                    }
                }
            }
            (Some(_), Some(f)) => {
                self.err(
                    f.span(),
                    &format!("{key}.fmu"),
                    "give either `native` or `fmu`, not both",
                );
                return None;
            }
            (None, None) => {
                self.err(
                    span,
                    &key,
                    "a unit needs `native = \"...\"` or `fmu = \"path.fmu\"`",
                );
                return None;
            }
        };
        let mut native = native;
        let mut plan = UnitPlan {
            name: name.clone(),
            source,
            every: 1,
            start: None,
            info,
            uint_params: vec![],
            float_params: vec![],
            bool_params: vec![],
            input_defaults: vec![],
            active: true,
        };

        // Multirate.
        match (&u.step, &u.every) {
            (Some(_), Some(e)) => self.err(
                e.span(),
                &format!("{key}.every"),
                "give either `step` or `every`, not both",
            ),
            (Some(s), None) => {
                if adaptive {
                    self.err(s.span(), &format!("{key}.step"), "with an adaptive algorithm step, a unit's rate is given as `every` (macro steps)");
                } else if let (Some(t), Some(base)) =
                    (self.positive_time(s, &format!("{key}.step")), step)
                {
                    if t % base != 0 {
                        self.err(
                            s.span(),
                            &format!("{key}.step"),
                            format!(
                                "{} s is not an integer multiple of algorithm.step ({} s)",
                                num(*s.get_ref()),
                                crate::time::ticks_to_seconds(base)
                            ),
                        );
                    } else {
                        plan.every = t / base;
                    }
                }
            }
            (None, Some(e)) => {
                let n = *e.get_ref();
                if n == 0 || n > 1_000_000_000 {
                    self.err(
                        e.span(),
                        &format!("{key}.every"),
                        "every is a number of macro steps, 1 to 1e9",
                    );
                } else {
                    plan.every = n;
                }
            }
            (None, None) => {}
        }

        if let Some(st) = &u.start {
            plan.start = self.time(st, &format!("{key}.start"));
        }

        // Structural parameters first: they size the arrays.
        let mut sizes: HashMap<u32, u64> = HashMap::new();
        for v in &plan.info.variables {
            if v.causality == Causality::StructuralParameter {
                if let Start::UInt64(s) = v.start {
                    sizes.insert(v.vr, s);
                }
            }
        }
        let mut params: Vec<(&Spanned<String>, &Spanned<toml::Value>, Variable)> = Vec::new();
        for (k, value) in &u.parameters {
            let pkey = format!("{key}.parameters.{}", k.get_ref());
            let Some(var) = plan
                .info
                .variables
                .iter()
                .find(|v| v.name == *k.get_ref())
                .cloned()
            else {
                let known = list(
                    plan.info
                        .variables
                        .iter()
                        .filter(|v| {
                            matches!(
                                v.causality,
                                Causality::Parameter | Causality::StructuralParameter
                            )
                        })
                        .map(|v| v.name.clone()),
                );
                self.err(
                    k.span(),
                    &pkey,
                    format!(
                        "unknown parameter '{}' of unit '{name}' (parameters: {known})",
                        k.get_ref()
                    ),
                );
                continue;
            };
            match var.causality {
                Causality::Parameter | Causality::StructuralParameter => {}
                Causality::Input => {
                    self.err(
                        k.span(),
                        &pkey,
                        format!(
                            "'{}' is an input: give its value under [unit.inputs] (or connect it)",
                            var.name
                        ),
                    );
                    continue;
                }
                c => {
                    self.err(
                        k.span(),
                        &pkey,
                        format!("'{}' is {} and cannot be set", var.name, causality_name(c)),
                    );
                    continue;
                }
            }
            if var.causality == Causality::StructuralParameter {
                match value.get_ref() {
                    toml::Value::Integer(n) if *n >= 0 => {
                        sizes.insert(var.vr, *n as u64);
                    }
                    _ => {
                        self.err(
                            value.span(),
                            &pkey,
                            format!(
                                "structural parameter '{}' is a non-negative integer",
                                var.name
                            ),
                        );
                        continue;
                    }
                }
            }
            params.push((k, value, var));
        }
        // The unit at these sizes must fit the memory budget; otherwise
        // nothing of that size is built, not even here.
        let mut need = 0;
        if plan
            .info
            .variables
            .iter()
            .all(|v| shape_of(v, &sizes).is_ok())
        {
            let size = |vr: u32| sizes.get(&vr).copied();
            need = match native.as_ref() {
                Some(unit) => unit.memory_need(&size),
                None => memory_budget::declared_bytes(&plan.info, &size)
                    .saturating_mul(memory_budget::DEFAULT_WORKING_SET_FACTOR),
            };
            // The plan holds the scene's input defaults expanded to arrays.
            for k in u.inputs.keys() {
                if let Some(v) = plan.info.variables.iter().find(|v| v.name == *k.get_ref()) {
                    let n = v.len_with(size).map_or(u64::MAX, |n| n as u64);
                    need = need.saturating_add(n.saturating_mul(8));
                }
            }
            if let Err(m) = memory_budget::check(&describe_sizes(&name, &plan.info, &sizes), need) {
                // Nothing of that size is built, not even the inputs' defaults.
                self.err(u.name.span(), &key, m);
                return None;
            }
        }
        // Apply on a native instance too, so that values the unit refuses are
        // reported here, at the value, before any run. A unit that would
        // need more than PROBE_BYTES is not built at the scene's sizes: each
        // structural parameter is tried alone on a fresh instance (the
        // others at their defaults), the other values on an instance at the
        // default sizes, and array values are checked for length only.
        let small = need <= PROBE_BYTES;
        for (k, value, var) in params {
            let pkey = format!("{key}.parameters.{}", k.get_ref());
            let shape = match shape_of(&var, &sizes) {
                Ok(s) => s,
                Err(m) => {
                    self.err(value.span(), &pkey, m);
                    continue;
                }
            };
            let len: usize = shape.iter().product();
            let applied = match var.ty {
                VarType::UInt64 => match value.get_ref() {
                    toml::Value::Integer(n) if *n >= 0 => {
                        plan.uint_params.push((var.vr, *n as u64));
                        if small || var.causality != Causality::StructuralParameter {
                            native.as_mut().map(|u| u.set_uint64(var.vr, *n as u64))
                        } else {
                            probe_ctor.map(|ctor| ctor().set_uint64(var.vr, *n as u64))
                        }
                    }
                    _ => {
                        self.err(
                            value.span(),
                            &pkey,
                            format!(
                                "type mismatch: '{}' is UInt64, give a non-negative integer",
                                var.name
                            ),
                        );
                        continue;
                    }
                },
                VarType::Boolean => match value.get_ref() {
                    toml::Value::Boolean(b) => {
                        plan.bool_params.push((var.vr, *b));
                        native.as_mut().map(|u| u.set_boolean(var.vr, *b))
                    }
                    _ => {
                        self.err(
                            value.span(),
                            &pkey,
                            format!(
                                "type mismatch: '{}' is Boolean, give true or false",
                                var.name
                            ),
                        );
                        continue;
                    }
                },
                VarType::Float64 => match self.floats(value, len, &pkey, &var.name) {
                    Some(vals) => {
                        plan.float_params.push((var.vr, vals.clone()));
                        None
                    }
                    None => continue,
                },
            };
            if let Some(Err(e)) = applied {
                self.err(
                    value.span(),
                    &pkey,
                    format!("unit '{name}' refuses this value: {e}"),
                );
            }
        }
        // Structural parameters must be set before the others.
        plan.uint_params.sort_by_key(|(vr, _)| {
            let structural = plan
                .info
                .variables
                .iter()
                .any(|v| v.vr == *vr && v.causality == Causality::StructuralParameter);
            (!structural, *vr)
        });
        // Every array size must be within bounds.
        for var in &plan.info.variables {
            if let Err(m) = shape_of(var, &sizes) {
                self.err(u.name.span(), &key, m);
                return None;
            }
        }
        // Float64 values on the native instance, as the run sets them:
        // scalars before initialization, arrays after (allocated there).
        if let Some(unit) = native.as_mut() {
            let is_array = |vr: &u32| {
                plan.info
                    .variables
                    .iter()
                    .any(|v| v.vr == *vr && !v.dimensions.is_empty())
            };
            let mut refused = Vec::new();
            for (vr, vals) in plan.float_params.iter().filter(|(vr, _)| !is_array(vr)) {
                if let Err(e) = unit.set_float64(*vr, vals) {
                    refused.push((*vr, e));
                }
            }
            if unit.enter_initialization(0.0).is_ok() && small {
                for (vr, vals) in plan.float_params.iter().filter(|(vr, _)| is_array(vr)) {
                    if let Err(e) = unit.set_float64(*vr, vals) {
                        refused.push((*vr, e));
                    }
                }
            }
            for (vr, e) in refused {
                let pname = plan
                    .info
                    .variables
                    .iter()
                    .find(|v| v.vr == vr)
                    .map_or(String::new(), |v| v.name.clone());
                let span = u
                    .parameters
                    .iter()
                    .find(|(k, _)| *k.get_ref() == pname)
                    .map_or(span.clone(), |(_, v)| v.span());
                self.err(
                    span,
                    &format!("{key}.parameters.{pname}"),
                    format!("unit '{name}' refuses this value: {e}"),
                );
            }
        }

        // Inputs given in the scene.
        let draft = Draft {
            name: name.clone(),
            name_span: u.name.span(),
            plan,
            sizes,
            memory_need: need,
        };
        let mut defaults = Vec::new();
        for (k, value) in &u.inputs {
            let ikey = format!("{key}.inputs.{}", k.get_ref());
            let Some(var) = draft.var(k.get_ref()) else {
                let known = list(
                    draft
                        .plan
                        .info
                        .variables
                        .iter()
                        .filter(|v| v.causality == Causality::Input)
                        .map(|v| v.name.clone()),
                );
                self.err(
                    k.span(),
                    &ikey,
                    format!(
                        "unknown input '{}' of unit '{name}' (inputs: {known})",
                        k.get_ref()
                    ),
                );
                continue;
            };
            if var.causality != Causality::Input {
                self.err(
                    k.span(),
                    &ikey,
                    format!(
                        "'{}' is {}, not an input",
                        var.name,
                        causality_name(var.causality)
                    ),
                );
                continue;
            }
            if var.ty != VarType::Float64 {
                self.err(
                    k.span(),
                    &ikey,
                    format!(
                        "'{}' is {:?}: only Float64 inputs take defaults",
                        var.name, var.ty
                    ),
                );
                continue;
            }
            let len: usize = draft.shape(var).map(|s| s.iter().product()).unwrap_or(1);
            let vname = var.name.clone();
            let vr = var.vr;
            if let Some(vals) = self.floats(value, len, &ikey, &vname) {
                defaults.push((vr, vals));
            }
        }
        let mut draft = draft;
        draft.plan.input_defaults = defaults;
        Some(draft)
    }

    /// A Float64 value: a number (broadcast to every element) or an array of
    /// exactly `len` numbers.
    fn floats(
        &mut self,
        value: &Spanned<toml::Value>,
        len: usize,
        key: &str,
        var: &str,
    ) -> Option<Vec<f64>> {
        let num = |v: &toml::Value| match v {
            toml::Value::Float(f) => Some(*f),
            toml::Value::Integer(i) => Some(*i as f64),
            _ => None,
        };
        let vals = match value.get_ref() {
            toml::Value::Array(a) => {
                if a.len() != len {
                    self.err(
                        value.span(),
                        key,
                        format!(
                            "array shape mismatch: '{var}' has {len} values, the scene gives {}",
                            a.len()
                        ),
                    );
                    return None;
                }
                let mut out = Vec::with_capacity(a.len());
                for x in a {
                    match num(x) {
                        Some(f) => out.push(f),
                        None => {
                            self.err(
                                value.span(),
                                key,
                                format!(
                                    "type mismatch: '{var}' is Float64, the array holds {}",
                                    x.type_str()
                                ),
                            );
                            return None;
                        }
                    }
                }
                out
            }
            v => match num(v) {
                Some(f) => vec![f; len],
                None => {
                    self.err(
                        value.span(),
                        key,
                        format!("type mismatch: '{var}' is Float64, got {}", v.type_str()),
                    );
                    return None;
                }
            },
        };
        if let Some(bad) = vals.iter().find(|x| !x.is_finite()) {
            self.err(
                value.span(),
                key,
                format!("'{var}' must be finite, got {bad}"),
            );
            return None;
        }
        Some(vals)
    }

    /// Resolves `"unit.variable"` (whole variable) with a causality check.
    fn resolve(
        &mut self,
        drafts: &[Draft],
        index: &HashMap<String, usize>,
        text: &Spanned<String>,
        key: &str,
        allowed: &[Causality],
        what: &str,
    ) -> Option<(VarRef, VarType)> {
        let (r, sel) = self.resolve_any(drafts, index, text, key, allowed, what)?;
        if sel != Selector::Whole {
            self.err(
                text.span(),
                key,
                "connections copy whole variables: drop the index or reduction",
            );
            return None;
        }
        Some(r)
    }

    fn resolve_any(
        &mut self,
        drafts: &[Draft],
        index: &HashMap<String, usize>,
        text: &Spanned<String>,
        key: &str,
        allowed: &[Causality],
        what: &str,
    ) -> Option<((VarRef, VarType), Selector)> {
        let parsed = match var_ref::parse(text.get_ref()) {
            Ok(p) => p,
            Err(m) => {
                self.err(text.span(), key, m);
                return None;
            }
        };
        let Some(&ui) = index.get(parsed.unit) else {
            if self.unavailable.contains(parsed.unit) {
                return None;
            }
            self.err(
                text.span(),
                key,
                format!(
                    "unknown unit '{}' (units: {})",
                    parsed.unit,
                    list(drafts.iter().map(|d| d.name.clone()))
                ),
            );
            return None;
        };
        let d = &drafts[ui];
        let Some(var) = d.var(parsed.variable) else {
            let known = list(
                d.plan
                    .info
                    .variables
                    .iter()
                    .filter(|v| allowed.contains(&v.causality))
                    .map(|v| v.name.clone()),
            );
            self.err(
                text.span(),
                key,
                format!(
                    "unknown variable '{}' of unit '{}' ({what}s: {known})",
                    parsed.variable, d.name
                ),
            );
            return None;
        };
        if !allowed.contains(&var.causality) {
            self.err(
                text.span(),
                key,
                format!(
                    "causality: '{}.{}' is {}, here it must be {what}",
                    d.name,
                    var.name,
                    causality_name(var.causality)
                ),
            );
            return None;
        }
        let shape = match d.shape(var) {
            Ok(s) => s,
            Err(m) => {
                self.err(text.span(), key, m);
                return None;
            }
        };
        Some((
            (
                VarRef {
                    unit: ui,
                    vr: var.vr,
                    name: format!("{}.{}", d.name, var.name),
                    shape,
                },
                var.ty,
            ),
            parsed.selector,
        ))
    }

    fn order(
        &mut self,
        kind: AlgorithmKind,
        alg: &schema::AlgorithmSection,
        drafts: &[Draft],
        index: &HashMap<String, usize>,
        connections: &[(ConnectionPlan, Range<usize>)],
    ) -> Option<Vec<usize>> {
        if let Some(order) = &alg.order {
            let mut out = Vec::new();
            let mut seen = BTreeSet::new();
            for name in order.get_ref() {
                match index.get(name.get_ref()) {
                    Some(&i) if seen.insert(i) => out.push(i),
                    Some(_) => self.err(
                        name.span(),
                        "algorithm.order",
                        format!("unit '{}' appears twice", name.get_ref()),
                    ),
                    None if self.unavailable.contains(name.get_ref()) => {}
                    None => self.err(
                        name.span(),
                        "algorithm.order",
                        format!("unknown unit '{}'", name.get_ref()),
                    ),
                }
            }
            for (i, d) in drafts.iter().enumerate() {
                if !seen.contains(&i) {
                    self.err(
                        order.span(),
                        "algorithm.order",
                        format!("unit '{}' is missing from the order", d.name),
                    );
                }
            }
            if out.len() != drafts.len() {
                return None;
            }
            if kind == AlgorithmKind::Rokkam {
                let pos: HashMap<usize, usize> =
                    out.iter().enumerate().map(|(p, u)| (*u, p)).collect();
                for (ci, (c, span)) in connections.iter().enumerate() {
                    if !c.lagged && pos[&c.from.unit] > pos[&c.to.unit] {
                        self.err(
                            span.clone(),
                            &format!("connection[{ci}]"),
                            format!(
                                "'{}' -> '{}' goes against algorithm.order ('{}' steps after '{}'): mark it `lagged = true` (the value then comes from the previous exchange, as the force in Rokkam's algorithm) or change the order",
                                c.from.name, c.to.name, drafts[c.from.unit].name, drafts[c.to.unit].name
                            ),
                        );
                    }
                }
            }
            return Some(out);
        }
        if kind == AlgorithmKind::Jacobi {
            return Some((0..drafts.len()).collect());
        }
        // Topological order of the non-lagged connections (Kahn), ties broken
        // by declaration order.
        let n = drafts.len();
        let mut indegree = vec![0usize; n];
        let edges: Vec<(usize, usize, usize)> = connections
            .iter()
            .enumerate()
            .filter(|(_, (c, _))| !c.lagged)
            .map(|(i, (c, _))| (c.from.unit, c.to.unit, i))
            .collect();
        for &(_, b, _) in &edges {
            indegree[b] += 1;
        }
        let mut done = vec![false; n];
        let mut out = Vec::with_capacity(n);
        while out.len() < n {
            let Some(next) = (0..n).find(|&u| !done[u] && indegree[u] == 0) else {
                break;
            };
            done[next] = true;
            out.push(next);
            for &(a, b, _) in &edges {
                if a == next {
                    indegree[b] -= 1;
                }
            }
        }
        if out.len() == n {
            return Some(out);
        }
        // Find one cycle among the remaining units and report it.
        let start = (0..n).find(|&u| !done[u]).unwrap_or(0);
        let mut path = vec![start];
        let mut via: Vec<usize> = Vec::new();
        let mut cur = start;
        while let Some(&(_, b, ci)) = edges.iter().find(|&&(a, b, _)| a == cur && !done[b]) {
            via.push(ci);
            if let Some(p) = path.iter().position(|&u| u == b) {
                let cycle: Vec<String> = path[p..]
                    .iter()
                    .chain(std::iter::once(&b))
                    .map(|&u| drafts[u].name.clone())
                    .collect();
                let first_conn = via[p];
                let (_, span) = &connections[first_conn];
                self.err(
                    span.clone(),
                    &format!("connection[{first_conn}]"),
                    format!(
                        "cycle the rokkam algorithm cannot order: {} — mark one connection `lagged = true`, give algorithm.order, or use kind = \"jacobi\"",
                        cycle.join(" -> ")
                    ),
                );
                return None;
            }
            path.push(b);
            cur = b;
            if path.len() > n + 1 {
                break;
            }
        }
        self.err(
            alg.kind.span(),
            "algorithm",
            "the connections form a cycle the rokkam algorithm cannot order",
        );
        None
    }

    fn adaptive(
        &mut self,
        a: &schema::AdaptiveSection,
        drafts: &[Draft],
        index: &HashMap<String, usize>,
        step: Option<Ticks>,
    ) -> Option<AdaptivePlan> {
        let key = "algorithm.adaptive.from";
        let ((from, ty), sel) = self.resolve_any(
            drafts,
            index,
            &a.from,
            key,
            &[Causality::Output],
            "an output",
        )?;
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

    fn retry(&mut self, r: Option<&schema::RetrySection>) -> Option<RetryPlan> {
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

    fn file_name(&mut self, s: &Spanned<String>, key: &str) -> Option<String> {
        if safe_relative(s.get_ref()) {
            Some(s.get_ref().clone())
        } else {
            self.err(s.span(), key, format!("'{}' must be a relative file name inside the output folder (no '..', not absolute)", s.get_ref()));
            None
        }
    }

    fn grid(
        &mut self,
        shape: &[usize],
        spacing: &Spanned<Vec<f64>>,
        origin: Option<&Spanned<Vec<f64>>>,
        key: &str,
    ) -> Option<GridPlan> {
        let sp = spacing.get_ref();
        if sp.len() != 2 || sp.iter().any(|d| !(d.is_finite() && *d > 0.0)) {
            self.err(
                spacing.span(),
                &format!("{key}.spacing"),
                "spacing is [dx, dz] in m, both > 0",
            );
            return None;
        }
        let (x0, z0) = match origin {
            Some(o) if o.get_ref().len() == 2 && o.get_ref().iter().all(|x| x.is_finite()) => {
                (o.get_ref()[0], o.get_ref()[1])
            }
            Some(o) => {
                self.err(
                    o.span(),
                    &format!("{key}.origin"),
                    "origin is [x0, z0] in m",
                );
                return None;
            }
            None => (0.0, 0.0),
        };
        let n = shape.len();
        Some(GridPlan {
            nx: shape[n - 1],
            nz: shape[n - 2],
            dx: sp[0],
            dz: sp[1],
            x0,
            z0,
        })
    }

    fn field(
        &mut self,
        drafts: &[Draft],
        index: &HashMap<String, usize>,
        text: &Spanned<String>,
        key: &str,
    ) -> Option<VarRef> {
        let readable = [Causality::Output, Causality::Local];
        let ((var, ty), sel) =
            self.resolve_any(drafts, index, text, key, &readable, "an output or local")?;
        if sel != Selector::Whole || ty != VarType::Float64 || !(2..=3).contains(&var.shape.len()) {
            self.err(text.span(), key, format!("'{}' must be a Float64 field with dimensions [nz, nx] or [nphase, nz, nx] (it is {})", var.name, describe_shape(&var.shape)));
            return None;
        }
        Some(var)
    }

    fn outputs(
        &mut self,
        o: Option<&schema::OutputSection>,
        scene: &str,
        drafts: &[Draft],
        index: &HashMap<String, usize>,
    ) -> Option<OutputPlan> {
        let mut plan = OutputPlan {
            dir: PathBuf::from("out").join(scene),
            progress: true,
            csv: vec![],
            vtk: vec![],
            profiles: vec![],
            snapshots: Default::default(),
        };
        let Some(o) = o else { return Some(plan) };
        if let Some(d) = &o.dir {
            if d.get_ref().is_empty() {
                self.err(d.span(), "output.dir", "empty output folder");
            }
            plan.dir = PathBuf::from(d.get_ref());
        }
        plan.progress = o.progress.unwrap_or(true);
        let readable = [Causality::Output, Causality::Local, Causality::Parameter];
        let mut files = BTreeSet::new();
        let mut claim = |v: &mut Self, s: &Spanned<String>, key: &str| {
            let f = v.file_name(s, key)?;
            if f == LOCK_FILE {
                v.err(
                    s.span(),
                    key,
                    format!("'{f}' is the name of the output folder's lock file: choose another"),
                );
                return None;
            }
            if !files.insert(f.clone()) {
                v.err(
                    s.span(),
                    key,
                    format!("'{f}' is written by another output too"),
                );
                return None;
            }
            Some(f)
        };
        for (i, c) in o.csv.iter().enumerate() {
            let c = c.get_ref();
            let key = format!("output.csv[{i}]");
            let file = claim(self, &c.file, &format!("{key}.file"));
            let mut columns = Vec::new();
            for (j, text) in c.variables.iter().enumerate() {
                let vkey = format!("{key}.variables[{j}]");
                let Some(((var, ty), sel)) = self.resolve_any(
                    drafts,
                    index,
                    text,
                    &vkey,
                    &readable,
                    "an output, local or parameter",
                ) else {
                    continue;
                };
                if ty != VarType::Float64 {
                    self.err(
                        text.span(),
                        &vkey,
                        format!("'{}' is {ty:?}: CSV columns are Float64", var.name),
                    );
                    continue;
                }
                let probe = match sel {
                    Selector::Whole if var.len() == 1 => Probe::Element(var, 0),
                    Selector::Whole => {
                        self.err(
                            text.span(),
                            &vkey,
                            format!(
                                "'{}' is {}: pick an element \"{}[i]\" or a reduction \"{}:max\"",
                                var.name,
                                describe_shape(&var.shape),
                                var.name,
                                var.name
                            ),
                        );
                        continue;
                    }
                    Selector::Element(k) if k < var.len() => Probe::Element(var, k),
                    Selector::Element(k) => {
                        self.err(
                            text.span(),
                            &vkey,
                            format!(
                                "index {k} is out of range: '{}' has {} values",
                                var.name,
                                var.len()
                            ),
                        );
                        continue;
                    }
                    Selector::Reduce(r) => Probe::Reduce(var, r),
                };
                columns.push((text.get_ref().clone(), probe));
            }
            if c.variables.is_empty() {
                self.err(
                    c.file.span(),
                    &format!("{key}.variables"),
                    "no variables to record",
                );
            }
            let every = match &c.every {
                Some(e) => self.positive_time(e, &format!("{key}.every")),
                None => None,
            };
            let plot = c
                .plot
                .as_ref()
                .and_then(|p| claim(self, p, &format!("{key}.plot")));
            if let Some(file) = file {
                plan.csv.push(CsvPlan {
                    file,
                    columns,
                    every,
                    plot,
                });
            }
        }
        for (i, v) in o.vtk.iter().enumerate() {
            let v = v.get_ref();
            let key = format!("output.vtk[{i}]");
            let name_ok = !v.name.get_ref().is_empty()
                && v.name
                    .get_ref()
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
            if !name_ok {
                self.err(
                    v.name.span(),
                    &format!("{key}.name"),
                    "a snapshot name uses letters, digits, '_' and '-'",
                );
            }
            let _ = claim(
                self,
                &Spanned::new(v.name.span(), format!("{}.pvd", v.name.get_ref())),
                &format!("{key}.name"),
            );
            let mut vars: Vec<VarRef> = Vec::new();
            for (j, text) in v.variables.iter().enumerate() {
                let vkey = format!("{key}.variables[{j}]");
                if let Some(var) = self.field(drafts, index, text, &vkey) {
                    if let Some(first) = vars.first() {
                        let (a, b) = (
                            &first.shape[first.shape.len() - 2..],
                            &var.shape[var.shape.len() - 2..],
                        );
                        if a != b {
                            self.err(
                                text.span(),
                                &vkey,
                                format!(
                                    "array shape mismatch: '{}' is on a {b:?} grid, '{}' on {a:?}",
                                    var.name, first.name
                                ),
                            );
                            continue;
                        }
                    }
                    vars.push(var);
                }
            }
            if v.variables.is_empty() {
                self.err(
                    v.name.span(),
                    &format!("{key}.variables"),
                    "no fields to write",
                );
            }
            let every = match &v.every {
                Some(e) => self.positive_time(e, &format!("{key}.every")),
                None => None,
            };
            let mut image = |v: &mut Self, s: &Option<Spanned<String>>, what: &str| {
                let s = s.as_ref()?;
                let k = format!("{key}.{what}");
                if !s
                    .get_ref()
                    .to_ascii_lowercase()
                    .ends_with(&format!(".{what}"))
                {
                    v.err(s.span(), &k, format!("the file name must end in .{what}"));
                    return None;
                }
                claim(v, s, &k)
            };
            let png = image(self, &v.png, "png");
            let gif = image(self, &v.gif, "gif");
            if let Some(first) = vars.first() {
                if let Some(grid) = self.grid(&first.shape, &v.spacing, v.origin.as_ref(), &key) {
                    if name_ok {
                        plan.vtk.push(VtkPlan {
                            name: v.name.get_ref().clone(),
                            variables: vars,
                            grid,
                            every,
                            png,
                            gif,
                        });
                    }
                }
            }
        }
        for (i, p) in o.profile.iter().enumerate() {
            let p = p.get_ref();
            let key = format!("output.profile[{i}]");
            let file = claim(self, &p.file, &format!("{key}.file"));
            let Some(var) = self.field(drafts, index, &p.variable, &format!("{key}.variable"))
            else {
                continue;
            };
            let weight = match &p.weight {
                Some(w) => {
                    let Some(wv) = self.field(drafts, index, w, &format!("{key}.weight")) else {
                        continue;
                    };
                    if wv.shape != var.shape {
                        self.err(
                            w.span(),
                            &format!("{key}.weight"),
                            format!(
                                "array shape mismatch: weight '{}' is {:?}, variable '{}' is {:?}",
                                wv.name, wv.shape, var.name, var.shape
                            ),
                        );
                        continue;
                    }
                    Some(wv)
                }
                None => None,
            };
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
                continue;
            }
            let Some(grid) = self.grid(&var.shape, &p.spacing, p.origin.as_ref(), &key) else {
                continue;
            };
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
            let start = match &p.start {
                Some(s) => self.time(s, &format!("{key}.start")),
                None => Some(0),
            };
            let plot = p
                .plot
                .as_ref()
                .and_then(|x| claim(self, x, &format!("{key}.plot")));
            if let (Some(file), Some(start)) = (file, start) {
                plan.profiles.push(ProfilePlan {
                    file,
                    variable: var,
                    weight,
                    phase,
                    heights: p.heights.get_ref().clone(),
                    rows,
                    grid,
                    start,
                    plot,
                });
            }
        }
        Some(plan)
    }

    fn checkpoint(&mut self, c: &schema::CheckpointSection) -> Option<CheckpointPlan> {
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

/// The UnitInfo of a native unit by registry name (for `check` summaries).
pub fn native_info(registry: &Registry, name: &str) -> Option<UnitInfo> {
    registry.get(name).map(|c| c().info())
}
