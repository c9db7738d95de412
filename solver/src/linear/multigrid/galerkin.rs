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
//! On a nine-point level the weights are computed from the stencil with
//! its wrong-sign couplings (`t_q < 0`) lumped into `d` (see
//! [`weight_stencil`]); the Galerkin product uses the level as it is.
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
    /// Per fine point (padded like the level, zero in the ghosts): the weights of the coarse points
    /// `(I0, K0)`, `(I0 + 1, K0)`, `(I0, K0 + 1)`, `(I0 + 1, K0 + 1)`, with
    /// `I0 = i / 2` (or `i`), `K0 = k / 2` (or `k`).
    /// Kept in `f64`: at high contrast a weight's small complement (1 - w
    /// ~ 1e-7 across a strongly conducting face) carries the coarse
    /// operator's energy, and `f32` weights lost it (bubbling bed 64^2 at
    /// contrast 1e6: 0.26 per PCG iteration instead of 0.09).
    pub w: Vec<[f64; 4]>,
    /// Scratch: the stored half of the coarse stencil while it is summed,
    /// per padded coarse point: offsets `(dx, dz)` at `3 (dz + 1) + dx + 1`
    /// for SW, S, SE, W and the centre (the first five of the nine).
    stencil: Vec<[f64; 5]>,
    /// Row stride of the coarse level (`coarse.nx + 2`).
    coarse_stride: usize,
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

/// [`stencil_at`] for a level known to be nine-point (`NINE`) or five-point.
#[inline(always)]
fn stencil<const NINE: bool>(level: &Level, p: usize) -> [f64; 9] {
    if NINE {
        stencil_at(level, p)
    } else {
        let (w, so, s) = (&level.west, &level.south, level.stride());
        [
            0.0,
            so[p],
            0.0,
            w[p],
            level.diag[p],
            w[p + 1],
            0.0,
            so[p + s],
            0.0,
        ]
    }
}

/// The stencil that the interpolation weights are computed from: the
/// level's own, except that on a nine-point level a wrong-sign coupling
/// (`t_q < 0`, a positive off-diagonal entry of a Galerkin operator) is
/// lumped into the diagonal, as classical AMG does. Galerkin operators of
/// stretched cells across coefficient jumps have many (about one in six
/// entries on the aspect-ratio-10 bubbling beds, down to `t_q = -1.9 d`):
/// collapsed into the flux weights they made the weights of the next level
/// meaningless, and the cycle lost its two-grid rate from the third level
/// on (0.96 per standalone cycle on a stretched 64^2 bed at contrast 1e4,
/// 0.5-0.7 per PCG iteration growing with n; lumped: 0.04-0.08, flat in n).
#[inline(always)]
fn weight_stencil<const NINE: bool>(level: &Level, p: usize) -> [f64; 9] {
    let mut t = stencil::<NINE>(level, p);
    if NINE {
        for j in [0, 1, 2, 3, 5, 6, 7, 8] {
            if t[j] < 0.0 {
                t[4] -= t[j];
                t[j] = 0.0;
            }
        }
    }
    t
}

/// `1 / den` for a positive `den`, else 0 (a weight's denominator: a point
/// that conducts nothing along the direction interpolates nothing).
#[inline(always)]
fn positive_inverse(den: f64) -> f64 {
    // (A subnormal denominator counts as zero: its inverse would overflow.)
    if den >= f64::MIN_POSITIVE {
        1.0 / den
    } else {
        0.0
    }
}

/// An interpolation weight `num / den` from `inv = 1 / den` (0 where the
/// denominator was not positive), clamped to `[0, 1]`.
#[inline(always)]
fn ratio(num: f64, inv: f64) -> f64 {
    if inv > 0.0 {
        (num * inv).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

impl BoxWeights {
    /// Weights for `fine -> coarse` (coarse sizes decide which directions
    /// are coarsened), computed from `fine`'s current values.
    pub fn new(fine: &Level, coarse: &Level) -> Self {
        let mut b = Self {
            cx: coarse.nx < fine.nx,
            cz: coarse.nz < fine.nz,
            w: vec![[0.0; 4]; fine.diag.len()],
            stencil: vec![[0.0; 5]; coarse.diag.len()],
            coarse_stride: coarse.stride(),
        };
        b.refresh(fine);
        b
    }

    /// Coarse base indices `(I0, K0)` of fine point `(i, k)`.
    #[cfg(test)]
    pub fn base(&self, i: usize, k: usize) -> (usize, usize) {
        (
            if self.cx { i / 2 } else { i },
            if self.cz { k / 2 } else { k },
        )
    }

    /// Recomputes the interpolation weights from `fine`'s values, in place,
    /// in one pass over the rows: an odd (edge) row needs the weights of the
    /// even rows on both sides, so row `k + 1` is done before row `k`.
    pub fn refresh(&mut self, fine: &Level) {
        let nine = fine.is_nine_point();
        let row = |b: &mut Self, k: usize| {
            if nine {
                b.refresh_row::<true>(fine, k);
            } else {
                b.refresh_row::<false>(fine, k);
            }
        };
        if !self.cz {
            (0..fine.nz).for_each(|k| row(self, k));
            return;
        }
        row(self, 0);
        for k in (1..fine.nz).step_by(2) {
            if k + 1 < fine.nz {
                row(self, k + 1);
            }
            row(self, k);
        }
    }

    /// The weights of fine row `k` (see the module doc): coarse points and
    /// x-edge points on a coarse row; z-edge points, then the interior
    /// points (from their own row and the edge points around them) on an
    /// edge row, whose neighbouring rows must be done.
    fn refresh_row<const NINE: bool>(&mut self, fine: &Level, k: usize) {
        let nx = fine.nx;
        let q0 = fine.at(0, k);
        let s = fine.stride();
        let odd_x = |i: usize| self.cx && i % 2 == 1;
        let w = &mut self.w;
        if !(self.cz && k % 2 == 1) {
            for i in 0..nx {
                let p = q0 + i;
                w[p] = if odd_x(i) {
                    let t = weight_stencil::<NINE>(fine, p);
                    let inv = positive_inverse(t[4] - t[1] - t[7]);
                    [
                        ratio(t[0] + t[3] + t[6], inv),
                        ratio(t[2] + t[5] + t[8], inv),
                        0.0,
                        0.0,
                    ]
                } else {
                    [1.0, 0.0, 0.0, 0.0]
                };
            }
            return;
        }
        for i in (0..nx).filter(|i| !odd_x(*i)) {
            let p = q0 + i;
            let t = weight_stencil::<NINE>(fine, p);
            let inv = positive_inverse(t[4] - t[3] - t[5]);
            w[p] = [
                ratio(t[0] + t[1] + t[2], inv),
                0.0,
                ratio(t[6] + t[7] + t[8], inv),
                0.0,
            ];
        }
        if !self.cx {
            return;
        }
        for i in (1..nx).step_by(2) {
            let p = q0 + i;
            let t = weight_stencil::<NINE>(fine, p);
            let inv = positive_inverse(t[4]);
            // Neighbours beyond the grid are ghosts with zero weights.
            let at = |q: usize| w[q];
            let (ww, we) = (at(p - 1), at(p + 1));
            let (ws, wn) = (at(p - s), at(p + s));
            // W (i-1, k) interpolates from (I0, K0) [0] and (I0, K0+1) [2];
            // E (i+1, k) from (I0+1, K0) [0] and (I0+1, K0+1) [2];
            // S (i, k-1) from (I0, K0) [0] and (I0+1, K0) [1];
            // N (i, k+1) from (I0, K0+1) [0] and (I0+1, K0+1) [1].
            let w00 = t[3] * ww[0] + t[1] * ws[0] + t[0];
            let w10 = t[5] * we[0] + t[1] * ws[1] + t[2];
            let w01 = t[3] * ww[2] + t[7] * wn[0] + t[6];
            let w11 = t[5] * we[2] + t[7] * wn[1] + t[8];
            w[p] = [
                ratio(w00, inv),
                ratio(w10, inv),
                ratio(w01, inv),
                ratio(w11, inv),
            ];
        }
    }

    /// The Galerkin operator `coarse = P^T A P` of the fine level's operator
    /// and these weights, in place: stencil (`west`, `south`, `sw`, `se`),
    /// diagonal; then `1 / A_PP`.
    ///
    /// Fine point by fine point: the row `(A P)(p, .)` is gathered into a
    /// 4 x 4 block of coarse points around `p`'s base point (the neighbours'
    /// weights, with fixed offsets), then `P(p, I) (A P)(p, J)` is added to
    /// the coarse stencil of each parent `I` of `p`, over the 3 x 3 `J`
    /// around `I` (a product with `|J - I| > 1` vanishes: `P(p, I) != 0`
    /// puts `p` within one fine point of `I`, `(A P)(p, J) != 0` within two
    /// of `J`).
    pub fn galerkin(&mut self, fine: &Level, coarse: &mut Level) {
        self.stencil.iter_mut().for_each(|v| *v = [0.0; 5]);
        // The parity of a point along each direction fixes where its
        // neighbours' coarse points lie: one instance per combination,
        // chosen per row.
        let nine = fine.is_nine_point();
        for k in 0..fine.nz {
            let mz = match (self.cz, k % 2) {
                (false, _) => KEEP,
                (true, 0) => EVEN,
                _ => ODD,
            };
            macro_rules! row {
                ($($z:literal),*) => {
                    match (mz, nine) {
                        $(
                            ($z, false) => galerkin_row::<$z, false>(self, fine, k),
                            ($z, true) => galerkin_row::<$z, true>(self, fine, k),
                        )*
                        _ => unreachable!(),
                    }
                };
            }
            row!(0, 1, 2);
        }
        let stencil = &self.stencil;
        let (cnx, cnz) = (coarse.nx, coarse.nz);
        for kc in 0..cnz {
            for ic in 0..cnx {
                let q = coarse.at(ic, kc);
                let st = &stencil[q];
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

/// A direction that is not coarsened: every point is a coarse point.
const KEEP: u8 = 0;
/// A coarsened direction, even index: a coarse point (`I = i / 2`).
const EVEN: u8 = 1;
/// A coarsened direction, odd index: between coarse points `i / 2` and `i / 2 + 1`.
const ODD: u8 = 2;

/// Position of the base coarse point of the neighbour at `d` (-1, 0, 1)
/// relative to this point's base coarse point, plus one, for the mode of
/// this point along one direction.
#[inline(always)]
const fn neighbour_base(mode: u8, d: isize) -> usize {
    match mode {
        KEEP => (d + 1) as usize,
        EVEN => {
            if d < 0 {
                0
            } else {
                1
            }
        }
        _ => {
            if d > 0 {
                2
            } else {
                1
            }
        }
    }
}

/// [`galerkin_point`] over fine row `k` (mode `MZ` along z).
#[inline(always)]
fn galerkin_row<const MZ: u8, const NINE: bool>(b: &mut BoxWeights, fine: &Level, k: usize) {
    let nx = fine.nx;
    if !b.cx {
        for i in 0..nx {
            galerkin_point::<KEEP, MZ, NINE>(b, fine, i, k);
        }
        return;
    }
    for i in (0..nx).step_by(2) {
        galerkin_point::<EVEN, MZ, NINE>(b, fine, i, k);
        if i + 1 < nx {
            galerkin_point::<ODD, MZ, NINE>(b, fine, i + 1, k);
        }
    }
}

/// Range `lo..=hi` of the local `(A P)` indices (see [`galerkin_point`])
/// that can be nonzero along a direction of mode `m`: the neighbours of an
/// odd point interpolate from its two coarse points only.
const fn local_range(m: u8) -> (usize, usize) {
    if m == ODD {
        (1, 2)
    } else {
        (0, 2)
    }
}

/// Adds the Galerkin contributions `P(p, I) A(p, q) P(q, J)` of fine point
/// `p = (i, k)` (modes `MX`, `MZ`; nine-point fine stencil if `NINE`) to the
/// coarse stencil scratch (see [`BoxWeights::galerkin`]).
#[inline(always)]
fn galerkin_point<const MX: u8, const MZ: u8, const NINE: bool>(
    b: &mut BoxWeights,
    fine: &Level,
    i: usize,
    k: usize,
) {
    let fs = fine.stride();
    let p = fine.at(i, k);
    let t = stencil::<NINE>(fine, p);
    let w = &b.w;
    // (A P)(p, J) at local[J_z - K0 + 1][J_x - I0 + 1].
    let mut local = [[0.0f64; 4]; 4];
    // Mode of the neighbour at offset d along a direction of mode `m`: its
    // parity flips with an odd offset. Its weights beyond [0] are nonzero
    // only along directions where it lies between two coarse points (known
    // here at compile time, so the zero products are not formed).
    const fn flip(m: u8, d: isize) -> u8 {
        if d == 0 || m == KEEP {
            m
        } else if m == EVEN {
            ODD
        } else {
            EVEN
        }
    }
    let mut add = |dx: isize, dz: isize, a: f64| {
        let q = (p as isize + dz * fs as isize + dx) as usize;
        let (bx, bz) = (neighbour_base(MX, dx), neighbour_base(MZ, dz));
        let (ox, oz) = (flip(MX, dx) == ODD, flip(MZ, dz) == ODD);
        let wq = w[q];
        local[bz][bx] += a * wq[0];
        if ox {
            local[bz][bx + 1] += a * wq[1];
        }
        if oz {
            local[bz + 1][bx] += a * wq[2];
        }
        if ox && oz {
            local[bz + 1][bx + 1] += a * wq[3];
        }
    };
    add(0, 0, t[4]);
    add(-1, 0, -t[3]);
    add(1, 0, -t[5]);
    add(0, -1, -t[1]);
    add(0, 1, -t[7]);
    if NINE {
        add(-1, -1, -t[0]);
        add(1, -1, -t[2]);
        add(-1, 1, -t[6]);
        add(1, 1, -t[8]);
    }
    let wp = w[p];
    let i0 = if MX == KEEP { i } else { i / 2 };
    let k0 = if MZ == KEEP { k } else { k / 2 };
    let cs = fine_to_coarse_stride(b);
    let na = if MX == ODD { 2 } else { 1 };
    let nb = if MZ == ODD { 2 } else { 1 };
    // Only the local entries that can be nonzero (parent `a` reads
    // local[a + o] for offsets o in 0..3), and only the stencil entries the
    // coarse level stores: the centre, W, SW, S and SE (the others are those
    // of the neighbours, by symmetry).
    let (lx, hx) = local_range(MX);
    let (lz, hz) = local_range(MZ);
    for bb in 0..nb {
        for a in 0..na {
            let wm = wp[a + 2 * bb];
            let dest = &mut b.stencil[(k0 + bb + 1) * cs + i0 + a + 1];
            for oz in lz.saturating_sub(bb)..=(hz - bb).min(1) {
                let last = if oz == 1 { 1 } else { 2 };
                for ox in lx.saturating_sub(a)..=(hx - a).min(last) {
                    dest[3 * oz + ox] += wm * local[bb + oz][a + ox];
                }
            }
        }
    }
}

/// Row stride of the coarse level the scratch stencil is laid out for.
#[inline(always)]
fn fine_to_coarse_stride(b: &BoxWeights) -> usize {
    b.coarse_stride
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
                for (m, w) in b.w[fine.at(i, k)].iter().enumerate() {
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
            if s == 0.0 {
                continue; // ghost
            }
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
            let w = b.w[fine.at(i, 0)];
            assert!((w[0] - tw / (tw + te)).abs() < 1e-14 && (w[1] - te / (tw + te)).abs() < 1e-14);
            assert_eq!((w[2], w[3]), (0.0, 0.0));
        }
    }
}
