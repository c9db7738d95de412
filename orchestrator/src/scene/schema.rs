//! The scene file format (TOML), as serde types. Every key is documented in
//! docs/scene-format.md with its unit and default. Spans (`Spanned`) keep the
//! position of every key validation may need to point at.

use serde::Deserialize;
use std::collections::BTreeMap;
use toml::Spanned;

/// A whole scene file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// `[scene]`: name and time span.
    pub scene: Spanned<SceneSection>,
    /// `[algorithm]`: master algorithm and communication step.
    pub algorithm: Spanned<AlgorithmSection>,
    /// `[[unit]]`: the co-simulation units.
    #[serde(default, rename = "unit")]
    pub units: Vec<Spanned<UnitSection>>,
    /// `[[connection]]`: output -> input copies.
    #[serde(default, rename = "connection")]
    pub connections: Vec<Spanned<ConnectionSection>>,
    /// `[output]`: observers.
    #[serde(default)]
    pub output: Option<Spanned<OutputSection>>,
    /// `[checkpoint]`: periodic state saves for restart.
    #[serde(default)]
    pub checkpoint: Option<Spanned<CheckpointSection>>,
}

/// `[scene]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneSection {
    /// Scene name (used in file names and the summary).
    pub name: Spanned<String>,
    /// Free text.
    #[serde(default)]
    pub description: Option<String>,
    /// Start time [s], default 0.
    #[serde(default)]
    pub start_time: Option<Spanned<f64>>,
    /// Stop time [s].
    pub stop_time: Spanned<f64>,
}

/// `[algorithm]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AlgorithmSection {
    /// `"rokkam"` (ordered Gauss-Seidel) or `"jacobi"`.
    pub kind: Spanned<String>,
    /// Macro (communication) step [s]; the first step when `adaptive` is set.
    pub step: Spanned<f64>,
    /// Unit stepping order for `rokkam` (unit names). Default: derived from
    /// the connections not marked `lagged` (topological order).
    #[serde(default)]
    pub order: Option<Spanned<Vec<Spanned<String>>>>,
    /// Adaptive communication step from a unit's published stable step.
    #[serde(default)]
    pub adaptive: Option<Spanned<AdaptiveSection>>,
    /// Step rejection and retry.
    #[serde(default)]
    pub retry: Option<Spanned<RetrySection>>,
}

/// `[algorithm.adaptive]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdaptiveSection {
    /// `"unit.variable"`: an output [s] giving the largest stable step.
    pub from: Spanned<String>,
    /// Multiplies the published step, default 1.
    #[serde(default)]
    pub safety: Option<Spanned<f64>>,
    /// Smallest macro step [s], default 1e-9.
    #[serde(default)]
    pub min_step: Option<Spanned<f64>>,
    /// Largest macro step [s], default `algorithm.step`.
    #[serde(default)]
    pub max_step: Option<Spanned<f64>>,
}

/// `[algorithm.retry]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RetrySection {
    /// Retries of one macro step before the run fails, default 4.
    #[serde(default)]
    pub max_retries: Option<Spanned<u32>>,
    /// The step is multiplied by this on each retry, default 0.5.
    #[serde(default)]
    pub factor: Option<Spanned<f64>>,
}

/// `[[unit]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnitSection {
    /// Instance name, used in `"name.variable"`.
    pub name: Spanned<String>,
    /// A built-in unit run in-process (e.g. `"electrostatics"`).
    #[serde(default)]
    pub native: Option<Spanned<String>>,
    /// A .fmu file (relative to the scene file).
    #[serde(default)]
    pub fmu: Option<Spanned<String>>,
    /// Communication step of this unit [s]: an integer multiple of
    /// `algorithm.step`. Default: `algorithm.step`.
    #[serde(default)]
    pub step: Option<Spanned<f64>>,
    /// Alternatively, step every N macro steps (default 1).
    #[serde(default)]
    pub every: Option<Spanned<u64>>,
    /// Time [s] before which the unit is not stepped (default: the scene's
    /// start). Until then the inputs it feeds keep their start values.
    #[serde(default)]
    pub start: Option<Spanned<f64>>,
    /// Parameter and structural parameter values by variable name.
    #[serde(default)]
    pub parameters: BTreeMap<Spanned<String>, Spanned<toml::Value>>,
    /// Values of inputs that no connection feeds.
    #[serde(default)]
    pub inputs: BTreeMap<Spanned<String>, Spanned<toml::Value>>,
}

/// `[[connection]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConnectionSection {
    /// `"unit.output"`.
    pub from: Spanned<String>,
    /// `"unit.input"`.
    pub to: Spanned<String>,
    /// The value used is the one of the previous exchange (breaks a cycle in
    /// `rokkam` ordering), default false.
    #[serde(default)]
    pub lagged: Option<Spanned<bool>>,
}

/// `[output]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSection {
    /// Output folder (relative to the working directory), default `out/<scene name>`.
    #[serde(default)]
    pub dir: Option<Spanned<String>>,
    /// Progress bar, default true.
    #[serde(default)]
    pub progress: Option<bool>,
    /// CSV time series.
    #[serde(default)]
    pub csv: Vec<Spanned<CsvSection>>,
    /// VTK field snapshots.
    #[serde(default)]
    pub vtk: Vec<Spanned<VtkSection>>,
    /// Time-averaged profiles.
    #[serde(default)]
    pub profile: Vec<Spanned<ProfileSection>>,
    /// PNG heat maps of fields at chosen times (default: every VTK field at
    /// the end of the run).
    #[serde(default)]
    pub snapshots: Option<Spanned<SnapshotsSection>>,
}

/// `[output.snapshots]` (or `snapshots = { ... }` in `[output]`).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SnapshotsSection {
    /// Fields `"unit.var"` that an `[[output.vtk]]` writes (drawn on its
    /// grid); default all of them; an empty list: no snapshots.
    #[serde(default)]
    pub fields: Option<Spanned<Vec<Spanned<String>>>>,
    /// Times [s]: the first sample at or after each; default the end of the run.
    #[serde(default)]
    pub times: Option<Spanned<Vec<Spanned<f64>>>>,
}

/// `[[output.csv]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CsvSection {
    /// File name inside the output folder, e.g. `"scalars.csv"`.
    pub file: Spanned<String>,
    /// Columns: `"unit.var"` (scalar), `"unit.var[i]"` (element), or
    /// `"unit.var:min|max|mean|sum"` (reduction over an array).
    pub variables: Vec<Spanned<String>>,
    /// Sampling interval [s], default every macro step.
    #[serde(default)]
    pub every: Option<Spanned<f64>>,
    /// Also plot the columns against time to this PNG file.
    #[serde(default)]
    pub plot: Option<Spanned<String>>,
}

/// `[[output.vtk]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VtkSection {
    /// Base name of the snapshot files (`<name>_<n>.vti`, `<name>.pvd`).
    pub name: Spanned<String>,
    /// Arrays `"unit.var"` with dimensions `[nz, nx]` or `[nphase, nz, nx]`.
    pub variables: Vec<Spanned<String>>,
    /// Cell size `[dx, dz]` [m].
    pub spacing: Spanned<Vec<f64>>,
    /// Lower-left corner `[x0, z0]` [m], default `[0, 0]`.
    #[serde(default)]
    pub origin: Option<Spanned<Vec<f64>>>,
    /// Snapshot interval [s], default only at start and end.
    #[serde(default)]
    pub every: Option<Spanned<f64>>,
    /// Also a PNG heat map of the first variable (summed over its phases) at
    /// the last snapshot.
    #[serde(default)]
    pub png: Option<Spanned<String>>,
    /// Also an animated GIF of the first variable (summed over its phases),
    /// one frame per snapshot.
    #[serde(default)]
    pub gif: Option<Spanned<String>>,
}

/// `[[output.profile]]`: phase-weighted time averages (physics.md 1.7).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProfileSection {
    /// File name (CSV) inside the output folder.
    pub file: Spanned<String>,
    /// The averaged field `"unit.var"` (`[nz, nx]` or `[nphase, nz, nx]`).
    pub variable: Spanned<String>,
    /// The phase volume fraction weighting it, `"unit.var"`; none: plain average.
    #[serde(default)]
    pub weight: Option<Spanned<String>>,
    /// Phase index in the first dimension of 3-D arrays, default 0.
    #[serde(default)]
    pub phase: Option<Spanned<u64>>,
    /// Heights z [m] of the profiles.
    pub heights: Spanned<Vec<f64>>,
    /// Cell size `[dx, dz]` [m].
    pub spacing: Spanned<Vec<f64>>,
    /// Lower-left corner `[x0, z0]` [m], default `[0, 0]`.
    #[serde(default)]
    pub origin: Option<Spanned<Vec<f64>>>,
    /// Averaging starts at this time [s], default the start time.
    #[serde(default)]
    pub start: Option<Spanned<f64>>,
    /// Also plot the profiles to this PNG file.
    #[serde(default)]
    pub plot: Option<Spanned<String>>,
}

/// `[checkpoint]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CheckpointSection {
    /// Interval of simulated time between checkpoints [s].
    pub every: Spanned<f64>,
    /// Folder inside the output folder, default `"checkpoints"`.
    #[serde(default)]
    pub dir: Option<Spanned<String>>,
    /// How many checkpoints to keep (oldest deleted), default 2.
    #[serde(default)]
    pub keep: Option<Spanned<u32>>,
}
