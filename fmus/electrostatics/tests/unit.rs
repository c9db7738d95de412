//! The electrostatics unit through the glue's state machine (no C layer):
//! the skip flag, parameter checks, and the physics it wraps (uncharged box
//! gives phi = 0; charge gives a potential obeying Gauss's law).

use fmu_electrostatics::{vr, ElectrostaticsUnit};
use fmu_glue::Instance;

fn ready(skip_tolerance: f64, q: f64) -> Instance<ElectrostaticsUnit> {
    let mut i = Instance::<ElectrostaticsUnit>::new();
    i.set_uint64(&[vr::NX, vr::NZ], &[8, 8]).unwrap();
    i.set_float64(&[vr::SKIP_TOLERANCE], &[skip_tolerance])
        .unwrap();
    i.enter_initialization_mode(0.0).unwrap();
    i.set_float64(
        &[vr::ALPHA_S, vr::Q_S],
        &[vec![0.3; 64], vec![q; 64]].concat(),
    )
    .unwrap();
    i.exit_initialization_mode().unwrap();
    i
}

fn skipped_and_iterations(i: &Instance<ElectrostaticsUnit>) -> (bool, u64) {
    let (mut s, mut n) = ([false], [0]);
    i.get_boolean(&[vr::SKIPPED], &mut s).unwrap();
    i.get_uint64(&[vr::ITERATIONS], &mut n).unwrap();
    (s[0], n[0])
}

#[test]
fn unchanged_inputs_skip_the_solve_when_allowed() {
    let mut i = ready(1e-6, -0.01);
    assert!(
        !skipped_and_iterations(&i).0,
        "first solve is never skipped"
    );
    let mut phi0 = vec![0.0; 64];
    i.get_float64(&[vr::PHI], &mut phi0).unwrap();
    assert!(i.do_step(0.0, 1e-3).unwrap(), "same inputs: skipped");
    assert_eq!(skipped_and_iterations(&i), (true, 0));
    let mut phi1 = vec![0.0; 64];
    i.get_float64(&[vr::PHI], &mut phi1).unwrap();
    assert_eq!(phi0, phi1);
    // A real change is solved again.
    i.set_float64(&[vr::Q_S], &vec![-0.02; 64]).unwrap();
    assert!(!i.do_step(1e-3, 1e-3).unwrap());
    let (s, n) = skipped_and_iterations(&i);
    assert!(!s && n > 0);
    // skip_tolerance 0 never skips.
    let mut j = ready(0.0, -0.01);
    assert!(!j.do_step(0.0, 1e-3).unwrap());
}

#[test]
fn charge_makes_a_potential_that_obeys_gauss_and_no_charge_none() {
    let i = ready(0.0, -0.01);
    let mut phi = vec![0.0; 64];
    i.get_float64(&[vr::PHI], &mut phi).unwrap();
    // Negative charge, grounded walls: phi < 0 inside (cases.md scene C).
    assert!(phi.iter().all(|p| *p < 0.0));
    let mut g = [0.0];
    i.get_float64(&[vr::GAUSS_RESIDUAL], &mut g).unwrap();
    assert!(g[0] < 1e-8, "Gauss residual {}", g[0]);
    // Symmetric box and charge: the west and east wall fields are equal.
    let (mut w, mut e) = (vec![0.0; 8], vec![0.0; 8]);
    i.get_float64(&[vr::E_WALL_WEST], &mut w).unwrap();
    i.get_float64(&[vr::E_WALL_EAST], &mut e).unwrap();
    for (a, b) in w.iter().zip(&e) {
        assert!((a - b).abs() <= 1e-9 * a.abs().max(1.0), "{a} vs {b}");
    }
    let z = ready(0.0, 0.0);
    z.get_float64(&[vr::PHI], &mut phi).unwrap();
    assert!(phi.iter().all(|p| *p == 0.0));
}

#[test]
fn bad_parameters_and_inputs_are_refused() {
    let mut i = Instance::<ElectrostaticsUnit>::new();
    assert!(i.set_float64(&[vr::LZ], &[0.0]).is_err());
    assert!(i.set_float64(&[vr::REL_TOL], &[1.5]).is_err());
    assert!(i.set_float64(&[vr::EPS_GAS], &[-1.0]).is_err());
    assert!(i.set_uint64(&[vr::N_PHASES], &[17]).is_err());
    assert!(i.set_uint64(&[vr::NX], &[5000]).is_err());
    i.enter_initialization_mode(0.0).unwrap();
    assert!(i.set_float64(&[vr::ALPHA_S], &vec![-0.1; 256]).is_err());
    // Two phases summing above one in a cell: the model refuses the solve,
    // and the instance stays usable.
    let mut two = Instance::<ElectrostaticsUnit>::new();
    two.set_uint64(&[vr::N_PHASES], &[2]).unwrap();
    two.enter_initialization_mode(0.0).unwrap();
    two.set_float64(&[vr::ALPHA_S], &vec![0.6; 512]).unwrap();
    assert!(two.exit_initialization_mode().is_err());
    two.set_float64(&[vr::ALPHA_S], &vec![0.3; 512]).unwrap();
    two.exit_initialization_mode().unwrap();
}
