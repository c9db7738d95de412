//! The FMU backend gives the same outputs as the native backend, bit for
//! bit, for the same scene (the FMUs wrap the same code). Needs the packaged
//! FMUs (`cargo xtask fmus`): looked up in $TRIBOBED_FMUS, then
//! $CARGO_TARGET_DIR/fmus, then target/fmus; without them the tests fail
//! (`cargo xtask test` builds the FMUs before running the tests).

mod common;
use common::*;
use std::path::{Path, PathBuf};

fn fmu(name: &str) -> PathBuf {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let dirs = [
        std::env::var_os("TRIBOBED_FMUS").map(PathBuf::from),
        std::env::var_os("CARGO_TARGET_DIR").map(|d| PathBuf::from(d).join("fmus")),
        Some(root.join("target").join("fmus")),
    ];
    let found = dirs
        .into_iter()
        .flatten()
        .map(|d| d.join(format!("{name}.fmu")))
        .find(|p| p.exists());
    found.unwrap_or_else(|| {
        panic!("{name}.fmu not found: build the FMUs with `cargo xtask fmus` (or run `cargo xtask test`)")
    })
}

fn compare(scene_file: &str, unit_line: &str, fmu_name: &str, tag: &str) {
    let fmu = fmu(fmu_name);
    let dir = temp_dir(tag);
    let text = std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../scenes")
            .join(scene_file),
    )
    .unwrap();
    assert!(text.contains(unit_line), "{unit_line} not in {scene_file}");
    let native = write_scene(&dir, "native.toml", &text, &dir);
    let via_fmu = write_scene(
        &dir,
        "fmu.toml",
        &text.replace(unit_line, &format!("fmu = \"{}\"", fmu.display())),
        &dir,
    );
    let (a, b) = (dir.join("native"), dir.join("fmu"));
    let plan = orchestrator::check_file(&via_fmu).unwrap();
    assert!(matches!(
        plan.units[0].source,
        orchestrator::scene::plan::UnitSource::Fmu(_)
    ));
    run_into(&native, a.clone()).unwrap();
    run_into(&via_fmu, b.clone()).unwrap();
    let mut names: Vec<_> = std::fs::read_dir(&a)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    names.sort();
    assert!(!names.is_empty());
    for n in names {
        // Plots are pictures of the CSVs; checkpoints hold backend-specific
        // state encodings (the FMU's adds the glue's header).
        if n.to_string_lossy().ends_with(".png") || a.join(&n).is_dir() {
            continue;
        }
        let (x, y) = (
            std::fs::read(a.join(&n)).unwrap(),
            std::fs::read(b.join(&n)).unwrap_or_default(),
        );
        assert!(
            x == y,
            "{} differs between the native and FMU backends",
            n.to_string_lossy()
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn poisson_scene_gives_identical_outputs_through_the_fmu() {
    compare(
        "poisson.toml",
        "native = \"electrostatics\"",
        "electrostatics",
        "fmu-b",
    );
}

#[test]
fn charging_kinetics_scene_gives_identical_outputs_through_the_fmu() {
    compare(
        "charging_kinetics.toml",
        "native = \"tribocharging\"",
        "tribocharging",
        "fmu-f",
    );
}

/// The error of checking scenes/charging_kinetics.toml (written to `dir`)
/// with its tribocharging unit loaded from the FMU file `fmu` instead.
fn checked_with_fmu(dir: &Path, fmu: &str) -> String {
    let text = std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes/charging_kinetics.toml"),
    )
    .unwrap();
    let scene = write_scene(
        dir,
        "s.toml",
        &text.replace("native = \"tribocharging\"", &format!("fmu = \"{fmu}\"")),
        dir,
    );
    orchestrator::check_file(&scene).unwrap_err().to_string()
}

#[test]
fn a_missing_or_broken_fmu_is_a_clear_error() {
    let dir = temp_dir("fmu-bad");
    let err = checked_with_fmu(&dir, "missing.fmu");
    assert!(
        err.contains("no such FMU file") && err.contains("`unit.tribocharging.fmu`"),
        "{err}"
    );
    std::fs::write(dir.join("broken.fmu"), b"not a zip").unwrap();
    let err = checked_with_fmu(&dir, "broken.fmu");
    assert!(err.contains("not a loadable FMI 3.0 FMU"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// An FMU whose modelDescription.xml says FMI 2.0 is refused by the FMI 3.0
/// backend, naming the version, although the file would parse (it carries
/// the FMI 3.0 attributes too).
#[test]
fn an_fmi_2_model_description_is_refused() {
    use std::io::Write;
    let dir = temp_dir("fmu-fmi2");
    let xml = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="old" instantiationToken="{old}">
  <CoSimulation modelIdentifier="old"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
  </ModelVariables>
  <ModelStructure/>
</fmiModelDescription>
"#;
    let path = dir.join("old.fmu");
    let mut z = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
    let opts =
        zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    z.start_file("modelDescription.xml", opts).unwrap();
    z.write_all(xml.as_bytes()).unwrap();
    z.finish().unwrap();
    let err = checked_with_fmu(&dir, "old.fmu");
    assert!(
        err.contains("fmiVersion = \"2.0\": this backend loads FMI 3.0 FMUs only")
            && err.contains("`unit.tribocharging.fmu`"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn short_scene_a_gives_identical_outputs_through_the_cfd_fmu() {
    // The CFD unit as cfd.fmu (state save/restore for retries goes through
    // the glue's serialize), coupled to the native electrostatics unit.
    compare(
        "short/permanent_regime.toml",
        "native = \"cfd\"",
        "cfd",
        "fmu-a",
    );
}
