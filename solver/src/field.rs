//! One type for cell- and face-centred scalar fields on a [`Grid`].

use crate::error::SolverError;
use crate::grid::Grid;

/// Where the values of a [`Field`] live.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Location {
    /// Cell centres: `nx * nz` values.
    Cell,
    /// x-normal faces: `(nx + 1) * nz` values, face `i` of row `k` at index `k * (nx + 1) + i`.
    FaceX,
    /// z-normal faces: `nx * (nz + 1)` values, face `k` of column `i` at index `k * nx + i`.
    FaceZ,
}

impl Location {
    /// Array shape `(ni, nk)` of this location on a grid of `nx * nz` cells.
    pub fn shape(self, nx: usize, nz: usize) -> (usize, usize) {
        match self {
            Location::Cell => (nx, nz),
            Location::FaceX => (nx + 1, nz),
            Location::FaceZ => (nx, nz + 1),
        }
    }
}

/// A scalar field: one contiguous, row-major array (`i` fastest) of values at
/// one [`Location`]. Units are those of the quantity it holds.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    location: Location,
    ni: usize,
    nk: usize,
    data: Vec<f64>,
}

impl Field {
    /// A field of `value` everywhere at `location` on `grid`.
    pub fn constant(grid: &Grid, location: Location, value: f64) -> Self {
        let (ni, nk) = location.shape(grid.nx(), grid.nz());
        Self {
            location,
            ni,
            nk,
            data: vec![value; ni * nk],
        }
    }

    /// A zero field.
    pub fn zeros(grid: &Grid, location: Location) -> Self {
        Self::constant(grid, location, 0.0)
    }

    /// A field from existing values; errors if the length does not match the grid.
    pub fn from_vec(grid: &Grid, location: Location, data: Vec<f64>) -> Result<Self, SolverError> {
        let (ni, nk) = location.shape(grid.nx(), grid.nz());
        if data.len() != ni * nk {
            return Err(SolverError::SizeMismatch {
                what: format!("{location:?} field on a {}x{} grid", grid.nx(), grid.nz()),
                expected: ni * nk,
                got: data.len(),
            });
        }
        Ok(Self {
            location,
            ni,
            nk,
            data,
        })
    }

    /// A cell field from a function of the cell-centre coordinates `(x, z)` [m].
    pub fn from_fn_cells(grid: &Grid, f: impl Fn(f64, f64) -> f64) -> Self {
        let mut field = Self::zeros(grid, Location::Cell);
        for k in 0..grid.nz() {
            for i in 0..grid.nx() {
                field.data[grid.idx(i, k)] = f(grid.xc(i), grid.zc(k));
            }
        }
        field
    }

    /// Where the values live.
    pub fn location(&self) -> Location {
        self.location
    }
    /// Array extent along x (i).
    pub fn ni(&self) -> usize {
        self.ni
    }
    /// Array extent along z (k).
    pub fn nk(&self) -> usize {
        self.nk
    }
    /// Number of values.
    pub fn len(&self) -> usize {
        self.data.len()
    }
    /// True for an empty field (never for one made on a valid grid).
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }
    /// Row-major index of `(i, k)`.
    #[inline]
    pub fn idx(&self, i: usize, k: usize) -> usize {
        k * self.ni + i
    }
    /// Value at `(i, k)`.
    #[inline]
    pub fn at(&self, i: usize, k: usize) -> f64 {
        self.data[k * self.ni + i]
    }
    /// Mutable value at `(i, k)`.
    #[inline]
    pub fn at_mut(&mut self, i: usize, k: usize) -> &mut f64 {
        &mut self.data[k * self.ni + i]
    }
    /// The values, row-major.
    pub fn as_slice(&self) -> &[f64] {
        &self.data
    }
    /// The values, row-major, mutable.
    pub fn as_mut_slice(&mut self) -> &mut [f64] {
        &mut self.data
    }
    /// The values, consuming the field.
    pub fn into_vec(self) -> Vec<f64> {
        self.data
    }

    /// Errors naming `what` if any value is NaN or infinite.
    pub fn check_finite(&self, what: &str) -> Result<(), SolverError> {
        match self.data.iter().position(|v| !v.is_finite()) {
            None => Ok(()),
            Some(p) => Err(SolverError::InvalidValue(format!(
                "{what} is not finite at ({}, {}): {}",
                p % self.ni,
                p / self.ni,
                self.data[p]
            ))),
        }
    }

    /// Errors if this field is not at `location` on `grid`.
    pub fn check_on(&self, grid: &Grid, location: Location, what: &str) -> Result<(), SolverError> {
        let (ni, nk) = location.shape(grid.nx(), grid.nz());
        if self.location != location || self.ni != ni || self.nk != nk {
            return Err(SolverError::SizeMismatch {
                what: format!(
                    "{what}: expected a {location:?} field of {ni}x{nk}, got {:?} {}x{}",
                    self.location, self.ni, self.nk
                ),
                expected: ni * nk,
                got: self.data.len(),
            });
        }
        Ok(())
    }

    /// Volume integral of a cell field, sum of value * cell volume.
    pub fn integrate(&self, grid: &Grid) -> f64 {
        debug_assert_eq!(self.location, Location::Cell);
        let mut s = 0.0;
        for k in 0..grid.nz() {
            for i in 0..grid.nx() {
                s += self.at(i, k) * grid.cell_volume(i, k);
            }
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Boundaries, Geometry};

    #[test]
    fn shapes_and_indexing() {
        let g = Grid::uniform(Geometry::Planar, 4, 3, 1.0, 1.0, Boundaries::closed_box()).unwrap();
        assert_eq!(Field::zeros(&g, Location::Cell).len(), 12);
        assert_eq!(Field::zeros(&g, Location::FaceX).len(), 15);
        assert_eq!(Field::zeros(&g, Location::FaceZ).len(), 16);
        let f = Field::from_fn_cells(&g, |x, z| x + 10.0 * z);
        assert!((f.at(1, 2) - (0.375 + 10.0 * 2.5 / 3.0)).abs() < 1e-14);
        assert!(matches!(
            Field::from_vec(&g, Location::Cell, vec![0.0; 5]),
            Err(e) if e.to_string().contains("size mismatch for Cell field on a 4x3 grid")
        ));
        let mut bad = f.clone();
        *bad.at_mut(2, 1) = f64::NAN;
        let e = bad.check_finite("alpha").unwrap_err().to_string();
        assert!(e.contains("(2, 1)"), "{e}");
        assert!((Field::constant(&g, Location::Cell, 2.0).integrate(&g) - 2.0).abs() < 1e-14);
    }
}
