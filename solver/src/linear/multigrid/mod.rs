//! Geometric multigrid for the cell-centred diffusion operator.
//!
//! - `hierarchy`: levels, coarsening of any grid size (`n -> ceil(n/2)`, the
//!   last cell unpaired for odd `n`; semi-coarsening of one-cell directions and
//!   of the short direction of anisotropic cells) and the coarse operators
//!   (series/parallel combination of the fine transmissibilities, so a
//!   coefficient jump is averaged harmonically; a non-flux diagonal term such as
//!   `V / dt` is summed).
//! - `smoother`: red-black Gauss-Seidel, both colours in one pass over memory
//!   (red cells optionally over-relaxed); alternating zebra line
//!   Gauss-Seidel on five- and nine-point levels; four-colour Gauss-Seidel
//!   on nine-point levels.
//! - `transfer`: bilinear prolongation and its transpose as restriction.
//! - `cycle`: the V-cycle and full multigrid (FMG).
//! - `galerkin`: the alternative Galerkin hierarchy
//!   ([`CoarseOperator::Galerkin`]): black-box (Dendy) operator-dependent
//!   interpolation from the stencil, `A_c = P^T A P` (nine-point coarse
//!   stencils, relaxed by four-colour Gauss-Seidel), energy-scaled coarse
//!   corrections; robust on high-contrast pressure-correction operators.
//! - `coarsest`: dense Cholesky on the coarsest level (at most
//!   [`MultigridConfig::coarsest_cells`] cells).
//!
//! Measured (tests/linear_solvers.rs, `cargo xtask bench poisson`): about 0.09
//! residual reduction per V(2,2) cycle for a constant coefficient and 0.12 to
//! 0.21 with a 5:1 jump across a bed surface, independent of the grid size
//! (grows slowly with it for the jump); one FMG pass is within the
//! discretisation error.
//!
//! The hierarchy is built on the first solve and kept while the operator stays
//! the same. Change is detected by [`DiffusionOperator::revision`], a number
//! that every `assemble` and `set_face_coefficients` call draws anew from a
//! global counter (no stencil compare): the same revision reuses the
//! hierarchy unchanged; a new revision on the same grid with the same
//! Dirichlet/Neumann sides (a coefficient update) refreshes it in place,
//! without allocating; anything else builds a new one. Whoever edits the
//! operator's public stencil arrays by hand must call
//! [`DiffusionOperator::mark_modified`]. [`Multigrid::setup`] builds the
//! hierarchy explicitly, [`Multigrid::update`] brings it up to date, and
//! [`Multigrid::setup_counts`] reports builds and refreshes. Nothing is
//! allocated inside the cycles.
//!
//! Pure-Neumann operators (no Dirichlet side, no diagonal term) are singular:
//! the solver then removes the mean of the right-hand side (its incompatible
//! part, which has no solution) and returns the zero-mean solution; the
//! reported residuals are those of the projected system.

mod coarsest;
mod cycle;
mod galerkin;
mod hierarchy;
mod smoother;
mod transfer;

use super::{check_system, stopping_residual, LinearSolver, SolveRequest, SolveStats};
use crate::error::SolverError;
use crate::operators::DiffusionOperator;
use coarsest::CoarsestSolver;
use cycle::{full_multigrid, v_cycle, v_cycle_residual, Smoothing};
use hierarchy::{side_kinds, Coarsening, Level, SideKind};
use transfer::Transfer;

/// Which cycle a multigrid solve iterates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Cycle {
    /// V-cycles from the given initial guess.
    #[default]
    V,
    /// Full multigrid (from the coarsest grid up, one V-cycle per level) as the
    /// first iteration — it reaches discretisation accuracy in one pass — then
    /// V-cycles until the tolerance is met.
    F,
}

/// Multigrid settings.
#[derive(Debug, Clone, PartialEq)]
pub struct MultigridConfig {
    /// Cycle type of [`LinearSolver::solve`].
    pub cycle: Cycle,
    /// Red-black Gauss-Seidel sweeps before the coarse-grid correction.
    pub pre_sweeps: usize,
    /// Sweeps after it (the preconditioner uses `pre_sweeps` for both, to stay symmetric).
    pub post_sweeps: usize,
    /// Post-smooth in reverse colour order (black, red) so that a cycle with
    /// `pre_sweeps == post_sweeps` is symmetric. The solver does not need that
    /// and converges about twice as fast per cycle with the same order
    /// (red, black) before and after; the CG preconditioner always uses the
    /// symmetric cycle.
    pub symmetric_smoothing: bool,
    /// Stop coarsening once a level has at most this many cells; that level is
    /// solved exactly (dense Cholesky).
    pub coarsest_cells: usize,
    /// Coarse-grid corrections per level and cycle: 1 is the V-cycle, 2 the
    /// W-cycle (about 1.5 times the work per cycle in 2-D; closer to the
    /// two-grid factor where errors accumulate over the levels, as on
    /// high-contrast pressure-correction operators).
    pub cycle_index: usize,
    /// Relaxation of the cycles.
    pub smoother: Smoother,
    /// How the coarse operators and the transfers are made.
    pub coarse_operator: CoarseOperator,
    /// Over-relaxation factor `omega` of the red cells in the red-black
    /// point sweeps (five-point levels; black cells stay plain
    /// Gauss-Seidel). 1 (the default) is Gauss-Seidel; about 1.3 saves one
    /// to two V-cycles in ten on Poisson (`cargo xtask bench poisson`);
    /// must lie in (0, 2).
    pub red_over_relaxation: f64,
    /// Sweeps `(pre, post)` of the V-cycles of a full-multigrid pass (the
    /// first iteration of [`Cycle::F`] and [`Multigrid::full_multigrid`])
    /// on every level but the finest; `None` (the default):
    /// `(pre_sweeps, post_sweeps)`, as the solve's cycles.
    pub fmg_sweeps: Option<(usize, usize)>,
    /// Sweeps `(pre, post)` of the last V-cycle of a full-multigrid pass,
    /// the one from the finest level (its coarser levels included);
    /// `None` (the default): those of [`MultigridConfig::fmg_sweeps`].
    pub fmg_finest_sweeps: Option<(usize, usize)>,
}

/// Coarse operators and transfers of the hierarchy.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CoarseOperator {
    /// Re-discretisation: series/parallel sums of the fine transmissibilities
    /// and operator-dependent bilinear interpolation (fastest on smooth
    /// coefficients: about 0.09 per V(2,2) cycle on Poisson).
    #[default]
    Rediscretised,
    /// Galerkin `A_c = P^T A P` with black-box (Dendy) operator-dependent
    /// interpolation `P` and `R = P^T` (nine-point coarse stencils,
    /// four-colour Gauss-Seidel on the coarse levels; see `galerkin.rs`).
    /// In standalone solves each coarse-grid correction that comes from an
    /// inexact coarse solve is scaled by the energy-minimising step
    /// `alpha = (f_c, u_c) / (u_c, A_c u_c)` (exact in the fine A-norm
    /// because `A_c` is Galerkin), so no cycle can increase the energy error
    /// whatever the coefficient contrast (W(2,2) on the 40 x 167 bubbling
    /// beds: 0.07-0.11 per cycle instead of 0.12-0.22). The CG
    /// preconditioner does not scale (it must stay a fixed linear operator;
    /// flexible CG with the scaled cycle measured 0.34 per iteration at
    /// 1024^2 and contrast 1e6 against 0.15 for plain PCG).
    Galerkin,
}

/// Relaxation used inside the cycles (the sweep-equivalent unit of the
/// benchmarks stays one red-black point sweep).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Smoother {
    /// Red-black point Gauss-Seidel, fused with the transfers (the fastest
    /// per sweep; enough for cells of aspect ratio up to about 2).
    #[default]
    RedBlack,
    /// Alternating zebra line Gauss-Seidel: exact tridiagonal solves along the
    /// even then odd x-lines, then the even then odd z-lines. About three
    /// times the cost of a point sweep; robust on stretched grids (cells 10:1
    /// or more in either direction, anywhere in the grid). Every level, the
    /// nine-point levels of a Galerkin hierarchy included.
    Lines,
    /// Per level: lines where the level has cells of aspect ratio above
    /// [`AUTO_LINES_ASPECT_RATIO`] (in either direction, anywhere), red-black
    /// points elsewhere. The default of [`MultigridConfig::galerkin`]: on
    /// uniform grids exactly the red-black cycle, on stretched ones lines
    /// where the cells need them.
    Auto,
}

/// Cell aspect ratio above which [`Smoother::Auto`] relaxes a level by lines
/// (point Gauss-Seidel smooths well up to about 2).
pub const AUTO_LINES_ASPECT_RATIO: f64 = 3.0;

impl Smoother {
    /// Whether a level with these faces is relaxed by lines.
    fn lines_on(self, level: &Level) -> bool {
        match self {
            Smoother::RedBlack => false,
            Smoother::Lines => true,
            Smoother::Auto => level.max_aspect_ratio() > AUTO_LINES_ASPECT_RATIO,
        }
    }
}

impl MultigridConfig {
    /// The smoothing of a solve's cycles (and of a full-multigrid pass):
    /// these sweeps and cycle index, energy-scaled corrections on the
    /// Galerkin hierarchy.
    fn smoothing(&self) -> Smoothing {
        Smoothing {
            pre: self.pre_sweeps,
            post: self.post_sweeps,
            symmetric: self.symmetric_smoothing,
            gamma: self.cycle_index,
            scaled: self.coarse_operator == CoarseOperator::Galerkin,
            galerkin: self.coarse_operator == CoarseOperator::Galerkin,
        }
    }

    /// The smoothing of a full-multigrid pass: that of the V-cycles from
    /// the coarser levels, and that of the finest level's cycle (see
    /// [`MultigridConfig::fmg_sweeps`], [`MultigridConfig::fmg_finest_sweeps`]).
    fn fmg_smoothing(&self) -> (Smoothing, Smoothing) {
        let with = |sweeps: Option<(usize, usize)>, s: Smoothing| match sweeps {
            Some((pre, post)) => Smoothing { pre, post, ..s },
            None => s,
        };
        let coarse = with(self.fmg_sweeps, self.smoothing());
        (coarse, with(self.fmg_finest_sweeps, coarse))
    }

    /// The F-solve of [`super::Backend::MultigridFmg`] (the electrostatics
    /// unit's default): a full-multigrid pass of V(1,1) cycles on the defect,
    /// then V(1,2) cycles, red cells over-relaxed by 1.35. On the
    /// constant-coefficient Poisson bench: 0.075 per cycle, 1e-8 from zero
    /// in 43-50 sweep-equivalents and the FMG pass in ~12 at 256^2-512^2,
    /// against 60-67 and ~16 for the same F-solve with V(2,2) cycles
    /// (docs/multigrid.md "Constant coefficients: the cycle mix").
    pub fn f_solve() -> Self {
        Self {
            cycle: Cycle::F,
            pre_sweeps: 1,
            post_sweeps: 2,
            red_over_relaxation: 1.35,
            fmg_sweeps: Some((1, 1)),
            ..Self::default()
        }
    }

    /// The Galerkin hierarchy ([`CoarseOperator::Galerkin`]) with W(2,2)
    /// cycles and [`Smoother::Auto`] (lines on the levels with stretched
    /// cells): the robust choice for pressure-correction operators
    /// (coefficient contrasts up to 1e6 and more, cells up to aspect ratio 10
    /// and beyond; the preconditioner of [`super::Backend::GalerkinCg`]).
    pub fn galerkin() -> Self {
        Self {
            coarse_operator: CoarseOperator::Galerkin,
            smoother: Smoother::Auto,
            cycle_index: 2,
            ..Self::default()
        }
    }
}

impl Default for MultigridConfig {
    fn default() -> Self {
        Self {
            cycle: Cycle::V,
            pre_sweeps: 2,
            post_sweeps: 2,
            symmetric_smoothing: false,
            coarsest_cells: 64,
            cycle_index: 1,
            smoother: Smoother::RedBlack,
            coarse_operator: CoarseOperator::Rediscretised,
            red_over_relaxation: 1.0,
            fmg_sweeps: None,
            fmg_finest_sweeps: None,
        }
    }
}

/// The levels, transfers and coarsest factorisation for one operator.
struct Hierarchy {
    levels: Vec<Level>,
    transfers: Vec<Transfer>,
    /// How each level is coarsened into the next (grid-only plans).
    coarsenings: Vec<Coarsening>,
    coarsest: CoarsestSolver,
    kinds: [SideKind; 4],
    singular: bool,
    /// [`DiffusionOperator::revision`] of the operator the values are from
    /// (0, never a revision, while a refresh is incomplete).
    revision: u64,
}

impl Hierarchy {
    fn build(op: &DiffusionOperator, config: &MultigridConfig) -> Result<Self, SolverError> {
        let kinds = side_kinds(op);
        let galerkin = config.coarse_operator == CoarseOperator::Galerkin;
        let mut levels = vec![Level::finest(op)?];
        if galerkin {
            levels[0].drop_resistances();
        }
        let mut transfers = Vec::new();
        let mut coarsenings = Vec::new();
        loop {
            let fine = levels.last().expect("at least the finest level");
            if fine.n_cells() <= config.coarsest_cells.max(1) {
                break;
            }
            let Some((mut coarse, mut plan)) = fine.coarse_structure(galerkin) else {
                break;
            };
            let mut transfer = Transfer::new(fine, &coarse, &kinds, galerkin);
            if transfer.coarsen(fine, &mut plan, &mut coarse).is_err() {
                break;
            }
            transfers.push(transfer);
            coarsenings.push(plan);
            levels.push(coarse);
        }
        let omega = config.red_over_relaxation;
        if !(omega > 0.0 && omega < 2.0) {
            return Err(SolverError::InvalidValue(format!(
                "red over-relaxation factor must lie in (0, 2), got {omega}"
            )));
        }
        for level in levels.iter_mut() {
            level.red_omega = omega;
            level.lines = config.smoother.lines_on(level);
            if level.lines {
                level.factor_lines();
            }
        }
        let singular = levels[0].is_singular();
        let coarsest = CoarsestSolver::new(levels.last().expect("non-empty"), singular)?;
        Ok(Self {
            levels,
            transfers,
            coarsenings,
            coarsest,
            kinds,
            singular,
            revision: op.revision(),
        })
    }

    /// True if the hierarchy's structure (grid levels, interpolation
    /// stencils, boundary kinds) is that of `op`'s grid and boundary
    /// conditions, so new values of `op` can be loaded in place.
    fn fits(&self, op: &DiffusionOperator) -> bool {
        let l = &self.levels[0];
        let g = op.grid();
        l.nx == g.nx()
            && l.nz == g.nz()
            && l.x_faces == g.x_faces()
            && l.z_faces == g.z_faces()
            && self.kinds == side_kinds(op)
    }

    /// Loads new operator values into this hierarchy in place (same
    /// structure, see [`Hierarchy::fits`]): the finest level, then level by
    /// level the transfer weights and the coarse operator, then the coarsest
    /// factorisation. Allocates nothing; the result is bit for bit what
    /// [`Hierarchy::build`] gives. Fails (leaving the hierarchy unusable)
    /// where `build` would fail or coarsen less.
    fn refresh(&mut self, op: &DiffusionOperator) -> Result<(), SolverError> {
        self.refresh_with(op, smoother::simd_available())
    }

    /// [`Hierarchy::refresh`] with the AVX2 kernels of the finest level's
    /// load, the transfer weights and the coarsening (`simd`, only where
    /// [`smoother::simd_available`]) or their scalar loops: the same bits.
    fn refresh_with(&mut self, op: &DiffusionOperator, simd: bool) -> Result<(), SolverError> {
        self.revision = 0;
        self.levels[0].load_finest_with(op, simd)?;
        for l in 0..self.transfers.len() {
            let (fine, rest) = self.levels[l..].split_first_mut().expect("l < levels");
            self.transfers[l].refresh_with(fine, simd);
            self.transfers[l].coarsen_with(fine, &mut self.coarsenings[l], &mut rest[0], simd)?;
        }
        for level in self.levels.iter_mut().filter(|l| l.lines) {
            level.factor_lines();
        }
        self.singular = self.levels[0].is_singular();
        self.coarsest
            .factor(self.levels.last().expect("non-empty"), self.singular)?;
        self.revision = op.revision();
        Ok(())
    }

    fn load(level: &mut Level, b: &[f64], x: &[f64]) {
        let nx = level.nx;
        for k in 0..level.nz {
            let q = level.at(0, k);
            level.f[q..q + nx].copy_from_slice(&b[k * nx..(k + 1) * nx]);
            level.u[q..q + nx].copy_from_slice(&x[k * nx..(k + 1) * nx]);
        }
    }

    /// [`Hierarchy::load`] of the right-hand side alone (for a pass that
    /// overwrites the whole iterate before reading it).
    fn load_rhs(level: &mut Level, b: &[f64]) {
        let nx = level.nx;
        for k in 0..level.nz {
            let q = level.at(0, k);
            level.f[q..q + nx].copy_from_slice(&b[k * nx..(k + 1) * nx]);
        }
    }

    fn store(level: &Level, x: &mut [f64]) {
        let nx = level.nx;
        for k in 0..level.nz {
            let q = level.at(0, k);
            x[k * nx..(k + 1) * nx].copy_from_slice(&level.u[q..q + nx]);
        }
    }

    /// Mean of the interior of a padded array.
    fn mean(level: &Level, v: &[f64]) -> f64 {
        let nx = level.nx;
        let mut s = 0.0;
        for k in 0..level.nz {
            let q = level.at(0, k);
            s += v[q..q + nx].iter().sum::<f64>();
        }
        s / level.n_cells() as f64
    }

    fn remove_mean(level: &mut Level, of_f: bool) {
        let m = Self::mean(level, if of_f { &level.f } else { &level.u });
        let nx = level.nx;
        for k in 0..level.nz {
            let q = level.at(0, k);
            let v = if of_f { &mut level.f } else { &mut level.u };
            v[q..q + nx].iter_mut().for_each(|x| *x -= m);
        }
    }

    /// Fine-grid residual norm; `zero_colour`: cells known to have zero residual.
    fn residual_norm(&self, zero_colour: Option<usize>) -> f64 {
        smoother::residual_norm_sq(&self.levels[0], zero_colour).sqrt()
    }

    fn rhs_norm(&self) -> f64 {
        let l = &self.levels[0];
        let nx = l.nx;
        (0..l.nz)
            .map(|k| {
                let q = l.at(0, k);
                l.f[q..q + nx].iter().map(|v| v * v).sum::<f64>()
            })
            .sum::<f64>()
            .sqrt()
    }
}

/// How often a [`Multigrid`] solver prepared its hierarchy.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SetupCounts {
    /// Hierarchies built from scratch (first operator, or a new grid or new
    /// boundary kinds): allocates.
    pub builds: usize,
    /// In-place refreshes for new values of an operator on the same grid with
    /// the same boundary kinds (e.g. after
    /// [`DiffusionOperator::set_face_coefficients`]): no allocation.
    pub refreshes: usize,
    /// Refreshes of the finest level alone, the coarse levels kept from an
    /// earlier operator ([`crate::linear::LinearSolver::reuse_coarse_levels`]
    /// of MG-PCG): no allocation.
    pub finest_refreshes: usize,
}

/// The hierarchy for `op`: the kept one if it was built from this revision of
/// the operator; the kept one refreshed in place with `op`'s values if the
/// grid and boundary kinds are the same (a coefficient update); else a new one.
fn prepare<'a>(
    hierarchy: &'a mut Option<Hierarchy>,
    counts: &mut SetupCounts,
    config: &MultigridConfig,
    op: &DiffusionOperator,
) -> Result<&'a mut Hierarchy, SolverError> {
    match hierarchy {
        Some(h) if h.revision == op.revision() => {}
        Some(h) if h.fits(op) => {
            counts.refreshes += 1;
            if h.refresh(op).is_err() {
                // Leave no half-updated hierarchy behind; a fresh build
                // reports the error, or coarsens less where a coarse level
                // lost its diagonal.
                counts.builds += 1;
                *hierarchy = None;
                *hierarchy = Some(Hierarchy::build(op, config)?);
            }
        }
        _ => {
            counts.builds += 1;
            *hierarchy = Some(Hierarchy::build(op, config)?);
        }
    }
    Ok(hierarchy.as_mut().expect("set up above"))
}

/// Geometric multigrid solver (standalone, or as the preconditioner of
/// [`super::cg::Cg::with_multigrid`]).
pub struct Multigrid {
    config: MultigridConfig,
    hierarchy: Option<Hierarchy>,
    counts: SetupCounts,
    /// Residual norm after each iteration of the last solve (index 0: initial).
    history: Vec<f64>,
    /// See [`crate::linear::LinearSolver::reuse_coarse_levels`].
    reuse_coarse: bool,
}

impl Multigrid {
    /// A solver with the given settings (the hierarchy is built on first use).
    pub fn new(config: MultigridConfig) -> Self {
        Self {
            config,
            hierarchy: None,
            counts: SetupCounts::default(),
            history: Vec::new(),
            reuse_coarse: false,
        }
    }

    /// The settings.
    pub fn config(&self) -> &MultigridConfig {
        &self.config
    }

    /// Builds the hierarchy for `op` now (also done automatically by a solve
    /// when the operator differs from the one the hierarchy was built for).
    pub fn setup(&mut self, op: &DiffusionOperator) -> Result<(), SolverError> {
        self.counts.builds += 1;
        self.hierarchy = Some(Hierarchy::build(op, &self.config)?);
        Ok(())
    }

    /// Brings the hierarchy up to date with `op` as a solve would: nothing if
    /// it was prepared for this [`DiffusionOperator::revision`], an in-place
    /// refresh (no allocation) if only the operator's values changed, a build
    /// otherwise. Lets a caller pay the refresh where it chooses.
    pub fn update(&mut self, op: &DiffusionOperator) -> Result<(), SolverError> {
        self.prepare(op).map(|_| ())
    }

    /// How many hierarchies this solver built and refreshed in place so far
    /// (a solve with an unchanged operator does neither).
    pub fn setup_counts(&self) -> SetupCounts {
        self.counts
    }

    /// Grid sizes `(nx, nz)` of the levels, finest first (empty before setup).
    pub fn level_sizes(&self) -> Vec<(usize, usize)> {
        self.hierarchy
            .as_ref()
            .map(|h| h.levels.iter().map(|l| (l.nx, l.nz)).collect())
            .unwrap_or_default()
    }

    /// Residual 2-norms of the last solve: the initial one, then one per iteration.
    pub fn residual_history(&self) -> &[f64] {
        &self.history
    }

    fn prepare(&mut self, op: &DiffusionOperator) -> Result<&mut Hierarchy, SolverError> {
        prepare(&mut self.hierarchy, &mut self.counts, &self.config, op)
    }

    /// One full-multigrid pass for `op x = b` (from the coarsest grid up, one
    /// V-cycle per level), overwriting `x`; no tolerance, no iteration. Its
    /// error is within a small factor of the discretisation error.
    pub fn full_multigrid(
        &mut self,
        op: &DiffusionOperator,
        b: &[f64],
        x: &mut [f64],
    ) -> Result<(), SolverError> {
        check_system(op, b, x)?;
        let (coarse, finest) = self.config.fmg_smoothing();
        let h = prepare(&mut self.hierarchy, &mut self.counts, &self.config, op)?;
        // FMG replaces every value of the finest iterate: `x` is not read.
        Hierarchy::load_rhs(&mut h.levels[0], b);
        if h.singular {
            Hierarchy::remove_mean(&mut h.levels[0], true);
        }
        full_multigrid(
            &mut h.levels,
            &mut h.transfers,
            &mut h.coarsest,
            coarse,
            finest,
            None,
        );
        if h.singular {
            Hierarchy::remove_mean(&mut h.levels[0], false);
        }
        Hierarchy::store(&h.levels[0], x);
        Ok(())
    }

    /// Applies `sweeps` forward red-black Gauss-Seidel sweeps for `op x = b`
    /// on the finest grid only (the smoother alone; also the unit of cost that
    /// `cargo xtask bench poisson` reports multigrid in).
    pub fn smooth(
        &mut self,
        op: &DiffusionOperator,
        b: &[f64],
        x: &mut [f64],
        sweeps: usize,
    ) -> Result<(), SolverError> {
        check_system(op, b, x)?;
        let h = prepare(&mut self.hierarchy, &mut self.counts, &self.config, op)?;
        Hierarchy::load(&mut h.levels[0], b, x);
        for _ in 0..sweeps {
            smoother::sweep(&mut h.levels[0], true);
        }
        Hierarchy::store(&h.levels[0], x);
        Ok(())
    }

    /// One symmetric V-cycle (`pre_sweeps` before and after) applied to `r`
    /// from `z = 0`: `z ~ A^-1 r`, the preconditioner of CG.
    pub fn precondition(
        &mut self,
        op: &DiffusionOperator,
        r: &[f64],
        z: &mut [f64],
    ) -> Result<(), SolverError> {
        check_preconditioner_vectors(op.len(), r, z)?;
        self.prepare(op)?;
        self.apply_preconditioner(r, z)
    }

    /// Renews only the finest level of a kept hierarchy for `op` (its
    /// operator, as [`Hierarchy::refresh`] loads it) and keeps the transfers,
    /// the coarse levels and the coarsest factor of the operator they were
    /// made for. Returns false where that is not possible and a full
    /// [`Multigrid::prepare_for`] is needed: no hierarchy or one of another
    /// grid or boundary kinds, a single level (the finest is the coarsest,
    /// whose factor would be stale), the finest level relaxed by lines, a
    /// change of singularity (pure Neumann or not), or a finest level that
    /// cannot be loaded (a non-positive diagonal: the hierarchy is dropped,
    /// so that the full preparation builds afresh and reports it). For the
    /// preconditioner of MG-PCG only: a standalone cycle needs its coarse
    /// levels to match.
    pub(crate) fn refresh_finest_level(
        &mut self,
        op: &DiffusionOperator,
    ) -> Result<bool, SolverError> {
        let Some(h) = self.hierarchy.as_mut() else {
            return Ok(false);
        };
        if h.revision == op.revision() {
            return Ok(true);
        }
        if !h.fits(op) || h.levels.len() < 2 || h.levels[0].lines {
            return Ok(false);
        }
        h.revision = 0;
        if h.levels[0]
            .load_finest_with(op, smoother::simd_available())
            .is_err()
        {
            // Leave no half-loaded hierarchy behind: the full preparation
            // builds afresh and reports the error (or coarsens less).
            self.hierarchy = None;
            return Ok(false);
        }
        if h.levels[0].is_singular() != h.singular {
            // The coarsest factor was made for the other case: a full refresh.
            return Ok(false);
        }
        h.revision = op.revision();
        self.counts.finest_refreshes += 1;
        Ok(true)
    }

    /// [`Multigrid::prepare_for`] that also renews the coarse levels of a
    /// hierarchy whose finest level [`Multigrid::refresh_finest_level`]
    /// already loaded for `op`.
    pub(crate) fn prepare_all_for(&mut self, op: &DiffusionOperator) -> Result<(), SolverError> {
        if let Some(h) = self.hierarchy.as_mut() {
            h.revision = 0;
        }
        self.prepare_for(op)
    }

    /// Builds (or keeps) the hierarchy for `op`, for a sequence of
    /// [`Multigrid::apply_preconditioner`] calls with that operator.
    pub(crate) fn prepare_for(&mut self, op: &DiffusionOperator) -> Result<(), SolverError> {
        self.prepare(op).map(|_| ())
    }

    /// The symmetric V-cycle of [`Multigrid::precondition`] for the operator of
    /// the last `prepare_for` / solve, without re-checking it (CG calls this
    /// every iteration with one operator). `r` and `z` must have its length.
    pub(crate) fn apply_preconditioner(
        &mut self,
        r: &[f64],
        z: &mut [f64],
    ) -> Result<(), SolverError> {
        let nu = self.config.pre_sweeps;
        let h = self.hierarchy.as_mut().ok_or_else(|| {
            SolverError::InvalidValue("multigrid preconditioner used before setup".into())
        })?;
        let level = &mut h.levels[0];
        check_preconditioner_vectors(level.n_cells(), r, z)?;
        let nx = level.nx;
        for k in 0..level.nz {
            let q = level.at(0, k);
            level.f[q..q + nx].copy_from_slice(&r[k * nx..(k + 1) * nx]);
        }
        level.u.iter_mut().for_each(|v| *v = 0.0);
        if h.singular {
            Hierarchy::remove_mean(&mut h.levels[0], true);
        }
        v_cycle(
            &mut h.levels,
            &mut h.transfers,
            &mut h.coarsest,
            Smoothing {
                pre: nu,
                post: nu,
                symmetric: true,
                gamma: self.config.cycle_index,
                // A fixed linear (and symmetric) preconditioner for CG: no
                // energy scaling, which is a nonlinear function of `r`.
                scaled: false,
                galerkin: self.config.coarse_operator == CoarseOperator::Galerkin,
            },
        );
        if h.singular {
            Hierarchy::remove_mean(&mut h.levels[0], false);
        }
        Hierarchy::store(&h.levels[0], z);
        Ok(())
    }
}

/// `r` and `z` of a preconditioner application must both have `n` values.
fn check_preconditioner_vectors(n: usize, r: &[f64], z: &[f64]) -> Result<(), SolverError> {
    if r.len() != n || z.len() != n {
        return Err(SolverError::SizeMismatch {
            what: "preconditioner vectors".into(),
            expected: n,
            got: if r.len() != n { r.len() } else { z.len() },
        });
    }
    Ok(())
}

/// A standalone solve with kept coarse levels
/// ([`crate::linear::LinearSolver::reuse_coarse_levels`]) renews the whole
/// hierarchy after a cycle that reduces the residual by less than this
/// factor (a V(2,2) cycle of a hierarchy that fits reduces it by 0.1-0.2 on
/// the CFD's operators: docs/multigrid.md "The CFD's own operators"; the
/// residual of a standalone cycle, unlike PCG's, is a guide to its
/// convergence).
const KEPT_FACTOR: f64 = 0.5;

impl LinearSolver for Multigrid {
    fn reuse_coarse_levels(&mut self, reuse: bool) {
        self.reuse_coarse = reuse;
    }

    fn name(&self) -> String {
        match self.config.cycle {
            Cycle::V => "multigrid-V".into(),
            Cycle::F => "multigrid-F".into(),
        }
    }

    /// Multigrid cycles until `||b - A x|| <= max(rel_tol ||b||, abs_tol)`
    /// (and, with a reduction, `reduction` times the initial residual; see
    /// [`LinearSolver::solve_reduction`]); [`SolverError::NotConverged`]
    /// after `max_iterations` cycles (then `x` holds the last iterate).
    fn solve_request(&mut self, request: SolveRequest<'_>) -> Result<SolveStats, SolverError> {
        let (op, b, x) = (request.op, request.b, request.x);
        let opts = request.opts;
        check_system(op, b, x)?;
        let method = self.name();
        let cycle = self.config.cycle;
        let smoothing = self.config.smoothing();
        let (fmg_coarse, fmg_finest) = self.config.fmg_smoothing();
        self.history.clear();
        self.history.reserve(opts.max_iterations + 1);
        // With `reuse_coarse_levels`, a hierarchy of this grid renews only
        // its finest level (then `prepare` finds it up to date).
        let mut kept = self.reuse_coarse && self.refresh_finest_level(op)?;
        let mut h = prepare(&mut self.hierarchy, &mut self.counts, &self.config, op)?;
        // From zero the residual is the right-hand side (`f - A 0 = f`
        // exactly, summed in the same order): no residual pass. An F-cycle
        // from zero starts with FMG, which replaces the whole iterate: no
        // copy of the zeros either.
        let zero_start = x.iter().all(|v| *v == 0.0);
        if zero_start && cycle == Cycle::F && opts.max_iterations >= 1 {
            Hierarchy::load_rhs(&mut h.levels[0], b);
        } else {
            Hierarchy::load(&mut h.levels[0], b, x);
        }
        if h.singular {
            Hierarchy::remove_mean(&mut h.levels[0], true);
        }
        let rhs_norm = h.rhs_norm();
        let initial_residual = if zero_start {
            rhs_norm
        } else {
            h.residual_norm(None)
        };
        let target = stopping_residual(opts, rhs_norm, initial_residual, request.reduction)?;
        self.history.push(initial_residual);
        let mut stats = SolveStats {
            method,
            iterations: 0,
            initial_residual,
            final_residual: initial_residual,
            rhs_norm,
        };
        if initial_residual <= target {
            return Ok(stats);
        }
        for it in 1..=opts.max_iterations {
            let mut zero_colour = smoothing.zero_residual_colour(&h.levels[0]);
            let mut fused = None;
            if it == 1 && cycle == Cycle::F {
                // FMG on the defect: e = FMG(b - A x), x += e (x keeps the warm start).
                zero_colour = fmg_finest.zero_residual_colour(&h.levels[0]);
                let fine = &mut h.levels[0];
                let warm = !zero_start;
                if warm {
                    for k in 0..fine.nz {
                        for i in 0..fine.nx {
                            let q = fine.at(i, k);
                            fine.f[q] = smoother::residual_at(fine, q);
                        }
                    }
                }
                // From zero (and not singular) the residual norm of the
                // result is summed inside the finest cycle's last pass.
                fused = full_multigrid(
                    &mut h.levels,
                    &mut h.transfers,
                    &mut h.coarsest,
                    fmg_coarse,
                    fmg_finest,
                    (!warm && !h.singular).then_some(zero_colour),
                );
                if warm {
                    let fine = &mut h.levels[0];
                    let nx = fine.nx;
                    for k in 0..fine.nz {
                        let q = fine.at(0, k);
                        for i in 0..nx {
                            fine.u[q + i] += x[k * nx + i];
                            fine.f[q + i] = b[k * nx + i];
                        }
                    }
                    if h.singular {
                        Hierarchy::remove_mean(&mut h.levels[0], true);
                    }
                    zero_colour = None;
                }
            } else if !h.singular {
                // The residual norm summed inside the cycle's last pass.
                fused = Some(v_cycle_residual(
                    &mut h.levels,
                    &mut h.transfers,
                    &mut h.coarsest,
                    smoothing,
                    zero_colour,
                ));
            } else {
                v_cycle(&mut h.levels, &mut h.transfers, &mut h.coarsest, smoothing);
            }
            if h.singular {
                Hierarchy::remove_mean(&mut h.levels[0], false);
            }
            let rn = match fused.take() {
                Some(norm_sq) => norm_sq.sqrt(),
                None => h.residual_norm(zero_colour),
            };
            self.history.push(rn);
            stats.iterations = it;
            stats.final_residual = rn;
            if !rn.is_finite() {
                return Err(SolverError::InvalidValue(format!(
                    "multigrid diverged: residual {rn} after {it} cycles"
                )));
            }
            if rn <= target {
                Hierarchy::store(&h.levels[0], x);
                return Ok(stats);
            }
            // Kept coarse levels that no longer describe the operator: a
            // cycle that reduced the residual by less than KEPT_FACTOR.
            // Renew the whole hierarchy and go on from the iterate (once).
            let previous = self.history[self.history.len() - 2];
            if kept && rn > KEPT_FACTOR * previous {
                kept = false;
                Hierarchy::store(&h.levels[0], x);
                h.revision = 0;
                h = prepare(&mut self.hierarchy, &mut self.counts, &self.config, op)?;
                Hierarchy::load(&mut h.levels[0], b, x);
                if h.singular {
                    Hierarchy::remove_mean(&mut h.levels[0], true);
                }
            }
        }
        Hierarchy::store(&h.levels[0], x);
        Err(SolverError::NotConverged {
            method: stats.method.clone(),
            iterations: stats.iterations,
            relative_residual: stats.relative_residual(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::{Field, Location};
    use crate::grid::{Geometry, Grid};
    use crate::operators::{harmonic_face_coefficients, ScalarBc, SideBc};
    use crate::Boundaries;

    /// A pseudo-random number in [0, 1) of `(a, b)` and `seed`.
    fn hash(a: f64, b: f64, seed: u64) -> f64 {
        let mut h = a.to_bits() ^ b.to_bits().rotate_left(29) ^ seed;
        h ^= h >> 33;
        h = h.wrapping_mul(0xff51_afd7_ed55_8ccd);
        h ^= h >> 33;
        (h >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Every level's arrays and every transfer's weights, bit for bit.
    fn assert_same(a: &Hierarchy, b: &Hierarchy, what: &str) {
        let same = |x: &[f64], y: &[f64]| {
            x.len() == y.len() && x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits())
        };
        let same_w = |x: &[[f32; 2]], y: &[[f32; 2]]| {
            x.len() == y.len()
                && x.iter().zip(y).all(|(p, q)| {
                    p[0].to_bits() == q[0].to_bits() && p[1].to_bits() == q[1].to_bits()
                })
        };
        assert_eq!(a.levels.len(), b.levels.len(), "{what}");
        for (l, (x, y)) in a.levels.iter().zip(&b.levels).enumerate() {
            let arrays = |v: &Level| {
                [
                    v.west.clone(),
                    v.south.clone(),
                    v.diag.clone(),
                    v.inv_diag.clone(),
                    v.extra_diag.clone(),
                    v.rx.clone(),
                    v.rz.clone(),
                    v.sw.clone(),
                    v.se.clone(),
                    v.boundary_t.concat(),
                ]
            };
            for (n, (p, q)) in arrays(x).iter().zip(&arrays(y)).enumerate() {
                assert!(
                    same(p, q),
                    "{what}: level {l} ({}x{}) array {n}",
                    x.nx,
                    x.nz
                );
            }
        }
        for (l, (x, y)) in a.transfers.iter().zip(&b.transfers).enumerate() {
            assert!(same_w(&x.wx, &y.wx), "{what}: transfer {l} wx");
            assert!(same_w(&x.wz, &y.wz), "{what}: transfer {l} wz");
        }
    }

    /// The default (re-discretised) and the Galerkin configurations, each
    /// coarsening down to `coarsest_cells`.
    fn both_coarse_operators(coarsest_cells: usize) -> [MultigridConfig; 2] {
        [
            MultigridConfig {
                coarsest_cells,
                ..Default::default()
            },
            MultigridConfig {
                coarsest_cells,
                ..MultigridConfig::galerkin()
            },
        ]
    }

    /// The coarsest level's banded Cholesky solves its level exactly:
    /// five-point (re-discretised) and nine-point (Galerkin) coarsest
    /// levels, Dirichlet and singular pure-Neumann, with coefficients of
    /// contrast 100 (a band too narrow would leave a residual of the order of
    /// the dropped fill, not round-off).
    #[test]
    fn the_coarsest_factor_solves_its_level_exactly() {
        let g =
            Grid::uniform(Geometry::Planar, 28, 36, 1.0, 1.2, Boundaries::closed_box()).unwrap();
        let c = Field::from_fn_cells(&g, |x, z| 10f64.powf(2.0 * hash(x, z, 3)));
        let (kx, kz) = harmonic_face_coefficients(&g, &c).unwrap();
        for bc in [
            ScalarBc::all(SideBc::zero_value()),
            ScalarBc::all(SideBc::zero_gradient()),
        ] {
            let op = DiffusionOperator::assemble(&g, kx.clone(), kz.clone(), bc).unwrap();
            for config in both_coarse_operators(80) {
                let galerkin = config.coarse_operator == CoarseOperator::Galerkin;
                let mut h = Hierarchy::build(&op, &config).unwrap();
                let level = h.levels.last_mut().unwrap();
                assert!(
                    level.n_cells() > 20 && level.nx > 2,
                    "a coarsest level with a band"
                );
                assert_eq!(level.is_nine_point(), galerkin);
                // A right-hand side with zero sum (compatible when singular).
                let cells: Vec<usize> = (0..level.nz)
                    .flat_map(|k| (0..level.nx).map(move |i| (i, k)))
                    .map(|(i, k)| level.at(i, k))
                    .collect();
                let mut f: Vec<f64> = cells
                    .iter()
                    .map(|&q| hash(q as f64, 0.25, 5) - 0.5)
                    .collect();
                let mean = f.iter().sum::<f64>() / f.len() as f64;
                f.iter_mut().for_each(|v| *v -= mean);
                for (&q, v) in cells.iter().zip(&f) {
                    level.f[q] = *v;
                }
                h.coarsest.solve(level);
                let residual = |q: usize| {
                    if galerkin {
                        smoother::residual_at9(level, q)
                    } else {
                        smoother::residual_at(level, q)
                    }
                };
                let r = cells
                    .iter()
                    .map(|&q| residual(q).powi(2))
                    .sum::<f64>()
                    .sqrt();
                let fnorm = f.iter().map(|v| v * v).sum::<f64>().sqrt();
                assert!(
                    r <= 1e-11 * fnorm,
                    "galerkin {galerkin}, singular {}: residual {r:e} of {fnorm:e}",
                    h.singular
                );
            }
        }
    }

    #[test]
    fn simd_refresh_equals_scalar_refresh_bit_for_bit() {
        if !smoother::simd_available() {
            eprintln!("no AVX2 here: only the scalar path runs");
        }
        let dirichlet = ScalarBc::all(SideBc::zero_value());
        let neumann = ScalarBc::all(SideBc::zero_gradient());
        let mixed = ScalarBc {
            west: SideBc::zero_gradient(),
            east: SideBc::zero_value(),
            south: SideBc::zero_gradient(),
            north: SideBc::zero_value(),
        };
        // (geometry, boundaries, bc, stretched): planar Dirichlet, Neumann
        // (singular) and mixed; the r-z axis (west) with walls elsewhere.
        let cases = [
            (
                Geometry::Planar,
                Boundaries::closed_box(),
                &dirichlet,
                false,
            ),
            (Geometry::Planar, Boundaries::closed_box(), &neumann, false),
            (Geometry::Planar, Boundaries::column(), &mixed, true),
            (
                Geometry::Axisymmetric,
                Boundaries::axisymmetric_column(),
                &dirichlet,
                false,
            ),
            (
                Geometry::Axisymmetric,
                Boundaries::axisymmetric_column(),
                &mixed,
                true,
            ),
        ];
        // Even and odd sizes, rows shorter than a vector block, every
        // remainder of the blocks, and anisotropic cells (semi-coarsening
        // along z, then along x).
        let sizes = [
            (6, 5, 1.0, 0.8),
            (9, 8, 1.0, 0.8),
            (16, 16, 1.0, 1.0),
            (37, 22, 1.0, 0.6),
            (40, 31, 1.0, 0.7),
            (33, 33, 1.0, 1.0),
            (75, 10, 1.0, 0.15),
            (24, 40, 0.1, 1.0),
        ];
        let configs = both_coarse_operators(4);
        let mut seed = 7;
        let mut checked = 0;
        for (geometry, boundaries, bc, stretched) in cases {
            for (nx, nz, lx, lz) in sizes {
                let (xf, zf) = if stretched {
                    (
                        Grid::stretched_faces(nx, lx, 1.07).unwrap(),
                        Grid::stretched_faces(nz, lz, 0.95).unwrap(),
                    )
                } else {
                    let f = |n: usize, l: f64| (0..=n).map(|j| l * j as f64 / n as f64).collect();
                    (f(nx, lx), f(nz, lz))
                };
                let g = Grid::from_faces(geometry, xf, zf, boundaries).unwrap();
                // Coefficients of contrast 100; with `holes`, faces that
                // conduct nothing (and a non-flux diagonal term V / dt, so
                // that no cell is cut off).
                let op = |seed: u64, holes: bool| {
                    let c = Field::from_fn_cells(&g, |x, z| 10f64.powf(2.0 * hash(x, z, seed)));
                    let (kx, kz) = harmonic_face_coefficients(&g, &c).unwrap();
                    let (mut kx, mut kz) = (kx.into_vec(), kz.into_vec());
                    if holes {
                        for (j, k) in kx.iter_mut().chain(kz.iter_mut()).enumerate() {
                            if hash(j as f64, 0.5, seed) < 0.2 {
                                *k = 0.0;
                            }
                        }
                    }
                    let mut op = DiffusionOperator::assemble(
                        &g,
                        Field::from_vec(&g, Location::FaceX, kx).unwrap(),
                        Field::from_vec(&g, Location::FaceZ, kz).unwrap(),
                        bc.clone(),
                    )
                    .unwrap();
                    if holes {
                        for (p, d) in op.diag.iter_mut().enumerate() {
                            *d += 0.5 * hash(p as f64, 1.5, seed) * g.cell_volume(p % nx, p / nx);
                        }
                    }
                    op
                };
                for config in &configs {
                    for holes in [false, true] {
                        seed += 2;
                        let (op1, op2) = (op(seed, holes), op(seed + 1, !holes));
                        let what = format!(
                            "{geometry:?} {bc:?} {nx}x{nz} stretched {stretched} holes {holes} \
                             {:?}",
                            config.coarse_operator
                        );
                        let mut simd = Hierarchy::build(&op1, config).unwrap();
                        let mut scalar = Hierarchy::build(&op1, config).unwrap();
                        assert!(simd.levels.len() >= 2, "{what}");
                        // New values, then the first ones again: every array
                        // is rewritten by each path.
                        for next in [&op2, &op1] {
                            simd.refresh_with(next, true).unwrap();
                            scalar.refresh_with(next, false).unwrap();
                            assert_same(&simd, &scalar, &what);
                            // A build (the vector kernels where there are)
                            // gives the same as well.
                            let built = Hierarchy::build(next, config).unwrap();
                            assert_same(&built, &scalar, &what);
                            checked += 1;
                        }
                    }
                }
            }
        }
        assert_eq!(checked, 5 * 8 * 2 * 2 * 2);
    }
}
