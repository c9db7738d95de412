//! The charging-kinetics rows held compactly, for files of any size: each row is 48 bytes
//! (time, charge, mass, line, and indices of its group and series), every label is stored
//! once. Grouping and deduplication are those of the module doc of
//! [`crate::kinetics_fit`], done by sorting in place (O(n log n), no per-row copies):
//! rows are sorted by (group, line); within a group by (measurement, line), where a run of
//! equal measurements keeps a row when its series' count so far exceeds the most any
//! series counted so far (the kept multiset is the union over series); then the kept rows
//! are put back into file order.

use crate::csv::{for_each_charge_row, ChargeRow};
use crate::error::AnalysisError;
use crate::kinetics_fit::GroupKey;
use std::collections::{HashMap, HashSet};
use std::ops::Range;
use std::path::Path;

/// Series index of a row dropped as a copy (while grouping).
const DROPPED: usize = usize::MAX;

/// One measurement row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// Fluidization time [min].
    pub fluidization_time_min: f64,
    /// Charge [nC].
    pub charge_nc: f64,
    /// Sample mass [g].
    pub sample_mass_g: f64,
    /// 1-based line in the file.
    pub line: u64,
    group: usize,
    series: usize,
}

impl Measurement {
    /// Q_m = charge / mass [uC/kg] (as `ChargeSample::charge_per_mass_uc_per_kg`).
    pub fn charge_per_mass_uc_per_kg(&self) -> f64 {
        self.charge_nc / self.sample_mass_g
    }

    fn tuple(&self) -> (u64, u64, u64) {
        (
            self.fluidization_time_min.to_bits(),
            self.charge_nc.to_bits(),
            self.sample_mass_g.to_bits(),
        )
    }
}

/// Rows as read, before grouping.
#[derive(Debug, Default)]
pub struct ChargeTable {
    rows: Vec<Measurement>,
    /// Group keys (the first row's values) by group index.
    keys: Vec<GroupKey>,
    /// Rank of each group's material in order of first appearance.
    material_rank: Vec<usize>,
    series: Vec<String>,
    materials: HashMap<String, usize>,
    /// (material rank, category, rh bits, u bits) -> group index.
    groups: HashMap<(usize, String, u64, u64), usize>,
    series_index: HashMap<String, usize>,
}

/// The bits that make two values equal under `==` (0 and -0 alike).
fn eq_bits(x: f64) -> u64 {
    if x == 0.0 {
        0
    } else {
        x.to_bits()
    }
}

impl ChargeTable {
    /// Reads `charge_kinetics.csv` (as `read_charge_kinetics`) one line at a time.
    pub fn read(path: &Path) -> Result<Self, AnalysisError> {
        let mut t = Self::default();
        for_each_charge_row(path, |r| {
            t.push(&r);
            Ok(())
        })?;
        Ok(t)
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// True without rows.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// Adds a row.
    pub fn push(&mut self, r: &ChargeRow<'_>) {
        let next = self.materials.len();
        let material = match self.materials.get(r.material) {
            Some(&m) => m,
            None => {
                self.materials.insert(r.material.to_string(), next);
                next
            }
        };
        // NaN (never read from a file) equals nothing under `==`: a group of its own.
        let group = if r.rh_percent.is_nan() || r.u_over_umf.is_nan() {
            None
        } else {
            let k = (
                material,
                r.category.to_string(),
                eq_bits(r.rh_percent),
                eq_bits(r.u_over_umf),
            );
            match self.groups.get(&k) {
                Some(&g) => Some(g),
                None => {
                    self.groups.insert(k, self.keys.len());
                    None
                }
            }
        };
        let group = match group {
            Some(g) => g,
            None => {
                let g = self.keys.len();
                self.keys.push(GroupKey {
                    material: r.material.to_string(),
                    category: r.category.to_string(),
                    rh_percent: r.rh_percent,
                    u_over_umf: r.u_over_umf,
                });
                self.material_rank.push(material);
                g
            }
        };
        let series = match self.series_index.get(r.series) {
            Some(&s) => s,
            None => {
                let s = self.series.len();
                self.series.push(r.series.to_string());
                self.series_index.insert(r.series.to_string(), s);
                s
            }
        };
        self.rows.push(Measurement {
            fluidization_time_min: r.fluidization_time_min,
            charge_nc: r.charge_nc,
            sample_mass_g: r.sample_mass_g,
            line: r.line as u64,
            group,
            series,
        });
    }

    /// Groups, merges series and drops cross-series copies (module doc). Groups are in
    /// the order of `group_charge_samples`: material in order of first appearance, then
    /// category, RH and u/Umf ascending.
    pub fn into_groups(self) -> GroupedCharges {
        let Self {
            mut rows,
            keys,
            material_rank,
            series,
            ..
        } = self;
        let mut order: Vec<usize> = (0..keys.len()).collect();
        order.sort_by(|&a, &b| {
            let (ka, kb) = (&keys[a], &keys[b]);
            material_rank[a]
                .cmp(&material_rank[b])
                .then_with(|| ka.category.cmp(&kb.category))
                .then_with(|| ka.rh_percent.total_cmp(&kb.rh_percent))
                .then_with(|| ka.u_over_umf.total_cmp(&kb.u_over_umf))
                .then(a.cmp(&b))
        });
        let mut rank = vec![0usize; keys.len()];
        for (r, &g) in order.iter().enumerate() {
            rank[g] = r;
        }
        rows.sort_unstable_by_key(|m| (rank[m.group], m.line));
        let mut groups = Vec::with_capacity(keys.len());
        let mut counts: HashMap<usize, usize> = HashMap::new();
        let mut start = 0;
        while start < rows.len() {
            let g = rows[start].group;
            let len = rows[start..].iter().take_while(|m| m.group == g).count();
            let slice = &mut rows[start..start + len];
            // Series in order of first appearance (rows are in file order here).
            let mut seen = HashSet::new();
            let names: Vec<usize> = slice
                .iter()
                .filter(|m| seen.insert(m.series))
                .map(|m| m.series)
                .collect();
            slice.sort_unstable_by_key(|m| (m.tuple(), m.line));
            let mut dropped = 0;
            let mut i = 0;
            while i < slice.len() {
                let tuple = slice[i].tuple();
                counts.clear();
                let mut kept = 0;
                while i < slice.len() && slice[i].tuple() == tuple {
                    let c = counts.entry(slice[i].series).or_insert(0);
                    *c += 1;
                    if *c > kept {
                        kept = *c;
                    } else {
                        slice[i].series = DROPPED;
                        dropped += 1;
                    }
                    i += 1;
                }
            }
            slice.sort_unstable_by_key(|m| (m.series == DROPPED, m.line));
            groups.push(ChargeGroup {
                key: keys[g].clone(),
                series: names.iter().map(|&s| series[s].clone()).collect(),
                rows_read: len,
                duplicates_dropped: dropped,
                kept: start..start + len - dropped,
            });
            start += len;
        }
        GroupedCharges {
            rows,
            series,
            groups,
        }
    }
}

/// One group of a [`GroupedCharges`] (the fields of `KineticsGroup`, the samples by range).
#[derive(Debug, Clone)]
pub struct ChargeGroup {
    pub key: GroupKey,
    /// Names of the series merged into this group (first-appearance order).
    pub series: Vec<String>,
    /// Rows of the file in this group before deduplication.
    pub rows_read: usize,
    /// Rows dropped as copies of a row of another series.
    pub duplicates_dropped: usize,
    kept: Range<usize>,
}

/// The groups of a [`ChargeTable`] with their kept rows.
#[derive(Debug)]
pub struct GroupedCharges {
    rows: Vec<Measurement>,
    series: Vec<String>,
    pub groups: Vec<ChargeGroup>,
}

impl GroupedCharges {
    /// The rows kept in `group` (file order).
    pub fn kept(&self, group: &ChargeGroup) -> &[Measurement] {
        &self.rows[group.kept.clone()]
    }

    /// The series name of a kept row.
    pub fn series_of(&self, m: &Measurement) -> &str {
        self.series.get(m.series).map(String::as_str).unwrap_or("")
    }
}
