//! `check` validates sizes without allocating the fields (issue 12, class 1):
//! a unit that would need more than `PROBE_BYTES` is not built at the
//! scene's sizes to try its parameters. Alone in its test binary, so that
//! the process's peak memory (VmHWM) is this check's.

use orchestrator::scene::validate::PROBE_BYTES;
use std::path::PathBuf;

fn peak_bytes() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    let line = status.lines().find(|l| l.starts_with("VmHWM:")).unwrap();
    line.split_whitespace()
        .nth(1)
        .unwrap()
        .parse::<u64>()
        .unwrap()
        * 1024
}

#[test]
fn check_of_a_large_scene_does_not_build_its_fields() {
    if !cfg!(target_os = "linux") {
        return;
    }
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let text = std::fs::read_to_string(root.join("scenes/poisson.toml")).unwrap();
    // 1024 x 1024 cells, 8 phases: the unit needs about 1.5 GiB; its inputs
    // alpha_s and q_s alone are 2 x 64 MiB, and the scene's two input
    // defaults, expanded into the plan, as much again.
    let text = text
        .replace(
            "nx = 32, nz = 32, n_phases = 1,",
            "nx = 1024, nz = 1024, n_phases = 8,",
        )
        .replace(
            "spacing = [0.003125, 0.003125]",
            "spacing = [9.765625e-5, 9.765625e-5]",
        );
    let dir = std::env::temp_dir().join(format!("tribobed-orch-checkmem-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("s.toml");
    std::fs::write(&scene, text).unwrap();
    let before = peak_bytes();
    let plan = orchestrator::check_file(&scene).unwrap();
    let grown = peak_bytes().saturating_sub(before);
    let defaults: u64 = plan.units[0]
        .input_defaults
        .iter()
        .map(|(_, v)| v.len() as u64 * 8)
        .sum();
    // Two inputs of 8 phases x 2^20 cells, 8 bytes a value.
    assert_eq!(defaults, 2 * (8 << 20) * 8);
    // The plan's defaults and some slack, not the unit's inputs besides.
    assert!(
        grown < defaults + (32 << 20),
        "check grew the peak by {grown} bytes (defaults {defaults}, probe limit {PROBE_BYTES})"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
