//! Charge dispersion coefficients of Montilla et al., physics.md 3.4, for the
//! charge transport equation of physics.md 3.5.
//!
//! ```text
//!   beta  = eps0 pi d_p (15 m_p / (C Y sqrt(d_p/2)))^(2/5),   gamma = pi eps0 d_p^2,   C = 16 (or 32)
//!   D_coll   = d_p^4 (beta/gamma) g0 n_p Theta^(9/10) Y11
//!   D_kin    = (Theta [+ second term, see KineticNumerator]) / ((1/3)(1+e)/tau_c + 1/tau_F + (2/5)(3-e)/tau_xi)
//!   eta_coll = (3/2) d_p^3 (beta/gamma) g0 n_p Theta^(2/5) Y22
//!   1/tau_xi = Y31 d_p^2 (beta/gamma) n_p g0 Theta^(9/10)
//!   n_p = 6 a_p / (pi d_p^3)
//! ```
//!
//! `beta` is eps0 times the wall-contact `pi d_p beta'` of physics.md 3.1, so we
//! evaluate `Y` as the same effective modulus Y* the contact law uses (for the
//! physics.md 3.4 parameter set Y* = Y/(2(1-nu^2))). Using Y = 46.2 GPa instead
//! changes beta/gamma by (Y*/Y)^(2/5) ~ 0.78 and with it only the negligible
//! terms D_coll, eta_coll and 1/tau_xi. For the same reason beta holds the
//! constant C of the A_max bracket (16 in physics.md 3.4; Kolehmainen's 32,
//! physics.md 3.1, multiplies beta by 2^(-2/5), like A_max, C_bc and k).

use crate::contact::HertzBracket;
use crate::error::{Result, TribochargingError};
use crate::gamma::gamma;
use crate::kinetic_theory::{collision_frequency, radial_distribution};
use crate::material::Particle;
use crate::validate::{in_range, non_negative, positive};
use std::f64::consts::PI;

/// The numerical constants of the Montilla coefficients (physics.md 3.4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MontillaConstants {
    /// Y11 of D_coll [-]; a parameter because the source's typesetting is garbled
    /// **[fix]**; default 2^(57/10) 5/(3*19*7) Gamma(12/5) Gamma(3/2).
    pub y11: f64,
    /// Y21 = Y22 / Y31 [-].
    pub y21: f64,
    /// Y22 = 2^(14/5) 5/(3*19) Gamma(29/10) Gamma(3/2) [-].
    pub y22: f64,
    /// Y31 = 2^(24/5)/7 Gamma(24/10) Gamma(3/2) [-].
    pub y31: f64,
}

impl Default for MontillaConstants {
    fn default() -> Self {
        let g32 = gamma(1.5);
        let y22 = 2f64.powf(2.8) * 5.0 / (3.0 * 19.0) * gamma(2.9) * g32;
        let y31 = 2f64.powf(4.8) / 7.0 * gamma(2.4) * g32;
        Self {
            y11: 2f64.powf(5.7) * 5.0 / (3.0 * 19.0 * 7.0) * gamma(2.4) * g32,
            y21: y22 / y31,
            y22,
            y31,
        }
    }
}

impl MontillaConstants {
    /// The defaults with a different Y11.
    pub fn with_y11(y11: f64) -> Result<Self> {
        Ok(Self {
            y11: non_negative("y11", y11)?,
            ..Self::default()
        })
    }
}

/// What to do with the dimensionally inconsistent second numerator term of
/// D_kin, `Y21 tau_xi^-1 d_p Theta` (physics.md 3.4 **[fix]**).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum KineticNumerator {
    /// Drop it: numerator Theta (default; the term is ~1e-7 of Theta).
    #[default]
    Drop,
    /// Use the dimensionally consistent `Y21 d_p sqrt(Theta) / tau_xi`.
    SqrtTheta,
}

/// The local state the coefficients depend on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DispersionInputs {
    /// The particles (diameter d_p [m], density rho_p [kg/m^3]).
    pub particle: Particle,
    /// Modulus used in beta [Pa] (the contact's Y*, see the module docs).
    pub effective_modulus: f64,
    /// The A_max bracket constant in beta (physics.md 3.1; the contact's).
    pub bracket: HertzBracket,
    /// Solid volume fraction a_p [-], in [0, alpha_max).
    pub alpha_p: f64,
    /// Maximum packing a_max [-] (physics.md 1.3: 0.64).
    pub alpha_max: f64,
    /// Granular temperature Theta [m^2/s^2].
    pub granular_temperature: f64,
    /// Particle-particle restitution e [-] (physics.md 1.3: 0.9).
    pub restitution: f64,
    /// Inverse gas-particle relaxation time 1/tau_F [1/s] (0: no gas).
    pub inverse_drag_relaxation_time: f64,
}

/// The coefficients and the intermediate quantities, all SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DispersionCoefficients {
    /// Number density n_p = 6 a_p / (pi d_p^3) [1/m^3].
    pub number_density: f64,
    /// Radial distribution g0 [-].
    pub radial_distribution: f64,
    /// beta / gamma [s^(4/5) m^(-4/5)].
    pub beta_over_gamma: f64,
    /// Collision frequency 1/tau_c [1/s].
    pub collision_frequency: f64,
    /// Charge-correlation frequency 1/tau_xi [1/s].
    pub inverse_tau_xi: f64,
    /// Collisional dispersion D_coll [m^2/s].
    pub d_coll: f64,
    /// Kinetic dispersion D_kin [m^2/s].
    pub d_kin: f64,
    /// eta_coll [-].
    pub eta_coll: f64,
}

impl DispersionCoefficients {
    /// The total D = D_coll + (1 + eta_coll) D_kin [m^2/s] of physics.md 3.5.
    pub fn total(&self) -> f64 {
        self.d_coll + (1.0 + self.eta_coll) * self.d_kin
    }
}

/// The Montilla coefficients of physics.md 3.4.
pub fn montilla_dispersion(
    inputs: &DispersionInputs,
    constants: &MontillaConstants,
    numerator: KineticNumerator,
) -> Result<DispersionCoefficients> {
    let p = &inputs.particle;
    p.validate()?;
    let y = positive("effective_modulus", inputs.effective_modulus)?;
    let g0 = radial_distribution(inputs.alpha_p, inputs.alpha_max)?;
    let theta = non_negative("granular_temperature", inputs.granular_temperature)?;
    let e = in_range(
        "restitution",
        inputs.restitution,
        0.0,
        1.0 + f64::EPSILON,
        "must lie in [0, 1]",
    )?;
    let inv_tau_f = non_negative(
        "inverse_drag_relaxation_time",
        inputs.inverse_drag_relaxation_time,
    )?;
    for (name, v) in [
        ("y11", constants.y11),
        ("y21", constants.y21),
        ("y22", constants.y22),
        ("y31", constants.y31),
    ] {
        non_negative(name, v)?;
    }
    let d = p.diameter;
    let n_p = 6.0 * inputs.alpha_p / (PI * d.powi(3));
    // beta/gamma = (1/d_p) (15 m_p / (C Y sqrt(d_p/2)))^(2/5) (physics.md 3.4, C of 3.1).
    let beta_over_gamma =
        (15.0 * p.mass() / (inputs.bracket.value() * y * (0.5 * d).sqrt())).powf(0.4) / d;
    let theta_9_10 = theta.powf(0.9);
    let inv_tau_c = collision_frequency(inputs.alpha_p, g0, d, theta)?;
    let inv_tau_xi = constants.y31 * d * d * beta_over_gamma * n_p * g0 * theta_9_10;
    let d_coll = d.powi(4) * beta_over_gamma * g0 * n_p * theta_9_10 * constants.y11;
    let eta_coll = 1.5 * d.powi(3) * beta_over_gamma * g0 * n_p * theta.powf(0.4) * constants.y22;
    let num = match numerator {
        KineticNumerator::Drop => theta,
        KineticNumerator::SqrtTheta => theta + constants.y21 * d * theta.sqrt() * inv_tau_xi,
    };
    let den = (1.0 + e) / 3.0 * inv_tau_c + inv_tau_f + 0.4 * (3.0 - e) * inv_tau_xi;
    let d_kin = if num == 0.0 {
        0.0
    } else if den > 0.0 {
        num / den
    } else {
        return Err(TribochargingError::OutOfValidity(
            "D_kin is unbounded: no collisions (a_p = 0) and no gas drag (1/tau_F = 0) with Theta > 0".into(),
        ));
    };
    Ok(DispersionCoefficients {
        number_density: n_p,
        radial_distribution: g0,
        beta_over_gamma,
        collision_frequency: inv_tau_c,
        inverse_tau_xi: inv_tau_xi,
        d_coll,
        d_kin,
        eta_coll,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constants_match_their_formulas() {
        // Independent Gamma values (CPython math.gamma): Gamma(2.9), Gamma(2.4), Gamma(1.5).
        let (g29, g24, g15) = (
            1.827_355_080_624_035_3,
            1.242_169_344_504_305_2,
            0.886_226_925_452_758,
        );
        let c = MontillaConstants::default();
        let y22 = 2f64.powf(14.0 / 5.0) * 5.0 / 57.0 * g29 * g15;
        let y31 = 2f64.powf(24.0 / 5.0) / 7.0 * g24 * g15;
        let y11 = 2f64.powf(57.0 / 10.0) * 5.0 / 399.0 * g24 * g15;
        assert!((c.y22 - y22).abs() < 1e-13 * y22);
        assert!((c.y31 - y31).abs() < 1e-13 * y31);
        assert!((c.y11 - y11).abs() < 1e-13 * y11);
        assert!((c.y21 - y22 / y31).abs() < 1e-13);
        assert!(matches!(
            MontillaConstants::with_y11(-1.0),
            Err(e) if e.to_string().contains("invalid parameter `y11`")
        ));
    }

    fn inputs(alpha_p: f64, theta: f64) -> DispersionInputs {
        let p = Particle::new(267e-6, 2476.0, 46.2e9, 0.245).unwrap();
        DispersionInputs {
            particle: p,
            effective_modulus: 46.2e9 / (2.0 * (1.0 - 0.245f64.powi(2))),
            bracket: HertzBracket::Hertz16,
            alpha_p,
            alpha_max: 0.64,
            granular_temperature: theta,
            restitution: 0.9,
            inverse_drag_relaxation_time: 10.0,
        }
    }

    #[test]
    fn scalings_and_limits() {
        let c = MontillaConstants::default();
        let a = montilla_dispersion(&inputs(0.5, 1e-5), &c, KineticNumerator::Drop).unwrap();
        let b = montilla_dispersion(&inputs(0.5, 1e-3), &c, KineticNumerator::Drop).unwrap();
        // D_coll and 1/tau_xi ~ Theta^(9/10), eta_coll ~ Theta^(2/5).
        assert!((b.d_coll / a.d_coll - 100f64.powf(0.9)).abs() < 1e-9);
        assert!((b.inverse_tau_xi / a.inverse_tau_xi - 100f64.powf(0.9)).abs() < 1e-9);
        assert!((b.eta_coll / a.eta_coll - 100f64.powf(0.4)).abs() < 1e-9);
        // n_p d_p^3 = 6 a_p / pi.
        assert!((a.number_density * 267e-6f64.powi(3) - 3.0 / PI).abs() < 1e-12);
        // D_kin by hand (numerator Theta).
        let den = 1.9 / 3.0 * a.collision_frequency + 10.0 + 0.4 * 2.1 * a.inverse_tau_xi;
        assert!((a.d_kin - 1e-5 / den).abs() < 1e-12 * a.d_kin);
        // The physics.md 3.4 [fix] claims: D_coll negligible, the second term ~1e-7 of Theta order.
        assert!(a.d_coll < 0.01 * a.d_kin);
        let s = montilla_dispersion(&inputs(0.5, 1e-5), &c, KineticNumerator::SqrtTheta).unwrap();
        assert!(s.d_kin > a.d_kin && (s.d_kin / a.d_kin - 1.0) < 1e-3);
        // Zero Theta: nothing moves.
        let z = montilla_dispersion(&inputs(0.5, 0.0), &c, KineticNumerator::Drop).unwrap();
        assert_eq!(z.total(), 0.0);
        // No collisions and no drag: unbounded, an error rather than inf.
        let mut free = inputs(0.0, 1e-3);
        free.inverse_drag_relaxation_time = 0.0;
        assert!(matches!(
            montilla_dispersion(&free, &c, KineticNumerator::Drop),
            Err(e) if e.to_string().contains("outside the validity range: D_kin is unbounded")
        ));
        let mut bad = inputs(0.7, 1e-3);
        assert!(matches!(
            montilla_dispersion(&bad, &c, KineticNumerator::Drop),
            Err(e) if e.to_string().contains("invalid parameter `alpha_s`")
        ));
        bad.alpha_p = 0.4;
        bad.granular_temperature = f64::NAN;
        assert!(matches!(
            montilla_dispersion(&bad, &c, KineticNumerator::Drop),
            Err(e) if e.to_string().contains("invalid parameter `granular_temperature`")
        ));
    }
}
