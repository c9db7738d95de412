//! The neighbour sum of a five-point cell system, one kernel for every
//! system on the grid (the diffusion operator, the sparse-LU system and the
//! two-fluid model's cell systems), row-major with p = k nx + i.

/// The four neighbour coefficient arrays of a five-point system, one value
/// per cell.
#[derive(Clone, Copy)]
pub struct Neighbours<'a> {
    pub west: &'a [f64],
    pub east: &'a [f64],
    pub south: &'a [f64],
    pub north: &'a [f64],
}

impl<'a> Neighbours<'a> {
    /// The coefficient arrays in the order west, east, south, north.
    pub fn new(west: &'a [f64], east: &'a [f64], south: &'a [f64], north: &'a [f64]) -> Self {
        Self {
            west,
            east,
            south,
            north,
        }
    }
}

/// `start + sign sum_nb a_nb x_nb` over the neighbours of cell (i, k) that
/// lie inside the `nx` x `nz` block (a neighbour outside is skipped, whatever
/// its coefficient), added one at a time in the order west, east, south,
/// north. `sign` is 1 or -1, so `start - a x` comes out to the last bit as
/// written by hand (negation is exact). The tests are on the indices, which
/// the branch predictor follows (one pattern per row).
#[inline(always)]
pub fn neighbour_sum(
    nb: Neighbours,
    x: &[f64],
    (i, k): (usize, usize),
    (nx, nz): (usize, usize),
    start: f64,
    sign: f64,
) -> f64 {
    // One check that the whole block lies inside every array; inlined into a
    // sweep over the block, it is loop-invariant and leaves the loop, so the
    // per-neighbour indexing below needs no bounds checks.
    let n = nx.checked_mul(nz).expect("block size overflows");
    assert!(
        i < nx
            && k < nz
            && x.len() >= n
            && nb.west.len() >= n
            && nb.east.len() >= n
            && nb.south.len() >= n
            && nb.north.len() >= n,
        "cell ({i}, {k}) or the arrays outside the {nx} x {nz} block"
    );
    let p = k * nx + i;
    let mut v = start;
    // SAFETY: p < nx nz <= every array's length (asserted above), and each
    // neighbour is read only when it lies inside the block: p - 1 for i > 0,
    // p + 1 for i + 1 < nx, p - nx for k > 0, p + nx < nx nz for k + 1 < nz.
    unsafe {
        if i > 0 {
            v += sign * (nb.west.get_unchecked(p) * x.get_unchecked(p - 1));
        }
        if i + 1 < nx {
            v += sign * (nb.east.get_unchecked(p) * x.get_unchecked(p + 1));
        }
        if k > 0 {
            v += sign * (nb.south.get_unchecked(p) * x.get_unchecked(p - nx));
        }
        if k + 1 < nz {
            v += sign * (nb.north.get_unchecked(p) * x.get_unchecked(p + nx));
        }
    }
    v
}

/// `y = diag x - sum_nb a_nb x_nb` over the whole `nx` x `nz` block: the
/// product of a five-point system (diagonal `diag`, neighbour coefficients
/// `nb`, a neighbour outside the block skipped) with `x`, to the last bit
/// what [`neighbour_sum`] gives cell by cell with `start = diag[p] x[p]` and
/// `sign = -1` (the same products, subtracted in the same order west, east,
/// south, north), but row by row, so that the interior of a row has no
/// branch and vectorises.
pub fn apply_block(
    nb: Neighbours,
    diag: &[f64],
    x: &[f64],
    y: &mut [f64],
    (nx, nz): (usize, usize),
) {
    let n = nx.checked_mul(nz).expect("block size overflows");
    assert!(
        x.len() >= n
            && y.len() >= n
            && diag.len() >= n
            && nb.west.len() >= n
            && nb.east.len() >= n
            && nb.south.len() >= n
            && nb.north.len() >= n,
        "the arrays are smaller than the {nx} x {nz} block"
    );
    // Compiled for AVX2 where the CPU has it (the same bits: crate::simd).
    apply_rows_dispatched(nb, diag, x, y, (nx, nz));
}

crate::simd::avx2_variant!(fn apply_rows_dispatched = apply_rows(
    nb: Neighbours,
    diag: &[f64],
    x: &[f64],
    y: &mut [f64],
    dims: (usize, usize),
));

/// The rows of [`apply_block`] (the arrays' sizes checked there).
#[inline(always)]
fn apply_rows(nb: Neighbours, diag: &[f64], x: &[f64], y: &mut [f64], (nx, nz): (usize, usize)) {
    for k in 0..nz {
        let row = k * nx..(k + 1) * nx;
        let cells = RowCells {
            diag: &diag[row.clone()],
            west: &nb.west[row.clone()],
            east: &nb.east[row.clone()],
            south: &nb.south[row.clone()],
            north: &nb.north[row.clone()],
            x: &x[row.clone()],
            // A row without a south (north) neighbour row reads its own
            // x there, never used: the const flag below leaves the term out.
            x_south: if k > 0 {
                &x[row.start - nx..row.end - nx]
            } else {
                &x[row.clone()]
            },
            x_north: if k + 1 < nz {
                &x[row.start + nx..row.end + nx]
            } else {
                &x[row.clone()]
            },
        };
        let y_row = &mut y[row];
        match (k > 0, k + 1 < nz) {
            (true, true) => apply_row::<true, true>(&cells, y_row),
            (true, false) => apply_row::<true, false>(&cells, y_row),
            (false, true) => apply_row::<false, true>(&cells, y_row),
            (false, false) => apply_row::<false, false>(&cells, y_row),
        }
    }
}

/// One row's slices for [`apply_row`] (all of the row's length).
struct RowCells<'a> {
    diag: &'a [f64],
    west: &'a [f64],
    east: &'a [f64],
    south: &'a [f64],
    north: &'a [f64],
    x: &'a [f64],
    x_south: &'a [f64],
    x_north: &'a [f64],
}

/// `y = diag x - west x_w - east x_e [- south x_s] [- north x_n]` along one
/// row (`SOUTH`, `NORTH`: whether the row below / above is in the block); the
/// first cell has no west and the last no east neighbour.
#[inline(always)]
fn apply_row<const SOUTH: bool, const NORTH: bool>(c: &RowCells, y: &mut [f64]) {
    let nx = y.len();
    let (d, w, e, s, n) = (c.diag, c.west, c.east, c.south, c.north);
    let (x, xs, xn) = (c.x, c.x_south, c.x_north);
    assert!(
        [d, w, e, s, n, x, xs, xn].iter().all(|v| v.len() == nx),
        "row slices of unequal length"
    );
    let vertical = |i: usize, mut v: f64| {
        if SOUTH {
            v -= s[i] * xs[i];
        }
        if NORTH {
            v -= n[i] * xn[i];
        }
        v
    };
    if nx == 1 {
        y[0] = vertical(0, d[0] * x[0]);
        return;
    }
    y[0] = vertical(0, d[0] * x[0] - e[0] * x[1]);
    for i in 1..nx - 1 {
        y[i] = vertical(i, d[i] * x[i] - w[i] * x[i - 1] - e[i] * x[i + 1]);
    }
    let l = nx - 1;
    y[l] = vertical(l, d[l] * x[l] - w[l] * x[l - 1]);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn apply_block_is_neighbour_sum_to_the_bit() {
        // Every block shape with a single row or column, and larger ones;
        // irrational-ish values so that any change of order shows in the bits.
        for (nx, nz) in [(1, 1), (1, 4), (4, 1), (2, 2), (3, 5), (7, 6), (9, 2)] {
            let n = nx * nz;
            let val = |seed: f64| -> Vec<f64> {
                (0..n)
                    .map(|p| ((p as f64 + 1.0) * seed).sin() + 1.5)
                    .collect()
            };
            let (d, w, e, s, no, x) = (
                val(0.37),
                val(1.13),
                val(2.71),
                val(0.59),
                val(1.61),
                val(3.3),
            );
            let nb = Neighbours::new(&w, &e, &s, &no);
            let mut y = vec![f64::NAN; n];
            apply_block(nb, &d, &x, &mut y, (nx, nz));
            for k in 0..nz {
                for i in 0..nx {
                    let p = k * nx + i;
                    let by_cell = neighbour_sum(nb, &x, (i, k), (nx, nz), d[p] * x[p], -1.0);
                    assert_eq!(
                        y[p].to_bits(),
                        by_cell.to_bits(),
                        "cell ({i}, {k}) of {nx} x {nz}"
                    );
                }
            }
        }
    }

    #[test]
    fn sums_only_the_neighbours_inside_the_block() {
        // 3 x 2 block, coefficients 1 (west), 10 (east), 100 (south), 1000 (north).
        let (nx, nz) = (3, 2);
        let (w, e, s, n) = (vec![1.0; 6], vec![10.0; 6], vec![100.0; 6], vec![1000.0; 6]);
        let nb = Neighbours {
            west: &w,
            east: &e,
            south: &s,
            north: &n,
        };
        let x = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        // Corner (0, 0): east x1 = 2, north x3 = 4.
        assert_eq!(
            neighbour_sum(nb, &x, (0, 0), (nx, nz), 0.5, 1.0),
            0.5 + 20.0 + 4000.0
        );
        // Middle of the top row (1, 1): west x3, east x5, south x1.
        assert_eq!(
            neighbour_sum(nb, &x, (1, 1), (nx, nz), 0.0, -1.0),
            -(4.0 + 60.0 + 200.0)
        );
        // The same with the block cut to one row: no north neighbour.
        assert_eq!(neighbour_sum(nb, &x, (0, 0), (nx, 1), 0.0, 1.0), 20.0);
    }

    #[test]
    fn a_negative_sign_is_the_hand_written_difference_to_the_bit() {
        let (a, b, c) = (0.1_f64, 0.7_f64, 1.3_f64);
        let z = [0.0; 2];
        let nb = Neighbours {
            west: &z,
            east: &[b, 0.0],
            south: &z,
            north: &z,
        };
        let x = [0.0, c];
        let by_hand = a - b * c;
        assert_eq!(
            neighbour_sum(nb, &x, (0, 0), (2, 1), a, -1.0).to_bits(),
            by_hand.to_bits()
        );
    }
}
