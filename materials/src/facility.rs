//! The lab pilot (cases.md "Facility").

/// Column inner diameter D [m].
pub const COLUMN_DIAMETER: f64 = 0.1;
/// Column height [m].
pub const COLUMN_HEIGHT: f64 = 1.0;
/// Powder mass in every experiment [kg].
pub const BED_MASS: f64 = 2.0;
