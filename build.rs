//! Embeds the git commit the binary was built from (TRIBOBED_GIT_COMMIT, for
//! the run manifest, src/cli/manifest.rs): `git rev-parse HEAD`, with
//! `-dirty` when tracked files differ from it, or "unknown" outside a git
//! checkout (a source tarball) or without git.

use std::path::Path;
use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn main() {
    let commit = match git(&["rev-parse", "HEAD"]) {
        Some(c) if !c.is_empty() => {
            // Modified tracked files (untracked ones do not make it dirty).
            let dirty = git(&["status", "--porcelain", "--untracked-files=no"])
                .is_some_and(|s| !s.is_empty());
            if dirty {
                format!("{c}-dirty")
            } else {
                c
            }
        }
        _ => "unknown".to_string(),
    };
    println!("cargo:rustc-env=TRIBOBED_GIT_COMMIT={commit}");
    // Again when HEAD moves, the index changes or a source changes (a
    // folder is scanned as a whole); the ignored build and run folders
    // (.gitignore: target/, targets/, out/) are left out, they change with
    // every build and run.
    for p in ["HEAD", "index"] {
        if let Some(f) = git(&["rev-parse", "--git-path", p]) {
            println!("cargo:rerun-if-changed={f}");
        }
    }
    if let Some(r) = git(&["symbolic-ref", "-q", "HEAD"]) {
        if let Some(f) = git(&["rev-parse", "--git-path", &r]) {
            println!("cargo:rerun-if-changed={f}");
        }
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    if let Ok(entries) = std::fs::read_dir(root) {
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            let ignored = ["target", "targets", "out"].contains(&name.as_str());
            if !ignored && !name.starts_with('.') {
                println!("cargo:rerun-if-changed={}", e.path().display());
            }
        }
    }
}
