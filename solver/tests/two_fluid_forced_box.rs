//! Scene D's set-up in the solver alone: a closed box without gravity, two
//! solids side by side, pushed towards each other by a Lorentz-like force
//! q a_s E that follows a_s. The pressure range there is only the flow's own,
//! so the outer iterations' pressure-change test also takes the pressure the
//! forces can hold up across the box as its scale (model.rs,
//! pressure_scale). On scenes/attraction.toml (64 x 64, to t = 0.5 s) that
//! cut the rejected attempts from 105 of 1002 to 10 of 532; on this smaller
//! box the range alone already does well (5 of 103 against 2 of 98), so the
//! test guards the convergence of the forced box as a whole.

use solver::two_fluid::{InitialState, SolidPhase, TwoFluidConfig, TwoFluidModel};
use solver::{Boundaries, Geometry, Grid};

#[test]
fn a_forced_closed_box_without_gravity_converges_with_few_retries() {
    const T_END: f64 = 0.6;
    let n = 24;
    let grid = Grid::uniform(Geometry::Planar, n, n, 0.4, 0.4, Boundaries::closed_box()).unwrap();
    let mut cfg = TwoFluidConfig::bubbling_bed();
    cfg.gravity = 0.0;
    cfg.inlet = None;
    cfg.gas.density = 22.1;
    cfg.gas.viscosity = 1.427e-5;
    let phase = |name: &str| SolidPhase {
        name: name.into(),
        density: 843.0,
        diameter: 500e-6,
        restitution: 0.9,
    };
    cfg.solids = vec![phase("left"), phase("right")];
    // Left half phase 1, right half phase 2, a_s = 0.25 each.
    let left: Vec<f64> = (0..n * n)
        .map(|c| if c % n < n / 2 { 0.25 } else { 0.0 })
        .collect();
    let right: Vec<f64> = left.iter().map(|a| 0.25 - a).collect();
    let init = InitialState {
        alpha_s: vec![left, right],
        theta: vec![vec![1e-4; n * n]; 2],
    };
    let mut model = TwoFluidModel::new(grid, cfg, init).unwrap();
    // A Lorentz-like force towards the centre line, q a_s E with the charge
    // and field of scene D (q = 0.1 C/m^3 of the 0.25 layer, E ~ 5e4 V/m:
    // 5 kN/m^3 in the initial halves), following a_s as the orchestrator's
    // exchange does: updated before every step from the face volume fraction.
    let f_full = 5e3 / 0.25;
    let (nxf, nzf) = (model.mesh().n_xfaces(), model.mesh().n_zfaces());
    let zero = vec![0.0; nzf];
    let mut fx = vec![0.0; nxf];
    while model.time() < T_END {
        for (s, sign) in [(0, 1.0), (1, -1.0)] {
            let a = &model.state().alpha[s + 1];
            for k in 0..n {
                for i in 1..n {
                    let face_alpha = 0.5 * (a[k * n + i - 1] + a[k * n + i]);
                    fx[k * (n + 1) + i] = sign * f_full * face_alpha;
                }
            }
            model.set_external_force(s, &fx, &zero).unwrap();
        }
        model.step(T_END - model.time()).unwrap();
    }
    let (steps, rejected) = model.step_counts();
    println!("forced box: {steps} steps, {rejected} rejected to t = {T_END} s");
    assert!(
        rejected * 20 <= steps,
        "{rejected} of {steps} steps rejected (more than 5 %)"
    );
}
