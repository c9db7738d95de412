//! Conjugate gradients, plain or preconditioned by a multigrid V-cycle.

use super::lane_sum::lane_sum;
use super::multigrid::{Multigrid, MultigridConfig};
use super::{
    check_finite_norm, check_system, dot, norm2, stopping_residual, LinearSolver, SolveRequest,
    SolveStats,
};
use crate::error::SolverError;

/// Iterations a solve may take with a preconditioner whose coarse levels
/// were kept from an earlier operator ([`LinearSolver::reuse_coarse_levels`])
/// before the whole hierarchy is renewed and CG restarts: the CFD's
/// per-outer-iteration solves (a reduction of 1e-1) take 1-2 with a
/// hierarchy that fits, and 4-5 on the seeded bubbling beds of contrast
/// 1e4. (The residual norm is no guide: PCG's 2-norm of the residual may
/// grow 10-fold in its first iterations on high-contrast operators whatever
/// the preconditioner.) A preconditioner that has become indefinite (r.z
/// <= 0) is renewed at once.
const KEPT_ITERATIONS: usize = 10;

/// Conjugate gradients for the symmetric positive definite diffusion operator.
pub struct Cg {
    preconditioner: Option<Multigrid>,
    /// See [`LinearSolver::reuse_coarse_levels`].
    reuse_coarse_levels: bool,
    work: Work,
}

/// CG's vectors, kept between solves: a solve on the grid of the last one
/// allocates nothing (every solve overwrites them before reading).
#[derive(Default)]
struct Work {
    /// Residual `b - A x`.
    r: Vec<f64>,
    /// Preconditioned residual.
    z: Vec<f64>,
    /// Search direction.
    p: Vec<f64>,
    /// `A p`.
    ap: Vec<f64>,
}

impl Cg {
    /// Unpreconditioned CG.
    pub fn plain() -> Self {
        Self {
            preconditioner: None,
            reuse_coarse_levels: false,
            work: Work::default(),
        }
    }
    /// CG preconditioned by one multigrid V-cycle per iteration.
    pub fn with_multigrid(config: MultigridConfig) -> Self {
        Self {
            preconditioner: Some(Multigrid::new(config)),
            reuse_coarse_levels: false,
            work: Work::default(),
        }
    }
    /// The multigrid preconditioner, if any (for its
    /// [`Multigrid::setup_counts`]; it follows operator changes as the
    /// standalone multigrid does).
    pub fn multigrid(&self) -> Option<&Multigrid> {
        self.preconditioner.as_ref()
    }

    /// The multigrid preconditioner, if any, to solve with it standalone
    /// ([`super::cycles_then_cg`]: its hierarchy then serves both).
    pub(crate) fn multigrid_mut(&mut self) -> Option<&mut Multigrid> {
        self.preconditioner.as_mut()
    }
}

impl LinearSolver for Cg {
    fn name(&self) -> String {
        if self.preconditioner.is_some() {
            "mg-pcg".into()
        } else {
            "cg".into()
        }
    }

    fn reuse_coarse_levels(&mut self, reuse: bool) {
        self.reuse_coarse_levels = reuse;
    }

    /// See [`LinearSolver::solve_reduction`]: with a reduction, iterates
    /// until the residual is `reduction` times the initial one (or the
    /// `opts` criteria hold).
    fn solve_request(&mut self, request: SolveRequest<'_>) -> Result<SolveStats, SolverError> {
        // Compiled for AVX2 where the CPU has it (the same bits: crate::simd).
        solve_request_dispatched(self, request)
    }
}

crate::simd::avx2_variant!(fn solve_request_dispatched = solve_request_inline(
    cg: &mut Cg,
    request: SolveRequest,
) -> Result<SolveStats, SolverError>);

/// [`Cg`]'s [`LinearSolver::solve_request`].
#[inline(always)]
fn solve_request_inline(cg: &mut Cg, request: SolveRequest<'_>) -> Result<SolveStats, SolverError> {
    let (op, b, x) = (request.op, request.b, request.x);
    check_system(op, b, x)?;
    let method = cg.name();
    let Cg {
        preconditioner,
        reuse_coarse_levels,
        work: Work { r, z, p, ap },
    } = cg;
    let n = op.len();
    for v in [&mut *r, &mut *z, &mut *p, &mut *ap] {
        v.resize(n, 0.0);
    }
    let from_zero = x.iter().all(|v| v.to_bits() == 0);
    if from_zero {
        // From zero (the CFD's pressure correction): r = b - A 0 = b
        // exactly, without the product.
        r.copy_from_slice(b);
    } else {
        op.residual(x, b, r);
    }
    let rhs_norm = norm2(b);
    // From zero, r is b to the bit: its norm is the one just taken.
    let r0 = if from_zero { rhs_norm } else { norm2(r) };
    let target = stopping_residual(request.opts, rhs_norm, r0, request.reduction)?;
    let mut stats = SolveStats {
        method,
        iterations: 0,
        initial_residual: r0,
        final_residual: r0,
        rhs_norm,
    };
    if r0 <= target {
        return Ok(stats);
    }
    // Whether the preconditioner keeps coarse levels of an earlier
    // operator (see `LinearSolver::reuse_coarse_levels`).
    let mut kept = false;
    if let Some(mg) = preconditioner.as_mut() {
        // One operator for the whole solve: check it once, not every
        // iteration. With `reuse_coarse_levels`, a hierarchy of this
        // grid renews only its finest level.
        kept = *reuse_coarse_levels && mg.refresh_finest_level(op)?;
        if !kept {
            mg.prepare_for(op)?;
        }
    }
    let precondition =
        |pc: &mut Option<Multigrid>, r: &[f64], z: &mut [f64]| -> Result<(), SolverError> {
            match pc {
                Some(mg) => mg.apply_preconditioner(r, z),
                None => {
                    z.copy_from_slice(r);
                    Ok(())
                }
            }
        };
    precondition(preconditioner, r, z)?;
    // p = z by a swap of the two buffers (z is the preconditioner's
    // output, overwritten before it is read again).
    std::mem::swap(p, z);
    let mut rz = dot(r, p);
    for it in 1..=request.opts.max_iterations {
        op.apply(p, ap);
        let pap = dot(p, ap);
        if pap.is_nan() || pap <= 0.0 {
            return Err(SolverError::InvalidValue(format!(
                "CG breakdown: p.Ap = {pap} (operator not positive definite?)"
            )));
        }
        let alpha = rz / pap;
        // The updates and ||r||^2 in one pass (the sum in norm2's lanes).
        let rr = {
            let (x, r, p, ap) = (&mut x[..n], &mut r[..n], &p[..n], &ap[..n]);
            lane_sum(n, |j| {
                x[j] += alpha * p[j];
                r[j] -= alpha * ap[j];
                r[j] * r[j]
            })
        };
        let rn = rr.sqrt();
        stats.iterations = it;
        stats.final_residual = rn;
        check_finite_norm("residual", rn)?;
        if rn <= target {
            return Ok(stats);
        }
        precondition(preconditioner, r, z)?;
        let mut rz_new = dot(r, z);
        // Kept coarse levels that no longer describe the operator make a
        // poor (or indefinite) preconditioner: the target not met after
        // KEPT_ITERATIONS, or r.z <= 0. Then renew the whole hierarchy and
        // restart CG from the current iterate (once).
        if kept && (it >= KEPT_ITERATIONS || rz_new.is_nan() || rz_new <= 0.0) {
            kept = false;
            if let Some(mg) = preconditioner.as_mut() {
                mg.prepare_all_for(op)?;
            }
            precondition(preconditioner, r, z)?;
            rz_new = dot(r, z);
            std::mem::swap(p, z);
            rz = rz_new;
            continue;
        }
        let beta = rz_new / rz;
        rz = rz_new;
        for (pj, zj) in p.iter_mut().zip(&*z) {
            *pj = zj + beta * *pj;
        }
    }
    Err(SolverError::NotConverged {
        method: cg.name(),
        iterations: stats.iterations,
        relative_residual: stats.relative_residual(),
    })
}
