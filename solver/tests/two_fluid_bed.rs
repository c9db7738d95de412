//! Short bubbling-bed runs through the full two-fluid step: solids mass
//! conserved to round-off (outflow from the face fluxes, nothing clipped),
//! volume fractions bounded every step, the gas volume balance below the
//! outer-iteration tolerance; three solid phases in one bed; a zero-gravity
//! closed box of three phases stays at rest.

use solver::two_fluid::{InitialState, Inlet, SolidPhase, TwoFluidConfig, TwoFluidModel};
use solver::{Boundaries, Geometry, Grid};

/// Scene A's bed on a coarse planar grid with a 3x off-centre jet over 10 %
/// of the distributor (cases.md trigger).
fn jet_bed(geometry: Geometry, nx: usize, nz: usize) -> TwoFluidModel {
    let bounds = match geometry {
        Geometry::Planar => Boundaries::column(),
        Geometry::Axisymmetric => Boundaries::axisymmetric_column(),
    };
    let lx = if geometry == Geometry::Planar {
        0.1
    } else {
        0.05
    };
    let grid = Grid::uniform(geometry, nx, nz, lx, 0.5, bounds).unwrap();
    let mut cfg = TwoFluidConfig::bubbling_bed();
    cfg.inlet = Some(Inlet::with_jet(0.1417, nx, 0.25, 0.1, 3.0));
    let init = InitialState::layered(&grid, &[0.4164], 0.247, 1e-4);
    TwoFluidModel::new(grid, cfg, init).unwrap()
}

fn check_run(model: &mut TwoFluidModel, t_end: f64) {
    let alpha_max = model.config().alpha_max;
    let tol = model.config().outer.tolerance;
    let mut worst_mixture: f64 = 0.0;
    while model.time() < t_end {
        let gas_before = model.state().alpha[0].clone();
        let rep = model.step(t_end - model.time()).unwrap();
        // The gas volume balance of the accepted step, from the state and the
        // gas fluxes: a_g^{n+1} - a_g^n + dt/V sum_out F_g.
        let m = model.mesh();
        let (fx, fz) = model.volume_fluxes(0);
        let mut worst: f64 = 0.0;
        for k in 0..m.nz {
            for i in 0..m.nx {
                let c = m.cell(i, k);
                let out = fx[m.xface(i + 1, k)] - fx[m.xface(i, k)] + fz[m.zface(i, k + 1)]
                    - fz[m.zface(i, k)];
                let r = model.state().alpha[0][c] - gas_before[c] + rep.dt / m.volume[c] * out;
                worst = worst.max(r.abs());
            }
        }
        assert!(
            (worst - rep.gas_residual).abs() <= 1e-9 + 1e-6 * worst,
            "reported gas residual {:e}, recomputed {worst:e}",
            rep.gas_residual
        );
        worst_mixture = worst_mixture.max(worst);
        assert!(worst < tol, "gas volume balance {worst:e} above tolerance");
        let st = model.state();
        for c in 0..st.pressure.len() {
            let sum: f64 = (1..st.n_phases()).map(|k| st.alpha[k][c]).sum();
            assert!(
                sum < alpha_max && st.alpha.iter().skip(1).all(|a| a[c] >= 0.0),
                "bounds broken in cell {c}"
            );
        }
    }
    let (steps, rejected) = model.step_counts();
    for s in 0..model.config().n_solids() {
        let mb = model.mass_balance(s);
        let per_second = mb.relative_error() / model.time();
        println!(
            "phase {s}: M0 {:.6e} kg, dM {:.3e}, outflow {:.3e}, |dM + out|/M0 per s {per_second:.2e}; {steps} steps, {rejected} rejected, worst mixture residual {worst_mixture:.2e}",
            mb.initial,
            mb.current - mb.initial,
            mb.outflow
        );
        assert!(
            per_second <= 1e-10,
            "solids mass not conserved: {per_second:e} per simulated second"
        );
    }
}

#[test]
fn planar_jet_bed_conserves_mass_and_stays_bounded() {
    let mut model = jet_bed(Geometry::Planar, 20, 84);
    check_run(&mut model, 0.4);
    // The bed is supported: the pressure drop is close to W/A (2498 Pa) once fluidized.
    let dp = model.pressure_drop();
    println!(
        "planar bed dP {dp:.1} Pa, bed height {:.4} m",
        model.bed_height()
    );
    assert!((dp - 2498.0).abs() < 0.15 * 2498.0, "dP {dp}");
}

#[test]
fn axisymmetric_jet_bed_conserves_mass_and_stays_bounded() {
    let mut model = jet_bed(Geometry::Axisymmetric, 10, 84);
    check_run(&mut model, 0.3);
}

/// Scene E's three solid phases (rho 843), on a coarse grid.
fn three_phases() -> Vec<SolidPhase> {
    [
        ("dropped", 712.3e-6),
        ("wall", 364.4e-6),
        ("fines", 69.2e-6),
    ]
    .iter()
    .map(|(n, d)| SolidPhase {
        name: n.to_string(),
        density: 843.0,
        diameter: *d,
        restitution: 0.9,
    })
    .collect()
}

#[test]
fn three_solid_phases_in_one_bed() {
    let grid = Grid::uniform(Geometry::Planar, 12, 60, 0.086, 0.5, Boundaries::column()).unwrap();
    let mut cfg = TwoFluidConfig::bubbling_bed();
    cfg.gas.density = 4.93;
    cfg.solids = three_phases();
    cfg.inlet = Some(Inlet {
        superficial_velocity: 0.1965,
        profile: None,
    });
    let init = InitialState::layered(&grid, &[0.6158 * 0.8, 0.0137, 0.00039], 0.2, 1e-4);
    let mut model = TwoFluidModel::new(grid, cfg, init).unwrap();
    check_run(&mut model, 0.2);
}

#[test]
fn zero_gravity_closed_box_stays_at_rest() {
    let grid = Grid::uniform(Geometry::Planar, 16, 16, 0.4, 0.4, Boundaries::closed_box()).unwrap();
    let mut cfg = TwoFluidConfig::bubbling_bed();
    cfg.gravity = 0.0;
    cfg.inlet = None;
    cfg.gas.density = 22.1;
    cfg.gas.viscosity = 1.427e-5;
    cfg.solids = [523e-6, 1176e-6, 1751e-6]
        .iter()
        .map(|d| SolidPhase {
            name: format!("d{d}"),
            density: 843.0,
            diameter: *d,
            restitution: 0.9,
        })
        .collect();
    let init = InitialState::layered(&cfg_grid(), &[0.00453, 0.1943, 0.31], 1.0, 1e-4);
    let mut model = TwoFluidModel::new(grid, cfg, init).unwrap();
    model.advance_to(0.5).unwrap();
    let st = model.state();
    for k in 0..st.n_phases() {
        let umax = st.u[k]
            .iter()
            .chain(&st.w[k])
            .fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(umax < 1e-9, "phase {k} moves: {umax:e} m/s");
        if k > 0 {
            // Uniform to 1e-9 (a_s 0.005-0.31). The Theta solve stops at a
            // relative residual of outer.theta_solver_tolerance, and its
            // Gauss-Seidel ordering leaves Theta uniform only to that level;
            // the largest a_s deviation at t = 0.5 s scales with it: below
            // 1e-12 at 1e-9, 4.5e-12 at 1e-6, 2.2e-10 at the default 1e-4.
            let a0 = st.alpha[k][0];
            assert!(
                st.alpha[k].iter().all(|a| (a - a0).abs() < 1e-9),
                "phase {k} not uniform: {:e}",
                st.alpha[k]
                    .iter()
                    .fold(0.0f64, |m, a| m.max((a - a0).abs()))
            );
        }
    }
}

fn cfg_grid() -> Grid {
    Grid::uniform(Geometry::Planar, 16, 16, 0.4, 0.4, Boundaries::closed_box()).unwrap()
}

/// Skipping the solids-free freeboard (solids_region) solves the same bed:
/// the rows above the live ones keep their solids fractions (zero, or traces
/// below EMPTY) bit for bit every step, the
/// freeboard's solids velocities are really left alone, bit for bit (so
/// the skip acted, and the sweeps solve the gas alone there),
/// and the state matches a run that solves every row (a_s to 1e-8, p to
/// 1e-6 of the bed weight, the gas velocity to 1e-5 m/s: the freeboard gas no
/// longer feels the ALPHA_FLOOR drag of absent solids), with the same steps
/// and outer iterations.
#[test]
fn skipping_the_solids_free_freeboard_solves_the_same_bed() {
    use solver::two_fluid::solids_region::solids_rows;
    use solver::two_fluid::volume_fraction::EMPTY;
    let base = jet_bed(Geometry::Planar, 20, 84);
    let (grid, cfg) = (base.grid().clone(), base.config().clone());
    // The bed, and traces below EMPTY in the freeboard (rows 60-69, the bed
    // surface lies in row 41), as the spray of a bubbling bed leaves them:
    // they send nothing, so the skip leaves them out of the live rows.
    let mut init = InitialState::layered(&grid, &[0.4164], 0.247, 1e-4);
    for (c, a) in init.alpha_s[0]
        .iter_mut()
        .enumerate()
        .skip(60 * 20)
        .take(10 * 20)
    {
        *a = 0.5 * EMPTY * 10f64.powi(-((c % 7) as i32) * 40);
    }
    let mut skip = TwoFluidModel::new(grid.clone(), cfg.clone(), init.clone()).unwrap();
    let mut full = {
        let mut cfg = cfg;
        cfg.outer.skip_solids_free_rows = false;
        TwoFluidModel::new(grid, cfg, init).unwrap()
    };
    assert!(skip.config().outer.skip_solids_free_rows, "default is on");
    let (nx, nz) = (skip.mesh().nx, skip.mesh().nz);
    let t_end = 0.3;
    let mut skipped_rows = 0;
    let mut steps_with_traces = 0;
    while skip.time() < t_end {
        let rows = solids_rows(nx, nz, &skip.state().alpha[1..]);
        let above = skip.state().alpha[1][rows.min(nz) * nx..].to_vec();
        assert!(above.iter().all(|v| *v < EMPTY), "live rows {rows}");
        steps_with_traces += usize::from(above.iter().any(|v| *v != 0.0));
        // The solids' face velocities of the rows not solved: x-faces of
        // the rows from `rows` up, z-faces above row `rows`.
        let kept_u = skip.state().u[1][rows.min(nz) * (nx + 1)..].to_vec();
        let kept_w = skip.state().w[1][(rows + 1).min(nz + 1) * nx..].to_vec();
        skip.step(t_end - skip.time()).unwrap();
        let same = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
        assert!(
            same(&skip.state().u[1][rows.min(nz) * (nx + 1)..], &kept_u)
                && same(&skip.state().w[1][(rows + 1).min(nz + 1) * nx..], &kept_w),
            "solids velocities above the live rows ({rows}) changed at t = {}",
            skip.time()
        );
        // Nothing reached or left the rows that were not solved (they hold
        // zeros or traces below EMPTY, which send nothing).
        let a = &skip.state().alpha[1];
        assert!(
            a[rows.min(nz) * nx..]
                .iter()
                .zip(&above)
                .all(|(v, was)| v.to_bits() == was.to_bits()),
            "solids above the live rows ({rows}) changed at t = {}",
            skip.time()
        );
        skipped_rows = skipped_rows.max(nz - rows);
    }
    full.advance_to(t_end).unwrap();
    let steps = skip.step_counts().0;
    println!("steps with traces below EMPTY above the live rows: {steps_with_traces} of {steps}");
    assert_eq!(
        steps_with_traces, steps,
        "the traces stay above the live rows"
    );
    assert!(skipped_rows > nz / 3, "only {skipped_rows} rows skipped");
    assert_eq!(skip.step_counts(), full.step_counts());
    assert_eq!(
        skip.timings().outer_iterations,
        full.timings().outer_iterations
    );
    let (s, f) = (skip.state(), full.state());
    let worst = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    let d_alpha = worst(&s.alpha[1], &f.alpha[1]);
    let d_p = worst(&s.pressure, &f.pressure);
    let d_ug = worst(&s.w[0], &f.w[0]);
    println!("skip vs full at t = {t_end}: |d a_s| {d_alpha:.2e}, |d p| {d_p:.2e} Pa, |d w_g| {d_ug:.2e} m/s");
    assert!(d_alpha <= 1e-8, "a_s differs by {d_alpha:e}");
    assert!(d_p <= 1e-6 * 2498.0, "p differs by {d_p:e} Pa");
    // The gas in the freeboard no longer feels the floor drag of absent solids.
    assert!(d_ug <= 1e-5, "w_g differs by {d_ug:e} m/s (U0 0.14 m/s)");
    // The top row's solids velocity: never solved with the skip (still at
    // rest), drag-dominated (falling) without it.
    let top = skip.mesh().zface(nx / 2, nz - 1);
    assert_eq!(s.w[1][top], 0.0);
    assert!(f.w[1][top] < 0.0, "full run's top-row w_s {}", f.w[1][top]);
}

/// The column's momentum balance, time-averaged: the distributor and the
/// side walls together carry the bed's buoyant weight, dP + wall support =
/// (rho_s - rho_g) g a_s H. With the 3x jet the solids circulate, rising in
/// the jet and sliding down the walls, and the walls carry about 1 % of the
/// weight, which the distributor's dP then lacks (docs/two-fluid.md, the
/// jets' dP). Measured on 10 x 42 over t in [1, 4] s: dP 2474.7 Pa, wall
/// support 23.9 Pa, sum 2498.7 Pa against 2497.0 Pa.
#[test]
fn distributor_and_walls_together_carry_the_weight_of_a_jetted_bed() {
    let mut m = jet_bed(Geometry::Planar, 10, 42);
    let cfg = m.config().clone();
    let weight = (cfg.solids[0].density - cfg.gas.density) * cfg.gravity * 0.4164 * 0.247;
    m.advance_to(1.0).unwrap();
    let (mut dp, mut wall, mut span) = (0.0, 0.0, 0.0);
    while m.time() < 4.0 - 1e-12 {
        let r = m.step(4.0 - m.time()).unwrap();
        dp += m.pressure_drop() * r.dt;
        wall += m.wall_support() * r.dt;
        span += r.dt;
    }
    let (dp, wall) = (dp / span, wall / span);
    let balance = (dp + wall - weight) / weight;
    println!("dP {dp:.1} + wall {wall:.1} Pa against W/A {weight:.1} Pa: {balance:.2e}");
    assert!(
        balance.abs() < 2e-3,
        "dP {dp:.1} + wall {wall:.1} Pa against W/A {weight:.1} Pa: {balance:.2e}"
    );
    // The walls carry a measurable share, and it is what dP misses.
    assert!(wall > 4e-3 * weight, "wall support {wall:.1} Pa");
    assert!(balance.abs() < 0.25 * (dp - weight).abs() / weight);
}

/// Advancing in fixed windows shorter than a few steps (an FMU with a fixed
/// communication step, a fixed exchange step) costs about what one long
/// advance does: the step after one cut short at a window's end grows from
/// the policy's proposal (TimeStepPolicy::next_after_cut) instead of
/// growing back from the cut one 1.15x at a time, which had made 10-ms
/// windows take 3.1x the steps on scene A 20 x 84.
#[test]
fn fixed_windows_cost_about_what_one_advance_does() {
    let t_end = 0.4;
    let mut one = jet_bed(Geometry::Planar, 20, 84);
    one.advance_to(t_end).unwrap();
    let mut windowed = jet_bed(Geometry::Planar, 20, 84);
    let window = 0.01;
    let n = (t_end / window).round() as usize;
    for k in 1..=n {
        windowed.advance_to(k as f64 * window).unwrap();
    }
    let (s1, _) = one.step_counts();
    let (sw, _) = windowed.step_counts();
    let (o1, ow) = (
        one.timings().outer_iterations,
        windowed.timings().outer_iterations,
    );
    println!("one advance: {s1} steps, {o1} outer iterations; {n} windows of 10 ms: {sw} steps, {ow} outer iterations");
    // At most one extra (cut) step per window.
    assert!(sw <= s1 + n, "{sw} steps against {s1} + {n} windows");
    assert!(
        (ow as f64) <= 1.5 * o1 as f64,
        "{ow} outer iterations against {o1}"
    );
}
