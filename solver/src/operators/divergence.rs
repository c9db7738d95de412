//! The finite-volume divergence of face fluxes.

use crate::error::SolverError;
use crate::field::{Field, Location};
use crate::grid::Grid;

/// Cell divergence `(1/V) sum_f F_f A_f` (outward) of a vector field given by its
/// face-normal components: `fx` (FaceX, positive along +x) and `fz` (FaceZ,
/// positive along +z), per unit area. Result in [units of F / m].
pub fn divergence(grid: &Grid, fx: &Field, fz: &Field) -> Result<Field, SolverError> {
    fx.check_on(grid, Location::FaceX, "x-face flux")?;
    fz.check_on(grid, Location::FaceZ, "z-face flux")?;
    let mut d = Field::zeros(grid, Location::Cell);
    for k in 0..grid.nz() {
        for i in 0..grid.nx() {
            let net = fx.at(i + 1, k) * grid.x_face_area(i + 1, k)
                - fx.at(i, k) * grid.x_face_area(i, k)
                + (fz.at(i, k + 1) - fz.at(i, k)) * grid.z_face_area(i);
            *d.at_mut(i, k) = net / grid.cell_volume(i, k);
        }
    }
    Ok(d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Boundaries, Geometry};

    #[test]
    fn divergence_of_position_is_dimension() {
        // Planar: div (x, z) = 2; axisymmetric: div (r, z) = (1/r) d(r^2)/dr + 1 = 3.
        for (geom, b, expected) in [
            (Geometry::Planar, Boundaries::closed_box(), 2.0),
            (
                Geometry::Axisymmetric,
                Boundaries::axisymmetric_column(),
                3.0,
            ),
        ] {
            let g = Grid::from_faces(
                geom,
                Grid::stretched_faces(5, 1.0, 1.3).unwrap(),
                Grid::stretched_faces(4, 1.0, 0.7).unwrap(),
                b,
            )
            .unwrap();
            let mut fx = Field::zeros(&g, Location::FaceX);
            let mut fz = Field::zeros(&g, Location::FaceZ);
            for k in 0..g.nz() {
                for i in 0..=g.nx() {
                    *fx.at_mut(i, k) = g.x_faces()[i];
                }
            }
            for k in 0..=g.nz() {
                for i in 0..g.nx() {
                    *fz.at_mut(i, k) = g.z_faces()[k];
                }
            }
            let d = divergence(&g, &fx, &fz).unwrap();
            assert!(
                d.as_slice().iter().all(|v| (v - expected).abs() < 1e-12),
                "{:?}",
                d.as_slice()
            );
        }
    }
}
