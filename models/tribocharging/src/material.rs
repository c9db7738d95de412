//! Particle and wall properties used by the contact and charging laws
//! (physics.md 3.1; values from cases.md "Materials").

use crate::error::Result;
use crate::validate::{poisson_ratio, positive};
use std::f64::consts::PI;

/// Density of the glass beads (SGB, MGB, CGB), cases.md [kg/m^3].
pub use materials::glass::DENSITY as GLASS_DENSITY;
/// Poisson ratio of the glass beads, cases.md [-].
pub use materials::glass::POISSON_RATIO as GLASS_POISSON_RATIO;
/// Young's modulus of the glass beads, cases.md [Pa].
pub use materials::glass::YOUNGS_MODULUS as GLASS_YOUNGS_MODULUS;

/// A spherical, elastic particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Particle {
    /// Diameter d_p [m].
    pub diameter: f64,
    /// Material density rho_p [kg/m^3].
    pub density: f64,
    /// Young's modulus Y_p [Pa].
    pub youngs_modulus: f64,
    /// Poisson ratio nu_p [-].
    pub poisson_ratio: f64,
}

impl Particle {
    /// A particle, validated: positive diameter, density and modulus, Poisson
    /// ratio in (-1, 0.5].
    pub fn new(
        diameter: f64,
        density: f64,
        youngs_modulus: f64,
        poisson_ratio_value: f64,
    ) -> Result<Self> {
        Ok(Self {
            diameter: positive("particle_diameter", diameter)?,
            density: positive("particle_density", density)?,
            youngs_modulus: positive("particle_youngs_modulus", youngs_modulus)?,
            poisson_ratio: poisson_ratio("particle_poisson_ratio", poisson_ratio_value)?,
        })
    }

    /// A glass bead of diameter `diameter` [m] (cases.md: rho 2476.1 kg/m^3,
    /// Y 46.2 GPa, nu 0.245).
    pub fn glass_bead(diameter: f64) -> Result<Self> {
        Self::new(
            diameter,
            GLASS_DENSITY,
            GLASS_YOUNGS_MODULUS,
            GLASS_POISSON_RATIO,
        )
    }

    /// Re-checks the fields (they are public and may have been edited).
    pub fn validate(&self) -> Result<()> {
        Self::new(
            self.diameter,
            self.density,
            self.youngs_modulus,
            self.poisson_ratio,
        )
        .map(|_| ())
    }

    /// Radius R_p = d_p / 2 [m].
    pub fn radius(&self) -> f64 {
        0.5 * self.diameter
    }

    /// Volume pi d_p^3 / 6 [m^3].
    pub fn volume(&self) -> f64 {
        PI * self.diameter.powi(3) / 6.0
    }

    /// Mass m_p = rho_p pi d_p^3 / 6 [kg].
    pub fn mass(&self) -> f64 {
        self.density * self.volume()
    }

    /// The elastic half of the effective modulus, (1 - nu_p^2) / Y_p [1/Pa]
    /// (physics.md 3.1).
    pub fn compliance(&self) -> f64 {
        (1.0 - self.poisson_ratio * self.poisson_ratio) / self.youngs_modulus
    }
}

/// The elastic properties of a wall (physics.md 3.1: a particle of infinite
/// mass and radius, at rest).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElasticWall {
    /// Young's modulus Y_w [Pa].
    pub youngs_modulus: f64,
    /// Poisson ratio nu_w [-].
    pub poisson_ratio: f64,
}

impl ElasticWall {
    /// A wall, validated.
    pub fn new(youngs_modulus: f64, poisson_ratio_value: f64) -> Result<Self> {
        Ok(Self {
            youngs_modulus: positive("wall_youngs_modulus", youngs_modulus)?,
            poisson_ratio: poisson_ratio("wall_poisson_ratio", poisson_ratio_value)?,
        })
    }

    /// A wall as stiff as the particle (the physics.md 3.4 parameter set's
    /// assumption, giving Y* = Y / (2 (1 - nu^2))).
    pub fn as_stiff_as(particle: &Particle) -> Self {
        Self {
            youngs_modulus: particle.youngs_modulus,
            poisson_ratio: particle.poisson_ratio,
        }
    }

    /// A PMMA (Plexiglas) wall with typical values Y_w = 3 GPa, nu_w = 0.37
    /// (physics.md 3.4: typical values, not given in the source).
    pub fn pmma() -> Self {
        Self {
            youngs_modulus: materials::pmma::YOUNGS_MODULUS,
            poisson_ratio: materials::pmma::POISSON_RATIO,
        }
    }

    /// (1 - nu_w^2) / Y_w [1/Pa].
    pub fn compliance(&self) -> f64 {
        (1.0 - self.poisson_ratio * self.poisson_ratio) / self.youngs_modulus
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mass_of_an_mgb_bead() {
        let p = Particle::glass_bead(267e-6).unwrap();
        let m = 2476.1 * PI / 6.0 * 267e-6_f64.powi(3);
        assert!(((p.mass() - m) / m).abs() < 1e-15);
        assert_eq!(p.radius(), 133.5e-6);
    }

    #[test]
    fn bad_particles_are_errors() {
        assert!(matches!(
            Particle::glass_bead(0.0),
            Err(e) if e.to_string().contains("invalid parameter `particle_diameter`")
        ));
        assert!(matches!(
            Particle::glass_bead(f64::NAN),
            Err(e) if e.to_string().contains("invalid parameter `particle_diameter`")
        ));
        assert!(matches!(
            Particle::new(1e-4, -1.0, 1e9, 0.3),
            Err(e) if e.to_string().contains("invalid parameter `particle_density`")
        ));
        assert!(matches!(
            Particle::new(1e-4, 1000.0, 1e9, 0.7),
            Err(e) if e.to_string().contains("invalid parameter `particle_poisson_ratio`")
        ));
        assert!(matches!(
            ElasticWall::new(0.0, 0.3),
            Err(e) if e.to_string().contains("invalid parameter `wall_youngs_modulus`")
        ));
        let mut p = Particle::glass_bead(1e-4).unwrap();
        p.density = f64::INFINITY;
        assert!(matches!(
            p.validate(),
            Err(e) if e.to_string().contains("invalid parameter `particle_density`")
        ));
    }
}
