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
        match self.text(key) {
            None => default,
            Some(v) => v.parse().unwrap_or_else(|_| {
                eprintln!(
                    "{key}: cannot read '{v}' as a {}",
                    std::any::type_name::<T>()
                );
                std::process::exit(2)
            }),
        }
    }
}
