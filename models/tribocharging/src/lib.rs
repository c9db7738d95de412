//! Tribocharge / wall-layer unit (physics.md sec. 3).
//!
//! The physics, one concept per module, each citing its physics.md section:
//!
//! - [`material`], [`contact`]: particles, walls and the Hertzian contact area (3.1);
//! - [`collision`]: the condenser charge gain of one wall collision (3.2);
//! - [`wall_flux`]: the Maxwellian wall charge flux, its coefficient and chi_eq (3.3);
//! - [`kinetic_theory`], [`dispersion`], [`times`]: g0, tau_c, tau_F (1.2, 1.3),
//!   the Montilla dispersion coefficients and the characteristic times (3.4);
//! - [`trapping`], [`enhanced_flux`]: the wall-layer trapping law, eq. 5.10, and the
//!   inhibited wall fluxes 5.14 / 5.15 (3.6);
//! - [`zero_d`]: the 0-D charging model of dropped and wall charges (3.6, 3.7);
//! - [`transport`]: the implicit charge transport field equation on a grid (3.5);
//! - [`charge_field`]: the field model of the tribocharge field unit: chi per phase with
//!   the wall's own charge, air breakdown and the trapping diagnostics (3.2-3.6).
//!
//! Constants and material properties come from the `materials` crate (re-exported in
//! [`constants`] and [`material`]); the lab-data analysis is the `lab-analysis` crate.
//!
//! Units are SI throughout; "charge" without qualifier is charge per mass chi [C/kg].

pub mod charge_field;
pub mod collision;
pub mod constants;
pub mod contact;
pub mod dispersion;
pub mod enhanced_flux;
pub mod error;
pub mod gamma;
pub mod kinetic_theory;
pub mod material;
pub mod times;
pub mod transport;
pub mod trapping;
mod validate;
pub mod wall_flux;
pub mod zero_d;

pub use error::{Result, TribochargingError};
