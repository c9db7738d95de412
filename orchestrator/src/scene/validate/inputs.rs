//! A unit's `[unit.inputs]`: default values of Float64 inputs that no
//! connection feeds.

use super::{causality_name, list, Draft, Validator};
use crate::scene::schema;
use fmu_glue::{Causality, ValueRef, VarType};

impl Validator<'_> {
    /// The input defaults the scene gives a unit (value reference, values).
    pub(super) fn input_defaults(
        &mut self,
        u: &schema::UnitSection,
        draft: &Draft,
        key: &str,
    ) -> Vec<(ValueRef, Vec<f64>)> {
        let name = &draft.name;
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
            if let Some(vals) = self.floats(value, len, &ikey, &var.name) {
                defaults.push((var.vr, vals));
            }
        }
        defaults
    }
}
