//! Scalar boundary conditions, one per side of the grid.

use crate::boundary::Side;
use crate::error::SolverError;

/// Boundary values on one side: one value for the whole side, or one per face
/// (in the side's face order: along x for south/north, along z for west/east).
#[derive(Debug, Clone, PartialEq)]
pub enum BcValues {
    Uniform(f64),
    PerFace(Vec<f64>),
}

impl BcValues {
    /// Value at face `j` of the side.
    #[inline]
    pub fn at(&self, j: usize) -> f64 {
        match self {
            BcValues::Uniform(v) => *v,
            BcValues::PerFace(v) => v[j],
        }
    }
}

/// The condition on one side.
#[derive(Debug, Clone, PartialEq)]
pub enum SideBc {
    /// Fixed value of the unknown on the face (e.g. phi = 0 on a grounded wall).
    Dirichlet(BcValues),
    /// Fixed outward normal derivative du/dn on the face (0: no flux).
    Neumann(BcValues),
}

impl SideBc {
    /// Homogeneous Dirichlet, u = 0.
    pub fn zero_value() -> Self {
        SideBc::Dirichlet(BcValues::Uniform(0.0))
    }
    /// Homogeneous Neumann, du/dn = 0.
    pub fn zero_gradient() -> Self {
        SideBc::Neumann(BcValues::Uniform(0.0))
    }
    /// True for a Dirichlet condition.
    pub fn is_dirichlet(&self) -> bool {
        matches!(self, SideBc::Dirichlet(_))
    }
    fn values(&self) -> &BcValues {
        match self {
            SideBc::Dirichlet(v) | SideBc::Neumann(v) => v,
        }
    }
}

/// Boundary conditions on all four sides of a grid.
///
/// On an axis side of an axisymmetric grid the face area is zero, so whatever
/// is given there carries no flux.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarBc {
    pub west: SideBc,
    pub east: SideBc,
    pub south: SideBc,
    pub north: SideBc,
}

impl ScalarBc {
    /// The same condition on every side.
    pub fn all(bc: SideBc) -> Self {
        Self {
            west: bc.clone(),
            east: bc.clone(),
            south: bc.clone(),
            north: bc,
        }
    }
    /// The condition on one side.
    pub fn get(&self, side: Side) -> &SideBc {
        match side {
            Side::West => &self.west,
            Side::East => &self.east,
            Side::South => &self.south,
            Side::North => &self.north,
        }
    }
    /// True if at least one side fixes the value (the operator is then nonsingular).
    pub fn has_dirichlet(&self) -> bool {
        Side::ALL.iter().any(|s| self.get(*s).is_dirichlet())
    }

    /// Checks per-face value counts against a grid of `nx * nz` cells and that
    /// every value is finite.
    pub fn check(&self, nx: usize, nz: usize) -> Result<(), SolverError> {
        for side in Side::ALL {
            let n = match side {
                Side::West | Side::East => nz,
                Side::South | Side::North => nx,
            };
            match self.get(side).values() {
                BcValues::Uniform(v) => {
                    if !v.is_finite() {
                        return Err(SolverError::InvalidBoundary(format!(
                            "{side:?} boundary value {v} is not finite"
                        )));
                    }
                }
                BcValues::PerFace(v) => {
                    if v.len() != n {
                        return Err(SolverError::SizeMismatch {
                            what: format!("{side:?} boundary values"),
                            expected: n,
                            got: v.len(),
                        });
                    }
                    if v.iter().any(|x| !x.is_finite()) {
                        return Err(SolverError::InvalidBoundary(format!(
                            "{side:?} boundary values contain a non-finite number"
                        )));
                    }
                }
            }
        }
        Ok(())
    }
}
