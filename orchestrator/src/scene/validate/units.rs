//! Each `[[unit]]`: its name, where it comes from (native or FMU), its rate
//! (`step` or `every`) and `start`; then what the units need together: unique
//! names, the memory budget, start times inside the scene's run.

use super::header::Header;
use super::{Draft, Validator};
use crate::number::num;
use crate::scene::plan::{UnitPlan, UnitSource};
use crate::scene::schema::{self, SceneFile};
use crate::time::{ticks_to_seconds, Ticks};
use crate::unit::registry::{Constructor, Registry};
use fmu_glue::{memory_budget, CoSimUnit, UnitInfo};
use std::collections::BTreeMap;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// Where a unit comes from, with its native instance and constructor when
/// it is a built-in unit (`check` tries its parameter values there).
pub(super) struct Origin {
    pub source: UnitSource,
    pub info: UnitInfo,
    pub native: Option<(Box<dyn CoSimUnit>, Constructor)>,
}

impl Validator<'_> {
    /// Every usable unit, in declaration order.
    pub(super) fn units(
        &mut self,
        file: &SceneFile,
        registry: &Registry,
        header: &Header,
        adaptive: bool,
    ) -> Vec<Draft> {
        let mut drafts: Vec<Draft> = Vec::new();
        let mut seen: BTreeMap<String, Range<usize>> = BTreeMap::new();
        for (i, u) in file.units.iter().enumerate() {
            let draft = self.unit(i, u.get_ref(), u.span(), registry, header.step, adaptive);
            let Some(d) = draft else {
                self.unavailable.insert(u.get_ref().name.get_ref().clone());
                continue;
            };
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
        if file.units.is_empty() {
            self.err(file.scene.span(), "unit", "the scene has no [[unit]]");
        }
        self.total_memory(file, &drafts);
        if let (Some(a), Some(b)) = (header.start, header.stop) {
            self.unit_starts(file, &drafts, a, b);
        }
        drafts
    }

    /// All units live at once: their needs add up.
    fn total_memory(&mut self, file: &SceneFile, drafts: &[Draft]) {
        if drafts.len() <= 1 {
            return;
        }
        let total = drafts
            .iter()
            .fold(0u64, |t, d| t.saturating_add(d.memory_need));
        let what = format!("the scene's {} units together", drafts.len());
        if let Err(m) = memory_budget::check(&what, total) {
            if drafts
                .iter()
                .all(|d| memory_budget::check("", d.memory_need).is_ok())
            {
                self.err(file.scene.span(), "unit", m);
            }
        }
    }

    /// Per-unit start times lie in [start_time, stop_time) = [a, b).
    fn unit_starts(&mut self, file: &SceneFile, drafts: &[Draft], a: Ticks, b: Ticks) {
        for d in drafts {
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
                        ticks_to_seconds(a),
                        ticks_to_seconds(b)
                    ),
                );
            }
        }
    }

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
        let origin = self.origin(u, span.clone(), registry, &key)?;
        let mut plan = UnitPlan {
            name: name.clone(),
            source: origin.source,
            every: 1,
            start: None,
            info: origin.info,
            uint_params: vec![],
            float_params: vec![],
            bool_params: vec![],
            input_defaults: vec![],
            active: true,
        };
        if let Some(every) = self.rate(u, &key, step, adaptive) {
            plan.every = every;
        }
        if let Some(st) = &u.start {
            plan.start = self.time(st, &format!("{key}.start"));
        }
        let mut draft = self.parameters(u, span, &key, plan, origin.native)?;
        draft.plan.input_defaults = self.input_defaults(u, &draft, &key);
        Some(draft)
    }

    /// `native = "..."` (from the registry) or `fmu = "path.fmu"` (relative
    /// to the scene file).
    fn origin(
        &mut self,
        u: &schema::UnitSection,
        span: Range<usize>,
        registry: &Registry,
        key: &str,
    ) -> Option<Origin> {
        match (&u.native, &u.fmu) {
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
                Some(Origin {
                    source: UnitSource::Native(model.clone()),
                    info: unit.info(),
                    native: Some((unit, ctor)),
                })
            }
            (None, Some(f)) => {
                let dir = self.source.path.parent().unwrap_or(Path::new("."));
                let path: PathBuf = dir.join(f.get_ref());
                match crate::unit::fmu::describe(&path) {
                    Ok(info) => Some(Origin {
                        source: UnitSource::Fmu(path),
                        info,
                        native: None,
                    }),
                    Err(m) => {
                        self.err(f.span(), &format!("{key}.fmu"), m);
                        None
                    }
                }
            }
            (Some(_), Some(f)) => {
                self.err(
                    f.span(),
                    &format!("{key}.fmu"),
                    "give either `native` or `fmu`, not both",
                );
                None
            }
            (None, None) => {
                self.err(
                    span,
                    key,
                    "a unit needs `native = \"...\"` or `fmu = \"path.fmu\"`",
                );
                None
            }
        }
    }

    /// Multirate: the unit steps every `every` macro steps, given as
    /// `every` or as a `step` [s] that is a multiple of the macro step.
    fn rate(
        &mut self,
        u: &schema::UnitSection,
        key: &str,
        step: Option<Ticks>,
        adaptive: bool,
    ) -> Option<u64> {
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
                    if t % base == 0 {
                        return Some(t / base);
                    }
                    self.err(
                        s.span(),
                        &format!("{key}.step"),
                        format!(
                            "{} s is not an integer multiple of algorithm.step ({} s)",
                            num(*s.get_ref()),
                            ticks_to_seconds(base)
                        ),
                    );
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
                    return Some(n);
                }
            }
            (None, None) => {}
        }
        None
    }
}
