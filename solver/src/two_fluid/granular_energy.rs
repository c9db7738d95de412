//! Granular temperature transport per solid phase (physics.md 1.3,
//! cfd-algorithm.md step 6), implicit, with every sink linearised into the
//! diagonal (S = S_c - S_p Theta, S_c >= 0, S_p >= 0) so Theta stays
//! non-negative without clipping:
//!
//! ```text
//!   a rho V/dt (Theta - Theta^n) + sum_f F_f (Theta_f - Theta_P)        (upwind)
//!     = sum_f G_f (Theta_N - Theta_P)                                     (G: harmonic a rho kappa A/d)
//!     + V [ (2/3)(mu_s (2 S:S - 2/3 div^2) + lambda_s div^2)            (shear production, S_c)
//!           - (2/3) P_kin div U                                         (S_p if div U > 0, else S_c)
//!           - c Theta^{3/2}                                             (Newton: S_c += c/2 Th*^1.5, S_p += 3c/2 Th*^0.5)
//!           - 2 K_gs Theta ]                                            (drag sink Pi_Theta, q_gs = 0)
//! ```
//!
//! with P_kin = a rho Theta (1 + 2(1+e) a g0) and c Theta^{3/2} = a rho eps_c.
//! Zero flux of Theta at walls and the inlet; zero gradient at the outlet.

use super::closures::{Closures, ALPHA_FLOOR};
use super::config::SolidPhase;
use super::five_point::FivePoint;
use super::mesh::Mesh;
use std::f64::consts::PI;

/// Below this solids fraction a cell has no shear production of Theta [-]
/// (a dilute-cell treatment, as MFiX has one): in the laminar baseline the
/// kinetic viscosity and the drag sink both scale with a_s, so where collisions
/// are rare, production beats the sinks once tau_F times the shear rate exceeds
/// about 2, and Theta runs away (scene A with a 3x jet at 40 x 167 reached
/// Theta ~ 2.5 m^2/s^2 in near-empty cells with a threshold of 1e-6, and the outer
/// iterations then diverged at any dt).
pub const DILUTE: f64 = 1e-3;

/// Inputs of one solid phase's Theta equation.
pub struct ThetaInputs<'a> {
    pub mesh: &'a Mesh,
    pub phase: &'a SolidPhase,
    pub s: usize,
    pub closures: &'a Closures,
    /// a_s at the start of the step and now.
    pub alpha_old: &'a [f64],
    pub alpha: &'a [f64],
    /// Theta at the start of the step.
    pub theta_old: &'a [f64],
    /// Final volume fluxes of the phase [m^3/s].
    pub vol_x: &'a [f64],
    pub vol_z: &'a [f64],
    pub dt: f64,
    /// Cell rows (from the bottom) in which Theta is solved; above them the
    /// phase is absent all step and Theta is kept ([`super::solids_region`]).
    pub rows: usize,
    /// Relative residual of the Gauss-Seidel solve (`outer.theta_solver_tolerance`).
    pub tolerance: f64,
}

/// Production, compression and sink coefficients of Theta's source in cell
/// `c`, linearised about `th` >= 0 as S = S_c - S_p Theta (per unit volume):
/// returns (S_c, S_p), both >= 0, with the dissipation c Theta^{3/2} by Newton.
#[inline]
fn local_source(inp: &ThetaInputs, c: usize, th: f64) -> (f64, f64) {
    let cl = inp.closures;
    let s = inp.s;
    let st = &cl.strain[s];
    let cell = CellClosures {
        alpha: inp.alpha[c],
        divergence: st.divergence[c],
        two_s_s: st.two_s_s[c],
        kinetic_viscosity: cl.kinetic_viscosity[s][c],
        bulk_viscosity: cl.bulk_viscosity[s][c],
        g0: cl.g0[c],
        drag: cl.drag[s][c],
    };
    source_of(inp.phase, cell, th)
}

/// What Theta's source reads of one cell: a_s, the strain invariants div U
/// [1/s] and 2 S:S [1/s^2], mu_s and lambda_s [Pa s], g0 and K_gs
/// [kg/(m^3 s)].
#[derive(Clone, Copy)]
struct CellClosures {
    alpha: f64,
    divergence: f64,
    two_s_s: f64,
    kinetic_viscosity: f64,
    bulk_viscosity: f64,
    g0: f64,
    drag: f64,
}

/// [`local_source`] from the cell's closure values.
#[inline(always)]
fn source_of(phase: &SolidPhase, cell: CellClosures, th: f64) -> (f64, f64) {
    let rho = phase.density;
    let e = phase.restitution;
    let d = phase.diameter;
    let a = cell.alpha;
    let div = cell.divergence;
    let mu = cell.kinetic_viscosity;
    let lam = cell.bulk_viscosity;
    // No shear production where the phase is practically absent: there
    // Theta only relaxes (drag sink, dissipation), so it cannot run away
    // in near-empty cells where it has no physical meaning.
    let present = if a >= DILUTE { 1.0 } else { 0.0 };
    let mut s_c = present
        * (2.0 / 3.0)
        * (mu * (cell.two_s_s - 2.0 / 3.0 * div * div).max(0.0) + lam * div * div);
    let mut s_p = 0.0;
    let b_kin = a * rho * (1.0 + 2.0 * (1.0 + e) * a * cell.g0);
    if div > 0.0 {
        s_p += (2.0 / 3.0) * b_kin * div;
    } else {
        s_c -= present * (2.0 / 3.0) * b_kin * div * th;
    }
    let c_diss = a * rho * (1.0 - e * e) / 3.0 * 24.0 * a * cell.g0 / (d * PI.sqrt());
    let sqrt_th = th.sqrt();
    s_c += 0.5 * c_diss * th * sqrt_th;
    s_p += 1.5 * c_diss * sqrt_th;
    s_p += 2.0 * cell.drag;
    (s_c, s_p)
}

/// The algebraic (local-equilibrium) Theta of physics.md 1.3, in place: in
/// each cell the root of production + compression work = dissipation + drag
/// sink, with the closures (mu_s, lambda_s, g0, K_gs, strain) of the current
/// outer iteration, by Newton iteration on S_c(Theta) - S_p(Theta) Theta = 0
/// from the current value (monotone: the sink grows faster than the
/// production). Returns the largest number of Newton steps a cell took.
pub fn solve_algebraic_granular_temperature(inp: &ThetaInputs, theta: &mut [f64]) -> usize {
    let mut worst = 0;
    let live = inp.rows.min(inp.mesh.nz) * inp.mesh.nx;
    for (c, t) in theta[..live].iter_mut().enumerate() {
        let mut th = t.max(0.0);
        let mut steps = 0;
        for _ in 0..50 {
            steps += 1;
            let (s_c, s_p) = local_source(inp, c, th);
            let next = if s_p > 0.0 { s_c / s_p } else { 0.0 };
            let done = (next - th).abs() <= 1e-12 * next.max(1e-300);
            th = next;
            if done {
                break;
            }
        }
        worst = worst.max(steps);
        *t = th;
    }
    worst
}

/// Solves the Theta equation in place (`theta`: in the iterate Theta*, out
/// the new value). Returns the Gauss-Seidel sweeps used.
pub fn solve_granular_temperature(
    inp: &ThetaInputs,
    theta: &mut [f64],
    sys: &mut FivePoint,
) -> usize {
    // Compiled for AVX2 where the CPU has it (the same bits: crate::simd).
    theta_dispatched(inp, theta, sys)
}

crate::simd::avx2_variant!(fn theta_dispatched = theta_inline(
    inp: &ThetaInputs,
    theta: &mut [f64],
    sys: &mut FivePoint,
) -> usize);

#[inline(always)]
fn theta_inline(inp: &ThetaInputs, theta: &mut [f64], sys: &mut FivePoint) -> usize {
    let m = inp.mesh;
    // Only the live rows; the faces to the rows above are left out (zero
    // flux there: the conductivity and the solids flux vanish with a_s).
    let (nx, nz) = (m.nx, inp.rows.min(m.nz));
    let cl = inp.closures;
    let s = inp.s;
    let rho = inp.phase.density;
    // Every coefficient of the live rows is written below (the boundary
    // couplings as zeros), so there is no clearing pass.
    sys.set_active_rows(nz);
    if nz == 0 {
        return 0;
    }
    let cond = &cl.conductivity[s];
    let harmonic = |a: f64, b: f64| {
        if a + b > 0.0 {
            2.0 * a * b / (a + b)
        } else {
            0.0
        }
    };
    // Interior faces: diffusion + upwind convection (non-conservative form).
    // The couplings (to the upper neighbour, to the lower) of the face
    // between cells of conductivities k_lo and k_hi with area A, centre
    // distance d and volume flux q (lo -> hi).
    let face = |(k_lo, k_hi): (f64, f64), area: f64, d: f64, q: f64| {
        let g = harmonic(k_lo, k_hi) * area / d;
        let flux = rho * q;
        (g + (-flux).max(0.0), g + flux.max(0.0))
    };
    for k in 0..nz {
        let cells = k * nx..(k + 1) * nx;
        let faces = k * (nx + 1)..(k + 1) * (nx + 1);
        let (cond, vol_x, area_x) = (
            &cond[cells.clone()],
            &inp.vol_x[faces.clone()],
            &m.area_x[faces],
        );
        let dist_x = &m.dist_x[..nx + 1];
        let (east, west) = (&mut sys.east[cells.clone()], &mut sys.west[cells]);
        for i in 1..nx {
            let k_pair = (cond[i - 1], cond[i]);
            (east[i - 1], west[i]) = face(k_pair, area_x[i], dist_x[i], vol_x[i]);
        }
        (west[0], east[nx - 1]) = (0.0, 0.0);
    }
    sys.south[..nx].iter_mut().for_each(|g| *g = 0.0);
    sys.north[(nz - 1) * nx..nz * nx]
        .iter_mut()
        .for_each(|g| *g = 0.0);
    for k in 1..nz {
        let (lo, hi) = ((k - 1) * nx..k * nx, k * nx..(k + 1) * nx);
        let (cond_lo, cond_hi) = (&cond[lo.clone()], &cond[hi.clone()]);
        let (vol_z, area_z, dist) = (&inp.vol_z[hi.clone()], &m.area_z[..nx], m.dist_z[k]);
        let (north, south) = (&mut sys.north[lo], &mut sys.south[hi]);
        for i in 0..nx {
            let k_pair = (cond_lo[i], cond_hi[i]);
            (north[i], south[i]) = face(k_pair, area_z[i], dist, vol_z[i]);
        }
    }
    // The cells of the live rows, over slices.
    let live = nz * nx;
    let st = &cl.strain[s];
    fn first(v: &[f64], n: usize) -> &[f64] {
        &v[..n]
    }
    let at = |v| first(v, live);
    let (volume, alpha_old, alpha) = (at(&m.volume), at(inp.alpha_old), at(inp.alpha));
    let (theta_now, theta_old) = (first(theta, live), at(inp.theta_old));
    let (divergence, two_s_s) = (at(&st.divergence), at(&st.two_s_s));
    let (mu, lam) = (at(&cl.kinetic_viscosity[s]), at(&cl.bulk_viscosity[s]));
    let (g0, drag) = (at(&cl.g0), at(&cl.drag[s]));
    let (west, east) = (&sys.west[..live], &sys.east[..live]);
    let (south, north) = (&sys.south[..live], &sys.north[..live]);
    let (diag, rhs) = (&mut sys.diag[..live], &mut sys.rhs[..live]);
    for c in 0..live {
        let v = volume[c];
        let a0 = rho * alpha_old[c].max(ALPHA_FLOOR) * v / inp.dt;
        let cell = CellClosures {
            alpha: alpha[c],
            divergence: divergence[c],
            two_s_s: two_s_s[c],
            kinetic_viscosity: mu[c],
            bulk_viscosity: lam[c],
            g0: g0[c],
            drag: drag[c],
        };
        let (s_c, s_p) = source_of(inp.phase, cell, theta_now[c].max(0.0));
        let (s_c, s_p) = (s_c * v, s_p * v);
        diag[c] = a0 + s_p + west[c] + east[c] + south[c] + north[c];
        rhs[c] = a0 * theta_old[c] + s_c;
    }
    let (sweeps, _) = sys.solve_gauss_seidel(theta, inp.tolerance, 200);
    sweeps
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Boundaries, Geometry, Grid};

    /// A uniform sheared bed with fixed closures: the algebraic Theta is the
    /// root of production = dissipation + drag sink, and the transport
    /// equation, stepped to its steady state with no fluxes, reaches the same
    /// value (its conduction and accumulation vanish for a uniform field).
    #[test]
    fn algebraic_theta_is_the_steady_uniform_transport_solution() {
        let grid =
            Grid::uniform(Geometry::Planar, 4, 4, 0.01, 0.01, Boundaries::closed_box()).unwrap();
        let mesh = Mesh::new(&grid);
        let nc = mesh.n_cells();
        let mut cl = Closures::new(&mesh, 1);
        let (a, mu, shear, k_gs, g0) = (0.4, 0.05, 30.0, 2.0e4, 3.0);
        for c in 0..nc {
            cl.kinetic_viscosity[0][c] = mu;
            cl.bulk_viscosity[0][c] = 0.02;
            cl.conductivity[0][c] = 0.01;
            cl.drag[0][c] = k_gs;
            cl.g0[c] = g0;
            cl.strain[0].two_s_s[c] = shear * shear;
            cl.strain[0].divergence[c] = 0.0;
        }
        let phase = SolidPhase::mgb();
        let alpha = vec![a; nc];
        let zeros_x = vec![0.0; mesh.n_xfaces()];
        let zeros_z = vec![0.0; mesh.n_zfaces()];
        let theta_old = vec![1e-4; nc];
        let inp = ThetaInputs {
            mesh: &mesh,
            phase: &phase,
            s: 0,
            closures: &cl,
            alpha_old: &alpha,
            alpha: &alpha,
            theta_old: &theta_old,
            vol_x: &zeros_x,
            vol_z: &zeros_z,
            dt: 1e6,
            rows: mesh.nz,
            tolerance: 1e-12,
        };
        let mut algebraic = vec![0.0; nc];
        solve_algebraic_granular_temperature(&inp, &mut algebraic);
        // The local balance, evaluated directly.
        let rho = phase.density;
        let e = phase.restitution;
        let c_diss = a * rho * (1.0 - e * e) / 3.0 * 24.0 * a * g0 / (phase.diameter * PI.sqrt());
        let th = algebraic[0];
        let production = 2.0 / 3.0 * mu * shear * shear;
        let sinks = c_diss * th.powf(1.5) + 2.0 * k_gs * th;
        assert!(th > 0.0);
        assert!(
            (production - sinks).abs() <= 1e-10 * production,
            "production {production:e} vs sinks {sinks:e}"
        );
        assert!(algebraic.iter().all(|t| (t - th).abs() <= 1e-14 * th));
        // Transport to steady state: re-linearise until it stops changing.
        let mut theta = theta_old.clone();
        let mut sys = FivePoint::new(mesh.nx, mesh.nz);
        for _ in 0..100 {
            solve_granular_temperature(&inp, &mut theta, &mut sys);
        }
        for t in &theta {
            assert!(
                (t - th).abs() <= 1e-8 * th,
                "transport {t:e} vs algebraic {th:e}"
            );
        }
    }
}
