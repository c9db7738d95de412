//! `[[output.vtk]]`: snapshots of fields on one grid (VTK image files with a
//! .pvd series), optionally also as a PNG and an animated GIF.

use super::{Claims, Drafts, Validator};
use crate::scene::plan::{VarRef, VtkPlan};
use crate::scene::schema;
use toml::Spanned;

impl Validator<'_> {
    pub(super) fn vtk(
        &mut self,
        v: &schema::VtkSection,
        key: &str,
        claims: &mut Claims,
        drafts: &Drafts,
    ) -> Option<VtkPlan> {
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
        let _ = claims.claim(
            self,
            &Spanned::new(v.name.span(), format!("{}.pvd", v.name.get_ref())),
            &format!("{key}.name"),
        );
        let vars = self.fields_on_one_grid(v, key, drafts);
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
        let png = self.image(claims, &v.png, key, "png");
        let gif = self.image(claims, &v.gif, key, "gif");
        let first = vars.first()?;
        let grid = self.grid(&first.shape, &v.spacing, v.origin.as_ref(), key)?;
        name_ok.then(|| VtkPlan {
            name: v.name.get_ref().clone(),
            variables: vars,
            grid,
            every,
            png,
            gif,
        })
    }

    /// The snapshot's fields, all on the grid of the first.
    fn fields_on_one_grid(
        &mut self,
        v: &schema::VtkSection,
        key: &str,
        drafts: &Drafts,
    ) -> Vec<VarRef> {
        let mut vars: Vec<VarRef> = Vec::new();
        for (j, text) in v.variables.iter().enumerate() {
            let vkey = format!("{key}.variables[{j}]");
            let Some(var) = self.field(drafts, text, &vkey) else {
                continue;
            };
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
        vars
    }

    /// An image file (`what` is "png" or "gif") the snapshot also writes.
    fn image(
        &mut self,
        claims: &mut Claims,
        s: &Option<Spanned<String>>,
        key: &str,
        what: &str,
    ) -> Option<String> {
        let s = s.as_ref()?;
        let k = format!("{key}.{what}");
        if !s
            .get_ref()
            .to_ascii_lowercase()
            .ends_with(&format!(".{what}"))
        {
            self.err(s.span(), &k, format!("the file name must end in .{what}"));
            return None;
        }
        claims.claim(self, s, &k)
    }
}
