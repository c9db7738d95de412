//! The electric field `E = -grad phi` on faces and at cell centres.

use crate::wall_bc::WallBc;
use solver::operators::{cell_gradient, DiffusionOperator};
use solver::Field;

/// The electric field [V/m] of a potential.
#[derive(Debug, Clone, PartialEq)]
pub struct ElectricField {
    /// Normal component `E_x = -dphi/dx` on x-faces (FaceX) [V/m]; on boundary
    /// faces from the boundary condition (grounded wall: phi = 0 at the face;
    /// insulating wall: the bed-side field, W3 of [`crate::wall_bc`]).
    pub ex_faces: Field,
    /// Normal component `E_z = -dphi/dz` on z-faces (FaceZ) [V/m].
    pub ez_faces: Field,
    /// `E_x` at cell centres (mean of the cell's two x-faces) [V/m].
    pub ex: Field,
    /// `E_z` at cell centres [V/m].
    pub ez: Field,
}

impl ElectricField {
    /// `E = -grad phi` for the potential `phi` [V] (per cell) of the problem `op`,
    /// from the same discrete face gradients the operator's fluxes use.
    pub fn from_potential(op: &DiffusionOperator, phi: &[f64]) -> Self {
        Self::from_potential_walls(op, phi, &WallBc::default())
    }

    /// As [`Self::from_potential`] for an operator assembled with insulating
    /// wall faces `walls`: there the operator's Dirichlet gradient is scaled by
    /// `k_eff / k` to the bed-side gradient `-F / k` (W3) before the cell
    /// averages are taken. Empty `walls`: [`Self::from_potential`].
    pub fn from_potential_walls(op: &DiffusionOperator, phi: &[f64], walls: &WallBc) -> Self {
        let (mut gx, mut gz) = op.face_gradients(phi);
        walls.to_bed_gradients(op.grid(), &mut gx, &mut gz);
        gx.as_mut_slice().iter_mut().for_each(|v| *v = -*v);
        gz.as_mut_slice().iter_mut().for_each(|v| *v = -*v);
        let (ex, ez) = cell_gradient(op.grid(), &gx, &gz);
        Self {
            ex_faces: gx,
            ez_faces: gz,
            ex,
            ez,
        }
    }

    /// Largest field magnitude at a cell centre [V/m].
    pub fn max_cell_magnitude(&self) -> f64 {
        self.ex
            .as_slice()
            .iter()
            .zip(self.ez.as_slice())
            .map(|(x, z)| x.hypot(*z))
            .fold(0.0, f64::max)
    }
}
