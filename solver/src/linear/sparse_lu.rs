//! A nonsymmetric five-point system on a structured `nx x nz` grid and its
//! solution by faer's sparse LU with partial pivoting, for the implicit
//! transport steps of the units (today the tribocharging unit's charge
//! transport, physics.md 3.5; next the CFD unit's advection-diffusion).
//!
//! The symbolic factorisation (fill-reducing column ordering, elimination
//! structure) depends only on the sparsity pattern, which is the same every
//! step on a given grid, so [`SparseLu`] computes it once and reuses it; a
//! pattern change is detected and triggers a new symbolic factorisation.
//!
//! Moved from models/tribocharging/src/five_point_system.rs (same algorithm,
//! errors as [`SolverError`], inputs checked before anything is assembled).

use crate::error::SolverError;
use crate::operators::stencil::{neighbour_sum, Neighbours};
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::{SparseColMat, Triplet};

/// `A x = b` with one row per cell (row-major, `p = k nx + i`): the diagonal
/// and the four neighbour coefficients as they appear in `A` (off-diagonals
/// are usually negative), and the right-hand side. Coefficients towards a
/// neighbour outside the grid are ignored.
#[derive(Debug, Clone, PartialEq)]
pub struct FivePointSystem {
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

    /// Number of unknowns, `nx * nz`.
    pub fn len(&self) -> usize {
        self.nx * self.nz
    }

    /// True for a grid without cells.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Every array has `nx * nz` finite values.
    pub fn check(&self) -> Result<(), SolverError> {
        let n = self.len();
        if n == 0 {
            return Err(SolverError::InvalidValue(format!(
                "five-point system on {} x {} cells has no unknowns",
                self.nx, self.nz
            )));
        }
        for (what, v) in [
            ("diag", &self.diag),
            ("west", &self.west),
            ("east", &self.east),
            ("south", &self.south),
            ("north", &self.north),
            ("rhs", &self.rhs),
        ] {
            if v.len() != n {
                return Err(SolverError::SizeMismatch {
                    what: format!("five-point system '{what}'"),
                    expected: n,
                    got: v.len(),
                });
            }
            if let Some(p) = v.iter().position(|x| !x.is_finite()) {
                return Err(SolverError::InvalidValue(format!(
                    "five-point system '{what}'[{p}] = {} is not finite",
                    v[p]
                )));
            }
        }
        Ok(())
    }

    /// `A x` (`x` must have [`FivePointSystem::len`] values).
    pub fn apply(&self, x: &[f64]) -> Result<Vec<f64>, SolverError> {
        if x.len() != self.len() {
            return Err(SolverError::SizeMismatch {
                what: "five-point system argument".into(),
                expected: self.len(),
                got: x.len(),
            });
        }
        let (nx, nz) = (self.nx, self.nz);
        let mut y = vec![0.0; self.len()];
        let nb = Neighbours::new(&self.west, &self.east, &self.south, &self.north);
        for k in 0..nz {
            for i in 0..nx {
                let p = k * nx + i;
                y[p] = neighbour_sum(nb, x, (i, k), (nx, nz), self.diag[p] * x[p], 1.0);
            }
        }
        Ok(y)
    }

    /// The entries as triplets, in a fixed pattern (all existing neighbours,
    /// explicit zeros included, so the pattern depends on the grid only).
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
pub struct SparseLu {
    cached: Option<(Vec<usize>, Vec<usize>, SymbolicLu<usize>)>,
}

impl SparseLu {
    /// Solves the system; returns `x` and the relative residual
    /// `||b - A x|| / ||b||` (absolute when `b = 0`). A singular matrix is an
    /// error, never a NaN solution.
    pub fn solve(&mut self, system: &FivePointSystem) -> Result<(Vec<f64>, f64), SolverError> {
        system.check()?;
        let n = system.len();
        let fail = |what: String| SolverError::Direct(format!("sparse LU: {what}"));
        let a = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &system.triplets())
            .map_err(|e| fail(format!("{e:?}")))?;
        let sym = a.symbolic();
        let reuse = matches!(&self.cached, Some((cp, ri, _)) if cp.as_slice() == sym.col_ptr() && ri.as_slice() == sym.row_idx());
        if !reuse {
            let s = SymbolicLu::try_new(sym).map_err(|e| fail(format!("{e:?}")))?;
            self.cached = Some((sym.col_ptr().to_vec(), sym.row_idx().to_vec(), s));
        }
        let symbolic = match &self.cached {
            Some((_, _, s)) => s.clone(),
            None => return Err(fail("no symbolic factorisation".into())),
        };
        let lu = Lu::try_new_with_symbolic(symbolic, a.as_ref())
            .map_err(|e| fail(format!("factorisation failed (singular matrix?): {e:?}")))?;
        let mut x = faer::Mat::<f64>::from_fn(n, 1, |i, _| system.rhs[i]);
        lu.solve_in_place(x.as_mut());
        let x: Vec<f64> = (0..n).map(|i| x[(i, 0)]).collect();
        if x.iter().any(|v| !v.is_finite()) {
            return Err(fail(
                "the solution contains NaN or infinity (singular matrix)".into(),
            ));
        }
        let ax = system.apply(&x)?;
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

    fn nonsymmetric(nx: usize, nz: usize) -> FivePointSystem {
        // A convection-diffusion-like M-matrix.
        let mut s = FivePointSystem::zeros(nx, nz);
        for p in 0..nx * nz {
            s.diag[p] = 5.0 + (p % 3) as f64;
            s.west[p] = -1.5;
            s.east[p] = -0.5;
            s.south[p] = -1.0;
            s.north[p] = -0.25 * (p % 2) as f64; // explicit zeros in the pattern
        }
        s
    }

    #[test]
    fn solves_a_nonsymmetric_system_and_reuses_the_pattern() {
        let (nx, nz) = (7, 5);
        let mut s = nonsymmetric(nx, nz);
        let x_true: Vec<f64> = (0..nx * nz).map(|p| (p as f64 * 0.37).sin()).collect();
        s.rhs = s.apply(&x_true).unwrap();
        let mut lu = SparseLu::default();
        for _ in 0..2 {
            let (x, rel) = lu.solve(&s).unwrap();
            assert!(rel < 1e-14, "{rel}");
            for (a, b) in x.iter().zip(&x_true) {
                assert!((a - b).abs() < 1e-13);
            }
            s.diag.iter_mut().for_each(|d| *d += 1.0);
            s.rhs = s.apply(&x_true).unwrap();
        }
        // Another grid: a new pattern, a new symbolic factorisation.
        let mut t = nonsymmetric(3, 4);
        t.rhs = t.apply(&[1.0; 12]).unwrap();
        let (x, _) = lu.solve(&t).unwrap();
        assert!(x.iter().all(|v| (v - 1.0).abs() < 1e-13));
    }

    #[test]
    fn bad_systems_are_errors_that_say_why() {
        let mut z = FivePointSystem::zeros(3, 2);
        z.rhs = vec![1.0; 6];
        let e = SparseLu::default().solve(&z).unwrap_err();
        assert!(
            matches!(&e, SolverError::Direct(m) if m.contains("singular")),
            "{e}"
        );

        let mut short = nonsymmetric(3, 2);
        short.east.pop();
        let e = SparseLu::default().solve(&short).unwrap_err();
        assert!(
            matches!(&e, SolverError::SizeMismatch { what, expected: 6, got: 5 } if what.contains("east")),
            "{e}"
        );

        let mut nan = nonsymmetric(3, 2);
        nan.rhs[4] = f64::NAN;
        let e = SparseLu::default().solve(&nan).unwrap_err();
        assert!(
            matches!(&e, SolverError::InvalidValue(m) if m.contains("'rhs'[4]")),
            "{e}"
        );

        let e = SparseLu::default()
            .solve(&FivePointSystem::zeros(0, 4))
            .unwrap_err();
        assert!(
            matches!(&e, SolverError::InvalidValue(m) if m.contains("no unknowns")),
            "{e}"
        );
        assert!(matches!(
            nonsymmetric(2, 2).apply(&[1.0; 3]).unwrap_err(),
            SolverError::SizeMismatch {
                expected: 4,
                got: 3,
                ..
            }
        ));
    }
}
