//! Numerics shared by every tribobed unit.
//!
//! The user's path reads as the architecture: a [`Grid`] (2-D planar x-z or
//! axisymmetric r-z, uniform or stretched) carries the metric; a [`Field`] holds
//! one row-major array of cell- or face-centred values; [`operators`] are the
//! conservative finite-volume gradient, divergence and variable-coefficient
//! diffusion (Laplacian) operators; [`linear`] solves the systems they assemble
//! (geometric multigrid, conjugate gradients, faer sparse direct);
//! [`two_fluid`] is the Euler-Euler gas + N solids CFD model built on them.
//!
//! Indexing convention everywhere: cell `(i, k)` with `i` along x (or r) and `k`
//! along z; row-major with `i` fastest, `index = k * nx + i`.

pub mod boundary;
pub mod elementary;
pub mod error;
pub mod field;
pub mod grid;
pub mod linear;
pub mod operators;
pub mod random;
pub mod simd;
pub mod two_fluid;

pub use boundary::{Boundaries, BoundaryKind, Side};
pub use error::SolverError;
pub use field::{Field, Location};
pub use grid::{Geometry, Grid};
