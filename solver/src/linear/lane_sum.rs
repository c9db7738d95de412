//! Sums in independent lanes, for the reductions of the iterative solvers
//! (dot products, residual norms).
//!
//! A sequential `iter().sum()` is one chain of additions, each waiting for
//! the one before (about four cycles apiece), so a dot product of a few
//! thousand entries costs as much as a smoothing sweep of the same cells.
//! Here term `i` goes to lane `i mod LANES` and the lanes are added pairwise
//! at the end: the chains are independent, the CPU overlaps them and the
//! compiler may vectorise them. The order is fixed, so results stay
//! deterministic (the same on every run and machine), but they round
//! differently from the sequential sum.

/// Number of independent partial sums.
pub const LANES: usize = 8;

/// Sum of `term(i)` for `i` in `0..n`, in [`LANES`] lanes.
///
/// `term` is called once per index, in increasing order, so it may update
/// vectors as it goes (the fused update-and-norm loops of CG).
#[inline(always)]
pub fn lane_sum(n: usize, mut term: impl FnMut(usize) -> f64) -> f64 {
    let [s] = lane_sums(n, |i| [term(i)]);
    s
}

/// `K` sums of `term(i)[k]` at once (one pass for several reductions).
#[inline(always)]
pub fn lane_sums<const K: usize>(n: usize, mut term: impl FnMut(usize) -> [f64; K]) -> [f64; K] {
    // acc[lane][k]: the partial sum of the terms i = lane mod LANES.
    let mut acc = [[0.0f64; K]; LANES];
    let mut add = |sums: &mut [f64; K], i: usize| {
        for (s, v) in sums.iter_mut().zip(term(i)) {
            *s += v;
        }
    };
    let full = n - n % LANES;
    for start in (0..full).step_by(LANES) {
        for (lane, sums) in acc.iter_mut().enumerate() {
            add(sums, start + lane);
        }
    }
    for (sums, i) in acc.iter_mut().zip(full..n) {
        add(sums, i);
    }
    std::array::from_fn(|k| pairwise(std::array::from_fn(|lane| acc[lane][k])))
}

/// ((l0 + l1) + (l2 + l3)) + ((l4 + l5) + (l6 + l7)).
#[inline]
fn pairwise(l: [f64; LANES]) -> f64 {
    ((l[0] + l[1]) + (l[2] + l[3])) + ((l[4] + l[5]) + (l[6] + l[7]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sums_every_term_once_in_its_lane_order() {
        for n in [0, 1, 7, 8, 9, 16, 23, 1000] {
            // Integers are summed exactly in any order.
            let s = lane_sum(n, |i| (i + 1) as f64);
            assert_eq!(s, (n * (n + 1) / 2) as f64, "n = {n}");
            let mut seen = vec![0; n];
            let [a, b] = lane_sums(n, |i| {
                seen[i] += 1;
                [1.0, i as f64]
            });
            assert!(seen.iter().all(|&c| c == 1), "n = {n}: each index once");
            assert_eq!((a, b), (n as f64, (n * n.saturating_sub(1) / 2) as f64));
        }
    }

    #[test]
    fn agrees_with_the_sequential_sum_to_rounding() {
        let v: Vec<f64> = (0..6680)
            .map(|i| ((i * 7919) % 1000) as f64 * 1e-3 - 0.4)
            .collect();
        let seq: f64 = v.iter().map(|x| x * x).sum();
        let lanes = lane_sum(v.len(), |i| v[i] * v[i]);
        assert!((lanes - seq).abs() <= 1e-13 * seq, "{lanes} vs {seq}");
    }
}
