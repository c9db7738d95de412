//! PMMA (Plexiglas), the column wall of the lab pilot (cases.md "Facility").

/// Work function [V] (physics.md 3.2, cases.md: ~3.5 eV).
pub const WORK_FUNCTION: f64 = 3.5;
/// Young's modulus Y_w [Pa] (physics.md 3.4: a typical value, not given in the source).
pub const YOUNGS_MODULUS: f64 = 3.0e9;
/// Poisson ratio nu_w [-] (physics.md 3.4: a typical value, not given in the source).
pub const POISSON_RATIO: f64 = 0.37;
