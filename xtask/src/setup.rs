//! Fresh-machine set-up: libclang for bindgen (the `fmi-sys` build script).
//!
//! xtask itself builds without fmi-sys, so it can prepare what the rest of the
//! workspace needs before it runs cargo. The order:
//!
//! 1. `LIBCLANG_PATH` when it is set (the user chose);
//! 2. the system's libclang, found where clang-sys looks (llvm-config, the
//!    library path variables, /usr/lib*, /usr/local/...);
//! 3. otherwise the `libclang` wheel from PyPI, installed without root into a
//!    venv under `<root>/target/libclang/venv`.
//!
//! In case 3 `<root>/target/libclang` holds `lib/libclang.so` (a link to the
//! wheel's library), `bin/llvm-config` (a script that prints that prefix) and
//! `include` (a link to gcc's builtin-header folder: the wheel ships no
//! stddef.h and the like). `.cargo/config.toml` points `LLVM_CONFIG_PATH` at
//! the script, so clang-sys finds the library, and `C_INCLUDE_PATH` at the
//! headers, which libclang (and gcc, which drops its own folder as a
//! duplicate) reads: every cargo command, `cargo xtask` or plain `cargo build`,
//! gets both. These two variables, not `LIBCLANG_PATH` and
//! `BINDGEN_EXTRA_CLANG_ARGS`, because config.toml can only hold fixed paths
//! relative to the repository: clang-sys 1.9 searches nothing but
//! `LIBCLANG_PATH` when it is set (so a fixed one would hide a system
//! libclang before the first xtask run), and gcc's folder differs per machine.
//! Where target/libclang does not exist both are skipped silently.

use crate::util::{root, run_cmd};
use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The PyPI `libclang` wheel used when the system has none.
const WHEEL: &str = "libclang==18.1.1";
/// Its clang version, as the llvm-config script reports it.
const WHEEL_VERSION: &str = "18.1.1";

/// Where libclang came from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Source {
    /// The directory in `LIBCLANG_PATH`.
    Env,
    /// The system's (found where clang-sys searches).
    System,
    /// The project-local copy under target/libclang.
    Wheel,
}

/// The libclang the build will use.
#[derive(Debug, Clone)]
pub struct Libclang {
    pub source: Source,
    /// The shared library itself.
    pub library: PathBuf,
}

/// `<root>/target/libclang`: fixed below the workspace root (not below
/// CARGO_TARGET_DIR) because `.cargo/config.toml` names it relative to the root.
pub fn prefix() -> PathBuf {
    root().join("target/libclang")
}

/// The fake llvm-config that `.cargo/config.toml` points LLVM_CONFIG_PATH at.
fn llvm_config_script() -> PathBuf {
    prefix().join("bin/llvm-config")
}

/// Finds a libclang, installing the project-local one when there is none.
/// Called before every task that builds the FMI crates.
pub fn ensure_libclang() -> Result<Libclang> {
    if let Some(found) = find_libclang() {
        return Ok(found);
    }
    install_wheel()?;
    find_project_local().context("the project-local libclang was installed but is not complete")
}

/// The libclang that a build would use now, without installing anything.
pub fn find_libclang() -> Option<Libclang> {
    if let Some(dir) = std::env::var_os("LIBCLANG_PATH").filter(|d| !d.is_empty()) {
        let dir = PathBuf::from(dir);
        let library = if dir.is_file() {
            Some(dir)
        } else {
            libclang_in(&dir).into_iter().next()
        };
        return library.map(|library| Libclang {
            source: Source::Env,
            library,
        });
    }
    if let Some(library) = system_libclang() {
        return Some(Libclang {
            source: Source::System,
            library,
        });
    }
    find_project_local()
}

fn find_project_local() -> Option<Libclang> {
    let library = prefix().join("lib/libclang.so");
    let headers = prefix().join("include/stddef.h");
    (library.exists() && headers.exists() && llvm_config_script().exists()).then_some(Libclang {
        source: Source::Wheel,
        library,
    })
}

/// The files clang-sys accepts as libclang in a directory.
fn libclang_in(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut found: Vec<PathBuf> = entries
        .filter_map(|e| e.ok())
        .filter(|e| {
            let name = e.file_name();
            let name = name.to_string_lossy();
            let so = name.ends_with(".so") || name.contains(".so.");
            // clang-sys skips libclang-cpp (the C++ library) the same way.
            (name.starts_with("libclang.so") || name.starts_with("libclang-"))
                && so
                && !name.contains("-cpp.")
        })
        .map(|e| e.path())
        // An empty file (e.g. an empty bind mount hiding the library) is none.
        .filter(|p| std::fs::metadata(p).is_ok_and(|m| m.len() > 0))
        .collect();
    found.sort();
    found
}

/// The system's libclang, searched the way clang-sys 1.9 does (build/common.rs):
/// the real llvm-config's prefix, LD_LIBRARY_PATH, LIBRARY_PATH, then the
/// usual directories. The project-local prefix does not count.
fn system_libclang() -> Option<PathBuf> {
    let mut dirs: Vec<PathBuf> = Vec::new();
    if let Ok(out) = Command::new("llvm-config").arg("--prefix").output() {
        if out.status.success() {
            let p = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
            for sub in ["bin", "lib", "lib64"] {
                dirs.push(p.join(sub));
            }
        }
    }
    for var in ["LD_LIBRARY_PATH", "LIBRARY_PATH"] {
        if let Some(v) = std::env::var_os(var) {
            dirs.extend(std::env::split_paths(&v));
        }
    }
    for pattern in [
        "/usr/local/llvm*/lib*",
        "/usr/local/lib*/*/*",
        "/usr/local/lib*/*",
        "/usr/local/lib*",
        "/usr/lib*/*/*",
        "/usr/lib*/*",
        "/usr/lib*",
    ] {
        dirs.extend(expand(pattern));
    }
    let local = prefix();
    dirs.iter()
        .filter(|d| !d.starts_with(&local))
        .flat_map(|d| libclang_in(d))
        .next()
}

/// Expands a path pattern whose components may hold one `*` each.
fn expand(pattern: &str) -> Vec<PathBuf> {
    let mut paths = vec![PathBuf::from("/")];
    for part in pattern.split('/').filter(|p| !p.is_empty()) {
        let mut next = Vec::new();
        for base in &paths {
            match part.split_once('*') {
                None => next.push(base.join(part)),
                Some((head, tail)) => {
                    let Ok(entries) = std::fs::read_dir(base) else {
                        continue;
                    };
                    let mut matched: Vec<PathBuf> = entries
                        .filter_map(|e| e.ok())
                        .filter(|e| {
                            let n = e.file_name();
                            let n = n.to_string_lossy();
                            n.len() >= head.len() + tail.len()
                                && n.starts_with(head)
                                && n.ends_with(tail)
                        })
                        .map(|e| e.path())
                        .collect();
                    matched.sort();
                    next.extend(matched);
                }
            }
        }
        paths = next;
    }
    paths.into_iter().filter(|p| p.is_dir()).collect()
}

/// gcc's builtin-header directory (the one holding stddef.h).
pub fn gcc_include_dir() -> Result<PathBuf> {
    let out = Command::new("gcc")
        .arg("-print-file-name=include/stddef.h")
        .output()
        .context("gcc is needed (its builtin headers serve libclang): install gcc")?;
    let file = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    match file.parent() {
        Some(dir) if out.status.success() && file.is_absolute() && file.exists() => {
            Ok(dir.to_path_buf())
        }
        _ => bail!("gcc does not report its include/stddef.h: install gcc"),
    }
}

/// Checks that `python3 -m venv` works; the one line to act on otherwise.
pub fn check_python_venv() -> Result<()> {
    let ok = Command::new("python3")
        .args(["-c", "import venv, ensurepip"])
        .output()
        .map(|o| o.status.success());
    match ok {
        Ok(true) => Ok(()),
        Ok(false) => bail!(
            "python3 has no working venv module: install it (on Debian: apt-get install python3-venv)"
        ),
        Err(_) => bail!("python3 is needed: install Python 3 with venv (on Debian: apt-get install python3 python3-venv)"),
    }
}

/// Installs the wheel into target/libclang/venv and lays out the prefix.
fn install_wheel() -> Result<()> {
    check_python_venv()?;
    let include = gcc_include_dir()?;
    let prefix = prefix();
    let venv = prefix.join("venv");
    eprintln!(
        "xtask: no libclang on this machine; installing the PyPI {WHEEL} wheel into {}",
        venv.display()
    );
    if !venv.join("bin/python").exists() {
        run_cmd(Command::new("python3").args(["-m", "venv"]).arg(&venv))?;
    }
    run_cmd(Command::new(venv.join("bin/python")).args([
        "-m",
        "pip",
        "install",
        "--quiet",
        "--disable-pip-version-check",
        WHEEL,
    ]))
    .context("installing libclang from PyPI")?;
    let library = wheel_library(&venv)?;
    std::fs::create_dir_all(prefix.join("lib"))?;
    std::fs::create_dir_all(prefix.join("bin"))?;
    relink(&library, &prefix.join("lib/libclang.so"))?;
    relink(&include, &prefix.join("include"))?;
    let script = llvm_config_script();
    std::fs::write(
        &script,
        format!(
            "#!/bin/sh\n\
             # Written by cargo xtask (xtask/src/setup.rs): .cargo/config.toml points\n\
             # LLVM_CONFIG_PATH here so that clang-sys finds the project-local libclang.\n\
             prefix=\"$(cd \"$(dirname \"$0\")/..\" && pwd)\"\n\
             case \"$1\" in\n\
             --prefix) echo \"$prefix\" ;;\n\
             --libdir) echo \"$prefix/lib\" ;;\n\
             --bindir) echo \"$prefix/bin\" ;;\n\
             --version) echo \"{WHEEL_VERSION}\" ;;\n\
             *) exit 1 ;;\n\
             esac\n"
        ),
    )?;
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&script, std::fs::Permissions::from_mode(0o755))?;
    Ok(())
}

/// The wheel's libclang.so inside the venv.
fn wheel_library(venv: &Path) -> Result<PathBuf> {
    let lib = venv.join("lib");
    let entries = std::fs::read_dir(&lib).with_context(|| format!("reading {}", lib.display()))?;
    for e in entries.filter_map(|e| e.ok()) {
        let so = e.path().join("site-packages/clang/native/libclang.so");
        if so.exists() {
            return Ok(so);
        }
    }
    bail!(
        "the {WHEEL} wheel installed no clang/native/libclang.so under {}",
        lib.display()
    )
}

/// Makes `link` a symbolic link to `target`, replacing an old one.
fn relink(target: &Path, link: &Path) -> Result<()> {
    if link.symlink_metadata().is_ok() {
        std::fs::remove_file(link).with_context(|| format!("removing {}", link.display()))?;
    }
    std::os::unix::fs::symlink(target, link)
        .with_context(|| format!("linking {} -> {}", link.display(), target.display()))
}

/// `cargo xtask doctor`: what was found and where; installs nothing.
pub fn doctor() -> Result<()> {
    let line = |what: &str, value: String| println!("{what:<14} {value}");
    line("workspace", root().display().to_string());
    line(
        "target dir",
        crate::fmus::target_dir().display().to_string(),
    );
    for tool in ["cargo", "rustc"] {
        let v = Command::new(tool)
            .arg("--version")
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
        line(tool, v.unwrap_or_else(|| "NOT FOUND".into()));
    }
    line(
        "gcc include",
        match gcc_include_dir() {
            Ok(d) => d.display().to_string(),
            Err(e) => format!("NOT FOUND: {e}"),
        },
    );
    line(
        "python3 venv",
        match check_python_venv() {
            Ok(()) => "ok".into(),
            Err(e) => format!("MISSING: {e}"),
        },
    );
    let clang = match find_libclang() {
        Some(l) => {
            let how = match l.source {
                Source::Env => "from LIBCLANG_PATH",
                Source::System => "the system's",
                Source::Wheel => "project-local, PyPI wheel (found through LLVM_CONFIG_PATH and C_INCLUDE_PATH of .cargo/config.toml)",
            };
            format!("{} ({how})", l.library.display())
        }
        None => "none yet: `cargo xtask run` or `cargo xtask test` installs the PyPI wheel under target/libclang".into(),
    };
    line("libclang", clang);
    let fmpy = crate::fmus::target_dir().join("fmpy-venv/bin/python");
    line(
        "fmpy venv",
        if fmpy.exists() {
            fmpy.display().to_string()
        } else {
            "none yet: `cargo xtask test` creates it".into()
        },
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expands_star_patterns_to_existing_directories() {
        let dir = std::env::temp_dir().join(format!("xtask-expand-{}", std::process::id()));
        for sub in ["lib64/a", "lib/b", "other"] {
            std::fs::create_dir_all(dir.join(sub)).unwrap();
        }
        let got = expand(&format!("{}/lib*/*", dir.display()));
        assert_eq!(got, vec![dir.join("lib/b"), dir.join("lib64/a")]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn accepts_the_library_names_clang_sys_accepts() {
        let dir = std::env::temp_dir().join(format!("xtask-libclang-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for f in [
            "libclang.so.1",
            "libclang-14.so",
            "libclang-cpp.so.14",
            "libclangAST.a",
        ] {
            std::fs::write(dir.join(f), b"\x7fELF").unwrap();
        }
        std::fs::write(dir.join("libclang.so"), b"").unwrap(); // hidden: empty
        let names: Vec<String> = libclang_in(&dir)
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, vec!["libclang-14.so", "libclang.so.1"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
