//! Homogeneous cooling through the full two-fluid step (physics.md 1.9):
//! a closed box of MGB at a_s = 0.4, Theta0 = 1e-2 m^2/s^2, no gravity, run to
//! 5 t_H with and without the drag sink of a gas at rest; the error at 5 t_H
//! must fall at order >= 0.9 in dt (backward Euler).

use solver::two_fluid::kinetic_theory::radial_distribution;
use solver::two_fluid::{
    drag, FrictionModel, InitialState, TimeStepPolicy, TwoFluidConfig, TwoFluidModel,
};
use solver::{Boundaries, Geometry, Grid};
use std::f64::consts::PI;

const ALPHA: f64 = 0.4;
const THETA0: f64 = 1e-2;

fn config(dt: f64, drag_sink: bool) -> TwoFluidConfig {
    let mut cfg = TwoFluidConfig::bubbling_bed();
    cfg.gravity = 0.0;
    cfg.inlet = None;
    cfg.friction = FrictionModel::None;
    if !drag_sink {
        // A vanishing gas viscosity and density switch the drag (and its sink) off.
        cfg.gas.viscosity = 1e-30;
        cfg.gas.density = 1e-30;
    }
    cfg.time_step = TimeStepPolicy {
        dt_initial: dt,
        dt_max: dt,
        dt_min: dt * 1e-3,
        growth: 1.0,
        ..Default::default()
    };
    cfg.outer.theta_tolerance = 1e-12;
    // A verification of the time discretisation: the Theta solves tight too
    // (1e-9, the former fixed value; 1e-12 sits at the round-off floor, the
    // outer test of 1e-12 then fails at the coarsest dt and the step is retried
    // smaller).
    cfg.outer.theta_solver_tolerance = 1e-9;
    cfg.outer.max_iterations = 50;
    cfg
}

fn run(dt: f64, t_end: f64, drag_sink: bool) -> f64 {
    let grid = Grid::uniform(Geometry::Planar, 4, 4, 0.01, 0.01, Boundaries::closed_box()).unwrap();
    let init = InitialState::layered(&grid, &[ALPHA], 1.0, THETA0);
    let mut model = TwoFluidModel::new(grid, config(dt, drag_sink), init).unwrap();
    model.advance_to(t_end).unwrap();
    let th = &model.state().theta[0];
    // Uniform state stays uniform and at rest.
    let spread =
        th.iter().cloned().fold(f64::MIN, f64::max) - th.iter().cloned().fold(f64::MAX, f64::min);
    assert!(
        spread <= 1e-8 * th[0],
        "Theta not uniform: spread {spread:e}"
    );
    for u in model.state().u.iter().chain(&model.state().w) {
        let umax = u.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(
            umax < 1e-9,
            "a uniform box must stay at rest, max |u| {umax:e}"
        );
    }
    th[0]
}

fn b_coefficient() -> f64 {
    let cfg = TwoFluidConfig::bubbling_bed();
    let ph = &cfg.solids[0];
    let g0 = radial_distribution(ALPHA, cfg.alpha_max);
    8.0 * (1.0 - ph.restitution.powi(2)) * ALPHA * g0 / (ph.diameter * PI.sqrt())
}

fn haff_time() -> f64 {
    let cfg = TwoFluidConfig::bubbling_bed();
    let ph = &cfg.solids[0];
    let g0 = radial_distribution(ALPHA, cfg.alpha_max);
    ph.diameter * PI.sqrt() / (4.0 * (1.0 - ph.restitution.powi(2)) * ALPHA * g0 * THETA0.sqrt())
}

fn orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

#[test]
fn haff_cooling_without_drag_converges_at_first_order() {
    let t_h = haff_time();
    // Consistency of the two closed forms of physics.md 1.9.
    assert!((b_coefficient() * THETA0.sqrt() * t_h - 2.0).abs() < 1e-12);
    let t_end = 5.0 * t_h;
    let exact = THETA0 / (1.0 + t_end / t_h).powi(2);
    let mut errors = Vec::new();
    for n in [20, 40, 80, 160] {
        let th = run(t_end / n as f64, t_end, false);
        errors.push((th - exact).abs() / exact);
    }
    let ord = orders(&errors);
    println!("Haff without drag: relative errors {errors:?}, orders {ord:?}");
    assert!(errors[3] < 0.04, "finest error {}", errors[3]);
    assert!(ord.iter().all(|o| *o >= 0.9), "orders {ord:?}");
}

#[test]
fn haff_cooling_with_drag_sink_converges_at_first_order() {
    let cfg = TwoFluidConfig::bubbling_bed();
    let ph = &cfg.solids[0];
    let tau_f = drag::relaxation_time(
        cfg.drag,
        1.0 - ALPHA,
        ph.density,
        cfg.gas.density,
        cfg.gas.viscosity,
        ph.diameter,
        0.0,
    );
    let a = 2.0 / tau_f;
    let b = b_coefficient();
    let t_end = 5.0 * haff_time();
    let exact = ((THETA0.powf(-0.5) + b / a) * (a * t_end / 2.0).exp() - b / a).powi(-2);
    let no_drag = THETA0 / 36.0;
    // The drag sink must matter at this scale, or the test would not test it.
    assert!(
        (exact - no_drag).abs() > 0.01 * exact,
        "drag sink negligible: {exact} vs {no_drag}"
    );
    let mut errors = Vec::new();
    for n in [20, 40, 80, 160] {
        let th = run(t_end / n as f64, t_end, true);
        errors.push((th - exact).abs() / exact);
    }
    let ord = orders(&errors);
    println!("Haff with drag: tau_F {tau_f:.4e} s, relative errors {errors:?}, orders {ord:?}");
    assert!(errors[3] < 0.04, "finest error {}", errors[3]);
    assert!(ord.iter().all(|o| *o >= 0.9), "orders {ord:?}");
}
