//! Air at ambient conditions, the fluidizing gas of the lab pilot
//! (physics.md 1.1; cases.md scene A).

/// Density rho_g [kg/m^3].
pub const DENSITY: f64 = 1.18;
/// Dynamic viscosity mu_g [Pa s].
pub const VISCOSITY: f64 = 1.8e-5;
/// Relative permittivity [-].
pub const RELATIVE_PERMITTIVITY: f64 = 1.0006;
