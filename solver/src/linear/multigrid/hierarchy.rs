//! The multigrid hierarchy: grid levels, coarsening and the coarse operators.
//!
//! Every level stores its five-point operator in a padded layout: the
//! `nx * nz` cells sit inside one ring of ghost cells, cell `(i, k)` at
//! `(k + 1) * (nx + 2) + i + 1`. Ghost cells hold zero values and zero
//! coefficients, so the smoother and the transfers run without boundary
//! branches. Only the west and south transmissibilities are stored; the east
//! one of cell `p` is the west one of `p + 1`, the north one the south one of
//! `p + stride` (the operator is symmetric).
//!
//! Coarsening (any grid size): along each direction `n -> ceil(n / 2)`, coarse
//! cell `I` covering fine cells `2I` and `2I + 1` (the last one unpaired when
//! `n` is odd); a direction of one cell is not coarsened (semi-coarsening).
//!
//! Coarse operator (re-discretisation from the fine transmissibilities): the
//! coarse transmissibility between two coarse cell centres is obtained by
//! - *series* along the path: the resistance `1 / T` of each fine span
//!   (centre to centre, or centre to boundary face) is weighted by the fraction
//!   of that span lying between the two coarse centres and summed;
//! - *parallel* across the face: the conductances of the (one or two) fine rows
//!   or columns the coarse face merges are added.
//!
//! For a constant coefficient this reproduces the coarse-grid discretisation
//! exactly (planar and axisymmetric z-faces; to second order for axisymmetric
//! r-faces), and for a coefficient jump it is the harmonic (flux-continuous)
//! average that keeps the coarse correction accurate across a bed surface.
//! Dirichlet boundary faces are combined the same way (their fine
//! transmissibility is `k_b A_b / d_b`, as in the assembly); a diagonal term of
//! the fine operator that is not a face flux (e.g. `V / dt`) is summed over the
//! merged cells, as for a Galerkin mass term.
//!
//! Rebuild for new coefficients: everything that depends only on the grids
//! (the coarse grids, the series paths with their span fractions in
//! [`Coarsening`], the interpolation stencils) is made once; new values are
//! loaded in place ([`Level::load_finest`], [`Level::coarsen_into_with`]) from the
//! face resistances `1 / T` that each level keeps, so a refresh divides once
//! per fine face and otherwise only multiplies and adds.

use super::smoother::simd_available;
use crate::boundary::{BoundaryKind, Side};
use crate::error::SolverError;
use crate::operators::DiffusionOperator;

/// Boundary behaviour of one side, seen by the coarse levels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum SideKind {
    /// Fixed value (homogeneous for corrections).
    Dirichlet,
    /// Fixed flux, or an axis (zero face area).
    Neumann,
}

/// One grid level of the hierarchy.
#[derive(Debug, Clone)]
pub(crate) struct Level {
    pub nx: usize,
    pub nz: usize,
    /// Face coordinates along x (r) [m], `nx + 1`.
    pub x_faces: Vec<f64>,
    /// Face coordinates along z [m], `nz + 1`.
    pub z_faces: Vec<f64>,
    /// Transmissibility to the west neighbour (padded, 0 on the boundary).
    pub west: Vec<f64>,
    /// Transmissibility to the south neighbour (padded, 0 on the boundary).
    pub south: Vec<f64>,
    /// Diagonal `A_PP` (padded, 0 in the ghosts).
    pub diag: Vec<f64>,
    /// `1 / A_PP` (padded, 0 in the ghosts).
    pub inv_diag: Vec<f64>,
    /// Dirichlet boundary transmissibilities per boundary face
    /// (west/east: `nz` values, south/north: `nx` values; 0 on Neumann sides).
    pub boundary_t: [Vec<f64>; 4],
    /// Diagonal part that is not a face flux (padded), summed onto coarse cells.
    pub extra_diag: Vec<f64>,
    /// Resistance `1 / T` of x-face `j` (0..=nx, boundary faces included) in
    /// row `k` at `k * (nx + 1) + j`; infinite where no flux passes.
    pub rx: Vec<f64>,
    /// Resistance of z-face `j` (0..=nz) in column `i` at `j * nx + i`.
    pub rz: Vec<f64>,
    /// Current iterate (solution or correction), padded.
    pub u: Vec<f64>,
    /// Right-hand side, padded.
    pub f: Vec<f64>,
    /// Nine-point levels (Galerkin coarse levels; empty on five-point ones):
    /// the couplings to the south-west (`p - stride - 1`) and south-east
    /// (`p - stride + 1`) neighbours, padded; the north-east one of `p` is the
    /// south-west one of `p + stride + 1`, the north-west one the south-east
    /// one of `p + stride - 1`.
    pub sw: Vec<f64>,
    pub se: Vec<f64>,
    /// Line relaxation (empty unless used): the Thomas factors of every x-line
    /// (`e`, `1 / m` per cell, padded) and of every z-line.
    pub lx_e: Vec<f64>,
    pub lx_inv: Vec<f64>,
    pub lz_e: Vec<f64>,
    pub lz_inv: Vec<f64>,
    /// The cycles relax this level by alternating lines (its factors above
    /// are kept), else by points.
    pub lines: bool,
    /// Over-relaxation factor of the red cells in red-black sweeps (1:
    /// Gauss-Seidel; [`super::MultigridConfig::red_over_relaxation`]).
    pub red_omega: f64,
}

impl Level {
    /// Frees the face resistances, which only the re-discretised coarsening
    /// and its interpolation read: a Galerkin hierarchy's finest level then
    /// skips their divisions on every refresh.
    pub fn drop_resistances(&mut self) {
        self.rx = Vec::new();
        self.rz = Vec::new();
    }

    /// The largest aspect ratio `max(dx / dz, dz / dx)` of the level's
    /// cells (every column width meets every row height in some cell).
    pub fn max_aspect_ratio(&self) -> f64 {
        let widths = |f: &[f64]| {
            f.windows(2)
                .map(|w| w[1] - w[0])
                .fold((f64::INFINITY, 0.0f64), |(lo, hi), d| {
                    (lo.min(d), hi.max(d))
                })
        };
        let (x_min, x_max) = widths(&self.x_faces);
        let (z_min, z_max) = widths(&self.z_faces);
        (x_max / z_min).max(z_max / x_min)
    }

    /// True on a nine-point (Galerkin coarse) level.
    #[inline]
    pub fn is_nine_point(&self) -> bool {
        !self.sw.is_empty()
    }
    /// Row stride of the padded layout.
    #[inline]
    pub fn stride(&self) -> usize {
        self.nx + 2
    }
    /// Padded index of cell `(i, k)`.
    #[inline]
    pub fn at(&self, i: usize, k: usize) -> usize {
        (k + 1) * (self.nx + 2) + i + 1
    }
    /// Number of cells.
    pub fn n_cells(&self) -> usize {
        self.nx * self.nz
    }
    fn padded_len(nx: usize, nz: usize) -> usize {
        (nx + 2) * (nz + 2)
    }

    /// The finest level, a copy of the assembled operator.
    pub fn finest(op: &DiffusionOperator) -> Result<Self, SolverError> {
        let g = op.grid();
        let mut level = Self::empty(g.x_faces().to_vec(), g.z_faces().to_vec());
        level.load_finest(op)?;
        Ok(level)
    }

    /// A level on these faces with all values zero.
    fn empty(x_faces: Vec<f64>, z_faces: Vec<f64>) -> Self {
        let (nx, nz) = (x_faces.len() - 1, z_faces.len() - 1);
        let len = Self::padded_len(nx, nz);
        let [west, south, diag, inv_diag, extra_diag, u, f] =
            std::array::from_fn(|_| vec![0.0; len]);
        Self {
            nx,
            nz,
            x_faces,
            z_faces,
            west,
            south,
            diag,
            inv_diag,
            boundary_t: [vec![0.0; nz], vec![0.0; nz], vec![0.0; nx], vec![0.0; nx]],
            extra_diag,
            rx: vec![0.0; (nx + 1) * nz],
            rz: vec![0.0; nx * (nz + 1)],
            u,
            f,
            sw: Vec::new(),
            se: Vec::new(),
            lx_e: Vec::new(),
            lx_inv: Vec::new(),
            lz_e: Vec::new(),
            lz_inv: Vec::new(),
            lines: false,
            red_omega: 1.0,
        }
    }

    /// Copies the values of `op` (on this level's grid) into the level, in
    /// place: stencil, Dirichlet boundary transmissibilities, the non-flux
    /// diagonal part, `1 / A_PP` and the face resistances.
    pub fn load_finest(&mut self, op: &DiffusionOperator) -> Result<(), SolverError> {
        self.load_finest_with(op, simd_available())
    }

    /// [`Level::load_finest`] with the AVX2 row kernel (`simd`, only where
    /// [`simd_available`]), which does the copies, the remainder and
    /// [`Level::finish`]'s divisions in one pass through memory with the
    /// same operations per element (the same bits), or the scalar passes.
    pub(crate) fn load_finest_with(
        &mut self,
        op: &DiffusionOperator,
        simd: bool,
    ) -> Result<(), SolverError> {
        let simd = simd && simd_available();
        let g = op.grid();
        let (nx, nz) = (self.nx, self.nz);
        debug_assert!(g.nx() == nx && g.nz() == nz);
        // Dirichlet boundary transmissibilities, exactly as the assembly computes them.
        let kinds = side_kinds(op);
        for k in 0..nz {
            for (s, face) in [(Side::West, 0), (Side::East, nx)] {
                self.boundary_t[s.index()][k] = if kinds[s.index()] == SideKind::Dirichlet {
                    op.coeff_x().at(face, k) * g.x_face_area(face, k) / g.x_face_distance(face)
                } else {
                    0.0
                };
            }
        }
        for i in 0..nx {
            for (s, face) in [(Side::South, 0), (Side::North, nz)] {
                self.boundary_t[s.index()][i] = if kinds[s.index()] == SideKind::Dirichlet {
                    op.coeff_z().at(i, face) * g.z_face_area(i) / g.z_face_distance(face)
                } else {
                    0.0
                };
            }
        }
        // One pass per row: symmetry (what lets us store two of the four
        // neighbours), copies, and what remains of the diagonal after the face
        // fluxes (a non-flux term such as V / dt).
        let mut asymmetric = false;
        let mut not_dominant = false;
        // With `simd`, the pass also does `finish`'s rows (`bad`: a diagonal
        // that is not positive and finite).
        let mut bad = false;
        if simd {
            (asymmetric, not_dominant, bad) = self.load_rows_fused(op);
        } else {
            for k in 0..nz {
                let row = k * nx;
                let q = self.at(0, k);
                let (w, e) = (&op.west[row..row + nx], &op.east[row..row + nx]);
                let (so, no) = (&op.south[row..row + nx], &op.north[row..row + nx]);
                let d = &op.diag[row..row + nx];
                for i in 0..nx - 1 {
                    asymmetric |= e[i] != w[i + 1];
                }
                if k + 1 < nz {
                    let so_next = &op.south[row + nx..row + 2 * nx];
                    for (n, s) in no.iter().zip(so_next) {
                        asymmetric |= n != s;
                    }
                }
                self.west[q..q + nx].copy_from_slice(w);
                self.south[q..q + nx].copy_from_slice(so);
                self.diag[q..q + nx].copy_from_slice(d);
                let extra = &mut self.extra_diag[q..q + nx];
                for i in 0..nx {
                    let flux = w[i] + e[i] + so[i] + no[i];
                    let x = d[i] - flux;
                    not_dominant |= x < -1e-10 * d[i].abs().max(flux);
                    extra[i] = if x.abs() <= 1e-13 * flux { 0.0 } else { x };
                }
            }
        }
        if asymmetric {
            return Err(SolverError::InvalidValue(
                "multigrid needs a symmetric operator".into(),
            ));
        }
        // Boundary cells (the pass above left their Dirichlet faces in the
        // remainder): recompute it with the boundary transmissibilities; all
        // cells again, with the error message, if one was not dominant.
        let fix = |level: &mut Self, i: usize, k: usize| -> Result<(), SolverError> {
            let q = level.at(i, k);
            let flux = level.face_sum(i, k);
            let x = level.diag[q] - flux;
            if x < -1e-10 * level.diag[q].abs().max(flux) {
                return Err(SolverError::InvalidValue(format!(
                    "multigrid needs a diagonally dominant operator; cell ({i}, {k}) has \
                     diagonal {} below its face transmissibilities {flux}",
                    level.diag[q]
                )));
            }
            level.extra_diag[q] = if x.abs() <= 1e-13 * flux { 0.0 } else { x };
            Ok(())
        };
        for k in 0..nz {
            fix(self, 0, k)?;
            fix(self, nx - 1, k)?;
        }
        for i in 0..nx {
            fix(self, i, 0)?;
            fix(self, i, nz - 1)?;
        }
        if not_dominant {
            for k in 1..nz.saturating_sub(1) {
                for i in 1..nx.saturating_sub(1) {
                    fix(self, i, k)?;
                }
            }
        }
        if simd {
            // `finish`'s rows were done in the pass above (they read
            // nothing that the fixes change).
            self.finish_boundary(bad)
        } else {
            self.finish_with(false)
        }
    }

    /// The row pass of [`Level::load_finest`] fused with the row pass of
    /// [`Level::finish`]: per row the AVX2 kernel, then the scalar loop for
    /// the last cells; returns (asymmetric, not dominant, bad diagonal).
    /// Needs AVX2 (the caller checked [`simd_available`]).
    fn load_rows_fused(&mut self, op: &DiffusionOperator) -> (bool, bool, bool) {
        let (nx, nz) = (self.nx, self.nz);
        let resistances = !self.rx.is_empty();
        let stride = self.stride();
        let mut flags = (false, false, false);
        for k in 0..nz {
            let row = k * nx;
            let q = (k + 1) * stride + 1;
            let rows = RowIn {
                w: &op.west[row..row + nx],
                e: &op.east[row..row + nx],
                so: &op.south[row..row + nx],
                no: &op.north[row..row + nx],
                so_next: (k + 1 < nz).then(|| &op.south[row + nx..row + 2 * nx]),
                d: &op.diag[row..row + nx],
            };
            let (rx, rz): (&mut [f64], &mut [f64]) = if resistances {
                let rx = &mut self.rx[k * (nx + 1)..(k + 1) * (nx + 1)];
                // Row 0 of rz holds the south boundary faces (set later).
                let rz = if k > 0 {
                    &mut self.rz[k * nx..(k + 1) * nx]
                } else {
                    &mut []
                };
                (rx, rz)
            } else {
                (&mut [], &mut [])
            };
            let mut out = RowOut {
                west: &mut self.west[q..q + nx],
                south: &mut self.south[q..q + nx],
                diag: &mut self.diag[q..q + nx],
                extra: &mut self.extra_diag[q..q + nx],
                inv_diag: &mut self.inv_diag[q..q + nx],
                rx,
                rz,
            };
            // SAFETY: the caller checked that AVX2 is available; the
            // slices have the lengths the kernel's contract asks for.
            #[cfg(target_arch = "x86_64")]
            let (i, a, n, b) = unsafe { load_row_avx2(&rows, &mut out) };
            #[cfg(not(target_arch = "x86_64"))]
            let (i, a, n, b) = (0, false, false, false);
            let (a2, n2, b2) = load_row_scalar(&rows, &mut out, i);
            flags = (flags.0 | a | a2, flags.1 | n | n2, flags.2 | b | b2);
        }
        flags
    }

    /// Factorises the tridiagonal systems of all x-lines and z-lines for the
    /// line smoother (allocates the factor arrays on first use). Line `j`
    /// eliminates forward `m_j = d_j - lo_j e_{j-1}`, `e_j = hi_j / m_j`, so a
    /// solve is `g_j = (r_j + lo_j g_{j-1}) / m_j`, `u_j = g_j + e_j u_{j+1}`.
    /// On a nine-point level the lines are the same (the west/south
    /// couplings along them); its diagonal couplings go to the right-hand
    /// side of the line solves.
    pub fn factor_lines(&mut self) {
        let len = self.diag.len();
        for v in [
            &mut self.lx_e,
            &mut self.lx_inv,
            &mut self.lz_e,
            &mut self.lz_inv,
        ] {
            if v.len() != len {
                *v = vec![0.0; len];
            }
        }
        let (nx, nz, s) = (self.nx, self.nz, self.stride());
        for k in 0..nz {
            let mut e_prev = 0.0;
            for i in 0..nx {
                let q = self.at(i, k);
                let (lo, hi) = (self.west[q], self.west[q + 1]);
                let inv = 1.0 / (self.diag[q] - lo * e_prev);
                e_prev = hi * inv;
                self.lx_e[q] = e_prev;
                self.lx_inv[q] = inv;
            }
        }
        for k in 0..nz {
            for i in 0..nx {
                let q = self.at(i, k);
                // The ghost row below holds zeros: e_{-1} = 0.
                let (lo, hi) = (self.south[q], self.south[q + s]);
                let inv = 1.0 / (self.diag[q] - lo * self.lz_e[q - s]);
                self.lz_e[q] = hi * inv;
                self.lz_inv[q] = inv;
            }
        }
    }

    /// True when the level's operator has no Dirichlet face and no non-flux
    /// diagonal term: constants are in its kernel (pure Neumann).
    pub fn is_singular(&self) -> bool {
        self.boundary_t.iter().all(|b| b.iter().all(|t| *t == 0.0))
            && self.extra_diag.iter().all(|v| *v == 0.0)
    }

    /// Sum of the face transmissibilities of cell `(i, k)`, neighbours plus
    /// Dirichlet boundary faces.
    fn face_sum(&self, i: usize, k: usize) -> f64 {
        let q = self.at(i, k);
        let s = self.stride();
        let mut t = self.west[q] + self.west[q + 1] + self.south[q] + self.south[q + s];
        if i == 0 {
            t += self.boundary_t[0][k];
        }
        if i + 1 == self.nx {
            t += self.boundary_t[1][k];
        }
        if k == 0 {
            t += self.boundary_t[2][i];
        }
        if k + 1 == self.nz {
            t += self.boundary_t[3][i];
        }
        t
    }

    /// Checks that every diagonal entry is positive and finite (a Galerkin
    /// coarse level, whose values come from the fine one).
    pub fn check_diagonal(&self) -> Result<(), SolverError> {
        for k in 0..self.nz {
            for i in 0..self.nx {
                let d = self.diag[self.at(i, k)];
                if !(d.is_finite() && d > 0.0) {
                    return Err(SolverError::InvalidValue(format!(
                        "multigrid needs a positive diagonal; cell ({i}, {k}) of a {}x{} level has {d}",
                        self.nx, self.nz
                    )));
                }
            }
        }
        Ok(())
    }

    /// Checks the diagonal, fills `inv_diag` and the face resistances
    /// `rx`, `rz` (`1 / T`, infinite for a face that conducts nothing).
    /// Row-slice loops without branches, so the divisions vectorise; with
    /// `simd` (only where [`simd_available`]) the rows go through the AVX2
    /// kernel of [`Level::load_finest`] (the same bits). A level without
    /// resistance arrays (the finest level of a Galerkin hierarchy, see
    /// [`Level::drop_resistances`]) skips them.
    fn finish_with(&mut self, simd: bool) -> Result<(), SolverError> {
        let simd = simd && simd_available();
        let (nx, nz) = (self.nx, self.nz);
        // Transmissibilities are >= 0 (or -0): 1 / t is infinite for a face
        // that conducts nothing, and the division vectorises without a branch.
        let inv = |t: f64| 1.0 / t;
        let mut bad = false;
        let resistances = !self.rx.is_empty();
        for k in 0..nz {
            let q = self.at(0, k);
            if simd {
                bad |= self.finish_row_fused(k);
                continue;
            }
            let (d, id) = (&self.diag[q..q + nx], &mut self.inv_diag[q..q + nx]);
            for (id, d) in id.iter_mut().zip(d) {
                *id = 1.0 / d;
            }
            // A count (an integer sum vectorises; NaN fails both comparisons).
            let positive_finite = d
                .iter()
                .map(|d| ((*d > 0.0) & (*d < f64::INFINITY)) as usize)
                .sum::<usize>();
            bad |= positive_finite != nx;
            if !resistances {
                continue;
            }
            let rx = &mut self.rx[k * (nx + 1)..(k + 1) * (nx + 1)];
            for (r, t) in rx[1..nx].iter_mut().zip(&self.west[q + 1..q + nx]) {
                *r = inv(*t);
            }
            if k > 0 {
                let rz = &mut self.rz[k * nx..(k + 1) * nx];
                for (r, t) in rz.iter_mut().zip(&self.south[q..q + nx]) {
                    *r = inv(*t);
                }
            }
        }
        self.finish_boundary(bad)
    }

    /// Row `k` of [`Level::finish_with`] by the AVX2 kernel and a scalar
    /// loop for the last cells (needs AVX2, checked by the caller); returns
    /// whether a diagonal of the row is not positive and finite.
    fn finish_row_fused(&mut self, k: usize) -> bool {
        let nx = self.nx;
        let q = self.at(0, k);
        let resistances = !self.rx.is_empty();
        let Self {
            west,
            south,
            diag,
            inv_diag,
            rx,
            rz,
            ..
        } = self;
        let (west, south) = (&west[q..q + nx], &south[q..q + nx]);
        let (diag, inv_diag) = (&diag[q..q + nx], &mut inv_diag[q..q + nx]);
        // Interior x-faces at 1..nx (0 and nx are set by `finish_boundary`);
        // row 0 of rz holds the south boundary faces.
        let rx: &mut [f64] = if resistances {
            &mut rx[k * (nx + 1)..(k + 1) * (nx + 1)]
        } else {
            &mut []
        };
        let rz: &mut [f64] = if resistances && k > 0 {
            &mut rz[k * nx..(k + 1) * nx]
        } else {
            &mut []
        };
        // SAFETY: the caller checked AVX2; the slices have the lengths the
        // kernel's contract asks for.
        #[cfg(target_arch = "x86_64")]
        let (i, mut bad) = unsafe { finish_row_avx2(west, south, diag, inv_diag, rx, rz) };
        #[cfg(not(target_arch = "x86_64"))]
        let (i, mut bad) = (0, false);
        for i in i..nx {
            inv_diag[i] = 1.0 / diag[i];
            bad |= !((diag[i] > 0.0) & (diag[i] < f64::INFINITY));
            if !rx.is_empty() && i > 0 {
                rx[i] = 1.0 / west[i];
            }
            if !rz.is_empty() {
                rz[i] = 1.0 / south[i];
            }
        }
        bad
    }

    /// The end of [`Level::finish_with`] once its rows are done: the
    /// resistances of the boundary faces, and the error for a diagonal
    /// that is not positive and finite (`bad`).
    fn finish_boundary(&mut self, bad: bool) -> Result<(), SolverError> {
        let (nx, nz) = (self.nx, self.nz);
        let inv = |t: f64| 1.0 / t;
        if !self.rx.is_empty() {
            for k in 0..nz {
                let rx = &mut self.rx[k * (nx + 1)..(k + 1) * (nx + 1)];
                rx[0] = inv(self.boundary_t[0][k]);
                rx[nx] = inv(self.boundary_t[1][k]);
            }
            for i in 0..nx {
                self.rz[i] = inv(self.boundary_t[2][i]);
                self.rz[nz * nx + i] = inv(self.boundary_t[3][i]);
            }
        }
        if bad {
            for k in 0..nz {
                for i in 0..nx {
                    let d = self.diag[self.at(i, k)];
                    if !(d.is_finite() && d > 0.0) {
                        return Err(SolverError::InvalidValue(format!(
                            "multigrid needs a positive diagonal; cell ({i}, {k}) of a {nx}x{nz} level has {d}"
                        )));
                    }
                }
            }
        }
        Ok(())
    }

    /// The next coarser level, or `None` if no direction can be coarsened.
    #[cfg(test)]
    pub fn coarsen(&self) -> Option<Self> {
        let (mut c, mut plan) = self.coarse_structure(false)?;
        self.coarsen_into(&mut plan, &mut c).ok()?;
        Some(c)
    }

    /// The grid of the next coarser level (values zero) and the plan that
    /// fills it from this one, or `None` if no direction can be coarsened;
    /// `galerkin`: the coarse level is a nine-point level for a Galerkin
    /// operator (`galerkin.rs`; the plan is then only used for its grid).
    pub fn coarse_structure(&self, galerkin: bool) -> Option<(Self, Coarsening)> {
        // Coarsen only the direction of the smaller cells while they are much
        // smaller than in the other direction: point smoothing fails on
        // anisotropic cells, and semi-coarsening restores the aspect ratio.
        let hx = (self.x_faces[self.nx] - self.x_faces[0]) / self.nx as f64;
        let hz = (self.z_faces[self.nz] - self.z_faces[0]) / self.nz as f64;
        let mut cx = self.nx >= 2 && hx <= 1.5 * hz;
        let mut cz = self.nz >= 2 && hz <= 1.5 * hx;
        if !(cx || cz) {
            cx = self.nx >= 2;
            cz = self.nz >= 2;
            if !(cx || cz) {
                return None;
            }
        }
        let mut c = Self::empty(
            coarse_faces(&self.x_faces, cx),
            coarse_faces(&self.z_faces, cz),
        );
        if galerkin {
            c.sw = vec![0.0; c.diag.len()];
            c.se = vec![0.0; c.diag.len()];
        }
        let path_x = series_paths(&self.x_faces, &c.x_faces);
        let nx = c.nx;
        let lists: Vec<&[(usize, f64)]> = path_x[..nx].iter().map(|p| &p[..]).collect();
        let x_blocks = SpanBlocks::new(&lists, 1);
        let plan = Coarsening {
            cx,
            cz,
            path_z: series_paths(&self.z_faces, &c.z_faces),
            path_x,
            column_r: vec![0.0; self.nx],
            fine: (self.nx, self.nz),
            x_blocks,
        };
        Some((c, plan))
    }

    /// Fills the coarse level `c` (made by [`Level::coarse_structure`] with
    /// `plan`) from this level's values, in place.
    #[cfg(test)]
    pub fn coarsen_into(&self, plan: &mut Coarsening, c: &mut Self) -> Result<(), SolverError> {
        self.coarsen_into_with(plan, c, simd_available())
    }

    /// [`Level::coarsen_into`] with the AVX2 kernels (`simd`, only where
    /// [`simd_available`]; the same operations per value, so the same bits)
    /// or the scalar loops alone.
    #[allow(clippy::needless_range_loop)]
    pub(crate) fn coarsen_into_with(
        &self,
        plan: &mut Coarsening,
        c: &mut Self,
        simd: bool,
    ) -> Result<(), SolverError> {
        assert!(
            plan.fine == (self.nx, self.nz),
            "a coarsening plan fills the level it was made for"
        );
        if simd && simd_available() {
            self.coarsen_fused(plan, c);
            return c.finish_with(true);
        }
        let (nx, nz) = (c.nx, c.nz);
        let (fnx, fnz) = (self.nx, self.nz);
        let span = merged_span;
        // x-faces: series along each fine row, parallel over the merged rows
        // (in row order, as the sums were always taken).
        for kc in 0..nz {
            let q = c.at(0, kc);
            let (k0, rows) = span(kc, plan.cz, fnz);
            let (mut west_t, mut east_t) = (0.0, 0.0);
            let cw = &mut c.west[q..q + nx];
            cw.iter_mut().for_each(|t| *t = 0.0);
            for k in k0..k0 + rows {
                let r = &self.rx[k * (fnx + 1)..(k + 1) * (fnx + 1)];
                west_t += series(&plan.path_x[0], r);
                for (t, path) in cw[1..].iter_mut().zip(&plan.path_x[1..nx]) {
                    *t += series(path, r);
                }
                east_t += series(&plan.path_x[nx], r);
            }
            c.boundary_t[0][kc] = west_t;
            c.boundary_t[1][kc] = east_t;
        }
        // z-faces: the series resistance of every fine column at once, then
        // parallel over the merged columns.
        let column_r = &mut plan.column_r;
        for jc in 0..=nz {
            column_r.iter_mut().for_each(|v| *v = 0.0);
            for &(j, w) in &plan.path_z[jc] {
                let row = &self.rz[j * fnx..(j + 1) * fnx];
                for (v, r) in column_r.iter_mut().zip(row) {
                    *v += w * r;
                }
            }
            // A column that conducts nothing (R = 0 only for T = inf, which
            // `finish` cannot make; R = inf for T = 0) adds nothing; a
            // select instead of a branch.
            let parallel = |i0: usize, n: usize| {
                let mut t = 0.0;
                for &r in &column_r[i0..i0 + n] {
                    let conducts = (r > 0.0) & (r < f64::INFINITY);
                    t += if conducts { 1.0 / r } else { 0.0 };
                }
                t
            };
            let out = c.z_face_row(jc);
            for (ic, t) in out.iter_mut().enumerate() {
                let (i0, n) = span(ic, plan.cx, fnx);
                *t = parallel(i0, n);
            }
        }
        for kc in 0..nz {
            let (k0, rows) = span(kc, plan.cz, fnz);
            for ic in 0..nx {
                let (i0, n) = span(ic, plan.cx, fnx);
                let extra = self.merged_extra(i0, n, k0, rows);
                let q = c.at(ic, kc);
                c.extra_diag[q] = extra;
                c.diag[q] = c.face_sum(ic, kc) + extra;
            }
        }
        // A coarse diagonal vanishes only where a whole block conducts
        // nothing to its surroundings; the caller then stops coarsening.
        c.finish_with(false)
    }

    /// The transmissibilities of z-face row `jc` (0..=nz): the south and
    /// north boundary faces at the ends, else the `south` entries of row
    /// `jc`.
    fn z_face_row(&mut self, jc: usize) -> &mut [f64] {
        let (nx, nz) = (self.nx, self.nz);
        if jc == 0 {
            &mut self.boundary_t[2][..nx]
        } else if jc == nz {
            &mut self.boundary_t[3][..nx]
        } else {
            let q = self.at(0, jc);
            &mut self.south[q..q + nx]
        }
    }

    /// The non-flux diagonal part of the fine cells i0..i0 + n of rows
    /// k0..k0 + rows, summed row by row (a coarse cell's `extra_diag`).
    fn merged_extra(&self, i0: usize, n: usize, k0: usize, rows: usize) -> f64 {
        let mut extra = 0.0;
        for k in k0..k0 + rows {
            let p = self.at(i0, k);
            for v in &self.extra_diag[p..p + n] {
                extra += v;
            }
        }
        extra
    }

    /// The values of [`Level::coarsen_into_with`] by the AVX2 kernels, with
    /// scalar loops where a kernel's block does not fit (needs AVX2, checked
    /// by the caller). Every coarse value is summed in the scalar loops'
    /// order, but the passes are fused: the x-faces of a coarse row sum
    /// their fine rows at once, and the z-faces sum each coarse face's
    /// series path and its parallel columns without the `column_r` scratch.
    #[allow(clippy::needless_range_loop)]
    fn coarsen_fused(&self, plan: &Coarsening, c: &mut Self) {
        let (nx, nz) = (c.nx, c.nz);
        let (fnx, fnz) = (self.nx, self.nz);
        let span = merged_span;
        let fine_row = |k: usize| &self.rx[k * (fnx + 1)..(k + 1) * (fnx + 1)];
        // x-faces: series along each fine row, parallel over the merged rows.
        for kc in 0..nz {
            let q = c.at(0, kc);
            let (k0, rows) = span(kc, plan.cz, fnz);
            let r = [fine_row(k0), fine_row(k0 + rows - 1)];
            let r = &r[..rows];
            let (mut west_t, mut east_t) = (0.0, 0.0);
            for r in r {
                west_t += series(&plan.path_x[0], r);
                east_t += series(&plan.path_x[nx], r);
            }
            let cw = &mut c.west[q..q + nx];
            let face = |cw: &mut [f64], jc: usize| {
                let mut t = 0.0;
                for r in r {
                    t += series(&plan.path_x[jc], r);
                }
                cw[jc] = t;
            };
            cw[0] = 0.0;
            // SAFETY: AVX2 is there (the caller's check); the kernel
            // asserts the bounds it needs.
            #[cfg(target_arch = "x86_64")]
            unsafe {
                x_faces_avx2(r, &plan.x_blocks, cw);
            }
            #[cfg(not(target_arch = "x86_64"))]
            for &(first, _, _) in &plan.x_blocks.blocks {
                for jc in first as usize..first as usize + 4 {
                    face(cw, jc);
                }
            }
            for &jc in &plan.x_blocks.rest {
                face(cw, jc as usize);
            }
            c.boundary_t[0][kc] = west_t;
            c.boundary_t[1][kc] = east_t;
        }
        // z-faces: the series resistance of each fine column, then parallel
        // over the merged columns.
        for jc in 0..=nz {
            let path = &plan.path_z[jc];
            let out = c.z_face_row(jc);
            // SAFETY: AVX2 is there (the caller's check); the kernel
            // asserts the bounds it needs.
            #[cfg(target_arch = "x86_64")]
            let ic = unsafe { z_faces_avx2(&self.rz, fnx, path, out, plan.cx) };
            #[cfg(not(target_arch = "x86_64"))]
            let ic = 0;
            for ic in ic..nx {
                let (i0, n) = span(ic, plan.cx, fnx);
                let mut t = 0.0;
                for i in i0..i0 + n {
                    let mut v = 0.0;
                    for &(j, w) in path {
                        v += w * self.rz[j * fnx + i];
                    }
                    let conducts = (v > 0.0) & (v < f64::INFINITY);
                    t += if conducts { 1.0 / v } else { 0.0 };
                }
                out[ic] = t;
            }
        }
        // The diagonal: face sums plus the merged non-flux parts.
        for kc in 0..nz {
            let (k0, rows) = span(kc, plan.cz, fnz);
            let cell = |c: &mut Self, ic: usize| {
                let (i0, n) = span(ic, plan.cx, fnx);
                let extra = self.merged_extra(i0, n, k0, rows);
                let q = c.at(ic, kc);
                c.extra_diag[q] = extra;
                c.diag[q] = c.face_sum(ic, kc) + extra;
            };
            cell(c, 0);
            let e = [self.at(0, k0), self.at(0, k0 + rows - 1)];
            // SAFETY: AVX2 is there (the caller's check); `c` is the coarse
            // level of this one (cx from the plan), `e` the rows it merges.
            #[cfg(target_arch = "x86_64")]
            let ic = unsafe { diag_avx2(self, &e[..rows], plan.cx, c, kc) };
            #[cfg(not(target_arch = "x86_64"))]
            let ic = {
                let _ = e;
                1
            };
            for ic in ic..nx {
                cell(c, ic);
            }
        }
    }
}

/// What coarsening one level into the next needs besides the values: which
/// directions halve, and for every coarse face the fine spans (and their
/// weights) its series path crosses. Depends only on the grids.
#[derive(Debug, Clone)]
pub(crate) struct Coarsening {
    cx: bool,
    cz: bool,
    path_x: Vec<Vec<(usize, f64)>>,
    path_z: Vec<Vec<(usize, f64)>>,
    /// Scratch: the series resistance of each fine column along one coarse z-face path.
    column_r: Vec<f64>,
    /// The fine level's `(nx, nz)` (the vector kernels index its arrays by
    /// the paths without bounds checks).
    fine: (usize, usize),
    /// The series paths of the interior coarse x-faces `1..nx` in blocks
    /// (the vector kernel's).
    x_blocks: SpanBlocks,
}

/// Span lists `(face, weight)` of consecutive outputs (coarse faces, pair
/// totals) regrouped for the vector kernels: blocks of four consecutive
/// outputs whose lists have one length, by list step and lane.
#[derive(Debug, Clone, Default)]
pub(crate) struct SpanBlocks {
    /// `(first output, list length, offset into steps)`.
    pub blocks: Vec<(u32, u32, u32)>,
    /// Per block and list step: the four lanes' faces and weights.
    pub steps: Vec<([u32; 4], [f64; 4])>,
    /// The outputs outside the blocks.
    pub rest: Vec<u32>,
    /// The largest face in `steps` (0 if none).
    pub max_face: usize,
}

impl SpanBlocks {
    /// Blocks of the outputs `first..lists.len()` (greedily from `first`:
    /// four consecutive outputs whose lists have one non-zero length).
    #[allow(clippy::needless_range_loop)]
    pub fn new(lists: &[&[(usize, f64)]], first: usize) -> Self {
        let n = lists.len();
        let mut b = Self::default();
        let mut o = first;
        while o < n {
            let len = lists[o].len();
            if o + 4 > n || len == 0 || lists[o..o + 4].iter().any(|p| p.len() != len) {
                b.rest.push(o as u32);
                o += 1;
                continue;
            }
            b.blocks.push((o as u32, len as u32, b.steps.len() as u32));
            for s in 0..len {
                let step = |l: usize| lists[o + l][s];
                b.steps.push((
                    std::array::from_fn(|l| step(l).0 as u32),
                    std::array::from_fn(|l| step(l).1),
                ));
            }
            o += 4;
        }
        let faces = b.steps.iter().flat_map(|(j, _)| j.iter());
        b.max_face = faces.fold(0, |m, &j| m.max(j as usize));
        b
    }
}

/// Dirichlet / Neumann per side (west, east, south, north); an axis carries no flux.
pub(crate) fn side_kinds(op: &DiffusionOperator) -> [SideKind; 4] {
    Side::ALL.map(|s| {
        if op.grid().boundaries().get(s) != BoundaryKind::Axis && op.bc().get(s).is_dirichlet() {
            SideKind::Dirichlet
        } else {
            SideKind::Neumann
        }
    })
}

/// Coarse face coordinates: every second fine face, plus the last one.
fn coarse_faces(fine: &[f64], coarsen: bool) -> Vec<f64> {
    if !coarsen {
        return fine.to_vec();
    }
    let n = fine.len() - 1;
    let mut c: Vec<f64> = fine.iter().step_by(2).copied().collect();
    if n % 2 == 1 {
        c.push(fine[n]);
    }
    c
}

/// End points of the spans that face `j` of a 1-D grid stands for: centre to
/// centre inside, boundary face to centre at the ends.
fn face_span(faces: &[f64], j: usize) -> (f64, f64) {
    let n = faces.len() - 1;
    let centre = |c: usize| 0.5 * (faces[c] + faces[c + 1]);
    let lo = if j == 0 { faces[0] } else { centre(j - 1) };
    let hi = if j == n { faces[n] } else { centre(j) };
    (lo, hi)
}

/// For every coarse face, the fine faces whose spans overlap its span, each with
/// the overlapping fraction of the fine span (the series weights).
fn series_paths(fine: &[f64], coarse: &[f64]) -> Vec<Vec<(usize, f64)>> {
    let nf = fine.len() - 1;
    let nc = coarse.len() - 1;
    (0..=nc)
        .map(|jc| {
            let (lo, hi) = face_span(coarse, jc);
            // Coarse face jc is fine face 2 jc (or the last one; jc itself when this
            // direction is not coarsened); nearby fine spans suffice.
            let centre = if nc < nf { (2 * jc).min(nf) } else { jc };
            let range = centre.saturating_sub(3)..=(centre + 3).min(nf);
            range
                .filter_map(|j| {
                    let (a, b) = face_span(fine, j);
                    let overlap = hi.min(b) - lo.max(a);
                    (overlap > 1e-14 * (b - a)).then(|| (j, overlap / (b - a)))
                })
                .collect()
        })
        .collect()
}

/// Series transmissibility of a path: `1 / sum_j w_j R_j` with `R_j = 1 / T_j`
/// the span resistances (zero if any span conducts nothing).
#[inline]
fn series(path: &[(usize, f64)], r: &[f64]) -> f64 {
    let mut resistance = 0.0;
    for &(j, w) in path {
        resistance += w * r[j];
    }
    let conducts = (resistance > 0.0) & (resistance < f64::INFINITY);
    if conducts {
        1.0 / resistance
    } else {
        0.0
    }
}

/// The operator rows that [`Level::load_finest`]'s pass reads for one grid
/// row (each `nx` long; `so_next` the next row's south couplings).
struct RowIn<'a> {
    w: &'a [f64],
    e: &'a [f64],
    so: &'a [f64],
    no: &'a [f64],
    so_next: Option<&'a [f64]>,
    d: &'a [f64],
}

/// The fine cells (first, count) that coarse cell `i` merges along a
/// direction of `n` fine cells: two (one at an odd end) where that direction
/// is `coarsened`, else the one cell `i`.
fn merged_span(i: usize, coarsened: bool, n: usize) -> (usize, usize) {
    if coarsened {
        (2 * i, (n - 2 * i).min(2))
    } else {
        (i, 1)
    }
}

/// What the fused row pass writes: the level's rows (each `nx` long), the
/// row's x-face resistances (`nx + 1`; empty without resistances) and its
/// z-face resistances (`nx`; empty without, or on the first row).
struct RowOut<'a> {
    west: &'a mut [f64],
    south: &'a mut [f64],
    diag: &'a mut [f64],
    extra: &'a mut [f64],
    inv_diag: &'a mut [f64],
    rx: &'a mut [f64],
    rz: &'a mut [f64],
}

/// The fused row pass for cells `start..nx`, one at a time: the scalar
/// loops' operations of [`Level::load_finest`] and [`Level::finish_with`]
/// for each cell (`rx[0]` gets `1 / w[0]`, which `finish_boundary`
/// replaces); returns (asymmetric, not dominant, bad diagonal).
fn load_row_scalar(r: &RowIn, o: &mut RowOut, start: usize) -> (bool, bool, bool) {
    let nx = r.d.len();
    let (mut asymmetric, mut not_dominant, mut bad) = (false, false, false);
    for i in start..nx {
        if i + 1 < nx {
            asymmetric |= r.e[i] != r.w[i + 1];
        }
        if let Some(so_next) = r.so_next {
            asymmetric |= r.no[i] != so_next[i];
        }
        let (w, e, so, no, d) = (r.w[i], r.e[i], r.so[i], r.no[i], r.d[i]);
        o.west[i] = w;
        o.south[i] = so;
        o.diag[i] = d;
        let flux = w + e + so + no;
        let x = d - flux;
        not_dominant |= x < -1e-10 * d.abs().max(flux);
        o.extra[i] = if x.abs() <= 1e-13 * flux { 0.0 } else { x };
        o.inv_diag[i] = 1.0 / d;
        bad |= !((d > 0.0) & (d < f64::INFINITY));
        if !o.rx.is_empty() {
            o.rx[i] = 1.0 / w;
        }
        if !o.rz.is_empty() {
            o.rz[i] = 1.0 / so;
        }
    }
    (asymmetric, not_dominant, bad)
}

/// [`load_row_scalar`] four cells at a time from the row start, as long as
/// the east-west check's load `w[i + 1..i + 5]` fits (`i + 5 <= nx`);
/// returns the first cell left and the three flags. Each lane does its
/// cell's scalar operations (IEEE division, no FMA): the same bits. The
/// flags are comparisons only: `max(|d|, flux)` may differ from `f64::max`
/// only where `x = d - flux` is NaN, whose comparison fails either way.
///
/// # Safety
///
/// AVX2 must be available; the slices must have the lengths [`RowIn`] and
/// [`RowOut`] describe.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn load_row_avx2(r: &RowIn, o: &mut RowOut) -> (usize, bool, bool, bool) {
    use std::arch::x86_64::*;
    let nx = r.d.len();
    assert!(
        [r.w, r.e, r.so, r.no].iter().all(|v| v.len() == nx)
            && r.so_next.is_none_or(|v| v.len() == nx)
            && [&o.west, &o.south, &o.diag, &o.extra, &o.inv_diag]
                .iter()
                .all(|v| v.len() == nx)
            && (o.rx.is_empty() || o.rx.len() == nx + 1)
            && (o.rz.is_empty() || o.rz.len() == nx)
    );
    let mut i = 0;
    // SAFETY: every load and store is at i..i + 4 < nx, or i + 1..i + 5 <=
    // nx for `w` (asserted lengths), and AVX2 is there.
    unsafe {
        let ld = |v: &[f64], i: usize| _mm256_loadu_pd(v.as_ptr().add(i));
        let zero = _mm256_setzero_pd();
        let one = _mm256_set1_pd(1.0);
        let inf = _mm256_set1_pd(f64::INFINITY);
        let sign = _mm256_set1_pd(-0.0);
        let (lo, tiny) = (_mm256_set1_pd(-1e-10), _mm256_set1_pd(1e-13));
        let (mut asym, mut weak, mut good) = (zero, zero, _mm256_cmp_pd::<_CMP_EQ_OQ>(one, one));
        while i + 5 <= nx {
            let (w, e, so, no, d) = (ld(r.w, i), ld(r.e, i), ld(r.so, i), ld(r.no, i), ld(r.d, i));
            // `!=` is true for NaN: not-equal, unordered.
            asym = _mm256_or_pd(asym, _mm256_cmp_pd::<_CMP_NEQ_UQ>(e, ld(r.w, i + 1)));
            if let Some(so_next) = r.so_next {
                asym = _mm256_or_pd(asym, _mm256_cmp_pd::<_CMP_NEQ_UQ>(no, ld(so_next, i)));
            }
            _mm256_storeu_pd(o.west.as_mut_ptr().add(i), w);
            _mm256_storeu_pd(o.south.as_mut_ptr().add(i), so);
            _mm256_storeu_pd(o.diag.as_mut_ptr().add(i), d);
            let flux = _mm256_add_pd(_mm256_add_pd(_mm256_add_pd(w, e), so), no);
            let x = _mm256_sub_pd(d, flux);
            let big = _mm256_max_pd(_mm256_andnot_pd(sign, d), flux);
            weak = _mm256_or_pd(weak, _mm256_cmp_pd::<_CMP_LT_OQ>(x, _mm256_mul_pd(lo, big)));
            let small =
                _mm256_cmp_pd::<_CMP_LE_OQ>(_mm256_andnot_pd(sign, x), _mm256_mul_pd(tiny, flux));
            _mm256_storeu_pd(o.extra.as_mut_ptr().add(i), _mm256_andnot_pd(small, x));
            _mm256_storeu_pd(o.inv_diag.as_mut_ptr().add(i), _mm256_div_pd(one, d));
            let ok = _mm256_and_pd(
                _mm256_cmp_pd::<_CMP_GT_OQ>(d, zero),
                _mm256_cmp_pd::<_CMP_LT_OQ>(d, inf),
            );
            good = _mm256_and_pd(good, ok);
            if !o.rx.is_empty() {
                _mm256_storeu_pd(o.rx.as_mut_ptr().add(i), _mm256_div_pd(one, w));
            }
            if !o.rz.is_empty() {
                _mm256_storeu_pd(o.rz.as_mut_ptr().add(i), _mm256_div_pd(one, so));
            }
            i += 4;
        }
        (
            i,
            _mm256_movemask_pd(asym) != 0,
            _mm256_movemask_pd(weak) != 0,
            _mm256_movemask_pd(good) != 0xF,
        )
    }
}

/// The rows of [`Level::finish_with`] four cells at a time (`i + 4 <= nx`):
/// `1 / d`, the diagonal check, `rx[i] = 1 / west[i]` (also at `i = 0`,
/// which `finish_boundary` replaces) unless `rx` is empty, and `rz[i] =
/// 1 / south[i]` unless `rz` is empty; returns the first cell left and
/// whether a diagonal is not positive and finite.
///
/// # Safety
///
/// AVX2 must be available; `west`, `south`, `diag`, `inv_diag` (and `rz`
/// unless empty) of one length `nx`, `rx` empty or `nx + 1` long.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn finish_row_avx2(
    west: &[f64],
    south: &[f64],
    diag: &[f64],
    inv_diag: &mut [f64],
    rx: &mut [f64],
    rz: &mut [f64],
) -> (usize, bool) {
    use std::arch::x86_64::*;
    let nx = diag.len();
    assert!(
        west.len() == nx
            && south.len() == nx
            && inv_diag.len() == nx
            && (rx.is_empty() || rx.len() == nx + 1)
            && (rz.is_empty() || rz.len() == nx)
    );
    let mut i = 0;
    // SAFETY: every access is at i..i + 4 <= nx (asserted lengths), and
    // AVX2 is there.
    unsafe {
        let zero = _mm256_setzero_pd();
        let one = _mm256_set1_pd(1.0);
        let inf = _mm256_set1_pd(f64::INFINITY);
        let mut good = _mm256_cmp_pd::<_CMP_EQ_OQ>(one, one);
        while i + 4 <= nx {
            let d = _mm256_loadu_pd(diag.as_ptr().add(i));
            _mm256_storeu_pd(inv_diag.as_mut_ptr().add(i), _mm256_div_pd(one, d));
            let ok = _mm256_and_pd(
                _mm256_cmp_pd::<_CMP_GT_OQ>(d, zero),
                _mm256_cmp_pd::<_CMP_LT_OQ>(d, inf),
            );
            good = _mm256_and_pd(good, ok);
            if !rx.is_empty() {
                let w = _mm256_loadu_pd(west.as_ptr().add(i));
                _mm256_storeu_pd(rx.as_mut_ptr().add(i), _mm256_div_pd(one, w));
            }
            if !rz.is_empty() {
                let s = _mm256_loadu_pd(south.as_ptr().add(i));
                _mm256_storeu_pd(rz.as_mut_ptr().add(i), _mm256_div_pd(one, s));
            }
            i += 4;
        }
        (i, _mm256_movemask_pd(good) != 0xF)
    }
}

/// Series transmissibilities of the interior coarse x-faces in the blocks
/// of `b` ([`Coarsening::x_blocks`]) summed over the fine rows `r` in
/// order, into `cw`: lane `l` does [`series`] of its face per row and the
/// scalar sum over the rows, starting at 0 (the same bits).
///
/// # Safety
///
/// AVX2 must be available.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn x_faces_avx2(r: &[&[f64]], b: &SpanBlocks, cw: &mut [f64]) {
    use std::arch::x86_64::*;
    assert!(
        r.iter().all(|r| b.max_face < r.len())
            && b.blocks.iter().all(|&(o, len, at)| {
                o as usize + 4 <= cw.len() && (at + len) as usize <= b.steps.len()
            })
    );
    // SAFETY: the span faces index every row, the blocks' outputs are in
    // `cw` and their steps in `b.steps` (asserted); AVX2 is there.
    unsafe {
        let zero = _mm256_setzero_pd();
        let one = _mm256_set1_pd(1.0);
        let inf = _mm256_set1_pd(f64::INFINITY);
        for &(o, len, at) in &b.blocks {
            let steps = b.steps.get_unchecked(at as usize..(at + len) as usize);
            let mut t = zero;
            for r in r {
                let mut resistance = zero;
                for (j, w) in steps {
                    let g = |l: usize| *r.get_unchecked(j[l] as usize);
                    let rj = _mm256_setr_pd(g(0), g(1), g(2), g(3));
                    resistance =
                        _mm256_add_pd(resistance, _mm256_mul_pd(_mm256_loadu_pd(w.as_ptr()), rj));
                }
                let conducts = _mm256_and_pd(
                    _mm256_cmp_pd::<_CMP_GT_OQ>(resistance, zero),
                    _mm256_cmp_pd::<_CMP_LT_OQ>(resistance, inf),
                );
                let series = _mm256_and_pd(conducts, _mm256_div_pd(one, resistance));
                t = _mm256_add_pd(t, series);
            }
            _mm256_storeu_pd(cw.as_mut_ptr().add(o as usize), t);
        }
    }
}

/// `[x0, x2, x4, x6]` and `[x1, x3, x5, x7]` of `a = x[0..4]`, `b = x[4..8]`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn deinterleave(
    a: std::arch::x86_64::__m256d,
    b: std::arch::x86_64::__m256d,
) -> (std::arch::x86_64::__m256d, std::arch::x86_64::__m256d) {
    use std::arch::x86_64::*;
    (
        _mm256_permute4x64_pd::<0b11_01_10_00>(_mm256_unpacklo_pd(a, b)),
        _mm256_permute4x64_pd::<0b11_01_10_00>(_mm256_unpackhi_pd(a, b)),
    )
}

/// One coarse z-face (series `path` over the fine z-faces, parallel over
/// the merged fine columns, `cx`: columns pairs) for the coarse cells
/// `0..ic` in blocks of four, as long as they merge whole pairs
/// (`2 ic + 8 <= fnx` when `cx`); returns the first coarse cell left. Each
/// fine column's resistance and each coarse sum are the scalar loop's.
///
/// # Safety
///
/// AVX2 must be available; every path face `j` must have its row
/// `rz[j * fnx..(j + 1) * fnx]`; `out.len() <= fnx` (one value per coarse cell).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn z_faces_avx2(
    rz: &[f64],
    fnx: usize,
    path: &[(usize, f64)],
    out: &mut [f64],
    cx: bool,
) -> usize {
    use std::arch::x86_64::*;
    let nx = out.len();
    assert!(nx <= fnx && path.iter().all(|&(j, _)| (j + 1) * fnx <= rz.len()));
    let mut ic = 0;
    // SAFETY: the fine columns read are < fnx in rows of the path (asserted),
    // the stores at ic..ic + 4 <= nx, and AVX2 is there.
    unsafe {
        let zero = _mm256_setzero_pd();
        let one = _mm256_set1_pd(1.0);
        let inf = _mm256_set1_pd(f64::INFINITY);
        let column = |i: usize| {
            let mut v = zero;
            for &(j, w) in path {
                let r = _mm256_loadu_pd(rz.as_ptr().add(j * fnx + i));
                v = _mm256_add_pd(v, _mm256_mul_pd(_mm256_set1_pd(w), r));
            }
            let conducts = _mm256_and_pd(
                _mm256_cmp_pd::<_CMP_GT_OQ>(v, zero),
                _mm256_cmp_pd::<_CMP_LT_OQ>(v, inf),
            );
            _mm256_and_pd(conducts, _mm256_div_pd(one, v))
        };
        if cx {
            while ic + 4 <= nx && 2 * ic + 8 <= fnx {
                let (even, odd) = deinterleave(column(2 * ic), column(2 * ic + 4));
                let t = _mm256_add_pd(_mm256_add_pd(zero, even), odd);
                _mm256_storeu_pd(out.as_mut_ptr().add(ic), t);
                ic += 4;
            }
        } else {
            while ic + 4 <= nx {
                let t = _mm256_add_pd(zero, column(ic));
                _mm256_storeu_pd(out.as_mut_ptr().add(ic), t);
                ic += 4;
            }
        }
    }
    ic
}

/// The diagonal of coarse row `kc` (extra parts merged from the fine rows
/// starting at padded index `e`, in order; face sums) for the cells
/// `1..ic` in blocks of four that keep off the last cell (whose face sum
/// has a west or east boundary term) and, with `cx`, merge whole pairs;
/// returns the first cell left. Each value is summed in the scalar order.
///
/// # Safety
///
/// AVX2 must be available; `fine` and `c` a level and its coarse level
/// (`cx`: x coarsened), `e` the padded starts of the fine rows that coarse
/// row `kc` merges.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn diag_avx2(fine: &Level, e: &[usize], cx: bool, c: &mut Level, kc: usize) -> usize {
    use std::arch::x86_64::*;
    let (nx, nz, s) = (c.nx, c.nz, c.stride());
    let fnx = fine.nx;
    assert!(
        kc < nz
            && e.iter().all(|&p| p + fnx <= fine.extra_diag.len())
            && c.boundary_t[2].len() == nx
            && c.boundary_t[3].len() == nx
    );
    let q0 = c.at(0, kc);
    let mut ic = 1;
    // SAFETY: the fine reads are at p + i .. p + i + 8 <= p + fnx (cx) or
    // p + i + 4 <= p + nx = p + fnx, inside the row (asserted); the coarse
    // cells ic..ic + 4 < nx are in row kc, whose padded neighbours
    // (q + 1, q + s) are in the arrays; AVX2 is there.
    unsafe {
        let ld = |v: &[f64], p: usize| _mm256_loadu_pd(v.as_ptr().add(p));
        let zero = _mm256_setzero_pd();
        while ic + 4 < nx && (!cx || 2 * ic + 8 <= fnx) {
            let mut extra = zero;
            for &p in e {
                if cx {
                    let (even, odd) = deinterleave(
                        ld(&fine.extra_diag, p + 2 * ic),
                        ld(&fine.extra_diag, p + 2 * ic + 4),
                    );
                    extra = _mm256_add_pd(_mm256_add_pd(extra, even), odd);
                } else {
                    extra = _mm256_add_pd(extra, ld(&fine.extra_diag, p + ic));
                }
            }
            let q = q0 + ic;
            let mut t = _mm256_add_pd(
                _mm256_add_pd(
                    _mm256_add_pd(ld(&c.west, q), ld(&c.west, q + 1)),
                    ld(&c.south, q),
                ),
                ld(&c.south, q + s),
            );
            if kc == 0 {
                t = _mm256_add_pd(t, ld(&c.boundary_t[2], ic));
            }
            if kc + 1 == nz {
                t = _mm256_add_pd(t, ld(&c.boundary_t[3], ic));
            }
            _mm256_storeu_pd(c.extra_diag.as_mut_ptr().add(q), extra);
            _mm256_storeu_pd(c.diag.as_mut_ptr().add(q), _mm256_add_pd(t, extra));
            ic += 4;
        }
    }
    ic
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::Field;
    use crate::grid::{Geometry, Grid};
    use crate::operators::{harmonic_face_coefficients, ScalarBc, SideBc};
    use crate::Boundaries;

    fn planar_op(nx: usize, nz: usize, k: impl Fn(f64, f64) -> f64) -> DiffusionOperator {
        sized_op(nx, nz, 1.0, 1.0, k)
    }

    fn sized_op(
        nx: usize,
        nz: usize,
        lx: f64,
        lz: f64,
        k: impl Fn(f64, f64) -> f64,
    ) -> DiffusionOperator {
        let g = Grid::uniform(Geometry::Planar, nx, nz, lx, lz, Boundaries::closed_box()).unwrap();
        let c = Field::from_fn_cells(&g, k);
        let (kx, kz) = harmonic_face_coefficients(&g, &c).unwrap();
        DiffusionOperator::assemble(&g, kx, kz, ScalarBc::all(SideBc::zero_value())).unwrap()
    }

    #[test]
    fn coarse_operator_of_constant_coefficient_is_the_coarse_discretisation() {
        // Coarsening 8x6 -> 4x3 must give exactly the operator assembled on the 4x3 grid.
        let fine = Level::finest(&planar_op(8, 6, |_, _| 2.5)).unwrap();
        let coarse = fine.coarsen().unwrap();
        let direct = Level::finest(&planar_op(4, 3, |_, _| 2.5)).unwrap();
        assert_eq!((coarse.nx, coarse.nz), (4, 3));
        for (a, b) in [
            (&coarse.west, &direct.west),
            (&coarse.south, &direct.south),
            (&coarse.diag, &direct.diag),
        ] {
            for (x, y) in a.iter().zip(b.iter()) {
                assert!((x - y).abs() <= 1e-12 * y.abs().max(1.0), "{x} vs {y}");
            }
        }
        assert!(coarse.extra_diag.iter().all(|v| *v == 0.0));
    }

    #[test]
    fn odd_sizes_coarsen_to_ceil_half_and_keep_domain() {
        let fine = Level::finest(&sized_op(37, 23, 0.37, 0.23, |_, _| 1.0)).unwrap();
        let c = fine.coarsen().unwrap();
        assert_eq!((c.nx, c.nz), (19, 12));
        // Anisotropic cells (4x wider than tall): only the short direction coarsens.
        let flat = Level::finest(&planar_op(4, 16, |_, _| 1.0)).unwrap();
        let f = flat.coarsen().unwrap();
        assert_eq!((f.nx, f.nz), (4, 8));
        assert_eq!(c.x_faces.last(), fine.x_faces.last());
        assert_eq!(c.z_faces.last(), fine.z_faces.last());
        // Semi-coarsening: one cell across stays one cell.
        let thin = Level::finest(&planar_op(9, 1, |_, _| 1.0)).unwrap();
        let t = thin.coarsen().unwrap();
        assert_eq!((t.nx, t.nz), (5, 1));
    }

    #[test]
    fn layered_jump_gives_harmonic_series_coefficient() {
        // k = 1 for z < 0.5, 5 above, on 4 rows: the coarse z-face between the two
        // coarse rows sees half of the path in each material: T = 1 / (0.5/1 + 0.5/5) * A / d.
        let fine = Level::finest(&sized_op(
            4,
            4,
            1.0,
            1.0,
            |_, z| if z < 0.5 { 1.0 } else { 5.0 },
        ))
        .unwrap();
        let c = fine.coarsen().unwrap();
        assert_eq!((c.nx, c.nz), (2, 2));
        let area = 0.5; // a coarse column of width 0.5 (two fine ones of 0.25)
        let d = 0.5; // coarse centres at z = 0.25 and 0.75
        let expected = area / d / (0.5 / 1.0 + 0.5 / 5.0);
        let got = c.south[c.at(0, 1)];
        assert!(
            (got - expected).abs() < 1e-12 * expected,
            "{got} vs {expected}"
        );
    }
}
