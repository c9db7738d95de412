//! The potential's condition on a wall: grounded (phi = 0, the default) or an
//! insulating wall (issue 11 item 5).
//!
//! An insulating wall is a dielectric layer of thickness `t` [m] and relative
//! permittivity `eps_w` [-], grounded on its outside, carrying the surface
//! charge `sigma` [C/m^2] on its inner surface (the wall's own charge, from
//! the tribocharge field unit). Inside the layer there is no charge, so the
//! potential falls from `phi_s` at the inner surface to 0 at the outer one and
//! the displacement flux through the layer is `D_w = phi_s / R_w` per unit
//! inner area, with the layer's resistance to displacement
//!
//! ```text
//!   R_w = t / (eps0 eps_w)                          planar layer            (W1)
//!   R_w = R ln(1 + t/R) / (eps0 eps_w)              cylinder, inner radius R (east side, r-z)
//!   R_w = R ln(R / (R - t)) / (eps0 eps_w)          cylinder, outer radius R (west side, r-z, R > t)
//! ```
//!
//! (the cylindrical forms from `D r = const` in the layer; both tend to (W1)
//! for t << R). Gauss's law on a pillbox across the inner surface, with `n`
//! the bed's outward normal and `F = D_bed . n = -eps0 eps_m dphi/dn`, gives
//!
//! ```text
//!   phi_s / R_w - F = sigma   <=>   eps0 eps_m dphi/dn + phi_s / R_w = sigma   (W2, Robin)
//! ```
//!
//! In the finite-volume operator the bed's half cell next to the face has the
//! conductance `k / h` (`k = eps0 eps_m` on the face, `h` the centre-to-face
//! distance), so `F = (k/h) (phi_P - phi_s)`. With `phi_s = R_w (F + sigma)`
//! from (W2), the two resistances in series give
//!
//! ```text
//!   F = (k_eff / h) (phi_P - sigma R_w),   k_eff = k h / (h + k R_w)            (W3)
//! ```
//!
//! exactly a Dirichlet face with the value `sigma R_w` and the face
//! coefficient `k_eff` in place of `k` (the operator's boundary
//! transmissibility is `coeff * A / h`). The bed-side normal gradient on the
//! face is `-F / k`, i.e. `k_eff / k` times the operator's Dirichlet gradient
//! `(sigma R_w - phi_P) / h`; the wall surface potential is
//! `phi_s = R_w (F + sigma)` (W2). For `t -> 0`, `R_w -> 0`, `k_eff -> k` and
//! the value `-> 0`: the grounded wall.

use crate::constants::VACUUM_PERMITTIVITY;
use crate::error::ElectrostaticsError;
use solver::{BoundaryKind, Field, Geometry, Grid, Side};

/// How the potential behaves on the grid's `Wall` sides.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum WallModel {
    /// phi = 0 on every wall face (a grounded conductor; the default). Any
    /// wall surface charge is carried by the conductor and does not act on
    /// the bed, so it is ignored.
    #[default]
    Grounded,
    /// A dielectric wall grounded outside, with its own surface charge (W1-W3).
    Insulating {
        /// Wall thickness `t` [m], > 0 and finite.
        thickness: f64,
        /// Wall relative permittivity `eps_w` [-], > 0 and finite.
        permittivity: f64,
    },
}

impl WallModel {
    /// Checks the insulating wall's constants; errors name the scene key
    /// (`wall_thickness`, `wall_permittivity`).
    pub fn validate(&self) -> Result<(), ElectrostaticsError> {
        if let WallModel::Insulating {
            thickness,
            permittivity,
        } = *self
        {
            for (key, v, unit) in [
                ("wall_thickness", thickness, " m"),
                ("wall_permittivity", permittivity, ""),
            ] {
                if !(v.is_finite() && v > 0.0) {
                    return Err(ElectrostaticsError::InvalidConfig(format!(
                        "{key} = {v}{unit}: an insulating wall needs it finite and > 0"
                    )));
                }
            }
        }
        Ok(())
    }

    /// True for [`WallModel::Insulating`].
    pub fn is_insulating(&self) -> bool {
        matches!(self, WallModel::Insulating { .. })
    }
}

/// The wall's own surface charge `sigma` [C/m^2] per wall face, by side, in
/// the side's face order (west/east: along z, `nz` values; south/north: along
/// x, `nx` values) — the order of the tribocharge field unit's
/// `sigma_wall_west/east/south/north`. An empty side is zero; values on a side
/// that is not a wall are ignored. Acts only with [`WallModel::Insulating`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WallCharge {
    /// West side, `nz` values [C/m^2].
    pub west: Vec<f64>,
    /// East side, `nz` values [C/m^2].
    pub east: Vec<f64>,
    /// South side, `nx` values [C/m^2].
    pub south: Vec<f64>,
    /// North side, `nx` values [C/m^2].
    pub north: Vec<f64>,
}

impl WallCharge {
    /// The values on one side (possibly empty: zero).
    pub fn on(&self, side: Side) -> &[f64] {
        match side {
            Side::West => &self.west,
            Side::East => &self.east,
            Side::South => &self.south,
            Side::North => &self.north,
        }
    }

    /// Checks lengths (0 or the side's face count) and finiteness.
    pub fn check(&self, grid: &Grid) -> Result<(), ElectrostaticsError> {
        for side in Side::ALL {
            let v = self.on(side);
            let n = side_len(grid, side);
            let name = side_key(side);
            if !(v.is_empty() || v.len() == n) {
                return Err(ElectrostaticsError::InvalidInput(format!(
                    "{name} has {} values for {n} faces",
                    v.len()
                )));
            }
            if let Some(j) = v.iter().position(|s| !s.is_finite()) {
                return Err(ElectrostaticsError::InvalidInput(format!(
                    "{name}[{j}] = {} is not finite",
                    v[j]
                )));
            }
        }
        Ok(())
    }

    /// All values in side order (west, east, south, north), for change detection.
    pub(crate) fn flat(&self) -> Vec<f64> {
        Side::ALL
            .iter()
            .flat_map(|s| self.on(*s).iter().copied())
            .collect()
    }
}

/// The key of the wall charge input on `side` (`sigma_wall_west`, ...).
pub fn side_key(side: Side) -> &'static str {
    match side {
        Side::West => "sigma_wall_west",
        Side::East => "sigma_wall_east",
        Side::South => "sigma_wall_south",
        Side::North => "sigma_wall_north",
    }
}

fn side_len(grid: &Grid, side: Side) -> usize {
    match side {
        Side::West | Side::East => grid.nz(),
        Side::South | Side::North => grid.nx(),
    }
}

/// Index of boundary face `j` of `side` in the FaceX / FaceZ field, and the
/// centre-to-face distance `h` [m] and face area [grid metric].
pub(crate) fn face_of(grid: &Grid, side: Side, j: usize) -> ((usize, usize), f64, f64) {
    let (nx, nz) = (grid.nx(), grid.nz());
    match side {
        Side::West => ((0, j), grid.x_face_distance(0), grid.x_face_area(0, j)),
        Side::East => ((nx, j), grid.x_face_distance(nx), grid.x_face_area(nx, j)),
        Side::South => ((j, 0), grid.z_face_distance(0), grid.z_face_area(j)),
        Side::North => ((j, nz), grid.z_face_distance(nz), grid.z_face_area(j)),
    }
}

/// Outward sign of the x / z direction on `side` (-1 west/south, +1 east/north).
pub(crate) fn outward_sign(side: Side) -> f64 {
    match side {
        Side::West | Side::South => -1.0,
        Side::East | Side::North => 1.0,
    }
}

/// One insulating wall face after assembly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InsulatingFace {
    /// Bed-side face coefficient `k = eps0 eps_m` [F/m].
    pub k: f64,
    /// Centre-to-face distance `h` [m].
    pub h: f64,
    /// Layer resistance `R_w` [m^2/F] (W1).
    pub r_w: f64,
    /// Surface charge `sigma` [C/m^2].
    pub sigma: f64,
    /// Face area [m per m depth planar, m^2 axisymmetric].
    pub area: f64,
}

impl InsulatingFace {
    /// `k_eff / k = h / (h + k R_w)` (W3): bed-side gradient over the operator's.
    pub fn gradient_ratio(&self) -> f64 {
        self.h / (self.h + self.k * self.r_w)
    }
    /// The Dirichlet value `sigma R_w` [V] the operator sees (W3).
    pub fn dirichlet_value(&self) -> f64 {
        self.sigma * self.r_w
    }
    /// Wall surface potential `phi_s = R_w (F + sigma)` [V] (W2) for the
    /// outward displacement flux density `F` [C/m^2] of the bed.
    pub fn surface_potential(&self, f: f64) -> f64 {
        self.r_w * (f + self.sigma)
    }
}

/// The insulating faces of every wall side, per side in face order (empty
/// for grounded walls and non-wall sides).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WallBc {
    /// West, east, south, north ([`Side::ALL`] order).
    pub sides: [Vec<InsulatingFace>; 4],
}

fn slot(side: Side) -> usize {
    match side {
        Side::West => 0,
        Side::East => 1,
        Side::South => 2,
        Side::North => 3,
    }
}

/// Layer resistance `R_w` [m^2/F] on `side` (W1): planar, or in r-z the
/// cylindrical shell outside the east wall (inner radius R = the last x face)
/// or inside a west wall off the axis (outer radius R = the first x face).
fn layer_resistance(
    grid: &Grid,
    side: Side,
    thickness: f64,
    permittivity: f64,
) -> Result<f64, ElectrostaticsError> {
    let eps = VACUUM_PERMITTIVITY * permittivity;
    let planar = thickness / eps;
    if grid.geometry() == Geometry::Planar {
        return Ok(planar);
    }
    let xf = grid.x_faces();
    match side {
        Side::East => {
            let r = xf[xf.len() - 1];
            Ok(r * (thickness / r).ln_1p() / eps)
        }
        Side::West => {
            let r = xf[0];
            if thickness >= r {
                return Err(ElectrostaticsError::InvalidConfig(format!(
                    "wall_thickness = {thickness} m does not fit inside the west wall at r = {r} m"
                )));
            }
            Ok(-r * (-thickness / r).ln_1p() / eps)
        }
        Side::South | Side::North => Ok(planar),
    }
}

impl WallBc {
    /// Builds the insulating faces for `model` and replaces, on every wall
    /// face, the bed-side coefficient in `kx` / `kz` by `k_eff` (W3). Returns
    /// the empty [`WallBc`] (and leaves the coefficients alone) for grounded walls.
    pub fn apply(
        grid: &Grid,
        model: &WallModel,
        charge: &WallCharge,
        kx: &mut Field,
        kz: &mut Field,
    ) -> Result<Self, ElectrostaticsError> {
        let mut bc = WallBc::default();
        let WallModel::Insulating {
            thickness,
            permittivity,
        } = *model
        else {
            return Ok(bc);
        };
        charge.check(grid)?;
        for side in Side::ALL {
            if grid.boundaries().get(side) != BoundaryKind::Wall {
                continue;
            }
            let r_w = layer_resistance(grid, side, thickness, permittivity)?;
            let sigma = charge.on(side);
            for j in 0..side_len(grid, side) {
                let ((a, b), h, area) = face_of(grid, side, j);
                let coeff = match side {
                    Side::West | Side::East => kx.at_mut(a, b),
                    Side::South | Side::North => kz.at_mut(a, b),
                };
                let face = InsulatingFace {
                    k: *coeff,
                    h,
                    r_w,
                    sigma: sigma.get(j).copied().unwrap_or(0.0),
                    area,
                };
                // k_eff = k h / (h + k R_w) = k * gradient_ratio (W3).
                *coeff = face.k * face.gradient_ratio();
                bc.sides[slot(side)].push(face);
            }
        }
        Ok(bc)
    }

    /// True when no side is insulating (grounded walls).
    pub fn is_empty(&self) -> bool {
        self.sides.iter().all(Vec::is_empty)
    }

    /// The faces on `side` (empty if grounded or not a wall).
    pub fn on(&self, side: Side) -> &[InsulatingFace] {
        &self.sides[slot(side)]
    }

    /// The Dirichlet values `sigma R_w` [V] on `side` (W3), if it is insulating.
    pub fn dirichlet_values(&self, side: Side) -> Option<Vec<f64>> {
        let f = self.on(side);
        (!f.is_empty()).then(|| f.iter().map(InsulatingFace::dirichlet_value).collect())
    }

    /// Turns the operator's face gradients on insulating faces into the
    /// bed-side gradients (times `k_eff / k`, W3).
    pub fn to_bed_gradients(&self, grid: &Grid, gx: &mut Field, gz: &mut Field) {
        for side in Side::ALL {
            for (j, face) in self.on(side).iter().enumerate() {
                let ((a, b), _, _) = face_of(grid, side, j);
                let g = match side {
                    Side::West | Side::East => gx.at_mut(a, b),
                    Side::South | Side::North => gz.at_mut(a, b),
                };
                *g *= face.gradient_ratio();
            }
        }
    }

    /// The wall's own charge `sum sigma A` [C; per m depth planar] over the
    /// insulating faces.
    pub fn total_charge(&self) -> f64 {
        self.sides.iter().flatten().map(|f| f.sigma * f.area).sum()
    }
}
