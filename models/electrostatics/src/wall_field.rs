//! The wall-normal electric field on every wall face: the input of the
//! wall-layer trapping law (physics.md 3.6, eq. 5.10), which needs
//! `|grad phi|_wall` where the particles hit the wall.

use crate::field::ElectricField;
use crate::wall_bc::WallBc;
use solver::{BoundaryKind, Grid, Side};

/// The field on one wall face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallFace {
    /// The side of the grid the face is on.
    pub side: Side,
    /// Face index along the side: row `k` on west/east, column `i` on south/north.
    pub index: usize,
    /// Face-centre x (or r) [m].
    pub x: f64,
    /// Face-centre z [m].
    pub z: f64,
    /// Face area in the grid's metric [m per m depth planar, m^2 axisymmetric].
    pub area: f64,
    /// Outward normal component `E . n` [V/m] (n points out of the domain, into
    /// the wall). Negative when E points from the wall into the domain, as for
    /// a negatively charged bed next to a grounded wall.
    pub e_normal: f64,
    /// Potential of the wall's inner surface `phi_s` [V]: 0 on a grounded
    /// wall, `R_w (F + sigma)` on an insulating one (W2 of [`crate::wall_bc`]).
    pub surface_potential: f64,
    /// The wall's own surface charge `sigma` [C/m^2] the solve used (0 on a
    /// grounded wall, where it does not act on the bed).
    pub surface_charge: f64,
}

/// The wall-normal field on all wall faces, ordered west, east, south, north
/// and along each side by increasing index.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WallField {
    /// Every wall face.
    pub faces: Vec<WallFace>,
}

impl WallField {
    /// Collects `E . n` on every face of every side of kind `Wall`.
    pub fn from_field(grid: &Grid, e: &ElectricField) -> Self {
        Self::from_field_walls(grid, e, &WallBc::default())
    }

    /// As [`Self::from_field`], with the insulating faces `walls` (the field
    /// `e` from [`ElectricField::from_potential_walls`]): also the surface
    /// potential `phi_s = R_w (F + sigma)`, `F = k E.n` (W2), and sigma.
    pub fn from_field_walls(grid: &Grid, e: &ElectricField, walls: &WallBc) -> Self {
        let mut w = Self::from_field_grounded(grid, e);
        for f in w.faces.iter_mut() {
            if let Some(face) = walls.on(f.side).get(f.index) {
                // F = D_bed . n = eps0 eps_m E . n on the bed side.
                f.surface_potential = face.surface_potential(face.k * f.e_normal);
                f.surface_charge = face.sigma;
            }
        }
        w
    }

    fn from_field_grounded(grid: &Grid, e: &ElectricField) -> Self {
        let (nx, nz) = (grid.nx(), grid.nz());
        let mut faces = Vec::new();
        for side in Side::ALL {
            if grid.boundaries().get(side) != BoundaryKind::Wall {
                continue;
            }
            match side {
                Side::West | Side::East => {
                    let (i, sign) = if side == Side::West {
                        (0, -1.0)
                    } else {
                        (nx, 1.0)
                    };
                    for k in 0..nz {
                        faces.push(WallFace {
                            side,
                            index: k,
                            x: grid.x_faces()[i],
                            z: grid.zc(k),
                            area: grid.x_face_area(i, k),
                            e_normal: sign * e.ex_faces.at(i, k),
                            surface_potential: 0.0,
                            surface_charge: 0.0,
                        });
                    }
                }
                Side::South | Side::North => {
                    let (k, sign) = if side == Side::South {
                        (0, -1.0)
                    } else {
                        (nz, 1.0)
                    };
                    for i in 0..nx {
                        faces.push(WallFace {
                            side,
                            index: i,
                            x: grid.xc(i),
                            z: grid.z_faces()[k],
                            area: grid.z_face_area(i),
                            e_normal: sign * e.ez_faces.at(i, k),
                            surface_potential: 0.0,
                            surface_charge: 0.0,
                        });
                    }
                }
            }
        }
        Self { faces }
    }

    /// The faces on one side (empty if that side is not a wall).
    pub fn on_side(&self, side: Side) -> impl Iterator<Item = &WallFace> {
        self.faces.iter().filter(move |f| f.side == side)
    }

    /// `E . n` on one side as a plain array, in index order [V/m].
    pub fn normal_field_on(&self, side: Side) -> Vec<f64> {
        self.on_side(side).map(|f| f.e_normal).collect()
    }

    /// `phi_s` on one side as a plain array, in index order [V].
    pub fn surface_potential_on(&self, side: Side) -> Vec<f64> {
        self.on_side(side).map(|f| f.surface_potential).collect()
    }

    /// Largest `|E . n|` over all wall faces [V/m] (0 without walls).
    pub fn max_abs(&self) -> f64 {
        self.faces
            .iter()
            .map(|f| f.e_normal.abs())
            .fold(0.0, f64::max)
    }
}
