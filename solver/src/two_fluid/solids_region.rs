//! The rows of cells the solid phases can reach in the next step, so that the
//! solids work of a step (closures, solids momentum, continuity, Theta) is
//! skipped in the solids-free freeboard above a bed.
//!
//! In a bubbling bed more than half of the column is freeboard where every
//! solids fraction is zero or a trace below [`EMPTY`] (1e-30; scene A 20 x 84
//! at t = 1.5 s: 840 of 1680 cells). Solids enter a cell only through a face
//! whose upwind cell holds at least `EMPTY` at the start of the step: the
//! positivity limiter of the continuity step
//! (`volume_fraction::limit_for_positivity`) sets every outgoing solids flux
//! of a cell below `EMPTY` to zero, whatever its TVD face value, velocity or
//! solids-pressure correction. So if `top` is the highest row with a cell
//! holding at least `EMPTY` at the start of a step, rows above `top + 1`
//! keep their solids fractions exactly through the step, whatever the
//! velocities, and nothing there needs to be solved for the solids.
//! [`MARGIN`] keeps one row more live than that.
//!
//! Until 2026-12-18 `top` was the highest row with any non-zero fraction.
//! The traces below `EMPTY` that the spray of a bubbling bed leaves in the
//! freeboard (1e-300 to 1e-30, sent by cells just above `EMPTY` and never
//! sent on) kept ~14 rows more live than needed: scene A 40 x 167, t in [2,
//! 3] s, 85 live rows on average, the highest row holding 1e-20 at 69.4
//! (1e-6: 69.0). The new count solves the same solids fractions; the gas in
//! those rows no longer feels the ALPHA_FLOOR drag of the traces (a change
//! at round-off level: scene A 40 x 167 to 2 s gives the same steps, outer
//! iterations, dP and bed height to every printed digit) and the run is 5-9
//! % faster there.
//!
//! In the rows above, the solids closures hold their "absent" values (those
//! of a model just built: no drag, no solids stress, g0 = 1), the solids face
//! velocities are kept as they were (the gas there is solved as before, but
//! without the drag of the absent solids, ALPHA_FLOOR = 1e-8 times one
//! particle's: on scene A the gas velocity moves by < 1e-5 m/s), and Theta is
//! kept. All of those are functions of the state, so a restarted model runs
//! bit for bit as a continuous one. On scene A 20 x 84 (t to 1.5 s, same steps
//! and outer iterations) the skip saves 15 % of the CPU time.

use super::volume_fraction::EMPTY;

/// Rows above the highest row holding solids that are still solved: row
/// `top + 1` can receive solids in this step, and `top + 2` is the buffer
/// that gives the faces around `top + 1` computed neighbours.
pub const MARGIN: usize = 2;

/// The number of cell rows, counted from the bottom, in which the solid
/// phases are solved in the next step: `min(nz, top + 1 + MARGIN)` with `top`
/// the highest row where a solids fraction in `alpha_solids` (per solid
/// phase, `nx * nz` cells, row-major from the bottom) is at least [`EMPTY`]
/// (cells below it send no solids); 0 when no cell holds that much.
pub fn solids_rows(nx: usize, nz: usize, alpha_solids: &[Vec<f64>]) -> usize {
    let occupied = |k: usize| {
        alpha_solids
            .iter()
            .any(|a| a[k * nx..(k + 1) * nx].iter().any(|v| *v >= EMPTY))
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
        // Solids up to row 4 (one cell of it, with the smallest fraction
        // that sends solids, EMPTY), and traces below EMPTY higher up,
        // which send none.
        for c in 0..4 * nx {
            a[c] = 0.5;
        }
        a[4 * nx + 2] = EMPTY;
        a[5 * nx + 1] = 0.99 * EMPTY;
        a[7 * nx] = 1e-300;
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
