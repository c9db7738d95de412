//! `[output.snapshots]`: which fields the snapshot observer draws as PNG heat
//! maps, and when. Resolved after the other outputs (it draws fields that an
//! `[[output.vtk]]` writes, on that output's grid): by default every VTK
//! field at the end of the run. Every problem names the file, line, column
//! and key, as the other keys' do.

use super::load;
use super::location::{SceneError, SceneErrors, SourceText};
use super::plan::{Plan, SnapshotField, SnapshotPlan, SnapshotTime};
use super::schema::SnapshotsSection;
use crate::number::num;
use crate::time::{seconds_to_ticks, ticks_to_seconds};
use std::collections::BTreeSet;
use toml::Spanned;

/// Fills in `plan.outputs.snapshots` from the scene text (parsed again: the
/// plan holds no spans) and checks it; the plan comes from
/// [`super::validate::validate`] of the same `source`.
pub fn complete(source: &SourceText, mut plan: Plan) -> Result<Plan, SceneErrors> {
    let file = load::parse(source)?;
    let section = file
        .output
        .as_ref()
        .and_then(|o| o.get_ref().snapshots.as_ref());
    let mut errors = Vec::new();
    let snapshots = resolve(source, section, &plan, &mut errors);
    plan.outputs.snapshots = snapshots;
    // The snapshot files' names against the file system's limits (the other
    // outputs' were checked by validation).
    let at = section.map_or(0..0, |s| s.span());
    let problems = super::output_paths::problems(&plan, &plan.outputs.dir, false);
    for (key, message) in problems {
        if key.starts_with("output.snapshots") {
            errors.push(source.error(at.clone(), &key, message));
        }
    }
    if errors.is_empty() {
        Ok(plan)
    } else {
        Err(SceneErrors(errors))
    }
}

/// The fields the `[[output.vtk]]` outputs write, each once (the first
/// output that writes it gives the grid).
fn vtk_fields(plan: &Plan) -> Vec<SnapshotField> {
    let mut out: Vec<SnapshotField> = Vec::new();
    for v in &plan.outputs.vtk {
        for var in &v.variables {
            if out.iter().all(|f| f.variable.name != var.name) {
                out.push(SnapshotField {
                    variable: var.clone(),
                    unit: plan.unit_of(var).map(str::to_string),
                    grid: v.grid,
                });
            }
        }
    }
    out
}

fn resolve(
    source: &SourceText,
    section: Option<&Spanned<SnapshotsSection>>,
    plan: &Plan,
    errors: &mut Vec<SceneError>,
) -> SnapshotPlan {
    let available = vtk_fields(plan);
    let Some(section) = section else {
        return SnapshotPlan {
            times: if available.is_empty() {
                vec![]
            } else {
                vec![SnapshotTime::End]
            },
            fields: available,
        };
    };
    let s = section.get_ref();
    let fields = match &s.fields {
        None => available.clone(),
        Some(list) => {
            let mut chosen: Vec<SnapshotField> = Vec::new();
            for (j, text) in list.get_ref().iter().enumerate() {
                let key = format!("output.snapshots.fields[{j}]");
                let name = text.get_ref();
                match available.iter().find(|f| &f.variable.name == name) {
                    Some(_) if chosen.iter().any(|f| &f.variable.name == name) => errors
                        .push(source.error(text.span(), &key, format!("'{name}' is listed twice"))),
                    Some(f) => chosen.push(f.clone()),
                    None => errors.push(source.error(text.span(), &key, unknown(name, &available))),
                }
            }
            chosen
        }
    };
    let times = match &s.times {
        None => vec![SnapshotTime::End],
        Some(list) => {
            if list.get_ref().is_empty() && !fields.is_empty() {
                errors.push(source.error(
                    list.span(),
                    "output.snapshots.times",
                    "no times given (leave `times` out for the end of the run)",
                ));
            }
            let mut seen = BTreeSet::new();
            let mut times = Vec::new();
            for (j, t) in list.get_ref().iter().enumerate() {
                let key = format!("output.snapshots.times[{j}]");
                let ticks = match seconds_to_ticks(*t.get_ref()) {
                    Ok(x) => x,
                    Err(m) => {
                        errors.push(source.error(t.span(), &key, m));
                        continue;
                    }
                };
                if ticks < plan.start || ticks > plan.stop {
                    errors.push(source.error(
                        t.span(),
                        &key,
                        format!(
                            "{} s is outside the run ({} s to {} s)",
                            num(*t.get_ref()),
                            num(ticks_to_seconds(plan.start)),
                            num(ticks_to_seconds(plan.stop))
                        ),
                    ));
                } else if !seen.insert(ticks) {
                    errors.push(source.error(
                        t.span(),
                        &key,
                        format!("{} s is listed twice", num(*t.get_ref())),
                    ));
                } else {
                    times.push(SnapshotTime::At(ticks));
                }
            }
            times
        }
    };
    let snapshots = SnapshotPlan { fields, times };
    // A snapshot's file must not be another output's.
    let others = other_files(plan);
    if let Some(clash) = snapshots.files().into_iter().find(|f| others.contains(f)) {
        errors.push(source.error(
            section.span(),
            "output.snapshots",
            format!("'{clash}' is written by another output too: rename that output"),
        ));
    }
    snapshots
}

/// The message for a field no VTK output writes.
fn unknown(name: &str, available: &[SnapshotField]) -> String {
    if available.is_empty() {
        return format!(
            "unknown field '{name}': no [[output.vtk]] writes fields, and snapshots draw \
             the fields a VTK output writes (on its grid)"
        );
    }
    let names: Vec<&str> = available.iter().map(|f| f.variable.name.as_str()).collect();
    format!(
        "unknown field '{name}': snapshots draw the fields an [[output.vtk]] writes ({})",
        names.join(", ")
    )
}

/// The files the other outputs write (to refuse a snapshot of the same name).
fn other_files(plan: &Plan) -> BTreeSet<String> {
    let o = &plan.outputs;
    let mut out = BTreeSet::new();
    for c in &o.csv {
        out.insert(c.file.clone());
        out.extend(c.plot.clone());
    }
    for v in &o.vtk {
        out.insert(format!("{}.pvd", v.name));
        out.extend(v.png.clone());
        out.extend(v.gif.clone());
    }
    for p in &o.profiles {
        out.insert(p.file.clone());
        out.extend(p.plot.clone());
    }
    out
}
