//! `"unit.variable"` strings (with an optional index `[i]` or reduction
//! `:max`) resolved to a unit's variable, with its causality checked.

use super::{causality_name, list, Drafts, Validator};
use crate::scene::plan::VarRef;
use crate::scene::var_ref::{self, Selector};
use fmu_glue::{Causality, VarType};
use toml::Spanned;

impl Validator<'_> {
    /// Resolves `"unit.variable"` (whole variable) of the given causality.
    pub(super) fn resolve(
        &mut self,
        drafts: &Drafts,
        text: &Spanned<String>,
        key: &str,
        causality: Causality,
    ) -> Option<(VarRef, VarType)> {
        let what = causality_name(causality);
        let (r, sel) = self.resolve_any(drafts, text, key, &[causality], what)?;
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

    /// Resolves `"unit.variable"`, `"unit.variable[i]"` or
    /// `"unit.variable:max"` to a variable of one of the `allowed`
    /// causalities (`what` names them in messages) and its selector.
    pub(super) fn resolve_any(
        &mut self,
        drafts: &Drafts,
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
        let ui = self.unit_named(drafts, parsed.unit, text, key)?;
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

    /// The index of the usable unit `name` (a reference to a unit whose own
    /// error is already reported is not reported again).
    fn unit_named(
        &mut self,
        drafts: &Drafts,
        name: &str,
        text: &Spanned<String>,
        key: &str,
    ) -> Option<usize> {
        if let Some(ui) = drafts.index(name) {
            return Some(ui);
        }
        if !self.unavailable.contains(name) {
            self.err(
                text.span(),
                key,
                format!(
                    "unknown unit '{name}' (units: {})",
                    list(drafts.iter().map(|d| d.name.clone()))
                ),
            );
        }
        None
    }
}
