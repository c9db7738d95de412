//! faer sparse direct solve: a sparse Cholesky (`L L^T`) factorisation of
//! exactly the assembled five-point operator, the reference backend.
//!
//! The matrix is built from the operator's own stencil arrays (`diag`, `west`,
//! `east`, `south`, `north`), so it is the same discrete operator the iterative
//! solvers apply. The symbolic analysis (fill-reducing ordering, elimination
//! tree) is kept while the sparsity pattern (grid size) stays the same, and the
//! numeric factorisation is kept while the operator's values stay the same, so
//! repeated solves with one operator cost two triangular solves each.
//!
//! A pure-Neumann operator (no Dirichlet side and no diagonal term) is singular;
//! it is rejected with [`SolverError::Direct`] rather than factorised.

use super::{
    check_finite_norm, checked_residual, is_singular, norm2, LinearSolver, SolveRequest, SolveStats,
};
use crate::error::SolverError;
use crate::operators::DiffusionOperator;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMat, Triplet};
use faer::{MatMut, Side};

/// The operator values a factorisation was computed from (to detect changes).
struct Factored {
    nx: usize,
    nz: usize,
    stencil: [Vec<f64>; 5],
    llt: Llt<usize, f64>,
}

/// Sparse Cholesky of the assembled operator (faer), reused between solves of
/// the same operator.
#[derive(Default)]
pub struct Direct {
    /// Symbolic analysis, reusable for any operator on a grid of this size.
    symbolic: Option<(usize, usize, SymbolicLlt<usize>)>,
    factored: Option<Factored>,
}

impl Direct {
    /// A new direct solver (nothing is factorised until the first solve).
    pub fn new() -> Self {
        Self::default()
    }

    /// Analyses and factorises `op` now (a later solve with the same operator
    /// reuses the factorisation).
    pub fn factorize(&mut self, op: &DiffusionOperator) -> Result<(), SolverError> {
        if is_singular(op) {
            return Err(SolverError::Direct(
                "the operator is singular (pure Neumann: no Dirichlet side and no diagonal term); \
                 fix the value on at least one side"
                    .into(),
            ));
        }
        let (nx, nz) = (op.grid().nx(), op.grid().nz());
        let matrix = lower_triangle(op)?;
        let symbolic = match &self.symbolic {
            Some((sx, sz, s)) if *sx == nx && *sz == nz => s.clone(),
            _ => {
                let s = SymbolicLlt::try_new(matrix.symbolic(), Side::Lower)
                    .map_err(|e| SolverError::Direct(format!("symbolic analysis failed: {e:?}")))?;
                self.symbolic = Some((nx, nz, s.clone()));
                s
            }
        };
        let llt =
            Llt::try_new_with_symbolic(symbolic, matrix.as_ref(), Side::Lower).map_err(|e| {
                SolverError::Direct(format!(
                    "Cholesky factorisation failed (matrix not positive definite?): {e:?}"
                ))
            })?;
        self.factored = Some(Factored {
            nx,
            nz,
            stencil: [
                op.diag.clone(),
                op.west.clone(),
                op.east.clone(),
                op.south.clone(),
                op.north.clone(),
            ],
            llt,
        });
        Ok(())
    }

    /// True if the kept factorisation is of exactly this operator.
    fn is_factorisation_of(&self, op: &DiffusionOperator) -> bool {
        match &self.factored {
            None => false,
            Some(f) => {
                f.nx == op.grid().nx()
                    && f.nz == op.grid().nz()
                    && f.stencil[0] == op.diag
                    && f.stencil[1] == op.west
                    && f.stencil[2] == op.east
                    && f.stencil[3] == op.south
                    && f.stencil[4] == op.north
            }
        }
    }
}

/// The lower triangle (row >= column) of the operator as a faer CSC matrix.
fn lower_triangle(op: &DiffusionOperator) -> Result<SparseColMat<usize, f64>, SolverError> {
    let nx = op.grid().nx();
    let n = op.len();
    let mut triplets = Vec::with_capacity(3 * n);
    for p in 0..n {
        triplets.push(Triplet::new(p, p, op.diag[p]));
        // East and north neighbours have larger indices: (row, col) = (neighbour, p).
        if p % nx + 1 < nx && op.east[p] != 0.0 {
            triplets.push(Triplet::new(p + 1, p, -op.east[p]));
        }
        if p + nx < n && op.north[p] != 0.0 {
            triplets.push(Triplet::new(p + nx, p, -op.north[p]));
        }
    }
    SparseColMat::try_new_from_triplets(n, n, &triplets)
        .map_err(|e| SolverError::Direct(format!("could not build the sparse matrix: {e:?}")))
}

impl LinearSolver for Direct {
    fn name(&self) -> String {
        "faer-cholesky".into()
    }

    /// Solves `op x = b` exactly (to rounding); `x` on entry is ignored except
    /// for the reported initial residual. The options and the reduction are
    /// not used: a direct solve has no iterations to stop, and meets any
    /// reduction by construction.
    fn solve_request(&mut self, request: SolveRequest<'_>) -> Result<SolveStats, SolverError> {
        let (op, b, x) = (request.op, request.b, request.x);
        let mut r = checked_residual(op, b, x)?;
        let initial_residual = norm2(&r);
        let n = op.len();
        if !self.is_factorisation_of(op) {
            self.factorize(op)?;
        }
        let f = self.factored.as_ref().expect("factorised above");
        x.copy_from_slice(b);
        f.llt
            .solve_in_place(MatMut::from_column_major_slice_mut(x, n, 1));
        if x.iter().any(|v| !v.is_finite()) {
            return Err(SolverError::Direct(
                "the triangular solves produced NaN or infinity".into(),
            ));
        }
        op.residual(x, b, &mut r);
        let (final_residual, rhs_norm) = (norm2(&r), norm2(b));
        check_finite_norm("right-hand side", rhs_norm)?;
        check_finite_norm("residual", final_residual)?;
        Ok(SolveStats {
            method: self.name(),
            iterations: 1,
            initial_residual,
            final_residual,
            rhs_norm,
        })
    }
}
