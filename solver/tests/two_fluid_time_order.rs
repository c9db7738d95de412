//! Order in time of the momentum equations' transient term
//! (`time_step.momentum_scheme`): the spin-up of a gas-only lid-driven
//! cavity (Re = 100, 16 x 16, from rest to t = 0.2 s) at constant dt, each
//! run against the same mesh at dt / 16 with BDF2. The gas fraction is 1
//! everywhere, so the only time error is the momentum equations' (the outer
//! iterations are converged to 1e-10, far below it): implicit Euler must
//! show order 1, with the coefficients linearised once per step (the
//! default `ClosureUpdate::DragAndSolidsPressure`) as with every iteration,
//! and BDF2 order 2 (the default falls back to every iteration under it).

use solver::two_fluid::{ClosureUpdate, MomentumTimeScheme, TimeStepPolicy, TwoFluidModel};

mod common;

const N: usize = 16;
const T_END: f64 = 0.2;

/// The face velocities (u then w) at T_END with constant step `dt`.
fn spin_up((scheme, closures): (MomentumTimeScheme, ClosureUpdate), dt: f64) -> Vec<f64> {
    let (grid, mut cfg, init) = common::re100_cavity(N);
    cfg.outer.closure_update = closures;
    cfg.time_step = TimeStepPolicy {
        courant_target: 100.0,
        courant_max: 100.0,
        dt_initial: dt,
        dt_max: dt,
        growth: 1.0,
        momentum_scheme: scheme,
        ..Default::default()
    };
    cfg.outer.max_iterations = 200;
    cfg.outer.tolerance = 1e-10;
    cfg.outer.pressure_change_tolerance = 1e-10;
    cfg.outer.pressure_tolerance = 1e-10;
    let mut model = TwoFluidModel::new(grid, cfg, init).unwrap();
    let steps = (T_END / dt).round() as usize;
    for _ in 0..steps {
        let r = model.step(dt).unwrap();
        assert!(
            (r.dt - dt).abs() < 1e-15 * dt,
            "the step was not kept constant"
        );
    }
    assert_eq!(model.step_counts(), (steps, 0));
    let st = model.state();
    st.u[0].iter().chain(&st.w[0]).copied().collect()
}

fn max_difference(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn implicit_euler_is_first_and_bdf2_second_order_in_time() {
    let dts = [0.02, 0.01, 0.005];
    let lagged = ClosureUpdate::default();
    assert_eq!(lagged, ClosureUpdate::DragAndSolidsPressure);
    let euler = (MomentumTimeScheme::ImplicitEuler, lagged);
    let bdf2 = (MomentumTimeScheme::Bdf2, lagged);
    let reference = spin_up(bdf2, dts[2] / 16.0);
    for (scheme, order_min, order_max) in [
        (euler, 0.85, 1.3),
        (
            (
                MomentumTimeScheme::ImplicitEuler,
                ClosureUpdate::EveryIteration,
            ),
            0.85,
            1.3,
        ),
        (bdf2, 1.8, 2.5),
    ] {
        let errors: Vec<f64> = dts
            .iter()
            .map(|&dt| max_difference(&spin_up(scheme, dt), &reference))
            .collect();
        let orders: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
        let shown: Vec<String> = errors.iter().map(|e| format!("{e:.3e}")).collect();
        println!("{scheme:?}: max |u - u_ref| {shown:?} at dt {dts:?}, orders {orders:.2?}");
        for p in &orders {
            assert!(
                (order_min..=order_max).contains(p),
                "{scheme:?}: order {p:.2} outside [{order_min}, {order_max}]"
            );
        }
    }
    // BDF2 is also the more accurate at every dt here.
    for &dt in &dts {
        let e_euler = max_difference(&spin_up(euler, dt), &reference);
        let e_bdf2 = max_difference(&spin_up(bdf2, dt), &reference);
        assert!(
            e_bdf2 < e_euler,
            "dt {dt}: BDF2 {e_bdf2:e} against Euler {e_euler:e}"
        );
    }
}
