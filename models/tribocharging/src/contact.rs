//! Hertzian (elastic) contact of a single collision, physics.md 3.1.
//!
//! Reduced mass m* = (1/m_p + 1/m_q)^-1, effective radius R* = R_p R_q/(R_p + R_q),
//! effective modulus 1/Y* = (1 - nu_p^2)/Y_p + (1 - nu_q^2)/Y_q. The maximum
//! overlap delta_max = ((5/4) m*/k)^(2/5) V^(4/5) with k = (4/3) sqrt(R*) Y*
//! gives the maximum contact area
//!
//! ```text
//!   A_max = 2 pi R* (15 m* / (C Y* sqrt(R*)))^(2/5) |V.n|^(4/5),   C = 16 (Hertz) or 32 (Kolehmainen et al. 2018)
//! ```
//!
//! and for the wall (infinite mass and radius, at rest)
//! `A_max = pi d_p beta' |c.n|^(4/5)`, `beta' = (15 m_p / (C Y* sqrt(d_p/2)))^(2/5)`.

use crate::error::Result;
use crate::material::{ElasticWall, Particle};
use crate::validate::{non_negative, positive};
use std::f64::consts::PI;

/// The constant in the bracket of A_max (physics.md 3.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum HertzBracket {
    /// 16, from the Hertz energy balance (default).
    #[default]
    Hertz16,
    /// 32, as written by Kolehmainen et al. (2018).
    Kolehmainen32,
}

impl HertzBracket {
    /// The constant C (16 or 32).
    pub fn value(self) -> f64 {
        match self {
            HertzBracket::Hertz16 => 16.0,
            HertzBracket::Kolehmainen32 => 32.0,
        }
    }
}

/// Reduced mass m* = (1/m_p + 1/m_q)^-1 [kg] of two bodies of masses [kg].
pub fn reduced_mass(mass_p: f64, mass_q: f64) -> Result<f64> {
    let (mp, mq) = (positive("mass_p", mass_p)?, positive("mass_q", mass_q)?);
    Ok(1.0 / (1.0 / mp + 1.0 / mq))
}

/// Effective radius R* = R_p R_q / (R_p + R_q) [m] of two spheres of radii [m].
pub fn effective_radius(radius_p: f64, radius_q: f64) -> Result<f64> {
    let (rp, rq) = (
        positive("radius_p", radius_p)?,
        positive("radius_q", radius_q)?,
    );
    Ok(rp * rq / (rp + rq))
}

/// Effective modulus Y* [Pa] from 1/Y* = (1 - nu_p^2)/Y_p + (1 - nu_q^2)/Y_q.
pub fn effective_modulus(
    youngs_p: f64,
    poisson_p: f64,
    youngs_q: f64,
    poisson_q: f64,
) -> Result<f64> {
    let p = ElasticWall::new(youngs_p, poisson_p)?;
    let q = ElasticWall::new(youngs_q, poisson_q)?;
    Ok(1.0 / (p.compliance() + q.compliance()))
}

/// Effective modulus Y* [Pa] of a particle against a wall.
pub fn particle_wall_modulus(particle: &Particle, wall: &ElasticWall) -> Result<f64> {
    particle.validate()?;
    Ok(1.0 / (particle.compliance() + wall.compliance()))
}

/// The effective properties of one colliding pair (physics.md 3.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactPair {
    /// Reduced mass m* [kg].
    pub reduced_mass: f64,
    /// Effective radius R* [m].
    pub effective_radius: f64,
    /// Effective modulus Y* [Pa].
    pub effective_modulus: f64,
}

impl ContactPair {
    /// The pair of two particles.
    pub fn particle_particle(p: &Particle, q: &Particle) -> Result<Self> {
        p.validate()?;
        q.validate()?;
        Ok(Self {
            reduced_mass: reduced_mass(p.mass(), q.mass())?,
            effective_radius: effective_radius(p.radius(), q.radius())?,
            effective_modulus: 1.0 / (p.compliance() + q.compliance()),
        })
    }

    /// Maximum overlap delta_max = (15 m* V^2 / (16 Y* sqrt(R*)))^(2/5) [m] for a
    /// normal impact speed `normal_speed` = |V.n| [m/s] (physics.md 3.1, from
    /// (1/2) m* V^2 = (8/15) Y* sqrt(R*) delta^(5/2)).
    pub fn max_overlap(&self, normal_speed: f64) -> Result<f64> {
        let v = non_negative("normal_speed", normal_speed.abs())?;
        Ok((15.0 * self.reduced_mass * v * v
            / (16.0 * self.effective_modulus * self.effective_radius.sqrt()))
        .powf(0.4))
    }

    /// Maximum contact area A_max [m^2] at normal impact speed |V.n| [m/s]
    /// (physics.md 3.1).
    pub fn max_contact_area(&self, normal_speed: f64, bracket: HertzBracket) -> Result<f64> {
        let v = non_negative("normal_speed", normal_speed.abs())?;
        let r = self.effective_radius;
        let bracket_term = (15.0 * self.reduced_mass
            / (bracket.value() * self.effective_modulus * r.sqrt()))
        .powf(0.4);
        Ok(2.0 * PI * r * bracket_term * v.powf(0.8))
    }
}

/// beta' = (15 m_p / (C Y* sqrt(d_p/2)))^(2/5) [m^(1/5) s^(4/5)] of a particle
/// hitting a wall with effective modulus `effective_modulus` Y* [Pa]
/// (physics.md 3.1).
pub fn wall_beta_prime(
    particle: &Particle,
    effective_modulus: f64,
    bracket: HertzBracket,
) -> Result<f64> {
    particle.validate()?;
    let y = positive("effective_modulus", effective_modulus)?;
    Ok((15.0 * particle.mass() / (bracket.value() * y * particle.radius().sqrt())).powf(0.4))
}

/// Maximum contact area A_max = pi d_p beta' |c.n|^(4/5) [m^2] of a particle
/// hitting a wall at normal speed |c.n| [m/s] (physics.md 3.1).
pub fn wall_max_contact_area(
    particle: &Particle,
    effective_modulus: f64,
    normal_speed: f64,
    bracket: HertzBracket,
) -> Result<f64> {
    let v = non_negative("normal_speed", normal_speed.abs())?;
    Ok(PI
        * particle.diameter
        * wall_beta_prime(particle, effective_modulus, bracket)?
        * v.powf(0.8))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mgb() -> Particle {
        Particle::glass_bead(267e-6).unwrap()
    }

    #[test]
    fn effective_properties() {
        assert!((reduced_mass(2.0, 2.0).unwrap() - 1.0).abs() < 1e-15);
        assert!((effective_radius(1.0, 1.0).unwrap() - 0.5).abs() < 1e-15);
        // Y* of glass on glass = Y / (2 (1 - nu^2)) = 24.6 GPa (physics.md 3.4).
        let p = mgb();
        let y = particle_wall_modulus(&p, &ElasticWall::as_stiff_as(&p)).unwrap();
        assert!((y - 46.2e9 / (2.0 * (1.0 - 0.245_f64.powi(2)))).abs() < 1e-3);
        assert!((y / 1e9 - 24.6).abs() < 0.05);
        // Against a PMMA wall, physics.md 3.4 says Y* ~ 3.2 GPa.
        let y_pmma = particle_wall_modulus(&p, &ElasticWall::pmma()).unwrap();
        assert!((y_pmma / 1e9 - 3.2).abs() < 0.05, "{y_pmma}");
        assert!(matches!(
            effective_modulus(1e9, 0.3, -1e9, 0.3),
            Err(e) if e.to_string().contains("invalid parameter `wall_youngs_modulus`")
        ));
    }

    #[test]
    fn contact_area_is_hertz_energy_balance() {
        // A_max = 2 pi R* delta_max with (1/2) m* V^2 = (8/15) Y* sqrt(R*) delta^(5/2).
        let p = mgb();
        let q = Particle::glass_bead(100e-6).unwrap();
        let pair = ContactPair::particle_particle(&p, &q).unwrap();
        for v in [1e-3, 0.1, 2.0] {
            let a = pair.max_contact_area(v, HertzBracket::Hertz16).unwrap();
            let delta = a / (2.0 * PI * pair.effective_radius);
            let elastic = 8.0 / 15.0
                * pair.effective_modulus
                * pair.effective_radius.sqrt()
                * delta.powf(2.5);
            let kinetic = 0.5 * pair.reduced_mass * v * v;
            assert!(((elastic - kinetic) / kinetic).abs() < 1e-12);
            let d2 = pair.max_overlap(v).unwrap();
            assert!(((d2 - delta) / delta).abs() < 1e-12);
            // Kolehmainen's 32: the area is (16/32)^(2/5) of Hertz's.
            let ak = pair
                .max_contact_area(v, HertzBracket::Kolehmainen32)
                .unwrap();
            assert!((ak / a - 0.5_f64.powf(0.4)).abs() < 1e-14);
        }
    }

    #[test]
    fn wall_is_the_limit_of_a_huge_particle() {
        let p = mgb();
        let y_star = particle_wall_modulus(&p, &ElasticWall::as_stiff_as(&p)).unwrap();
        let v = 0.05;
        for bracket in [HertzBracket::Hertz16, HertzBracket::Kolehmainen32] {
            let wall = wall_max_contact_area(&p, y_star, v, bracket).unwrap();
            // A particle of 1e6 times the radius (1e18 times the mass), same Y*.
            let pair = ContactPair {
                reduced_mass: reduced_mass(p.mass(), p.mass() * 1e18).unwrap(),
                effective_radius: effective_radius(p.radius(), p.radius() * 1e6).unwrap(),
                effective_modulus: y_star,
            };
            let big = pair.max_contact_area(v, bracket).unwrap();
            assert!(((big - wall) / wall).abs() < 5e-6, "{big} vs {wall}");
        }
        // Units/scaling: A ~ |c.n|^(4/5), sign of the speed irrelevant.
        let a1 = wall_max_contact_area(&p, y_star, 1.0, HertzBracket::Hertz16).unwrap();
        let a2 = wall_max_contact_area(&p, y_star, -32.0, HertzBracket::Hertz16).unwrap();
        assert!((a2 / a1 - 16.0).abs() < 1e-12);
    }

    #[test]
    fn bad_input_is_an_error() {
        let p = mgb();
        assert!(matches!(
            wall_max_contact_area(&p, 0.0, 1.0, HertzBracket::Hertz16),
            Err(e) if e.to_string().contains("invalid parameter `effective_modulus`")
        ));
        assert!(matches!(
            wall_max_contact_area(&p, 1e9, f64::NAN, HertzBracket::Hertz16),
            Err(e) if e.to_string().contains("invalid parameter `normal_speed`")
        ));
        assert!(matches!(
            reduced_mass(-1.0, 1.0),
            Err(e) if e.to_string().contains("invalid parameter `mass_p`")
        ));
        assert!(matches!(
            effective_radius(1.0, f64::NAN),
            Err(e) if e.to_string().contains("invalid parameter `radius_q`")
        ));
    }
}
