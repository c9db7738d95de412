//! A nonsymmetric five-point linear system on a structured grid and its
//! solution by faer's sparse LU with partial pivoting (faer 0.24), used by the
//! implicit charge transport step (physics.md 3.5).
//!
//! The symbolic factorisation (fill-reducing column ordering, elimination
//! structure) depends only on the sparsity pattern, which is the same every
//! step on a given grid, so it is computed once and reused; a pattern change
//! is detected and triggers a new symbolic factorisation.

use crate::error::{Result, TribochargingError};
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::{SparseColMat, Triplet};

/// `A x = b` with one row per cell (row-major, `p = k nx + i`): the diagonal and
/// the four neighbour entries as they appear in `A` (off-diagonals are usually
/// negative), and the right-hand side.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FivePointSystem {
    pub nx: usize,
    pub nz: usize,
    pub diag: Vec<f64>,
    pub west: Vec<f64>,
    pub east: Vec<f64>,
    pub south: Vec<f64>,
    pub north: Vec<f64>,
    pub rhs: Vec<f64>,
}

impl FivePointSystem {
    /// A zero system on `nx * nz` cells.
    pub fn zeros(nx: usize, nz: usize) -> Self {
        let n = nx * nz;
        Self {
            nx,
            nz,
            diag: vec![0.0; n],
            west: vec![0.0; n],
            east: vec![0.0; n],
            south: vec![0.0; n],
            north: vec![0.0; n],
            rhs: vec![0.0; n],
        }
    }

    fn len(&self) -> usize {
        self.diag.len()
    }

    /// `A x`.
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        let (nx, nz) = (self.nx, self.nz);
        let mut y = vec![0.0; self.len()];
        for k in 0..nz {
            for i in 0..nx {
                let p = k * nx + i;
                let mut v = self.diag[p] * x[p];
                if i > 0 {
                    v += self.west[p] * x[p - 1];
                }
                if i + 1 < nx {
                    v += self.east[p] * x[p + 1];
                }
                if k > 0 {
                    v += self.south[p] * x[p - nx];
                }
                if k + 1 < nz {
                    v += self.north[p] * x[p + nx];
                }
                y[p] = v;
            }
        }
        y
    }

    /// The entries as triplets, in a fixed pattern (all existing neighbours,
    /// explicit zeros included).
    fn triplets(&self) -> Vec<Triplet<usize, usize, f64>> {
        let (nx, nz) = (self.nx, self.nz);
        let mut t = Vec::with_capacity(5 * self.len());
        for k in 0..nz {
            for i in 0..nx {
                let p = k * nx + i;
                if k > 0 {
                    t.push(Triplet::new(p, p - nx, self.south[p]));
                }
                if i > 0 {
                    t.push(Triplet::new(p, p - 1, self.west[p]));
                }
                t.push(Triplet::new(p, p, self.diag[p]));
                if i + 1 < nx {
                    t.push(Triplet::new(p, p + 1, self.east[p]));
                }
                if k + 1 < nz {
                    t.push(Triplet::new(p, p + nx, self.north[p]));
                }
            }
        }
        t
    }
}

/// faer sparse LU with a cached symbolic factorisation.
#[derive(Debug, Clone, Default)]
pub(crate) struct SparseLuSolver {
    cached: Option<(Vec<usize>, Vec<usize>, SymbolicLu<usize>)>,
}

impl SparseLuSolver {
    /// Solves the system; returns `x` and the relative residual `||b - A x|| / ||b||`
    /// (absolute when `b = 0`).
    pub fn solve(&mut self, system: &FivePointSystem) -> Result<(Vec<f64>, f64)> {
        let n = system.len();
        let lin = |e: &dyn std::fmt::Display| TribochargingError::LinearSolve(e.to_string());
        let a = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &system.triplets())
            .map_err(|e| lin(&format!("{e:?}")))?;
        let sym = a.symbolic();
        let reuse = matches!(&self.cached, Some((cp, ri, _)) if cp.as_slice() == sym.col_ptr() && ri.as_slice() == sym.row_idx());
        if !reuse {
            let s = SymbolicLu::try_new(sym).map_err(|e| lin(&format!("{e:?}")))?;
            self.cached = Some((sym.col_ptr().to_vec(), sym.row_idx().to_vec(), s));
        }
        let symbolic = match &self.cached {
            Some((_, _, s)) => s.clone(),
            None => return Err(lin(&"no symbolic factorisation")),
        };
        let lu = Lu::try_new_with_symbolic(symbolic, a.as_ref()).map_err(|e| {
            lin(&format!(
                "sparse LU factorisation failed (singular matrix?): {e:?}"
            ))
        })?;
        let mut x = faer::Mat::<f64>::from_fn(n, 1, |i, _| system.rhs[i]);
        lu.solve_in_place(x.as_mut());
        let x: Vec<f64> = (0..n).map(|i| x[(i, 0)]).collect();
        if x.iter().any(|v| !v.is_finite()) {
            return Err(lin(
                &"the LU solution contains NaN or infinity (singular matrix)",
            ));
        }
        let ax = system.apply(&x);
        let r: f64 = ax
            .iter()
            .zip(&system.rhs)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt();
        let b: f64 = system.rhs.iter().map(|b| b * b).sum::<f64>().sqrt();
        Ok((x, if b > 0.0 { r / b } else { r }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_nonsymmetric_system_and_reuses_the_pattern() {
        // A convection-diffusion-like M-matrix with a known solution.
        let (nx, nz) = (7, 5);
        let mut s = FivePointSystem::zeros(nx, nz);
        for p in 0..nx * nz {
            s.diag[p] = 5.0 + (p % 3) as f64;
            s.west[p] = -1.5;
            s.east[p] = -0.5;
            s.south[p] = -1.0;
            s.north[p] = -0.25 * (p % 2) as f64; // explicit zeros in the pattern
        }
        let x_true: Vec<f64> = (0..nx * nz).map(|p| (p as f64 * 0.37).sin()).collect();
        s.rhs = s.apply(&x_true);
        let mut lu = SparseLuSolver::default();
        for _ in 0..2 {
            let (x, rel) = lu.solve(&s).unwrap();
            assert!(rel < 1e-14, "{rel}");
            for (a, b) in x.iter().zip(&x_true) {
                assert!((a - b).abs() < 1e-13);
            }
            s.diag.iter_mut().for_each(|d| *d += 1.0);
            s.rhs = s.apply(&x_true);
        }
        // A singular matrix is an error, not garbage.
        let z = FivePointSystem::zeros(3, 2);
        let mut z2 = z.clone();
        z2.rhs = vec![1.0; 6];
        assert!(SparseLuSolver::default().solve(&z2).is_err());
    }
}
