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
};
pub use viscosity::{bulk_viscosity, shear_viscosity};

/// Restitution coefficient of physics.md 1.3 (baseline) [-].
pub const DEFAULT_RESTITUTION: f64 = 0.9;
/// Maximum packing a_max of physics.md 1.3 [-].
pub const DEFAULT_ALPHA_MAX: f64 = 0.64;
