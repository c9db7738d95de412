//! Physical constants (physics.md, header).

/// Vacuum permittivity eps0 [F/m] (CODATA 2018; physics.md: 8.8541878128e-12 F/m).
pub const VACUUM_PERMITTIVITY: f64 = 8.854_187_812_8e-12;

/// Gravitational acceleration g [m/s^2] (physics.md: 9.81 m/s^2).
pub const GRAVITY: f64 = 9.81;
