//! Galerkin coarse operators with operator-dependent (black-box) interpolation.
//!
//! The levels are treated as matrices on a logically rectangular set of
//! points (a cell-centred level's cells): the coarse points are the fine
//! points `(2I, 2K)` (along a direction that is not coarsened, every point),
//! so `n -> ceil(n / 2)` for any `n`. The interpolation `P` follows Dendy's
//! black-box multigrid (BoxMG), from the fine stencil alone: with
//! `A(p, p) = d` and `A(p, q) = -t_q` for the (up to eight) neighbours `q`,
//!
//! - a coarse point takes its coarse value;
//! - a point between two coarse points along x (on a coarse row) collapses
//!   its stencil along z and interpolates with the flux weights
//!
//!   ```text
//!     u_p = (T_W u_W + T_E u_E) / (d - t_N - t_S),
//!     T_W = t_W + t_NW + t_SW,   T_E = t_E + t_NE + t_SE
//!   ```
//!
//!   (likewise along z with the roles swapped), which is exact across a
//!   coefficient jump between the two coarse points (flux continuity) and
//!   extrapolates towards zero at a Dirichlet face (the face transmissibility
//!   is part of `d`);
//! - a point between four coarse points solves its own row,
//!   `u_p = sum_q t_q (P u_c)_q / d`, from its eight neighbours (four edge
//!   points interpolated as above, four coarse points).
//!
//! The coarse operator is the Galerkin product `A_c = P^T A P`, with the
//! restriction `R = P^T`; for a five- or nine-point fine stencil it is a
//! nine-point stencil on the coarse points, symmetric and positive definite
//! when `A` is. A coarse-grid correction is then the `A`-orthogonal
//! projection onto the range of `P` (for an exact coarse solve): it cannot
//! increase the energy error, whatever the coefficient contrast, which is
//! what the series/parallel re-discretisation cannot promise.
//!
//! Everything here works in place on arrays sized at construction: a
//! refresh for new fine values recomputes the weights and the coarse
//! stencil without allocating.

use super::hierarchy::Level;

/// Interpolation weights and Galerkin scratch between a fine level and the
/// next coarser one (black-box interpolation).
#[derive(Debug, Clone)]
pub(crate) struct BoxWeights {
    /// The x direction is coarsened (points `2I`); else every column is coarse.
    pub cx: bool,
    /// The z direction is coarsened.
    pub cz: bool,
    /// Per fine point (row-major `nx * nz`): the weights of the coarse points
    /// `(I0, K0)`, `(I0 + 1, K0)`, `(I0, K0 + 1)`, `(I0 + 1, K0 + 1)`, with
    /// `I0 = i / 2` (or `i`), `K0 = k / 2` (or `k`).
    pub w: Vec<[f64; 4]>,
    /// Scratch: the coarse stencil while it is summed, per padded coarse
    /// point, offsets `(dx, dz)` at `3 (dz + 1) + dx + 1`.
    stencil: Vec<[f64; 9]>,
}

/// Couplings `t_q >= 0` of padded point `p` to its eight neighbours, in the
/// stencil order `3 (dz + 1) + dx + 1` (the centre entry is the diagonal).
#[inline(always)]
pub(crate) fn stencil_at(level: &Level, p: usize) -> [f64; 9] {
    let s = level.stride();
    let (w, so) = (&level.west, &level.south);
    let (sw, se, ne, nw) = if level.sw.is_empty() {
        (0.0, 0.0, 0.0, 0.0)
    } else {
        (
            level.sw[p],
            level.se[p],
            level.sw[p + s + 1],
            level.se[p + s - 1],
        )
    };
    [
        sw,
        so[p],
        se,
        w[p],
        level.diag[p],
        w[p + 1],
        nw,
        so[p + s],
        ne,
    ]
}

impl BoxWeights {
    /// Weights for `fine -> coarse` (coarse sizes decide which directions
    /// are coarsened), computed from `fine`'s current values.
    pub fn new(fine: &Level, coarse: &Level) -> Self {
        let mut b = Self {
            cx: coarse.nx < fine.nx,
            cz: coarse.nz < fine.nz,
            w: vec![[0.0; 4]; fine.nx * fine.nz],
            stencil: vec![[0.0; 9]; coarse.diag.len()],
        };
        b.refresh(fine);
        b
    }

    /// Coarse base indices `(I0, K0)` of fine point `(i, k)`.
    #[inline(always)]
    pub fn base(&self, i: usize, k: usize) -> (usize, usize) {
        (
            if self.cx { i / 2 } else { i },
            if self.cz { k / 2 } else { k },
        )
    }

    /// Recomputes the interpolation weights from `fine`'s values, in place.
    pub fn refresh(&mut self, fine: &Level) {
        let (nx, nz) = (fine.nx, fine.nz);
        let (cx, cz) = (self.cx, self.cz);
        let ratio = |num: f64, den: f64| {
            if den > 0.0 {
                (num / den).clamp(0.0, 1.0)
            } else {
                0.0
            }
        };
        // Coarse points and edge points first.
        for k in 0..nz {
            let ek = cz && k % 2 == 1;
            for i in 0..nx {
                let ei = cx && i % 2 == 1;
                let t = stencil_at(fine, fine.at(i, k));
                self.w[k * nx + i] = match (ei, ek) {
                    (false, false) => [1.0, 0.0, 0.0, 0.0],
                    (true, false) => {
                        let c = t[4] - t[1] - t[7];
                        [
                            ratio(t[0] + t[3] + t[6], c),
                            ratio(t[2] + t[5] + t[8], c),
                            0.0,
                            0.0,
                        ]
                    }
                    (false, true) => {
                        let c = t[4] - t[3] - t[5];
                        [
                            ratio(t[0] + t[1] + t[2], c),
                            0.0,
                            ratio(t[6] + t[7] + t[8], c),
                            0.0,
                        ]
                    }
                    (true, true) => [0.0; 4],
                };
            }
        }
        if !(cx && cz) {
            return;
        }
        // Interior points from their row and the edge / coarse neighbours.
        for k in (1..nz).step_by(2) {
            for i in (1..nx).step_by(2) {
                let t = stencil_at(fine, fine.at(i, k));
                let d = t[4];
                if d <= 0.0 {
                    continue;
                }
                let edge = |ii: usize, kk: usize| {
                    if ii < nx && kk < nz {
                        self.w[kk * nx + ii]
                    } else {
                        [0.0; 4]
                    }
                };
                let (ww, we) = (edge(i - 1, k), edge(i + 1, k));
                let (ws, wn) = (edge(i, k - 1), edge(i, k + 1));
                // W (i-1, k) interpolates from (I0, K0) [0] and (I0, K0+1) [2];
                // E (i+1, k) from (I0+1, K0) [0] and (I0+1, K0+1) [2];
                // S (i, k-1) from (I0, K0) [0] and (I0+1, K0) [1];
                // N (i, k+1) from (I0, K0+1) [0] and (I0+1, K0+1) [1].
                let w00 = t[3] * ww[0] + t[1] * ws[0] + t[0];
                let w10 = t[5] * we[0] + t[1] * ws[1] + t[2];
                let w01 = t[3] * ww[2] + t[7] * wn[0] + t[6];
                let w11 = t[5] * we[2] + t[7] * wn[1] + t[8];
                self.w[k * nx + i] = [ratio(w00, d), ratio(w10, d), ratio(w01, d), ratio(w11, d)];
            }
        }
    }

    /// The Galerkin operator `coarse = P^T A P` of the fine level's operator
    /// and these weights, in place: stencil (`west`, `south`, `sw`, `se`),
    /// diagonal; then `1 / A_PP`.
    pub fn galerkin(&mut self, fine: &Level, coarse: &mut Level) {
        let (nx, nz) = (fine.nx, fine.nz);
        let cs = coarse.stride();
        self.stencil.iter_mut().for_each(|v| *v = [0.0; 9]);
        let fs = fine.stride();
        let nine = !fine.sw.is_empty();
        // Offsets of the fine neighbours, in stencil order.
        let offsets: [(isize, isize); 9] = [
            (-1, -1),
            (0, -1),
            (1, -1),
            (-1, 0),
            (0, 0),
            (1, 0),
            (-1, 1),
            (0, 1),
            (1, 1),
        ];
        for k in 0..nz {
            for i in 0..nx {
                let p = fine.at(i, k);
                let t = stencil_at(fine, p);
                let wp = self.w[k * nx + i];
                let (i0, k0) = self.base(i, k);
                for (n, &(dx, dz)) in offsets.iter().enumerate() {
                    let a = if n == 4 { t[4] } else { -t[n] };
                    if a == 0.0 || (!nine && dx != 0 && dz != 0) {
                        continue;
                    }
                    let (qi, qk) = (i as isize + dx, k as isize + dz);
                    if qi < 0 || qk < 0 || qi as usize >= nx || qk as usize >= nz {
                        continue;
                    }
                    let (qi, qk) = (qi as usize, qk as usize);
                    let _ = fs;
                    let wq = self.w[qk * nx + qi];
                    let (j0, l0) = self.base(qi, qk);
                    for (m, &wpm) in wp.iter().enumerate() {
                        if wpm == 0.0 {
                            continue;
                        }
                        let (ci, ck) = (i0 + (m & 1), k0 + (m >> 1));
                        let row = &mut self.stencil[(ck + 1) * cs + ci + 1];
                        let f = wpm * a;
                        for (m2, &wqm) in wq.iter().enumerate() {
                            if wqm == 0.0 {
                                continue;
                            }
                            let (cj, cl) = (j0 + (m2 & 1), l0 + (m2 >> 1));
                            let ox = cj as isize - ci as isize;
                            let oz = cl as isize - ck as isize;
                            debug_assert!(ox.abs() <= 1 && oz.abs() <= 1);
                            row[(3 * (oz + 1) + ox + 1) as usize] += f * wqm;
                        }
                    }
                }
            }
        }
        let (cnx, cnz) = (coarse.nx, coarse.nz);
        for kc in 0..cnz {
            for ic in 0..cnx {
                let q = coarse.at(ic, kc);
                let st = &self.stencil[q];
                coarse.diag[q] = st[4];
                coarse.inv_diag[q] = 1.0 / st[4];
                coarse.west[q] = if ic > 0 { -st[3] } else { 0.0 };
                coarse.south[q] = if kc > 0 { -st[1] } else { 0.0 };
                coarse.sw[q] = if ic > 0 && kc > 0 { -st[0] } else { 0.0 };
                coarse.se[q] = if ic + 1 < cnx && kc > 0 { -st[2] } else { 0.0 };
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::Field;
    use crate::grid::{Geometry, Grid};
    use crate::operators::{harmonic_face_coefficients, DiffusionOperator, ScalarBc, SideBc};
    use crate::Boundaries;

    /// A jumpy operator: coefficient 1 or 1e3 in a checker of irregular
    /// blocks, Dirichlet on the north side only.
    fn jumpy(nx: usize, nz: usize, dirichlet: bool) -> DiffusionOperator {
        let g = Grid::uniform(Geometry::Planar, nx, nz, 1.0, 0.9, Boundaries::column()).unwrap();
        let c = Field::from_fn_cells(&g, |x, z| {
            if ((3.1 * x).floor() + (2.3 * z + 0.4 * x).floor()) as i64 % 2 == 0 {
                1.0
            } else {
                1e3
            }
        });
        let (kx, kz) = harmonic_face_coefficients(&g, &c).unwrap();
        let north = if dirichlet {
            SideBc::zero_value()
        } else {
            SideBc::zero_gradient()
        };
        let bc = ScalarBc {
            west: SideBc::zero_gradient(),
            east: SideBc::zero_gradient(),
            south: SideBc::zero_gradient(),
            north,
        };
        DiffusionOperator::assemble(&g, kx, kz, bc).unwrap()
    }

    /// Dense matrix of a level (five- or nine-point), row-major over cells.
    fn dense(level: &Level) -> Vec<Vec<f64>> {
        let (nx, nz) = (level.nx, level.nz);
        let n = nx * nz;
        let mut a = vec![vec![0.0; n]; n];
        for k in 0..nz {
            for i in 0..nx {
                let t = stencil_at(level, level.at(i, k));
                for (m, v) in t.iter().enumerate() {
                    let (dx, dz) = (m as isize % 3 - 1, m as isize / 3 - 1);
                    let (qi, qk) = (i as isize + dx, k as isize + dz);
                    if qi < 0 || qk < 0 || qi >= nx as isize || qk >= nz as isize {
                        assert_eq!(*v, 0.0, "coupling out of the grid at ({i}, {k}) {m}");
                        continue;
                    }
                    let q = qk as usize * nx + qi as usize;
                    a[k * nx + i][q] = if m == 4 { *v } else { -*v };
                }
            }
        }
        a
    }

    /// Dense `P` (fine x coarse) of the weights.
    fn dense_p(b: &BoxWeights, fine: &Level, coarse: &Level) -> Vec<Vec<f64>> {
        let (nx, nz) = (fine.nx, fine.nz);
        let mut p = vec![vec![0.0; coarse.nx * coarse.nz]; nx * nz];
        for k in 0..nz {
            for i in 0..nx {
                let (i0, k0) = b.base(i, k);
                for (m, w) in b.w[k * nx + i].iter().enumerate() {
                    let (ci, ck) = (i0 + (m & 1), k0 + (m >> 1));
                    if ci >= coarse.nx || ck >= coarse.nz {
                        assert_eq!(*w, 0.0, "weight to a missing coarse point");
                        continue;
                    }
                    p[k * nx + i][ck * coarse.nx + ci] += w;
                }
            }
        }
        p
    }

    fn coarsen(fine: &Level) -> (Level, BoxWeights) {
        let (mut c, _) = fine.coarse_structure(true).unwrap();
        let mut b = BoxWeights::new(fine, &c);
        b.galerkin(fine, &mut c);
        (c, b)
    }

    #[test]
    fn coarse_operator_is_the_galerkin_product_on_five_and_nine_point_levels() {
        // Even and odd sizes, Dirichlet or pure Neumann; two levels deep, so
        // the second product starts from a nine-point level.
        for (nx, nz, dirichlet) in [(9, 7, true), (10, 8, false), (6, 11, true)] {
            let fine = Level::finest(&jumpy(nx, nz, dirichlet)).unwrap();
            let (c1, b1) = coarsen(&fine);
            let (c2, b2) = coarsen(&c1);
            for (f, c, b) in [(&fine, &c1, &b1), (&c1, &c2, &b2)] {
                let (a, p) = (dense(f), dense_p(b, f, c));
                let ac = dense(c);
                let nc = c.nx * c.nz;
                let scale = a
                    .iter()
                    .map(|r| r.iter().fold(0.0f64, |m, v| m.max(v.abs())))
                    .fold(0.0, f64::max);
                for i in 0..nc {
                    for j in 0..nc {
                        let mut v = 0.0;
                        for (pr, ar) in p.iter().zip(&a) {
                            if pr[i] == 0.0 {
                                continue;
                            }
                            for (q, aq) in ar.iter().enumerate() {
                                v += pr[i] * aq * p[q][j];
                            }
                        }
                        assert!(
                            (v - ac[i][j]).abs() <= 1e-12 * scale,
                            "{nx}x{nz} -> {}x{}: A_c({i}, {j}) = {} vs P^T A P = {v}",
                            c.nx,
                            c.nz,
                            ac[i][j]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn interpolation_keeps_constants_where_neumann_and_follows_flux_in_1d() {
        // Pure Neumann: every fine point's weights sum to one (P 1 = 1).
        let fine = Level::finest(&jumpy(10, 9, false)).unwrap();
        let (c, b) = coarsen(&fine);
        let (_, b2) = coarsen(&c);
        for w in b.w.iter().chain(&b2.w) {
            let s: f64 = w.iter().sum();
            assert!((s - 1.0).abs() < 1e-12, "weights {w:?}");
        }
        // 1-D (one row) with jumps: a fine point between two coarse points
        // takes the value of the discrete solution of its own row with zero
        // source, u = (t_W u_W + t_E u_E) / (t_W + t_E): flux continuity.
        let g = Grid::uniform(Geometry::Planar, 9, 1, 1.0, 0.1, Boundaries::column()).unwrap();
        let cells = Field::from_fn_cells(&g, |x, _| if x > 0.4 { 1e4 } else { 1.0 });
        let (kx, kz) = harmonic_face_coefficients(&g, &cells).unwrap();
        let op = DiffusionOperator::assemble(&g, kx, kz, ScalarBc::all(SideBc::zero_gradient()))
            .unwrap();
        let fine = Level::finest(&op).unwrap();
        let (c, b) = coarsen(&fine);
        assert_eq!((c.nx, c.nz), (5, 1));
        for i in (1..9).step_by(2) {
            let p = fine.at(i, 0);
            let (tw, te) = (fine.west[p], fine.west[p + 1]);
            let w = b.w[i];
            assert!((w[0] - tw / (tw + te)).abs() < 1e-14 && (w[1] - te / (tw + te)).abs() < 1e-14);
            assert_eq!((w[2], w[3]), (0.0, 0.0));
        }
    }
}
