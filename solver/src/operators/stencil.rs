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

#[cfg(test)]
mod tests {
    use super::*;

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
