//! The rows of cells the solid phases can reach in the next step, so that the
//! solids work of a step (closures, solids momentum, continuity, Theta) is
//! skipped in the solids-free freeboard above a bed.
//!
//! In a bubbling bed more than half of the column is freeboard where every
//! solids fraction is exactly zero (scene A 20 x 84 at t = 1.5 s: 840 of 1680
//! cells). Solids enter a cell only through a face whose upwind cell holds
//! solids at the start of the step: the face volume fraction is the TVD value
//! a_C + psi(r) (a_D - a_C) / 2 of the old field, which is zero when the
//! upwind cell a_C is empty (psi(r <= 0) = 0 for every limiter offered), and
//! the implicit solids-pressure correction couples only through faces with a
//! non-zero face volume fraction. So if `top` is the highest row holding any
//! solids at the start of a step, rows above `top + 1` stay exactly empty
//! through the step, whatever the velocities, and nothing there needs to be
//! solved for the solids. [`MARGIN`] keeps one row more live than that.
//!
//! In the rows above, the solids closures hold their "absent" values (those
//! of a model just built: no drag, no solids stress, g0 = 1), the solids face
//! velocities are kept as they were (the gas there is solved as before, but
//! without the drag of the absent solids, ALPHA_FLOOR = 1e-8 times one
//! particle's: on scene A the gas velocity moves by < 1e-5 m/s), and Theta is
//! kept. All of those are functions of the state, so a restarted model runs
//! bit for bit as a continuous one. On scene A 20 x 84 (t to 1.5 s, same steps
//! and outer iterations) the skip saves 15 % of the CPU time.

/// Rows above the highest row holding solids that are still solved: row
/// `top + 1` can receive solids in this step, and `top + 2` is the buffer
/// that gives the faces around `top + 1` computed neighbours.
pub const MARGIN: usize = 2;

/// The number of cell rows, counted from the bottom, in which the solid
/// phases are solved in the next step: `min(nz, top + 1 + MARGIN)` with `top`
/// the highest row where any solids fraction in `alpha_solids` (per solid
/// phase, `nx * nz` cells, row-major from the bottom) is non-zero; 0 when
/// the domain holds no solids at all.
pub fn solids_rows(nx: usize, nz: usize, alpha_solids: &[Vec<f64>]) -> usize {
    let occupied = |k: usize| {
        alpha_solids
            .iter()
            .any(|a| a[k * nx..(k + 1) * nx].iter().any(|v| *v != 0.0))
    };
    match (0..nz).rev().find(|&k| occupied(k)) {
        Some(top) => (top + 1 + MARGIN).min(nz),
        None => 0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn live_rows_end_two_rows_above_the_highest_solids() {
        let (nx, nz) = (3, 10);
        let mut a = vec![0.0; nx * nz];
        // Solids up to row 4 (one cell of it, with a tiny fraction).
        for c in 0..4 * nx {
            a[c] = 0.5;
        }
        a[4 * nx + 2] = 1e-300;
        assert_eq!(solids_rows(nx, nz, &[a.clone()]), 4 + 1 + MARGIN);
        // A second phase higher up raises the limit; the top is capped at nz.
        let mut b = vec![0.0; nx * nz];
        b[8 * nx] = 1e-3;
        assert_eq!(solids_rows(nx, nz, &[a.clone(), b]), nz);
        // No solids at all: no live rows.
        assert_eq!(solids_rows(nx, nz, &[vec![0.0; nx * nz]]), 0);
        // No solid phases (gas-only run): no live rows.
        assert_eq!(solids_rows(nx, nz, &[]), 0);
    }
}
