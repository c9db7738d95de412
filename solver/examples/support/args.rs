//! The command line of the solver's long-running programs (benches/cfd.rs,
//! examples/validate_scene_a.rs): `--flag` switches and `--key value`
//! settings. A value that does not parse ends the program with a message
//! naming the key (exit code 2), never a panic.

use std::str::FromStr;

/// The arguments after the program name (and cargo bench's `--bench`).
pub struct Args(Vec<String>);

impl Args {
    pub fn from_env() -> Self {
        Self(
            std::env::args()
                .skip(1)
                .filter(|a| a != "--bench")
                .collect(),
        )
    }

    /// True if `--flag` was given.
    pub fn flag(&self, flag: &str) -> bool {
        self.0.iter().any(|a| a == flag)
    }

    /// The text after `key`, if given.
    pub fn text(&self, key: &str) -> Option<String> {
        self.0
            .iter()
            .position(|a| a == key)
            .and_then(|i| self.0.get(i + 1))
            .cloned()
    }

    /// The value after `key` parsed as `T`, or `default` when not given.
    pub fn value<T: FromStr>(&self, key: &str, default: T) -> T {
        self.optional(key).unwrap_or(default)
    }

    /// The value after `key` parsed as `T`, or None when not given.
    pub fn optional<T: FromStr>(&self, key: &str) -> Option<T> {
        self.text(key).map(|v| {
            v.parse().unwrap_or_else(|_| {
                eprintln!(
                    "{key}: cannot read '{v}' as a {}",
                    std::any::type_name::<T>()
                );
                std::process::exit(2)
            })
        })
    }
}

impl Args {
    /// The comma-separated list after `key` (or `default`), empty items
    /// dropped.
    pub fn list(&self, key: &str, default: &str) -> Vec<String> {
        self.text(key)
            .unwrap_or_else(|| default.into())
            .split(',')
            .map(|s| s.trim().to_string())
            .filter(|s| !s.is_empty())
            .collect()
    }

    /// The comma-separated meshes `NXxNZ` after `key` (or `default`); a mesh
    /// that does not parse, or has fewer than 4 cells a side, ends the
    /// program naming the key.
    pub fn meshes(&self, key: &str, default: &str) -> Vec<(usize, usize)> {
        self.list(key, default)
            .iter()
            .map(|m| {
                parse_mesh(m)
                    .unwrap_or_else(|| fail(&format!("{key}: '{m}' is not NXxNZ with NX, NZ >= 4")))
            })
            .collect()
    }
}

/// `NXxNZ` as `(nx, nz)`, both at least 4.
pub fn parse_mesh(mesh: &str) -> Option<(usize, usize)> {
    let (a, b) = mesh.split_once('x')?;
    let (nx, nz) = (a.trim().parse().ok()?, b.trim().parse().ok()?);
    (nx >= 4 && nz >= 4).then_some((nx, nz))
}

/// Ends the program with `message` (exit code 2): a bad argument, never a
/// panic.
pub fn fail(message: &str) -> ! {
    eprintln!("{message}");
    std::process::exit(2)
}
