//! The variable-coefficient diffusion operator `div(k grad u)`, assembled as a
//! five-point finite-volume stencil.
//!
//! Integrating `div(k grad u) = f` over cell P and summing the face fluxes,
//!
//! ```text
//!   sum_f T_f (u_N - u_P) + sum_b T_b (u_b - u_P) + sum_n k_b g_b A_b = f_P V_P
//!   T_f = k_f A_f / d_PN      (interior face: centre-to-centre distance)
//!   T_b = k_b A_b / d_Pb      (Dirichlet face: centre-to-face distance, u_b given)
//!   g_b = du/dn outward       (Neumann face)
//! ```
//!
//! We store the sign-flipped system `A u = b`, which is symmetric positive
//! definite whenever at least one side is Dirichlet:
//!
//! ```text
//!   A_PP = sum_f T_f + sum_b T_b,   A_PN = -T_f
//!   b_P  = -f_P V_P + sum_b T_b u_b + sum_n k_b g_b A_b
//! ```
//!
//! The operator keeps the grid, the face coefficients and the boundary
//! conditions so a multigrid hierarchy can re-discretise it on coarser grids.

use crate::boundary::{BoundaryKind, Side};
use crate::error::SolverError;
use crate::field::{Field, Location};
use crate::grid::Grid;
use crate::operators::bc::{ScalarBc, SideBc};
use crate::operators::stencil::{apply_block, Neighbours};
use std::sync::atomic::{AtomicU64, Ordering};

/// The assembled operator `A = -div(k grad .)` (integrated over cells).
#[derive(Debug, Clone)]
pub struct DiffusionOperator {
    grid: Grid,
    coeff_x: Field,
    coeff_z: Field,
    bc: ScalarBc,
    /// Diagonal `A_PP` [k * m in planar, k * m^... in the grid's metric].
    pub diag: Vec<f64>,
    /// Transmissibility to the west neighbour (`-A_PW`, >= 0; 0 on the boundary).
    pub west: Vec<f64>,
    /// Transmissibility to the east neighbour.
    pub east: Vec<f64>,
    /// Transmissibility to the south neighbour.
    pub south: Vec<f64>,
    /// Transmissibility to the north neighbour.
    pub north: Vec<f64>,
    /// Boundary part of the right-hand side, `sum_b T_b u_b + sum_n k_b g_b A_b`.
    boundary_rhs: Vec<f64>,
    /// The grid's face areas and centre distances, computed once.
    geometry: FaceGeometry,
    /// See [`DiffusionOperator::revision`].
    revision: u64,
}

/// The grid-only factors of the transmissibilities `T_f = k_f A_f / d_f`:
/// the values [`Grid::x_face_area`], [`Grid::z_face_area`],
/// [`Grid::x_face_distance`] and [`Grid::z_face_distance`] return, kept so
/// that a coefficient update ([`DiffusionOperator::set_face_coefficients`],
/// every outer iteration of the CFD) does not recompute them per face.
#[derive(Debug, Clone)]
struct FaceGeometry {
    /// Area of every x-face, row-major like FaceX (`(nx + 1) * nz`).
    x_area: Vec<f64>,
    /// Area of the z-faces of column `i` (`nx`).
    z_area: Vec<f64>,
    /// Centre distance across x-face column `i` (`nx + 1`).
    x_dist: Vec<f64>,
    /// Centre distance across z-face row `k` (`nz + 1`).
    z_dist: Vec<f64>,
}

impl FaceGeometry {
    fn of(g: &Grid) -> Self {
        let (nx, nz) = (g.nx(), g.nz());
        Self {
            x_area: (0..nz)
                .flat_map(|k| (0..=nx).map(move |i| g.x_face_area(i, k)))
                .collect(),
            z_area: (0..nx).map(|i| g.z_face_area(i)).collect(),
            x_dist: (0..=nx).map(|i| g.x_face_distance(i)).collect(),
            z_dist: (0..=nz).map(|k| g.z_face_distance(k)).collect(),
        }
    }
}

/// [`DiffusionOperator::fill`] as a free function, for
/// [`crate::simd::avx2_variant`].
#[inline(always)]
fn fill_body(op: &mut DiffusionOperator) {
    op.fill_inline()
}

crate::simd::avx2_variant!(fn fill_dispatched = fill_body(op: &mut DiffusionOperator));

/// Source of [`DiffusionOperator::revision`] numbers (0 is never handed out).
static NEXT_REVISION: AtomicU64 = AtomicU64::new(1);

/// Face coefficients must be finite and non-negative.
fn check_coefficients(coeff_x: &[f64], coeff_z: &[f64]) -> Result<(), SolverError> {
    // Compiled for AVX2 where the CPU has it (crate::simd).
    check_coefficients_dispatched(coeff_x, coeff_z)
}

crate::simd::avx2_variant!(fn check_coefficients_dispatched = check_coefficients_inline(
    coeff_x: &[f64],
    coeff_z: &[f64],
) -> Result<(), SolverError>);

#[inline(always)]
fn check_coefficients_inline(coeff_x: &[f64], coeff_z: &[f64]) -> Result<(), SolverError> {
    let valid = |v: &f64| v.is_finite() && *v >= 0.0;
    for (name, f) in [
        ("x-face coefficient", coeff_x),
        ("z-face coefficient", coeff_z),
    ] {
        // A branch-free pass first (it vectorises: the check runs on every
        // coefficient update), the search for the culprit only on failure.
        if f.iter().fold(true, |ok, v| ok & valid(v)) {
            continue;
        }
        if let Some(v) = f.iter().find(|v| !valid(v)) {
            return Err(SolverError::InvalidValue(format!(
                "{name} must be finite and non-negative, got {v}"
            )));
        }
    }
    Ok(())
}

impl DiffusionOperator {
    /// Assembles the operator from face coefficients `coeff_x` (FaceX) and
    /// `coeff_z` (FaceZ) — e.g. from [`crate::operators::harmonic_face_coefficients`] —
    /// and boundary conditions. Axis sides carry no flux (zero face area).
    pub fn assemble(
        grid: &Grid,
        coeff_x: Field,
        coeff_z: Field,
        bc: ScalarBc,
    ) -> Result<Self, SolverError> {
        coeff_x.check_on(grid, Location::FaceX, "x-face coefficients")?;
        coeff_z.check_on(grid, Location::FaceZ, "z-face coefficients")?;
        check_coefficients(coeff_x.as_slice(), coeff_z.as_slice())?;
        bc.check(grid.nx(), grid.nz())?;
        let n = grid.nx() * grid.nz();
        let [diag, west, east, south, north, boundary_rhs] = std::array::from_fn(|_| vec![0.0; n]);
        let mut op = Self {
            grid: grid.clone(),
            coeff_x,
            coeff_z,
            bc,
            diag,
            west,
            east,
            south,
            north,
            boundary_rhs,
            geometry: FaceGeometry::of(grid),
            revision: 0,
        };
        op.fill();
        Ok(op)
    }

    /// Replaces the face coefficients (same grid, same boundary conditions)
    /// and re-assembles the stencil and boundary arrays in place, without
    /// allocating: the per-outer-iteration update of a pressure-correction
    /// operator. `coeff_x` holds the FaceX values (`(nx + 1) * nz`, row-major),
    /// `coeff_z` the FaceZ values (`nx * (nz + 1)`), in the units of
    /// [`DiffusionOperator::assemble`]'s fields. Validated as `assemble` does
    /// (lengths, finite, non-negative); on error the operator is unchanged.
    /// Bumps [`DiffusionOperator::revision`], so a multigrid solver rebuilds
    /// its hierarchy in place on its next solve.
    pub fn set_face_coefficients(
        &mut self,
        coeff_x: &[f64],
        coeff_z: &[f64],
    ) -> Result<(), SolverError> {
        let (nx, nz) = (self.grid.nx(), self.grid.nz());
        for (what, v, expected) in [
            ("x-face coefficients", coeff_x, (nx + 1) * nz),
            ("z-face coefficients", coeff_z, nx * (nz + 1)),
        ] {
            if v.len() != expected {
                return Err(SolverError::SizeMismatch {
                    what: what.into(),
                    expected,
                    got: v.len(),
                });
            }
        }
        check_coefficients(coeff_x, coeff_z)?;
        self.coeff_x.as_mut_slice().copy_from_slice(coeff_x);
        self.coeff_z.as_mut_slice().copy_from_slice(coeff_z);
        self.fill();
        Ok(())
    }

    /// Identifies the operator's values: a number unique to every
    /// [`DiffusionOperator::assemble`] and [`DiffusionOperator::set_face_coefficients`]
    /// call in this process (a global counter), copied by `clone`. Solvers
    /// compare it to decide whether what they precomputed (a multigrid
    /// hierarchy) still holds, instead of comparing the whole stencil. Code
    /// that writes the public stencil arrays directly must call
    /// [`DiffusionOperator::mark_modified`] afterwards.
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// Gives the operator a new [`DiffusionOperator::revision`], after its
    /// public stencil arrays were changed by hand.
    pub fn mark_modified(&mut self) {
        self.revision = NEXT_REVISION.fetch_add(1, Ordering::Relaxed);
    }

    /// (Re-)computes diag, neighbour and boundary arrays from the stored
    /// coefficients, grid and boundary conditions, and bumps the revision.
    ///
    /// Every entry is written once (no zeroing pass), and every face's
    /// transmissibility is computed once: a cell takes its west one from its
    /// west neighbour's east face and its south one from the row below. The
    /// values and the order of the sums are those of a cell-by-cell assembly.
    fn fill(&mut self) {
        // Compiled for AVX2 where the CPU has it (the same bits: crate::simd).
        fill_dispatched(self)
    }

    /// [`Self::fill`]'s body.
    #[inline(always)]
    fn fill_inline(&mut self) {
        let g = &self.grid;
        let (nx, nz) = (g.nx(), g.nz());
        let geo = &self.geometry;
        let (cx, cz) = (self.coeff_x.as_slice(), self.coeff_z.as_slice());
        assert!(
            geo.x_area.len() == (nx + 1) * nz
                && cx.len() == (nx + 1) * nz
                && cz.len() == nx * (nz + 1)
                && self.diag.len() == nx * nz,
            "diffusion operator arrays do not match the grid"
        );
        // Does a boundary face of this side add its transmissibility to the
        // diagonal (Dirichlet, not an axis)? Neumann and axis faces add 0,
        // which leaves the sum exactly what skipping them gives.
        let on_diagonal = |side: Side| {
            g.boundaries().get(side) != BoundaryKind::Axis
                && matches!(self.bc.get(side), SideBc::Dirichlet(_))
        };
        let [west_d, east_d, south_d, north_d] =
            [Side::West, Side::East, Side::South, Side::North].map(on_diagonal);
        for k in 0..nz {
            let xa = &geo.x_area[k * (nx + 1)..(k + 1) * (nx + 1)];
            let cxr = &cx[k * (nx + 1)..(k + 1) * (nx + 1)];
            let cz_south = &cz[k * nx..(k + 1) * nx];
            let cz_north = &cz[(k + 1) * nx..(k + 2) * nx];
            let (dist_south, dist_north) = (geo.z_dist[k], geo.z_dist[k + 1]);
            let (s_in, n_in) = (k > 0, k + 1 < nz);
            let row = k * nx..(k + 1) * nx;
            // Each face's T = (k_f A_f) / d_f, computed once: the x-faces
            // between the row's cells go to `east` and from there to
            // `west`; the north faces go to `north` and to the next row's
            // `south`. A boundary face's T is kept only for the diagonal.
            let t_x = |j: usize| cxr[j] * xa[j] / geo.x_dist[j];
            let (t_west_side, t_east_side) = (t_x(0), t_x(nx));
            let east = &mut self.east[row.clone()];
            for (i, e) in east[..nx - 1].iter_mut().enumerate() {
                *e = t_x(i + 1);
            }
            east[nx - 1] = 0.0;
            let west = &mut self.west[row.clone()];
            west[0] = 0.0;
            west[1..].copy_from_slice(&east[..nx - 1]);
            let south = &mut self.south[row.clone()];
            if !s_in {
                for (i, t) in south.iter_mut().enumerate() {
                    *t = cz_south[i] * geo.z_area[i] / dist_south;
                }
            }
            let north = &mut self.north[row.clone()];
            for (i, t) in north.iter_mut().enumerate() {
                *t = cz_north[i] * geo.z_area[i] / dist_north;
            }
            let (s_used, n_used) = (s_in || south_d, n_in || north_d);
            let diag = &mut self.diag[row.clone()];
            for i in 0..nx {
                let (w, e) = (i > 0, i + 1 < nx);
                let t_west = if w { west[i] } else { t_west_side };
                let t_east = if e { east[i] } else { t_east_side };
                let mut d = 0.0;
                d += if w || west_d { t_west } else { 0.0 };
                d += if e || east_d { t_east } else { 0.0 };
                d += if s_used { south[i] } else { 0.0 };
                d += if n_used { north[i] } else { 0.0 };
                diag[i] = d;
            }
            if !s_in {
                south.iter_mut().for_each(|t| *t = 0.0);
            }
            if n_in {
                let next = row.start + nx..row.end + nx;
                self.south[next].copy_from_slice(&self.north[row]);
            } else {
                self.north[row].iter_mut().for_each(|t| *t = 0.0);
            }
        }
        // The boundary right-hand side, side by side in the order west,
        // east, south, north (a corner cell sums its two in that order).
        self.boundary_rhs.iter_mut().for_each(|r| *r = 0.0);
        for side in [Side::West, Side::East, Side::South, Side::North] {
            let along = if matches!(side, Side::West | Side::East) {
                nz
            } else {
                nx
            };
            for j in 0..along {
                let (p, t, ka) = match side {
                    Side::West | Side::East => {
                        let (i, face) = if side == Side::West {
                            (0, 0)
                        } else {
                            (nx - 1, nx)
                        };
                        let ka = cx[j * (nx + 1) + face] * geo.x_area[j * (nx + 1) + face];
                        (j * nx + i, ka / geo.x_dist[face], ka)
                    }
                    Side::South | Side::North => {
                        let (k, face) = if side == Side::South {
                            (0, 0)
                        } else {
                            (nz - 1, nz)
                        };
                        let ka = cz[face * nx + j] * geo.z_area[j];
                        (k * nx + j, ka / geo.z_dist[face], ka)
                    }
                };
                self.boundary_rhs[p] += Self::boundary_rhs(&self.bc, g, side, j, t, ka);
            }
        }
        self.mark_modified();
    }

    /// The right-hand-side contribution of a boundary face: `t` is its
    /// transmissibility, `ka` the coefficient times the face area, `j` the
    /// face index along the side (a Dirichlet face also adds `t` to the
    /// diagonal, see [`DiffusionOperator::fill`]; an axis face nothing).
    fn boundary_rhs(bc: &ScalarBc, g: &Grid, side: Side, j: usize, t: f64, ka: f64) -> f64 {
        if g.boundaries().get(side) == BoundaryKind::Axis {
            return 0.0;
        }
        match bc.get(side) {
            SideBc::Dirichlet(v) => t * v.at(j),
            SideBc::Neumann(v) => ka * v.at(j),
        }
    }

    /// The grid the operator lives on.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }
    /// Face coefficients on x-faces.
    pub fn coeff_x(&self) -> &Field {
        &self.coeff_x
    }
    /// Face coefficients on z-faces.
    pub fn coeff_z(&self) -> &Field {
        &self.coeff_z
    }
    /// Boundary conditions.
    pub fn bc(&self) -> &ScalarBc {
        &self.bc
    }
    /// Number of unknowns.
    pub fn len(&self) -> usize {
        self.diag.len()
    }
    /// True when there are no unknowns (never for a valid grid).
    pub fn is_empty(&self) -> bool {
        self.diag.is_empty()
    }

    /// `y = A x`.
    pub fn apply(&self, x: &[f64], y: &mut [f64]) {
        let nx = self.grid.nx();
        let nz = self.grid.nz();
        let nb = Neighbours::new(&self.west, &self.east, &self.south, &self.north);
        apply_block(nb, &self.diag, x, y, (nx, nz));
    }

    /// `r = b - A x`.
    pub fn residual(&self, x: &[f64], b: &[f64], r: &mut [f64]) {
        self.apply(x, r);
        for (ri, bi) in r.iter_mut().zip(b) {
            *ri = bi - *ri;
        }
    }

    /// Right-hand side `b` for `div(k grad u) = f`, with `f` a cell field in
    /// units of [u k / m^2]: `b = -f V + boundary terms`.
    pub fn rhs(&self, f: &Field) -> Result<Vec<f64>, SolverError> {
        f.check_on(&self.grid, Location::Cell, "source term")?;
        f.check_finite("source term")?;
        let g = &self.grid;
        let mut b = self.boundary_rhs.clone();
        for k in 0..g.nz() {
            for i in 0..g.nx() {
                b[g.idx(i, k)] -= f.at(i, k) * g.cell_volume(i, k);
            }
        }
        Ok(b)
    }

    /// Normal gradients of `u` on every face: `du/dx` on x-faces and `du/dz` on
    /// z-faces [u/m], using the boundary conditions on boundary faces (zero on an axis).
    pub fn face_gradients(&self, u: &[f64]) -> (Field, Field) {
        let g = &self.grid;
        let (nx, nz) = (g.nx(), g.nz());
        let mut gx = Field::zeros(g, Location::FaceX);
        let mut gz = Field::zeros(g, Location::FaceZ);
        for k in 0..nz {
            for i in 0..=nx {
                let v = if i > 0 && i < nx {
                    (u[g.idx(i, k)] - u[g.idx(i - 1, k)]) / g.x_face_distance(i)
                } else {
                    let (side, cell, sign) = if i == 0 {
                        (Side::West, 0, -1.0)
                    } else {
                        (Side::East, nx - 1, 1.0)
                    };
                    self.boundary_normal_gradient(side, k, u[g.idx(cell, k)], g.x_face_distance(i))
                        * sign
                };
                *gx.at_mut(i, k) = v;
            }
        }
        for k in 0..=nz {
            for i in 0..nx {
                let v = if k > 0 && k < nz {
                    (u[g.idx(i, k)] - u[g.idx(i, k - 1)]) / g.z_face_distance(k)
                } else {
                    let (side, cell, sign) = if k == 0 {
                        (Side::South, 0, -1.0)
                    } else {
                        (Side::North, nz - 1, 1.0)
                    };
                    self.boundary_normal_gradient(side, i, u[g.idx(i, cell)], g.z_face_distance(k))
                        * sign
                };
                *gz.at_mut(i, k) = v;
            }
        }
        (gx, gz)
    }

    /// Outward normal derivative on boundary face `j` of `side`, with `u_p` the
    /// adjacent cell value and `d` the centre-to-face distance.
    fn boundary_normal_gradient(&self, side: Side, j: usize, u_p: f64, d: f64) -> f64 {
        if self.grid.boundaries().get(side) == BoundaryKind::Axis {
            return 0.0;
        }
        match self.bc.get(side) {
            SideBc::Dirichlet(v) => (v.at(j) - u_p) / d,
            SideBc::Neumann(v) => v.at(j),
        }
    }

    /// Net outward flux `sum_b k_b (du/dn)_b A_b` through the whole boundary,
    /// from the same discrete face fluxes the operator uses (for Gauss's law).
    pub fn boundary_outward_flux(&self, u: &[f64]) -> f64 {
        let (gx, gz) = self.face_gradients(u);
        let g = &self.grid;
        let (nx, nz) = (g.nx(), g.nz());
        let mut s = 0.0;
        for k in 0..nz {
            s -= self.coeff_x.at(0, k) * gx.at(0, k) * g.x_face_area(0, k);
            s += self.coeff_x.at(nx, k) * gx.at(nx, k) * g.x_face_area(nx, k);
        }
        for i in 0..nx {
            s -= self.coeff_z.at(i, 0) * gz.at(i, 0) * g.z_face_area(i);
            s += self.coeff_z.at(i, nz) * gz.at(i, nz) * g.z_face_area(i);
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::operators::face_average::harmonic_face_coefficients;
    use crate::{Boundaries, Geometry};

    fn op(geometry: Geometry, boundaries: Boundaries, bc: ScalarBc) -> DiffusionOperator {
        let g = Grid::from_faces(
            geometry,
            if geometry == Geometry::Axisymmetric {
                Grid::stretched_faces(6, 1.0, 1.2).unwrap()
            } else {
                Grid::stretched_faces(6, 1.0, 0.8).unwrap()
            },
            Grid::stretched_faces(5, 2.0, 1.3).unwrap(),
            boundaries,
        )
        .unwrap();
        let c = Field::from_fn_cells(&g, |x, z| 1.0 + x + 3.0 * z);
        let (kx, kz) = harmonic_face_coefficients(&g, &c).unwrap();
        DiffusionOperator::assemble(&g, kx, kz, bc).unwrap()
    }

    #[test]
    fn operator_is_symmetric() {
        for (geom, b) in [
            (Geometry::Planar, Boundaries::column()),
            (Geometry::Axisymmetric, Boundaries::axisymmetric_column()),
        ] {
            let bc = ScalarBc {
                west: SideBc::zero_value(),
                east: SideBc::zero_value(),
                south: SideBc::zero_gradient(),
                north: SideBc::zero_gradient(),
            };
            let a = op(geom, b, bc);
            let nx = a.grid().nx();
            for p in 0..a.len() {
                if p % nx + 1 < nx {
                    assert_eq!(a.east[p], a.west[p + 1]);
                }
                if p + nx < a.len() {
                    assert_eq!(a.north[p], a.south[p + nx]);
                }
            }
        }
    }

    #[test]
    fn constant_is_in_the_kernel_with_neumann_everywhere() {
        let a = op(
            Geometry::Planar,
            Boundaries::closed_box(),
            ScalarBc::all(SideBc::zero_gradient()),
        );
        let x = vec![3.5; a.len()];
        let mut y = vec![0.0; a.len()];
        a.apply(&x, &mut y);
        assert!(y.iter().all(|v| v.abs() < 1e-12));
    }

    #[test]
    fn linear_function_is_exact_in_1d() {
        // u = 2 + 3 x with Dirichlet on west/east, Neumann top/bottom, constant k: A u = b exactly.
        let g = Grid::from_faces(
            Geometry::Planar,
            Grid::stretched_faces(7, 1.0, 1.15).unwrap(),
            vec![0.0, 1.0],
            Boundaries::closed_box(),
        )
        .unwrap();
        let kx = Field::constant(&g, Location::FaceX, 2.0);
        let kz = Field::constant(&g, Location::FaceZ, 2.0);
        let bc = ScalarBc {
            west: SideBc::Dirichlet(crate::operators::BcValues::Uniform(2.0)),
            east: SideBc::Dirichlet(crate::operators::BcValues::Uniform(5.0)),
            south: SideBc::zero_gradient(),
            north: SideBc::zero_gradient(),
        };
        let a = DiffusionOperator::assemble(&g, kx, kz, bc).unwrap();
        let u: Vec<f64> = (0..g.nx()).map(|i| 2.0 + 3.0 * g.xc(i)).collect();
        let b = a.rhs(&Field::zeros(&g, Location::Cell)).unwrap();
        let mut r = vec![0.0; u.len()];
        a.residual(&u, &b, &mut r);
        assert!(r.iter().all(|v| v.abs() < 1e-12), "{r:?}");
        // Outward flux: k du/dn: +6 at east, -6 at west -> net 0.
        assert!(a.boundary_outward_flux(&u).abs() < 1e-12);
    }

    #[test]
    fn set_face_coefficients_equals_a_fresh_assembly() {
        let b = Boundaries::axisymmetric_column();
        let bc = ScalarBc {
            west: SideBc::zero_gradient(),
            east: SideBc::Dirichlet(crate::operators::BcValues::Uniform(1.5)),
            south: SideBc::Neumann(crate::operators::BcValues::Uniform(-0.5)),
            north: SideBc::zero_value(),
        };
        let mut a = op(Geometry::Axisymmetric, b, bc.clone());
        let g = a.grid().clone();
        let c2 = Field::from_fn_cells(&g, |x, z| 2.0 + (7.0 * x).sin() + z * z);
        let (kx, kz) = harmonic_face_coefficients(&g, &c2).unwrap();
        let fresh = DiffusionOperator::assemble(&g, kx.clone(), kz.clone(), bc).unwrap();
        let before = a.revision();
        a.set_face_coefficients(kx.as_slice(), kz.as_slice())
            .unwrap();
        assert_ne!(a.revision(), before);
        assert_ne!(a.revision(), fresh.revision());
        assert_eq!(
            (&a.diag, &a.west, &a.east, &a.south, &a.north),
            (
                &fresh.diag,
                &fresh.west,
                &fresh.east,
                &fresh.south,
                &fresh.north
            )
        );
        assert_eq!(a.boundary_rhs, fresh.boundary_rhs);
        assert_eq!(a.coeff_x().as_slice(), kx.as_slice());
        // Bad input: an error, and the operator (values and revision) unchanged.
        let rev = a.revision();
        let diag = a.diag.clone();
        let mut bad = kx.as_slice().to_vec();
        bad[3] = -1.0;
        assert!(matches!(
            a.set_face_coefficients(&bad, kz.as_slice()),
            Err(e) if e.to_string().contains("invalid value: x-face coefficient must be")
        ));
        bad[3] = f64::NAN;
        assert!(matches!(
            a.set_face_coefficients(&bad, kz.as_slice()),
            Err(e) if e.to_string().contains("invalid value: x-face coefficient must be")
        ));
        assert!(matches!(
            a.set_face_coefficients(&bad[1..], kz.as_slice()),
            Err(SolverError::SizeMismatch { .. })
        ));
        assert!(matches!(
            a .set_face_coefficients(kz.as_slice(), kx.as_slice()),
            Err(e) if e.to_string().contains("size mismatch for x-face coefficients")
        ));
        assert_eq!((a.revision(), &a.diag), (rev, &diag));
        // Clones share the revision; a hand edit announced by mark_modified does not.
        let mut c = a.clone();
        assert_eq!(c.revision(), rev);
        c.mark_modified();
        assert_ne!(c.revision(), rev);
    }
}
