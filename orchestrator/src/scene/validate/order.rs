//! The stepping order: `algorithm.order` as given (each unit once, and for
//! the rokkam algorithm no non-lagged connection against it), all units at
//! once for jacobi, or else the topological order of the non-lagged
//! connections, with a cycle it cannot break reported by its units.

use super::{Drafts, Validator};
use crate::scene::plan::{AlgorithmKind, ConnectionPlan};
use crate::scene::schema;
use std::collections::{BTreeSet, HashMap};
use std::ops::Range;
use toml::Spanned;

/// Connections with their span in the scene.
type Connections = [(ConnectionPlan, Range<usize>)];

impl Validator<'_> {
    pub(super) fn order(
        &mut self,
        kind: AlgorithmKind,
        alg: &schema::AlgorithmSection,
        drafts: &Drafts,
        connections: &Connections,
    ) -> Option<Vec<usize>> {
        if let Some(order) = &alg.order {
            let out = self.given_order(order, drafts)?;
            if kind == AlgorithmKind::Rokkam {
                self.against_order(&out, drafts, connections);
            }
            return Some(out);
        }
        if kind == AlgorithmKind::Jacobi {
            return Some((0..drafts.len()).collect());
        }
        self.topological(alg, drafts, connections)
    }

    /// `algorithm.order`: every unit exactly once.
    fn given_order(
        &mut self,
        order: &Spanned<Vec<Spanned<String>>>,
        drafts: &Drafts,
    ) -> Option<Vec<usize>> {
        let mut out = Vec::new();
        let mut seen = BTreeSet::new();
        for name in order.get_ref() {
            match drafts.index(name.get_ref()) {
                Some(i) if seen.insert(i) => out.push(i),
                Some(_) => self.err(
                    name.span(),
                    "algorithm.order",
                    format!("unit '{}' appears twice", name.get_ref()),
                ),
                None if self.unavailable.contains(name.get_ref()) => {}
                None => self.err(
                    name.span(),
                    "algorithm.order",
                    format!("unknown unit '{}'", name.get_ref()),
                ),
            }
        }
        for (i, d) in drafts.iter().enumerate() {
            if !seen.contains(&i) {
                self.err(
                    order.span(),
                    "algorithm.order",
                    format!("unit '{}' is missing from the order", d.name),
                );
            }
        }
        (out.len() == drafts.len()).then_some(out)
    }

    /// Rokkam steps units in order: a non-lagged connection from a later
    /// unit to an earlier one must be marked lagged.
    fn against_order(&mut self, out: &[usize], drafts: &Drafts, connections: &Connections) {
        let pos: HashMap<usize, usize> = out.iter().enumerate().map(|(p, u)| (*u, p)).collect();
        for (ci, (c, span)) in connections.iter().enumerate() {
            if !c.lagged && pos[&c.from.unit] > pos[&c.to.unit] {
                self.err(
                    span.clone(),
                    &format!("connection[{ci}]"),
                    format!(
                        "'{}' -> '{}' goes against algorithm.order ('{}' steps after '{}'): mark it `lagged = true` (the value then comes from the previous exchange, as the force in Rokkam's algorithm) or change the order",
                        c.from.name, c.to.name, drafts[c.from.unit].name, drafts[c.to.unit].name
                    ),
                );
            }
        }
    }

    /// Topological order of the non-lagged connections (Kahn), ties broken
    /// by declaration order.
    fn topological(
        &mut self,
        alg: &schema::AlgorithmSection,
        drafts: &Drafts,
        connections: &Connections,
    ) -> Option<Vec<usize>> {
        let n = drafts.len();
        let mut indegree = vec![0usize; n];
        let edges: Vec<(usize, usize, usize)> = connections
            .iter()
            .enumerate()
            .filter(|(_, (c, _))| !c.lagged)
            .map(|(i, (c, _))| (c.from.unit, c.to.unit, i))
            .collect();
        for &(_, b, _) in &edges {
            indegree[b] += 1;
        }
        let mut done = vec![false; n];
        let mut out = Vec::with_capacity(n);
        while out.len() < n {
            let Some(next) = (0..n).find(|&u| !done[u] && indegree[u] == 0) else {
                break;
            };
            done[next] = true;
            out.push(next);
            for &(a, b, _) in &edges {
                if a == next {
                    indegree[b] -= 1;
                }
            }
        }
        if out.len() == n {
            return Some(out);
        }
        self.report_cycle(alg, drafts, connections, &edges, &done);
        None
    }

    /// Finds one cycle among the units not ordered (`!done`) and reports it
    /// at its first connection.
    fn report_cycle(
        &mut self,
        alg: &schema::AlgorithmSection,
        drafts: &Drafts,
        connections: &Connections,
        edges: &[(usize, usize, usize)],
        done: &[bool],
    ) {
        let n = drafts.len();
        let start = (0..n).find(|&u| !done[u]).unwrap_or(0);
        let mut path = vec![start];
        let mut via: Vec<usize> = Vec::new();
        let mut cur = start;
        while let Some(&(_, b, ci)) = edges.iter().find(|&&(a, b, _)| a == cur && !done[b]) {
            via.push(ci);
            if let Some(p) = path.iter().position(|&u| u == b) {
                let cycle: Vec<String> = path[p..]
                    .iter()
                    .chain(std::iter::once(&b))
                    .map(|&u| drafts[u].name.clone())
                    .collect();
                let first_conn = via[p];
                let (_, span) = &connections[first_conn];
                self.err(
                    span.clone(),
                    &format!("connection[{first_conn}]"),
                    format!(
                        "cycle the rokkam algorithm cannot order: {} — mark one connection `lagged = true`, give algorithm.order, or use kind = \"jacobi\"",
                        cycle.join(" -> ")
                    ),
                );
                return;
            }
            path.push(b);
            cur = b;
            if path.len() > n + 1 {
                break;
            }
        }
        self.err(
            alg.kind.span(),
            "algorithm",
            "the connections form a cycle the rokkam algorithm cannot order",
        );
    }
}
