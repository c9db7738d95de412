//! Bad input to the two-fluid model is refused before the first step, with an
//! error naming the key.

use solver::two_fluid::{InitialState, Inlet, TwoFluidConfig, TwoFluidError, TwoFluidModel};
use solver::{Boundaries, Geometry, Grid};

fn grid() -> Grid {
    Grid::uniform(Geometry::Planar, 8, 20, 0.1, 0.5, Boundaries::column()).unwrap()
}

fn build(cfg: TwoFluidConfig, init: InitialState) -> Result<TwoFluidModel, TwoFluidError> {
    TwoFluidModel::new(grid(), cfg, init)
}

fn bed() -> InitialState {
    InitialState::layered(&grid(), &[0.4], 0.2, 1e-4)
}

fn key_of(e: TwoFluidError) -> String {
    match e {
        TwoFluidError::InvalidInput { key, .. } => key,
        other => panic!("expected an input error, got {other}"),
    }
}

#[test]
fn impossible_material_values_name_their_key() {
    type Mutation = Box<dyn Fn(&mut TwoFluidConfig)>;
    let cases: Vec<(&str, Mutation)> = vec![
        ("gas.density", Box::new(|c| c.gas.density = 0.0)),
        ("gas.viscosity", Box::new(|c| c.gas.viscosity = -1.8e-5)),
        (
            "solids[0].density",
            Box::new(|c| c.solids[0].density = f64::NAN),
        ),
        (
            "solids[0].diameter",
            Box::new(|c| c.solids[0].diameter = 0.0),
        ),
        (
            "solids[0].restitution",
            Box::new(|c| c.solids[0].restitution = 1.5),
        ),
        ("alpha_max", Box::new(|c| c.alpha_max = 1.0)),
        ("alpha_max", Box::new(|c| c.alpha_max = 0.0)),
        ("gravity", Box::new(|c| c.gravity = -9.81)),
        (
            "inlet.superficial_velocity",
            Box::new(|c| c.inlet.as_mut().unwrap().superficial_velocity = -0.1),
        ),
        (
            "time_step.dt_min / dt_initial / dt_max",
            Box::new(|c| c.time_step.dt_min = 1.0),
        ),
        (
            "time_step.courant_max",
            Box::new(|c| c.time_step.courant_max = 2.0),
        ),
        (
            "outer.pressure_relaxation",
            Box::new(|c| c.outer.pressure_relaxation = 0.0),
        ),
        (
            "outer.divergence_limit",
            Box::new(|c| c.outer.divergence_limit = 0.0),
        ),
    ];
    for (key, mutate) in cases {
        let mut cfg = TwoFluidConfig::bubbling_bed();
        mutate(&mut cfg);
        let err = build(cfg, bed())
            .err()
            .unwrap_or_else(|| panic!("{key}: accepted"));
        let got = key_of(err.clone());
        assert_eq!(got, key, "{err}");
        assert!(
            err.to_string().contains(key),
            "message does not name the key: {err}"
        );
    }
}

#[test]
fn impossible_initial_states_are_refused() {
    // Above a_max.
    let init = InitialState::layered(&grid(), &[0.7], 0.2, 1e-4);
    let e = build(TwoFluidConfig::bubbling_bed(), init).err().unwrap();
    assert_eq!(key_of(e.clone()), "initial.alpha_s", "{e}");
    assert!(e.to_string().contains("alpha_max"), "{e}");
    // Phase fractions summing above a_max (and above 1).
    let mut cfg = TwoFluidConfig::bubbling_bed();
    cfg.solids.push(cfg.solids[0].clone());
    let init = InitialState::layered(&grid(), &[0.5, 0.55], 0.2, 1e-4);
    let e = build(cfg, init).err().unwrap();
    assert!(e.to_string().contains("sum of solids fractions"), "{e}");
    // Negative fraction, negative Theta, wrong count.
    let mut init = bed();
    init.alpha_s[0][3] = -0.1;
    assert_eq!(
        key_of(build(TwoFluidConfig::bubbling_bed(), init).err().unwrap()),
        "initial.alpha_s[0]"
    );
    let mut init = bed();
    init.theta[0][3] = f64::INFINITY;
    assert_eq!(
        key_of(build(TwoFluidConfig::bubbling_bed(), init).err().unwrap()),
        "initial.theta[0]"
    );
    let init = InitialState {
        alpha_s: vec![],
        theta: vec![],
    };
    assert_eq!(
        key_of(build(TwoFluidConfig::bubbling_bed(), init).err().unwrap()),
        "initial.alpha_s"
    );
}

#[test]
fn grids_and_inlets_the_model_cannot_use() {
    // A single cell: no stencil.
    let g = Grid::uniform(Geometry::Planar, 1, 1, 0.1, 0.1, Boundaries::column()).unwrap();
    let init = InitialState::layered(&g, &[0.4], 1.0, 1e-4);
    assert_eq!(
        key_of(
            TwoFluidModel::new(g, TwoFluidConfig::bubbling_bed(), init)
                .err()
                .unwrap()
        ),
        "grid"
    );
    // A column without an inlet velocity.
    let mut cfg = TwoFluidConfig::bubbling_bed();
    cfg.inlet = None;
    assert_eq!(key_of(build(cfg, bed()).err().unwrap()), "inlet");
    // An inlet that would empty the column in one step.
    let mut cfg = TwoFluidConfig::bubbling_bed();
    cfg.inlet = Some(Inlet {
        superficial_velocity: 1e4,
        profile: None,
    });
    let e = build(cfg, bed()).err().unwrap();
    assert_eq!(key_of(e.clone()), "inlet.superficial_velocity");
    assert!(e.to_string().contains("sweep"), "{e}");
    // A profile of the wrong length.
    let mut cfg = TwoFluidConfig::bubbling_bed();
    cfg.inlet.as_mut().unwrap().profile = Some(vec![1.0; 3]);
    assert_eq!(key_of(build(cfg, bed()).err().unwrap()), "inlet.profile");
    // An inlet on a side wall.
    let b = Boundaries {
        west: solver::BoundaryKind::Inlet,
        ..Boundaries::column()
    };
    let g = Grid::uniform(Geometry::Planar, 8, 20, 0.1, 0.5, b).unwrap();
    let init = InitialState::layered(&g, &[0.4], 0.2, 1e-4);
    assert_eq!(
        key_of(
            TwoFluidModel::new(g, TwoFluidConfig::bubbling_bed(), init)
                .err()
                .unwrap()
        ),
        "grid.boundaries"
    );
}

#[test]
fn a_step_that_cannot_succeed_stops_with_a_diagnosis() {
    // An absurd dt_min makes the very first rejection fatal; the state is left
    // at the last accepted step.
    let mut cfg = TwoFluidConfig::bubbling_bed();
    cfg.outer.max_iterations = 1;
    cfg.time_step.dt_min = cfg.time_step.dt_initial * 0.9;
    let mut model = build(cfg, bed()).unwrap();
    let before = model.state().clone();
    let Err(err) = model.step(1.0) else {
        panic!("one outer iteration cannot converge, yet the step succeeded");
    };
    let msg = err.to_string();
    assert!(matches!(err, TwoFluidError::StepFailed { .. }), "{msg}");
    assert!(msg.contains("outer iterations did not converge"), "{msg}");
    assert_eq!(
        model.state(),
        &before,
        "a failed step must leave the last accepted state"
    );
    assert_eq!(model.time(), 0.0);
}

/// An attempt whose gas volume residual passes the divergence limit after
/// its second iteration is abandoned there (not after max_iterations), and
/// the step is retried smaller; here the limit is set so low that every
/// attempt counts as diverging, so the run stops with that diagnosis after
/// exactly two outer iterations per attempt.
#[test]
fn a_diverging_attempt_is_abandoned_at_once() {
    let mut cfg = TwoFluidConfig::bubbling_bed();
    cfg.outer.divergence_limit = 1e-300;
    cfg.time_step.dt_min = cfg.time_step.dt_initial * 0.3;
    let mut model = build(cfg, bed()).unwrap();
    let before = model.state().clone();
    let Err(err) = model.step(1.0) else {
        panic!("every attempt diverges by definition, yet the step succeeded");
    };
    let msg = err.to_string();
    assert!(matches!(err, TwoFluidError::StepFailed { .. }), "{msg}");
    assert!(msg.contains("outer iterations diverge"), "{msg}");
    // Attempts at dt_initial and dt_initial / 2; the next, dt_initial / 4,
    // falls below dt_min and is not made.
    assert_eq!(model.timings().outer_iterations, 2 * 2, "{msg}");
    assert_eq!(model.state(), &before);
}

#[test]
fn a_step_without_positive_room_is_refused() {
    let mut model = build(TwoFluidConfig::bubbling_bed(), bed()).unwrap();
    for bad in [0.0, -1.0, f64::NAN] {
        assert_eq!(key_of(model.step(bad).err().unwrap()), "dt_max");
    }
    assert_eq!(model.time(), 0.0);
}
