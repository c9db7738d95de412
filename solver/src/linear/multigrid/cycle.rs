//! Multigrid cycles over a hierarchy: the V-cycle and full multigrid (FMG).
//!
//! No allocation happens here: every level owns its iterate and right-hand
//! side, and the coarsest solver its buffer.

use super::coarsest::CoarsestSolver;
use super::hierarchy::Level;
use super::smoother::sweep;
use super::transfer::{prolong, restrict, Transfer};

/// Smoothing of a cycle.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Smoothing {
    pub pre: usize,
    pub post: usize,
    /// Post-smoothing in the reverse colour order (black, red), which makes the
    /// cycle symmetric when `pre == post`; otherwise red, black as before.
    pub symmetric: bool,
}

impl Smoothing {
    /// The colour (0 red, 1 black) whose residual the cycle leaves at zero
    /// (the one updated last), if any.
    pub fn zero_residual_colour(&self) -> Option<usize> {
        match (self.post, self.symmetric) {
            (0, _) if self.pre == 0 => None,
            (0, _) => Some(1),
            (_, false) => Some(1),
            (_, true) => Some(0),
        }
    }
}

/// One V-cycle on `levels[0]` (improves `levels[0].u` for `levels[0].f`):
/// `pre` forward red-black sweeps, coarse-grid correction with `R = P^T`,
/// `post` sweeps (backward when `symmetric`: with `pre == post` the cycle is
/// then a symmetric operator; forward otherwise, which converges about twice
/// as fast per cycle for the cell-centred transfers used here).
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
    // After a forward sweep the black residuals vanish: restrict the red ones only.
    let red_only = smoothing.pre > 0;
    restrict(fine, coarse, &transfers[0], true, red_only);
    coarse.u.iter_mut().for_each(|v| *v = 0.0);
    v_cycle(rest, &transfers[1..], coarsest, smoothing);
    prolong(&rest[0], fine, &transfers[0], true);
    for _ in 0..smoothing.post {
        sweep(fine, !smoothing.symmetric);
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
        restrict(fine, &mut rest[0], &transfers[l], false, false);
    }
    coarsest.solve(&mut levels[n - 1]);
    for l in (0..n - 1).rev() {
        let (fine, rest) = levels[l..].split_first_mut().expect("l < n");
        prolong(&rest[0], fine, &transfers[l], false);
        v_cycle(&mut levels[l..], &transfers[l..], coarsest, smoothing);
    }
}
