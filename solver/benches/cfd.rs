//! `cargo xtask bench cfd`: the native two-fluid unit alone on scene A's bed
//! (planar, MGB, U0 = 0.1417 m/s), one thread, no output writing.
//!
//! CPU-seconds are user + system time of the process (from /proc/self/stat)
//! over simulated t in [t0, t1], median of `--runs` runs, for each mesh and
//! trigger row: +-1 % seeded noise on the initial a_s, and a steady 3x inlet
//! jet over 10 % of the distributor (cases.md). Each row prints CPU-s per
//! simulated second, cell-updates per CPU-second (one cell through one
//! accepted step), dt and Courant statistics (dt min leaves out the last step, cut to end at t1), outer iterations per step,
//! rejected steps, bytes per cell, the regime (a_s variance in the bed,
//! bubble count, dP std) and the breakdown of the step. With `--reference`
//! a run at Courant 0.1 on the same mesh is made and the row is marked valid
//! only if its mean bed height agrees within 2 % and its dP std within 20 %;
//! the note also gives both runs' dP std with its sampling error (batch
//! means over 1-s batches, `BatchMeans::std_dev_and_error`), how many of
//! those errors the two stds lie apart, and the dP std of the signal
//! averaged over 10-ms windows (per-step samples of a 10x shorter step see
//! 10x higher frequencies).
//!
//! Options: --quick (t in [1, 2] s, meshes 20x84, 40x167), --t0 S --t1 S,
//! --runs N, --meshes 20x84,40x167,80x334, --rows noise,jet3x (which
//! trigger rows), --reference, --tolerance T (the outer-iteration tolerance
//! of the measured runs), --reference-tolerance T and
//! --reference-dp-tolerance T (the reference's outer tolerances, 1e-4 and
//! 3e-5 by default, with up to 30 outer iterations per step),
//! --courant C and --gas-courant G (the Courant targets of the solids and of
//! the gas; the reference runs both at 0.1), --closures every|drag-and-solids-pressure|solids-pressure
//! (which closures follow the outer iterations; the reference: every),
//! --dp-tolerance T (the outer iterations' pressure-change tolerance),
//! --theta-tolerance T and --max-iterations N (the reference keeps the
//! default Theta tolerance), --pressure-tolerance T (the relative reduction
//! of each pressure-correction solve; the reference: 1e-2),
//! --volume-fraction-tolerance T (the relative residual of each
//! volume-fraction correction's CG solve; the reference keeps the
//! default), --iteration-target N
//! (time_step.iteration_target of the measured runs; the reference: none),
//! --seed N (of the noise row's initial noise, 1 by default; the reference
//! takes the same), --solve-freeboard (solve the
//! solids in every row instead of skipping the solids-free freeboard,
//! solids_region.rs), --freeboard-ratio (also run each row with every row
//! solved and print the CPU ratio of the two, side by side),
//! --transpose-stress (add the transpose part of the viscous stress, in
//! the measured and the reference runs), --momentum-scheme euler|bdf2 (the
//! momentum equations' time discretisation of the measured runs;
//! --reference-momentum-scheme the reference's; both default to the
//! model's, implicit Euler), --sweep-order row-jacobi|gauss-seidel (the
//! momentum sweeps' order, both runs; default the model's, row-Jacobi),
//! --pressure-backend cycles|mg-pcg (the pressure correction's solver,
//! both runs; default the model's, standalone cycles with the CG fallback).

#[path = "../examples/support/args.rs"]
mod args;
use args::Args;
use solver::two_fluid::{
    BatchMeans, ClosureUpdate, InitialState, Inlet, MomentumTimeScheme, SweepOrder, TwoFluidConfig,
    TwoFluidModel,
};
use solver::{Boundaries, Geometry, Grid};

fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // Fields after the ")" of the command name: utime is field 14, stime 15.
    let rest = stat.rsplit(')').next().unwrap_or("");
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (ticks(11) + ticks(12)) / 100.0
}

#[derive(Clone, Copy, PartialEq)]
enum Trigger {
    Noise,
    Jet3,
}

struct Row {
    cpu_per_sim: f64,
    updates_per_cpu: f64,
    dt_mean: f64,
    dt_min: f64,
    courant_mean: f64,
    gas_courant_mean: f64,
    outer_per_step: f64,
    rejected: usize,
    height: f64,
    dp_mean: f64,
    dp_std: f64,
    /// The dP std of the signal averaged over 10-ms windows (the same time
    /// scale whatever the step).
    dp_std_10ms: f64,
    /// Sampling error of dp_std (batch means over 1-s batches).
    dp_std_error: f64,
    variance: f64,
    bubbles: f64,
    breakdown: [f64; 5],
}

/// The step settings of one run.
#[derive(Clone, Copy)]
struct Knobs {
    /// Courant target of the solids.
    courant: f64,
    /// Courant target of the gas.
    gas_courant: f64,
    /// Outer-iteration tolerance.
    tol: f64,
    /// Which closures follow the outer iterations.
    closures: ClosureUpdate,
    /// Pressure-change tolerance of the outer iterations.
    dp_tol: f64,
    /// Theta-change tolerance of the outer iterations.
    theta_tol: f64,
    /// Relative residual reduction of each pressure-correction solve.
    pressure_tol: f64,
    /// Relative residual of each volume-fraction correction's CG solve.
    vf_tol: f64,
    /// Skip the solids work in the solids-free freeboard.
    skip_freeboard: bool,
    /// The transpose part of the viscous stress.
    full_stress: bool,
    /// Outer iterations per step the time-step policy aims at.
    iteration_target: Option<usize>,
    /// Seed of the noise row's initial +-1 % noise.
    seed: u64,
    /// Largest number of outer iterations per step.
    max_iterations: usize,
    /// Time discretisation of the momentum equations.
    scheme: MomentumTimeScheme,
    /// The momentum sweeps' order.
    sweep_order: SweepOrder,
    /// The pressure correction's linear solver.
    pressure_backend: solver::linear::Backend,
}

fn model(nx: usize, nz: usize, trigger: Trigger, k: Knobs) -> TwoFluidModel {
    let grid = Grid::uniform(Geometry::Planar, nx, nz, 0.1, 0.5, Boundaries::column()).unwrap();
    let mut cfg = TwoFluidConfig::bubbling_bed();
    cfg.time_step.courant_target = k.courant;
    cfg.time_step.courant_max = cfg.time_step.courant_max.max(k.courant);
    cfg.time_step.gas_courant_target = k.gas_courant;
    cfg.outer.tolerance = k.tol;
    cfg.outer.closure_update = k.closures;
    cfg.outer.pressure_change_tolerance = k.dp_tol;
    cfg.outer.theta_tolerance = k.theta_tol;
    cfg.outer.pressure_tolerance = k.pressure_tol;
    cfg.outer.volume_fraction_tolerance = k.vf_tol;
    cfg.outer.max_iterations = k.max_iterations;
    cfg.time_step.iteration_target = k.iteration_target;
    cfg.time_step.momentum_scheme = k.scheme;
    cfg.outer.momentum_sweep_order = k.sweep_order;
    cfg.pressure_backend = k.pressure_backend;
    cfg.outer.skip_solids_free_rows = k.skip_freeboard;
    cfg.full_viscous_stress = k.full_stress;
    let mut init = InitialState::layered(&grid, &[0.4164], 0.247, 1e-4);
    match trigger {
        Trigger::Noise => init = init.with_noise(k.seed, 0.01),
        Trigger::Jet3 => cfg.inlet = Some(Inlet::with_jet(0.1417, nx, 0.25, 0.1, 3.0)),
    }
    TwoFluidModel::new(grid, cfg, init).unwrap()
}

fn run(nx: usize, nz: usize, trigger: Trigger, k: Knobs, t0: f64, t1: f64) -> Row {
    let mut m = model(nx, nz, trigger, k);
    m.advance_to(t0).expect("spin-up failed");
    let (steps0, rej0) = m.step_counts();
    let tim0 = m.timings();
    let c0 = cpu_seconds();
    let (mut dts, mut cos, mut gas_cos, mut outer) = (Vec::new(), Vec::new(), Vec::new(), 0usize);
    let (mut dp, mut var, mut bub, mut prof) = (
        BatchMeans::default(),
        BatchMeans::default(),
        BatchMeans::default(),
        vec![0.0; nz],
    );
    while m.time() < t1 {
        let r = m.step(t1 - m.time()).expect("step failed");
        dts.push(r.dt);
        cos.push(r.courant);
        gas_cos.push(r.gas_courant);
        outer += r.outer_iterations;
        dp.push(m.pressure_drop(), r.dt);
        let (v, b) = m.regime();
        var.push(v, r.dt);
        bub.push(b as f64, r.dt);
        for (p, a) in prof.iter_mut().zip(m.solids_profile()) {
            *p += a * r.dt;
        }
    }
    let cpu = cpu_seconds() - c0;
    let (steps1, rej1) = m.step_counts();
    let steps = steps1 - steps0;
    let tim = m.timings();
    let span = t1 - t0;
    for p in prof.iter_mut() {
        *p /= span;
    }
    Row {
        cpu_per_sim: cpu / span,
        updates_per_cpu: (steps * nx * nz) as f64 / cpu.max(1e-9),
        dt_mean: span / steps as f64,
        // The last step is cut to end at t1: not a step the policy chose.
        dt_min: dts[..dts.len().saturating_sub(1).max(1)]
            .iter()
            .cloned()
            .fold(f64::INFINITY, f64::min),
        courant_mean: cos.iter().sum::<f64>() / cos.len() as f64,
        gas_courant_mean: gas_cos.iter().sum::<f64>() / gas_cos.len() as f64,
        outer_per_step: outer as f64 / steps as f64,
        rejected: rej1 - rej0,
        height: m.bed_height_of(&prof),
        dp_mean: dp.mean(),
        dp_std: dp.std_dev(),
        dp_std_10ms: dp.binned(0.01).std_dev(),
        dp_std_error: dp.std_dev_and_error(span.round().max(2.0) as usize).1,
        variance: var.mean(),
        bubbles: bub.mean(),
        breakdown: [
            tim.closures - tim0.closures,
            tim.momentum - tim0.momentum,
            tim.pressure - tim0.pressure,
            tim.volume_fraction - tim0.volume_fraction,
            tim.granular_temperature - tim0.granular_temperature,
        ],
    }
}

fn main() {
    let args = Args::from_env();
    let get = |k: &str| args.text(k);
    let quick = args.flag("--quick");
    let reference = args.flag("--reference");
    let t0: f64 = args.value("--t0", if quick { 1.0 } else { 5.0 });
    let t1: f64 = args.value("--t1", if quick { 2.0 } else { 15.0 });
    // Every knob defaults to the model's own default.
    let bed = TwoFluidConfig::bubbling_bed();
    let tol: f64 = args.value("--tolerance", bed.outer.tolerance);
    let courant: f64 = args.value("--courant", bed.time_step.courant_target);
    let gas_courant: f64 = args.value("--gas-courant", bed.time_step.gas_courant_target);
    let closures = match get("--closures").as_deref() {
        None => bed.outer.closure_update,
        Some("solids-pressure") => ClosureUpdate::SolidsPressureOnly,
        Some("drag-and-solids-pressure") => ClosureUpdate::DragAndSolidsPressure,
        Some("every") => ClosureUpdate::EveryIteration,
        Some(other) => panic!(
            "--closures: 'every', 'drag-and-solids-pressure' or 'solids-pressure', got '{other}'"
        ),
    };
    let defaults = bed.outer;
    let dp_tol: f64 = args.value("--dp-tolerance", defaults.pressure_change_tolerance);
    let theta_tol: f64 = args.value("--theta-tolerance", defaults.theta_tolerance);
    let pressure_tol: f64 = args.value("--pressure-tolerance", defaults.pressure_tolerance);
    let vf_tol: f64 = args.value(
        "--volume-fraction-tolerance",
        defaults.volume_fraction_tolerance,
    );
    let max_iterations: usize = args.value("--max-iterations", defaults.max_iterations);
    let scheme_option = |key: &str| match get(key).as_deref() {
        None => bed.time_step.momentum_scheme,
        Some("bdf2") => MomentumTimeScheme::Bdf2,
        Some("euler") => MomentumTimeScheme::ImplicitEuler,
        Some(other) => {
            eprintln!("{key}: 'euler' or 'bdf2', got '{other}'");
            std::process::exit(2)
        }
    };
    let scheme = scheme_option("--momentum-scheme");
    let sweep_order = match get("--sweep-order").as_deref() {
        None => defaults.momentum_sweep_order,
        Some("row-jacobi") => SweepOrder::RowJacobi,
        Some("gauss-seidel") => SweepOrder::GaussSeidel,
        Some(other) => {
            eprintln!("--sweep-order: 'row-jacobi' or 'gauss-seidel', got '{other}'");
            std::process::exit(2)
        }
    };
    let pressure_backend = match get("--pressure-backend").as_deref() {
        None => bed.pressure_backend,
        Some("cycles") => solver::linear::Backend::MultigridCyclesCg,
        Some("mg-pcg") => solver::linear::Backend::MultigridCg,
        Some(other) => {
            eprintln!("--pressure-backend: 'cycles' or 'mg-pcg', got '{other}'");
            std::process::exit(2)
        }
    };
    let reference_scheme = scheme_option("--reference-momentum-scheme");
    let knobs = Knobs {
        courant,
        gas_courant,
        tol,
        closures,
        dp_tol,
        theta_tol,
        pressure_tol,
        vf_tol,
        max_iterations,
        skip_freeboard: !args.flag("--solve-freeboard"),
        full_stress: args.flag("--transpose-stress"),
        iteration_target: args.optional("--iteration-target"),
        seed: args.value("--seed", 1),
        scheme,
        sweep_order,
        pressure_backend,
    };
    let freeboard_ratio = args.flag("--freeboard-ratio");
    let runs: usize = args.value("--runs", if quick { 1 } else { 3 });
    let meshes = args.meshes(
        "--meshes",
        if quick {
            "20x84,40x167"
        } else {
            "20x84,40x167,80x334"
        },
    );
    println!("two-fluid bench: scene A bed, planar, t in [{t0}, {t1}] s, median of {runs} run(s), one thread, outer tolerance {tol:e} (pressure change {dp_tol:e}), pressure solves to {pressure_tol:e}, volume-fraction solves to {vf_tol:e}, Courant target {courant} (solids) / {gas_courant} (gas), closures {closures:?}, momentum {scheme:?} (reference {reference_scheme:?})");
    println!("OpenFOAM twoPhaseEulerFoam on this kind of machine (cases.md): 13.1 CPU-s/s (noise), 18.4 (3x jet) at 40x167; target <= 1.3 and >= 1e6 cell-updates/CPU-s");
    println!(
        "{:>8} {:>6} | {:>8} {:>10} | {:>8} {:>8} {:>5} {:>5} {:>6} {:>4} | {:>6} {:>7} {:>11} {:>8} {:>5} | {:>5} | breakdown % (clos mom p alpha theta) | valid",
        "mesh", "row", "CPU-s/s", "upd/CPU-s", "dt mean", "dt min", "Co", "Co_g", "outer", "rej", "H [m]", "dP [Pa]", "dP std [Pa]", "var a_s", "bub", "B/cell"
    );
    let triggers: Vec<Trigger> = args
        .list("--rows", "noise,jet3x")
        .iter()
        .map(|r| match r.as_str() {
            "noise" => Trigger::Noise,
            "jet3x" => Trigger::Jet3,
            other => {
                eprintln!("--rows: 'noise' or 'jet3x', got '{other}'");
                std::process::exit(2)
            }
        })
        .collect();
    let reference_tol: f64 = args.value("--reference-tolerance", REFERENCE_TOLERANCE);
    let reference_dp_tol: f64 = args.value("--reference-dp-tolerance", REFERENCE_DP_TOLERANCE);
    for &(nx, nz) in &meshes {
        for &trigger in &triggers {
            let mut rows: Vec<Row> = (0..runs)
                .map(|_| run(nx, nz, trigger, knobs, t0, t1))
                .collect();
            rows.sort_by(|a, b| a.cpu_per_sim.partial_cmp(&b.cpu_per_sim).unwrap());
            let r = &rows[rows.len() / 2];
            let valid = if reference {
                let fine = Knobs {
                    courant: 0.1,
                    gas_courant: 0.1,
                    tol: reference_tol,
                    closures: ClosureUpdate::EveryIteration,
                    dp_tol: reference_dp_tol,
                    theta_tol: defaults.theta_tolerance,
                    pressure_tol: REFERENCE_PRESSURE_TOLERANCE,
                    vf_tol: defaults.volume_fraction_tolerance,
                    max_iterations: REFERENCE_MAX_ITERATIONS,
                    skip_freeboard: true,
                    full_stress: knobs.full_stress,
                    iteration_target: None,
                    seed: knobs.seed,
                    scheme: reference_scheme,
                    sweep_order: knobs.sweep_order,
                    pressure_backend: knobs.pressure_backend,
                };
                let rf = run(nx, nz, trigger, fine, t0, t1);
                let ok = (r.height - rf.height).abs() <= 0.02 * rf.height
                    && (r.dp_std - rf.dp_std).abs() <= 0.2 * rf.dp_std;
                // How many sampling errors apart the two dP stds are.
                let sigmas = (r.dp_std - rf.dp_std).abs() / r.dp_std_error.hypot(rf.dp_std_error);
                format!(
                    "{} (Co 0.1: H {:.4}, dP std {:.1} +- {:.1}, here {:.1} +- {:.1}: {:.1} sampling errors apart; 10-ms dP std {:.1} here, {:.1} at Co 0.1)",
                    if ok { "yes" } else { "NO" },
                    rf.height,
                    rf.dp_std,
                    rf.dp_std_error,
                    r.dp_std,
                    r.dp_std_error,
                    sigmas,
                    r.dp_std_10ms,
                    rf.dp_std_10ms
                )
            } else {
                "not checked (--reference)".into()
            };
            let valid = if freeboard_ratio {
                // The same row solving every row, measured in the same run.
                let full = Knobs {
                    skip_freeboard: false,
                    ..knobs
                };
                let rf = run(nx, nz, trigger, full, t0, t1);
                format!(
                    "{valid}; every row solved: {:.2} CPU-s/s, {:.2} outer/step (skip saves x{:.2})",
                    rf.cpu_per_sim,
                    rf.outer_per_step,
                    rf.cpu_per_sim / r.cpu_per_sim
                )
            } else {
                valid
            };
            let total: f64 = r.breakdown.iter().sum::<f64>().max(1e-12);
            // State + old state + closures + face systems, per cell (8 bytes each).
            let bytes = bytes_per_cell(nx, nz);
            println!(
                "{:>8} {:>6} | {:>8.2} {:>10.3e} | {:>8.2e} {:>8.2e} {:>5.2} {:>5.2} {:>6.2} {:>4} | {:>6.4} {:>7.1} {:>11} {:>8.2e} {:>5.2} | {:>5} | {:>4.0} {:>4.0} {:>4.0} {:>4.0} {:>4.0} | {valid}",
                format!("{nx}x{nz}"),
                if trigger == Trigger::Noise { "noise" } else { "jet3x" },
                r.cpu_per_sim,
                r.updates_per_cpu,
                r.dt_mean,
                r.dt_min,
                r.courant_mean,
                r.gas_courant_mean,
                r.outer_per_step,
                r.rejected,
                r.height,
                r.dp_mean,
                format!("{:.1} +- {:.1}", r.dp_std, r.dp_std_error),
                r.variance,
                r.bubbles,
                bytes,
                100.0 * r.breakdown[0] / total,
                100.0 * r.breakdown[1] / total,
                100.0 * r.breakdown[2] / total,
                100.0 * r.breakdown[3] / total,
                100.0 * r.breakdown[4] / total,
            );
        }
    }
}

/// Outer-iteration tolerances of the Courant-0.1 reference run (volume
/// fraction and gas residual; pressure change): tighter than the defaults,
/// since at Courant 0.1 the dP std still moved by ~10 % between the former
/// defaults 1e-3 / 3e-4 and these (docs/two-fluid.md "Run time"), and its
/// iteration limit, so that the slower convergence to them is not paid in
/// rejected steps.
const REFERENCE_TOLERANCE: f64 = 1e-4;
const REFERENCE_DP_TOLERANCE: f64 = 3e-5;
const REFERENCE_MAX_ITERATIONS: usize = 30;
/// The reference's pressure-correction solves: 1e-2 of their initial
/// residual, the tolerance its runs were first made with (with outer
/// tolerances of 1e-4 the outer iterations converge the pressure anyway).
const REFERENCE_PRESSURE_TOLERANCE: f64 = 1e-2;

/// Resident field storage of the model per cell [bytes]
/// (solver::two_fluid::memory::estimated_bytes, one solid).
fn bytes_per_cell(nx: usize, nz: usize) -> usize {
    let n = (nx * nz) as u64;
    (solver::two_fluid::memory::estimated_bytes(n, 1) / n) as usize
}
