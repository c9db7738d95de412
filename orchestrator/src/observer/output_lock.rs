//! Owning the output folder for the length of a run: an exclusive OS lock
//! (`flock` on Unix, `LockFileEx` on Windows, through `fs4`) on
//! `<out>/.tribobed.lock`. A second run into the same folder is refused before
//! it writes anything, with the process id of the run that holds it; the lock
//! goes with the process (an interrupted or killed run leaves no stale lock,
//! only the empty file).

use crate::error::RunError;
use fs4::FileExt;
use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

/// The lock file's name inside the output folder.
pub const LOCK_FILE: &str = ".tribobed.lock";

/// An output folder held by this process; released when dropped.
#[derive(Debug)]
pub struct OutputLock {
    file: File,
    path: PathBuf,
}

impl OutputLock {
    /// Takes the folder `dir` (which must exist), or says which process holds it.
    pub fn acquire(dir: &Path) -> Result<Self, RunError> {
        let path = dir.join(LOCK_FILE);
        // Not truncated on open: the holder's pid must stay readable.
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(|e| RunError::io(&path, e))?;
        match FileExt::try_lock(&file) {
            Ok(()) => {}
            Err(fs4::TryLockError::WouldBlock) => {
                let mut text = String::new();
                let _ = file.read_to_string(&mut text);
                return Err(RunError::OutputInUse {
                    dir: dir.to_path_buf(),
                    pid: text.trim().parse().ok(),
                });
            }
            Err(fs4::TryLockError::Error(e)) => {
                return Err(RunError::io(
                    &path,
                    format!("cannot lock the output folder: {e}"),
                ))
            }
        }
        let pid = std::process::id();
        file.set_len(0)
            .and_then(|()| file.seek(SeekFrom::Start(0)).map(|_| ()))
            .and_then(|()| writeln!(file, "{pid}"))
            .and_then(|()| file.flush())
            .map_err(|e| RunError::io(&path, e))?;
        Ok(Self { file, path })
    }

    /// The lock file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for OutputLock {
    fn drop(&mut self) {
        // Empty the pid (the file stays: removing it would let two later runs
        // lock two different files of the same name), then unlock.
        let _ = self.file.set_len(0);
        let _ = FileExt::unlock(&self.file);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_held_folder_is_refused_with_the_holders_pid_and_freed_on_drop() {
        let dir = std::env::temp_dir().join(format!("tribobed-lock-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let held = OutputLock::acquire(&dir).unwrap();
        // flock locks belong to the open file: a second open in the same
        // process conflicts as a second process would.
        match OutputLock::acquire(&dir) {
            Err(RunError::OutputInUse { dir: d, pid }) => {
                assert_eq!(d, dir);
                assert_eq!(pid, Some(std::process::id()));
            }
            other => panic!("expected OutputInUse, got {other:?}"),
        }
        drop(held);
        assert_eq!(std::fs::read_to_string(dir.join(LOCK_FILE)).unwrap(), "");
        let again = OutputLock::acquire(&dir).unwrap();
        drop(again);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
