//! Linear solvers for the systems assembled by [`crate::operators::DiffusionOperator`].
//!
//! The backend is a choice ([`Backend`]), not a code path buried inside a model:
//! every model takes a `Backend` (or a `Box<dyn LinearSolver>`) and calls
//! [`LinearSolver::solve`]. Residuals are measured in the 2-norm, relative to
//! the norm of the right-hand side.
//!
//! - [`multigrid::Multigrid`]: geometric multigrid, V-cycles or FMG then
//!   V-cycles ([`multigrid::Cycle`]); O(N). Keeps its hierarchy between solves
//!   of the same operator.
//! - [`cg::Cg`]: conjugate gradients, plain or preconditioned by one symmetric
//!   multigrid V-cycle (the most robust choice for strongly varying coefficients).
//! - [`direct::Direct`]: faer sparse Cholesky of the same assembled matrix, the
//!   reference; keeps its factorisation between solves of the same operator.
//! - [`bubbling_bed`]: seeded pressure-correction-like coefficient fields
//!   (dense bed, bubbles, freeboard) for tests and benchmarks.
//!
//! For the pressure correction of a two-fluid solver (coefficients that change
//! every outer iteration, contrasts of 1e3 to 1e6) use [`Backend::GalerkinCg`]:
//! CG preconditioned by one W(2,2) cycle of the Galerkin hierarchy
//! ([`multigrid::MultigridConfig::galerkin`], [`multigrid::CoarseOperator::Galerkin`]:
//! black-box operator-dependent interpolation, `A_c = P^T A P`). Update the
//! operator with [`DiffusionOperator::set_face_coefficients`] (the hierarchy
//! then refreshes in place, without allocating, on the next solve; faer
//! refactorises numerically, keeping its symbolic analysis).
//! Measured (tests/multigrid_bubbling_bed.rs, `cargo xtask bench pressure`,
//! docs/multigrid.md): Galerkin MG-PCG converges at 0.03-0.07 per iteration
//! on the planar bubbling beds at contrasts 1e4 and 1e6 (0.16 on the r-z
//! 80 x 334 column), against 0.3-0.9 for the re-discretised hierarchy with
//! red-black points and 0.15-0.65 with lines. The re-discretised coarse
//! operators (series/parallel sums) are softer than the interpolation implies
//! and their standalone cycles diverge on bubbling beds from a contrast of
//! about 1e2 (their coarse-grid correction alone amplifies the error by
//! about contrast / 33: `cargo bench -p solver --bench pressure_correction
//! -- --diagnosis`); the Galerkin coarse-grid correction is an energy
//! projection and cannot. On cells stretched to aspect ratio 10 the
//! Galerkin hierarchy relaxes every level whose cells exceed aspect ratio 3
//! by lines ([`multigrid::Smoother::Auto`]) and keeps 0.03-0.08 per PCG
//! iteration, flat under refinement.

//! Every backend rejects a right-hand side or initial guess of the wrong length
//! or with NaN/infinity, and reports [`SolverError::NotConverged`] instead of
//! returning an unconverged result. A singular (pure-Neumann, see
//! [`is_singular`]) operator is solved up to a constant by multigrid (zero-mean
//! solution of the mean-free right-hand side) and rejected by the direct backend.

pub mod bubbling_bed;
pub mod cg;
pub mod cycles_then_cg;
pub mod direct;
pub mod lane_sum;
pub mod multigrid;
pub mod sparse_lu;

use crate::error::SolverError;
use crate::operators::DiffusionOperator;

/// Stopping criteria of an iterative solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveOptions {
    /// Stop when `||b - A x|| <= rel_tol * ||b||`.
    pub rel_tol: f64,
    /// ... or when `||b - A x|| <= abs_tol`.
    pub abs_tol: f64,
    /// Give up (with [`SolverError::NotConverged`]) after this many iterations
    /// (V-cycles for multigrid, CG iterations for CG).
    pub max_iterations: usize,
}

impl Default for SolveOptions {
    fn default() -> Self {
        Self {
            rel_tol: 1e-10,
            abs_tol: 0.0,
            max_iterations: 200,
        }
    }
}

/// What a solve did.
#[derive(Debug, Clone, PartialEq)]
pub struct SolveStats {
    /// Backend name, e.g. "multigrid-V", "cg", "faer-cholesky".
    pub method: String,
    /// Iterations (cycles) taken; 1 for a direct solve.
    pub iterations: usize,
    /// `||b - A x0||`.
    pub initial_residual: f64,
    /// `||b - A x||` at exit.
    pub final_residual: f64,
    /// `||b||`.
    pub rhs_norm: f64,
}

impl SolveStats {
    /// Final residual relative to `||b||` (0 if `b = 0`).
    pub fn relative_residual(&self) -> f64 {
        if self.rhs_norm > 0.0 {
            self.final_residual / self.rhs_norm
        } else {
            self.final_residual
        }
    }
    /// Mean residual reduction per iteration, `(r_final / r_0)^(1/iterations)`.
    pub fn convergence_factor(&self) -> f64 {
        if self.iterations == 0 || self.initial_residual == 0.0 {
            0.0
        } else {
            (self.final_residual / self.initial_residual).powf(1.0 / self.iterations as f64)
        }
    }
}

/// A linear solver for `A x = b`, holding whatever it precomputes (a multigrid
/// hierarchy, a factorisation) between solves.
pub trait LinearSolver: Send {
    /// Short name for reports.
    fn name(&self) -> String;
    /// Solves `op x = b` starting from the given `x` (warm start), to the
    /// tolerance in `opts`. Errors with [`SolverError::NotConverged`] when the
    /// tolerance is not reached, never silently.
    fn solve(
        &mut self,
        op: &DiffusionOperator,
        b: &[f64],
        x: &mut [f64],
        opts: &SolveOptions,
    ) -> Result<SolveStats, SolverError> {
        self.solve_request(SolveRequest {
            op,
            b,
            x,
            opts,
            reduction: None,
        })
    }

    /// Warm-started solve to a relative reduction of the *initial* residual,
    /// the per-outer-iteration need of a pressure correction: stops as soon as
    ///
    /// ```text
    ///   ||b - A x|| <= max(reduction * ||b - A x0||, opts.rel_tol * ||b||, opts.abs_tol)
    /// ```
    ///
    /// (`x0` the given `x`), so e.g. `reduction = 1e-2` asks for two more
    /// digits than the start, and a start that already meets the usual
    /// `rel_tol` target costs nothing more. `opts.max_iterations` bounds the
    /// iterations as in [`LinearSolver::solve`] (reaching it is
    /// [`SolverError::NotConverged`]). `reduction` must be finite and in
    /// `[0, 1]` (0: only the `opts` criteria). Direct solves ignore it.
    /// The iterative backends use the initial residual they compute anyway
    /// (no extra residual evaluation).
    fn solve_reduction(
        &mut self,
        op: &DiffusionOperator,
        b: &[f64],
        x: &mut [f64],
        reduction: f64,
        opts: &SolveOptions,
    ) -> Result<SolveStats, SolverError> {
        check_reduction(reduction)?;
        self.solve_request(SolveRequest {
            reduction: Some(reduction),
            op,
            b,
            x,
            opts,
        })
    }

    /// The one solve each backend implements, behind both
    /// [`LinearSolver::solve`] and [`LinearSolver::solve_reduction`] (which
    /// has checked the reduction factor).
    fn solve_request(&mut self, request: SolveRequest<'_>) -> Result<SolveStats, SolverError>;

    /// Whether the next solves may keep the coarse levels of a multigrid
    /// preconditioner prepared for an earlier operator of the same grid,
    /// renewing only its finest level (the smoother's operator) for the
    /// operator at hand (default: ignored; false until set). Honoured by
    /// [`cg::Cg`] with a multigrid preconditioner: CG iterates with the new
    /// operator, so the solution and the stopping test are the new
    /// operator's, and the preconditioner stays symmetric positive definite;
    /// only its coarse-grid correction is that of the older operator (the
    /// whole hierarchy is renewed after too many iterations). Honoured by
    /// the standalone [`multigrid::Multigrid`] too (since 2026-12-18): its
    /// smoothing and residuals are the new operator's, and a cycle that
    /// reduces the residual by less than 0.5 renews the whole hierarchy;
    /// and so by [`cycles_then_cg::CyclesThenCg`]. The CFD's pressure
    /// correction sets it in the later outer iterations of a step, whose
    /// operators differ little from the first one's (docs/two-fluid.md
    /// "Run time", seventh and twelfth sessions). A direct solve always
    /// factorises the operator it solves.
    fn reuse_coarse_levels(&mut self, _reuse: bool) {}
}

/// One solve of `op x = b` as a backend receives it from
/// [`LinearSolver::solve`] or [`LinearSolver::solve_reduction`].
pub struct SolveRequest<'a> {
    /// The operator `A`.
    pub op: &'a DiffusionOperator,
    /// The right-hand side `b`.
    pub b: &'a [f64],
    /// The initial guess on entry (warm start), the last iterate on exit.
    pub x: &'a mut [f64],
    /// Tolerances and the iteration limit.
    pub opts: &'a SolveOptions,
    /// `Some(f)`: also stop at `f` times the initial residual (from
    /// [`LinearSolver::solve_reduction`], checked to lie in `[0, 1]`);
    /// `None` from [`LinearSolver::solve`].
    pub reduction: Option<f64>,
}

/// A reduction factor of [`LinearSolver::solve_reduction`] must lie in `[0, 1]`.
pub(crate) fn check_reduction(reduction: f64) -> Result<(), SolverError> {
    if reduction.is_finite() && (0.0..=1.0).contains(&reduction) {
        Ok(())
    } else {
        Err(SolverError::InvalidValue(format!(
            "residual reduction must be in [0, 1], got {reduction}"
        )))
    }
}

/// The residual norm at which a solve stops: `max(rel_tol ||b||, abs_tol,
/// reduction ||r0||)` (see [`LinearSolver::solve_reduction`]).
///
/// A norm that is not finite is an error: with finite values it means their
/// squares overflow f64 (|b| above about 1e154), and `inf <= inf` would
/// otherwise accept the untouched initial guess as converged.
pub(crate) fn stopping_residual(
    opts: &SolveOptions,
    rhs_norm: f64,
    initial_residual: f64,
    reduction: Option<f64>,
) -> Result<f64, SolverError> {
    check_finite_norm("right-hand side", rhs_norm)?;
    check_finite_norm("initial residual", initial_residual)?;
    let t = (opts.rel_tol * rhs_norm).max(opts.abs_tol);
    Ok(match reduction {
        Some(f) => t.max(f * initial_residual),
        None => t,
    })
}

/// A norm a solve relies on must be finite (see [`stopping_residual`]).
pub(crate) fn check_finite_norm(what: &str, norm: f64) -> Result<(), SolverError> {
    if norm.is_finite() {
        Ok(())
    } else {
        Err(SolverError::InvalidValue(format!(
            "the 2-norm of the {what} is {norm}: its values are too large for f64 arithmetic (their squares overflow)"
        )))
    }
}

/// Which linear solver to use.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Backend {
    /// Geometric multigrid cycles (the default: O(N)).
    #[default]
    Multigrid,
    /// Geometric multigrid, full multigrid (FMG) on the defect as the first
    /// cycle, then V-cycles ([`multigrid::Cycle::F`]): keeps a warm start and
    /// reaches discretisation accuracy in about one pass (the electrostatics
    /// unit's default; docs/multigrid.md "Electrostatics defaults"). Its
    /// cycles are [`multigrid::MultigridConfig::f_solve`]'s: an FMG pass of
    /// V(1,1), then V(1,2), red cells over-relaxed by 1.35 (V(2,2)
    /// throughout until 2026-12-18).
    MultigridFmg,
    /// Conjugate gradients preconditioned by one multigrid V-cycle of the
    /// re-discretised hierarchy.
    MultigridCg,
    /// Standalone V(2,2) cycles of the re-discretised hierarchy, and
    /// conjugate gradients preconditioned by the same hierarchy's symmetric
    /// cycle where they miss the target in
    /// [`cycles_then_cg::MAX_CYCLES`] (a standalone cycle can diverge on
    /// high-contrast operators; PCG does not). The CFD's pressure
    /// correction (since 2026-12-18): at its 1e-1 one forward cycle is
    /// cheaper than MG-PCG's 1.4 symmetric ones.
    MultigridCyclesCg,
    /// Conjugate gradients preconditioned by one Galerkin multigrid W(2,2)
    /// cycle ([`multigrid::MultigridConfig::galerkin`]): robust on
    /// pressure-correction operators (0.05-0.13 per iteration on bubbling
    /// beds at contrasts 1e4 and 1e6, 64^2 to 1024^2; 0.03-0.08 on grids
    /// stretched to aspect ratio 10, relaxed by lines there), at about
    /// twice the cost per iteration of `MultigridCg` (more with lines).
    GalerkinCg,
    /// Unpreconditioned conjugate gradients (for comparison).
    Cg,
    /// faer sparse Cholesky factorisation (the reference).
    Direct,
}

impl Backend {
    /// A fresh solver of this kind.
    pub fn build(&self) -> Box<dyn LinearSolver> {
        match self {
            Backend::Multigrid => Box::new(multigrid::Multigrid::new(
                multigrid::MultigridConfig::default(),
            )),
            Backend::MultigridFmg => Box::new(multigrid::Multigrid::new(
                multigrid::MultigridConfig::f_solve(),
            )),
            Backend::MultigridCg => {
                Box::new(cg::Cg::with_multigrid(multigrid::MultigridConfig::default()))
            }
            Backend::MultigridCyclesCg => Box::new(cycles_then_cg::CyclesThenCg::new(
                multigrid::MultigridConfig::default(),
            )),
            Backend::GalerkinCg => Box::new(cg::Cg::with_multigrid(
                multigrid::MultigridConfig::galerkin(),
            )),
            Backend::Cg => Box::new(cg::Cg::plain()),
            Backend::Direct => Box::new(direct::Direct::new()),
        }
    }
}

/// Euclidean norm (summed in lanes: [`lane_sum`]).
pub fn norm2(v: &[f64]) -> f64 {
    lane_sum::lane_sum(v.len(), |i| v[i] * v[i]).sqrt()
}

/// Euclidean inner product (summed in lanes: [`lane_sum`]); `a` and `b`
/// of one length.
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    let b = &b[..a.len()];
    lane_sum::lane_sum(a.len(), |i| a[i] * b[i])
}

/// True when the operator has no Dirichlet face and no extra diagonal term,
/// i.e. every row sums to zero (to rounding): constants are in its kernel
/// (a pure-Neumann problem) and `A x = b` has a solution only for `sum b = 0`.
pub fn is_singular(op: &DiffusionOperator) -> bool {
    (0..op.len()).all(|p| {
        let off = op.west[p] + op.east[p] + op.south[p] + op.north[p];
        (op.diag[p] - off).abs() <= 1e-13 * op.diag[p].abs().max(off)
    })
}

/// The initial residual `b - A x` of a checked system (see [`check_system`]).
pub(crate) fn checked_residual(
    op: &DiffusionOperator,
    b: &[f64],
    x: &[f64],
) -> Result<Vec<f64>, SolverError> {
    check_system(op, b, x)?;
    let mut r = vec![0.0; op.len()];
    op.residual(x, b, &mut r);
    Ok(r)
}

/// Checks that `b` and `x` match the operator and are finite.
pub(crate) fn check_system(
    op: &DiffusionOperator,
    b: &[f64],
    x: &[f64],
) -> Result<(), SolverError> {
    for (what, v) in [("right-hand side", b), ("initial guess", x)] {
        if v.len() != op.len() {
            return Err(SolverError::SizeMismatch {
                what: what.into(),
                expected: op.len(),
                got: v.len(),
            });
        }
        // Branch-free (it vectorises): every iterative solve runs this check.
        if !v.iter().fold(true, |ok, x| ok & x.is_finite()) {
            return Err(SolverError::InvalidValue(format!(
                "{what} contains NaN or infinity"
            )));
        }
    }
    Ok(())
}
