//! `[output]`: the folder, and the CSV ([`csv`]), VTK ([`vtk`]) and profile
//! ([`profile`]) outputs, each file claimed once inside the folder; and the
//! [`checkpoint`]s.

mod checkpoint;
mod csv;
mod profile;
mod vtk;

use super::draft::describe_shape;
use super::{Drafts, Validator};
use crate::observer::output_lock::LOCK_FILE;
use crate::scene::plan::{GridPlan, OutputPlan, VarRef};
use crate::scene::schema;
use crate::scene::var_ref::Selector;
use fmu_glue::{Causality, VarType};
use std::collections::BTreeSet;
use std::path::{Component, Path, PathBuf};
use toml::Spanned;

/// A relative path that stays inside its folder.
fn safe_relative(name: &str) -> bool {
    let p = Path::new(name);
    !name.is_empty()
        && p.components().all(|c| matches!(c, Component::Normal(_)))
        && !name.contains('\0')
}

/// The file names the outputs write, each claimed by one output only.
#[derive(Default)]
struct Claims(BTreeSet<String>);

impl Claims {
    /// Claims a file name for one output (None if refused, reported).
    fn claim(&mut self, v: &mut Validator, s: &Spanned<String>, key: &str) -> Option<String> {
        let f = v.file_name(s, key)?;
        if f == LOCK_FILE {
            v.err(
                s.span(),
                key,
                format!("'{f}' is the name of the output folder's lock file: choose another"),
            );
            return None;
        }
        if !self.0.insert(f.clone()) {
            v.err(
                s.span(),
                key,
                format!("'{f}' is written by another output too"),
            );
            return None;
        }
        Some(f)
    }
}

impl Validator<'_> {
    pub(super) fn outputs(
        &mut self,
        o: Option<&schema::OutputSection>,
        scene: &str,
        drafts: &Drafts,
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
        let mut claims = Claims::default();
        for (i, c) in o.csv.iter().enumerate() {
            let key = format!("output.csv[{i}]");
            if let Some(csv) = self.csv(c.get_ref(), &key, &mut claims, drafts) {
                plan.csv.push(csv);
            }
        }
        for (i, v) in o.vtk.iter().enumerate() {
            let key = format!("output.vtk[{i}]");
            if let Some(vtk) = self.vtk(v.get_ref(), &key, &mut claims, drafts) {
                plan.vtk.push(vtk);
            }
        }
        for (i, p) in o.profile.iter().enumerate() {
            let key = format!("output.profile[{i}]");
            if let Some(profile) = self.profile(p.get_ref(), &key, &mut claims, drafts) {
                plan.profiles.push(profile);
            }
        }
        Some(plan)
    }

    fn file_name(&mut self, s: &Spanned<String>, key: &str) -> Option<String> {
        if safe_relative(s.get_ref()) {
            Some(s.get_ref().clone())
        } else {
            self.err(s.span(), key, format!("'{}' must be a relative file name inside the output folder (no '..', not absolute)", s.get_ref()));
            None
        }
    }

    /// The grid a field lies on: its last two dimensions [nz, nx], spacing
    /// [dx, dz] and origin [x0, z0] in m.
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

    /// A readable Float64 field with dimensions [nz, nx] or [nphase, nz, nx].
    fn field(&mut self, drafts: &Drafts, text: &Spanned<String>, key: &str) -> Option<VarRef> {
        let readable = [Causality::Output, Causality::Local];
        let ((var, ty), sel) =
            self.resolve_any(drafts, text, key, &readable, "an output or local")?;
        if sel != Selector::Whole || ty != VarType::Float64 || !(2..=3).contains(&var.shape.len()) {
            self.err(text.span(), key, format!("'{}' must be a Float64 field with dimensions [nz, nx] or [nphase, nz, nx] (it is {})", var.name, describe_shape(&var.shape)));
            return None;
        }
        Some(var)
    }
}
