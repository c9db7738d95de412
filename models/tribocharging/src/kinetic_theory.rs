//! The few kinetic-theory and drag closures the dispersion coefficients need:
//! g0 and tau_c (physics.md 1.3) and the gas-particle relaxation time tau_F of the
//! Wen-Yu / Ergun blend (physics.md 1.2).
//!
//! The formulas live once, in the two-fluid model's shared closures
//! (`solver::two_fluid::kinetic_theory` and `solver::two_fluid::drag`), so the
//! CFD and the tribocharge unit can never disagree; this module validates the
//! inputs (the tribocharge unit is also called with user values) and
//! delegates. The drag is the cancelled form of physics.md 1.2, finite at
//! zero slip.

use crate::error::Result;
use crate::validate::{in_range, non_negative, positive};
use solver::two_fluid::drag::{relaxation_time, DragLaw};
use solver::two_fluid::kinetic_theory as shared;

/// Maximum packing a_max of physics.md 1.3 [-].
pub const DEFAULT_ALPHA_MAX: f64 = shared::DEFAULT_ALPHA_MAX;
/// Restitution coefficient e of physics.md 1.3 [-].
pub const DEFAULT_RESTITUTION: f64 = shared::DEFAULT_RESTITUTION;

/// Radial distribution function g0 = (1 - a_s/a_max)^(-2.5 a_max) [-]
/// (physics.md 1.3), for 0 <= a_s < a_max <= 1.
pub fn radial_distribution(alpha_s: f64, alpha_max: f64) -> Result<f64> {
    let a_max = in_range(
        "alpha_max",
        alpha_max,
        f64::MIN_POSITIVE,
        1.0 + f64::EPSILON,
        "must lie in (0, 1]",
    )?;
    let a = in_range("alpha_s", alpha_s, 0.0, a_max, "must lie in [0, alpha_max)")?;
    Ok(shared::radial_distribution(a, a_max))
}

/// Collision frequency 1/tau_c = 24 a_s g0 / d_s sqrt(Theta/pi) [1/s]
/// (physics.md 1.3); 0 for a_s = 0 or Theta = 0.
pub fn collision_frequency(
    alpha_s: f64,
    radial_distribution: f64,
    diameter: f64,
    granular_temperature: f64,
) -> Result<f64> {
    let a = non_negative("alpha_s", alpha_s)?;
    let g0 = positive("radial_distribution", radial_distribution)?;
    let d = positive("particle_diameter", diameter)?;
    let theta = non_negative("granular_temperature", granular_temperature)?;
    Ok(shared::collision_frequency(a, g0, d, theta))
}

/// A gas phase (physics.md 1.1 defaults: air at ambient conditions).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gas {
    /// Density rho_g [kg/m^3].
    pub density: f64,
    /// Dynamic viscosity mu_g [Pa s].
    pub viscosity: f64,
}

impl Gas {
    /// Ambient air: rho_g = 1.18 kg/m^3, mu_g = 1.8e-5 Pa s (physics.md 1.1).
    pub fn ambient_air() -> Self {
        Self {
            density: materials::air::DENSITY,
            viscosity: materials::air::VISCOSITY,
        }
    }
}

/// Gas-particle relaxation time tau_F [s] of physics.md 1.2,
/// 1/tau_F = (3/4) (rho_g/rho_s) |U_g - U_s| Cd / d_s, for solid fraction
/// `alpha_s` (a_g = 1 - a_s), particle density [kg/m^3] and diameter [m], and
/// slip speed |U_g - U_s| [m/s] (0 gives the Stokes-like limit
/// 1/tau_F = 18 mu_g a_g^-2.7 / (rho_s d^2) for a_g >= 0.7 or where Wen-Yu is the min).
pub fn drag_relaxation_time(
    alpha_s: f64,
    particle_density: f64,
    diameter: f64,
    gas: &Gas,
    slip: f64,
) -> Result<f64> {
    let a_s = in_range("alpha_s", alpha_s, 0.0, 1.0, "must lie in [0, 1)")?;
    let rho_s = positive("particle_density", particle_density)?;
    let d = positive("particle_diameter", diameter)?;
    positive("gas_density", gas.density)?;
    positive("gas_viscosity", gas.viscosity)?;
    let slip = non_negative("slip_velocity", slip)?;
    Ok(relaxation_time(
        DragLaw::WenYuErgun,
        1.0 - a_s,
        rho_s,
        gas.density,
        gas.viscosity,
        d,
        slip,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn radial_distribution_values() {
        assert_eq!(radial_distribution(0.0, 0.64).unwrap(), 1.0);
        let g = radial_distribution(0.5, 0.64).unwrap();
        assert!((g - (1.0 - 0.5 / 0.64_f64).powf(-1.6)).abs() < 1e-13);
        assert!(matches!(
            radial_distribution(0.64, 0.64),
            Err(e) if e.to_string().contains("invalid parameter `alpha_s`")
        ));
        assert!(matches!(
            radial_distribution(-0.1, 0.64),
            Err(e) if e.to_string().contains("invalid parameter `alpha_s`")
        ));
        assert!(matches!(
            radial_distribution(f64::NAN, 0.64),
            Err(e) if e.to_string().contains("invalid parameter `alpha_s`")
        ));
    }

    #[test]
    fn stokes_limit_and_ergun_check() {
        let air = Gas::ambient_air();
        let (rho, d) = (2476.0, 267e-6);
        // The drag coefficient K_gs = a_s rho_s / tau_F [kg/(m^3 s)] (physics.md 1.2).
        let drag_coefficient = |a_s: f64, slip: f64| {
            a_s * rho / drag_relaxation_time(a_s, rho, d, &air, slip).unwrap()
        };
        // Dilute, zero slip: Stokes, 1/tau_F = 18 mu / (rho d^2).
        let tau = drag_relaxation_time(0.0, rho, d, &air, 0.0).unwrap();
        let stokes = rho * d * d / (18.0 * air.viscosity);
        assert!(((tau - stokes) / stokes).abs() < 1e-13);
        // Continuity at zero slip: tiny slip differs from zero slip by the Re^0.687 term only.
        let t0 = drag_relaxation_time(0.3, rho, d, &air, 0.0).unwrap();
        let t1 = drag_relaxation_time(0.3, rho, d, &air, 1e-9).unwrap();
        assert!(((t0 - t1) / t0).abs() < 1e-6);
        // Ergun branch in K form: K = 150 a_s^2 mu/(a_g d^2) + 1.75 a_s rho_g |dU|/d (physics.md 1.2).
        // At a_s = 0.55, slip 1 m/s, Ergun is the smaller Cd.
        let (a_s, slip) = (0.55, 1.0);
        let a_g: f64 = 1.0 - a_s;
        let k = drag_coefficient(a_s, slip);
        let ergun =
            150.0 * a_s * a_s * air.viscosity / (a_g * d * d) + 1.75 * a_s * air.density * slip / d;
        let re = a_g * air.density * slip * d / air.viscosity;
        let wen_yu = 0.75 * a_s * air.density * slip / d * 24.0 / re
            * (1.0 + 0.15 * re.powf(0.687))
            * a_g.powf(-1.7);
        assert!(ergun < wen_yu);
        assert!(((k - ergun) / ergun).abs() < 1e-12);
        // Wen-Yu in K form at a_g >= 0.7: (3/4) Cd a_s a_g rho_g |dU|/d a_g^-2.7.
        let (a_s, slip) = (0.2, 0.3);
        let a_g: f64 = 1.0 - a_s;
        let re = a_g * air.density * slip * d / air.viscosity;
        let cd_single = 24.0 / re * (1.0 + 0.15 * re.powf(0.687));
        let gidaspow = 0.75 * cd_single * a_s * a_g * air.density * slip / d * a_g.powf(-2.7);
        let k = drag_coefficient(a_s, slip);
        assert!(((k - gidaspow) / gidaspow).abs() < 1e-12);
    }

    #[test]
    fn collision_frequency_formula_and_errors() {
        let f = collision_frequency(0.5, 2.0, 1e-4, 1e-2).unwrap();
        assert!((f - 24.0 * 0.5 * 2.0 / 1e-4 * (1e-2 / PI).sqrt()).abs() < 1e-9);
        assert_eq!(collision_frequency(0.0, 1.0, 1e-4, 1e-2).unwrap(), 0.0);
        assert!(matches!(
            collision_frequency(0.5, 1.0, 0.0, 1e-2),
            Err(e) if e.to_string().contains("invalid parameter `particle_diameter`")
        ));
        assert!(matches!(
            drag_relaxation_time(1.0, 2476.0, 1e-4, &Gas::ambient_air(), 0.0),
            Err(e) if e.to_string().contains("invalid parameter `alpha_s`")
        ));
    }
}
