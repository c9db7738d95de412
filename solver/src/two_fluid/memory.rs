//! How much memory a two-fluid model holds, for refusing sizes up front
//! (issue 12, class 1: the memory budget of fmus/glue).

/// Resident bytes of a [`super::TwoFluidModel`] with `n_cells` cells and
/// `n_solids` solid phases, counting every per-cell array (faces counted as
/// cells) [bytes]:
///
/// - the state and the start-of-step state: a, u, w per phase, p, Theta per
///   solid, twice, and Theta two outer iterations back;
/// - the closures: ~18 arrays per solid;
/// - the momentum face systems of both face families: 8 arrays per phase and
///   the drag per solid, and the first outer iteration's source and
///   diagonal kept for the later ones (`lagged_coefficients`): 2 per phase;
/// - face fluxes and face volume fractions: 6 per phase, and both
///   limited face values of a^n per face family: 4 per phase;
/// - solver workspace (the cell systems, the pressure correction and its
///   multigrid hierarchy): ~40.
///
/// One solid: 137 doubles, 1096 bytes per cell. Measured with 122 (before the
/// face-value candidates): peak RSS of scene A at 200 x 835 (167 000 cells)
/// after one step, 990 bytes per cell above the process's baseline.
pub fn estimated_bytes(n_cells: u64, n_solids: u64) -> u64 {
    let n_p = n_solids + 1;
    let state = 2 * (3 * n_p + 1 + n_solids) + n_solids;
    let closures = 18 * n_solids;
    let face_systems = 2 * (10 * n_p + n_solids);
    let fluxes = 10 * n_p;
    let workspace = 40;
    let doubles = state + closures + face_systems + fluxes + workspace;
    n_cells.saturating_mul(doubles).saturating_mul(8)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_solid_is_1096_bytes_per_cell_and_sizes_saturate() {
        assert_eq!(estimated_bytes(1, 1), 1096);
        assert_eq!(estimated_bytes(1000, 1), 1_096_000);
        assert!(estimated_bytes(1, 3) > estimated_bytes(1, 1));
        assert_eq!(estimated_bytes(u64::MAX, 3), u64::MAX);
    }
}
