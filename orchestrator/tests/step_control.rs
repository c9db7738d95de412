//! Step rejection with retry from saved states, and the adaptive macro step
//! from a unit's published largest stable step.

mod common;
use common::*;
use orchestrator::algorithm::RunOptions;
use orchestrator::RunError;

fn stiff_scene(step: f64, extra_alg: &str, params: &str) -> String {
    format!(
        r#"
[scene]
name = "stiff"
stop_time = 0.1

[algorithm]
kind = "rokkam"
step = {step}
{extra_alg}

[[unit]]
name = "stiff"
native = "mock_stiff"
parameters = {{ lambda = 100.0 {params} }}

[output]
dir = "@OUT@"
progress = false

[[output.csv]]
file = "x.csv"
variables = ["stiff.x", "stiff.steps"]
"#
    )
}

#[test]
fn a_failed_step_without_retry_stops_the_run_with_a_clear_error() {
    let dir = temp_dir("noretry");
    let out = dir.join("out");
    // dt = 0.025 s > 2/lambda = 0.02 s: explicit Euler is unstable, the unit refuses.
    let path = write_scene(&dir, "s.toml", &stiff_scene(0.025, "", ""), &out);
    let err = run(&path, RunOptions::default()).unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, RunError::StepFailed { .. }), "{msg}");
    assert!(
        msg.contains("unit 'stiff' failed the step from t = 0 s"),
        "{msg}"
    );
    assert!(msg.contains("exceeds the explicit Euler limit"), "{msg}");
    // A crashed run leaves no finished (possibly corrupt) CSV, only the partial stream.
    assert!(!out.join("x.csv").exists());
    assert!(out.join("x.csv.partial").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_failed_step_is_retried_smaller_from_the_saved_state() {
    let dir = temp_dir("retry");
    let out = dir.join("out");
    let path = write_scene(
        &dir,
        "s.toml",
        &stiff_scene(0.025, "retry = { max_retries = 3, factor = 0.5 }", ""),
        &out,
    );
    let summary = run(&path, RunOptions::default()).unwrap();
    // Every 25 ms macro step fails once and is retried as 12.5 ms; then the
    // grid realigns (12.5 ms to the next multiple of 25 ms).
    assert_eq!(summary.rejected, 4);
    assert_eq!(summary.macro_steps, 8);
    let (_, rows) = read_csv(&out.join("x.csv"));
    let last = rows.last().unwrap();
    assert_eq!(last[0], 0.1);
    // Eight accepted Euler steps of 12.5 ms from x = 1, the failed attempts
    // left no trace in the state.
    let exact = (1.0f64 - 100.0 * 0.0125).powi(8);
    assert_eq!(last[2], 8.0);
    assert!((last[1] - exact).abs() < 1e-15, "{} vs {exact}", last[1]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn retries_are_bounded() {
    let dir = temp_dir("retry-bounded");
    let out = dir.join("out");
    // The unit fails every step that ends after 0.05 s, whatever its size.
    let path = write_scene(
        &dir,
        "s.toml",
        &stiff_scene(0.01, "retry = { max_retries = 2 }", ", fail_at = 0.05"),
        &out,
    );
    let err = run(&path, RunOptions::default()).unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("after 2 retries") && msg.contains("asked to fail"),
        "{msg}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_adaptive_step_follows_the_published_stable_step() {
    let dir = temp_dir("adaptive");
    let out = dir.join("out");
    // The unit publishes 0.9 * 2/lambda = 18 ms; safety 0.5 gives 9 ms steps.
    let alg = "adaptive = { from = \"stiff.max_stable_step\", safety = 0.5, max_step = 0.05 }";
    let path = write_scene(&dir, "s.toml", &stiff_scene(0.05, alg, ""), &out);
    let summary = run(&path, RunOptions::default()).unwrap();
    assert_eq!(summary.rejected, 0);
    // 0.1 s / 9 ms = 11.1: 11 steps of 9 ms and one of 1 ms to land on 0.1 s.
    assert_eq!(summary.macro_steps, 12);
    let (_, rows) = read_csv(&out.join("x.csv"));
    assert_eq!(rows[1][0], 0.009);
    assert_eq!(rows.last().unwrap()[0], 0.1);
    let exact = (1.0f64 - 100.0 * 0.009).powi(11) * (1.0 - 100.0 * 0.001);
    assert!((rows.last().unwrap()[1] - exact).abs() < 1e-15);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_failed_run_leaves_its_rows_and_a_checkpoint_of_the_last_accepted_step() {
    let dir = temp_dir("fail-checkpoint");
    let out = dir.join("out");
    // Five accepted 10 ms steps, then every step fails (retries exhausted).
    let scene = stiff_scene(0.01, "retry = { max_retries = 1 }", ", fail_at = 0.05");
    let path = write_scene(&dir, "s.toml", &scene, &out);
    let err = run(&path, RunOptions::default()).unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, RunError::StepFailed { .. }), "{msg}");
    let ckpt = out
        .join("checkpoints")
        .join(format!("checkpoint_{:020}.ckpt", 50_000_000u64));
    assert!(
        msg.contains("the outputs hold every step up to t = 0.05 s")
            && msg.contains(&ckpt.display().to_string()),
        "{msg}"
    );
    assert!(ckpt.exists(), "{}", ckpt.display());
    // The partial stream holds every accepted row: t = 0 .. 0.05 s.
    let (_, rows) = read_csv(&out.join("x.csv.partial"));
    assert_eq!(rows.last().unwrap()[0], 0.05);
    let exact = (1.0f64 - 100.0 * 0.01).powi(5);
    assert!((rows.last().unwrap()[1] - exact).abs() < 1e-15);
    // The checkpoint restarts: the continued run loads it (fingerprint,
    // states, streams), meets the same failure at the same step, and leaves
    // the same rows.
    let saved = dir.join("failed.ckpt");
    std::fs::copy(&ckpt, &saved).unwrap();
    let again = run_from(&path, saved).unwrap_err();
    let again_msg = again.to_string();
    assert!(
        again_msg.contains("failed the step from t = 0.05 s"),
        "{again_msg}"
    );
    let (_, rows_again) = read_csv(&out.join("x.csv.partial"));
    assert_eq!(rows_again, rows);
    std::fs::remove_dir_all(&dir).unwrap();
}
