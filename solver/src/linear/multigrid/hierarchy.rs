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
//! loaded in place ([`Level::load_finest`], [`Level::coarsen_into`]) from the
//! face resistances `1 / T` that each level keeps, so a refresh divides once
//! per fine face and otherwise only multiplies and adds.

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
        self.finish()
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
    /// Row-slice loops without branches, so the divisions vectorise. A level
    /// without resistance arrays (the finest level of a Galerkin hierarchy,
    /// see [`Level::drop_resistances`]) skips them.
    fn finish(&mut self) -> Result<(), SolverError> {
        let (nx, nz) = (self.nx, self.nz);
        // Transmissibilities are >= 0 (or -0): 1 / t is infinite for a face
        // that conducts nothing, and the division vectorises without a branch.
        let inv = |t: f64| 1.0 / t;
        let mut bad = false;
        let resistances = !self.rx.is_empty();
        for k in 0..nz {
            let q = self.at(0, k);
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
            rx[0] = inv(self.boundary_t[0][k]);
            rx[nx] = inv(self.boundary_t[1][k]);
            if k > 0 {
                let rz = &mut self.rz[k * nx..(k + 1) * nx];
                for (r, t) in rz.iter_mut().zip(&self.south[q..q + nx]) {
                    *r = inv(*t);
                }
            }
        }
        if resistances {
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
        let plan = Coarsening {
            cx,
            cz,
            path_x: series_paths(&self.x_faces, &c.x_faces),
            path_z: series_paths(&self.z_faces, &c.z_faces),
            column_r: vec![0.0; self.nx],
        };
        Some((c, plan))
    }

    /// Fills the coarse level `c` (made by [`Level::coarse_structure`] with
    /// `plan`) from this level's values, in place.
    #[allow(clippy::needless_range_loop)]
    pub fn coarsen_into(&self, plan: &mut Coarsening, c: &mut Self) -> Result<(), SolverError> {
        let (nx, nz) = (c.nx, c.nz);
        let (fnx, fnz) = (self.nx, self.nz);
        // The fine cells (first, count) that coarse cell i / k merges.
        let span = |i: usize, coarsened: bool, n: usize| {
            if coarsened {
                (2 * i, (n - 2 * i).min(2))
            } else {
                (i, 1)
            }
        };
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
            let out: &mut [f64] = if jc == 0 {
                &mut c.boundary_t[2][..nx]
            } else if jc == nz {
                &mut c.boundary_t[3][..nx]
            } else {
                let q = c.at(0, jc);
                &mut c.south[q..q + nx]
            };
            for (ic, t) in out.iter_mut().enumerate() {
                let (i0, n) = span(ic, plan.cx, fnx);
                *t = parallel(i0, n);
            }
        }
        for kc in 0..nz {
            let (k0, rows) = span(kc, plan.cz, fnz);
            for ic in 0..nx {
                let (i0, n) = span(ic, plan.cx, fnx);
                let mut extra = 0.0;
                for k in k0..k0 + rows {
                    let p = self.at(i0, k);
                    for v in &self.extra_diag[p..p + n] {
                        extra += v;
                    }
                }
                let q = c.at(ic, kc);
                c.extra_diag[q] = extra;
                c.diag[q] = c.face_sum(ic, kc) + extra;
            }
        }
        // A coarse diagonal vanishes only where a whole block conducts
        // nothing to its surroundings; the caller then stops coarsening.
        c.finish()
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
