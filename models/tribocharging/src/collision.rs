//! Charge gained by a particle in one wall collision: the condenser model of
//! physics.md 3.2.
//!
//! ```text
//!   chi+ = chi- + (A_max eps0 / m_p) (dPhi_wp / delta_c - E_wall.n)
//!   E_wall.n = chi- m_p / (pi eps0 d_p^2) - sigma_wall / (2 eps0)
//! ```

use crate::constants::VACUUM_PERMITTIVITY;
use crate::error::Result;
use crate::material::Particle;
use crate::validate::{finite, non_negative, positive};
use std::f64::consts::PI;

/// Cut-off distance delta_c of the condenser model, physics.md 3.2 [m].
pub const DEFAULT_CUTOFF_DISTANCE: f64 = 1e-7;
/// Work function of glass (SiO2), physics.md 3.2 / cases.md [V].
pub use materials::glass::WORK_FUNCTION as GLASS_WORK_FUNCTION;
/// Work function of PMMA, physics.md 3.2 / cases.md [V].
pub use materials::pmma::WORK_FUNCTION as PMMA_WORK_FUNCTION;

/// The parameters of the condenser charging model (physics.md 3.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CondenserModel {
    /// Work-function difference wall minus particle, dPhi_wp [V].
    pub work_function_difference: f64,
    /// Cut-off distance delta_c [m].
    pub cutoff_distance: f64,
    /// Wall surface charge sigma_wall [C/m^2].
    pub wall_surface_charge: f64,
}

impl CondenserModel {
    /// A validated model: finite dPhi_wp and sigma_wall, positive delta_c.
    pub fn new(
        work_function_difference: f64,
        cutoff_distance: f64,
        wall_surface_charge: f64,
    ) -> Result<Self> {
        Ok(Self {
            work_function_difference: finite("work_function_difference", work_function_difference)?,
            cutoff_distance: positive("cutoff_distance", cutoff_distance)?,
            wall_surface_charge: finite("wall_surface_charge", wall_surface_charge)?,
        })
    }

    /// Glass beads in a PMMA column: dPhi_wp = 3.5 - 5.0 = -1.5 V, delta_c = 1e-7 m,
    /// uncharged wall (physics.md 3.3).
    pub fn glass_in_pmma() -> Self {
        Self {
            work_function_difference: PMMA_WORK_FUNCTION - GLASS_WORK_FUNCTION,
            cutoff_distance: DEFAULT_CUTOFF_DISTANCE,
            wall_surface_charge: 0.0,
        }
    }

    /// Re-checks the (public) fields.
    pub fn validate(&self) -> Result<()> {
        Self::new(
            self.work_function_difference,
            self.cutoff_distance,
            self.wall_surface_charge,
        )
        .map(|_| ())
    }
}

/// Normal field at the wall seen by the particle,
/// E_wall.n = chi- m_p / (pi eps0 d_p^2) - sigma_wall / (2 eps0) [V/m]
/// (physics.md 3.2), for incident charge per mass `chi_minus` [C/kg].
pub fn wall_normal_field(
    particle: &Particle,
    chi_minus: f64,
    wall_surface_charge: f64,
) -> Result<f64> {
    particle.validate()?;
    let chi = finite("chi_minus", chi_minus)?;
    let sigma = finite("wall_surface_charge", wall_surface_charge)?;
    Ok(
        chi * particle.mass() / (PI * VACUUM_PERMITTIVITY * particle.diameter.powi(2))
            - sigma / (2.0 * VACUUM_PERMITTIVITY),
    )
}

/// Charge per mass after one wall collision, chi+ [C/kg], for a contact area
/// `contact_area` A_max [m^2] (from [`crate::contact::wall_max_contact_area`]),
/// incident charge per mass `chi_minus` [C/kg], with E_wall.n from
/// [`wall_normal_field`] (physics.md 3.2).
pub fn charge_after_wall_collision(
    particle: &Particle,
    model: &CondenserModel,
    contact_area: f64,
    chi_minus: f64,
) -> Result<f64> {
    model.validate()?;
    let e_n = wall_normal_field(particle, chi_minus, model.wall_surface_charge)?;
    charge_after_wall_collision_in_field(particle, model, contact_area, chi_minus, e_n)
}

/// As [`charge_after_wall_collision`] but with the normal field E_wall.n [V/m]
/// supplied by the caller (e.g. from the electrostatics unit).
pub fn charge_after_wall_collision_in_field(
    particle: &Particle,
    model: &CondenserModel,
    contact_area: f64,
    chi_minus: f64,
    wall_normal_field: f64,
) -> Result<f64> {
    particle.validate()?;
    model.validate()?;
    let area = non_negative("contact_area", contact_area)?;
    let chi = finite("chi_minus", chi_minus)?;
    let e_n = finite("wall_normal_field", wall_normal_field)?;
    Ok(chi
        + area * VACUUM_PERMITTIVITY / particle.mass()
            * (model.work_function_difference / model.cutoff_distance - e_n))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::{particle_wall_modulus, wall_max_contact_area, HertzBracket};
    use crate::material::ElasticWall;

    fn setup() -> (Particle, f64) {
        let p = Particle::glass_bead(267e-6).unwrap();
        let a = wall_max_contact_area(
            &p,
            particle_wall_modulus(&p, &ElasticWall::pmma()).unwrap(),
            0.1,
            HertzBracket::Hertz16,
        )
        .unwrap();
        (p, a)
    }

    #[test]
    fn collisions_relax_towards_the_equilibrium_charge() {
        // chi+ - chi_eq = (1 - A/(pi d^2)) (chi- - chi_eq), chi_eq of physics.md 3.3.
        let (p, a) = setup();
        for sigma in [0.0, 3e-6, -1e-5] {
            let m = CondenserModel::new(-1.5, 1e-7, sigma).unwrap();
            let chi_eq = PI * p.diameter.powi(2) / p.mass()
                * VACUUM_PERMITTIVITY
                * (m.work_function_difference / m.cutoff_distance
                    + sigma / (2.0 * VACUUM_PERMITTIVITY));
            // Fixed point.
            let fixed = charge_after_wall_collision(&p, &m, a, chi_eq).unwrap();
            assert!(((fixed - chi_eq) / chi_eq).abs() < 1e-12);
            let factor = 1.0 - a / (PI * p.diameter.powi(2));
            for chi in [0.0, 1e-4, -5e-3] {
                let after = charge_after_wall_collision(&p, &m, a, chi).unwrap();
                let expect = chi_eq + factor * (chi - chi_eq);
                assert!((after - expect).abs() < 1e-12 * chi_eq.abs());
            }
        }
    }

    #[test]
    fn glass_charges_negative_in_pmma() {
        let (p, a) = setup();
        let after =
            charge_after_wall_collision(&p, &CondenserModel::glass_in_pmma(), a, 0.0).unwrap();
        assert!(after < 0.0);
        // A positive E_wall.n adds to the (negative) gain: chi+ - chi- ~ (dPhi/delta_c - E.n).
        let m = CondenserModel::glass_in_pmma();
        let with_field = charge_after_wall_collision_in_field(&p, &m, a, 0.0, 1e6).unwrap();
        assert!(with_field < after);
    }

    #[test]
    fn bad_input_is_an_error() {
        let (p, a) = setup();
        let m = CondenserModel::glass_in_pmma();
        assert!(matches!(
            charge_after_wall_collision(&p, &m, -a, 0.0),
            Err(e) if e.to_string().contains("invalid parameter `contact_area`")
        ));
        assert!(matches!(
            charge_after_wall_collision(&p, &m, a, f64::NAN),
            Err(e) if e.to_string().contains("invalid parameter `chi_minus`")
        ));
        assert!(matches!(
            CondenserModel::new(-1.5, 0.0, 0.0),
            Err(e) if e.to_string().contains("invalid parameter `cutoff_distance`")
        ));
    }
}
