//! Higher-order momentum convection by deferred correction (physics.md 1.1's
//! div(a rho U U), in the momentum assembly's non-conservative form).
//!
//! The momentum assembly ([`super::momentum`]) writes the convection of a
//! face velocity u_P over its control volume as sum_f F_f (u_f - u_P), F_f
//! the outward mass flux [kg/s], with the upwind face value implicit (the
//! a_nb = max(-F, 0) coefficients). With a limiter other than upwind the
//! face value is the limited one, u_f = u_U + psi(r)/2 (u_D - u_U), and
//! the difference is deferred to the source, from the current iterate:
//!
//! ```text
//!   b -= sum_f F_f (u_f^limited - u_f^upwind)
//! ```
//!
//! The matrix stays the upwind one (diagonally dominant, so the sweeps and
//! the SIMPLEC d-coefficients are unchanged) and the converged outer
//! iterations give the limited scheme: second order where the flow is
//! smooth. Where a control-volume face has no second upwind neighbour (next
//! to a boundary) the face takes the upwind value (r = 0).

use super::mesh::{FaceFamily, Mesh};
use crate::operators::Limiter;

/// The mass fluxes through the four faces of a velocity control volume, in
/// the positive x and z directions [kg/s].
#[derive(Debug, Clone, Copy)]
pub struct CvFluxes {
    pub east: f64,
    pub west: f64,
    pub north: f64,
    pub south: f64,
}

impl CvFluxes {
    /// The fluxes in the order east, west, north, south.
    pub fn new(east: f64, west: f64, north: f64, south: f64) -> Self {
        Self {
            east,
            west,
            north,
            south,
        }
    }
}

/// F (u_f^limited - u_f^upwind) on one control-volume face, with `flux_out`
/// the mass flux out of the control volume through it [kg/s], `u_p` the
/// control volume's own velocity, `u_n` the neighbour's across the face,
/// and `u_pp`, `u_nn` the next ones beyond P and beyond N along the same
/// line (equal to `u_p`, `u_n` where there are none) [m/s]; in [N].
#[inline]
fn face_correction(lim: Limiter, flux_out: f64, u_pp: f64, u_p: f64, u_n: f64, u_nn: f64) -> f64 {
    if flux_out > 0.0 {
        flux_out * (lim.face_value(u_pp, u_p, u_n) - u_p)
    } else {
        flux_out * (lim.face_value(u_nn, u_n, u_p) - u_n)
    }
}

/// The deferred-correction source of the interior face velocity (i, k) of
/// `family` (x-faces 0 < i < nx, z-faces 0 < k < nz), `vel` the family's
/// velocities, with the mass fluxes `f` of its control volume; add it to b
/// [N].
pub fn face_source(
    lim: Limiter,
    m: &Mesh,
    family: FaceFamily,
    vel: &[f64],
    (i, k): (usize, usize),
    f: CvFluxes,
) -> f64 {
    let (ew, ns) = ((f.east, f.west), (f.north, f.south));
    match family {
        FaceFamily::X => {
            let at = |along: usize, across: usize| vel[m.xface(along, across)];
            line_source(lim, at, (i, k), (m.nx, m.nz), ew, ns)
        }
        FaceFamily::Z => {
            let at = |along: usize, across: usize| vel[m.zface(across, along)];
            line_source(lim, at, (k, i), (m.nz, m.nx), ns, ew)
        }
    }
}

/// The source of either family, in the face's own coordinates: `at(j, l)`
/// is the velocity at index j along its own direction (faces 0..=n_along;
/// the boundary ones carry their velocity, a valid value) and l across it
/// (0..n_across; the sides across are walls, a ghost with no value on the
/// grid, so the control-volume faces next to them take the upwind value).
/// `along` and `across` are the control volume's mass fluxes in the positive
/// direction through its (positive-side, negative-side) faces.
#[inline]
fn line_source(
    lim: Limiter,
    at: impl Fn(usize, usize) -> f64,
    (j, l): (usize, usize),
    (n_along, n_across): (usize, usize),
    along: (f64, f64),
    across: (f64, f64),
) -> f64 {
    let up = at(j, l);
    let (u_plus, u_minus) = (at(j + 1, l), at(j - 1, l));
    let u_plus2 = if j + 2 <= n_along {
        at(j + 2, l)
    } else {
        u_plus
    };
    let u_minus2 = if j >= 2 { at(j - 2, l) } else { u_minus };
    let mut c = face_correction(lim, along.0, u_minus, up, u_plus, u_plus2)
        + face_correction(lim, -along.1, u_plus, up, u_minus, u_minus2);
    if l + 1 < n_across {
        let un = at(j, l + 1);
        let unn = if l + 2 < n_across { at(j, l + 2) } else { un };
        let us_ = if l >= 1 { at(j, l - 1) } else { up };
        c += face_correction(lim, across.0, us_, up, un, unn);
    }
    if l >= 1 {
        let us_ = at(j, l - 1);
        let uss = if l >= 2 { at(j, l - 2) } else { us_ };
        let un = if l + 1 < n_across { at(j, l + 1) } else { up };
        c += face_correction(lim, -across.1, un, up, us_, uss);
    }
    -c
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Boundaries, Geometry, Grid};

    /// The control-volume fluxes (east, west, north, south).
    fn flux(east: f64, west: f64, north: f64, south: f64) -> CvFluxes {
        CvFluxes {
            east,
            west,
            north,
            south,
        }
    }

    fn mesh(n: usize) -> Mesh {
        let grid =
            Grid::uniform(Geometry::Planar, n, n, 1.0, 1.0, Boundaries::closed_box()).unwrap();
        Mesh::new(&grid)
    }

    /// Upwind adds nothing; on a linear velocity profile the limited face
    /// value is the exact (central) one, so the correction is F times half
    /// the jump, with the sign of the outward flux.
    #[test]
    fn the_correction_vanishes_for_upwind_and_is_exact_on_a_linear_profile() {
        let m = mesh(8);
        let mut u = vec![0.0; m.n_xfaces()];
        for k in 0..8 {
            for i in 0..=8 {
                u[m.xface(i, k)] = 0.1 * i as f64;
            }
        }
        let at = (4, 3);
        let f = flux(2.0, 1.5, 0.0, 0.0);
        assert_eq!(
            face_source(Limiter::Upwind, &m, FaceFamily::X, &u, at, f),
            0.0
        );
        for lim in [Limiter::VanLeer, Limiter::Superbee, Limiter::Minmod] {
            // Outflow east (F = 2): face value u_P + 0.05, F (u_f - u_P) = 0.1.
            // Inflow west (F_out = -1.5): upwind u_W, limited u_W + 0.05: -1.5 * 0.05.
            let s = face_source(lim, &m, FaceFamily::X, &u, at, f);
            let want = -(2.0 * 0.05 + (-1.5) * 0.05);
            assert!((s - want).abs() < 1e-14, "{lim:?}: {s} vs {want}");
        }
        // A uniform velocity gives no correction whatever the fluxes.
        let w = vec![0.3; m.n_zfaces()];
        let f = flux(1.0, -2.0, 0.5, 0.7);
        assert_eq!(
            face_source(Limiter::VanLeer, &m, FaceFamily::Z, &w, (3, 4), f),
            0.0
        );
    }

    /// At an extremum (r < 0) the TVD limiters fall back to upwind.
    #[test]
    fn an_extremum_takes_the_upwind_value() {
        let m = mesh(8);
        let mut w = vec![0.0; m.n_zfaces()];
        for k in 0..=8 {
            for i in 0..8 {
                // A peak at column 3.
                w[m.zface(i, k)] = -((i as f64 - 3.0).powi(2));
            }
        }
        // East face of column 3, outflow: upwind P (the peak), r < 0.
        let s = face_source(
            Limiter::VanLeer,
            &m,
            FaceFamily::Z,
            &w,
            (3, 4),
            flux(1.0, 0.0, 0.0, 0.0),
        );
        assert_eq!(s, 0.0);
    }
}
