//! `[[connection]]`: an output feeds an input of another unit, of the same
//! type (Float64) and shape, each input from at most one connection; and
//! every input is connected or has a default.

use super::draft::describe_shape;
use super::{Drafts, Validator};
use crate::scene::plan::{ConnectionPlan, VarRef};
use crate::scene::schema::{ConnectionSection, SceneFile};
use fmu_glue::{Causality, Start, VarType};
use std::collections::{BTreeSet, HashMap};
use std::ops::Range;

/// The accepted connections and which inputs they feed.
pub(super) struct Wiring {
    /// Accepted connections with their span in the scene.
    pub connections: Vec<(ConnectionPlan, Range<usize>)>,
    /// (unit, input vr) -> index of the connection that feeds it.
    fed: HashMap<(usize, u32), usize>,
    /// Inputs some connection names, valid or not: a refused connection is
    /// reported once, not again as an input that is "not connected".
    named: BTreeSet<(usize, u32)>,
}

impl Validator<'_> {
    pub(super) fn connections(&mut self, file: &SceneFile, drafts: &Drafts) -> Wiring {
        let mut wiring = Wiring {
            connections: Vec::new(),
            fed: HashMap::new(),
            named: BTreeSet::new(),
        };
        for (i, c) in file.connections.iter().enumerate() {
            let c_ref = c.get_ref();
            let key = format!("connection[{i}]");
            let from = self.resolve(
                drafts,
                &c_ref.from,
                &format!("{key}.from"),
                Causality::Output,
            );
            let to = self.resolve(drafts, &c_ref.to, &format!("{key}.to"), Causality::Input);
            if let Some((to, _)) = &to {
                wiring.named.insert((to.unit, to.vr));
            }
            let (Some((from, fty)), Some((to, tty))) = (from, to) else {
                continue;
            };
            if !self.compatible(c_ref, &key, (&from, fty), (&to, tty), drafts) {
                continue;
            }
            if let Some(prev) = wiring.fed.get(&(to.unit, to.vr)) {
                self.err(
                    c_ref.to.span(),
                    &format!("{key}.to"),
                    format!("input '{}' is already fed by connection[{prev}]", to.name),
                );
                continue;
            }
            wiring.fed.insert((to.unit, to.vr), i);
            let lagged = c_ref.lagged.as_ref().is_some_and(|l| *l.get_ref());
            wiring
                .connections
                .push((ConnectionPlan { from, to, lagged }, c.span()));
        }
        wiring
    }

    /// An output can feed the input: another unit, the same type (Float64),
    /// the same shape.
    fn compatible(
        &mut self,
        c: &ConnectionSection,
        key: &str,
        (from, fty): (&VarRef, VarType),
        (to, tty): (&VarRef, VarType),
        drafts: &Drafts,
    ) -> bool {
        let (span, side, message) = if from.unit == to.unit {
            (c.to.span(), "to", format!(
                "connection from '{}' to '{}' links unit '{}' to itself: a unit cannot feed its own input (give the value under [unit.inputs] instead)",
                c.from.get_ref(),
                c.to.get_ref(),
                drafts[to.unit].name
            ))
        } else if fty != tty {
            (
                c.to.span(),
                "to",
                format!(
                    "type mismatch: '{}' is {fty:?} but '{}' is {tty:?}",
                    from.name, to.name
                ),
            )
        } else if fty != VarType::Float64 {
            (
                c.from.span(),
                "from",
                format!(
                    "'{}' is {fty:?}: connections carry Float64 values only",
                    from.name
                ),
            )
        } else if from.shape != to.shape {
            (
                c.to.span(),
                "to",
                format!(
                    "array shape mismatch: '{}' is {} but '{}' is {} (check the units' grid sizes)",
                    from.name,
                    describe_shape(&from.shape),
                    to.name,
                    describe_shape(&to.shape)
                ),
            )
        } else {
            return true;
        };
        self.err(span, &format!("{key}.{side}"), message);
        false
    }

    /// Every input connected or defaulted, and not both.
    pub(super) fn unconnected_inputs(&mut self, drafts: &Drafts, wiring: &Wiring) {
        for (ui, d) in drafts.iter().enumerate() {
            let defaulted: BTreeSet<u32> =
                d.plan.input_defaults.iter().map(|(vr, _)| *vr).collect();
            let missing: Vec<String> = d
                .plan
                .info
                .variables
                .iter()
                .filter(|v| v.causality == Causality::Input)
                .filter(|v| {
                    !wiring.fed.contains_key(&(ui, v.vr))
                        && !wiring.named.contains(&(ui, v.vr))
                        && !defaulted.contains(&v.vr)
                        && v.start == Start::None
                })
                .map(|v| v.name.clone())
                .collect();
            for var in missing {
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
                if let Some(c) = wiring.fed.get(&(ui, *vr)) {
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
    }
}
