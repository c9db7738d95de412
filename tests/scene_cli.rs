//! End to end through the `tribobed` binary: `check` accepts the ready scenes
//! and refuses bad ones with file:line:column and key; `run` runs scene B and
//! writes its outputs; `--restart` continues bit for bit; bad input never
//! panics.

use std::path::{Path, PathBuf};
use std::process::Command;

fn tribobed() -> Command {
    Command::new(env!("CARGO_BIN_EXE_tribobed"))
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn temp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tribobed-cli-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn output(cmd: &mut Command) -> (bool, String, String) {
    let o = cmd.output().unwrap();
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn check_accepts_the_runnable_scenes() {
    for s in [
        "scenes/poisson.toml",
        "scenes/charging_kinetics.toml",
        "scenes/charging_field.toml",
        "scenes/short/charging_field.toml",
        "scenes/charging_field_insulating.toml",
        "scenes/short/charging_field_insulating.toml",
    ] {
        let (ok, out, err) = output(tribobed().arg("check").arg(root().join(s)));
        assert!(ok, "{s}: {err}");
        assert!(out.contains("scene OK"), "{out}");
    }
}

#[test]
fn check_accepts_the_cfd_scenes() {
    for s in [
        "scenes/permanent_regime.toml",
        "scenes/segregation.toml",
        "scenes/attraction.toml",
        "scenes/repulsion.toml",
        "scenes/rokkam2013.toml",
        "scenes/charging_bed.toml",
    ] {
        let (ok, out, err) = output(tribobed().arg("check").arg(root().join(s)));
        assert!(ok, "{s}: {err}");
        assert!(out.contains("scene OK"), "{out}");
    }
}

#[test]
fn check_refuses_a_bad_scene_with_file_line_column_and_key() {
    let dir = temp("bad");
    let text = std::fs::read_to_string(root().join("scenes/poisson.toml")).unwrap();
    let bad = text.replace(
        "\"electrostatics.gauss_residual\"",
        "\"electrostatics.gauss\"",
    );
    let path = dir.join("bad.toml");
    std::fs::write(&path, &bad).unwrap();
    let (ok, _, err) = output(tribobed().arg("check").arg(&path));
    assert!(!ok);
    let line = bad
        .lines()
        .position(|l| l.contains("electrostatics.gauss\""))
        .unwrap()
        + 1;
    let col = bad
        .lines()
        .nth(line - 1)
        .unwrap()
        .find("\"electrostatics.gauss\"")
        .unwrap()
        + 1;
    let expected = format!("{}:{line}:{col}: `output.csv[0].variables[2]`: unknown variable 'gauss' of unit 'electrostatics'", path.display());
    assert!(err.contains(&expected), "expected {expected}\ngot {err}");
    assert!(!err.contains("panicked"));
    // Garbage and a missing file: errors, not panics.
    std::fs::write(&path, "\u{0}[[[ = =").unwrap();
    let (ok, _, err) = output(tribobed().arg("check").arg(&path));
    assert!(!ok && !err.contains("panicked"), "{err}");
    let (ok, _, err) = output(tribobed().arg("run").arg(dir.join("missing.toml")));
    assert!(!ok && err.contains("cannot read the scene file"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap())
        .filter(|e| e.file_type().unwrap().is_file())
        .map(|e| {
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

/// Runs `scene` to its end and again stopped at 700 s, continued from its
/// 600 s checkpoint: the continued `charge.csv` equals the full one.
fn restart_continues_bit_for_bit(tag: &str, scene: &str, end: &str) {
    let dir = temp(tag);
    let scene = root().join(scene);
    let full = dir.join("full");
    let (ok, out, err) = output(
        tribobed()
            .args(["run", "--quiet", "--out"])
            .arg(&full)
            .arg(&scene),
    );
    assert!(ok, "{err}");
    assert!(out.contains(&format!("reached t = {end} s")), "{out}");
    assert!(full.join("charge.csv").exists());
    // Stopped at 700 s (a checkpoint at 600 s), then continued from it.
    let part = dir.join("part");
    let (ok, _, err) = output(
        tribobed()
            .args(["run", "--quiet", "--stop-time", "700", "--out"])
            .arg(&part)
            .arg(&scene),
    );
    assert!(ok, "{err}");
    let ckpt = part.join(format!(
        "checkpoints/checkpoint_{:020}.ckpt",
        600_000_000_000u64
    ));
    assert!(ckpt.exists(), "{}", ckpt.display());
    let (ok, _, err) = output(
        tribobed()
            .args(["run", "--quiet", "--out"])
            .arg(&part)
            .arg("--restart")
            .arg(&ckpt)
            .arg(&scene),
    );
    assert!(ok, "{err}");
    let (a, b) = (files(&full), files(&part));
    let csv =
        |v: &[(String, Vec<u8>)]| v.iter().find(|(n, _)| n == "charge.csv").unwrap().1.clone();
    assert!(csv(&a) == csv(&b), "charge.csv differs after restart");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn run_writes_outputs_and_restart_continues_bit_for_bit() {
    restart_continues_bit_for_bit("run", "scenes/charging_kinetics.toml", "1200");
}

/// The same through the tribocharge field unit's saved state (scene F's
/// field variant: mock bed, charge field, electrostatics).
#[test]
fn the_field_scene_restarts_bit_for_bit() {
    restart_continues_bit_for_bit("run-field", "scenes/charging_field.toml", "1200");
}
