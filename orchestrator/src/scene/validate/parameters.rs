//! A unit's `[unit.parameters]`: each names a parameter or structural
//! parameter of the right type; the structural ones size the arrays, which
//! must stay within bounds and the memory budget; then the values are set on
//! the native instance through [`configure`] (the order the run uses), behind
//! the same FMI state machine as the run ([`NativeUnit`]), so that values the
//! unit or the state machine refuses are reported here, at the value, before
//! any run.

use super::draft::{describe_sizes, shape_of};
use super::{causality_name, list, Draft, Validator, PROBE_BYTES};
use crate::scene::plan::UnitPlan;
use crate::scene::schema;
use crate::unit::configure::{configure, is_structural, Refusal, Scope, Stage};
use crate::unit::native::NativeUnit;
use crate::unit::registry::Constructor;
use crate::unit::Unit;
use fmu_glue::{
    memory_budget, Causality, CoSimUnit, Start, UnitError, UnitInfo, VarType, Variable,
};
use std::collections::HashMap;
use std::convert::Infallible;
use std::ops::Range;
use toml::Spanned;

/// Structural parameter values (vr -> value).
type Sizes = HashMap<u32, u64>;

impl Validator<'_> {
    /// Checks the parameters of a unit (its `plan` so far) and returns the
    /// unit as a draft, or None where it cannot be built.
    pub(super) fn parameters(
        &mut self,
        u: &schema::UnitSection,
        span: Range<usize>,
        key: &str,
        mut plan: UnitPlan,
        native: Option<(Box<dyn CoSimUnit>, Constructor)>,
    ) -> Option<Draft> {
        let name = plan.name.clone();
        // Structural parameters first: they size the arrays.
        let mut sizes: Sizes = HashMap::new();
        for v in &plan.info.variables {
            if v.causality == Causality::StructuralParameter {
                if let Start::UInt64(s) = v.start {
                    sizes.insert(v.vr, s);
                }
            }
        }
        let mut params: Vec<(&Spanned<toml::Value>, Variable, String)> = Vec::new();
        for (k, value) in &u.parameters {
            let pkey = format!("{key}.parameters.{}", k.get_ref());
            let Some(var) = self.settable(k, &plan.info, &pkey, &name) else {
                continue;
            };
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
            params.push((value, var, pkey));
        }
        let fresh = native.as_ref().map(|(unit, _)| unit.as_ref());
        let need = self.memory_need(u, &plan.info, &sizes, fresh, key)?;
        for (value, var, pkey) in params {
            self.typed(value, &var, &pkey, &sizes, &mut plan);
        }
        // Structural parameters must be set before the others.
        plan.uint_params
            .sort_by_key(|(vr, _)| (!is_structural(&plan.info, *vr), *vr));
        // Every array size must be within bounds.
        let bounds = plan
            .info
            .variables
            .iter()
            .find_map(|v| shape_of(v, &sizes).err());
        if let Some((unit, ctor)) = native {
            let small = need <= PROBE_BYTES;
            self.try_on_unit(unit, ctor, &plan, u, span, key, small, bounds.is_none());
        }
        if let Some(m) = bounds {
            self.err(u.name.span(), key, m);
            return None;
        }
        Some(Draft {
            name,
            name_span: u.name.span(),
            plan,
            sizes,
            memory_need: need,
        })
    }

    /// The variable a parameter key names, if it is one that can be set.
    fn settable(
        &mut self,
        k: &Spanned<String>,
        info: &UnitInfo,
        pkey: &str,
        unit: &str,
    ) -> Option<Variable> {
        let Some(var) = info.variables.iter().find(|v| v.name == *k.get_ref()) else {
            let known = list(
                info.variables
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
                pkey,
                format!(
                    "unknown parameter '{}' of unit '{unit}' (parameters: {known})",
                    k.get_ref()
                ),
            );
            return None;
        };
        match var.causality {
            Causality::Parameter | Causality::StructuralParameter => Some(var.clone()),
            Causality::Input => {
                self.err(
                    k.span(),
                    pkey,
                    format!(
                        "'{}' is an input: give its value under [unit.inputs] (or connect it)",
                        var.name
                    ),
                );
                None
            }
            c => {
                self.err(
                    k.span(),
                    pkey,
                    format!("'{}' is {} and cannot be set", var.name, causality_name(c)),
                );
                None
            }
        }
    }

    /// The unit at these sizes must fit the memory budget; otherwise
    /// nothing of that size is built, not even here (None). Its estimated
    /// need [bytes], or 0 where an array is out of bounds (reported later).
    fn memory_need(
        &mut self,
        u: &schema::UnitSection,
        info: &UnitInfo,
        sizes: &Sizes,
        native: Option<&dyn CoSimUnit>,
        key: &str,
    ) -> Option<u64> {
        if !info.variables.iter().all(|v| shape_of(v, sizes).is_ok()) {
            return Some(0);
        }
        let size = |vr: u32| sizes.get(&vr).copied();
        let mut need = match native {
            Some(unit) => unit.memory_need(&size),
            None => memory_budget::declared_bytes(info, &size)
                .saturating_mul(memory_budget::DEFAULT_WORKING_SET_FACTOR),
        };
        // The plan holds the scene's input defaults expanded to arrays.
        for k in u.inputs.keys() {
            if let Some(v) = info.variables.iter().find(|v| v.name == *k.get_ref()) {
                let n = v.len_with(size).map_or(u64::MAX, |n| n as u64);
                need = need.saturating_add(n.saturating_mul(8));
            }
        }
        let what = describe_sizes(u.name.get_ref(), info, sizes);
        if let Err(m) = memory_budget::check(&what, need) {
            // Nothing of that size is built, not even the inputs' defaults.
            self.err(u.name.span(), key, m);
            return None;
        }
        Some(need)
    }

    /// A parameter value of the variable's type and shape, into the plan.
    fn typed(
        &mut self,
        value: &Spanned<toml::Value>,
        var: &Variable,
        pkey: &str,
        sizes: &Sizes,
        plan: &mut UnitPlan,
    ) {
        let shape = match shape_of(var, sizes) {
            Ok(s) => s,
            Err(m) => {
                self.err(value.span(), pkey, m);
                return;
            }
        };
        let len: usize = shape.iter().product();
        let wrong = match (var.ty, value.get_ref()) {
            (VarType::UInt64, toml::Value::Integer(n)) if *n >= 0 => {
                plan.uint_params.push((var.vr, *n as u64));
                None
            }
            (VarType::UInt64, _) => Some("UInt64, give a non-negative integer"),
            (VarType::Boolean, toml::Value::Boolean(b)) => {
                plan.bool_params.push((var.vr, *b));
                None
            }
            (VarType::Boolean, _) => Some("Boolean, give true or false"),
            (VarType::Float64, _) => {
                if let Some(vals) = self.floats(value, len, pkey, &var.name) {
                    plan.float_params.push((var.vr, vals));
                }
                None
            }
        };
        if let Some(what) = wrong {
            self.err(
                value.span(),
                pkey,
                format!("type mismatch: '{}' is {what}", var.name),
            );
        }
    }

    /// Sets the plan's values on the native instance as the run will, and
    /// reports each value the unit refuses at the value. A unit that would
    /// need more than PROBE_BYTES (not `small`) is not built at the scene's
    /// sizes: each structural parameter is tried alone on a fresh instance
    /// (the others at their defaults), the other values on the instance at
    /// its default sizes, and array values are checked for length only.
    /// With an array out of bounds (`!bounds_ok`) only the UInt64 and
    /// Boolean values are tried.
    #[allow(clippy::too_many_arguments)]
    fn try_on_unit(
        &mut self,
        unit: Box<dyn CoSimUnit>,
        ctor: Constructor,
        plan: &UnitPlan,
        u: &schema::UnitSection,
        span: Range<usize>,
        key: &str,
        small: bool,
        bounds_ok: bool,
    ) {
        // Through the FMI state machine, as the run (and the FMU) calls the
        // unit: check refuses what the run would refuse, nothing else.
        let mut unit = NativeUnit::new(unit);
        let mut refused: Vec<(u32, UnitError)> = Vec::new();
        if !small {
            for (vr, n) in &plan.uint_params {
                if is_structural(&plan.info, *vr) {
                    if let Err(e) = NativeUnit::new(ctor()).set_uint64(*vr, *n) {
                        refused.push((*vr, e));
                    }
                }
            }
        }
        let through = match (bounds_ok, small) {
            (false, _) => Stage::Discrete,
            (true, true) => Stage::Arrays,
            (true, false) => Stage::Scalars,
        };
        let scope = Scope {
            structural: small,
            through,
        };
        let _ = configure(&mut unit as &mut dyn Unit, plan, 0.0, scope, |r| {
            // A unit that cannot initialize at these values has refused
            // one of them (reported), or fails in the run.
            if let Refusal::Parameter(vr, e) = r {
                refused.push((vr, e));
            }
            Ok::<(), Infallible>(())
        });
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
                format!("unit '{}' refuses this value: {e}", plan.name),
            );
        }
    }
}
