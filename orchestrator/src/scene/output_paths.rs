//! Every path a run writes below its output folder, and the check that they
//! can all exist at once: no name claimed as a file and as a folder (a CSV
//! named like the checkpoints folder, a file where another output needs a
//! folder), no name component longer than the file system allows
//! ([`NAME_MAX`], counting what the writers add: `.partial`, the atomic
//! writer's temporary name, `_000000.vti`), no path longer than
//! [`PATH_MAX`] once joined to the output folder, no output named as the
//! run manifest, and nothing in the way on disk (a file
//! where a folder is needed). `check` runs it on the scene's folder and
//! `run` again on the folder it writes (`--out`), before the first step.

use super::plan::{Plan, DEFAULT_CHECKPOINT_DIR};
use crate::observer::output_lock::LOCK_FILE;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The run manifest `tribobed run` writes into the output folder (the
/// CLI's src/cli/manifest.rs): no output may take its name.
pub const MANIFEST_FILE: &str = "manifest.json";

const MANIFEST_KEY: &str = "the run manifest";

/// Longest file name component (bytes), as on Linux file systems.
pub const NAME_MAX: usize = 255;
/// Longest path (bytes, without the final NUL), as on Linux.
pub const PATH_MAX: usize = 4095;

/// Bytes the writers may add to a file's name: the atomic writer's
/// temporary name (longer than the CSV streams' `.partial`).
fn file_suffix(path: &str) -> usize {
    let name = Path::new(path).file_name().unwrap_or_default();
    atomic_write::added_bytes(&name.to_string_lossy()).max(".partial".len())
}
/// Digits a snapshot number may gain past `_000000` (a million snapshots
/// and more), besides the writer's suffix.
const SNAPSHOT_DIGITS: usize = 2;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    File,
    Folder,
}

/// One path an output writes, relative to the output folder.
#[derive(Debug, Clone)]
struct Claim {
    path: PathBuf,
    kind: Kind,
    /// Bytes the writer may append to the last component.
    suffix: usize,
    /// The scene key that asks for it.
    key: String,
}

/// The paths of a plan's outputs, checkpoints and lock file.
fn claims(plan: &Plan) -> Vec<Claim> {
    let mut out = Vec::new();
    let mut file = |path: &str, suffix: usize, key: String| {
        out.push(Claim {
            path: PathBuf::from(path),
            kind: Kind::File,
            suffix,
            key,
        })
    };
    file(LOCK_FILE, 0, "the output folder's lock file".into());
    file(
        MANIFEST_FILE,
        file_suffix(MANIFEST_FILE),
        MANIFEST_KEY.into(),
    );
    for (i, c) in plan.outputs.csv.iter().enumerate() {
        file(
            &c.file,
            file_suffix(&c.file),
            format!("output.csv[{i}].file"),
        );
        if let Some(p) = &c.plot {
            file(p, file_suffix(p), format!("output.csv[{i}].plot"));
        }
    }
    for (i, v) in plan.outputs.vtk.iter().enumerate() {
        let key = format!("output.vtk[{i}]");
        let pvd = format!("{}.pvd", v.name);
        file(&pvd, file_suffix(&pvd), format!("{key}.name"));
        let vti = format!("{}_000000.vti", v.name);
        file(
            &vti,
            SNAPSHOT_DIGITS + file_suffix(&vti),
            format!("{key}.name"),
        );
        for (what, p) in [("png", &v.png), ("gif", &v.gif)] {
            if let Some(p) = p {
                file(p, file_suffix(p), format!("{key}.{what}"));
            }
        }
    }
    for f in plan.outputs.snapshots.files() {
        file(&f, file_suffix(&f), "output.snapshots".into());
    }
    for (i, p) in plan.outputs.profiles.iter().enumerate() {
        file(
            &p.file,
            file_suffix(&p.file),
            format!("output.profile[{i}].file"),
        );
        if let Some(x) = &p.plot {
            file(x, file_suffix(x), format!("output.profile[{i}].plot"));
        }
    }
    if let Some(c) = &plan.checkpoint {
        let key = if c.dir == DEFAULT_CHECKPOINT_DIR {
            format!("checkpoint (folder '{DEFAULT_CHECKPOINT_DIR}')")
        } else {
            "checkpoint.dir".into()
        };
        // Its files, named by time (20 digits); the folder follows below.
        let first = Path::new(&c.dir).join(format!("checkpoint_{:020}.ckpt", 0));
        let first = first.to_string_lossy();
        file(&first, file_suffix(&first), key);
    }
    // Every parent of a claimed path is a folder.
    let parents: Vec<Claim> = out
        .iter()
        .flat_map(|c| {
            c.path
                .ancestors()
                .skip(1)
                .filter(|a| !a.as_os_str().is_empty())
                .map(|a| Claim {
                    path: a.to_path_buf(),
                    kind: Kind::Folder,
                    suffix: 0,
                    key: c.key.clone(),
                })
                .collect::<Vec<_>>()
        })
        .collect();
    out.extend(parents);
    out
}

/// The problems of a plan's output paths below `out_dir` (the folder the
/// run writes); `(key, message)` each, in a stable order. `on_disk`: also
/// report what already exists in the way.
pub fn problems(plan: &Plan, out_dir: &Path, on_disk: bool) -> Vec<(String, String)> {
    let claims = claims(plan);
    let mut found = Vec::new();
    // A name claimed as a file and as a folder.
    let mut kinds: BTreeMap<&Path, (&Claim, Option<&Claim>)> = BTreeMap::new();
    for c in &claims {
        let e = kinds.entry(&c.path).or_insert((c, None));
        if e.0.kind != c.kind && e.1.is_none() {
            e.1 = Some(c);
        }
    }
    // An output named as the manifest.
    for c in &claims {
        if c.path == Path::new(MANIFEST_FILE) && c.key != MANIFEST_KEY {
            found.push((
                c.key.clone(),
                format!("'{MANIFEST_FILE}' is the name of the run manifest: choose another"),
            ));
        }
    }
    for (path, (a, b)) in &kinds {
        if let Some(b) = b {
            let (file, folder) = if a.kind == Kind::File { (a, b) } else { (b, a) };
            found.push((
                file.key.clone(),
                format!(
                    "'{}' is written as a file here, but {} needs a folder of that name",
                    path.display(),
                    folder.key
                ),
            ));
        }
    }
    let base = if out_dir.is_absolute() {
        out_dir.to_path_buf()
    } else {
        std::env::current_dir().unwrap_or_default().join(out_dir)
    };
    let mut seen_long = std::collections::BTreeSet::new();
    for c in &claims {
        let suffix = c.suffix;
        for (k, comp) in c.path.components().enumerate() {
            let last = k + 1 == c.path.components().count();
            let len = comp.as_os_str().len() + if last { c.suffix } else { 0 };
            if len > NAME_MAX && seen_long.insert((c.key.clone(), k)) {
                found.push((
                    c.key.clone(),
                    format!(
                        "'{}' is {} bytes long{}: a file name may have at most {NAME_MAX}",
                        comp.as_os_str().to_string_lossy(),
                        comp.as_os_str().len(),
                        if last && c.suffix > 0 {
                            format!(" (with the {} bytes the writer appends)", c.suffix)
                        } else {
                            String::new()
                        }
                    ),
                ));
            }
        }
        let full = base.join(&c.path);
        let len = full.as_os_str().len() + suffix;
        if len > PATH_MAX && seen_long.insert((c.key.clone(), usize::MAX)) {
            found.push((
                c.key.clone(),
                format!(
                    "the path {} would be {len} bytes long: paths may have at most {PATH_MAX}",
                    full.display()
                ),
            ));
        }
    }
    if on_disk {
        // Something already in the way: a file where a folder is needed,
        // a folder where a file is written.
        for c in &claims {
            let full = out_dir.join(&c.path);
            let Ok(meta) = std::fs::symlink_metadata(&full) else {
                continue;
            };
            let wrong = match c.kind {
                Kind::File => meta.is_dir(),
                Kind::Folder => !meta.is_dir() && !full.is_dir(),
            };
            if wrong {
                found.push((
                    c.key.clone(),
                    format!(
                        "{} exists and is {}, but this run writes a {} there",
                        full.display(),
                        if meta.is_dir() {
                            "a folder"
                        } else {
                            "not a folder"
                        },
                        if c.kind == Kind::File {
                            "file"
                        } else {
                            "folder"
                        }
                    ),
                ));
            }
        }
    }
    found.sort();
    found.dedup();
    found
}
