//! Cell-centred gradients from face-normal gradients.

use crate::field::{Field, Location};
use crate::grid::Grid;

/// Cell-centred gradient components `(du/dx, du/dz)` from the face-normal
/// gradients on x-faces (`gx`, FaceX) and z-faces (`gz`, FaceZ), e.g. from
/// [`crate::operators::DiffusionOperator::face_gradients`]. Each component is
/// the mean of the two faces of the cell, weighted so that a linear `u` is exact
/// on stretched grids too (the cell centre is the midpoint of its faces).
pub fn cell_gradient(grid: &Grid, gx: &Field, gz: &Field) -> (Field, Field) {
    debug_assert_eq!(gx.location(), Location::FaceX);
    debug_assert_eq!(gz.location(), Location::FaceZ);
    let mut cx = Field::zeros(grid, Location::Cell);
    let mut cz = Field::zeros(grid, Location::Cell);
    for k in 0..grid.nz() {
        for i in 0..grid.nx() {
            *cx.at_mut(i, k) = 0.5 * (gx.at(i, k) + gx.at(i + 1, k));
            *cz.at_mut(i, k) = 0.5 * (gz.at(i, k) + gz.at(i, k + 1));
        }
    }
    (cx, cz)
}
