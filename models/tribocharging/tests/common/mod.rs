//! The glass-on-steel wall of the charge-transport tests and the charging
//! velocity it gives.
#![allow(dead_code)]

use solver::{Boundaries, Geometry, Grid};
use tribocharging::contact::HertzBracket;
use tribocharging::enhanced_flux::WallFluxLaw;
use tribocharging::transport::WallChargeBoundary;
use tribocharging::wall_flux::{charging_velocity, ChargingVelocityCoefficient};

/// Particle density, kg/m3 (glass).
pub const RHO_P: f64 = 2476.0;
/// Effective Young's modulus of the contact, Pa.
pub const Y_STAR: f64 = 24.6e9;
/// Equilibrium charge per mass, C/kg.
pub const CHI_EQ: f64 = -1.2e-3;

/// The wall under `law`: the corrected charging-velocity coefficient with
/// the Hertz (16) bracket, [`RHO_P`], [`Y_STAR`], [`CHI_EQ`] and a wall
/// charge of -6e-5 C/kg.
pub fn wall(law: WallFluxLaw) -> WallChargeBoundary {
    WallChargeBoundary {
        law,
        coefficient: ChargingVelocityCoefficient::Corrected,
        bracket: HertzBracket::Hertz16,
        particle_density: RHO_P,
        effective_modulus: Y_STAR,
        chi_eq: CHI_EQ,
        chi_wall: -6e-5,
    }
}

/// The charging velocity k (m/s) of [`wall`] at granular temperature
/// `theta` (m2/s2).
pub fn wall_charging_velocity(theta: f64) -> f64 {
    charging_velocity(
        ChargingVelocityCoefficient::Corrected,
        HertzBracket::Hertz16,
        RHO_P,
        Y_STAR,
        theta,
    )
    .unwrap()
}

/// One closed planar square cell of side `h` (m).
pub fn closed_cell(h: f64) -> Grid {
    Grid::uniform(Geometry::Planar, 1, 1, h, h, Boundaries::closed_box()).unwrap()
}
