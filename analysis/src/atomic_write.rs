//! Writing output files atomically: to a temporary file in the same folder, then a rename,
//! so a reader never sees a half-written file.

use crate::error::AnalysisError;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The temporary path used while `path` is written: `.<name>.tmp-<pid><.ext>` in the
/// same folder (the extension is kept so that format-by-extension writers still work).
pub fn temporary_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let ext = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp-{}{ext}", std::process::id()))
}

/// Calls `write` on a temporary path beside `path` and renames the result onto `path`;
/// the temporary file is removed if `write` fails.
pub fn write_via_temporary<E>(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), E>,
) -> Result<(), E>
where
    E: From<AnalysisError>,
{
    let tmp = temporary_path(path);
    if let Err(e) = write(&tmp) {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    std::fs::rename(&tmp, path).map_err(|source| {
        let _ = std::fs::remove_file(&tmp);
        E::from(AnalysisError::Io {
            path: path.to_path_buf(),
            source,
        })
    })
}

/// Writes `bytes` to `path` atomically (temporary file, flush and sync, rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), AnalysisError> {
    write_via_temporary(path, |tmp| {
        let io = |source| AnalysisError::Io {
            path: tmp.to_path_buf(),
            source,
        };
        let mut f = std::fs::File::create(tmp).map_err(io)?;
        f.write_all(bytes).map_err(io)?;
        f.sync_all().map_err(io)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_and_replaces_without_leftovers() {
        let dir = std::env::temp_dir().join(format!("tribo-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("a.csv");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        let failed: Result<(), AnalysisError> = write_via_temporary(&dir.join("b.png"), |_| {
            Err(AnalysisError::BadFitInput("x".into()))
        });
        assert!(failed.is_err());
        let names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
        assert!(temporary_path(&p).to_string_lossy().ends_with(".csv"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
