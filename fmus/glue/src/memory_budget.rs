//! The memory budget: how much memory this process can still get, and the
//! refusal of a size whose estimated need exceeds it.
//!
//! Every size a user can give (a scene's structural parameters, an FMU's
//! `fmi3SetUInt64`, the demo's grid) goes through [`check`] before anything
//! of that size is allocated. Fallible allocation alone is not enough: with
//! memory overcommit (the Linux default) a huge `Vec` is granted and the
//! process is killed later, when the pages are touched. So the need is
//! estimated and compared with the smallest of
//!
//! - `MemAvailable` of /proc/meminfo (what the machine can give without swapping),
//! - the address-space limit (`RLIMIT_AS`, `ulimit -v`) less the process's
//!   current virtual size (/proc/self/limits, /proc/self/status),
//! - the cgroup v2 memory limit less the usage, for the process's cgroup and
//!   each one above it (/proc/self/cgroup, /sys/fs/cgroup).
//!
//! Where none of these can be read (not Linux), nothing is refused up front
//! and [`zeroed`] still turns a failed allocation into an error.

use crate::error::UnitError;
use crate::unit::UnitInfo;
use crate::variable::{ValueRef, VarType};
use std::path::{Path, PathBuf};

/// A unit's working memory relative to its declared Float64 arrays, for a
/// unit that gives no estimate of its own ([`crate::CoSimUnit::memory_need`]):
/// its inputs, outputs and the same again four times over for internal state
/// and solver work arrays.
pub const DEFAULT_WORKING_SET_FACTOR: u64 = 5;

/// What this process can still get, and what limits it.
#[derive(Debug, Clone, PartialEq)]
pub struct Available {
    /// Bytes.
    pub bytes: u64,
    /// Which limit gives `bytes` (e.g. "MemAvailable of /proc/meminfo").
    pub limited_by: String,
}

fn read(path: impl AsRef<Path>) -> Option<String> {
    std::fs::read_to_string(path).ok()
}

/// The value of a `Key:   N kB` line of a /proc file, in bytes.
fn kb_field(text: &str, key: &str) -> Option<u64> {
    let line = text.lines().find(|l| l.starts_with(key))?;
    let n: u64 = line[key.len()..]
        .trim_start_matches(':')
        .split_whitespace()
        .next()?
        .parse()
        .ok()?;
    Some(n.saturating_mul(1024))
}

/// The soft address-space limit of /proc/self/limits (None: unlimited).
fn address_space_limit(limits: &str) -> Option<u64> {
    let line = limits
        .lines()
        .find(|l| l.starts_with("Max address space"))?;
    line["Max address space".len()..]
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

/// The tightest cgroup v2 limit (limit less usage) of the process's cgroup
/// and its ancestors.
fn cgroup_room() -> Option<u64> {
    let cgroup = read("/proc/self/cgroup")?;
    let rel = cgroup.lines().find_map(|l| l.strip_prefix("0::"))?;
    let mut dir = PathBuf::from("/sys/fs/cgroup").join(rel.trim_start_matches('/'));
    let mut room: Option<u64> = None;
    loop {
        let max = read(dir.join("memory.max")).and_then(|s| s.trim().parse::<u64>().ok());
        let current = read(dir.join("memory.current")).and_then(|s| s.trim().parse::<u64>().ok());
        if let (Some(max), Some(current)) = (max, current) {
            let r = max.saturating_sub(current);
            room = Some(room.map_or(r, |x| x.min(r)));
        }
        if dir == Path::new("/sys/fs/cgroup") || !dir.pop() {
            break;
        }
    }
    room
}

/// What this process can still get (None where nothing can be read).
pub fn available() -> Option<Available> {
    let mut best: Option<Available> = None;
    let mut offer = |bytes: u64, limited_by: String| {
        if best.as_ref().is_none_or(|b| bytes < b.bytes) {
            best = Some(Available { bytes, limited_by });
        }
    };
    if let Some(m) = read("/proc/meminfo").and_then(|t| kb_field(&t, "MemAvailable")) {
        offer(m, "MemAvailable of /proc/meminfo".into());
    }
    if let Some(limit) = read("/proc/self/limits").and_then(|t| address_space_limit(&t)) {
        let used = read("/proc/self/status")
            .and_then(|t| kb_field(&t, "VmSize"))
            .unwrap_or(0);
        offer(
            limit.saturating_sub(used),
            format!(
                "the address-space limit (ulimit -v) of {} less the {} already mapped",
                bytes_text(limit),
                bytes_text(used)
            ),
        );
    }
    if let Some(r) = cgroup_room() {
        offer(r, "the cgroup memory limit less its usage".into());
    }
    best
}

/// A byte count for messages: "3.2 GiB", "512 MiB", "900 kiB".
pub fn bytes_text(bytes: u64) -> String {
    const UNITS: [&str; 5] = ["bytes", "kiB", "MiB", "GiB", "TiB"];
    let mut v = bytes as f64;
    let mut u = 0;
    while v >= 1024.0 && u + 1 < UNITS.len() {
        v /= 1024.0;
        u += 1;
    }
    if u == 0 {
        format!("{bytes} bytes")
    } else {
        format!("{v:.1} {}", UNITS[u])
    }
}

/// Refuses `need` bytes for `what` when they exceed `available`.
pub fn check_against(what: &str, need: u64, available: Option<&Available>) -> Result<(), String> {
    match available {
        Some(a) if need > a.bytes => Err(format!(
            "{what} needs about {} of memory, more than the {} this process can get ({})",
            bytes_text(need),
            bytes_text(a.bytes),
            a.limited_by
        )),
        _ => Ok(()),
    }
}

/// Refuses `need` bytes for `what` when they exceed what this process can
/// get now ([`available`]).
pub fn check(what: &str, need: u64) -> Result<(), String> {
    check_against(what, need, available().as_ref())
}

/// `n` zeros, allocated fallibly: a failed allocation is an error naming
/// `what` and the size, not an abort.
pub fn zeroed(what: &str, n: usize) -> Result<Vec<f64>, String> {
    let mut v = Vec::new();
    v.try_reserve_exact(n).map_err(|_| {
        format!(
            "{what}: cannot allocate {} ({n} values)",
            bytes_text((n as u64).saturating_mul(8))
        )
    })?;
    v.resize(n, 0.0);
    Ok(v)
}

/// Replaces each of a unit's `arrays` (name, array) by `n` zeros, fallibly:
/// all the old arrays are freed first (so a resize never holds both), and a
/// failed allocation is an invalid value naming every array and the size.
pub fn rezero(arrays: &mut [(&str, &mut Vec<f64>)], n: usize) -> Result<(), UnitError> {
    let names: Vec<&str> = arrays.iter().map(|(name, _)| *name).collect();
    for (_, a) in arrays.iter_mut() {
        **a = Vec::new();
    }
    for (name, a) in arrays.iter_mut() {
        **a = zeroed(name, n).map_err(|m| crate::checks::invalid(&names.join(", "), m))?;
    }
    Ok(())
}

/// Bytes of a unit's declared Float64 arrays and scalars, with the
/// structural parameters' values from `size` (saturating: a size that
/// overflows gives `u64::MAX`, which no budget holds).
pub fn declared_bytes(info: &UnitInfo, size: &dyn Fn(ValueRef) -> Option<u64>) -> u64 {
    info.variables
        .iter()
        .filter(|v| v.ty == VarType::Float64)
        .map(|v| {
            v.len_with(size)
                .map_or(u64::MAX, |n| (n as u64).saturating_mul(8))
        })
        .fold(0u64, u64::saturating_add)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn proc_fields_parse() {
        let meminfo = "MemTotal:       24000000 kB\nMemAvailable:    2000000 kB\n";
        assert_eq!(kb_field(meminfo, "MemAvailable"), Some(2_048_000_000));
        let limits = "Limit                     Soft Limit           Hard Limit           Units\nMax address space         3072000000           unlimited            bytes\n";
        assert_eq!(address_space_limit(limits), Some(3_072_000_000));
        let unlimited =
            "Max address space         unlimited            unlimited            bytes\n";
        assert_eq!(address_space_limit(unlimited), None);
    }

    #[test]
    fn a_need_above_the_budget_is_refused_with_both_sizes() {
        let a = Available {
            bytes: 3 << 30,
            limited_by: "a test limit".into(),
        };
        assert!(check_against("x", 2 << 30, Some(&a)).is_ok());
        let e = check_against("'nx' = 4096", 20 << 30, Some(&a)).unwrap_err();
        assert!(
            e.contains("'nx' = 4096 needs about 20.0 GiB of memory, more than the 3.0 GiB this process can get (a test limit)"),
            "{e}"
        );
        // Nothing known: nothing refused up front.
        assert!(check_against("x", u64::MAX, None).is_ok());
    }

    #[test]
    fn this_process_has_a_budget_on_linux() {
        if cfg!(target_os = "linux") {
            let a = available().expect("/proc/meminfo is readable");
            assert!(a.bytes > 0, "{a:?}");
        }
    }

    #[test]
    fn a_failed_allocation_is_an_error() {
        let e = zeroed("alpha_s", usize::MAX / 8).unwrap_err();
        assert!(e.starts_with("alpha_s: cannot allocate"), "{e}");
        assert_eq!(zeroed("x", 3).unwrap(), vec![0.0; 3]);
    }

    #[test]
    fn rezero_resizes_every_array_or_names_them_all() {
        let (mut a, mut b) = (vec![1.0; 2], vec![2.0; 5]);
        rezero(&mut [("a", &mut a), ("b", &mut b)], 3).unwrap();
        assert_eq!((a.as_slice(), b.as_slice()), (&[0.0; 3][..], &[0.0; 3][..]));
        let e = rezero(&mut [("a", &mut a), ("b", &mut b)], usize::MAX / 8).unwrap_err();
        match e {
            UnitError::InvalidValue { name, reason } => {
                assert_eq!(name, "a, b");
                assert!(reason.starts_with("a: cannot allocate"), "{reason}");
            }
            other => panic!("{other:?}"),
        }
    }
}
