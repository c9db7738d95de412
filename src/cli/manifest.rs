//! The run manifest: `manifest.json` in the output folder of every
//! `tribobed run`, so that a result can always be traced to what made it —
//! the tribobed version and git commit it was built from, the scene file's
//! SHA-256 and the parameters as resolved from it, each unit's backend and
//! model version (and the FMU file's SHA-256), the start and end time (UTC,
//! RFC 3339), wall and CPU time, and how the run ended (`running` while it
//! runs, then `completed`, `failed` with the diagnosis, or `interrupted`).
//! Written atomically when the run starts and again when it ends
//! (docs/scene-format.md, "The run manifest", lists the fields).

use atomic_write::{write_atomic, AtomicError};
use orchestrator::algorithm::RunOptions;
use orchestrator::scene::output_paths::MANIFEST_FILE;
use orchestrator::scene::plan::{Plan, UnitPlan, UnitSource};
use orchestrator::time::ticks_to_seconds;
use orchestrator::RunError;
use serde_json::{json, Map, Value};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use std::time::{Instant, SystemTime};

use super::process_time::{cpu_time, utc_rfc3339};

/// Format of the manifest (raised when a field changes meaning or goes).
const MANIFEST_VERSION: u64 = 1;

/// How a run ended (or that it still runs).
#[derive(Debug, Clone, PartialEq)]
pub enum Exit {
    Running,
    Completed,
    /// The error that stopped the run.
    Failed(String),
    /// The signal and the time reached.
    Interrupted(String),
}

impl Exit {
    /// The exit of a run that ended with `result`.
    pub fn of<T>(result: &Result<T, RunError>) -> Self {
        match result {
            Ok(_) => Exit::Completed,
            Err(e) => Exit::from_error(e),
        }
    }

    /// The exit of a run stopped by `e`.
    pub fn from_error(e: &RunError) -> Self {
        match e {
            RunError::Interrupted { .. } => Exit::Interrupted(e.to_string()),
            _ => Exit::Failed(e.to_string()),
        }
    }

    fn json(&self) -> Value {
        match self {
            Exit::Running => json!({ "state": "running" }),
            Exit::Completed => json!({ "state": "completed" }),
            Exit::Failed(d) => json!({ "state": "failed", "diagnosis": d }),
            Exit::Interrupted(d) => json!({ "state": "interrupted", "diagnosis": d }),
        }
    }
}

/// Whether a run that failed to start with `e` had already taken its output
/// folder (so the folder is this run's and gets a manifest): errors of the
/// units, FMUs and checkpoints come after the lock; a scene, output path or
/// folder-in-use error comes before it, and the folder (if any) is not ours.
pub fn took_folder(e: &RunError) -> bool {
    matches!(
        e,
        RunError::Unit { .. }
            | RunError::StepFailed { .. }
            | RunError::Fmu { .. }
            | RunError::Checkpoint { .. }
            | RunError::Interrupted { .. }
    )
}

/// The manifest of one run: what is known when it starts, and its clocks.
pub struct Manifest {
    path: PathBuf,
    fixed: Map<String, Value>,
    started: SystemTime,
    wall: Instant,
}

impl Manifest {
    /// The manifest of a run of `plan` (read from `scene`) into `out_dir`.
    pub fn begin(scene: &Path, plan: &Plan, options: &RunOptions, out_dir: &Path) -> Self {
        let (started, wall) = (SystemTime::now(), Instant::now());
        let stop = options
            .stop_time
            .unwrap_or_else(|| ticks_to_seconds(plan.stop));
        let fixed = json!({
            "manifest_version": MANIFEST_VERSION,
            "tribobed": {
                "version": env!("CARGO_PKG_VERSION"),
                "git_commit": env!("TRIBOBED_GIT_COMMIT"),
            },
            "command": std::env::args().collect::<Vec<_>>(),
            "scene": {
                "file": scene.display().to_string(),
                "name": plan.name,
                "sha256": file_sha256(scene),
            },
            "parameters": {
                "start_s": ticks_to_seconds(plan.start),
                "stop_s": stop,
                "step_s": ticks_to_seconds(plan.step),
                "algorithm": format!("{:?}", plan.algorithm),
                "order": plan.order.iter().map(|&u| plan.units[u].name.clone()).collect::<Vec<_>>(),
                "out_dir": out_dir.display().to_string(),
                "restart": options.restart.as_ref().map(|p| p.display().to_string()),
                "units": plan.units.iter().map(unit).collect::<Vec<_>>(),
            },
        });
        let Value::Object(fixed) = fixed else {
            unreachable!("json! of an object literal is an object")
        };
        Self {
            path: out_dir.join(MANIFEST_FILE),
            fixed,
            started,
            wall,
        }
    }

    /// The manifest now, with the run in state `exit`.
    pub fn to_json(&self, exit: &Exit) -> Value {
        let mut m = self.fixed.clone();
        let (user, system) = cpu_time();
        let ended = (*exit != Exit::Running).then(|| utc_rfc3339(SystemTime::now()));
        m.insert("started_utc".into(), utc_rfc3339(self.started).into());
        m.insert("ended_utc".into(), ended.into());
        m.insert("wall_s".into(), self.wall.elapsed().as_secs_f64().into());
        m.insert("cpu_user_s".into(), user.as_secs_f64().into());
        m.insert("cpu_system_s".into(), system.as_secs_f64().into());
        m.insert("cpu_s".into(), (user + system).as_secs_f64().into());
        m.insert("exit".into(), exit.json());
        Value::Object(m)
    }

    /// Writes the manifest (atomically) with the run in state `exit`.
    pub fn write(&self, exit: &Exit) -> Result<(), AtomicError> {
        let mut text = serde_json::to_string_pretty(&self.to_json(exit))
            .expect("a JSON value always serializes");
        text.push('\n');
        write_atomic(&self.path, text.as_bytes())
    }
}

/// SHA-256 of a file's bytes as 64 hex digits (None if it cannot be read).
fn file_sha256(path: &Path) -> Option<String> {
    let bytes = std::fs::read(path).ok()?;
    Some(
        Sha256::digest(&bytes)
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect(),
    )
}

/// One unit: backend, model version and its parameters as resolved.
fn unit(u: &UnitPlan) -> Value {
    let name_of = |vr| {
        u.info
            .variables
            .iter()
            .find(|v| v.vr == vr)
            .map_or_else(|| format!("vr{vr}"), |v| v.name.clone())
    };
    // A scalar as a number; an array whose elements are all equal (a scene
    // value given for every cell) as its length and that value.
    let floats = |v: &[f64]| match v {
        [x] => json!(x),
        [x, rest @ ..] if rest.iter().all(|y| y.to_bits() == x.to_bits()) => {
            json!({ "len": v.len(), "each": x })
        }
        _ => json!(v),
    };
    let mut parameters = Map::new();
    for (vr, x) in &u.uint_params {
        parameters.insert(name_of(*vr), json!(x));
    }
    for (vr, x) in &u.float_params {
        parameters.insert(name_of(*vr), floats(x));
    }
    for (vr, x) in &u.bool_params {
        parameters.insert(name_of(*vr), json!(x));
    }
    let inputs: Map<String, Value> = u
        .input_defaults
        .iter()
        .map(|(vr, x)| (name_of(*vr), floats(x)))
        .collect();
    let mut v = json!({
        "name": u.name,
        "model_name": u.info.model_name,
        "instantiation_token": u.info.instantiation_token,
        "active": u.active,
        "every": u.every,
        "start_s": u.start.map(ticks_to_seconds),
        "parameters": parameters,
        "inputs": inputs,
    });
    let backend = match &u.source {
        UnitSource::Native(registry_name) => json!({
            "backend": "native",
            "registry_name": registry_name,
            // Native units are built with this binary: its version.
            "model_version": env!("CARGO_PKG_VERSION"),
        }),
        UnitSource::Fmu(path) => json!({
            "backend": "fmu",
            "fmu_file": path.display().to_string(),
            "fmu_sha256": file_sha256(path),
            // modelDescription.xml's version attribute.
            "model_version": orchestrator::unit::fmu::model_version(path).ok().flatten(),
        }),
    };
    if let (Value::Object(v), Value::Object(b)) = (&mut v, backend) {
        v.extend(b);
    }
    v
}
