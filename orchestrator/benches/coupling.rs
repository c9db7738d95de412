//! Coupling overhead of the FMU backend against the native one:
//! overhead = (FMU-backend run time - native run time) / native run time,
//! on a scene with realistic array sizes: a CFD stand-in (`mock_cfd`,
//! 100 x 100 cells x 3 phases) exchanging alpha_s, q_s (3 x 10^4 values each)
//! and the lagged force f_es_x, f_es_z (3 x 10^4 each) with the
//! electrostatics unit every step (Rokkam order), which solves Poisson on the
//! same grid. Only the electrostatics unit changes backend.
//!
//! Run: `TRIBOBED_FMUS=<dir with electrostatics.fmu> cargo bench -p orchestrator --bench coupling`
//! (default: $CARGO_TARGET_DIR/fmus, then target/fmus; built by `cargo xtask fmus`).
//! Build the FMUs from the same tree as the bench: an FMU built from older
//! solver code measures the code difference, not the coupling (seen: +7 %
//! with a 20-minute-old FMU, +1.6 % with a fresh one).
//! Times the coupled stepping only (set-up, i.e. check and instantiate, is
//! reported apart). Besides criterion's timings it prints the overhead from
//! interleaved runs.

#[path = "../tests/common/mod.rs"]
mod common;

use common::{scene_head, temp_dir, write_scene, CFD_ELECTROSTATICS_CONNECTIONS, OUTPUT_HEAD};
use criterion::{criterion_group, Criterion};
use orchestrator::algorithm::{RunOptions, Simulation};
use orchestrator::unit::registry::Registry;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

const STEPS: u32 = 20;

fn scene(electrostatics: &str) -> String {
    format!(
        r#"{head}order = ["cfd", "electrostatics"]

[[unit]]
name = "cfd"
native = "mock_cfd"
parameters = {{ nx = 100, nz = 100, n_phases = 3, alpha_total = 0.45 }}

[[unit]]
name = "electrostatics"
{electrostatics}
parameters = {{ nx = 100, nz = 100, n_phases = 3, lx = 0.1, lz = 0.1, column = true }}

{CFD_ELECTROSTATICS_CONNECTIONS}
{OUTPUT_HEAD}
[[output.csv]]
file = "impulse.csv"
variables = ["cfd.impulse"]
"#,
        head = scene_head("coupling_bench", 0.001 * f64::from(STEPS), "rokkam", 0.001),
    )
}

fn fmu_path() -> Option<PathBuf> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    [
        std::env::var_os("TRIBOBED_FMUS").map(PathBuf::from),
        std::env::var_os("CARGO_TARGET_DIR").map(|d| PathBuf::from(d).join("fmus")),
        Some(root.join("target").join("fmus")),
    ]
    .into_iter()
    .flatten()
    .map(|d| d.join("electrostatics.fmu"))
    .find(|p| p.exists())
}

fn prepare(tag: &str, electrostatics: &str) -> PathBuf {
    let dir = temp_dir(&format!("bench-{tag}"));
    write_scene(&dir, "scene.toml", &scene(electrostatics), &dir.join("out"))
}

/// Checks and instantiates (untimed: unzipping an FMU is a one-off set-up
/// cost), then times the coupled stepping; returns the output and both times.
fn run_once(scene: &Path) -> (Vec<u8>, Duration, Duration) {
    let t = Instant::now();
    let registry = Registry::builtin();
    let plan = orchestrator::scene::check_file_with(scene, &registry).unwrap();
    let mut sim = Simulation::new(plan, &registry, &RunOptions::default()).unwrap();
    let setup = t.elapsed();
    let t = Instant::now();
    sim.run(false).unwrap();
    let stepping = t.elapsed();
    (
        std::fs::read(scene.parent().unwrap().join("out/impulse.csv")).unwrap(),
        setup,
        stepping,
    )
}

fn timed(scene: &Path, iters: u64) -> Duration {
    (0..iters).map(|_| run_once(scene).2).sum()
}

fn coupling(c: &mut Criterion) {
    let native = prepare("native", "native = \"electrostatics\"");
    let mut group = c.benchmark_group("coupling");
    group.sample_size(10);
    group.bench_function("native", |b| b.iter_custom(|n| timed(&native, n)));
    if let Some(fmu) = fmu_path() {
        let via_fmu = prepare("fmu", &format!("fmu = \"{}\"", fmu.display()));
        group.bench_function("fmu", |b| b.iter_custom(|n| timed(&via_fmu, n)));
    } else {
        eprintln!("electrostatics.fmu not found: only the native run is timed (build it with `cargo xtask fmus`)");
    }
    group.finish();
}

/// Interleaved runs: the median of each backend and the overhead.
fn overhead() {
    let Some(fmu) = fmu_path() else { return };
    let native = prepare("native-o", "native = \"electrostatics\"");
    let via_fmu = prepare("fmu-o", &format!("fmu = \"{}\"", fmu.display()));
    // Same answer first: the FMU wraps the same code.
    assert_eq!(
        run_once(&native).0,
        run_once(&via_fmu).0,
        "native and FMU outputs differ"
    );
    let (mut tn, mut tf, mut sn, mut sf) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for _ in 0..15 {
        let (_, setup, stepping) = run_once(&native);
        sn.push(setup.as_secs_f64());
        tn.push(stepping.as_secs_f64());
        let (_, setup, stepping) = run_once(&via_fmu);
        sf.push(setup.as_secs_f64());
        tf.push(stepping.as_secs_f64());
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(|a, b| a.total_cmp(b));
        v[v.len() / 2]
    };
    let (n, f) = (median(&mut tn), median(&mut tf));
    println!(
        "set-up (check + instantiate, untimed above): native {:.2} ms, fmu {:.2} ms (unzipping and loading the FMU twice)",
        median(&mut sn) * 1e3,
        median(&mut sf) * 1e3
    );
    println!(
        "coupling overhead: native {:.2} ms, fmu {:.2} ms per run of {STEPS} coupled steps (3 x 10^4 values per array, 4 arrays per step); overhead (fmu - native) / native = {:+.2} %",
        n * 1e3,
        f * 1e3,
        100.0 * (f - n) / n
    );
}

criterion_group!(benches, coupling);

fn main() {
    benches();
    overhead();
    Criterion::default().configure_from_args().final_summary();
}
