//! The 0-D charging model (physics.md 3.6, 3.7) as scene F uses it: parameters
//! from a kinetics fit, the 5.15 flux, and the trapping law relating the two
//! compartments.
//!
//! `cargo test -p tribocharging --release --test physics_zero_d -- --nocapture`

use tribocharging::collision::CondenserModel;
use tribocharging::enhanced_flux::WallFluxLaw;
use tribocharging::material::Particle;
use tribocharging::trapping::{TrappingBed, WallFieldEstimate, WallLayerRegime};
use tribocharging::wall_flux::{equilibrium_charge_per_mass, EquilibriumChargeForm};
use tribocharging::zero_d::{ChargingCompartment, ZeroDConfig, ZeroDModel};

#[test]
fn fitted_kinetics_are_reproduced_and_the_trapping_law_closes() {
    let p = Particle::glass_bead(264e-6).unwrap();
    let model = CondenserModel::glass_in_pmma();
    let chi_eq = equilibrium_charge_per_mass(&p, &model, EquilibriumChargeForm::Condenser).unwrap();
    // Synthetic fit values of the size the lab data give for MGB (physics.md 3.6, 3.7):
    // dropped -0.222 uC/kg with tau 225 s, wall 300 x that with tau 300 s.
    let (q_drop_fit, tau_drop) = (-0.222e-6, 225.0);
    let (q_wall_fit, tau_wall) = (-0.222e-6 * 300.0, 300.0);
    let config = ZeroDConfig {
        dropped: ChargingCompartment::from_kinetics_fit(
            WallFluxLaw::Reduced5_15,
            q_drop_fit,
            tau_drop,
            chi_eq,
        )
        .unwrap(),
        wall: ChargingCompartment::from_kinetics_fit(
            WallFluxLaw::Reduced5_15,
            q_wall_fit,
            tau_wall,
            chi_eq,
        )
        .unwrap(),
        dropped_mass: 1.98,
        wall_mass: 0.02,
    };
    println!(
        "chi_eq (condenser) = {chi_eq:.4e} C/kg; 5.15 enhancement chi_eq/chi_wall: dropped {:.1}, wall {:.1}",
        chi_eq / q_drop_fit,
        chi_eq / q_wall_fit
    );
    let mut m = ZeroDModel::new(config).unwrap();
    // Integrate to t = 5 tau_drop in 90 uneven steps.
    let t_end = 5.0 * tau_drop;
    let mut t = 0.0;
    let mut j = 0;
    while t < t_end {
        let dt = (5.0 + 20.0 * ((j * 7) % 3) as f64).min(t_end - t);
        m.step(dt).unwrap();
        t += dt;
        j += 1;
    }
    let s = m.state();
    let fraction = s.chi_dropped / q_drop_fit;
    println!(
        "t = 5 tau = {t_end} s: chi_dropped / Q_eq = {fraction:.15} (1 - e^-5 = {:.15}), {j} steps",
        1.0 - (-5.0f64).exp()
    );
    assert!((fraction - (1.0 - (-5.0f64).exp())).abs() < 1e-12);
    let wall_fraction = s.chi_wall / q_wall_fit;
    assert!((wall_fraction - (1.0 - (-t_end / tau_wall).exp())).abs() < 1e-12);

    // Calibrate C_trap on the fitted equilibria, then the law maps the dropped
    // charge to the wall charge (and back).
    let mut bed = TrappingBed::mgb_example(WallFieldEstimate::Slab).unwrap();
    assert_eq!(bed.particle, p);
    let q_drop = q_drop_fit * p.density;
    let q_wall = q_wall_fit * p.mass();
    bed.c_trap = bed.calibrate_c_trap(q_drop, q_wall).unwrap();
    println!("C_trap calibrated on (Q_drop, Q_wall) = ({q_drop_fit:e}, {q_wall_fit:e}) C/kg at Theta 1e-2: {:.4}", bed.c_trap);
    let mut done = ZeroDModel::new(config).unwrap();
    done.step(1e5).unwrap();
    let w = done.trapping_law_wall_charge(&bed).unwrap();
    assert_eq!(w.regime, WallLayerRegime::Trapped);
    assert!((w.wall_particle_charge / p.mass() / done.state().chi_wall - 1.0).abs() < 1e-9);
}
