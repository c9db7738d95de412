//! The orchestrator's error type.

use crate::number::num;
use crate::scene::SceneErrors;
use fmu_glue::UnitError;
use std::path::PathBuf;
use thiserror::Error;

/// What can stop a check or a run.
#[derive(Debug, Error)]
pub enum RunError {
    /// The scene file is invalid (every problem, with file, line, column, key).
    #[error(transparent)]
    Scene(#[from] SceneErrors),
    /// A unit refused a call outside stepping (configuration, initialization,
    /// state save/restore, reading or writing a variable).
    #[error("unit '{unit}': {action}: {source}")]
    Unit {
        unit: String,
        action: String,
        #[source]
        source: UnitError,
    },
    /// A unit failed a step and no retry was left.
    #[error("unit '{unit}' failed the step from t = {} s (dt = {} s) after {retries} retries: {message}{recovery}", num(*t), num(*dt))]
    StepFailed {
        unit: String,
        t: f64,
        dt: f64,
        retries: u32,
        message: String,
        /// What the run left to continue from (a failure checkpoint), or empty.
        recovery: String,
    },
    /// Reading or writing a file failed.
    #[error("{path}: {message}")]
    Io { path: PathBuf, message: String },
    /// A checkpoint cannot be used.
    #[error("checkpoint {path}: {message}")]
    Checkpoint { path: PathBuf, message: String },
    /// Another process is running into the same output folder.
    #[error("output folder {dir} is in use by another run ({}); wait for it to end or choose another folder (--out)", match pid { Some(p) => format!("process {p}"), None => "process id unknown".to_string() })]
    OutputInUse { dir: PathBuf, pid: Option<u32> },
    /// The outputs cannot all be written below this folder (names that
    /// collide, are too long, or something in the way); found before the
    /// first step.
    #[error("output folder {dir}: {}", problems.join("; "))]
    OutputPaths { dir: PathBuf, problems: Vec<String> },
    /// The run was stopped by a signal after an accepted macro step.
    #[error("interrupted by {signal} at t = {} s: the outputs' .partial streams hold every step up to there; continue from a checkpoint with --restart", num(*t))]
    Interrupted { signal: &'static str, t: f64 },
    /// Loading or calling an FMU failed.
    #[error("FMU '{unit}': {message}")]
    Fmu { unit: String, message: String },
}

impl From<atomic_write::AtomicError> for RunError {
    fn from(e: atomic_write::AtomicError) -> Self {
        RunError::io(e.path, e.source)
    }
}

impl RunError {
    /// An I/O error on a path.
    pub fn io(path: impl Into<PathBuf>, e: impl std::fmt::Display) -> Self {
        RunError::Io {
            path: path.into(),
            message: e.to_string(),
        }
    }
    /// A unit error outside stepping.
    pub fn unit(unit: &str, action: impl Into<String>, source: UnitError) -> Self {
        RunError::Unit {
            unit: unit.to_string(),
            action: action.into(),
            source,
        }
    }
}
