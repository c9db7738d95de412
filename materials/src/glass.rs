//! Soda-lime glass, the material of the SGB, MGB and CGB beads (cases.md "Materials").

/// Density of the glass beads [kg/m^3].
pub const DENSITY: f64 = 2476.1;
/// Young's modulus Y [Pa].
pub const YOUNGS_MODULUS: f64 = 46.2e9;
/// Poisson ratio nu [-].
pub const POISSON_RATIO: f64 = 0.245;
/// Relative permittivity [-]: an *assumed* value (6). Neither the source nor
/// physics.md gives the particle permittivity; tables for soda-lime glass
/// give roughly 6 to 7.5. Only the Bruggeman helper
/// `electrostatics::PermittivityModel::bruggeman_glass_in_air` and the demo's
/// `--eps-particle` default use it; the electrostatics unit has no default.
pub const RELATIVE_PERMITTIVITY: f64 = 6.0;
/// Work function of glass (SiO2) [V] (physics.md 3.2, cases.md: ~5 eV).
pub const WORK_FUNCTION: f64 = 5.0;
