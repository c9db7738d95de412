//! Multigrid cycles over a hierarchy: the V-cycle and full multigrid (FMG).
//!
//! No allocation happens here: every level owns its iterate and right-hand
//! side, and the coarsest solver its buffer.

use super::coarsest::CoarsestSolver;
use super::hierarchy::Level;
use super::smoother::sweep;
use super::transfer::{prolong, restrict, Transfer};

/// Smoothing counts of a cycle.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Smoothing {
    pub pre: usize,
    pub post: usize,
}

/// One V-cycle on `levels[0]` (improves `levels[0].u` for `levels[0].f`):
/// `pre` forward red-black sweeps, coarse-grid correction with `R = P^T`,
/// `post` backward sweeps. With `pre == post` the cycle is a symmetric operator.
pub(crate) fn v_cycle(
    levels: &mut [Level],
    transfers: &[Transfer],
    coarsest: &mut CoarsestSolver,
    smoothing: Smoothing,
) {
    let Some((fine, rest)) = levels.split_first_mut() else {
        return;
    };
    if rest.is_empty() {
        coarsest.solve(fine);
        return;
    }
    for _ in 0..smoothing.pre {
        sweep(fine, true);
    }
    let coarse = &mut rest[0];
    restrict(fine, coarse, &transfers[0], true);
    coarse.u.iter_mut().for_each(|v| *v = 0.0);
    v_cycle(rest, &transfers[1..], coarsest, smoothing);
    prolong(&rest[0], fine, &transfers[0], true);
    for _ in 0..smoothing.post {
        sweep(fine, false);
    }
}

/// Full multigrid for `levels[0].f`, overwriting `levels[0].u`: the
/// right-hand side is restricted to every level, solved exactly on the
/// coarsest, and each finer level starts from the interpolated coarser
/// solution and takes one V-cycle. The result is within a small factor of the
/// discretisation error at the cost of about one and a half V-cycles.
pub(crate) fn full_multigrid(
    levels: &mut [Level],
    transfers: &[Transfer],
    coarsest: &mut CoarsestSolver,
    smoothing: Smoothing,
) {
    let n = levels.len();
    for l in 0..n - 1 {
        let (fine, rest) = levels[l..].split_first_mut().expect("l < n");
        restrict(fine, &mut rest[0], &transfers[l], false);
    }
    coarsest.solve(&mut levels[n - 1]);
    for l in (0..n - 1).rev() {
        let (fine, rest) = levels[l..].split_first_mut().expect("l < n");
        prolong(&rest[0], fine, &transfers[l], false);
        v_cycle(&mut levels[l..], &transfers[l..], coarsest, smoothing);
    }
}
