//! Multigrid cycles over a hierarchy: the V-cycle and full multigrid (FMG).
//!
//! No allocation happens here: every level owns its iterate and right-hand
//! side, and the coarsest solver its buffer.

use super::coarsest::CoarsestSolver;
use super::hierarchy::Level;
use super::smoother::{
    colour_sweep, line_sweep, residual_at9, residual_norm_sq, residual_row_sq, sweep, sweep_step,
    sweep_steps,
};
use super::transfer::{Prolonged, Restricted, Transfer};

/// Smoothing of a cycle.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Smoothing {
    pub pre: usize,
    pub post: usize,
    /// Post-smoothing in the reverse colour order (black, red), which makes the
    /// cycle symmetric when `pre == post`; otherwise red, black as before.
    pub symmetric: bool,
    /// Coarse-grid visits per level: 1 for a V-cycle, 2 for a W-cycle (the
    /// coarse correction is then two cycles of the coarser problem).
    pub gamma: usize,
    /// Scale every coarse-grid correction that comes from an inexact coarse
    /// solve by the energy-minimising step (Galerkin hierarchies only).
    pub scaled: bool,
    /// The hierarchy is a Galerkin one (see [`visits`]).
    pub galerkin: bool,
}

impl Smoothing {
    /// The colour (0 red, 1 black) whose residual the cycle leaves at zero
    /// on the finest level `fine` (the one updated last), if any.
    pub fn zero_residual_colour(&self, fine: &Level) -> Option<usize> {
        if fine.lines {
            return None;
        }
        // Without post-smoothing the coarse-grid correction comes last and
        // leaves no colour at zero residual (this said black, which made
        // V(nu, 0) solves report too small a residual and stop early).
        match (self.post, self.symmetric) {
            (0, _) => None,
            (_, false) => Some(1),
            // Red last: zero only if not over-relaxed.
            (_, true) if fine.red_omega == 1.0 => Some(0),
            (_, true) => None,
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
    transfers: &mut [Transfer],
    coarsest: &mut CoarsestSolver,
    smoothing: Smoothing,
) {
    cycle(levels, transfers, coarsest, smoothing, None);
}

/// [`v_cycle`], then the squared residual norm of `levels[0]` as
/// [`residual_norm_sq`] with `zero_colour` gives it; on a five-point level
/// relaxed by points it is summed inside the post-smoothing pass (each row
/// as soon as its neighbours are final: one pass less through memory).
pub(crate) fn v_cycle_residual(
    levels: &mut [Level],
    transfers: &mut [Transfer],
    coarsest: &mut CoarsestSolver,
    smoothing: Smoothing,
    zero_colour: Option<usize>,
) -> f64 {
    match cycle(levels, transfers, coarsest, smoothing, Some(zero_colour)) {
        Some(norm_sq) => norm_sq,
        None => residual_norm_sq(&levels[0], zero_colour),
    }
}

/// The cycle; with `norm_of = Some(zero_colour)` also the fused residual
/// norm where the fused path runs (`None` where it does not).
fn cycle(
    levels: &mut [Level],
    transfers: &mut [Transfer],
    coarsest: &mut CoarsestSolver,
    smoothing: Smoothing,
    norm_of: Option<Option<usize>>,
) -> Option<f64> {
    let (fine, rest) = levels.split_first_mut()?;
    if rest.is_empty() {
        coarsest.solve(fine);
        return None;
    }
    let (transfer, coarser) = transfers
        .split_first_mut()
        .expect("one transfer per level pair");
    let coarse = &mut rest[0];
    if fine.lines || fine.is_nine_point() {
        // Line relaxation or a nine-point level: whole-level passes (no
        // fusing with the transfers).
        for _ in 0..smoothing.pre {
            relax(fine, true);
        }
        transfer.restrict(fine, coarse, Restricted::Residual);
        coarse.u.iter_mut().for_each(|v| *v = 0.0);
        let visits = visits(fine, rest, smoothing);
        for _ in 0..visits {
            v_cycle(rest, coarser, coarsest, smoothing);
        }
        let alpha = correction_scale(rest, smoothing);
        transfer.prolong(&rest[0], fine, Prolonged::AddScaled(alpha));
        for _ in 0..smoothing.post {
            relax(fine, !smoothing.symmetric);
        }
        return None;
    }
    // Pre-smoothing and residual restriction in one pass over the fine level:
    // row k is restricted as soon as rows k - 1 ..= k + 1 are final. After a
    // forward sweep the black residuals vanish: restrict the red ones only.
    let pre = smoothing.pre;
    let what = if pre > 0 {
        Restricted::RedResidual
    } else {
        Restricted::Residual
    };
    coarse.f.iter_mut().for_each(|v| *v = 0.0);
    for j in 0..fine.nz + 2 * pre {
        sweep_step(fine, true, pre, j);
        if let Some(k) = j.checked_sub(2 * pre) {
            transfer.restrict_row(fine, coarse, k, what);
        }
    }
    coarse.u.iter_mut().for_each(|v| *v = 0.0);
    // The coarsest level is solved exactly: once is enough.
    let visits = visits(fine, rest, smoothing);
    for _ in 0..visits {
        v_cycle(rest, coarser, coarsest, smoothing);
    }
    // Prolongation and post-smoothing in one pass: row k is corrected one step
    // before the first sweep relaxes row k - 1.
    let alpha = correction_scale(rest, smoothing);
    let post = smoothing.post;
    let forward = !smoothing.symmetric;
    let steps = sweep_steps(fine, post);
    // Fused residual norm: after sweep step `s` the rows below
    // `s + 2 - 2 post` are final, so row `r` (which reads rows r +- 1) is.
    let mut norm_sq = 0.0;
    let mut next = 0;
    for j in 0..fine.nz.max(steps + 1) {
        if j < fine.nz {
            transfer.prolong_row(&rest[0], fine, j, Prolonged::AddScaled(alpha));
        }
        if j >= 1 && j - 1 < steps {
            sweep_step(fine, forward, post, j - 1);
            if let Some(zero_colour) = norm_of {
                let final_rows = (j + 1).saturating_sub(2 * post);
                while next + 1 < final_rows.min(fine.nz + 1) && next < fine.nz {
                    norm_sq += residual_row_sq(fine, next, zero_colour);
                    next += 1;
                }
            }
        }
    }
    let zero_colour = norm_of?;
    for k in next..fine.nz {
        norm_sq += residual_row_sq(fine, k, zero_colour);
    }
    Some(norm_sq)
}

/// Coarse-grid visits from `fine`: `gamma`, but once where the coarse level
/// is the coarsest (solved exactly), or in a Galerkin hierarchy where it is
/// only semi-coarsened (half the cells: repeated visits would cost as much
/// as the fine level each; measured on the r-z bubbling beds, 80 x 334:
/// 0.16 per PCG iteration instead of 0.07, at 32 instead of 87 sweq).
fn visits(fine: &Level, rest: &[Level], smoothing: Smoothing) -> usize {
    let semi = 3 * rest[0].n_cells() > fine.n_cells();
    if rest.len() == 1 || (smoothing.galerkin && semi) {
        1
    } else {
        smoothing.gamma.max(1)
    }
}

/// One relaxation sweep of a level: alternating lines where the level is
/// relaxed by lines (five- or nine-point, [`Level::lines`]), else
/// four-colour points on a nine-point level and red-black points on a
/// five-point one.
fn relax(level: &mut Level, forward: bool) {
    if level.lines {
        line_sweep(level, forward);
    } else if level.is_nine_point() {
        colour_sweep(level, forward);
    } else {
        sweep(level, forward);
    }
}

/// The factor of the coarse-grid correction: 1, or with `smoothing.scaled`
/// (a Galerkin hierarchy, `A_c = P^T A P`, `R = P^T`) and an inexact coarse
/// solve (`rest` has more than the coarsest level) the step that minimises
/// the fine energy error `||e - alpha P u_c||_A`:
///
/// ```text
///   alpha = (r, P u_c) / (P u_c, A P u_c) = (f_c, u_c) / (u_c, A_c u_c)
/// ```
///
/// computed on the coarse level alone (falls back to 1 if not positive and finite).
fn correction_scale(rest: &[Level], smoothing: Smoothing) -> f64 {
    if !smoothing.scaled || rest.len() < 2 {
        return 1.0;
    }
    let (fu, uau) = energy_products(&rest[0]);
    let alpha = fu / uau;
    if alpha.is_finite() && alpha > 0.0 {
        alpha
    } else {
        1.0
    }
}

/// `((f, u), (u, A u))` over the cells of a level (`A u = f - r`).
pub(crate) fn energy_products(level: &Level) -> (f64, f64) {
    let (mut fu, mut uau) = (0.0, 0.0);
    let nine = level.is_nine_point();
    for k in 0..level.nz {
        let q0 = level.at(0, k);
        for p in q0..q0 + level.nx {
            let r = if nine {
                residual_at9(level, p)
            } else {
                super::smoother::residual_at(level, p)
            };
            let (f, u) = (level.f[p], level.u[p]);
            fu += f * u;
            uau += u * (f - r);
        }
    }
    (fu, uau)
}

/// Full multigrid for `levels[0].f`, overwriting `levels[0].u`: the
/// right-hand side is restricted to every level, solved exactly on the
/// coarsest, and each finer level starts from the interpolated coarser
/// solution and takes one V-cycle (`coarse` smoothing on the coarser levels,
/// `finest` for the cycle from the finest level). The result is within a
/// small factor of the discretisation error at the cost of about one and a
/// half V-cycles. With `norm_of = Some(zero_colour)` also the squared
/// residual norm of the result where the finest cycle's fused path summed
/// it (as [`v_cycle_residual`]; `None` where it did not).
pub(crate) fn full_multigrid(
    levels: &mut [Level],
    transfers: &mut [Transfer],
    coarsest: &mut CoarsestSolver,
    coarse: Smoothing,
    finest: Smoothing,
    norm_of: Option<Option<usize>>,
) -> Option<f64> {
    let n = levels.len();
    for l in 0..n - 1 {
        let (fine, rest) = levels[l..].split_first_mut().expect("l < n");
        transfers[l].restrict(fine, &mut rest[0], Restricted::Rhs);
    }
    coarsest.solve(&mut levels[n - 1]);
    for l in (0..n - 1).rev() {
        let (fine, rest) = levels[l..].split_first_mut().expect("l < n");
        transfers[l].prolong(&rest[0], fine, Prolonged::Replace);
        if l == 0 {
            return cycle(levels, transfers, coarsest, finest, norm_of);
        }
        v_cycle(&mut levels[l..], &mut transfers[l..], coarsest, coarse);
    }
    None
}
