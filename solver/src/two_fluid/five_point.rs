//! A five-point cell system `diag x_P - sum_nb a_nb x_nb = rhs` on the
//! model's mesh (the volume-fraction correction and granular temperature
//! equations), with the two solvers they need: Jacobi-preconditioned CG for
//! the symmetric case and Gauss-Seidel for the upwind (non-symmetric) case.
//! Workspace is allocated once.

use super::mesh::FaceFamily;
use crate::linear::lane_sum::{lane_sum, lane_sums};
use crate::operators::stencil::{apply_block, Neighbours};

/// Coefficients (all >= 0) and right-hand side of a five-point system.
#[derive(Debug, Clone)]
pub struct FivePoint {
    pub nx: usize,
    pub nz: usize,
    /// Cell rows (from the bottom) the solvers work on; the cells above are
    /// left as they are and do not couple (default `nz`).
    rows: usize,
    pub diag: Vec<f64>,
    pub west: Vec<f64>,
    pub east: Vec<f64>,
    pub south: Vec<f64>,
    pub north: Vec<f64>,
    pub rhs: Vec<f64>,
    r: Vec<f64>,
    z: Vec<f64>,
    p: Vec<f64>,
    q: Vec<f64>,
    /// 1 / diag over the active rows, the Jacobi preconditioner of CG.
    inv_diag: Vec<f64>,
}

impl FivePoint {
    pub fn new(nx: usize, nz: usize) -> Self {
        let n = nx * nz;
        let v = || vec![0.0; n];
        Self {
            nx,
            nz,
            rows: nz,
            diag: v(),
            west: v(),
            east: v(),
            south: v(),
            north: v(),
            rhs: v(),
            r: v(),
            z: v(),
            p: v(),
            q: v(),
            inv_diag: v(),
        }
    }

    /// Restricts the solvers to the first `rows` cell rows (at most `nz`):
    /// the system of those rows with every coupling to the rows above
    /// dropped (the caller makes those couplings zero).
    pub fn set_active_rows(&mut self, rows: usize) {
        self.rows = rows.min(self.nz);
    }

    /// Couples cells `lo` and `hi`, the two sides of a face of `family` (lo
    /// the west or south one), by the symmetric coefficient `g`: the two
    /// off-diagonal entries and g on both diagonals.
    #[inline]
    pub fn couple(&mut self, family: FaceFamily, (lo, hi): (usize, usize), g: f64) {
        match family {
            FaceFamily::X => {
                self.east[lo] = g;
                self.west[hi] = g;
            }
            FaceFamily::Z => {
                self.north[lo] = g;
                self.south[hi] = g;
            }
        }
        self.diag[lo] += g;
        self.diag[hi] += g;
    }

    /// The neighbour coefficients, for [`apply_block`].
    fn neighbours(&self) -> Neighbours<'_> {
        Neighbours::new(&self.west, &self.east, &self.south, &self.north)
    }

    /// y = A x over the active rows.
    fn apply(&self, x: &[f64], y: &mut [f64]) {
        let (nx, nz) = (self.nx, self.rows);
        apply_block(self.neighbours(), &self.diag, x, y, (nx, nz));
    }

    /// ||rhs|| over the active rows.
    fn rhs_norm(&self) -> f64 {
        let rhs = &self.rhs[..self.rows * self.nx];
        lane_sum(rhs.len(), |i| rhs[i] * rhs[i]).sqrt()
    }

    /// Residual 2-norm ||rhs - A x||.
    pub fn residual_norm(&mut self, x: &[f64]) -> f64 {
        let mut y = std::mem::take(&mut self.q);
        self.apply(x, &mut y);
        let n = self.rows * self.nx;
        let (y_n, rhs) = (&y[..n], &self.rhs[..n]);
        let r = lane_sum(n, |i| (rhs[i] - y_n[i]) * (rhs[i] - y_n[i])).sqrt();
        self.q = y;
        r
    }

    /// Jacobi-preconditioned conjugate gradients for a symmetric positive
    /// definite system, from the initial `x`, to `||r|| <= tol ||rhs||`.
    /// Returns (iterations, relative residual).
    pub fn solve_cg(&mut self, x: &mut [f64], tol: f64, max_iter: usize) -> (usize, f64) {
        // Compiled for AVX2 where the CPU has it (the same bits: crate::simd).
        solve_cg_dispatched(self, x, tol, max_iter)
    }

    /// [`Self::solve_cg`]'s body.
    #[inline(always)]
    fn solve_cg_inline(&mut self, x: &mut [f64], tol: f64, max_iter: usize) -> (usize, f64) {
        let n = self.rows * self.nx;
        let x = &mut x[..n];
        let mut q = std::mem::take(&mut self.q);
        // From zero (the volume-fraction correction) A x is zero: no product,
        // and r = rhs (rhs - 0 is rhs to the bit).
        let from_zero = x.iter().all(|v| v.to_bits() == 0);
        if !from_zero {
            self.apply(x, &mut q);
        }
        let bnorm = self.rhs_norm();
        if bnorm == 0.0 {
            x.iter_mut().for_each(|v| *v = 0.0);
            self.q = q;
            return (0, 0.0);
        }
        // The reciprocals once, outside the iterations (a multiplication
        // per cell and iteration instead of a division).
        for (inv, d) in self.inv_diag[..n].iter_mut().zip(&self.diag[..n]) {
            *inv = 1.0 / d;
        }
        let residual = |rhs: f64, q: f64| if from_zero { rhs } else { rhs - q };
        for ((((r, z), p), (rhs, q)), inv) in self.r[..n]
            .iter_mut()
            .zip(&mut self.z[..n])
            .zip(&mut self.p[..n])
            .zip(self.rhs[..n].iter().zip(&q[..n]))
            .zip(&self.inv_diag[..n])
        {
            *r = residual(*rhs, *q);
            *z = *r * inv;
            *p = *z;
        }
        let [mut rz, rr] = {
            let (r, z) = (&self.r[..n], &self.z[..n]);
            lane_sums(n, |i| [r[i] * z[i], r[i] * r[i]])
        };
        let mut rel = rr.sqrt() / bnorm;
        let mut it = 0;
        while rel > tol && it < max_iter {
            let p = std::mem::take(&mut self.p);
            self.apply(&p, &mut q);
            self.p = p;
            let pq = {
                let (p, q) = (&self.p[..n], &q[..n]);
                lane_sum(n, |i| p[i] * q[i])
            };
            if pq <= 0.0 {
                break;
            }
            let alpha = rz / pq;
            // The update and both dot products in one pass.
            let [rz_new, rr] = {
                let (p, q, inv) = (&self.p[..n], &q[..n], &self.inv_diag[..n]);
                let (r, z) = (&mut self.r[..n], &mut self.z[..n]);
                lane_sums(n, |i| {
                    x[i] += alpha * p[i];
                    let rn = r[i] - alpha * q[i];
                    let zn = rn * inv[i];
                    r[i] = rn;
                    z[i] = zn;
                    [rn * zn, rn * rn]
                })
            };
            let beta = rz_new / rz;
            rz = rz_new;
            for (p, z) in self.p[..n].iter_mut().zip(&self.z[..n]) {
                *p = z + beta * *p;
            }
            rel = rr.sqrt() / bnorm;
            it += 1;
        }
        self.q = q;
        (it, rel)
    }

    /// Symmetric Gauss-Seidel sweeps (forward then backward) until the
    /// relative residual is below `tol` or `max_sweeps` are done; for
    /// diagonally dominant M-matrices (upwind convection-diffusion).
    /// Returns (sweeps, relative residual).
    pub fn solve_gauss_seidel(
        &mut self,
        x: &mut [f64],
        tol: f64,
        max_sweeps: usize,
    ) -> (usize, f64) {
        let bnorm = self.rhs_norm().max(1e-300);
        let rows = self.rows;
        let mut sweeps = 0;
        let mut rel = self.residual_norm(x) / bnorm;
        while rel > tol && sweeps < max_sweeps {
            for k in 0..rows {
                self.gauss_seidel_row(x, k, true);
            }
            for k in (0..rows).rev() {
                self.gauss_seidel_row(x, k, false);
            }
            sweeps += 1;
            rel = self.residual_norm(x) / bnorm;
        }
        (sweeps, rel)
    }

    /// Gauss-Seidel update of every cell of row `k`, west to east
    /// (`forward`) or back: x_P = (rhs + sum_nb a_nb x_nb) / diag over the
    /// neighbours inside the active rows, the neighbour updated just before
    /// added last and the division taken as a multiplication by 1 / diag
    /// (see `gauss_seidel_row_with`).
    fn gauss_seidel_row(&self, x: &mut [f64], k: usize, forward: bool) {
        let (nx, rows) = (self.nx, self.rows);
        let (below, rest) = x.split_at_mut(k * nx);
        let (row, above) = rest.split_at_mut(nx);
        let x_south = if k > 0 {
            &below[(k - 1) * nx..]
        } else {
            &[][..]
        };
        let x_north = if k + 1 < rows { &above[..nx] } else { &[][..] };
        match (k > 0, k + 1 < rows) {
            (true, true) => {
                self.gauss_seidel_row_with::<true, true>(row, x_south, x_north, k, forward)
            }
            (true, false) => {
                self.gauss_seidel_row_with::<true, false>(row, x_south, x_north, k, forward)
            }
            (false, true) => {
                self.gauss_seidel_row_with::<false, true>(row, x_south, x_north, k, forward)
            }
            (false, false) => {
                self.gauss_seidel_row_with::<false, false>(row, x_south, x_north, k, forward)
            }
        }
    }

    /// [`Self::gauss_seidel_row`] with the presence of the rows below and
    /// above as constants.
    #[inline(always)]
    fn gauss_seidel_row_with<const SOUTH: bool, const NORTH: bool>(
        &self,
        row: &mut [f64],
        x_south: &[f64],
        x_north: &[f64],
        k: usize,
        forward: bool,
    ) {
        let nx = row.len();
        let cells = k * nx..(k + 1) * nx;
        let cell = RowCell {
            rhs: &self.rhs[cells.clone()],
            diag: &self.diag[cells.clone()],
            west: &self.west[cells.clone()],
            east: &self.east[cells.clone()],
            south: &self.south[cells.clone()],
            north: &self.north[cells],
            x_south: &x_south[..if SOUTH { nx } else { 0 }],
            x_north: &x_north[..if NORTH { nx } else { 0 }],
        };
        // A function, not a closure: a closure is not inlined into the AVX2
        // copy (docs/two-fluid.md "Eleventh session").
        if forward {
            for i in 0..nx {
                cell.update::<SOUTH, NORTH>(row, i, true);
            }
        } else {
            for i in (0..nx).rev() {
                cell.update::<SOUTH, NORTH>(row, i, false);
            }
        }
    }
}

/// One row's coefficients and neighbour rows in
/// [`FivePoint::gauss_seidel_row_with`].
struct RowCell<'a> {
    rhs: &'a [f64],
    diag: &'a [f64],
    west: &'a [f64],
    east: &'a [f64],
    south: &'a [f64],
    north: &'a [f64],
    x_south: &'a [f64],
    x_north: &'a [f64],
}

impl RowCell<'_> {
    /// The Gauss-Seidel update of cell i of `row`. The neighbour just
    /// updated (west going forward, east going backward) is added last and
    /// the diagonal's reciprocal is formed apart, so that only one
    /// multiply-add and one multiplication lie on the dependency chain from
    /// cell to cell.
    #[inline(always)]
    fn update<const SOUTH: bool, const NORTH: bool>(
        &self,
        row: &mut [f64],
        i: usize,
        forward: bool,
    ) {
        let nx = row.len();
        let inv_diag = 1.0 / self.diag[i];
        let mut v = self.rhs[i];
        if SOUTH {
            v += self.south[i] * self.x_south[i];
        }
        if NORTH {
            v += self.north[i] * self.x_north[i];
        }
        if forward {
            if i + 1 < nx {
                v += self.east[i] * row[i + 1];
            }
            if i > 0 {
                v += self.west[i] * row[i - 1];
            }
        } else {
            if i > 0 {
                v += self.west[i] * row[i - 1];
            }
            if i + 1 < nx {
                v += self.east[i] * row[i + 1];
            }
        }
        row[i] = v * inv_diag;
    }
}

/// [`FivePoint::solve_cg`] as a free function, for [`crate::simd::avx2_variant`].
#[inline(always)]
fn solve_cg_body(s: &mut FivePoint, x: &mut [f64], tol: f64, max_iter: usize) -> (usize, f64) {
    s.solve_cg_inline(x, tol, max_iter)
}

crate::simd::avx2_variant!(fn solve_cg_dispatched = solve_cg_body(
    s: &mut FivePoint,
    x: &mut [f64],
    tol: f64,
    max_iter: usize,
) -> (usize, f64));

#[cfg(test)]
mod tests {
    use super::*;

    fn laplacian_plus_mass(nx: usize, nz: usize, mass: f64) -> FivePoint {
        let mut s = FivePoint::new(nx, nz);
        for k in 0..nz {
            for i in 0..nx {
                let c = k * nx + i;
                let mut diag = mass;
                let neighbours = [
                    (i > 0, &mut s.west),
                    (i + 1 < nx, &mut s.east),
                    (k > 0, &mut s.south),
                    (k + 1 < nz, &mut s.north),
                ];
                for (present, coef) in neighbours {
                    if present {
                        coef[c] = 1.0;
                        diag += 1.0;
                    }
                }
                s.diag[c] = diag;
            }
        }
        s
    }

    #[test]
    fn cg_and_gauss_seidel_solve_a_manufactured_system() {
        let (nx, nz) = (13, 9);
        let mut s = laplacian_plus_mass(nx, nz, 0.3);
        let exact: Vec<f64> = (0..nx * nz).map(|c| ((c * 7) % 11) as f64 - 4.0).collect();
        let mut b = vec![0.0; nx * nz];
        s.apply(&exact, &mut b);
        s.rhs.copy_from_slice(&b);
        let mut x = vec![0.0; nx * nz];
        let (_, rel) = s.solve_cg(&mut x, 1e-12, 500);
        assert!(rel <= 1e-12);
        for (a, e) in x.iter().zip(&exact) {
            assert!((a - e).abs() < 1e-9);
        }
        let mut y = vec![0.0; nx * nz];
        let (_, rel) = s.solve_gauss_seidel(&mut y, 1e-10, 2000);
        assert!(rel <= 1e-10);
        for (a, e) in y.iter().zip(&exact) {
            assert!((a - e).abs() < 1e-7);
        }
    }
}
