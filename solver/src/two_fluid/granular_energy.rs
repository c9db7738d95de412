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
}

/// Solves the Theta equation in place (`theta`: in the iterate Theta*, out
/// the new value). Returns the Gauss-Seidel sweeps used.
pub fn solve_granular_temperature(
    inp: &ThetaInputs,
    theta: &mut [f64],
    sys: &mut FivePoint,
) -> usize {
    let m = inp.mesh;
    let (nx, nz) = (m.nx, m.nz);
    let cl = inp.closures;
    let s = inp.s;
    let rho = inp.phase.density;
    let e = inp.phase.restitution;
    let d = inp.phase.diameter;
    sys.clear();
    let cond = &cl.conductivity[s];
    let harmonic = |a: f64, b: f64| {
        if a + b > 0.0 {
            2.0 * a * b / (a + b)
        } else {
            0.0
        }
    };
    // Interior faces: diffusion + upwind convection (non-conservative form).
    for k in 0..nz {
        for i in 1..nx {
            let f = m.xface(i, k);
            let (cw, ce) = (m.cell(i - 1, k), m.cell(i, k));
            let g = harmonic(cond[cw], cond[ce]) * m.area_x[f] / m.dist_x[i];
            let flux = rho * inp.vol_x[f];
            sys.east[cw] = g + (-flux).max(0.0);
            sys.west[ce] = g + flux.max(0.0);
        }
    }
    for k in 1..nz {
        for i in 0..nx {
            let f = m.zface(i, k);
            let (cs, cn) = (m.cell(i, k - 1), m.cell(i, k));
            let g = harmonic(cond[cs], cond[cn]) * m.area_z[i] / m.dist_z[k];
            let flux = rho * inp.vol_z[f];
            sys.north[cs] = g + (-flux).max(0.0);
            sys.south[cn] = g + flux.max(0.0);
        }
    }
    for k in 0..nz {
        for i in 0..nx {
            let c = m.cell(i, k);
            let v = m.volume[c];
            let a = inp.alpha[c];
            let a0 = rho * inp.alpha_old[c].max(ALPHA_FLOOR) * v / inp.dt;
            let th = theta[c].max(0.0);
            let st = &cl.strain[s];
            let div = st.divergence[c];
            let mu = cl.kinetic_viscosity[s][c];
            let lam = cl.bulk_viscosity[s][c];
            // No shear production where the phase is practically absent: there
            // Theta only relaxes (drag sink, dissipation), so it cannot run away
            // in near-empty cells where it has no physical meaning.
            let present = if a >= DILUTE { 1.0 } else { 0.0 };
            let mut s_c = present
                * (2.0 / 3.0)
                * (mu * (st.two_s_s[c] - 2.0 / 3.0 * div * div).max(0.0) + lam * div * div)
                * v;
            let mut s_p = 0.0;
            let b_kin = a * rho * (1.0 + 2.0 * (1.0 + e) * a * cl.g0[c]);
            if div > 0.0 {
                s_p += (2.0 / 3.0) * b_kin * div * v;
            } else {
                s_c -= present * (2.0 / 3.0) * b_kin * div * th * v;
            }
            let c_diss = a * rho * (1.0 - e * e) / 3.0 * 24.0 * a * cl.g0[c] / (d * PI.sqrt());
            s_c += 0.5 * c_diss * th.powf(1.5) * v;
            s_p += 1.5 * c_diss * th.sqrt() * v;
            s_p += 2.0 * cl.drag[s][c] * v;
            sys.diag[c] = a0 + s_p + sys.west[c] + sys.east[c] + sys.south[c] + sys.north[c];
            sys.rhs[c] = a0 * inp.theta_old[c] + s_c;
        }
    }
    let (sweeps, _) = sys.solve_gauss_seidel(theta, 1e-9, 200);
    sweeps
}
