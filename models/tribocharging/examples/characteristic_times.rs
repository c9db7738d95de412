//! Prints the physics.md 3.3 / 3.4 numbers: both wall-flux coefficients, the
//! characteristic times for the 3.4 parameter set, the dispersion coefficients
//! behind tau_D, and tau_Q,wall against Theta.
//!
//! `cargo run -p tribocharging --example characteristic_times --release`

use tribocharging::contact::HertzBracket;
use tribocharging::times::CharacteristicTimeInputs;
use tribocharging::wall_flux::{corrected_coefficient, source_y_bc};

fn main() -> Result<(), tribocharging::TribochargingError> {
    println!("Wall-flux coefficients (physics.md 3.3)");
    println!(
        "  corrected C_bc            = {:.6}",
        corrected_coefficient(HertzBracket::Hertz16)
    );
    println!(
        "  source Y_bc               = {:.6}",
        source_y_bc(HertzBracket::Hertz16)
    );
    println!(
        "  source C_bc = Y_bc / 2    = {:.6}",
        0.5 * source_y_bc(HertzBracket::Hertz16)
    );
    println!(
        "  ratio corrected / source  = {:.4} (2^(12/5) = {:.4})",
        corrected_coefficient(HertzBracket::Hertz16) / (0.5 * source_y_bc(HertzBracket::Hertz16)),
        2f64.powf(2.4)
    );

    let base = CharacteristicTimeInputs::physics_3_4();
    let t = base.compute()?;
    println!();
    println!("physics.md 3.4 parameter set (rho_p 2476, d_p 267 um, Y 46.2 GPa, nu 0.245, Y* = {:.4} GPa,", base.effective_modulus / 1e9);
    println!("  L 0.05 m, e 0.9, Theta 1e-5 m^2/s^2, a_p 0.4 for tau_Q / 0.5 for tau_D, D 0.1 m, air, zero slip)");
    println!(
        "  tau_Q,wall source form    = {:.4e} s   (physics.md: ~1.6e7 s)",
        t.wall_charging_source
    );
    println!(
        "  tau_Q,wall corrected form = {:.4e} s   (physics.md: ~1.2e6 s)",
        t.wall_charging_corrected
    );
    println!(
        "  tau_D (a_p 0.5)           = {:.4e} s   (physics.md: ~5e4 - 1.5e5 s)",
        t.dispersion_time
    );
    let d = &t.dispersion;
    println!("  dispersion at a_p 0.5: g0 = {:.4}, n_p = {:.4e} 1/m^3, 1/tau_c = {:.4e} 1/s, 1/tau_F = {:.4e} 1/s, 1/tau_xi = {:.4e} 1/s",
        d.radial_distribution, d.number_density, d.collision_frequency, 1.0 / t.drag_relaxation_time, d.inverse_tau_xi);
    println!("                         D_kin = {:.4e} m^2/s, D_coll = {:.4e} m^2/s, eta_coll = {:.4e}, D = {:.4e} m^2/s",
        d.d_kin, d.d_coll, d.eta_coll, d.total());
    let mut at04 = base;
    at04.alpha_p_dispersion = 0.4;
    println!(
        "  tau_D at a_p 0.4          = {:.4e} s   (sensitivity to a_p through g0)",
        at04.compute()?.dispersion_time
    );

    println!();
    println!("tau_Q,wall against Theta (D = 0.1 m, a_p 0.4 in the source form)");
    println!(
        "  {:>10}  {:>14}  {:>14}",
        "Theta", "corrected [s]", "source [s]"
    );
    for e in 0..=8 {
        let theta = 10f64.powf(-5.0 + 0.5 * e as f64);
        let t = base.at_granular_temperature(theta).compute()?;
        println!(
            "  {:>10.3e}  {:>14.4e}  {:>14.4e}",
            theta, t.wall_charging_corrected, t.wall_charging_source
        );
    }
    Ok(())
}
