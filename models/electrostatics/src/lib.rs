//! Electrostatics unit (physics.md sec. 2): `div(eps0 eps_m grad phi) = -q_v`,
//! `E = -grad phi`, `F_es,s = q_s a_s E`.
//!
//! The user's path: build a [`solver::Grid`] whose boundary kinds say where the
//! grounded walls are, pick an [`ElectrostaticsConfig`] (permittivity model,
//! linear backend, tolerance, skip tolerance), make an [`ElectrostaticsModel`],
//! and call [`ElectrostaticsModel::solve`] with alpha_s and q_s per phase. The
//! returned [`ElectrostaticsSolution`] holds phi, E (faces and cells), the
//! force per phase, the wall-normal field on every wall face and
//! [`Diagnostics`] (Gauss residual, field energy, solver statistics).
//!
//! - [`permittivity`] and [`bruggeman`]: eps_m (linear fit, Bruggeman, constant).
//! - [`charge`]: q_v = sum_s q_s alpha_s, q_s = rho_s chi_s.
//! - [`poisson`]: boundary conditions, assembly, right-hand side, solve.
//! - [`wall_bc`]: grounded or insulating (charged dielectric, Robin) walls.
//! - [`field`], [`force`], [`wall_field`]: E, F_es,s, E.n on walls.
//! - [`diagnostics`]: Gauss's law on the discrete fluxes, field energy.
//! - [`memory`]: the memory a model of a given size needs, before it is built.

pub mod bruggeman;
pub mod charge;
pub mod config;
pub mod constants;
pub mod diagnostics;
pub mod error;
pub mod field;
pub mod force;
pub mod memory;
pub mod model;
pub mod permittivity;
pub mod poisson;
pub mod wall_bc;
pub mod wall_field;

pub use bruggeman::bruggeman_permittivity;
pub use charge::{charge_density_from_charge_per_mass, volume_charge_density};
pub use config::ElectrostaticsConfig;
pub use constants::VACUUM_PERMITTIVITY;
pub use diagnostics::Diagnostics;
pub use error::ElectrostaticsError;
pub use field::ElectricField;
pub use force::{PhaseFaceForce, PhaseForce};
pub use model::{ElectrostaticsModel, ElectrostaticsSolution, ElectrostaticsState};
pub use permittivity::PermittivityModel;
pub use solver::linear::Backend;
pub use wall_bc::{WallCharge, WallModel};
pub use wall_field::{WallFace, WallField};
