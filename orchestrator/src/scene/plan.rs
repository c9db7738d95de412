//! A validated scene: everything the run needs, resolved to value references,
//! array lengths and integer ticks (the system structure, separate from
//! execution).

use super::var_ref::Reduction;
use crate::time::{ticks_to_seconds, Ticks};
use fmu_glue::{UnitInfo, ValueRef};
use std::path::PathBuf;

/// Where a unit comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum UnitSource {
    /// A built-in unit run in-process (registry name).
    Native(String),
    /// A .fmu file (absolute or relative to the working directory).
    Fmu(PathBuf),
}

/// One unit, resolved.
#[derive(Debug, Clone)]
pub struct UnitPlan {
    /// Instance name.
    pub name: String,
    /// Backend.
    pub source: UnitSource,
    /// The unit steps every `every` macro steps.
    pub every: u64,
    /// The unit is not stepped before this time [ticks] (None: from the
    /// scene's start); until its first step the exchange keeps the start
    /// values of its outputs, so the inputs it feeds keep theirs.
    pub start: Option<Ticks>,
    /// Variable table with the scene's structural parameters applied.
    pub info: UnitInfo,
    /// Structural parameters (set first) and UInt64 parameters.
    pub uint_params: Vec<(ValueRef, u64)>,
    /// Float64 parameters.
    pub float_params: Vec<(ValueRef, Vec<f64>)>,
    /// Boolean parameters.
    pub bool_params: Vec<(ValueRef, bool)>,
    /// Values of unconnected inputs set from the scene.
    pub input_defaults: Vec<(ValueRef, Vec<f64>)>,
    /// Whether the run instantiates it (someone reads its outputs).
    pub active: bool,
}

/// A resolved variable of a unit.
#[derive(Debug, Clone, PartialEq)]
pub struct VarRef {
    /// Index into [`Plan::units`].
    pub unit: usize,
    /// Value reference.
    pub vr: ValueRef,
    /// `"unit.variable"`.
    pub name: String,
    /// Dimensions (slowest first); empty for a scalar.
    pub shape: Vec<usize>,
}

impl VarRef {
    /// Number of values.
    pub fn len(&self) -> usize {
        self.shape.iter().product()
    }
    /// True for an empty array.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// One output -> input copy.
#[derive(Debug, Clone, PartialEq)]
pub struct ConnectionPlan {
    pub from: VarRef,
    pub to: VarRef,
    /// Declared `lagged` (not used for ordering).
    pub lagged: bool,
}

/// The master algorithm.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AlgorithmKind {
    /// Ordered Gauss-Seidel (physics.md sec. 2): each unit reads the newest outputs.
    Rokkam,
    /// Every unit reads the outputs of the previous exchange.
    Jacobi,
}

/// Adaptive macro step.
#[derive(Debug, Clone, PartialEq)]
pub struct AdaptivePlan {
    /// The scalar output giving the largest stable step [s].
    pub from: VarRef,
    pub safety: f64,
    pub min_step: Ticks,
    pub max_step: Ticks,
}

/// Step rejection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RetryPlan {
    pub max_retries: u32,
    pub factor: f64,
}

/// What a CSV column holds.
#[derive(Debug, Clone, PartialEq)]
pub enum Probe {
    /// A whole scalar, or one element of an array (flat row-major index).
    Element(VarRef, usize),
    /// A reduction over an array.
    Reduce(VarRef, Reduction),
}

impl Probe {
    /// The variable read.
    pub fn var(&self) -> &VarRef {
        match self {
            Probe::Element(v, _) | Probe::Reduce(v, _) => v,
        }
    }
}

/// `[[output.csv]]`.
#[derive(Debug, Clone, PartialEq)]
pub struct CsvPlan {
    pub file: String,
    /// Header and probe of each column (time first, implicit).
    pub columns: Vec<(String, Probe)>,
    pub every: Option<Ticks>,
    pub plot: Option<String>,
}

/// A structured 2-D grid of cells `[nz, nx]` (x fastest).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridPlan {
    pub nx: usize,
    pub nz: usize,
    /// Cell size [m].
    pub dx: f64,
    pub dz: f64,
    /// Lower-left corner [m].
    pub x0: f64,
    pub z0: f64,
}

/// `[[output.vtk]]`.
#[derive(Debug, Clone, PartialEq)]
pub struct VtkPlan {
    pub name: String,
    pub variables: Vec<VarRef>,
    pub grid: GridPlan,
    pub every: Option<Ticks>,
    /// PNG heat map of the first variable at the last snapshot.
    pub png: Option<String>,
    /// Animated GIF of the first variable, one frame per snapshot.
    pub gif: Option<String>,
}

/// When a snapshot is taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SnapshotTime {
    /// The first sample at or after this time [ticks].
    At(Ticks),
    /// The run's last sample (the stop time, or `--stop-time`).
    End,
}

/// One field drawn by the snapshots.
#[derive(Debug, Clone, PartialEq)]
pub struct SnapshotField {
    pub variable: VarRef,
    /// Its unit as declared (e.g. `"V"`); None: dimensionless.
    pub unit: Option<String>,
    /// The grid of the `[[output.vtk]]` that writes it.
    pub grid: GridPlan,
}

/// `[output.snapshots]`: PNG heat maps of `fields` at `times`, one per
/// field, phase and time; no fields: none.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SnapshotPlan {
    pub fields: Vec<SnapshotField>,
    pub times: Vec<SnapshotTime>,
}

impl SnapshotField {
    /// Number of phases (the first dimension of a 3-D field; 1 for 2-D).
    pub fn phases(&self) -> usize {
        match self.variable.shape.as_slice() {
            [p, _, _] => *p,
            _ => 1,
        }
    }
}

impl SnapshotPlan {
    /// The PNG file of `field` (phase `phase` of a 3-D field) at `time`:
    /// `snapshot_<unit>_<var>[_<phase>]_t<seconds>s.png`, or `..._end.png`.
    pub fn file_name(field: &SnapshotField, phase: Option<usize>, time: SnapshotTime) -> String {
        let mut name = format!("snapshot_{}", field.variable.name.replace('.', "_"));
        if let Some(p) = phase {
            name.push_str(&format!("_{p}"));
        }
        match time {
            SnapshotTime::At(t) => name.push_str(&format!(
                "_t{}s.png",
                crate::number::num(ticks_to_seconds(t))
            )),
            SnapshotTime::End => name.push_str("_end.png"),
        }
        name
    }

    /// Every file the snapshots write, with the field and phase of each.
    pub fn files(&self) -> Vec<String> {
        let mut out = Vec::new();
        for &time in &self.times {
            for f in &self.fields {
                for phase in Self::phase_indices(f) {
                    out.push(Self::file_name(f, phase, time));
                }
            }
        }
        out
    }

    /// The phase index of each layer of `field` (None for a 2-D field or
    /// one phase, named as the VTK arrays are).
    pub fn phase_indices(field: &SnapshotField) -> Vec<Option<usize>> {
        if field.phases() > 1 {
            (0..field.phases()).map(Some).collect()
        } else {
            vec![None]
        }
    }
}

/// `[[output.profile]]`.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfilePlan {
    pub file: String,
    pub variable: VarRef,
    pub weight: Option<VarRef>,
    pub phase: usize,
    pub heights: Vec<f64>,
    /// Row index of each height.
    pub rows: Vec<usize>,
    pub grid: GridPlan,
    pub start: Ticks,
    pub plot: Option<String>,
}

/// Observers.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputPlan {
    pub dir: PathBuf,
    pub progress: bool,
    pub csv: Vec<CsvPlan>,
    pub vtk: Vec<VtkPlan>,
    pub profiles: Vec<ProfilePlan>,
    /// PNG heat maps of fields at chosen times (`[output.snapshots]`,
    /// filled in by [`super::snapshots`] after the other outputs).
    pub snapshots: SnapshotPlan,
}

/// Checkpoint folder inside the output folder when a scene names none (and
/// of the checkpoint a failed run writes without a `[checkpoint]`).
pub const DEFAULT_CHECKPOINT_DIR: &str = "checkpoints";

/// `[checkpoint]`.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckpointPlan {
    pub every: Ticks,
    pub dir: String,
    pub keep: u32,
}

/// A validated scene.
#[derive(Debug, Clone)]
pub struct Plan {
    pub name: String,
    pub file: PathBuf,
    pub start: Ticks,
    pub stop: Ticks,
    /// Macro step (the first one when adaptive).
    pub step: Ticks,
    pub algorithm: AlgorithmKind,
    /// Active units in stepping order (indices into `units`).
    pub order: Vec<usize>,
    pub adaptive: Option<AdaptivePlan>,
    pub retry: RetryPlan,
    pub units: Vec<UnitPlan>,
    /// Connections between active units.
    pub connections: Vec<ConnectionPlan>,
    pub outputs: OutputPlan,
    pub checkpoint: Option<CheckpointPlan>,
    /// Units not instantiated, with why.
    pub skipped_units: Vec<(String, String)>,
}

impl Plan {
    /// The unit of a variable as its unit declares it (e.g. `"V"`,
    /// `"C/m3"`); None for a dimensionless quantity or a count.
    pub fn unit_of(&self, var: &VarRef) -> Option<&str> {
        self.units
            .get(var.unit)?
            .info
            .variables
            .iter()
            .find(|v| v.vr == var.vr)?
            .unit
            .as_deref()
    }

    /// A fingerprint of what determines the computed values (units,
    /// parameters, connections, algorithm) and what the observers write
    /// (CSV columns and cadence, snapshots, profiles and their start), to
    /// refuse restarting a checkpoint with a different scene: a continued run
    /// must not mix two column sets into one file. The stop time, the output
    /// folder and the progress bar may change. FNV-1a of a canonical
    /// description.
    pub fn fingerprint(&self) -> u64 {
        let mut text = format!(
            "{:?}|{:?}|{}|{:?}|{:?}",
            self.algorithm, self.order, self.step, self.adaptive, self.retry
        );
        for u in &self.units {
            text.push_str(&format!(
                "|{}:{:?}:{}:{:?}:{:?}:{:?}:{:?}:{:?}:{}",
                u.name,
                u.source,
                u.every,
                u.start,
                u.uint_params,
                u.float_params,
                u.bool_params,
                u.input_defaults,
                u.active
            ));
        }
        for c in &self.connections {
            text.push_str(&format!("|{}->{}", c.from.name, c.to.name));
        }
        let o = &self.outputs;
        text.push_str(&format!(
            "|csv {:?}|vtk {:?}|profiles {:?}",
            o.csv, o.vtk, o.profiles
        ));
        // Appended only when present: checkpoints of scenes without
        // snapshots keep their fingerprint.
        if !o.snapshots.fields.is_empty() {
            text.push_str(&format!("|snapshots {:?}", o.snapshots));
        }
        fnv1a(text.as_bytes())
    }
}

/// FNV-1a 64-bit hash.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

impl std::fmt::Display for Plan {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use crate::time::ticks_to_seconds as s;
        writeln!(
            f,
            "scene '{}' ({}): t = {} s to {} s, algorithm {:?}",
            self.name,
            self.file.display(),
            s(self.start),
            s(self.stop),
            self.algorithm
        )?;
        match &self.adaptive {
            Some(a) => writeln!(
                f,
                "  macro step: adaptive from {} x {} ({} s to {} s), first {} s",
                a.from.name,
                a.safety,
                s(a.min_step),
                s(a.max_step),
                s(self.step)
            )?,
            None => writeln!(f, "  macro step: {} s", s(self.step))?,
        }
        if self.retry.max_retries > 0 {
            writeln!(
                f,
                "  failed steps: retried up to {} times, step x {}",
                self.retry.max_retries, self.retry.factor
            )?;
        }
        let order: Vec<&str> = self
            .order
            .iter()
            .map(|&u| self.units[u].name.as_str())
            .collect();
        writeln!(f, "  order: {}", order.join(" -> "))?;
        writeln!(f, "units:")?;
        for u in &self.units {
            let src = match &u.source {
                UnitSource::Native(n) => format!("native {n}"),
                UnitSource::Fmu(p) => format!("fmu {}", p.display()),
            };
            let rate = if u.every > 1 {
                format!(", every {} macro steps", u.every)
            } else {
                String::new()
            };
            let state = if u.active {
                ""
            } else {
                " [not instantiated: nothing reads it]"
            };
            writeln!(f, "  {} ({src}{rate}){state}", u.name)?;
        }
        writeln!(f, "connections:")?;
        for c in &self.connections {
            let shape = if c.from.shape.is_empty() {
                "scalar".to_string()
            } else {
                format!("{:?}", c.from.shape)
            };
            writeln!(
                f,
                "  {} -> {} ({shape}){}",
                c.from.name,
                c.to.name,
                if c.lagged { ", lagged" } else { "" }
            )?;
        }
        writeln!(f, "outputs in {}:", self.outputs.dir.display())?;
        for c in &self.outputs.csv {
            writeln!(f, "  {} ({} columns)", c.file, c.columns.len())?;
        }
        for v in &self.outputs.vtk {
            writeln!(
                f,
                "  {}_*.vti + {}.pvd ({} fields, {} x {} cells)",
                v.name,
                v.name,
                v.variables.len(),
                v.grid.nx,
                v.grid.nz
            )?;
        }
        for p in &self.outputs.profiles {
            writeln!(
                f,
                "  {} (<{}> at z = {:?} m)",
                p.file, p.variable.name, p.heights
            )?;
        }
        let snap = &self.outputs.snapshots;
        if !snap.fields.is_empty() {
            let times: Vec<String> = snap
                .times
                .iter()
                .map(|t| match t {
                    SnapshotTime::At(t) => format!("{} s", s(*t)),
                    SnapshotTime::End => "the end".into(),
                })
                .collect();
            let fields: Vec<&str> = snap
                .fields
                .iter()
                .map(|f| f.variable.name.as_str())
                .collect();
            writeln!(
                f,
                "  snapshot_*.png (heat maps of {} at {})",
                fields.join(", "),
                times.join(", ")
            )?;
        }
        if let Some(c) = &self.checkpoint {
            writeln!(f, "  checkpoints every {} s in {}/", s(c.every), c.dir)?;
        }
        Ok(())
    }
}
