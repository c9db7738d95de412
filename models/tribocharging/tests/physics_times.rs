//! The physics.md 3.3 / 3.4 reference values: both wall-flux coefficients and
//! the characteristic times of the 3.4 parameter set.
//!
//! Tolerances come from the precision the spec states its values with: a value
//! written with two significant digits (1.6e7) is asserted to lie within half a
//! unit of the last digit ([1.55e7, 1.65e7)); the tau_D range "5e4 - 1.5e5 s" is
//! asserted as its two ends, which the model reaches at a_p = 0.4 and 0.5.
//!
//! `cargo test -p tribocharging --release --test physics_times -- --nocapture` prints them.

use tribocharging::dispersion::{KineticNumerator, MontillaConstants};
use tribocharging::times::CharacteristicTimeInputs;
use tribocharging::wall_flux::{corrected_coefficient, source_y_bc};

fn within_stated_precision(value: f64, stated: f64, last_digit: f64) -> bool {
    (value - stated).abs() < 0.5 * last_digit
}

#[test]
fn wall_flux_coefficients() {
    println!(
        "corrected C_bc = {:.6}, source Y_bc = {:.6}, source C_bc = {:.6}",
        corrected_coefficient(),
        source_y_bc(),
        0.5 * source_y_bc()
    );
    assert!(within_stated_precision(
        corrected_coefficient(),
        0.404,
        0.001
    ));
    assert!(within_stated_precision(source_y_bc(), 0.153, 0.001));
}

#[test]
fn characteristic_times_of_the_3_4_parameter_set() {
    let base = CharacteristicTimeInputs::physics_3_4();
    // Y* = Y/(2(1 - nu^2)) = 24.6 GPa.
    assert!(within_stated_precision(
        base.effective_modulus,
        24.6e9,
        0.1e9
    ));
    let t = base.compute().unwrap();
    println!(
        "tau_Q,wall source    (Theta 1e-5) = {:.4e} s",
        t.wall_charging_source
    );
    println!(
        "tau_Q,wall corrected (Theta 1e-5) = {:.4e} s",
        t.wall_charging_corrected
    );
    println!(
        "tau_D (a_p 0.5)                   = {:.4e} s",
        t.dispersion_time
    );
    assert!(within_stated_precision(
        t.wall_charging_source,
        1.6e7,
        0.1e7
    ));
    assert!(within_stated_precision(
        t.wall_charging_corrected,
        1.2e6,
        0.1e6
    ));
    let hot = base.at_granular_temperature(1e-2).compute().unwrap();
    println!(
        "tau_Q,wall corrected (Theta 1e-2) = {:.4e} s",
        hot.wall_charging_corrected
    );
    assert!(within_stated_precision(
        hot.wall_charging_corrected,
        2.5e3,
        0.1e3
    ));

    // tau_D: "~5e4 - 1.5e5 s (very sensitive to a_p through g0)"; ~1e5 at a_p 0.5.
    let mut dense = base;
    dense.alpha_p_dispersion = 0.4;
    let t04 = dense.compute().unwrap();
    println!(
        "tau_D (a_p 0.4)                   = {:.4e} s",
        t04.dispersion_time
    );
    assert!(within_stated_precision(t.dispersion_time, 1.5e5, 0.1e5));
    assert!(within_stated_precision(t04.dispersion_time, 5e4, 1e4));
    // The [fix] remarks: D_coll and eta_coll negligible; the source's second numerator
    // term Y21 d_p Theta / tau_xi is ~1e-7 of Theta.
    let d = &t.dispersion;
    let c = MontillaConstants::default();
    let second_term_ratio = c.y21 * 267e-6 * d.inverse_tau_xi;
    println!(
        "D_kin = {:.4e}, D_coll = {:.4e} m^2/s, eta_coll = {:.4e}, source's 2nd term / Theta = {:.2e}",
        d.d_kin, d.d_coll, d.eta_coll, second_term_ratio
    );
    assert!(d.d_coll < 0.01 * d.d_kin && d.eta_coll < 1e-3);
    assert!(second_term_ratio > 1e-8 && second_term_ratio < 1e-6);
    // The sqrt(Theta) alternative changes tau_D by less than 0.1 %.
    let mut alt = base;
    alt.kinetic_numerator = KineticNumerator::SqrtTheta;
    let ta = alt.compute().unwrap();
    assert!((ta.dispersion_time / t.dispersion_time - 1.0).abs() < 1e-3);
    // A fluidized-bed slip (~U0/a_g ~ 0.3 m/s) instead of zero slip: < 1 % on tau_D.
    let mut slip = base;
    slip.slip_velocity = 0.3;
    let ts = slip.compute().unwrap();
    assert!((ts.dispersion_time / t.dispersion_time - 1.0).abs() < 0.01);
}

#[test]
fn tau_q_against_granular_temperature() {
    let base = CharacteristicTimeInputs::physics_3_4();
    println!(
        "{:>10}  {:>14}  {:>14}",
        "Theta", "corrected [s]", "source [s]"
    );
    let mut prev: Option<(f64, f64)> = None;
    for e in 0..=8 {
        let theta = 10f64.powf(-5.0 + 0.5 * e as f64);
        let t = base.at_granular_temperature(theta).compute().unwrap();
        println!(
            "{:>10.3e}  {:>14.4e}  {:>14.4e}",
            theta, t.wall_charging_corrected, t.wall_charging_source
        );
        if let Some((c, s)) = prev {
            // tau ~ Theta^-0.9: each half decade divides tau by 10^0.45.
            assert!((c / t.wall_charging_corrected - 10f64.powf(0.45)).abs() < 1e-9);
            assert!((s / t.wall_charging_source - 10f64.powf(0.45)).abs() < 1e-9);
        }
        prev = Some((t.wall_charging_corrected, t.wall_charging_source));
    }
}
