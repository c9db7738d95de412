//! The staggered (MAC) mesh metric the two-fluid equations use, cached from a
//! [`Grid`]: cell volumes, face areas, centre distances, and the control
//! volumes of the face-centred velocities.
//!
//! Velocity control volumes are half of each adjacent cell (`V_u = (V_W +
//! V_E)/2`), half of the one cell at a boundary face; this keeps the momentum
//! and mass control volumes consistent in r-z, where volumes carry r.

use crate::boundary::{BoundaryKind, Side};
use crate::grid::{Geometry, Grid};

/// The two face families of the staggered grid: x-faces carry u (and
/// separate x-neighbours), z-faces carry w (and separate z-neighbours).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FaceFamily {
    X,
    Z,
}

/// Cached metric of a grid for the two-fluid model. Indices as in
/// [`crate::Location`]: cells `k*nx+i`, x-faces `k*(nx+1)+i`, z-faces `k*nx+i`.
#[derive(Debug, Clone)]
pub struct Mesh {
    pub nx: usize,
    pub nz: usize,
    pub axisymmetric: bool,
    /// Cell volumes [m^3 or m^2 per m depth].
    pub volume: Vec<f64>,
    /// x-face areas, `(nx+1)*nz` [m^2 or m].
    pub area_x: Vec<f64>,
    /// z-face area of column i, `nx` [m^2 or m].
    pub area_z: Vec<f64>,
    /// Centre-to-centre distance across x-face i (centre-to-face at the ends), `nx+1` [m].
    pub dist_x: Vec<f64>,
    /// Same across z-face k, `nz+1` [m].
    pub dist_z: Vec<f64>,
    /// Cell widths dx_i [m] and heights dz_k [m].
    pub dx: Vec<f64>,
    pub dz: Vec<f64>,
    /// Cell-centre x (or r) [m] and z [m].
    pub xc: Vec<f64>,
    pub zc: Vec<f64>,
    /// Face x (or r) coordinates [m], `nx+1`.
    pub xf: Vec<f64>,
    /// Control volume of each x-face velocity [m^3], `(nx+1)*nz`.
    pub volume_u: Vec<f64>,
    /// Control volume of each z-face velocity [m^3], `nx*(nz+1)`.
    pub volume_w: Vec<f64>,
    /// Boundary kind per side (west, east, south, north).
    pub sides: [BoundaryKind; 4],
    /// Reciprocals of `dist_x`, `dist_z` and `dz` [1/m] (the momentum
    /// assembly multiplies by them instead of dividing; along x it needs
    /// `dx` only in `centre_conductance_x`).
    pub inv_dist_x: Vec<f64>,
    pub inv_dist_z: Vec<f64>,
    pub inv_dz: Vec<f64>,
    /// Viscous conductance geometry of each cell centre for the u-CVs:
    /// `centre_area_x(i, k) / dx_i` [m or 1], per cell.
    pub centre_conductance_x: Vec<f64>,
    /// `volume_u / dist_x` per x-face and `volume_w / dist_z` per z-face
    /// [m^2 or m]: a face-normal gradient's force on the face's control
    /// volume per unit difference.
    pub volume_per_dist_u: Vec<f64>,
    pub volume_per_dist_w: Vec<f64>,
    /// `volume_u / r^2` per x-face in r-z (the hoop term of u_r; 0 on the
    /// axis and in planar geometry) [m].
    pub hoop_u: Vec<f64>,
}

impl Mesh {
    /// Caches the metric of `grid`.
    pub fn new(grid: &Grid) -> Self {
        let (nx, nz) = (grid.nx(), grid.nz());
        let mut volume = vec![0.0; nx * nz];
        let mut area_x = vec![0.0; (nx + 1) * nz];
        for k in 0..nz {
            for i in 0..nx {
                volume[k * nx + i] = grid.cell_volume(i, k);
            }
            for i in 0..=nx {
                area_x[k * (nx + 1) + i] = grid.x_face_area(i, k);
            }
        }
        let area_z = (0..nx).map(|i| grid.z_face_area(i)).collect();
        let dist_x: Vec<f64> = (0..=nx).map(|i| grid.x_face_distance(i)).collect();
        let dist_z: Vec<f64> = (0..=nz).map(|k| grid.z_face_distance(k)).collect();
        let mut volume_u = vec![0.0; (nx + 1) * nz];
        let mut volume_w = vec![0.0; nx * (nz + 1)];
        for k in 0..nz {
            for i in 0..=nx {
                let w = if i > 0 { volume[k * nx + i - 1] } else { 0.0 };
                let e = if i < nx { volume[k * nx + i] } else { 0.0 };
                volume_u[k * (nx + 1) + i] = 0.5 * (w + e);
            }
        }
        for k in 0..=nz {
            for i in 0..nx {
                let s = if k > 0 { volume[(k - 1) * nx + i] } else { 0.0 };
                let n = if k < nz { volume[k * nx + i] } else { 0.0 };
                volume_w[k * nx + i] = 0.5 * (s + n);
            }
        }
        let b = grid.boundaries();
        let axisymmetric = grid.geometry() == Geometry::Axisymmetric;
        let dx: Vec<f64> = (0..nx).map(|i| grid.dx(i)).collect();
        let dz: Vec<f64> = (0..nz).map(|k| grid.dz(k)).collect();
        let xf = grid.x_faces().to_vec();
        let recip = |v: &[f64]| v.iter().map(|x| 1.0 / x).collect::<Vec<f64>>();
        let volume_per_dist_u = (0..volume_u.len())
            .map(|f| volume_u[f] / dist_x[f % (nx + 1)])
            .collect();
        let volume_per_dist_w = (0..volume_w.len())
            .map(|f| volume_w[f] / dist_z[f / nx])
            .collect();
        let hoop_u = (0..volume_u.len())
            .map(|f| {
                let r = xf[f % (nx + 1)];
                if axisymmetric && r > 0.0 {
                    volume_u[f] / (r * r)
                } else {
                    0.0
                }
            })
            .collect();
        let mut m = Self {
            nx,
            nz,
            axisymmetric,
            volume,
            area_x,
            area_z,
            inv_dist_x: recip(&dist_x),
            inv_dist_z: recip(&dist_z),
            inv_dz: recip(&dz),
            dist_x,
            dist_z,
            dx,
            dz,
            xc: (0..nx).map(|i| grid.xc(i)).collect(),
            zc: (0..nz).map(|k| grid.zc(k)).collect(),
            xf,
            volume_u,
            volume_w,
            sides: [b.west, b.east, b.south, b.north],
            centre_conductance_x: Vec::new(),
            volume_per_dist_u,
            volume_per_dist_w,
            hoop_u,
        };
        // Through the method that defines the centre area (r-z: 2 pi r dz).
        m.centre_conductance_x = (0..nz)
            .flat_map(|k| (0..nx).map(move |i| (i, k)))
            .map(|(i, k)| m.centre_area_x(i, k) / m.dx[i])
            .collect();
        m
    }

    #[inline]
    pub fn cell(&self, i: usize, k: usize) -> usize {
        k * self.nx + i
    }
    #[inline]
    pub fn xface(&self, i: usize, k: usize) -> usize {
        k * (self.nx + 1) + i
    }
    /// The x-normal area through the centre of cell (i, k) [m^2 or m]: the
    /// east/west faces of the u control volumes around it (2 pi r dz in r-z).
    #[inline]
    pub fn centre_area_x(&self, i: usize, k: usize) -> f64 {
        if self.axisymmetric {
            2.0 * std::f64::consts::PI * self.xc[i] * self.dz[k]
        } else {
            self.dz[k]
        }
    }
    #[inline]
    pub fn zface(&self, i: usize, k: usize) -> usize {
        k * self.nx + i
    }
    #[inline]
    pub fn side(&self, side: Side) -> BoundaryKind {
        self.sides[side.index()]
    }
    pub fn n_cells(&self) -> usize {
        self.nx * self.nz
    }
    pub fn n_xfaces(&self) -> usize {
        (self.nx + 1) * self.nz
    }
    pub fn n_zfaces(&self) -> usize {
        self.nx * (self.nz + 1)
    }
    /// Whether the north side is a pressure outlet (its face velocities are solved).
    pub fn has_outlet(&self) -> bool {
        self.sides[3] == BoundaryKind::Outlet
    }
    /// Whether the south side is an inlet.
    pub fn has_inlet(&self) -> bool {
        self.sides[2] == BoundaryKind::Inlet
    }
}

/// The per-cell factors of a step of `dt` that every outer iteration uses:
/// V / dt and dt / V, computed once per attempt of a step, which gives the
/// same bits as dividing in each iteration.
#[derive(Debug, Clone, Default)]
pub struct CellRates {
    /// The step [s].
    pub dt: f64,
    /// V / dt per cell [m^3/s (planar: m^2/s)].
    pub volume_per_dt: Vec<f64>,
    /// dt / V per cell [s/m^3 (planar: s/m^2)].
    pub dt_per_volume: Vec<f64>,
}

impl CellRates {
    /// The factors of `mesh`'s cells for the step `dt`.
    pub fn set(&mut self, mesh: &Mesh, dt: f64) {
        let n = mesh.volume.len();
        self.dt = dt;
        self.volume_per_dt.resize(n, 0.0);
        self.dt_per_volume.resize(n, 0.0);
        for ((vd, dv), v) in self
            .volume_per_dt
            .iter_mut()
            .zip(&mut self.dt_per_volume)
            .zip(&mesh.volume)
        {
            *vd = v / dt;
            *dv = dt / v;
        }
    }
}

/// The face fluxes around one row of cells, for the cells' net outflow
/// (row-major: the row's `nx + 1` x-faces, the `nx` z-faces below and the
/// `nx` above it).
pub struct RowOutflow<'a> {
    x: &'a [f64],
    below: &'a [f64],
    above: &'a [f64],
}

impl<'a> RowOutflow<'a> {
    /// Row `k` of the x-face fluxes `fx` and z-face fluxes `fz` of an
    /// `nx`-wide mesh.
    #[inline(always)]
    pub fn of(nx: usize, fx: &'a [f64], fz: &'a [f64], k: usize) -> Self {
        Self {
            x: &fx[k * (nx + 1)..(k + 1) * (nx + 1)],
            below: &fz[k * nx..(k + 1) * nx],
            above: &fz[(k + 1) * nx..(k + 2) * nx],
        }
    }

    /// Net outflow of cell `i` of the row: east - west + north - south, in
    /// that order (the flux unit of `fx`, `fz`).
    #[inline(always)]
    pub fn at(&self, i: usize) -> f64 {
        self.x[i + 1] - self.x[i] + self.above[i] - self.below[i]
    }
}
