//! Temporary files that interrupted writers left behind: the atomic
//! writer (crate `atomic_write`) names its files after their process
//! (`.<name>.tmp-<pid>.<random><.ext>`; older builds wrote `<name>.tmp<pid>`
//! and `.<name>.tmp-<pid><.ext>`, still recognised), so a run that holds its output folder
//! (the lock of [`super::output_lock`]) removes, before it writes, those
//! whose process no longer runs (killed by SIGKILL, or interrupted before
//! it could clean up). Files of a process that still runs are left alone.

use std::path::{Path, PathBuf};

/// Deepest folder level searched below the output folder.
const MAX_DEPTH: usize = 16;

/// The pid in a temporary file's name, if it is one: the digits after the
/// last `.tmp` or `.tmp-` (and before an extension).
fn temp_pid(name: &str) -> Option<u32> {
    let at = name.rfind(".tmp")?;
    let rest = name[at + 4..].trim_start_matches('-');
    let digits: String = rest.chars().take_while(|c| c.is_ascii_digit()).collect();
    let after = &rest[digits.len()..];
    if digits.is_empty() || !(after.is_empty() || after.starts_with('.')) {
        return None;
    }
    digits.parse().ok()
}

/// Whether process `pid` runs (None where that cannot be told: not Linux).
fn running(pid: u32) -> Option<bool> {
    let proc = Path::new("/proc");
    proc.join("self")
        .exists()
        .then(|| proc.join(pid.to_string()).exists())
}

/// Removes the temporary files of processes that no longer run below
/// `dir`; returns the paths removed.
pub fn sweep(dir: &Path) -> Vec<PathBuf> {
    let own = std::process::id();
    let mut removed = Vec::new();
    let mut stack = vec![(dir.to_path_buf(), 0usize)];
    while let Some((d, depth)) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            let Ok(ty) = e.file_type() else { continue };
            let path = e.path();
            if ty.is_dir() {
                if depth < MAX_DEPTH {
                    stack.push((path, depth + 1));
                }
                continue;
            }
            let name = e.file_name().to_string_lossy().into_owned();
            if let Some(pid) = temp_pid(&name) {
                if pid != own && running(pid) == Some(false) && std::fs::remove_file(&path).is_ok()
                {
                    removed.push(path);
                }
            }
        }
    }
    removed.sort();
    removed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temporary_names_give_their_pid() {
        assert_eq!(temp_pid("s.csv.tmp1234"), Some(1234));
        assert_eq!(temp_pid(".phi.csv.tmp-77.csv"), Some(77));
        assert_eq!(temp_pid(".s.csv.tmp-4242.aB3xYz.csv"), Some(4242));
        assert_eq!(temp_pid(".s.tmp-9.Zq81Rt"), Some(9));
        assert_eq!(temp_pid("s.csv"), None);
        assert_eq!(temp_pid("a.tmpl"), None);
        assert_eq!(temp_pid("x.tmp12abc"), None);
    }
}
