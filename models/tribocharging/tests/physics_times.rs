//! The physics.md 3.3 / 3.4 reference values: both wall-flux coefficients and
//! the characteristic times of the 3.4 parameter set.
//!
//! Tolerances come from the precision the spec states its values with: a value
//! written with two significant digits (1.6e7) is asserted to lie within half a
//! unit of the last digit ([1.55e7, 1.65e7)); the tau_D range "5e4 - 1.5e5 s" is
//! asserted as its two ends, which the model reaches at a_p = 0.4 and 0.5.
//!
//! `cargo test -p tribocharging --release --test physics_times -- --nocapture` prints them.

use tribocharging::contact::{
    particle_wall_modulus, wall_beta_prime, wall_max_contact_area, ContactPair, HertzBracket,
};
use tribocharging::dispersion::{
    montilla_dispersion, DispersionInputs, KineticNumerator, MontillaConstants,
};
use tribocharging::enhanced_flux::WallFluxLaw;
use tribocharging::material::{ElasticWall, Particle};
use tribocharging::times::{wall_charging_time, CharacteristicTimeInputs, ChargingTimeForm};
use tribocharging::transport::{
    ChargeTransport, ChargeTransportConfig, TransportInputs, WallChargeBoundary, WallFluxForm,
};
use tribocharging::wall_flux::{
    charging_velocity, corrected_coefficient, source_y_bc, ChargingVelocityCoefficient,
};

const H16: HertzBracket = HertzBracket::Hertz16;
const K32: HertzBracket = HertzBracket::Kolehmainen32;

fn within_stated_precision(value: f64, stated: f64, last_digit: f64) -> bool {
    (value - stated).abs() < 0.5 * last_digit
}

#[test]
fn wall_flux_coefficients() {
    println!(
        "corrected C_bc = {:.6}, source Y_bc = {:.6}, source C_bc = {:.6}",
        corrected_coefficient(H16),
        source_y_bc(H16),
        0.5 * source_y_bc(H16)
    );
    assert!(within_stated_precision(
        corrected_coefficient(H16),
        0.404,
        0.001
    ));
    assert!(within_stated_precision(source_y_bc(H16), 0.153, 0.001));
}

/// Relative difference |a/b - f| / f.
fn off(a: f64, b: f64, f: f64) -> f64 {
    (a / b - f).abs() / f
}

#[test]
fn kolehmainen_32_scales_area_coefficient_velocity_beta_and_tau_q_exactly() {
    // physics.md 3.1: 32 instead of 16 in the A_max bracket multiplies A_max by
    // (16/32)^(2/5) = 2^(-2/5); C_bc, k (3.3) and the dispersion's beta (3.4),
    // which hold the same 16, follow by that factor, and tau_Q,wall = 1/((S/V) k)
    // by 2^(2/5). "Exactly" is to round-off of the powf evaluations (1e-14).
    let down = 2f64.powf(-0.4);
    let up = 2f64.powf(0.4);
    let tol = 1e-14;
    let p = Particle::glass_bead(267e-6).unwrap();
    let y_star = particle_wall_modulus(&p, &ElasticWall::as_stiff_as(&p)).unwrap();
    // A_max of a wall collision and of a particle pair, and beta'.
    for v in [1e-3, 0.1, 2.0] {
        let a16 = wall_max_contact_area(&p, y_star, v, H16).unwrap();
        let a32 = wall_max_contact_area(&p, y_star, v, K32).unwrap();
        assert!(off(a32, a16, down) < tol, "wall A_max {a32} / {a16}");
        let q = Particle::glass_bead(100e-6).unwrap();
        let pair = ContactPair::particle_particle(&p, &q).unwrap();
        let (b16, b32) = (
            pair.max_contact_area(v, H16).unwrap(),
            pair.max_contact_area(v, K32).unwrap(),
        );
        assert!(off(b32, b16, down) < tol);
    }
    let (bp16, bp32) = (
        wall_beta_prime(&p, y_star, H16).unwrap(),
        wall_beta_prime(&p, y_star, K32).unwrap(),
    );
    assert!(off(bp32, bp16, down) < tol);
    // C_bc (both coefficient forms) and k at several Theta.
    for c in [
        ChargingVelocityCoefficient::Corrected,
        ChargingVelocityCoefficient::Source,
    ] {
        assert!(off(c.value(K32), c.value(H16), down) < tol);
        for theta in [1e-5, 1e-3, 1e-2] {
            let k16 = charging_velocity(c, H16, p.density, y_star, theta).unwrap();
            let k32 = charging_velocity(c, K32, p.density, y_star, theta).unwrap();
            assert!(off(k32, k16, down) < tol, "k {k32} / {k16}");
        }
    }
    assert!(off(corrected_coefficient(K32), corrected_coefficient(H16), down) < tol);
    assert!(off(source_y_bc(K32), source_y_bc(H16), down) < tol);
    // tau_Q,wall, both forms, directly and through the 3.4 parameter set.
    for form in [ChargingTimeForm::Corrected, ChargingTimeForm::Source] {
        let t = |b| wall_charging_time(form, b, 40.0, 0.4, p.density, y_star, 1e-2).unwrap();
        assert!(
            off(t(K32), t(H16), up) < tol,
            "tau_Q {} / {}",
            t(K32),
            t(H16)
        );
    }
    let base = CharacteristicTimeInputs::physics_3_4();
    let (t16, t32) = (
        base.compute().unwrap(),
        base.with_bracket(K32).compute().unwrap(),
    );
    assert!(off(t32.wall_charging_corrected, t16.wall_charging_corrected, up) < tol);
    assert!(off(t32.wall_charging_source, t16.wall_charging_source, up) < tol);
    // beta/gamma of the dispersion: 2^(-2/5); hence 1/tau_xi and D_coll (linear in
    // beta/gamma) by the same factor, eta_coll too.
    let (d16, d32) = (&t16.dispersion, &t32.dispersion);
    assert!(off(d32.beta_over_gamma, d16.beta_over_gamma, down) < tol);
    assert!(off(d32.inverse_tau_xi, d16.inverse_tau_xi, down) < tol);
    assert!(off(d32.d_coll, d16.d_coll, down) < tol);
    assert!(off(d32.eta_coll, d16.eta_coll, down) < tol);
    // beta/gamma from its formula with 32: (1/d_p)(15 m_p/(32 Y* sqrt(d_p/2)))^(2/5).
    let by_hand =
        (15.0 * p.mass() / (32.0 * y_star * (0.5 * p.diameter).sqrt())).powf(0.4) / p.diameter;
    let inputs = DispersionInputs {
        particle: p,
        effective_modulus: y_star,
        bracket: K32,
        alpha_p: 0.5,
        alpha_max: 0.64,
        granular_temperature: 1e-2,
        restitution: 0.9,
        inverse_drag_relaxation_time: 10.0,
    };
    let d = montilla_dispersion(
        &inputs,
        &MontillaConstants::default(),
        KineticNumerator::Drop,
    )
    .unwrap();
    assert!(off(d.beta_over_gamma, by_hand, 1.0) < tol);
    println!(
        "Kolehmainen 32: A_max, C_bc, k, beta x {down:.10}; tau_Q,wall (corrected, Theta 1e-5) {:.4e} s -> {:.4e} s (x {:.10})",
        t16.wall_charging_corrected,
        t32.wall_charging_corrected,
        t32.wall_charging_corrected / t16.wall_charging_corrected
    );
}

#[test]
fn kolehmainen_32_slows_the_field_transport_wall_flux_by_the_same_factor() {
    // The transport's wall flux with the direct-flux form is A M k (chi_eq - chi):
    // after one tiny step from chi = 0 on one wall cell, chi' = dt (A/V) k chi_eq /
    // (1 + dt (A/V) k), so chi'(32) / chi'(16) -> 2^(-2/5) as dt -> 0; test the
    // exact backward-Euler values instead.
    use solver::{Boundaries, Field, Geometry, Grid, Location};
    let g = Grid::uniform(Geometry::Planar, 1, 1, 0.01, 0.01, Boundaries::closed_box()).unwrap();
    let (rho, y_star, theta, chi_eq, dt) = (2476.0, 24.6e9, 1e-2, -1.2e-3, 50.0);
    let m = Field::constant(&g, Location::Cell, 0.5 * rho);
    let (ux, uz) = (
        Field::zeros(&g, Location::FaceX),
        Field::zeros(&g, Location::FaceZ),
    );
    let d = Field::constant(&g, Location::Cell, 1e-6);
    let th = Field::constant(&g, Location::Cell, theta);
    let inputs = TransportInputs {
        mass_concentration_old: &m,
        mass_concentration_new: &m,
        velocity_x: &ux,
        velocity_z: &uz,
        dispersion: &d,
        granular_temperature: &th,
    };
    let mut got = Vec::new();
    for bracket in [H16, K32] {
        let wall = WallChargeBoundary {
            law: WallFluxLaw::Plain,
            coefficient: ChargingVelocityCoefficient::Corrected,
            bracket,
            particle_density: rho,
            effective_modulus: y_star,
            chi_eq,
            chi_wall: -6e-5,
        };
        let mut config = ChargeTransportConfig::new(wall);
        config.wall_flux_form = WallFluxForm::DirectFlux;
        let mut t = ChargeTransport::new(g.clone(), config).unwrap();
        let mut chi = Field::zeros(&g, Location::Cell);
        t.step(&mut chi, &inputs, dt).unwrap();
        let k = charging_velocity(
            ChargingVelocityCoefficient::Corrected,
            bracket,
            rho,
            y_star,
            theta,
        )
        .unwrap();
        let r = dt * (4.0 * 0.01 / (0.01 * 0.01)) * k; // A/V of the closed cell: 4/0.01 per m depth
        let expect = r * chi_eq / (1.0 + r);
        assert!(
            (chi.at(0, 0) - expect).abs() < 1e-12 * expect.abs(),
            "{} vs {expect}",
            chi.at(0, 0)
        );
        got.push(k);
    }
    assert!(off(got[1], got[0], 2f64.powf(-0.4)) < 1e-14);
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
