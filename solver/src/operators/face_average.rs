//! Cell-to-face averaging of diffusion coefficients.

use crate::error::SolverError;
use crate::field::{Field, Location};
use crate::grid::Grid;

/// Face coefficients from cell values by the distance-weighted harmonic mean,
/// `k_f = (d_P + d_N) / (d_P / k_P + d_N / k_N)` with `d` the centre-to-face
/// distances. This is the mean that keeps the flux continuous across a jump in
/// `k` (e.g. the permittivity at a bed surface). Boundary faces take the value
/// of their cell. Returns `(FaceX, FaceZ)` fields; errors on non-positive or
/// non-finite cell values.
pub fn harmonic_face_coefficients(
    grid: &Grid,
    cell: &Field,
) -> Result<(Field, Field), SolverError> {
    cell.check_on(grid, Location::Cell, "diffusion coefficient")?;
    if let Some(p) = cell
        .as_slice()
        .iter()
        .position(|v| !(v.is_finite() && *v > 0.0))
    {
        return Err(SolverError::InvalidValue(format!(
            "diffusion coefficient must be positive and finite, cell ({}, {}) has {}",
            p % grid.nx(),
            p / grid.nx(),
            cell.as_slice()[p]
        )));
    }
    let (nx, nz) = (grid.nx(), grid.nz());
    let mut kx = Field::zeros(grid, Location::FaceX);
    let mut kz = Field::zeros(grid, Location::FaceZ);
    for k in 0..nz {
        for i in 0..=nx {
            let v = if i == 0 {
                cell.at(0, k)
            } else if i == nx {
                cell.at(nx - 1, k)
            } else {
                let dw = grid.x_faces()[i] - grid.xc(i - 1);
                let de = grid.xc(i) - grid.x_faces()[i];
                (dw + de) / (dw / cell.at(i - 1, k) + de / cell.at(i, k))
            };
            *kx.at_mut(i, k) = v;
        }
    }
    for k in 0..=nz {
        for i in 0..nx {
            let v = if k == 0 {
                cell.at(i, 0)
            } else if k == nz {
                cell.at(i, nz - 1)
            } else {
                let ds = grid.z_faces()[k] - grid.zc(k - 1);
                let dn = grid.zc(k) - grid.z_faces()[k];
                (ds + dn) / (ds / cell.at(i, k - 1) + dn / cell.at(i, k))
            };
            *kz.at_mut(i, k) = v;
        }
    }
    Ok((kx, kz))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Boundaries, Geometry};

    #[test]
    fn harmonic_mean_of_a_jump() {
        let g = Grid::uniform(Geometry::Planar, 2, 1, 2.0, 1.0, Boundaries::closed_box()).unwrap();
        let c = Field::from_vec(&g, Location::Cell, vec![1.0, 5.0]).unwrap();
        let (kx, _) = harmonic_face_coefficients(&g, &c).unwrap();
        assert!((kx.at(1, 0) - 2.0 / (1.0 + 0.2)).abs() < 1e-15);
        assert_eq!(kx.at(0, 0), 1.0);
        assert_eq!(kx.at(2, 0), 5.0);
        let bad = Field::from_vec(&g, Location::Cell, vec![1.0, -5.0]).unwrap();
        assert!(matches!(
            harmonic_face_coefficients(&g, &bad),
            Err(e) if e.to_string().contains("invalid value: diffusion coefficient must be")
        ));
    }
}
