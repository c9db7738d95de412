//! End to end: `tribobed demo` writes phi.csv (one row per cell, the documented
//! columns), wall_field.csv and phi.png, and its potential is that of a
//! negatively charged bed (phi < 0 inside, close to the 1-D slab estimate at
//! the bottom of a tall bed).

use std::path::PathBuf;
use std::process::Command;

#[test]
fn demo_writes_csv_and_png() {
    let out = std::env::temp_dir().join(format!("tribobed-demo-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let status = Command::new(env!("CARGO_BIN_EXE_tribobed"))
        .args(["demo", "--nx", "16", "--nz", "80", "--out"])
        .arg(&out)
        .output()
        .expect("running tribobed demo");
    let stdout = String::from_utf8_lossy(&status.stdout);
    assert!(
        status.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&status.stderr)
    );
    assert!(stdout.contains("Gauss residual"), "{stdout}");

    let mut csv = csv::Reader::from_path(out.join("phi.csv")).unwrap();
    assert_eq!(
        csv.headers().unwrap(),
        vec!["x_m", "z_m", "phi_V", "Ex_V_per_m", "Ez_V_per_m", "alpha"]
    );
    let rows: Vec<Vec<f64>> = csv
        .records()
        .map(|r| {
            r.unwrap()
                .iter()
                .map(|v| v.parse::<f64>().unwrap())
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), 16 * 80);
    assert!(rows.iter().all(|r| r.len() == 6 && r[2] < 0.0));
    // Bottom row centre: close to the slab value q_v D^2 / (8 eps_m eps0).
    let q_v = 2476.1 * 0.222e-6 * 0.4164;
    let eps_m = electrostatics::bruggeman_permittivity(0.4164, 6.0, 1.0006).unwrap();
    let slab = q_v * 0.01 / (8.0 * eps_m * electrostatics::VACUUM_PERMITTIVITY);
    let centre = rows[..16].iter().map(|r| -r[2]).fold(0.0f64, f64::max);
    assert!((centre - slab).abs() < 0.02 * slab, "{centre} vs {slab}");

    let wall = std::fs::read_to_string(out.join("wall_field.csv")).unwrap();
    assert_eq!(wall.lines().count(), 1 + 2 * 80);
    let png: PathBuf = out.join("phi.png");
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    assert!(bytes.len() > 5000);
    // No temporary files are left behind; the folder's lock file is empty
    // (released).
    let names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n != ".tribobed.lock")
        .collect();
    assert_eq!(names.len(), 3, "{names:?}");
    assert_eq!(std::fs::read(out.join(".tribobed.lock")).unwrap(), b"");
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn demo_rejects_bad_arguments() {
    for args in [
        vec!["demo", "--nx", "0"],
        vec!["demo", "--alpha", "1.5"],
        vec!["demo", "--width", "-0.1"],
        vec!["demo", "--permittivity", "constant", "--eps-constant", "0"],
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_tribobed"))
            .args(&args)
            .args(["--out", "/nonexistent-never-created"])
            .output()
            .unwrap();
        assert!(!out.status.success(), "{args:?} should fail");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("error"), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}
