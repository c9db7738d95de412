//! Success with a wrong answer (issue 12, class 6): a charge so large that
//! the electrostatics solve overflows f64 (q_s = 1e200) makes `run` and
//! `demo` fail, naming the quantity, instead of reporting phi = 0, a Gauss
//! residual of 1 and a NaN solver residual with exit status 0.

mod common;

use common::{root, TempDir};

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn tribobed(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tribobed"))
        .args(args)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Scene B with another charge density.
fn poisson_scene(dir: &Path, q_s: &str) -> PathBuf {
    let text = std::fs::read_to_string(root().join("scenes/poisson.toml")).unwrap();
    assert!(text.contains("q_s = -5.5e-4"));
    let p = dir.join("scene.toml");
    std::fs::write(&p, text.replace("q_s = -5.5e-4", &format!("q_s = {q_s}"))).unwrap();
    p
}

#[test]
fn a_run_whose_solve_overflows_fails_and_names_it() {
    let d = TempDir::new("run");
    let out = d.0.join("out");
    let scene = poisson_scene(&d.0, "1e200");
    // The scene itself is valid: every value is finite.
    let o = tribobed(&["check".as_ref(), scene.as_os_str()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = tribobed(&[
        "run".as_ref(),
        "--quiet".as_ref(),
        "--out".as_ref(),
        out.as_os_str(),
        scene.as_os_str(),
    ]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains("electrostatics solve gave a non-finite result")
            && e.contains("2-norm of the Poisson right-hand side"),
        "{e}"
    );
    // No results file claims an answer.
    assert!(!out.join("poisson.csv").exists());
}

#[test]
fn demo_with_an_overflowing_charge_fails_and_names_it() {
    let d = TempDir::new("demo");
    let o = tribobed(&[
        "demo".as_ref(),
        "--nx".as_ref(),
        "8".as_ref(),
        "--nz".as_ref(),
        "16".as_ref(),
        "--charge-per-mass".as_ref(),
        "1e200".as_ref(),
        "--out".as_ref(),
        d.0.as_os_str(),
    ]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains("electrostatics solve gave a non-finite result"),
        "{e}"
    );
    assert!(!d.0.join("phi.csv").exists());
}
