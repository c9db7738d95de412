//! `[[output.csv]]`: scalar columns (a scalar, an element `"u.v[i]"` or a
//! reduction `"u.v:max"`) recorded to a CSV file, with an optional plot.

use super::super::draft::describe_shape;
use super::{Claims, Drafts, Validator};
use crate::scene::plan::{CsvPlan, Probe};
use crate::scene::schema;
use crate::scene::var_ref::Selector;
use fmu_glue::{Causality, VarType};
use toml::Spanned;

impl Validator<'_> {
    pub(super) fn csv(
        &mut self,
        c: &schema::CsvSection,
        key: &str,
        claims: &mut Claims,
        drafts: &Drafts,
    ) -> Option<CsvPlan> {
        let file = claims.claim(self, &c.file, &format!("{key}.file"));
        let mut columns = Vec::new();
        for (j, text) in c.variables.iter().enumerate() {
            let vkey = format!("{key}.variables[{j}]");
            if let Some(probe) = self.column(text, &vkey, drafts) {
                columns.push((text.get_ref().clone(), probe));
            }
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
            .and_then(|p| claims.claim(self, p, &format!("{key}.plot")));
        Some(CsvPlan {
            file: file?,
            columns,
            every,
            plot,
        })
    }

    /// One CSV column: a readable Float64 scalar, element or reduction.
    fn column(&mut self, text: &Spanned<String>, vkey: &str, drafts: &Drafts) -> Option<Probe> {
        let readable = [Causality::Output, Causality::Local, Causality::Parameter];
        let ((var, ty), sel) = self.resolve_any(
            drafts,
            text,
            vkey,
            &readable,
            "an output, local or parameter",
        )?;
        if ty != VarType::Float64 {
            self.err(
                text.span(),
                vkey,
                format!("'{}' is {ty:?}: CSV columns are Float64", var.name),
            );
            return None;
        }
        match sel {
            Selector::Whole if var.len() == 1 => Some(Probe::Element(var, 0)),
            Selector::Whole => {
                self.err(
                    text.span(),
                    vkey,
                    format!(
                        "'{}' is {}: pick an element \"{}[i]\" or a reduction \"{}:max\"",
                        var.name,
                        describe_shape(&var.shape),
                        var.name,
                        var.name
                    ),
                );
                None
            }
            Selector::Element(k) if k < var.len() => Some(Probe::Element(var, k)),
            Selector::Element(k) => {
                self.err(
                    text.span(),
                    vkey,
                    format!(
                        "index {k} is out of range: '{}' has {} values",
                        var.name,
                        var.len()
                    ),
                );
                None
            }
            Selector::Reduce(r) => Some(Probe::Reduce(var, r)),
        }
    }
}
