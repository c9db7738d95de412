//! Grid transfers between a level and the next coarser one.
//!
//! Prolongation `P` is (bi)linear interpolation in the cell-centre
//! coordinates (so it is exact for linear functions on stretched grids too),
//! built as a tensor product of 1-D interpolations. Beyond the outermost coarse
//! centre a fine centre is extrapolated towards zero at a Dirichlet wall (the
//! correction vanishes there) and held constant at a Neumann side or an axis.
//!
//! Restriction is `R = P^T`: each fine residual is distributed to the coarse
//! cells with the interpolation weights. Away from Dirichlet walls the weights
//! of a fine cell sum to one, so `R` conserves the integrated residual (the
//! finite-volume right-hand side is an integral over cells, hence a sum, not a
//! mean), and with `R = P^T` the V-cycle is symmetric.
//!
//! Interpolation of order two and residual restriction of order one add up to
//! more than the operator's order two, the condition for a
//! mesh-independent cell-centred multigrid convergence factor.

use super::hierarchy::{Level, SideKind};
use super::smoother::residual_at;

/// Linear interpolation of one fine index from (up to) two coarse indices.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Interp {
    pub i0: usize,
    pub i1: usize,
    pub w0: f64,
    pub w1: f64,
}

/// Interpolation tables between a fine level and the next coarser one.
#[derive(Debug, Clone)]
pub(crate) struct Transfer {
    /// Per fine column.
    pub x: Vec<Interp>,
    /// Per fine row.
    pub z: Vec<Interp>,
    /// One coarse row of scratch space for the two-pass transfers.
    pub row: Vec<f64>,
}

impl Transfer {
    /// Tables for `fine -> coarse`; `kinds` are the side kinds (west, east, south, north).
    pub fn new(fine: &Level, coarse: &Level, kinds: &[SideKind; 4]) -> Self {
        Self {
            x: interp_1d(&fine.x_faces, &coarse.x_faces, kinds[0], kinds[1]),
            z: interp_1d(&fine.z_faces, &coarse.z_faces, kinds[2], kinds[3]),
            row: vec![0.0; coarse.nx],
        }
    }
}

fn centres(faces: &[f64]) -> Vec<f64> {
    faces.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect()
}

fn interp_1d(fine: &[f64], coarse: &[f64], lo: SideKind, hi: SideKind) -> Vec<Interp> {
    let xf = centres(fine);
    let xc = centres(coarse);
    let nf = xf.len();
    let nc = xc.len();
    let coarsened = nc < nf;
    let (start, end) = (fine[0], fine[nf]);
    (0..nf)
        .map(|i| {
            let ic = if coarsened { i / 2 } else { i };
            let (x, c) = (xf[i], xc[ic]);
            let tol = 1e-12 * (end - start);
            let single = |w0: f64| Interp {
                i0: ic,
                i1: ic,
                w0,
                w1: 0.0,
            };
            if (x - c).abs() <= tol {
                single(1.0)
            } else if x > c {
                if ic + 1 < nc {
                    let w1 = (x - c) / (xc[ic + 1] - c);
                    Interp {
                        i0: ic,
                        i1: ic + 1,
                        w0: 1.0 - w1,
                        w1,
                    }
                } else if hi == SideKind::Dirichlet {
                    single((end - x) / (end - c))
                } else {
                    single(1.0)
                }
            } else if ic > 0 {
                let w1 = (c - x) / (c - xc[ic - 1]);
                Interp {
                    i0: ic,
                    i1: ic - 1,
                    w0: 1.0 - w1,
                    w1,
                }
            } else if lo == SideKind::Dirichlet {
                single((x - start) / (c - start))
            } else {
                single(1.0)
            }
        })
        .collect()
}

/// `coarse.f = R (fine.f - A fine.u)` when `residual`, else `coarse.f = R fine.f`.
/// With `red_only` only the red cells (`i + k` even) contribute: right after a
/// forward red-black sweep the black residuals are zero (to rounding).
pub(crate) fn restrict(
    fine: &Level,
    coarse: &mut Level,
    t: &mut Transfer,
    residual: bool,
    red_only: bool,
) {
    coarse.f.iter_mut().for_each(|v| *v = 0.0);
    for k in 0..fine.nz {
        restrict_row(fine, coarse, t, k, residual, red_only);
    }
}

/// Adds the contribution of fine row `k` to `coarse.f` (see [`restrict`]).
///
/// Two 1-D passes (along x into the transfer's row buffer, then along z onto
/// the one or two coarse rows), half the scattered updates of the 2-D form.
/// Needs the final values of `fine.u` on rows `k - 1 ..= k + 1`.
pub(crate) fn restrict_row(
    fine: &Level,
    coarse: &mut Level,
    t: &mut Transfer,
    k: usize,
    residual: bool,
    red_only: bool,
) {
    let cs = coarse.stride();
    let cnx = coarse.nx;
    let step = if red_only { 2 } else { 1 };
    let Transfer { x: tx, z: tz, row } = t;
    let row = &mut row[..cnx];
    row.iter_mut().for_each(|v| *v = 0.0);
    let base = fine.at(0, k);
    let first = if red_only { k & 1 } else { 0 };
    for i in (first..fine.nx).step_by(step) {
        let x = tx[i];
        let p = base + i;
        let r = if residual {
            residual_at(fine, p)
        } else {
            fine.f[p]
        };
        row[x.i0] += x.w0 * r;
        row[x.i1] += x.w1 * r;
    }
    let z = tz[k];
    let (r0, r1) = ((z.i0 + 1) * cs + 1, (z.i1 + 1) * cs + 1);
    for (c, v) in coarse.f[r0..r0 + cnx].iter_mut().zip(row.iter()) {
        *c += z.w0 * v;
    }
    if z.w1 != 0.0 {
        for (c, v) in coarse.f[r1..r1 + cnx].iter_mut().zip(row.iter()) {
            *c += z.w1 * v;
        }
    }
}

/// `fine.u += P coarse.u` when `add`, else `fine.u = P coarse.u`.
pub(crate) fn prolong(coarse: &Level, fine: &mut Level, t: &mut Transfer, add: bool) {
    for k in 0..fine.nz {
        prolong_row(coarse, fine, t, k, add);
    }
}

/// Row `k` of [`prolong`]: z first, into the row buffer, then x.
pub(crate) fn prolong_row(coarse: &Level, fine: &mut Level, t: &mut Transfer, k: usize, add: bool) {
    let cs = coarse.stride();
    let cnx = coarse.nx;
    let uc = &coarse.u;
    let Transfer { x: tx, z: tz, row } = t;
    let row = &mut row[..cnx];
    let z = tz[k];
    let (r0, r1) = ((z.i0 + 1) * cs + 1, (z.i1 + 1) * cs + 1);
    for ((v, a), b) in row.iter_mut().zip(&uc[r0..r0 + cnx]).zip(&uc[r1..r1 + cnx]) {
        *v = z.w0 * a + z.w1 * b;
    }
    let base = fine.at(0, k);
    let u = &mut fine.u[base..base + fine.nx];
    if add {
        for (ui, x) in u.iter_mut().zip(tx.iter()) {
            *ui += x.w0 * row[x.i0] + x.w1 * row[x.i1];
        }
    } else {
        for (ui, x) in u.iter_mut().zip(tx.iter()) {
            *ui = x.w0 * row[x.i0] + x.w1 * row[x.i1];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_is_exact_for_linear_functions_inside() {
        // Stretched fine faces, odd count: interior fine centres interpolate a
        // linear function exactly from the coarse centres.
        let fine: Vec<f64> = (0..=9).map(|j| (j as f64 / 9.0).powf(1.3)).collect();
        let coarse: Vec<f64> = vec![fine[0], fine[2], fine[4], fine[6], fine[8], fine[9]];
        let t = interp_1d(&fine, &coarse, SideKind::Neumann, SideKind::Neumann);
        let xc = centres(&coarse);
        let xf = centres(&fine);
        let lin = |x: f64| 2.0 - 3.0 * x;
        for (i, w) in t.iter().enumerate() {
            assert!((w.w0 + w.w1 - 1.0).abs() < 1e-14);
            let inside = xf[i] >= xc[0] && xf[i] <= xc[xc.len() - 1];
            if inside {
                let v = w.w0 * lin(xc[w.i0]) + w.w1 * lin(xc[w.i1]);
                assert!((v - lin(xf[i])).abs() < 1e-13, "fine {i}");
            }
        }
        // Dirichlet: the first fine centre is extrapolated towards zero at the wall.
        let d = interp_1d(&fine, &coarse, SideKind::Dirichlet, SideKind::Dirichlet);
        let expect = (xf[0] - fine[0]) / (xc[0] - fine[0]);
        assert!((d[0].w0 - expect).abs() < 1e-14 && d[0].w1 == 0.0);
    }
}
