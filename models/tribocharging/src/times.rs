//! Characteristic times of wall charging and charge dispersion, physics.md 3.4
//! (order-of-magnitude estimates).
//!
//! ```text
//!   1/tau_Q,wall = (S_wall/V_bed) k                                (corrected, [fix]: a_p cancels)
//!   1/tau_Q,wall = a_p (S_wall/V_bed) (Y_bc/2) (rho_p/Y*)^(2/5) Theta^(9/10)   (source)
//!   1/tau_D      = (D_coll + (1 + eta_coll) D_kin) / L^2
//! ```
//!
//! k holds the constant of the A_max bracket (physics.md 3.1): Kolehmainen's
//! 32 instead of 16 multiplies k by 2^(-2/5), so tau_Q,wall by 2^(2/5) (and
//! beta of the dispersion by 2^(-2/5)).

use crate::contact::HertzBracket;
use crate::dispersion::{
    montilla_dispersion, DispersionCoefficients, DispersionInputs, KineticNumerator,
    MontillaConstants,
};
use crate::error::Result;
use crate::kinetic_theory::{drag_relaxation_time, Gas, DEFAULT_ALPHA_MAX, DEFAULT_RESTITUTION};
use crate::material::Particle;
use crate::validate::{in_range, non_negative, positive};
use crate::wall_flux::{charging_velocity, ChargingVelocityCoefficient};

/// Which expression of tau_Q,wall (physics.md 3.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ChargingTimeForm {
    /// (S/V) k with the corrected coefficient ~0.404 (default).
    #[default]
    Corrected,
    /// The source's a_p (S/V) (Y_bc/2) (...): extra a_p and the low coefficient.
    Source,
}

/// S_wall / V_bed = 4 / D [1/m] of the side wall of a column of diameter D [m].
pub fn side_wall_surface_to_volume(column_diameter: f64) -> Result<f64> {
    Ok(4.0 / positive("column_diameter", column_diameter)?)
}

/// Wall charging time tau_Q,wall [s] (physics.md 3.4) for wall area per bed
/// volume `surface_to_volume` [1/m], solid fraction `alpha_p` (used by the
/// source form only), density [kg/m^3], effective modulus Y* [Pa] and Theta
/// [m^2/s^2], with k from the A_max bracket `bracket` (physics.md 3.1).
/// Infinite at Theta = 0.
pub fn wall_charging_time(
    form: ChargingTimeForm,
    bracket: HertzBracket,
    surface_to_volume: f64,
    alpha_p: f64,
    particle_density: f64,
    effective_modulus: f64,
    granular_temperature: f64,
) -> Result<f64> {
    let s_v = positive("surface_to_volume", surface_to_volume)?;
    let a = in_range("alpha_p", alpha_p, 0.0, 1.0, "must lie in [0, 1)")?;
    let rate = match form {
        ChargingTimeForm::Corrected => {
            s_v * charging_velocity(
                ChargingVelocityCoefficient::Corrected,
                bracket,
                particle_density,
                effective_modulus,
                granular_temperature,
            )?
        }
        ChargingTimeForm::Source => {
            a * s_v
                * charging_velocity(
                    ChargingVelocityCoefficient::Source,
                    bracket,
                    particle_density,
                    effective_modulus,
                    granular_temperature,
                )?
        }
    };
    Ok(1.0 / rate)
}

/// Dispersion time tau_D = L^2 / D [s] for total dispersion D [m^2/s] and
/// length L [m] (physics.md 3.4). Infinite for D = 0.
pub fn dispersion_time(total_dispersion: f64, length: f64) -> Result<f64> {
    let d = non_negative("total_dispersion", total_dispersion)?;
    let l = positive("length", length)?;
    Ok(l * l / d)
}

/// Everything the physics.md 3.4 estimates need.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CharacteristicTimeInputs {
    /// The particles.
    pub particle: Particle,
    /// Effective particle-wall modulus Y* [Pa] (also used in the dispersion's beta).
    pub effective_modulus: f64,
    /// The A_max bracket constant (physics.md 3.1), in k and in the dispersion's beta.
    pub bracket: HertzBracket,
    /// Column diameter D [m] (S_wall/V_bed = 4/D).
    pub column_diameter: f64,
    /// Dispersion length L [m].
    pub length: f64,
    /// Particle-particle restitution e [-].
    pub restitution: f64,
    /// Maximum packing [-].
    pub alpha_max: f64,
    /// Granular temperature Theta [m^2/s^2].
    pub granular_temperature: f64,
    /// Solid fraction a_p for tau_Q (source form only) [-].
    pub alpha_p_charging: f64,
    /// Solid fraction a_p for tau_D [-].
    pub alpha_p_dispersion: f64,
    /// The gas (for tau_F).
    pub gas: Gas,
    /// Gas-solid slip speed for tau_F [m/s]; 0 is the Stokes-like limit of the
    /// cancelled Wen-Yu/Ergun drag (physics.md 1.2).
    pub slip_velocity: f64,
    /// Second numerator term of D_kin.
    pub kinetic_numerator: KineticNumerator,
    /// Montilla constants (Y11 a parameter).
    pub constants: MontillaConstants,
}

impl CharacteristicTimeInputs {
    /// The physics.md 3.4 parameter set: rho_p 2476, d_p 267 um, Y 46.2 GPa,
    /// nu 0.245, wall as stiff as glass (Y* = Y/(2(1-nu^2))), L = 0.05 m,
    /// e = 0.9, Theta = 1e-5 m^2/s^2, a_p 0.4 (tau_Q) / 0.5 (tau_D), D = 0.1 m.
    ///
    /// tau_F is not specified there; we take ambient air and zero slip (the
    /// finite Stokes-like limit of the cancelled drag law). Its term is ~2 % of
    /// the D_kin denominator; a fluidized-bed slip of ~0.3 m/s changes tau_D by < 1 %.
    pub fn physics_3_4() -> Self {
        let (y, nu) = (46.2e9, 0.245);
        Self {
            particle: Particle {
                diameter: 267e-6,
                density: 2476.0,
                youngs_modulus: y,
                poisson_ratio: nu,
            },
            effective_modulus: y / (2.0 * (1.0 - nu * nu)),
            bracket: HertzBracket::Hertz16,
            column_diameter: 0.1,
            length: 0.05,
            restitution: DEFAULT_RESTITUTION,
            alpha_max: DEFAULT_ALPHA_MAX,
            granular_temperature: 1e-5,
            alpha_p_charging: 0.4,
            alpha_p_dispersion: 0.5,
            gas: Gas::ambient_air(),
            slip_velocity: 0.0,
            kinetic_numerator: KineticNumerator::Drop,
            constants: MontillaConstants::default(),
        }
    }

    /// The same inputs with another A_max bracket constant (physics.md 3.1).
    pub fn with_bracket(mut self, bracket: HertzBracket) -> Self {
        self.bracket = bracket;
        self
    }

    /// The same inputs at another granular temperature [m^2/s^2].
    pub fn at_granular_temperature(mut self, granular_temperature: f64) -> Self {
        self.granular_temperature = granular_temperature;
        self
    }

    /// Evaluates both charging times, the dispersion coefficients and tau_D.
    pub fn compute(&self) -> Result<CharacteristicTimes> {
        let s_v = side_wall_surface_to_volume(self.column_diameter)?;
        let tau_q = |form| {
            wall_charging_time(
                form,
                self.bracket,
                s_v,
                self.alpha_p_charging,
                self.particle.density,
                self.effective_modulus,
                self.granular_temperature,
            )
        };
        let tau_f = drag_relaxation_time(
            self.alpha_p_dispersion,
            self.particle.density,
            self.particle.diameter,
            &self.gas,
            self.slip_velocity,
        )?;
        let dispersion = montilla_dispersion(
            &DispersionInputs {
                particle: self.particle,
                effective_modulus: self.effective_modulus,
                bracket: self.bracket,
                alpha_p: self.alpha_p_dispersion,
                alpha_max: self.alpha_max,
                granular_temperature: self.granular_temperature,
                restitution: self.restitution,
                inverse_drag_relaxation_time: 1.0 / tau_f,
            },
            &self.constants,
            self.kinetic_numerator,
        )?;
        Ok(CharacteristicTimes {
            wall_charging_corrected: tau_q(ChargingTimeForm::Corrected)?,
            wall_charging_source: tau_q(ChargingTimeForm::Source)?,
            drag_relaxation_time: tau_f,
            dispersion_time: dispersion_time(dispersion.total(), self.length)?,
            dispersion,
        })
    }
}

/// The physics.md 3.4 estimates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CharacteristicTimes {
    /// tau_Q,wall, corrected form [s].
    pub wall_charging_corrected: f64,
    /// tau_Q,wall, source form [s].
    pub wall_charging_source: f64,
    /// tau_F used in D_kin [s].
    pub drag_relaxation_time: f64,
    /// tau_D [s].
    pub dispersion_time: f64,
    /// The dispersion coefficients behind tau_D.
    pub dispersion: DispersionCoefficients,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn charging_time_scales_as_theta_to_minus_0_9() {
        let base = CharacteristicTimeInputs::physics_3_4();
        let a = base.compute().unwrap();
        let b = base.at_granular_temperature(1e-2).compute().unwrap();
        let expected = 1000f64.powf(-0.9);
        assert!((b.wall_charging_corrected / a.wall_charging_corrected - expected).abs() < 1e-12);
        assert!((b.wall_charging_source / a.wall_charging_source - expected).abs() < 1e-12);
        // Ratio source/corrected = 2^(12/5) / a_p.
        let r = a.wall_charging_source / a.wall_charging_corrected;
        assert!((r - 2f64.powf(2.4) / 0.4).abs() < 1e-10);
        assert!(wall_charging_time(
            ChargingTimeForm::Corrected,
            HertzBracket::Hertz16,
            40.0,
            0.4,
            2476.0,
            2e10,
            0.0
        )
        .unwrap()
        .is_infinite());
        assert!(matches!(
            dispersion_time(-1.0, 0.05),
            Err(e) if e.to_string().contains("invalid parameter `total_dispersion`")
        ));
        assert!(matches!(
            side_wall_surface_to_volume(0.0),
            Err(e) if e.to_string().contains("invalid parameter `column_diameter`")
        ));
        assert!((side_wall_surface_to_volume(0.1).unwrap() - 40.0).abs() < 1e-12);
    }
}
