//! Kinetic theory of granular flow (physics.md 1.3): the closures of the
//! solids stress and of the granular-temperature equation, one file per
//! closure. Shared by the two-fluid model and by `models/tribocharging` (its
//! dispersion coefficients use the same g0 and tau_c), so the two can never
//! disagree.
//!
//! All functions are plain, branch-light `f64` kernels evaluated once per
//! cell and outer iteration; inputs are validated where the model is built
//! (see [`super::config`]), not here. Symbols: `alpha_s` solids volume
//! fraction [-], `theta` granular temperature Theta [m^2/s^2], `e` the
//! restitution coefficient [-], `d` the particle diameter [m], `rho_s` the
//! particle density [kg/m^3].

pub mod conductivity;
pub mod dissipation;
pub mod pressure;
pub mod radial_distribution;
pub mod viscosity;

pub use conductivity::granular_conductivity;
pub use dissipation::{collision_frequency, collisional_dissipation_rate};
pub use pressure::{granular_pressure, granular_pressure_derivative};
pub use radial_distribution::{
    radial_distribution, radial_distribution_and_derivative, radial_distribution_derivative,
    radial_distribution_in_place, radial_distribution_slope,
};
pub use viscosity::{bulk_viscosity, shear_viscosity};

/// The local state of a solid phase that its kinetic-theory transport
/// coefficients (shear viscosity, Theta conductivity) depend on, besides the
/// grain's own properties.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionalState {
    /// Solids volume fraction a_s [-].
    pub alpha_s: f64,
    /// Radial distribution function g0 at contact [-].
    pub g0: f64,
    /// Granular temperature Theta [m^2/s^2].
    pub theta: f64,
    /// Particle relaxation time tau_F (the cancelled drag form, finite at
    /// zero slip) [s].
    pub tau_f: f64,
    /// Collision frequency 1/tau_c [1/s].
    pub inv_tau_c: f64,
}

/// Restitution coefficient of physics.md 1.3 (baseline) [-].
pub const DEFAULT_RESTITUTION: f64 = 0.9;
/// Maximum packing a_max of physics.md 1.3 [-].
pub const DEFAULT_ALPHA_MAX: f64 = 0.64;
