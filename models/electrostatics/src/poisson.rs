//! The Poisson problem for the potential (physics.md sec. 2):
//!
//! ```text
//!   div( eps0 eps_m grad phi ) = - q_v
//! ```
//!
//! assembled as the five-point finite-volume operator
//! `A = -div(eps0 eps_m grad .)` of [`solver::operators::DiffusionOperator`],
//! with the face permittivity the distance-weighted harmonic mean of the two
//! cells (flux-continuous across a bed surface). Boundary conditions follow the
//! grid's boundary kinds: phi = 0 on a (grounded) `Wall`, or with
//! [`WallModel::Insulating`] the Robin condition of a charged dielectric wall
//! (see [`crate::wall_bc`], eqs. W1-W3); zero normal gradient
//! at `Inlet`, `Outlet` and `Symmetry`; an `Axis` carries no flux (zero area).
//! At least one side must be a wall, otherwise phi is defined only up to a
//! constant (and a net charge has no solution).

use crate::constants::VACUUM_PERMITTIVITY;
use crate::error::ElectrostaticsError;
use crate::wall_bc::{WallBc, WallCharge, WallModel};
use solver::linear::{LinearSolver, SolveOptions, SolveStats};
use solver::operators::{
    harmonic_face_coefficients, BcValues, DiffusionOperator, ScalarBc, SideBc,
};
use solver::{BoundaryKind, Field, Grid, Location, Side};

/// The potential's boundary conditions from the grid's boundary kinds
/// (grounded walls).
pub fn potential_bc(grid: &Grid) -> Result<ScalarBc, ElectrostaticsError> {
    potential_bc_walls(grid, &WallBc::default())
}

/// The potential's boundary conditions with the wall faces of `walls`:
/// Dirichlet `sigma R_w` on an insulating side (W3), phi = 0 on a grounded one.
pub fn potential_bc_walls(grid: &Grid, walls: &WallBc) -> Result<ScalarBc, ElectrostaticsError> {
    let b = grid.boundaries();
    let side_bc = |side: Side| match b.get(side) {
        BoundaryKind::Wall => match walls.dirichlet_values(side) {
            Some(v) => SideBc::Dirichlet(BcValues::PerFace(v)),
            None => SideBc::zero_value(),
        },
        BoundaryKind::Inlet
        | BoundaryKind::Outlet
        | BoundaryKind::Symmetry
        | BoundaryKind::Axis => SideBc::zero_gradient(),
    };
    let bc = ScalarBc {
        west: side_bc(Side::West),
        east: side_bc(Side::East),
        south: side_bc(Side::South),
        north: side_bc(Side::North),
    };
    if !bc.has_dirichlet() {
        return Err(ElectrostaticsError::InvalidConfig(
            "the grid has no wall: the potential needs at least one grounded wall (phi = 0)".into(),
        ));
    }
    Ok(bc)
}

/// Assembles `A = -div(eps0 eps_m grad .)` on `grid` from the per-cell mixture
/// relative permittivity `eps_m` [-] (row-major, positive and finite).
pub fn assemble_poisson(
    grid: &Grid,
    eps_m: &[f64],
) -> Result<DiffusionOperator, ElectrostaticsError> {
    Ok(assemble_poisson_walls(grid, eps_m, &WallModel::Grounded, &WallCharge::default())?.0)
}

/// As [`assemble_poisson`], with the wall model `wall` and the wall's own
/// surface charge `charge` [C/m^2] (used by an insulating wall only): on an
/// insulating wall face the coefficient is `k_eff = k h / (h + k R_w)` and the
/// Dirichlet value `sigma R_w` (W3). Returns the operator and the insulating
/// faces (empty for grounded walls, whose operator is [`assemble_poisson`]'s).
pub fn assemble_poisson_walls(
    grid: &Grid,
    eps_m: &[f64],
    wall: &WallModel,
    charge: &WallCharge,
) -> Result<(DiffusionOperator, WallBc), ElectrostaticsError> {
    wall.validate()?;
    if eps_m.len() != grid.n_cells() {
        return Err(ElectrostaticsError::InvalidInput(format!(
            "eps_m has {} values for {} cells",
            eps_m.len(),
            grid.n_cells()
        )));
    }
    if let Some(p) = eps_m.iter().position(|e| !(e.is_finite() && *e > 0.0)) {
        return Err(ElectrostaticsError::InvalidPermittivity(format!(
            "mixture permittivity in cell {p} must be positive and finite, got {}",
            eps_m[p]
        )));
    }
    let absolute: Vec<f64> = eps_m.iter().map(|e| VACUUM_PERMITTIVITY * e).collect();
    let cell = Field::from_vec(grid, Location::Cell, absolute)?;
    let (mut kx, mut kz) = harmonic_face_coefficients(grid, &cell)?;
    let walls = WallBc::apply(grid, wall, charge, &mut kx, &mut kz)?;
    let bc = potential_bc_walls(grid, &walls)?;
    Ok((DiffusionOperator::assemble(grid, kx, kz, bc)?, walls))
}

/// Right-hand side `b` of `A phi = b` for the volume charge density `q_v`
/// [C/m^3] per cell: the source of `div(eps0 eps_m grad phi) = f` is `f = -q_v`.
pub fn poisson_rhs(op: &DiffusionOperator, q_v: &[f64]) -> Result<Vec<f64>, ElectrostaticsError> {
    let f: Vec<f64> = q_v.iter().map(|q| -q).collect();
    let f = Field::from_vec(op.grid(), Location::Cell, f)?;
    Ok(op.rhs(&f)?)
}

/// Solves `A phi = b` with `solver`, starting from the given `phi` [V] (warm start).
pub fn solve_potential(
    solver: &mut dyn LinearSolver,
    op: &DiffusionOperator,
    b: &[f64],
    phi: &mut [f64],
    opts: &SolveOptions,
) -> Result<SolveStats, ElectrostaticsError> {
    Ok(solver.solve(op, b, phi, opts)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use solver::{Boundaries, Geometry};

    #[test]
    fn boundary_kinds_map_to_potential_conditions() {
        let g = Grid::uniform(Geometry::Planar, 4, 4, 1.0, 1.0, Boundaries::column()).unwrap();
        let bc = potential_bc(&g).unwrap();
        assert!(bc.west.is_dirichlet() && bc.east.is_dirichlet());
        assert!(!bc.south.is_dirichlet() && !bc.north.is_dirichlet());
        // A domain without a grounded wall is refused: tests/bad_input.rs
        // (ElectrostaticsModel::new checks it here first).
    }

    #[test]
    fn bad_permittivity_is_an_error() {
        let g = Grid::uniform(Geometry::Planar, 2, 2, 1.0, 1.0, Boundaries::closed_box()).unwrap();
        assert!(matches!(
            assemble_poisson(&g, &[1.0, 1.0, 0.0, 1.0]),
            Err(e) if e.to_string().contains("invalid permittivity: mixture permittivity in cell")
        ));
        assert!(matches!(
            assemble_poisson(&g, &[1.0, 1.0, f64::NAN, 1.0]),
            Err(e) if e.to_string().contains("invalid permittivity: mixture permittivity in cell")
        ));
        assert!(matches!(
            assemble_poisson(&g, &[1.0, 1.0, 1.0]),
            Err(e) if e.to_string().contains("invalid electrostatics input: eps_m has 3 values for 4 cells")
        ));
    }
}
