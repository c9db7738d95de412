//! A unit while its scene entry is checked, and the array shapes its
//! structural parameters give its variables.

use super::MAX_ARRAY_VALUES;
use crate::scene::plan::UnitPlan;
use fmu_glue::{Causality, Dimension, UnitInfo, Variable};
use std::collections::HashMap;
use std::ops::Range;

/// A unit while its scene entry is checked.
pub(super) struct Draft {
    pub name: String,
    pub name_span: Range<usize>,
    pub plan: UnitPlan,
    /// Resolved structural parameter values (vr -> value).
    pub sizes: HashMap<u32, u64>,
    /// Estimated bytes the unit needs at these sizes.
    pub memory_need: u64,
}

/// The usable units of a scene, in declaration order, found by index or
/// by name.
pub(super) struct Drafts {
    list: Vec<Draft>,
    index: HashMap<String, usize>,
}

impl Drafts {
    pub fn new(list: Vec<Draft>) -> Self {
        let index = list
            .iter()
            .enumerate()
            .map(|(i, d)| (d.name.clone(), i))
            .collect();
        Self { list, index }
    }
    /// The index of the unit called `name`.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.index.get(name).copied()
    }
    /// The units' plans, in declaration order.
    pub fn into_plans(self) -> Vec<UnitPlan> {
        self.list.into_iter().map(|d| d.plan).collect()
    }
}

impl std::ops::Deref for Drafts {
    type Target = [Draft];
    fn deref(&self) -> &[Draft] {
        &self.list
    }
}

impl Draft {
    pub fn var(&self, name: &str) -> Option<&Variable> {
        self.plan.info.variables.iter().find(|v| v.name == name)
    }
    pub fn shape(&self, var: &Variable) -> Result<Vec<usize>, String> {
        shape_of(var, &self.sizes)
    }
}

/// "unit 'es' (nx = 4096, nz = 4096, n_phases = 8)": a unit and the
/// structural parameters that size it, for memory refusals.
pub(super) fn describe_sizes(name: &str, info: &UnitInfo, sizes: &HashMap<u32, u64>) -> String {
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

/// Array shape of a variable given the structural parameter values.
pub(super) fn shape_of(var: &Variable, sizes: &HashMap<u32, u64>) -> Result<Vec<usize>, String> {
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

pub(super) fn describe_shape(shape: &[usize]) -> String {
    if shape.is_empty() {
        "a scalar".to_string()
    } else {
        format!("an array {shape:?}")
    }
}
