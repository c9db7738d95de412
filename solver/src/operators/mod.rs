//! Conservative finite-volume operators on a [`crate::Grid`].
//!
//! - [`advection`]: TVD-limited upwind face values of a cell scalar.
//! - [`bc`]: per-side scalar boundary conditions (Dirichlet, Neumann).
//! - [`face_average`]: cell-to-face coefficient averaging (harmonic, for
//!   conductivities such as the permittivity).
//! - [`diffusion`]: the assembled variable-coefficient Laplacian
//!   `div(k grad u)` (five-point, symmetric positive definite after sign flip).
//! - [`stencil`]: the neighbour sum of a five-point cell system, shared by
//!   every system on the grid.
//! - [`gradient`] and [`divergence`]: face gradients to cell gradients, and face
//!   fluxes to the cell divergence.

pub mod advection;
pub mod bc;
pub mod diffusion;
pub mod divergence;
pub mod face_average;
pub mod gradient;
pub mod stencil;

pub use advection::Limiter;
pub use bc::{BcValues, ScalarBc, SideBc};
pub use diffusion::DiffusionOperator;
pub use divergence::divergence;
pub use face_average::harmonic_face_coefficients;
pub use gradient::cell_gradient;
