//! A quick look at scene A (planar): MGB at a_s 0.4164 to 0.247 m in a
//! 0.1 x 0.5 m column, U0 = 0.1417 m/s. Prints the step statistics.
//! `cargo run -p solver --release --example bubbling_bed -- NX NZ T_END`

use solver::two_fluid::{InitialState, TwoFluidConfig, TwoFluidModel};
use solver::{Boundaries, Geometry, Grid};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let nx: usize = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(40);
    let nz: usize = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(167);
    let t_end: f64 = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(1.0);
    let grid = Grid::uniform(Geometry::Planar, nx, nz, 0.1, 0.5, Boundaries::column()).unwrap();
    let mut cfg = TwoFluidConfig::bubbling_bed();
    let env = |k: &str| std::env::var(k).ok().map(|v| v.parse::<f64>().unwrap());
    if let Some(v) = env("TOL") {
        cfg.outer.tolerance = v;
    }
    if let Some(v) = env("THTOL") {
        cfg.outer.theta_tolerance = v;
    }
    if let Some(v) = env("MAXIT") {
        cfg.outer.max_iterations = v as usize;
    }
    if std::env::var("GS_SWEEPS").is_ok() {
        cfg.outer.momentum_sweep_order = solver::two_fluid::SweepOrder::GaussSeidel;
    }
    if let Some(v) = env("SWEEPS") {
        cfg.outer.momentum_sweeps = v as usize;
    }
    if let Some(v) = env("THRELAX") {
        cfg.outer.theta_relaxation = v;
    }
    if let Some(v) = env("NCORR") {
        cfg.outer.pressure_correctors = v as usize;
    }
    if let Some(v) = env("DPTOL") {
        cfg.outer.pressure_change_tolerance = v;
    }
    if std::env::var("THETA_ALGEBRAIC").is_ok() {
        cfg.granular_temperature = solver::two_fluid::GranularTemperatureModel::Algebraic;
    }
    if std::env::var("CLOSURES_EVERY").is_ok() {
        cfg.outer.closure_update = solver::two_fluid::ClosureUpdate::EveryIteration;
    }
    if std::env::var("CLOSURES_SOLIDS_PRESSURE").is_ok() {
        cfg.outer.closure_update = solver::two_fluid::ClosureUpdate::SolidsPressureOnly;
    }
    if let Some(v) = env("GCO") {
        cfg.time_step.gas_courant_target = v;
    }
    if std::env::var("PS_SOLIDS_ONLY").is_ok() {
        cfg.outer.solids_pressure_response = solver::two_fluid::SolidsPressureResponse::SolidsOnly;
    }
    if std::env::var("TRANSPOSE").is_ok() {
        cfg.full_viscous_stress = true;
    }
    if std::env::var("BDF2").is_ok() {
        cfg.time_step.momentum_scheme = solver::two_fluid::MomentumTimeScheme::Bdf2;
    }
    if std::env::var("MOMENTUM_VANLEER").is_ok() {
        cfg.momentum_convection = solver::operators::Limiter::VanLeer;
    }
    if let Some(v) = env("ITTARGET") {
        cfg.time_step.iteration_target = Some(v as usize);
    }
    if std::env::var("NOSKIP").is_ok() {
        cfg.outer.skip_solids_free_rows = false;
    }
    if let Some(v) = env("DIVLIM") {
        cfg.outer.divergence_limit = v;
    }
    if let Some(v) = env("PRELAX") {
        cfg.outer.pressure_relaxation = v;
    }
    if let Some(v) = env("VFTOL") {
        cfg.outer.volume_fraction_tolerance = v;
    }
    if let Some(v) = env("THLIN") {
        cfg.outer.theta_solver_tolerance = v;
    }
    if let Some(v) = env("PTOL") {
        cfg.outer.pressure_tolerance = v;
    }
    match std::env::var("BACKEND").as_deref() {
        Ok("mgcg") => cfg.pressure_backend = solver::linear::Backend::MultigridCg,
        Ok("direct") => cfg.pressure_backend = solver::linear::Backend::Direct,
        Ok("mg") => cfg.pressure_backend = solver::linear::Backend::Multigrid,
        Ok("cycles") => cfg.pressure_backend = solver::linear::Backend::MultigridCyclesCg,
        Ok("galerkin") => cfg.pressure_backend = solver::linear::Backend::GalerkinCg,
        _ => {}
    }
    if let Some(v) = env("MUMAX") {
        cfg.frictional_viscosity.max_viscosity = v;
    }
    if std::env::var("SMOOTH").is_ok() {
        cfg.drag = solver::two_fluid::DragLaw::SmoothBlend;
    }
    if std::env::var("FRICTION_NONE").is_ok() {
        cfg.friction = solver::two_fluid::FrictionModel::None;
    }
    if let Some(f) = env("JET") {
        let mut p = vec![1.0; nx];
        for v in p.iter_mut().skip(nx / 4).take((nx / 10).max(1)) {
            *v = f;
        }
        cfg.inlet = Some(solver::two_fluid::Inlet {
            superficial_velocity: 0.1417,
            profile: Some(p),
        });
    }
    if let Some(v) = env("CO") {
        cfg.time_step.courant_target = v;
    }
    let mut init = InitialState::layered(&grid, &[0.4164], 0.247, 1e-4);
    if std::env::var("NOISE").is_ok() {
        init = init.with_noise(1, 0.01);
    }
    let mut model = TwoFluidModel::new(grid, cfg, init).unwrap();
    let start = Instant::now();
    // STATS_FROM: also report the cost from this time on (the developed bed).
    let stats_from = env("STATS_FROM");
    let mut from: Option<(Instant, f64, usize, usize, usize)> = None;
    let mut next = 0.05;
    // Steps whose next dt was set by growth, the solids' and the gas's Courant.
    let mut limit_counts = [0usize; 3];
    // Time integrals of dP and of the walls' support after STATS_FROM [Pa s].
    let (mut dp_int, mut wall_int, mut span_int) = (0.0, 0.0, 0.0);
    let mut dp_samples = solver::two_fluid::BatchMeans::default();
    // COSPIKE=C: report every step whose solids or gas Courant number
    // exceeds C, with where each phase's fastest face velocity sits.
    let spike = env("COSPIKE");
    while model.time() < t_end {
        if from.is_none() && stats_from.is_some_and(|t| model.time() >= t) {
            let (s, r) = model.step_counts();
            from = Some((
                Instant::now(),
                model.time(),
                s,
                r,
                model.timings().outer_iterations,
            ));
        }
        let rep = match model.step(t_end - model.time()) {
            Ok(r) => {
                if from.is_some() {
                    let p = model.config().time_step;
                    let by_s = r.courant / p.courant_target;
                    let by_g = r.gas_courant / p.gas_courant_target;
                    let i = if by_s.max(by_g) < 1.0 / p.growth {
                        0
                    } else if by_s >= by_g {
                        1
                    } else {
                        2
                    };
                    limit_counts[i] += 1;
                    dp_int += model.pressure_drop() * r.dt;
                    dp_samples.push(model.pressure_drop(), r.dt);
                    wall_int += model.wall_support() * r.dt;
                    span_int += r.dt;
                }
                r
            }
            Err(e) => {
                println!("FAILED: {e}");
                break;
            }
        };
        if spike.is_some_and(|c| rep.courant.max(rep.gas_courant) > c) {
            let st = model.state();
            println!(
                "spike t {:.4} dt {:.2e} Co {:.2} Co_g {:.2} it {}",
                model.time(),
                rep.dt,
                rep.courant,
                rep.gas_courant,
                rep.outer_iterations
            );
            for k in 0..st.n_phases() {
                let (i, kk, w) = where_max(&st.w[k], nx);
                let a = st.alpha[k][kk.min(nz - 1) * nx + i];
                println!(
                    "  phase {k}: max |u| at {:?}, max |w| at ({i}, {kk}, {w:.3}) alpha below {a:.2e}",
                    where_max(&st.u[k], nx + 1)
                );
            }
        }
        if model.time() >= next {
            next += 0.05;
            let st = model.state();
            let p_bottom: f64 = (0..nx).map(|i| st.pressure[i]).sum::<f64>() / nx as f64;
            let amax = st.alpha[1].iter().cloned().fold(0.0, f64::max);
            let mb = model.mass_balance(0);
            println!(
                "t {:.3} dt {:.2e} it {} rej {} lim {} Co {:.2} p_bot {:.1} amax {:.4} mass err {:.2e} thmax {:.2e}",
                model.time(),
                rep.dt,
                rep.outer_iterations,
                model.step_counts().1,
                rep.limited_cells,
                rep.courant,
                p_bottom,
                amax,
                mb.relative_error(),
                st.theta[0].iter().cloned().fold(0.0, f64::max)
            );
        }
    }
    let el = start.elapsed().as_secs_f64();
    let (steps, rej) = model.step_counts();
    println!(
        "{steps} steps, {rej} rejected, {el:.2} s wall, {:.2} s per simulated s",
        el / model.time()
    );
    println!("{:?}", model.timings());
    if let Some((t0, time0, s0, r0, it0)) = from {
        let (s, r) = model.step_counts();
        let span = model.time() - time0;
        println!(
            "from t {time0:.3}: {} steps, {} rejected, {:.2} outer iterations per step, mean dt {:.3e} s, {:.2} s wall per simulated s",
            s - s0,
            r - r0,
            (model.timings().outer_iterations - it0) as f64 / (s - s0) as f64,
            span / (s - s0) as f64,
            t0.elapsed().as_secs_f64() / span
        );
        println!(
            "time-averaged dP {:.1} Pa, wall support {:.1} Pa, sum {:.1} Pa",
            dp_int / span_int,
            wall_int / span_int,
            (dp_int + wall_int) / span_int
        );
        println!(
            "dP std {:.2} Pa per step, {:.2} Pa over 10-ms windows, {:.2} Pa over 50-ms windows",
            dp_samples.std_dev(),
            dp_samples.binned(0.01).std_dev(),
            dp_samples.binned(0.05).std_dev()
        );
        println!(
            "next dt set by: growth {}, solids Courant {}, gas Courant {}",
            limit_counts[0], limit_counts[1], limit_counts[2]
        );
    }
    println!(
        "final dP {:.1} Pa, bed height {:.4} m",
        model.pressure_drop(),
        model.bed_height()
    );
    let st = model.state();
    for k in 0..st.n_phases() {
        println!(
            "phase {k}: max |u| at {:?}, max |w| at {:?}",
            where_max(&st.u[k], nx + 1),
            where_max(&st.w[k], nx)
        );
    }
    let (i, kk, th) = where_max(&st.theta[0], nx);
    println!(
        "theta max {th:.3e} at ({i}, {kk}) alpha {:.3e}",
        st.alpha[1][kk * nx + i]
    );
    for k in (0..nz).step_by(10) {
        let a: f64 = (0..nx).map(|i| st.alpha[1][k * nx + i]).sum::<f64>() / nx as f64;
        let t: f64 = (0..nx).map(|i| st.theta[0][k * nx + i]).sum::<f64>() / nx as f64;
        println!("row {k}: mean alpha_s {a:.4} theta {t:.3e}");
    }
}

fn where_max(v: &[f64], nx1: usize) -> (usize, usize, f64) {
    let (j, m) =
        v.iter().enumerate().fold(
            (0, 0.0f64),
            |(j, m), (i, x)| if x.abs() > m { (i, x.abs()) } else { (j, m) },
        );
    (j % nx1, j / nx1, m)
}
