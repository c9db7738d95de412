//! The 0-D tribocharging unit through the glue's state machine: the flux
//! laws it selects (checked against their closed forms) and refused inputs.

use fmu_glue::Instance;
use fmu_tribocharging::{vr, TribochargingUnit, DEFAULT_CHI_EQ_DROPPED};

#[test]
fn reduced_law_relaxes_at_the_enhanced_rate_to_the_limit() {
    // Eq. 5.15: dchi/dt = r (chi_eq/chi_lim)(chi_lim - chi), so from zero
    // chi(t) = chi_lim (1 - exp(-r chi_eq/chi_lim t)).
    let mut i = Instance::<TribochargingUnit>::new();
    let (r, chi_eq, chi_lim) = (1e-4, -1.2e-3, -0.222e-6);
    i.set_uint64(&[vr::FLUX_LAW], &[2]).unwrap();
    i.set_float64(
        &[vr::RATE_DROPPED, vr::CHI_EQ_DROPPED, vr::CHI_LIMIT_DROPPED],
        &[r, chi_eq, chi_lim],
    )
    .unwrap();
    // Wall compartment must be valid for 5.15 too: same sign, |eq| >= |lim|.
    i.set_float64(&[vr::CHI_EQ_WALL, vr::CHI_LIMIT_WALL], &[-1e-2, -1e-4])
        .unwrap();
    i.enter_initialization_mode(0.0).unwrap();
    i.exit_initialization_mode().unwrap();
    for m in 0..10 {
        i.do_step(m as f64 * 20.0, 20.0).unwrap();
    }
    let mut chi = [0.0];
    i.get_float64(&[vr::CHI_DROPPED], &mut chi).unwrap();
    let exact = chi_lim * (1.0 - (-r * chi_eq / chi_lim * 200.0).exp());
    assert!(
        ((chi[0] - exact) / exact).abs() < 1e-12,
        "{} vs {exact}",
        chi[0]
    );
}

#[test]
fn total_charge_is_the_mass_weighted_sum() {
    let mut i = Instance::<TribochargingUnit>::new();
    i.enter_initialization_mode(0.0).unwrap();
    i.exit_initialization_mode().unwrap();
    i.do_step(0.0, 300.0).unwrap();
    let mut v = [0.0; 5];
    i.get_float64(
        &[
            vr::CHI_DROPPED,
            vr::CHI_WALL,
            vr::Q_DROPPED,
            vr::Q_WALL,
            vr::Q_TOTAL,
        ],
        &mut v,
    )
    .unwrap();
    let mut m = [0.0; 2];
    i.get_float64(&[vr::DROPPED_MASS, vr::WALL_MASS], &mut m)
        .unwrap();
    assert_eq!(v[2], v[0] * m[0]);
    assert_eq!(v[3], v[1] * m[1]);
    assert_eq!(v[4], v[2] + v[3]);
    assert!(
        v[0] < 0.0 && v[0] > DEFAULT_CHI_EQ_DROPPED,
        "charging toward chi_eq"
    );
}

#[test]
fn bad_parameters_are_refused_and_the_instance_stays_usable() {
    let mut i = Instance::<TribochargingUnit>::new();
    assert!(matches!(
        i.set_uint64(&[vr::FLUX_LAW], &[3]),
        Err(e) if e.to_string().contains("invalid value for 'flux_law'")
    ));
    assert!(matches!(
        i.set_float64(&[vr::RATE_WALL], &[-1.0]),
        Err(e) if e.to_string().contains("invalid value for 'rate_wall'")
    ));
    assert!(matches!(
        i.set_float64(&[vr::WALL_MASS], &[f64::NAN]),
        Err(e) if e.to_string().contains("'wall_mass'[0] = NaN is not a finite number")
    ));
    // 5.14 with chi_eq and chi_lim of opposite signs: refused at initialization.
    i.set_uint64(&[vr::FLUX_LAW], &[1]).unwrap();
    i.set_float64(&[vr::CHI_LIMIT_DROPPED], &[1e-6]).unwrap();
    assert!(matches!(
        i.enter_initialization_mode(0.0),
        Err(e) if e.to_string().contains("invalid value for 'charging parameters'")
    ));
    i.set_float64(&[vr::CHI_LIMIT_DROPPED], &[-1e-6]).unwrap();
    i.enter_initialization_mode(0.0).unwrap();
    i.exit_initialization_mode().unwrap();
    assert!(i.do_step(0.0, 1.0).is_ok());
}

/// A result that overflows f64 is refused, never published (issue 12,
/// class 6): 1e300 kg charged at 1e10 C/kg gives a total charge of 1e310 C.
#[test]
fn an_overflowing_charge_is_an_error_not_an_output() {
    let mut i = Instance::<TribochargingUnit>::new();
    i.set_float64(&[vr::DROPPED_MASS, vr::CHI_DROPPED_START], &[1e300, 1e10])
        .unwrap();
    i.enter_initialization_mode(0.0).unwrap();
    let e = i.exit_initialization_mode().unwrap_err();
    assert!(
        e.contains("the unit's result is not finite: output 'q_dropped'[0] = inf"),
        "{e}"
    );
}
