//! `tribobed check` prints the work estimate of a scene and warns about a huge
//! one; `tribobed run` gives the same warning before its first step.

use std::path::PathBuf;
use std::process::Command;

fn temp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tribobed-est-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn tribobed(args: &[&std::ffi::OsStr]) -> (bool, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_tribobed"))
        .args(args)
        .output()
        .unwrap();
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// 1e18 macro steps of 1 ns, a CSV row each; the unit fails its first step.
fn huge_scene(out: &std::path::Path) -> String {
    format!(
        r#"
[scene]
name = "huge"
stop_time = 1e9

[algorithm]
kind = "rokkam"
step = 1e-9

[[unit]]
name = "stiff"
native = "mock_stiff"
parameters = {{ fail_at = 0.0 }}

[output]
dir = "{}"
progress = false

[[output.csv]]
file = "x.csv"
variables = ["stiff.x"]
"#,
        out.display()
    )
}

#[test]
fn check_and_run_warn_about_a_scene_of_1e18_macro_steps() {
    let d = temp("huge");
    let scene = d.join("huge.toml");
    std::fs::write(&scene, huge_scene(&d.join("out"))).unwrap();

    let (ok, stdout, stderr) = tribobed(&["check".as_ref(), scene.as_os_str()]);
    assert!(ok, "{stderr}");
    assert!(
        stdout.contains("estimate: 1.00e18 macro steps, outputs about 4.60e19 bytes"),
        "{stdout}"
    );
    assert!(
        stdout.contains("  x.csv: 1.00e18 records, 4.60e19 bytes"),
        "{stdout}"
    );
    assert!(stdout.ends_with("scene OK\n"), "{stdout}");
    let steps =
        "tribobed: warning: this run takes 1.00e18 macro steps (1000000000 s of simulated time)";
    let bytes = "tribobed: warning: the outputs would write about 4.60e19 bytes, above the 10.0 GB";
    assert!(stderr.contains(steps) && stderr.contains(bytes), "{stderr}");

    // `run` says it before the first step (which this unit fails).
    let (ok, _, stderr) = tribobed(&["run".as_ref(), scene.as_os_str(), "--quiet".as_ref()]);
    assert!(!ok);
    let (w, e) = (stderr.find(steps), stderr.find("tribobed: error:"));
    assert!(w.is_some() && stderr.contains(bytes), "{stderr}");
    assert!(e.is_some_and(|e| e > w.unwrap()), "{stderr}");

    // A sensible --stop-time gives no warning.
    let (_, _, stderr) = tribobed(&[
        "run".as_ref(),
        scene.as_os_str(),
        "--quiet".as_ref(),
        "--stop-time".as_ref(),
        "1e-6".as_ref(),
    ]);
    assert!(!stderr.contains("warning"), "{stderr}");
    let _ = std::fs::remove_dir_all(&d);
}
