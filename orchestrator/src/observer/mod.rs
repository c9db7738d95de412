//! Observers watch the run; they never steer it (libcosim's habit). Each one
//! is told about the initial state and every completed macro step, can save
//! and restore its own state for checkpoints, and writes its files so that a
//! crash leaves no corrupt output (streams go to `<file>.partial`, renamed when
//! the run ends; whole files go through the workspace's one atomic writer, `atomic_write`).
//!
//! - [`csv`]: time series of scalars (and elements / reductions of arrays);
//! - [`vtk`]: field snapshots (.vti ImageData + a .pvd collection for ParaView);
//! - [`profile`]: phase-weighted time averages at chosen heights (physics.md 1.7);
//! - [`plot`]: PNG plots of time series (one panel per unit) and profiles (through `viz`);
//! - [`snapshot`]: PNG heat maps of chosen fields at chosen times;
//! - [`progress`]: the progress bar;
//! - [`checkpoint`]: the checkpoint file format;
//! - [`output_lock`]: the run's exclusive hold on its output folder;
//! - [`stale_temp`]: temporary files of interrupted writers, removed at the start.

pub mod checkpoint;
pub mod csv;
pub mod output_lock;
pub mod plot;
pub mod profile;
pub mod progress;
pub mod snapshot;
pub mod stale_temp;
pub mod vtk;

use crate::algorithm::exchange::Exchange;
use crate::error::RunError;
use crate::time::Ticks;
use std::path::PathBuf;

/// The state an observer sees after a macro step.
pub struct Sample<'a> {
    /// Time reached [ticks].
    pub t: Ticks,
    /// Length of the macro step just taken [ticks] (0 for the initial state).
    pub dt: Ticks,
    /// Whether this is the last sample of the run.
    pub last: bool,
    /// The exchanged values.
    pub exchange: &'a Exchange,
}

/// An output writer.
pub trait Observer {
    /// The initial state of a fresh run.
    fn start(&mut self, sample: &Sample) -> Result<(), RunError>;
    /// A completed macro step.
    fn observe(&mut self, sample: &Sample) -> Result<(), RunError>;
    /// The run ended: complete the files. Returns the files written and
    /// warnings (e.g. a plot that could not be drawn).
    fn finish(&mut self) -> Result<(Vec<PathBuf>, Vec<String>), RunError>;
    /// Flushes and returns the state needed to continue after a restart.
    fn save(&mut self) -> Result<Vec<u8>, RunError>;
    /// Continues from a saved state (instead of `start`).
    fn restore(&mut self, state: &[u8]) -> Result<(), RunError>;
}

/// Advances a sampling clock: true when `t` reached the next sample time
/// (every `every` ticks from `start`), or when `every` is None.
pub(crate) fn due(next: &mut Option<Ticks>, every: Option<Ticks>, t: Ticks) -> bool {
    match (every, next.as_mut()) {
        (None, _) => true,
        (Some(e), Some(n)) => {
            if t >= *n {
                while *n <= t {
                    *n += e;
                }
                true
            } else {
                false
            }
        }
        (Some(_), None) => true,
    }
}

/// The path where a stream is written while the run goes on.
pub fn partial_path(path: &std::path::Path) -> PathBuf {
    let mut name = path
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(".partial");
    path.with_file_name(name)
}
