//! What the solver benchmarks share: timing (thread CPU time, best of
//! repetitions, the multigrid set-up times they report) and the
//! manufactured unit-square Poisson problem of the Poisson benches.

#![allow(dead_code)]

use solver::linear::multigrid::Multigrid;
use solver::linear::{norm2, SolveOptions};
use solver::operators::{harmonic_face_coefficients, DiffusionOperator, ScalarBc, SideBc};
use solver::{Boundaries, Field, Geometry, Grid};
use std::f64::consts::PI;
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

/// `e^(a s) sin(pi s)` and its second derivative.
pub fn mode(a: f64, s: f64) -> (f64, f64) {
    let e = (a * s).exp();
    let (sn, cs) = ((PI * s).sin(), (PI * s).cos());
    (e * sn, e * ((a * a - PI * PI) * sn + 2.0 * a * PI * cs))
}

/// The manufactured solution u = e^x sin(pi x) e^(z/2) sin(pi z).
pub fn manufactured_solution(x: f64, z: f64) -> f64 {
    mode(1.0, x).0 * mode(0.5, z).0
}

/// Its source f = div grad u.
pub fn manufactured_source(x: f64, z: f64) -> f64 {
    let (xv, xpp) = mode(1.0, x);
    let (zv, zpp) = mode(0.5, z);
    xpp * zv + xv * zpp
}

/// The Poisson benches' problem on `n x n` cells of the unit square:
/// `div grad u = f` (unit coefficient), `u = 0` on every side, the
/// manufactured solution above.
pub struct UnitSquarePoisson {
    pub grid: Grid,
    pub op: DiffusionOperator,
    /// The right-hand side of `f`.
    pub b: Vec<f64>,
    /// `u` at the cell centres.
    pub exact: Field,
}

pub fn unit_square_poisson(n: usize) -> UnitSquarePoisson {
    let grid = Grid::uniform(Geometry::Planar, n, n, 1.0, 1.0, Boundaries::closed_box()).unwrap();
    let (kx, kz) =
        harmonic_face_coefficients(&grid, &Field::from_fn_cells(&grid, |_, _| 1.0)).unwrap();
    let op =
        DiffusionOperator::assemble(&grid, kx, kz, ScalarBc::all(SideBc::zero_value())).unwrap();
    let b = op
        .rhs(&Field::from_fn_cells(&grid, manufactured_source))
        .unwrap();
    let exact = Field::from_fn_cells(&grid, manufactured_solution);
    UnitSquarePoisson { grid, op, b, exact }
}

/// `||a - b|| / ||b||`.
pub fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    norm2(&d) / norm2(b)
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
