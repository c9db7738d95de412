//! Exact solve on the coarsest level: a dense Cholesky factorisation.
//!
//! The coarsest level has at most a few dozen cells, so a dense `L L^T` is
//! cheap to build once and to apply every cycle. For a singular (pure-Neumann)
//! hierarchy the factorised matrix is `A + c 1 1^T` (`c` the mean diagonal over
//! `n`): for a compatible right-hand side (`1^T f = 0`) its solution is the
//! zero-mean solution of `A u = f`, and an incompatible part is ignored.

use super::hierarchy::Level;
use crate::error::SolverError;

/// Dense Cholesky factor of the coarsest operator, plus solve buffers.
///
/// Cells are numbered row by row (p = k nx + i), so the matrix couples p
/// only to p +- 1, p +- nx (and p +- (nx +- 1) on nine-point levels): it is
/// banded with half-bandwidth `band` = nx (nx + 1), and so is its Cholesky
/// factor. The loops visit only the band; the entries outside it are zero
/// and would only add exact zeros.
#[derive(Debug, Clone)]
pub(crate) struct CoarsestSolver {
    n: usize,
    /// Half-bandwidth of the matrix and of its factor.
    band: usize,
    /// Lower triangle, row-major `n * n`.
    l: Vec<f64>,
    buffer: Vec<f64>,
}

impl CoarsestSolver {
    /// Factorises the operator of `level`; `singular` adds the constant mode.
    pub fn new(level: &Level, singular: bool) -> Result<Self, SolverError> {
        let n = level.nx * level.nz;
        let mut c = Self {
            n,
            band: 0,
            l: vec![0.0; n * n],
            buffer: vec![0.0; n],
        };
        c.factor(level, singular)?;
        Ok(c)
    }

    /// Re-factorises in place for new values of `level` (same size).
    #[allow(clippy::needless_range_loop)]
    pub fn factor(&mut self, level: &Level, singular: bool) -> Result<(), SolverError> {
        let (nx, nz) = (level.nx, level.nz);
        let n = nx * nz;
        debug_assert_eq!(n, self.n);
        let a = &mut self.l;
        a.iter_mut().for_each(|v| *v = 0.0);
        let s = level.stride();
        for k in 0..nz {
            for i in 0..nx {
                let p = k * nx + i;
                let q = level.at(i, k);
                a[p * n + p] = level.diag[q];
                if i + 1 < nx {
                    a[p * n + p + 1] = -level.west[q + 1];
                    a[(p + 1) * n + p] = -level.west[q + 1];
                }
                if k + 1 < nz {
                    a[p * n + p + nx] = -level.south[q + s];
                    a[(p + nx) * n + p] = -level.south[q + s];
                    if level.is_nine_point() {
                        // North-east and north-west couplings.
                        if i + 1 < nx {
                            let v = -level.sw[q + s + 1];
                            a[p * n + p + nx + 1] = v;
                            a[(p + nx + 1) * n + p] = v;
                        }
                        if i > 0 {
                            let v = -level.se[q + s - 1];
                            a[p * n + p + nx - 1] = v;
                            a[(p + nx - 1) * n + p] = v;
                        }
                    }
                }
            }
        }
        // A singular hierarchy's constant mode fills the matrix.
        let band = if singular {
            n
        } else if level.is_nine_point() {
            nx + 1
        } else {
            nx
        };
        self.band = band;
        if singular {
            let c = (0..n).map(|p| a[p * n + p]).sum::<f64>() / (n * n) as f64;
            a.iter_mut().for_each(|v| *v += c);
        }
        // In-place Cholesky, lower triangle, within the band.
        for j in 0..n {
            let mut d = a[j * n + j];
            for m in j.saturating_sub(band)..j {
                d -= a[j * n + m] * a[j * n + m];
            }
            if d.is_nan() || d <= 0.0 {
                return Err(SolverError::InvalidValue(format!(
                    "coarsest multigrid level ({nx}x{nz}) is not positive definite (pivot {d:e})"
                )));
            }
            let d = d.sqrt();
            a[j * n + j] = d;
            for r in j + 1..(j + band + 1).min(n) {
                let mut v = a[r * n + j];
                for m in r.saturating_sub(band)..j {
                    v -= a[r * n + m] * a[j * n + m];
                }
                a[r * n + j] = v / d;
            }
        }
        Ok(())
    }

    /// `level.u = A^-1 level.f`.
    #[allow(clippy::needless_range_loop)]
    pub fn solve(&mut self, level: &mut Level) {
        let n = self.n;
        let nx = level.nx;
        let y = &mut self.buffer;
        for (p, yp) in y.iter_mut().enumerate() {
            *yp = level.f[level.at(p % nx, p / nx)];
        }
        let band = self.band;
        for r in 0..n {
            let mut v = y[r];
            for m in r.saturating_sub(band)..r {
                v -= self.l[r * n + m] * y[m];
            }
            y[r] = v / self.l[r * n + r];
        }
        for r in (0..n).rev() {
            let mut v = y[r];
            for m in r + 1..(r + band + 1).min(n) {
                v -= self.l[m * n + r] * y[m];
            }
            y[r] = v / self.l[r * n + r];
        }
        for (p, yp) in y.iter().enumerate() {
            let q = level.at(p % nx, p / nx);
            level.u[q] = *yp;
        }
    }
}
