//! The run manifest (src/cli/manifest.rs): every output folder of
//! `tribobed run` holds a manifest.json whose fields say what made the
//! results: version and commit, the scene file's hash and the resolved
//! parameters, each unit's backend and model version, UTC start and end,
//! wall and CPU time, and the exit state (completed, or failed with the
//! diagnosis).

mod common;

use common::{root, TempDir};
use serde_json::Value;
use sha2::{Digest, Sha256};
use std::path::Path;
use std::process::{Command, Output};

fn run(scene: &Path, out: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tribobed"))
        .args(["run", "--quiet", "--out"])
        .arg(out)
        .arg(scene)
        .output()
        .unwrap()
}

fn manifest(out: &Path) -> Value {
    let text = std::fs::read_to_string(out.join("manifest.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn sha256_hex(path: &Path) -> String {
    Sha256::digest(std::fs::read(path).unwrap())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// `YYYY-MM-DDTHH:MM:SSZ`.
fn is_rfc3339_utc(s: &str) -> bool {
    let b = s.as_bytes();
    b.len() == 20
        && b.iter().enumerate().all(|(i, c)| match i {
            4 | 7 => *c == b'-',
            10 => *c == b'T',
            13 | 16 => *c == b':',
            19 => *c == b'Z',
            _ => c.is_ascii_digit(),
        })
}

/// Scene B (scenes/poisson.toml) with the charge density `q_s`, in `dir`.
fn poisson(dir: &Path, q_s: &str) -> std::path::PathBuf {
    let text = std::fs::read_to_string(root().join("scenes/poisson.toml")).unwrap();
    assert!(text.contains("q_s = -5.5e-4"));
    let p = dir.join("scene.toml");
    std::fs::write(&p, text.replace("q_s = -5.5e-4", &format!("q_s = {q_s}"))).unwrap();
    p
}

/// The fields every manifest has, whatever the exit.
fn check_common(m: &Value, scene: &Path, out: &Path) {
    assert_eq!(m["manifest_version"], 1);
    assert_eq!(m["tribobed"]["version"], env!("CARGO_PKG_VERSION"));
    let commit = m["tribobed"]["git_commit"].as_str().unwrap();
    let head = Command::new("git")
        .args(["rev-parse", "HEAD"])
        .current_dir(root())
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
    match head {
        // Built from this checkout: its commit, dirty or not.
        Some(h) => assert!(
            commit == h || commit == format!("{h}-dirty"),
            "{commit} vs HEAD {h}"
        ),
        None => assert_eq!(commit, "unknown"),
    }
    assert_eq!(m["scene"]["file"], scene.display().to_string());
    assert_eq!(m["scene"]["name"], "poisson");
    assert_eq!(m["scene"]["sha256"], sha256_hex(scene));
    let p = &m["parameters"];
    assert_eq!(p["out_dir"], out.display().to_string());
    assert_eq!(
        (p["start_s"].as_f64(), p["stop_s"].as_f64()),
        (Some(0.0), Some(0.05))
    );
    assert_eq!(p["step_s"].as_f64(), Some(0.01));
    assert_eq!(p["algorithm"], "Rokkam");
    assert_eq!(p["order"], serde_json::json!(["electrostatics"]));
    assert!(p["restart"].is_null());
    let u = &p["units"][0];
    assert_eq!(u["name"], "electrostatics");
    assert_eq!(u["backend"], "native");
    assert_eq!(u["registry_name"], "electrostatics");
    assert_eq!(u["model_name"], "electrostatics");
    assert_eq!(u["model_version"], env!("CARGO_PKG_VERSION"));
    assert!(!u["instantiation_token"].as_str().unwrap().is_empty());
    // Resolved from the scene: structural (UInt64), Float64 and Boolean
    // parameters and the input defaults.
    assert_eq!(u["parameters"]["nx"], 32);
    assert_eq!(u["parameters"]["lx"].as_f64(), Some(0.1));
    assert_eq!(u["parameters"]["column"], false);
    // An input given once for every cell: its length and value.
    let alpha = &u["inputs"]["alpha_s"];
    assert_eq!(
        (alpha["len"].as_u64(), alpha["each"].as_f64()),
        (Some(32 * 32), Some(0.4))
    );
    let (start, end) = (
        m["started_utc"].as_str().unwrap(),
        m["ended_utc"].as_str().unwrap(),
    );
    assert!(
        is_rfc3339_utc(start) && is_rfc3339_utc(end),
        "{start} {end}"
    );
    assert!(start <= end, "{start} > {end}");
    let wall = m["wall_s"].as_f64().unwrap();
    let (user, system, cpu) = (
        m["cpu_user_s"].as_f64().unwrap(),
        m["cpu_system_s"].as_f64().unwrap(),
        m["cpu_s"].as_f64().unwrap(),
    );
    assert!(wall > 0.0 && user >= 0.0 && system >= 0.0, "{m}");
    assert!((cpu - (user + system)).abs() < 1e-9 && cpu > 0.0, "{m}");
}

#[test]
fn a_completed_run_has_a_manifest_with_every_field() {
    let d = TempDir::new("manifest-ok");
    let scene = poisson(&d.0, "-5.5e-4");
    let out = d.0.join("out");
    let o = run(&scene, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let m = manifest(&out);
    check_common(&m, &scene, &out);
    assert_eq!(
        m["parameters"]["units"][0]["inputs"]["q_s"]["each"].as_f64(),
        Some(-5.5e-4)
    );
    assert_eq!(m["exit"], serde_json::json!({ "state": "completed" }));
    // The hash is of the file's bytes: another charge, another hash.
    let other = poisson(&d.0, "-5.6e-4");
    assert_ne!(sha256_hex(&other), m["scene"]["sha256"].as_str().unwrap());
}

#[test]
fn a_failed_run_has_a_manifest_with_the_diagnosis() {
    let d = TempDir::new("manifest-failed");
    // Valid, but the solve overflows f64 (tests/non_finite_cli.rs).
    let scene = poisson(&d.0, "1e200");
    let out = d.0.join("out");
    let o = run(&scene, &out);
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(1), "{e}");
    let m = manifest(&out);
    check_common(&m, &scene, &out);
    assert_eq!(m["exit"]["state"], "failed");
    let diagnosis = m["exit"]["diagnosis"].as_str().unwrap();
    assert!(
        diagnosis.contains("electrostatics solve gave a non-finite result")
            && e.contains(diagnosis),
        "{diagnosis} / {e}"
    );
}

#[test]
fn a_scene_that_is_refused_writes_no_manifest() {
    let d = TempDir::new("manifest-refused");
    let scene = d.write("bad.toml", "[scene]\nname = \"x\"\n");
    let out = d.0.join("out");
    let o = run(&scene, &out);
    assert_eq!(o.status.code(), Some(1));
    assert!(!out.join("manifest.json").exists());
}
