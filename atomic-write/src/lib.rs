//! Writing a file so that no reader, and no crash, ever leaves or sees it
//! half-written: the bytes go to a temporary file in the same folder, which
//! is flushed, synced and renamed onto the target (`tempfile`'s
//! `persist`, atomic on POSIX file systems). On any error, or when a
//! writer is dropped without [`AtomicFile::commit`], the temporary file is
//! removed and the target is untouched.
//!
//! The one atomic writer of the workspace (orchestrator observers and
//! checkpoints, the CLI, the lab analysis, viz, xtask). Temporary names are
//! `.<name>.tmp-<pid>.<random><.ext>`: the pid lets a later run's stale-temp
//! sweep (orchestrator/src/observer/stale_temp.rs) remove the leftovers of
//! a process killed by SIGKILL, and the target's extension is kept because
//! some writers (plotters) pick the format from it.

#[cfg(feature = "csv")]
pub mod csv_file;

use std::fmt;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use tempfile::{Builder, NamedTempFile, TempPath};

/// An atomic write that failed: the target (or temporary) path and the cause.
#[derive(Debug)]
pub struct AtomicError {
    /// The file being written.
    pub path: PathBuf,
    pub source: std::io::Error,
}

impl fmt::Display for AtomicError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path.display(), self.source)
    }
}

impl std::error::Error for AtomicError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&self.source)
    }
}

/// Random characters in a temporary name.
const RANDOM_CHARS: usize = 6;
/// Digits of the largest pid (Linux's pid_max is at most 4194304).
const PID_DIGITS: usize = 7;

/// The most bytes a temporary name adds to the target's `file_name`
/// (`.`, `.tmp-<pid>.<random>` and the extension again), for checks that a
/// name still fits the file system's limit while it is written.
pub fn added_bytes(file_name: &str) -> usize {
    let ext = Path::new(file_name).extension().map_or(0, |e| 1 + e.len());
    1 + ".tmp-".len() + PID_DIGITS + 1 + RANDOM_CHARS + ext
}

fn fail(path: &Path) -> impl FnOnce(std::io::Error) -> AtomicError + '_ {
    move |source| AtomicError {
        path: path.to_path_buf(),
        source,
    }
}

/// A new temporary file beside `path` (its folder created first if
/// `make_folder`), named as the module doc says, with the permissions
/// `File::create` gives.
fn temporary(path: &Path, make_folder: bool) -> Result<NamedTempFile, AtomicError> {
    let name = path.file_name().ok_or_else(|| AtomicError {
        path: path.to_path_buf(),
        source: std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "the path has no file name",
        ),
    })?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if make_folder {
        std::fs::create_dir_all(dir).map_err(fail(dir))?;
    }
    let prefix = format!(".{}.tmp-{}.", name.to_string_lossy(), std::process::id());
    let suffix = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    let mut b = Builder::new();
    b.prefix(&prefix).suffix(&suffix).rand_bytes(RANDOM_CHARS);
    #[cfg(unix)]
    {
        // 0o666 less the umask, as File::create (tempfile's default is 0o600).
        use std::os::unix::fs::PermissionsExt;
        b.permissions(std::fs::Permissions::from_mode(0o666));
    }
    b.tempfile_in(dir).map_err(fail(path))
}

/// Writes `bytes` to `path` atomically (creating its folder if missing).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), AtomicError> {
    let mut f = AtomicFile::create(path)?;
    f.write_all(bytes).map_err(fail(path))?;
    f.commit()
}

/// Calls `write` with a temporary path beside `path` (for writers that
/// want a path, not a stream: image encoders, zip) and renames the result
/// onto `path`; the temporary file is removed if `write` or the rename
/// fails. `write` may replace the (empty) file at the path it is given.
/// The folder must exist (a plot into a missing folder is an error).
pub fn write_via_temporary<E>(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), E>,
) -> Result<(), E>
where
    E: From<AtomicError>,
{
    let tmp: TempPath = temporary(path, false)?.into_temp_path();
    write(&tmp)?;
    tmp.persist(path).map_err(|e| AtomicError {
        path: path.to_path_buf(),
        source: e.error,
    })?;
    Ok(())
}

/// A file streamed (buffered) to a temporary path beside its target and
/// renamed onto it by [`AtomicFile::commit`], so a large output need not be
/// held in memory. Dropped without a commit, it removes the temporary file.
pub struct AtomicFile {
    path: PathBuf,
    out: BufWriter<NamedTempFile>,
}

impl AtomicFile {
    /// Creates the temporary file for `path` (and `path`'s folder).
    pub fn create(path: &Path) -> Result<Self, AtomicError> {
        Ok(Self {
            path: path.to_path_buf(),
            out: BufWriter::new(temporary(path, true)?),
        })
    }

    /// The target path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Flushes, syncs and renames the file onto its target.
    pub fn commit(self) -> Result<(), AtomicError> {
        let path = self.path;
        let tmp = self
            .out
            .into_inner()
            .map_err(|e| fail(&path)(e.into_error()))?;
        tmp.as_file().sync_all().map_err(fail(&path))?;
        let _: File = tmp.persist(&path).map_err(|e| fail(&path)(e.error))?;
        Ok(())
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.out.write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.out.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn writes_replaces_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("sub").join("a.csv");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        assert_eq!(names(&dir.path().join("sub")), ["a.csv"]);
    }

    #[test]
    fn a_failed_or_dropped_write_leaves_the_target_untouched() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("b.png");
        write_atomic(&p, b"old").unwrap();
        let r: Result<(), AtomicError> = write_via_temporary(&p, |tmp| {
            std::fs::write(tmp, b"half").map_err(fail(tmp))?;
            Err(fail(tmp)(std::io::Error::other("encoder failed")))
        });
        assert_eq!(r.unwrap_err().source.to_string(), "encoder failed");
        let mut f = AtomicFile::create(&p).unwrap();
        f.write_all(b"partial").unwrap();
        drop(f);
        assert_eq!(std::fs::read(&p).unwrap(), b"old");
        assert_eq!(names(dir.path()), ["b.png"]);
    }

    #[test]
    fn temporary_names_carry_the_pid_and_the_extension() {
        let dir = tempfile::tempdir().unwrap();
        let mut seen = String::new();
        write_via_temporary(&dir.path().join("phi.png"), |tmp| {
            seen = tmp.file_name().unwrap().to_string_lossy().into_owned();
            std::fs::write(tmp, b"x").map_err(fail(tmp))
        })
        .unwrap();
        let prefix = format!(".phi.png.tmp-{}.", std::process::id());
        assert!(
            seen.starts_with(&prefix) && seen.ends_with(".png"),
            "{seen}"
        );
        let pid_len = std::process::id().to_string().len();
        assert_eq!(
            seen.len() + PID_DIGITS - pid_len,
            7 + added_bytes("phi.png")
        );
        assert_eq!(added_bytes("s"), 20);
        let f = AtomicFile::create(&dir.path().join("s")).unwrap();
        assert!(f.path().ends_with("s"));
    }

    #[cfg(unix)]
    #[test]
    fn committed_files_get_the_permissions_of_file_create() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a"), dir.path().join("b"));
        std::fs::write(&a, b"x").unwrap();
        write_atomic(&b, b"x").unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&a), mode(&b));
    }

    #[test]
    fn only_the_streamed_writers_make_the_folder() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("missing").join("p.png");
        let r: Result<(), AtomicError> = write_via_temporary(&p, |_| Ok(()));
        assert_eq!(r.unwrap_err().source.kind(), std::io::ErrorKind::NotFound);
        assert!(!dir.path().join("missing").exists());
        write_atomic(&p, b"x").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"x");
    }

    #[test]
    fn a_path_without_a_file_name_is_an_error() {
        let e = write_atomic(Path::new("/"), b"x").unwrap_err();
        assert_eq!(e.source.kind(), std::io::ErrorKind::InvalidInput);
    }
}
