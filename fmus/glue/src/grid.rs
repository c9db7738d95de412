//! The uniform grid that a shell's domain parameters describe (nx, nz, lx,
//! lz, axisymmetric and column or closed), the same for every unit on it.

use crate::checks::invalid;
use crate::error::UnitError;
use solver::{Boundaries, BoundaryKind, Geometry, Grid};

/// A unit's domain as its parameters give it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Domain {
    /// Cells in x (or r) and z.
    pub nx: u64,
    pub nz: u64,
    /// Width (x, or radius r) and height [m].
    pub lx: f64,
    pub lz: f64,
    /// r-z axisymmetric, the axis on the west side.
    pub axisymmetric: bool,
    /// Walls west and east, inlet south, outlet north; else walls all round
    /// (with the axis on the west side when axisymmetric).
    pub column: bool,
}

impl Domain {
    /// The domain of `cells` (nx, nz) and `lengths` (lx, lz) [m].
    pub fn new(cells: (u64, u64), lengths: (f64, f64), axisymmetric: bool, column: bool) -> Self {
        Self {
            nx: cells.0,
            nz: cells.1,
            lx: lengths.0,
            lz: lengths.1,
            axisymmetric,
            column,
        }
    }

    /// The grid; an impossible one is an invalid value named `name`.
    pub fn grid(&self, name: &str) -> Result<Grid, UnitError> {
        let (geometry, boundaries) = match (self.axisymmetric, self.column) {
            (false, true) => (Geometry::Planar, Boundaries::column()),
            (false, false) => (Geometry::Planar, Boundaries::closed_box()),
            (true, true) => (Geometry::Axisymmetric, Boundaries::axisymmetric_column()),
            (true, false) => (
                Geometry::Axisymmetric,
                Boundaries {
                    west: BoundaryKind::Axis,
                    ..Boundaries::closed_box()
                },
            ),
        };
        Grid::uniform(
            geometry,
            self.nx as usize,
            self.nz as usize,
            self.lx,
            self.lz,
            boundaries,
        )
        .map_err(|e| invalid(name, e.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use solver::Side;

    fn domain(axisymmetric: bool, column: bool) -> Domain {
        Domain::new((4, 8), (0.1, 0.5), axisymmetric, column)
    }

    #[test]
    fn the_flags_pick_geometry_and_boundaries() {
        use BoundaryKind::*;
        for (axi, column, west, south, north) in [
            (false, true, Wall, Inlet, Outlet),
            (false, false, Wall, Wall, Wall),
            (true, true, Axis, Inlet, Outlet),
            (true, false, Axis, Wall, Wall),
        ] {
            let g = domain(axi, column).grid("grid").unwrap();
            let b = g.boundaries();
            assert_eq!(
                (
                    b.get(Side::West),
                    b.get(Side::East),
                    b.get(Side::South),
                    b.get(Side::North)
                ),
                (west, Wall, south, north),
                "axisymmetric {axi}, column {column}"
            );
            assert_eq!(g.geometry() == Geometry::Axisymmetric, axi);
            assert_eq!((g.nx(), g.nz()), (4, 8));
        }
    }

    #[test]
    fn an_impossible_grid_names_the_key() {
        let bad = Domain {
            lx: -1.0,
            ..domain(false, true)
        };
        assert!(matches!(
            bad.grid("nx/nz/lx/lz"),
            Err(UnitError::InvalidValue { name, .. }) if name == "nx/nz/lx/lz"
        ));
    }
}
