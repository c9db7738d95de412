//! Standalone multigrid cycles first, conjugate gradients preconditioned by
//! the same hierarchy where they do not converge: the CFD's pressure
//! correction ([`super::Backend::MultigridCyclesCg`]).
//!
//! Why: the CFD solves each pressure correction to a loose 1e-1 of the
//! right-hand side. One forward V(2,2) cycle of the re-discretised hierarchy
//! reaches that almost always (its post-smoothing in the pre-smoothing's
//! colour order converges about twice as fast per cycle as the symmetric
//! cycle CG needs), where MG-PCG takes 1.4 iterations of a symmetric cycle
//! on average (scene A, 40 x 167: 396 cycles against 521 PCG iterations
//! for the same 365 solves, 6.4 % fewer instructions in the whole run;
//! docs/two-fluid.md "Twelfth session"). But a standalone cycle of this
//! hierarchy can diverge on high-contrast operators (docs/multigrid.md
//! "Why the standalone V(2,2) diverges on bubbling beds"), which PCG with
//! the same cycle does not. So the cycles get [`MAX_CYCLES`] tries; if
//! they miss the target, CG takes over with the hierarchy they leave
//! (already prepared for the operator), from their iterate if it is better
//! than the start and from the start otherwise.

use super::cg::Cg;
use super::multigrid::MultigridConfig;
use super::{LinearSolver, SolveOptions, SolveRequest, SolveStats};
use crate::error::SolverError;

/// Cycles a solve tries before CG takes over. The CFD's solves to 1e-1 take
/// one (1.08 on average on scene A, 40 x 167); a solve to 1e-2 takes two
/// where the cycle converges at ~0.1 or better.
pub const MAX_CYCLES: usize = 3;

/// Standalone V-cycles, then MG-PCG with the same hierarchy where they do
/// not converge in [`MAX_CYCLES`].
pub struct CyclesThenCg {
    /// CG with its multigrid preconditioner, whose hierarchy the standalone
    /// cycles use too.
    cg: Cg,
    /// The initial guess, kept while the cycles run (restored if they leave
    /// a worse iterate; empty for a start from zero); allocated once per
    /// grid size.
    start: Vec<f64>,
    /// Solves that needed CG after the cycles, since construction.
    fallbacks: usize,
}

impl CyclesThenCg {
    /// Cycles of `config` (its `pre_sweeps`, `post_sweeps` and colour order
    /// for the standalone cycles; the preconditioner always uses the
    /// symmetric cycle of `pre_sweeps` sweeps).
    pub fn new(config: MultigridConfig) -> Self {
        Self {
            cg: Cg::with_multigrid(config),
            start: Vec::new(),
            fallbacks: 0,
        }
    }

    /// Solves that needed CG after the standalone cycles, since construction.
    pub fn fallbacks(&self) -> usize {
        self.fallbacks
    }

    /// The multigrid solver behind both stages (for its setup counts).
    pub fn multigrid(&self) -> &super::multigrid::Multigrid {
        self.cg
            .multigrid()
            .expect("built with a multigrid preconditioner")
    }
}

impl LinearSolver for CyclesThenCg {
    fn name(&self) -> String {
        "mg-cycles+pcg".into()
    }

    /// Both stages keep the coarse levels of an earlier operator when asked
    /// (the cycles renew the whole hierarchy after a poor cycle, CG after
    /// too many iterations; see their solvers).
    fn reuse_coarse_levels(&mut self, reuse: bool) {
        self.cg.reuse_coarse_levels(reuse);
        if let Some(mg) = self.cg.multigrid_mut() {
            mg.reuse_coarse_levels(reuse);
        }
    }

    /// The stopping test of [`LinearSolver::solve_request`] for both stages;
    /// the iterations reported are the cycles plus CG's iterations.
    fn solve_request(&mut self, request: SolveRequest<'_>) -> Result<SolveStats, SolverError> {
        let SolveRequest {
            op,
            b,
            x,
            opts,
            reduction,
        } = request;
        super::check_system(op, b, x)?;
        // The start, to restore if the cycles leave a worse iterate: from
        // zero (the CFD's case) nothing to keep.
        let from_zero = x.iter().all(|v| v.to_bits() == 0);
        self.start.clear();
        if !from_zero {
            self.start.extend_from_slice(x);
        }
        let cycles = SolveOptions {
            max_iterations: opts.max_iterations.min(MAX_CYCLES),
            ..*opts
        };
        let mg = self
            .cg
            .multigrid_mut()
            .expect("built with a multigrid preconditioner");
        let first = mg.solve_request(SolveRequest {
            op,
            b,
            x: &mut *x,
            opts: &cycles,
            reduction,
        });
        let history = mg.residual_history();
        let initial = history.first().copied();
        let (tried, improved) = match first {
            Ok(mut stats) => {
                stats.method = self.name();
                return Ok(stats);
            }
            // The whole iteration budget spent on the cycles.
            Err(SolverError::NotConverged {
                iterations,
                relative_residual,
                ..
            }) if iterations >= opts.max_iterations => {
                return Err(SolverError::NotConverged {
                    method: self.name(),
                    iterations,
                    relative_residual,
                })
            }
            // Converging too slowly, or diverging: CG takes over.
            Err(SolverError::NotConverged { iterations, .. }) => {
                let improved = history.len() >= 2 && history[history.len() - 1] < history[0];
                (iterations, improved)
            }
            Err(SolverError::InvalidValue(_)) => (cycles.max_iterations, false),
            Err(e) => return Err(e),
        };
        self.fallbacks += 1;
        if !improved {
            if from_zero {
                x.iter_mut().for_each(|v| *v = 0.0);
            } else {
                x.copy_from_slice(&self.start);
            }
        }
        // A reduction is relative to the residual of the start: CG, which
        // may start from the cycles' iterate, gets it as an absolute target
        // (the same stopping test as one solve from the start).
        let abs_tol = match (reduction, initial) {
            (Some(r), Some(r0)) => opts.abs_tol.max(r * r0),
            _ => opts.abs_tol,
        };
        let rest = SolveOptions {
            max_iterations: opts.max_iterations.saturating_sub(tried).max(1),
            abs_tol,
            ..*opts
        };
        let cg = self.cg.solve_request(SolveRequest {
            op,
            b,
            x,
            opts: &rest,
            reduction: None,
        });
        let mut stats = cg.map_err(|e| match e {
            SolverError::NotConverged {
                iterations,
                relative_residual,
                ..
            } => SolverError::NotConverged {
                method: self.name(),
                iterations: iterations + tried,
                relative_residual,
            },
            e => e,
        })?;
        stats.iterations += tried;
        stats.method = self.name();
        if let Some(r0) = initial {
            stats.initial_residual = r0;
        }
        Ok(stats)
    }
}
