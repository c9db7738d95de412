//! Timing shared by the solver benchmarks: thread CPU time, best of
//! repetitions, and the multigrid set-up times they report.

#![allow(dead_code)]

use solver::linear::multigrid::Multigrid;
use solver::linear::SolveOptions;
use solver::operators::DiffusionOperator;
use std::time::Instant;

/// CPU time [s] consumed by this thread (Linux `CLOCK_THREAD_CPUTIME_ID`):
/// unlike wall time it does not count the time other processes on a shared
/// machine hold the core. Everything timed here runs on this one thread.
#[cfg(target_os = "linux")]
pub fn thread_seconds() -> f64 {
    #[repr(C)]
    struct Timespec {
        tv_sec: i64,
        tv_nsec: i64,
    }
    extern "C" {
        fn clock_gettime(clock: i32, ts: *mut Timespec) -> i32;
    }
    const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
    let mut ts = Timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes one timespec (two 64-bit fields on 64-bit Linux).
    let rc = unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime failed");
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

/// Elsewhere: wall time since the first call.
#[cfg(not(target_os = "linux"))]
pub fn thread_seconds() -> f64 {
    use std::sync::OnceLock;
    static START: OnceLock<Instant> = OnceLock::new();
    START.get_or_init(Instant::now).elapsed().as_secs_f64()
}

/// Best time [s] of `f` over repetitions lasting at least `budget` seconds in
/// total (at least `min_reps`, at most 50 repetitions).
pub fn best_time(budget: f64, min_reps: usize, mut f: impl FnMut()) -> f64 {
    let mut best = f64::INFINITY;
    let start = Instant::now();
    let mut reps = 0;
    while reps < min_reps || (start.elapsed().as_secs_f64() < budget && reps < 50) {
        let t = thread_seconds();
        f();
        best = best.min(thread_seconds() - t);
        reps += 1;
    }
    best
}

/// Solve options of the benchmarks: relative tolerance 1e-8, no absolute one.
pub fn opts(max_iterations: usize) -> SolveOptions {
    SolveOptions {
        rel_tol: 1e-8,
        abs_tol: 0.0,
        max_iterations,
    }
}

/// Best time [s] of an in-place refresh of `mg`'s hierarchy for new
/// coefficients on the same grid: alternates between `op` and a second
/// revision of it, every update a full refresh (`mg` is left set up for `op`).
pub fn refresh_time(mg: &mut Multigrid, op: &DiffusionOperator, budget: f64) -> f64 {
    let mut op_b = op.clone();
    op_b.mark_modified();
    mg.update(op).unwrap();
    best_time(budget, 2, || {
        mg.update(&op_b).unwrap();
        mg.update(op).unwrap();
    }) / 2.0
}

/// The square grid sizes of a benchmark run: those of `--sizes 128,512`,
/// else 64 to 256 with `--quick`, else 64 to 1024 (doubling).
pub fn grid_sizes(args: &[String]) -> Vec<usize> {
    let quick = args.iter().any(|a| a == "--quick");
    let chosen: Option<Vec<usize>> = args
        .iter()
        .position(|a| a == "--sizes")
        .and_then(|i| args.get(i + 1))
        .map(|list| {
            list.split(',')
                .filter_map(|v| v.trim().parse().ok())
                .collect()
        });
    chosen.unwrap_or(if quick {
        vec![64, 128, 256]
    } else {
        vec![64, 128, 256, 512, 1024]
    })
}
