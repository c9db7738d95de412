//! The CFD shell through its CoSimUnit interface: exact landing on t + dt,
//! bit-exact state save/restore, bad input naming the key, the force input
//! on the faces, and the seeded trigger.

use fmu_cfd::{vr, CfdUnit};
use fmu_glue::{CoSimUnit, UnitError};

const NX: u64 = 6;
const NZ: u64 = 20;

fn get(u: &CfdUnit, r: u32, n: usize) -> Vec<f64> {
    let mut v = vec![0.0; n];
    u.get_float64(r, &mut v).unwrap();
    v
}

/// A small column (6 x 20 cells, 0.1 x 0.5 m, scene A's physics).
fn column(noise: f64) -> CfdUnit {
    column_with(noise, &[])
}

/// [`column`] with the boolean parameters `flags` (value reference, value)
/// set before initialization.
fn column_with(noise: f64, flags: &[(u32, bool)]) -> CfdUnit {
    let mut u = CfdUnit::default();
    u.set_uint64(vr::NX, NX).unwrap();
    u.set_uint64(vr::NZ, NZ).unwrap();
    u.set_float64(vr::NOISE, &[noise]).unwrap();
    for &(r, b) in flags {
        u.set_boolean(r, b).unwrap();
    }
    u.enter_initialization(0.0).unwrap();
    u.exit_initialization().unwrap();
    u
}

#[test]
fn do_step_lands_on_t_plus_dt_and_conserves_mass() {
    let mut u = column(0.01);
    let n = (NX * NZ) as usize;
    let m0 = get(&u, vr::MASS, 1)[0];
    // 0.4164 x 2476.1 up to the flat surface at 0.247 m (the surface row is
    // filled in part), per m depth.
    let expected = 0.4164 * 2476.1 * 0.1 * 0.247;
    assert!((m0 / expected - 1.0).abs() < 0.011, "{m0} vs {expected}");
    let mut t = 0.0;
    for _ in 0..4 {
        u.do_step(t, 0.02).unwrap();
        t += 0.02;
        let tf = u.two_fluid().unwrap();
        assert!((tf.time() - t).abs() < 1e-12, "{} vs {t}", tf.time());
        let err = get(&u, vr::MASS_ERROR, 1)[0];
        assert!(err < 1e-12, "mass error {err}");
        let a = get(&u, vr::ALPHA_S, n);
        assert!(a.iter().all(|x| *x >= 0.0 && *x < 0.64), "bounds");
        assert!(get(&u, vr::MAX_STABLE_STEP, 1)[0] > 0.0);
    }
    // Several internal CFD steps per exchange step at the start (dt from 1e-4).
    assert!(get(&u, vr::CFD_STEPS, 1)[0] > 4.0);
    // The bed is supported: dP within 20 % of its buoyant weight per area.
    let dp = get(&u, vr::PRESSURE_DROP, 1)[0];
    let w = m0 / 0.1 * 9.81 * (1.0 - 1.18 / 2476.1);
    assert!((dp / w - 1.0).abs() < 0.2, "dP {dp} vs W/A {w}");
    // The tap at 3 cm sees less than the distributor.
    assert!(get(&u, vr::PRESSURE_DROP_TAP, 1)[0] < dp);
}

#[test]
fn a_restored_state_continues_bit_for_bit() {
    let mut a = column(0.01);
    a.do_step(0.0, 0.01).unwrap();
    let saved = a.serialize_state();
    a.do_step(0.01, 0.01).unwrap();
    let n = (NX * NZ) as usize;
    let after = get(&a, vr::ALPHA_S, n);
    let mut b = column(0.01);
    b.deserialize_state(&saved).unwrap();
    b.do_step(0.01, 0.01).unwrap();
    assert_eq!(after, get(&b, vr::ALPHA_S, n));
    assert_eq!(get(&a, vr::PRESSURE, n), get(&b, vr::PRESSURE, n));
    assert_eq!(get(&a, vr::DT, 1), get(&b, vr::DT, 1));
    // A state of another grid is refused.
    let mut c = CfdUnit::default();
    c.enter_initialization(0.0).unwrap();
    c.exit_initialization().unwrap();
    assert!(matches!(
        c.deserialize_state(&saved),
        Err(UnitError::InvalidState(_))
    ));
}

/// With BDF2 in the momentum equations the state carries step n - 1 too
/// (its face velocities and dt): a restored unit continues bit for bit,
/// and not like a fresh start (which would take an implicit Euler step).
#[test]
fn a_restored_bdf2_state_continues_bit_for_bit() {
    use solver::two_fluid::MomentumTimeScheme;
    let scheme_column = |bdf2: bool| column_with(0.01, &[(vr::MOMENTUM_BDF2, bdf2)]);
    assert_eq!(
        CfdUnit::default().config().time_step.momentum_scheme,
        MomentumTimeScheme::ImplicitEuler
    );
    let bdf2_column = || scheme_column(true);
    let mut a = bdf2_column();
    assert!(a.get_boolean(vr::MOMENTUM_BDF2).unwrap());
    assert_eq!(
        a.config().time_step.momentum_scheme,
        MomentumTimeScheme::Bdf2
    );
    a.do_step(0.0, 0.01).unwrap();
    let saved = a.serialize_state();
    a.do_step(0.01, 0.01).unwrap();
    let n = (NX * NZ) as usize;
    let mut b = bdf2_column();
    b.deserialize_state(&saved).unwrap();
    b.do_step(0.01, 0.01).unwrap();
    assert_eq!(get(&a, vr::ALPHA_S, n), get(&b, vr::ALPHA_S, n));
    assert_eq!(get(&a, vr::PRESSURE, n), get(&b, vr::PRESSURE, n));
    // The scheme shows within the step: implicit Euler from the same
    // state ends elsewhere, so the equality above needs step n - 1.
    let mut c = scheme_column(false);
    c.deserialize_state(&saved).unwrap();
    c.do_step(0.01, 0.01).unwrap();
    assert_ne!(get(&a, vr::PRESSURE, n), get(&c, vr::PRESSURE, n));
    assert!(b.two_fluid().unwrap().snapshot().previous.dt > 0.0);
}

/// `closures_every_iteration` reaches the model: false (the default) runs
/// the coefficients linearised once per step, true every closure and the
/// whole assembly in every outer iteration, and a unit set so steps as the
/// native model with that setting does.
#[test]
fn the_closure_update_parameter_reaches_the_model() {
    use solver::two_fluid::ClosureUpdate;
    let unit = |every: bool| column_with(0.01, &[(vr::CLOSURES_EVERY_ITERATION, every)]);
    let (mut lagged, mut every) = (unit(false), unit(true));
    assert!(!CfdUnit::default()
        .get_boolean(vr::CLOSURES_EVERY_ITERATION)
        .unwrap());
    assert_eq!(
        lagged.config().outer.closure_update,
        ClosureUpdate::DragAndSolidsPressure
    );
    assert_eq!(
        every.config().outer.closure_update,
        ClosureUpdate::EveryIteration
    );
    assert!(every.get_boolean(vr::CLOSURES_EVERY_ITERATION).unwrap());
    let grid = every.grid().unwrap();
    let init = every.initial_state(&grid);
    let start = init.alpha_s[0].clone();
    let mut native = solver::two_fluid::TwoFluidModel::new(grid, every.config(), init).unwrap();
    lagged.do_step(0.0, 0.02).unwrap();
    every.do_step(0.0, 0.02).unwrap();
    native.advance_to(0.02).unwrap();
    let n = (NX * NZ) as usize;
    assert_ne!(get(&lagged, vr::PRESSURE, n), get(&every, vr::PRESSURE, n));
    assert_eq!(get(&every, vr::ALPHA_S, n), native.state().alpha[1]);
    assert_ne!(native.state().alpha[1], start, "the bed moved");
}

#[test]
fn the_seeded_noise_is_reproducible_and_bounded() {
    let n = (NX * NZ) as usize;
    let a = get(&column(0.01), vr::ALPHA_S, n);
    let b = get(&column(0.01), vr::ALPHA_S, n);
    assert_eq!(a, b);
    // Rows of 25 mm up to the flat surface at 0.247 m: the tenth row is 88 % full.
    let fill = |c: usize| ((0.247 - 0.025 * (c / NX as usize) as f64) / 0.025).clamp(0.0, 1.0);
    let bed: Vec<(f64, f64)> = a
        .iter()
        .enumerate()
        .filter(|(_, x)| **x > 0.0)
        .map(|(c, x)| (*x, 0.4164 * fill(c)))
        .collect();
    assert_eq!(bed.len(), 10 * NX as usize);
    assert!(bed.iter().all(|(x, e)| (x / e - 1.0).abs() <= 0.01));
    assert!(bed.iter().any(|(x, e)| (x / e - 1.0).abs() > 0.005));
    let plain = get(&column(0.0), vr::ALPHA_S, n);
    assert!(plain
        .iter()
        .enumerate()
        .all(|(c, x)| (*x - 0.4164 * fill(c)).abs() <= 1e-15));
}

#[test]
fn bad_input_names_the_key() {
    let fails = |f: &dyn Fn(&mut CfdUnit) -> Result<(), UnitError>, key: &str| {
        let mut u = CfdUnit::default();
        let e = f(&mut u)
            .and_then(|_| u.enter_initialization(0.0))
            .and_then(|_| u.exit_initialization())
            .unwrap_err();
        assert!(e.to_string().contains(key), "{key}: {e}");
    };
    fails(&|u| u.set_float64(vr::DENSITY, &[-1.0]), "density[0]");
    fails(&|u| u.set_float64(vr::DIAMETER, &[0.0]), "diameter[0]");
    fails(
        &|u| u.set_float64(vr::GAS_VISCOSITY, &[0.0]),
        "gas_viscosity",
    );
    fails(&|u| u.set_float64(vr::ALPHA_MAX, &[1.2]), "alpha_max");
    fails(&|u| u.set_float64(vr::ALPHA_INIT, &[0.7]), "alpha_init");
    fails(
        &|u| u.set_float64(vr::FRICTION_ONSET, &[0.7]),
        "friction_onset",
    );
    fails(&|u| u.set_float64(vr::U0, &[-0.1]), "U0");
    fails(&|u| u.set_float64(vr::NOISE, &[1.5]), "noise");
    fails(&|u| u.set_boolean(vr::HALVES, true), "halves");
    fails(&|u| u.set_uint64(vr::N_PHASES, 4), "n_phases");
    fails(&|u| u.set_uint64(vr::NZ, 1), "nz");
    fails(&|u| u.set_float64(vr::LX, &[f64::NAN]), "lx");
    fails(&|u| u.set_uint64(vr::MAX_OUTER, 0), "max_outer_iterations");
    fails(
        &|u| u.set_float64(vr::THETA_TOLERANCE, &[0.0]),
        "theta_tolerance",
    );
    fails(
        &|u| u.set_float64(vr::OUTER_TOLERANCE, &[-1.0]),
        "outer_tolerance",
    );
    // A wrong force length names the input.
    let mut u = column(0.0);
    let e = u.set_float64(vr::F_ES_Z, &[1.0; 3]).unwrap_err();
    assert!(e.to_string().contains("f_es_z"), "{e}");
    // Parameters are fixed after initialization.
    assert!(matches!(
        u.set_float64(vr::U0, &[0.2]),
        Err(UnitError::NotAllowed(_))
    ));
    // A step from the wrong time is refused.
    assert!(matches!(
        u.do_step(1.0, 0.01),
        Err(e) if e.to_string().contains("but the CFD state is at t = 0 s")
    ));
}

#[test]
fn an_upward_force_lifts_a_closed_box_bed() {
    // Closed box, gravity on: the bed settles; an upward force on the solids
    // larger than their weight moves them up (momentum input on the faces).
    // The force density is per mixture volume (q_s a_s E for the Lorentz
    // force): `fz` per unit solids fraction, applied in the bed's rows.
    let run = |fz: f64| {
        let mut u = CfdUnit::default();
        u.set_uint64(vr::NX, 4).unwrap();
        u.set_uint64(vr::NZ, 16).unwrap();
        u.set_boolean(vr::CLOSED, true).unwrap();
        u.set_float64(vr::LZ, &[0.2]).unwrap();
        u.set_float64(vr::BED_HEIGHT_INIT, &[0.1]).unwrap();
        u.set_float64(vr::ALPHA_INIT, &[0.3]).unwrap();
        u.enter_initialization(0.0).unwrap();
        let n = 64;
        let f: Vec<f64> = (0..n)
            .map(|c| if c / 4 < 8 { 0.3 * fz } else { 0.0 })
            .collect();
        u.set_float64(vr::F_ES_Z, &f).unwrap();
        u.exit_initialization().unwrap();
        u.do_step(0.0, 0.02).unwrap();
        let a = get(&u, vr::ALPHA_S, n);
        let w = get(&u, vr::W_S, n);
        let mass: f64 = a.iter().sum();
        let zbar: f64 = a
            .iter()
            .enumerate()
            .map(|(c, x)| x * ((c / 4) as f64 + 0.5))
            .sum::<f64>()
            / mass;
        let wbar: f64 = a.iter().zip(&w).map(|(x, w)| x * w).sum::<f64>() / mass;
        (zbar, wbar, get(&u, vr::MASS_ERROR, 1)[0])
    };
    let (z0, w0, e0) = run(0.0);
    // 0.3 x 2476 x 9.81 = 7287 N/m3 is the weight density of the bed: push with twice that.
    let (z1, w1, e1) = run(2.0 * 2476.1 * 9.81);
    assert!(
        w0 < 0.0 && w1 > 0.0,
        "mean w: {w0} without, {w1} with the force"
    );
    assert!(z1 > z0, "centroid {z1} vs {z0} rows");
    assert!(e0 < 1e-12 && e1 < 1e-12);
}

#[test]
fn the_variable_table_is_a_valid_model_description_and_the_reference_scenario_runs() {
    let info = CfdUnit::default().info();
    fmu_glue::validate_info(&info).unwrap();
    let names: Vec<&str> = info.variables.iter().map(|v| v.name.as_str()).collect();
    for n in [
        "alpha_s",
        "w_s",
        "pressure_drop",
        "bed_height",
        "max_stable_step",
        "f_es_x",
        "f_es_z",
        "q_s",
    ] {
        assert!(names.contains(&n), "{n}");
    }
    let run = fmu_glue::scenario::run::<CfdUnit>(&fmu_cfd::reference_scenario()).unwrap();
    assert!(run.outputs.iter().any(|(name, _)| name == "pressure_drop"));
}

#[test]
fn an_axisymmetric_column_conserves_mass_and_carries_its_weight() {
    // r-z: radius 0.05 m (the lab's 0.1 m column), 5 x 20 cells, 0.06 s.
    let mut u = CfdUnit::default();
    u.set_uint64(vr::NX, 5).unwrap();
    u.set_uint64(vr::NZ, 20).unwrap();
    u.set_boolean(vr::AXISYMMETRIC, true).unwrap();
    u.set_float64(vr::LX, &[0.05]).unwrap();
    u.enter_initialization(0.0).unwrap();
    u.exit_initialization().unwrap();
    let m0 = get(&u, vr::MASS, 1)[0];
    // 2 pi r dr dz volumes: the mass of a 0.05 m cylinder filled to 0.247 m
    // (2 kg, cases.md scene A).
    let expected = 0.4164 * 2476.1 * std::f64::consts::PI * 0.05f64.powi(2) * 0.247;
    assert!((m0 / expected - 1.0).abs() < 1e-9, "{m0} vs {expected}");
    for j in 0..3 {
        u.do_step(j as f64 * 0.02, 0.02).unwrap();
        assert!(get(&u, vr::MASS_ERROR, 1)[0] < 1e-12);
    }
    let dp = get(&u, vr::PRESSURE_DROP, 1)[0];
    let w = 0.4164 * (2476.1 - 1.18) * 9.81 * 0.25;
    assert!((dp / w - 1.0).abs() < 0.2, "dP {dp} vs {w}");
}

#[test]
fn a_failing_model_step_is_an_error_and_leaves_the_state_unchanged() {
    // An absurd force (1e15 N/m3 on the bed) cannot be followed: the model
    // rejects and retries down to its minimum step, and the unit reports
    // StepFailed with the model's diagnosis, its state as before the step.
    let mut u = column(0.0);
    u.do_step(0.0, 0.01).unwrap();
    let n = (NX * NZ) as usize;
    let before = u.serialize_state();
    let alpha = get(&u, vr::ALPHA_S, n);
    u.set_float64(vr::F_ES_X, &vec![1e15; n]).unwrap();
    match u.do_step(0.01, 0.01) {
        Err(UnitError::StepFailed(m)) => assert!(m.contains("CFD step from t = "), "{m}"),
        other => panic!("expected StepFailed, got {other:?}"),
    }
    assert_eq!(get(&u, vr::ALPHA_S, n), alpha);
    let mut after = u.serialize_state();
    // Only the force inputs differ from the saved state.
    let mut r = CfdUnit::default();
    r.set_uint64(vr::NX, NX).unwrap();
    r.set_uint64(vr::NZ, NZ).unwrap();
    r.enter_initialization(0.0).unwrap();
    r.exit_initialization().unwrap();
    r.deserialize_state(&after).unwrap();
    r.set_float64(vr::F_ES_X, &vec![0.0; n]).unwrap();
    after = r.serialize_state();
    assert_eq!(after, before);
}

#[test]
fn the_theta_model_and_the_gas_courant_target_reach_the_model() {
    use solver::two_fluid::GranularTemperatureModel;
    let mut u = CfdUnit::default();
    assert_eq!(
        u.config().granular_temperature,
        GranularTemperatureModel::Transport
    );
    u.set_uint64(vr::NX, NX).unwrap();
    u.set_uint64(vr::NZ, NZ).unwrap();
    u.set_boolean(vr::ALGEBRAIC_THETA, true).unwrap();
    u.set_float64(vr::GAS_COURANT_TARGET, &[0.7]).unwrap();
    assert!(u.get_boolean(vr::ALGEBRAIC_THETA).unwrap());
    assert_eq!(get(&u, vr::GAS_COURANT_TARGET, 1), vec![0.7]);
    let cfg = u.config();
    assert_eq!(
        cfg.granular_temperature,
        GranularTemperatureModel::Algebraic
    );
    assert_eq!(cfg.time_step.gas_courant_target, 0.7);
    // A bed with the algebraic Theta steps and keeps Theta >= 0.
    u.enter_initialization(0.0).unwrap();
    u.exit_initialization().unwrap();
    u.do_step(0.0, 0.02).unwrap();
    let theta = get(&u, vr::THETA, (NX * NZ) as usize);
    assert!(theta.iter().all(|t| t.is_finite() && *t >= 0.0));
    // A non-positive gas target is refused, naming the key.
    let mut bad = CfdUnit::default();
    bad.set_float64(vr::GAS_COURANT_TARGET, &[0.0]).unwrap();
    let e = bad
        .enter_initialization(0.0)
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    let e2 = if e.is_empty() {
        bad.exit_initialization().unwrap_err().to_string()
    } else {
        e
    };
    assert!(e2.contains("gas_courant_target"), "{e2}");
}
