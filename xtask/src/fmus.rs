//! `cargo xtask fmus`: build every FMU in release and zip it into
//! `<target>/fmus/<name>.fmu`; `fmpy_checks`: validate and simulate each one
//! with fmpy and compare with its committed regression reference
//! (`<crate>/tests/data/<id>_in.csv`, `<id>_ref.csv`, within the tolerance
//! its scenario states); `cargo xtask references`: rewrite those references
//! from a native run (fmu_glue::reference_csv).
//!
//! An FMU is: `modelDescription.xml` (printed by the crate's describe
//! binary from the unit's variable table), `binaries/x86_64-linux/<id>.so`
//! (the crate's cdylib example, the only place `export_fmu!` is invoked) and
//! `documentation/index.html` (same table). `decay` is the glue's reference
//! unit with an exact solution; it proves the FMI path independently of the
//! physics.

use crate::util::{cargo, root, run_cmd};
use anyhow::{bail, Context, Result};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// One FMU: model identifier (= .fmu and .so name), the cargo package, the
/// built library's file name and the describe program.
struct FmuSpec {
    id: &'static str,
    /// The crate's folder (its references are in `tests/data`).
    crate_dir: &'static str,
    package: &'static str,
    /// Path of the cdylib below `<target>/release`.
    library: &'static str,
    /// Path of the describe binary below `<target>/release`.
    describe: &'static str,
    /// Structural parameters at the unit's limits, for the fmpy check under
    /// a 3 GB address-space limit (tests/fmpy/check_limits.py); empty: none.
    limits: &'static [(&'static str, u64)],
}

const FMUS: &[FmuSpec] = &[
    FmuSpec {
        id: "decay",
        crate_dir: "fmus/glue",
        package: "fmu-glue",
        library: "examples/libdecay.so",
        describe: "examples/decay_describe",
        limits: &[],
    },
    FmuSpec {
        id: "electrostatics",
        crate_dir: "fmus/electrostatics",
        package: "fmu-electrostatics",
        library: "examples/libelectrostatics_fmu.so",
        describe: "describe-electrostatics",
        limits: &[("nx", 4096), ("nz", 4096), ("n_phases", 16)],
    },
    FmuSpec {
        id: "tribocharging",
        crate_dir: "fmus/tribocharging",
        package: "fmu-tribocharging",
        library: "examples/libtribocharging_fmu.so",
        describe: "describe-tribocharging",
        limits: &[],
    },
    FmuSpec {
        id: "tribocharge_field",
        crate_dir: "fmus/tribocharge-field",
        package: "fmu-tribocharge-field",
        library: "examples/libtribocharge_field_fmu.so",
        describe: "describe-tribocharge-field",
        limits: &[("nx", 4096), ("nz", 4096), ("n_phases", 16)],
    },
    FmuSpec {
        id: "cfd",
        crate_dir: "fmus/cfd",
        package: "fmu-cfd",
        library: "examples/libcfd_fmu.so",
        describe: "describe-cfd",
        limits: &[("nx", 4096), ("nz", 4096), ("n_phases", 3)],
    },
];

/// The cargo target directory (CARGO_TARGET_DIR, relative to the workspace
/// root if relative; default `<root>/target`).
pub fn target_dir() -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(d) if !d.is_empty() => {
            let d = PathBuf::from(d);
            if d.is_absolute() {
                d
            } else {
                root().join(d)
            }
        }
        _ => root().join("target"),
    }
}

fn describe(program: &Path, args: &[&str]) -> Result<String> {
    let out = Command::new(program)
        .args(args)
        .output()
        .with_context(|| format!("could not run {}", program.display()))?;
    if !out.status.success() {
        bail!(
            "{} {} failed: {}",
            program.display(),
            args.join(" "),
            String::from_utf8_lossy(&out.stderr)
        );
    }
    String::from_utf8(out.stdout).context("describe output is not UTF-8")
}

fn zip_fmu(path: &Path, xml: &str, library: &Path, id: &str, html: &str) -> Result<()> {
    use zip::write::SimpleFileOptions;
    let so = std::fs::read(library).with_context(|| format!("reading {}", library.display()))?;
    atomic_write::write_via_temporary(path, |tmp| -> Result<()> {
        let file =
            std::fs::File::create(tmp).with_context(|| format!("creating {}", tmp.display()))?;
        let mut zip = zip::ZipWriter::new(file);
        let opts =
            SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
        zip.start_file("modelDescription.xml", opts)?;
        zip.write_all(xml.as_bytes())?;
        zip.start_file(
            format!("binaries/x86_64-linux/{id}.so"),
            opts.unix_permissions(0o755),
        )?;
        zip.write_all(&so)?;
        zip.start_file("documentation/index.html", opts)?;
        zip.write_all(html.as_bytes())?;
        zip.finish()?;
        Ok(())
    })
}

/// The folder of an FMU's committed regression reference.
fn data_dir(spec: &FmuSpec) -> PathBuf {
    root().join(spec.crate_dir).join("tests/data")
}

/// Builds the FMU libraries and describe programs of every FMU crate.
fn build_programs() -> Result<()> {
    run_cmd(cargo().args([
        "build",
        "--release",
        "-p",
        "fmu-glue",
        "--example",
        "decay",
        "--example",
        "decay_describe",
    ]))?;
    run_cmd(cargo().args([
        "build",
        "--release",
        "-p",
        "fmu-electrostatics",
        "-p",
        "fmu-tribocharging",
        "-p",
        "fmu-tribocharge-field",
        "-p",
        "fmu-cfd",
        "--examples",
        "--bins",
    ]))
}

/// `cargo xtask references`: runs each FMU's fixed scenario natively and
/// rewrites its committed reference (`<crate>/tests/data/<id>_in.csv`,
/// `<id>_ref.csv`). Run it when a change moves a result on purpose, and say
/// why in the same commit.
pub fn write_references() -> Result<()> {
    build_programs()?;
    let release = target_dir().join("release");
    for spec in FMUS {
        let dir = data_dir(spec);
        let dir_text = dir.to_string_lossy().into_owned();
        let written = describe(
            &release.join(spec.describe),
            &["--write-reference", dir_text.as_str()],
        )?;
        for line in written.lines() {
            eprintln!("xtask: wrote {line}");
        }
    }
    Ok(())
}

/// Builds every FMU into `<target>/fmus/<name>.fmu` and returns their paths.
pub fn build_all() -> Result<Vec<PathBuf>> {
    build_programs()?;
    let release = target_dir().join("release");
    let out_dir = target_dir().join("fmus");
    std::fs::create_dir_all(&out_dir)?;
    let mut paths = Vec::new();
    for spec in FMUS {
        let program = release.join(spec.describe);
        let xml = describe(&program, &[])?;
        let html = describe(&program, &["--html"])?;
        let needle = format!("modelIdentifier=\"{}\"", spec.id);
        if !xml.contains(&needle) {
            bail!("{}: modelDescription.xml lacks {needle}", spec.package);
        }
        let path = out_dir.join(format!("{}.fmu", spec.id));
        zip_fmu(&path, &xml, &release.join(spec.library), spec.id, &html)
            .with_context(|| format!("packaging {}", path.display()))?;
        eprintln!("xtask: packaged {}", path.display());
        paths.push(path);
    }
    Ok(paths)
}

/// Creates (once) the fmpy virtual environment; returns its python.
fn fmpy_venv() -> Result<PathBuf> {
    let requirements = root().join("tests/fmpy/requirements.txt");
    let venv = target_dir().join("fmpy-venv");
    let python = venv.join("bin/python");
    let stamp = venv.join("requirements.installed");
    let wanted = std::fs::read_to_string(&requirements)
        .with_context(|| format!("reading {}", requirements.display()))?;
    if python.exists() && std::fs::read_to_string(&stamp).ok().as_deref() == Some(&wanted) {
        return Ok(python);
    }
    run_cmd(Command::new("python3").args(["-m", "venv"]).arg(&venv))?;
    run_cmd(
        Command::new(&python)
            .args(["-m", "pip", "install", "--quiet", "-r"])
            .arg(&requirements),
    )?;
    std::fs::write(&stamp, wanted)?;
    Ok(python)
}

/// Runs fmpy validation and a simulation of the FMU's fixed scenario checked
/// against its committed reference (within the scenario's tolerance) on
/// every FMU, and, for an FMU with structural parameters, the check at its
/// size limits under a 3 GB address-space limit; fails on the first problem.
pub fn fmpy_checks() -> Result<()> {
    let python = fmpy_venv()?;
    let release = target_dir().join("release");
    let out_dir = target_dir().join("fmus");
    for spec in FMUS {
        let fmu = out_dir.join(format!("{}.fmu", spec.id));
        if !fmu.exists() {
            bail!("{} is missing: run `cargo xtask fmus` first", fmu.display());
        }
        let tolerance = describe(&release.join(spec.describe), &["--tolerance"])?;
        let data = data_dir(spec);
        run_cmd(
            Command::new(&python)
                .arg(root().join("tests/fmpy/check_fmu.py"))
                .arg(&fmu)
                .arg(data.join(format!("{}_in.csv", spec.id)))
                .arg(data.join(format!("{}_ref.csv", spec.id)))
                .arg(tolerance.trim()),
        )
        .with_context(|| format!("fmpy check of {}", fmu.display()))?;
        if !spec.limits.is_empty() {
            // Sizes at the unit's limits under `ulimit -v` (3 GB): fmi3Error
            // (or a working unit), and the Python process lives on.
            let mut cmd = Command::new("sh");
            cmd.args(["-c", "ulimit -v 3000000 && exec \"$0\" \"$@\""])
                .arg(&python)
                .arg(root().join("tests/fmpy/check_limits.py"))
                .arg(&fmu);
            for (name, value) in spec.limits {
                cmd.arg(format!("{name}={value}"));
            }
            run_cmd(&mut cmd)
                .with_context(|| format!("fmpy check at the size limits of {}", fmu.display()))?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    /// The full fmpy path as `cargo xtask test` runs it (needs the FMUs from
    /// `cargo xtask fmus` and, the first time, PyPI for the venv):
    /// `cargo test -p xtask -- --ignored`.
    #[test]
    #[ignore = "needs `cargo xtask fmus` first and PyPI access for the venv"]
    fn fmpy_checks_pass_on_the_built_fmus() {
        super::fmpy_checks().unwrap();
    }
}
