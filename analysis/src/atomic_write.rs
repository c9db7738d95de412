//! Writing output files atomically: to a temporary file in the same folder, then a rename,
//! so a reader never sees a half-written file.

use crate::error::AnalysisError;
use std::fs::File;
use std::io::{BufWriter, Write};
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
    let mut f = AtomicFile::create(path)?;
    f.write(bytes)?;
    f.commit()
}

/// A file streamed to a temporary path beside `path` (buffered) and renamed onto `path`
/// by [`AtomicFile::commit`], so a large output need not be held in memory. Dropped
/// without a commit (an error on the way), it removes the temporary file.
pub struct AtomicFile {
    path: PathBuf,
    tmp: PathBuf,
    out: Option<BufWriter<File>>,
    committed: bool,
}

impl AtomicFile {
    /// Creates the temporary file for `path`.
    pub fn create(path: &Path) -> Result<Self, AnalysisError> {
        let tmp = temporary_path(path);
        let f = File::create(&tmp).map_err(|source| AnalysisError::Io {
            path: tmp.clone(),
            source,
        })?;
        Ok(Self {
            path: path.to_path_buf(),
            tmp,
            out: Some(BufWriter::new(f)),
            committed: false,
        })
    }

    fn io(&self, source: std::io::Error) -> AnalysisError {
        AnalysisError::Io {
            path: self.tmp.clone(),
            source,
        }
    }

    /// Appends `bytes`.
    pub fn write(&mut self, bytes: &[u8]) -> Result<(), AnalysisError> {
        match self.out.as_mut() {
            Some(w) => w.write_all(bytes).map_err(|e| self.io(e)),
            None => Err(self.io(std::io::Error::other("already committed"))),
        }
    }

    /// Flushes, syncs and renames the file onto its path.
    pub fn commit(mut self) -> Result<(), AnalysisError> {
        let Some(w) = self.out.take() else {
            return Err(self.io(std::io::Error::other("already committed")));
        };
        let f = w.into_inner().map_err(|e| self.io(e.into_error()))?;
        f.sync_all().map_err(|e| self.io(e))?;
        drop(f);
        std::fs::rename(&self.tmp, &self.path).map_err(|source| AnalysisError::Io {
            path: self.path.clone(),
            source,
        })?;
        self.committed = true;
        Ok(())
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        // Not committed (or the rename failed): leave no temporary behind.
        self.out.take();
        if !self.committed {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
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
        // Streamed: nothing at the path before the commit, no temporary after a drop.
        let mut f = AtomicFile::create(&dir.join("c.csv")).unwrap();
        f.write(b"x,y\n").unwrap();
        assert!(!dir.join("c.csv").exists());
        f.commit().unwrap();
        assert_eq!(std::fs::read(dir.join("c.csv")).unwrap(), b"x,y\n");
        let mut g = AtomicFile::create(&dir.join("d.csv")).unwrap();
        g.write(b"partial").unwrap();
        drop(g);
        std::fs::remove_file(dir.join("c.csv")).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
