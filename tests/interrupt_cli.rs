//! An interrupted run cleans up (issue 12, class 4): SIGINT stops `run`
//! after the macro step in progress with a clear error; the FMU's unpacked
//! temporary folder is removed and no atomic writer's temporary file stays,
//! while the `.partial` stream keeps the accepted steps. Needs the packaged
//! FMUs (`cargo xtask fmus`), found as the orchestrator's FMU tests find them.

use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn fmu(name: &str) -> PathBuf {
    let dirs = [
        std::env::var_os("TRIBOBED_FMUS").map(PathBuf::from),
        std::env::var_os("CARGO_TARGET_DIR").map(|d| PathBuf::from(d).join("fmus")),
        Some(root().join("target").join("fmus")),
    ];
    dirs.into_iter()
        .flatten()
        .map(|d| d.join(format!("{name}.fmu")))
        .find(|p| p.exists())
        .unwrap_or_else(|| panic!("{name}.fmu not found: build the FMUs with `cargo xtask fmus`"))
}

#[test]
fn sigint_stops_a_run_and_removes_its_temporary_files() {
    let dir = std::env::temp_dir().join(format!("tribobed-int-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let tmp = dir.join("tmp");
    let out = dir.join("out");
    std::fs::create_dir_all(&tmp).unwrap();
    // Scene F through the tribocharging FMU, long enough to be interrupted.
    let text = std::fs::read_to_string(root().join("scenes/charging_kinetics.toml")).unwrap();
    let text = text
        .replace(
            "native = \"tribocharging\"",
            &format!("fmu = \"{}\"", fmu("tribocharging").display()),
        )
        .replace("stop_time = 1200.0", "stop_time = 1e8")
        .replace("step = 1.0", "step = 0.01");
    let scene = dir.join("s.toml");
    std::fs::write(&scene, text).unwrap();
    let child = Command::new(env!("CARGO_BIN_EXE_tribobed"))
        .args(["run", "--quiet", "--out"])
        .arg(&out)
        .arg(&scene)
        // The fmi crate unpacks the FMU below TMPDIR.
        .env("TMPDIR", &tmp)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let partial = out.join("charge.csv.partial");
    let start = Instant::now();
    while !(partial.exists() && std::fs::read_dir(&tmp).unwrap().count() > 0) {
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "the run did not start"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    std::thread::sleep(Duration::from_millis(300));
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let o = child.wait_with_output().unwrap();
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains("interrupted by SIGINT at t = "), "{e}");
    let left: Vec<_> = std::fs::read_dir(&tmp)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert!(
        left.is_empty(),
        "the FMU's unpacked folder is left: {left:?}"
    );
    let temps: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp"))
        .collect();
    assert!(temps.is_empty(), "{temps:?}");
    let rows = std::fs::read_to_string(&partial).unwrap().lines().count();
    assert!(rows > 1, "the stream lost its rows");
    // The run manifest says so, and names the FMU it ran.
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(m["exit"]["state"], "interrupted", "{m}");
    assert!(m["exit"]["diagnosis"]
        .as_str()
        .unwrap()
        .contains("interrupted by SIGINT"));
    let u = &m["parameters"]["units"][0];
    assert_eq!(u["backend"], "fmu", "{m}");
    assert_eq!(u["fmu_sha256"].as_str().unwrap().len(), 64, "{m}");
    assert_eq!(u["model_version"], env!("CARGO_PKG_VERSION"), "{m}");
    std::fs::remove_dir_all(&dir).unwrap();
}
