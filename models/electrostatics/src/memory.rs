//! The memory one [`crate::ElectrostaticsModel`] needs, estimated before it
//! is built (so that a caller can refuse a grid the machine cannot hold,
//! instead of aborting in the middle of an allocation).

/// f64 values per cell the model holds at its peak, independent of the
/// number of phases: state (phi, eps_m, q_v), the solution (phi, eps_m,
/// q_v, E on faces and cells), the solve's temporaries (a_p, eps_m, q_v,
/// the right-hand side, the warm start, the diffusion operator's five
/// coefficients and two face fields) and the linear solver (multigrid
/// hierarchy with its operator and vectors on every level, 4/3 of the fine
/// level; CG's four vectors). Counted from the code, with a margin: the
/// measured peak of `tribobed demo` (one phase, 1024 x 1024 cells,
/// multigrid or MG-PCG) is 389 to 395 MB, against 604 MB estimated for the
/// model (716 MB with the demo's CSV text). The direct backend needs more:
/// [`model_bytes_with`].
pub const VALUES_PER_CELL: u64 = 64;

/// f64 values per cell and solid phase: the force on cells (2) and on faces
/// (2), and the force arrays' temporaries while the solution is assembled.
pub const VALUES_PER_PHASE_CELL: u64 = 8;

/// Estimated peak bytes of a model on `nx` x `nz` cells with `n_phases`
/// solid phases (saturating).
pub fn model_bytes(nx: u64, nz: u64, n_phases: u64) -> u64 {
    let cells = nx.saturating_mul(nz);
    let per_cell = VALUES_PER_CELL.saturating_add(VALUES_PER_PHASE_CELL.saturating_mul(n_phases));
    cells.saturating_mul(per_cell).saturating_mul(8)
}

/// Extra bytes of the direct backend (faer sparse Cholesky): the factor's
/// fill-in grows as n log n on a 2-D grid; 32 n log2(n) bytes bound the
/// measured peak (`tribobed demo --backend direct` on 1024 x 1024 cells:
/// 855 MB in all, against 389 MB with multigrid).
pub fn direct_factor_bytes(nx: u64, nz: u64) -> u64 {
    let cells = nx.saturating_mul(nz).max(2);
    let log2 = 64 - u64::from(cells.leading_zeros());
    cells.saturating_mul(32).saturating_mul(log2)
}

/// [`model_bytes`] for a given linear backend.
pub fn model_bytes_with(nx: u64, nz: u64, n_phases: u64, backend: &crate::Backend) -> u64 {
    let base = model_bytes(nx, nz, n_phases);
    match backend {
        crate::Backend::Direct => base.saturating_add(direct_factor_bytes(nx, nz)),
        _ => base,
    }
}
