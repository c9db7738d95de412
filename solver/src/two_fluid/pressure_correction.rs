//! Pressure correction from the mixture volume balance (cfd-algorithm.md
//! step 4): with both phases incompressible, sum_k div(a_k u_k) = 0, and
//! u_k = u_k* - d_k grad p', the correction p' solves
//!
//! ```text
//!   sum_f T_f (p'_P - p'_N) = - sum_f sum_k F*_k,f      T_f = A_f sum_k a_k,f d_k,f
//! ```
//!
//! a variable-coefficient Poisson problem, assembled as a
//! [`DiffusionOperator`] and solved by the configured backend (multigrid by
//! default) to a loose relative tolerance per outer iteration. The outlet is
//! Dirichlet (p' = 0 at the outlet face); every other side carries a fixed
//! flux (Neumann). A closed box is pure Neumann: the solver removes the mean.

use super::mesh::{Mesh, RowOutflow};
use super::momentum::FaceSystem;
use crate::error::SolverError;
use crate::field::{Field, Location};
use crate::grid::Grid;
use crate::linear::{LinearSolver, SolveOptions, SolveStats};
use crate::operators::{DiffusionOperator, ScalarBc, SideBc};

/// Net volume outflow of every cell, sum over phases and faces [m^3/s].
pub fn net_outflow(mesh: &Mesh, vol_x: &[Vec<f64>], vol_z: &[Vec<f64>], out: &mut [f64]) {
    // Compiled for AVX2 where the CPU has it (the same bits: crate::simd).
    net_outflow_dispatched(mesh, vol_x, vol_z, out)
}

crate::simd::avx2_variant!(fn net_outflow_dispatched = net_outflow_inline(
    mesh: &Mesh,
    vol_x: &[Vec<f64>],
    vol_z: &[Vec<f64>],
    out: &mut [f64],
));

#[inline(always)]
fn net_outflow_inline(mesh: &Mesh, vol_x: &[Vec<f64>], vol_z: &[Vec<f64>], out: &mut [f64]) {
    out.iter_mut().for_each(|v| *v = 0.0);
    for (fx, fz) in vol_x.iter().zip(vol_z) {
        accumulate_outflow(mesh, fx, fz, out);
    }
}

/// Adds the net outflow of one phase's volume fluxes to `out` [m^3/s].
#[inline(always)]
pub fn accumulate_outflow(mesh: &Mesh, fx: &[f64], fz: &[f64], out: &mut [f64]) {
    let (nx, nz) = (mesh.nx, mesh.nz);
    for k in 0..nz {
        let out = &mut out[k * nx..(k + 1) * nx];
        let row = RowOutflow::of(nx, fx, fz, k);
        for (i, o) in out.iter_mut().enumerate() {
            *o += row.at(i);
        }
    }
}

/// T_f / A_f = d_f sum_k a_k,f d_k,f on every active face of one family
/// (0 elsewhere), with the faces' centre distances `dist` [m] given per
/// row of `row_len` faces by `dist(k)` (a slice of `row_len` entries: the
/// x-faces' distances vary along the row, the z-faces' from row to row),
/// phase by phase over whole arrays (the sum over phases in phase order,
/// as one face at a time would add it).
fn face_coefficients<'a>(
    alpha: &[Vec<f64>],
    sys: &FaceSystem,
    (row_len, dist): (usize, impl Fn(usize) -> RowDistance<'a>),
    out: &mut [f64],
) {
    let n = out.len();
    assert!(
        sys.active.len() == n
            && alpha.len() == sys.dhat.len()
            && alpha.iter().chain(&sys.dhat).all(|v| v.len() == n),
        "face arrays must have one entry per face"
    );
    out.iter_mut().for_each(|v| *v = 0.0);
    for (a, d) in alpha.iter().zip(&sys.dhat) {
        for ((o, a), d) in out.iter_mut().zip(a).zip(d) {
            *o += a * d;
        }
    }
    for (k, (o, active)) in out
        .chunks_exact_mut(row_len)
        .zip(sys.active.chunks_exact(row_len))
        .enumerate()
    {
        match dist(k) {
            RowDistance::PerFace(d) => {
                for ((o, a), d) in o.iter_mut().zip(active).zip(d) {
                    *o = if *a { *o * d } else { 0.0 };
                }
            }
            RowDistance::Uniform(d) => {
                for (o, a) in o.iter_mut().zip(active) {
                    *o = if *a { *o * d } else { 0.0 };
                }
            }
        }
    }
}

/// The centre distances of one row of faces [m].
enum RowDistance<'a> {
    /// One per face of the row.
    PerFace(&'a [f64]),
    /// The same for every face of the row.
    Uniform(f64),
}

/// The pressure-correction problem and its workspace.
pub struct PressureCorrection {
    grid: Grid,
    bc: ScalarBc,
    coeff_x: Vec<f64>,
    coeff_z: Vec<f64>,
    rhs: Vec<f64>,
    /// The operator, re-assembled in place each outer iteration (the
    /// multigrid hierarchy is refreshed in place, not rebuilt).
    operator: Option<DiffusionOperator>,
    /// The latest correction p' [Pa].
    pub correction: Vec<f64>,
    solver: Box<dyn LinearSolver>,
}

impl PressureCorrection {
    pub fn new(grid: &Grid, mesh: &Mesh, solver: Box<dyn LinearSolver>) -> Self {
        let mut bc = ScalarBc::all(SideBc::zero_gradient());
        if mesh.has_outlet() {
            bc.north = SideBc::zero_value();
        }
        Self {
            grid: grid.clone(),
            bc,
            coeff_x: vec![0.0; mesh.n_xfaces()],
            coeff_z: vec![0.0; mesh.n_zfaces()],
            rhs: vec![0.0; mesh.n_cells()],
            operator: None,
            correction: vec![0.0; mesh.n_cells()],
            solver,
        }
    }

    /// See [`LinearSolver::reuse_coarse_levels`]: the model sets it for the
    /// solves after a step's first (whose operators differ from that one's
    /// only by an outer iteration's change of the coefficients).
    pub fn reuse_coarse_levels(&mut self, reuse: bool) {
        self.solver.reuse_coarse_levels(reuse);
    }

    /// The operator and right-hand side of the last solve (`None` before it).
    pub fn system(&self) -> Option<(&DiffusionOperator, &[f64])> {
        self.operator.as_ref().map(|op| (op, self.rhs.as_slice()))
    }

    /// Solves for p' given the predicted volume fluxes' net outflow per cell
    /// and the flux-weighted face volume fractions `alpha_x/z` per phase.
    #[allow(clippy::too_many_arguments)]
    pub fn solve(
        &mut self,
        mesh: &Mesh,
        net_outflow: &[f64],
        alpha_x: &[Vec<f64>],
        alpha_z: &[Vec<f64>],
        sys_x: &FaceSystem,
        sys_z: &FaceSystem,
        tolerance: f64,
    ) -> Result<SolveStats, SolverError> {
        // Compiled for AVX2 where the CPU has it (the same bits: crate::simd).
        let faces = (alpha_x, alpha_z, sys_x, sys_z);
        solve_dispatched(self, mesh, net_outflow, faces, tolerance)
    }

    /// [`Self::solve`]'s body.
    #[inline(always)]
    fn solve_inline(
        &mut self,
        mesh: &Mesh,
        net_outflow: &[f64],
        (alpha_x, alpha_z, sys_x, sys_z): FaceInputs,
        tolerance: f64,
    ) -> Result<SolveStats, SolverError> {
        let (nx, nz) = (mesh.nx, mesh.nz);
        assert_eq!(
            mesh.dist_x.len(),
            nx + 1,
            "one x-face distance per column of faces"
        );
        let x_rows = (nx + 1, |_| RowDistance::PerFace(&mesh.dist_x));
        face_coefficients(alpha_x, sys_x, x_rows, &mut self.coeff_x);
        let z_rows = (nx, |k| RowDistance::Uniform(mesh.dist_z[k]));
        face_coefficients(alpha_z, sys_z, z_rows, &mut self.coeff_z);
        debug_assert_eq!(self.coeff_z.len(), nx * (nz + 1));
        for (r, o) in self.rhs.iter_mut().zip(net_outflow) {
            *r = -o;
        }
        if !self.bc.has_dirichlet() {
            // Pure Neumann: remove the round-off mean so the problem is compatible.
            let mean = self.rhs.iter().sum::<f64>() / self.rhs.len() as f64;
            self.rhs.iter_mut().for_each(|r| *r -= mean);
        }
        let op = match &mut self.operator {
            Some(op) => {
                op.set_face_coefficients(&self.coeff_x, &self.coeff_z)?;
                op
            }
            slot => slot.insert(DiffusionOperator::assemble(
                &self.grid,
                Field::from_vec(&self.grid, Location::FaceX, self.coeff_x.clone())?,
                Field::from_vec(&self.grid, Location::FaceZ, self.coeff_z.clone())?,
                self.bc.clone(),
            )?),
        };
        self.correction.iter_mut().for_each(|v| *v = 0.0);
        let opts = SolveOptions {
            rel_tol: tolerance,
            abs_tol: 1e-300,
            max_iterations: 100,
        };
        self.solver
            .solve(op, &self.rhs, &mut self.correction, &opts)
    }
}

/// The face inputs of [`PressureCorrection::solve`]: the face volume
/// fractions per phase on x- and z-faces and the two face systems.
type FaceInputs<'a> = (
    &'a [Vec<f64>],
    &'a [Vec<f64>],
    &'a FaceSystem,
    &'a FaceSystem,
);

/// [`PressureCorrection::solve`] as a free function, for
/// [`crate::simd::avx2_variant`].
#[inline(always)]
fn solve_body(
    pc: &mut PressureCorrection,
    mesh: &Mesh,
    net_outflow: &[f64],
    faces: FaceInputs,
    tolerance: f64,
) -> Result<SolveStats, SolverError> {
    pc.solve_inline(mesh, net_outflow, faces, tolerance)
}

crate::simd::avx2_variant!(fn solve_dispatched = solve_body(
    pc: &mut PressureCorrection,
    mesh: &Mesh,
    net_outflow: &[f64],
    faces: FaceInputs,
    tolerance: f64,
) -> Result<SolveStats, SolverError>);
