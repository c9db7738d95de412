//! Partial elimination of the interphase drag (Spalding's PEA,
//! cfd-algorithm.md step 3).
//!
//! At one velocity face the momentum equations of the gas (phase 0) and the
//! solids (phases 1..=N) are coupled only through gas-solid drag (solid-solid
//! drag is neglected, physics.md 1.1), so the (N+1) x (N+1) system
//!
//! ```text
//!   (a_g + sum_s b_s) u_g - sum_s b_s u_s = r_g
//!   (a_s + b_s) u_s - b_s u_g             = r_s        b_s = K_gs V
//! ```
//!
//! is an arrow matrix, solved exactly in O(N) by eliminating each u_s.

/// Maximum number of phases (gas + solids) at one face.
pub const MAX_PHASES: usize = 9;

/// Solves the drag-coupled face system for `u` (length N+1) given the
/// diagonals `a` (transient + convection + viscous, no drag, > 0), the drag
/// couplings `b` (length N, `K_gs V` >= 0) and right-hand sides `r`.
///
/// Every division is of coefficients only (reciprocals), and the right-hand
/// sides are only multiplied and added: in a Gauss-Seidel sweep, where `r`
/// depends on the value just solved at the previous face, no division lies
/// on that face-to-face dependency chain (the reciprocals of the next faces
/// are computed while the chain runs).
#[inline(always)]
pub fn solve_coupled(a: &[f64], b: &[f64], r: &[f64], u: &mut [f64]) {
    let n_s = b.len();
    if n_s == 1 {
        // Gas + one solid: Cramer's rule on the 2 x 2 system.
        let (ag, as_, k) = (a[0] + b[0], a[1] + b[0], b[0]);
        // det = (a_g + K)(a_s + K) - K^2, written without the cancellation.
        let inv_det = 1.0 / (a[0] * a[1] + k * (a[0] + a[1]));
        u[0] = (r[0] * as_ + k * r[1]) * inv_det;
        u[1] = (ag * r[1] + k * r[0]) * inv_det;
        return;
    }
    let mut inv_denom = [0.0; MAX_PHASES];
    let mut a_gas = a[0];
    for s in 0..n_s {
        inv_denom[s] = 1.0 / (a[s + 1] + b[s]);
        a_gas += b[s] - b[s] * b[s] * inv_denom[s];
    }
    let inv_a_gas = 1.0 / a_gas;
    let mut r_gas = r[0];
    for s in 0..n_s {
        r_gas += b[s] * r[s + 1] * inv_denom[s];
    }
    let ug = r_gas * inv_a_gas;
    u[0] = ug;
    for s in 0..n_s {
        u[s + 1] = (r[s + 1] + b[s] * ug) * inv_denom[s];
    }
}

/// The response of the solid phase `s` (0-based) velocity to a unit force on
/// that phase alone, (M^-1)_ss [s/kg] — the coefficient of the implicit
/// solids-pressure correction.
#[inline]
pub fn solid_self_response(a: &[f64], b: &[f64], s: usize) -> f64 {
    let n_s = b.len();
    let mut a_gas = a[0];
    for j in 0..n_s {
        a_gas += b[j] - b[j] * b[j] / (a[j + 1] + b[j]);
    }
    let denom = a[s + 1] + b[s];
    // r = e_s: u_g = (b_s / denom) / a_gas, u_s = (1 + b_s u_g) / denom.
    let ug = b[s] / denom / a_gas;
    (1.0 + b[s] * ug) / denom
}

/// The response of the face velocities to a unit force on solid `s`
/// (0-based) when the volume flux of the gas and that solid through the face
/// is held fixed, phi_g du_g + phi_s du_s = 0 (phi: the face volume fractions
/// of the fluxes), by a local pressure-like multiplier acting on both in
/// proportion to phi; the other solids keep their velocities (their drag on
/// the gas then adds to the gas diagonal). Solving the 3 x 3 system
///
/// ```text
///   (a_g + K) du_g - K du_s + phi_g q = 0
///   (a_s + K) du_s - K du_g + phi_s q = 1,   phi_g du_g + phi_s du_s = 0
/// ```
///
/// gives du_s = phi_g^2 / (phi_g^2 a_s + phi_s^2 a_g + K (phi_g + phi_s)^2)
/// [s/kg] (no cancellation, >= 0) and du_g = -(phi_s / phi_g) du_s, written
/// into `share` (zero for the other phases). The solids pressure can then only
/// move the solids relative to the gas, through the pores: in a packed bed
/// compaction must push the gas out, and the response is the drag-limited one.
#[inline]
pub fn mixture_constrained_response(
    a: &[f64],
    b: &[f64],
    phi: &[f64],
    s: usize,
    share: &mut [f64],
) -> f64 {
    share.iter_mut().for_each(|v| *v = 0.0);
    let a_gas = gas_diagonal_with_other_drag(a[0], s, b.iter().copied());
    let (pg, ps) = (phi[0], phi[s + 1]);
    let e = mixture_constrained_self_response(a_gas, a[s + 1], b[s], pg, ps);
    if e != 0.0 {
        share[s + 1] = e;
        share[0] = -ps / pg * e;
    }
    e
}

/// The gas diagonal of [`mixture_constrained_response`]: `a_g` plus the
/// drag couplings (`drag`, one per solid, in phase order) of every solid
/// but `s`, whose velocities are held fixed [kg/s].
#[inline(always)]
pub fn gas_diagonal_with_other_drag(a_g: f64, s: usize, drag: impl Iterator<Item = f64>) -> f64 {
    a_g + drag
        .enumerate()
        .filter(|(j, _)| *j != s)
        .map(|(_, v)| v)
        .sum::<f64>()
}

/// The solid's own term of [`mixture_constrained_response`], du_s = phi_g^2
/// / (phi_g^2 a_s + phi_s^2 a_g + K (phi_g + phi_s)^2) [s/kg], from the gas
/// diagonal `a_gas` (with the drag of the other solids), the solid's
/// diagonal `a_s`, the drag coupling `k` and the face volume fractions `pg`,
/// `ps`; 0 where the denominator or phi_g is not positive.
#[inline(always)]
pub fn mixture_constrained_self_response(a_gas: f64, a_s: f64, k: f64, pg: f64, ps: f64) -> f64 {
    let den = pg * pg * a_s + ps * ps * a_gas + k * (pg + ps) * (pg + ps);
    if !(den > 0.0 && pg > 0.0) {
        return 0.0;
    }
    pg * pg / den
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dense_solve(m: &mut [[f64; 4]; 4], r: &mut [f64; 4], n: usize) -> [f64; 4] {
        for p in 0..n {
            for q in p + 1..n {
                let f = m[q][p] / m[p][p];
                for j in p..n {
                    m[q][j] -= f * m[p][j];
                }
                r[q] -= f * r[p];
            }
        }
        let mut x = [0.0; 4];
        for p in (0..n).rev() {
            let mut s = r[p];
            for j in p + 1..n {
                s -= m[p][j] * x[j];
            }
            x[p] = s / m[p][p];
        }
        x
    }

    #[test]
    fn equals_dense_gaussian_elimination_for_three_solids() {
        let a = [0.3, 2.0, 0.01, 5.0];
        let b = [1e3, 7.0, 1e-4];
        let r = [1.0, -2.0, 0.5, 3.0];
        let mut m = [[0.0; 4]; 4];
        m[0][0] = a[0] + b.iter().sum::<f64>();
        for s in 0..3 {
            m[0][s + 1] = -b[s];
            m[s + 1][0] = -b[s];
            m[s + 1][s + 1] = a[s + 1] + b[s];
        }
        let mut rr = r;
        let x = dense_solve(&mut m.clone(), &mut rr, 4);
        let mut u = [0.0; 4];
        solve_coupled(&a, &b, &r, &mut u);
        for p in 0..4 {
            assert!(
                (u[p] - x[p]).abs() < 1e-12 * x[p].abs().max(1.0),
                "{p}: {} vs {}",
                u[p],
                x[p]
            );
        }
        // Self response = (M^-1)_ss: solve with a unit vector.
        for s in 0..3 {
            let mut e = [0.0; 4];
            e[s + 1] = 1.0;
            let col = dense_solve(&mut m.clone(), &mut e, 4);
            let got = solid_self_response(&a, &b, s);
            assert!((got - col[s + 1]).abs() < 1e-12 * col[s + 1].abs());
        }
    }

    #[test]
    fn constrained_response_solves_the_bordered_system() {
        // Gas + three solids: for each solid s, the 3 x 3 bordered system of
        // gas and s (other solids fixed: their drag on the gas diagonal).
        let a = [0.3, 2.0, 0.01, 5.0];
        let b = [1e3, 7.0, 1e-4];
        let phi = [0.5, 0.3, 0.1, 0.1];
        let mut sh = [0.0; 4];
        for s in 0..3 {
            let e = mixture_constrained_response(&a, &b, &phi, s, &mut sh);
            let ag = a[0] + (0..3).filter(|j| *j != s).map(|j| b[j]).sum::<f64>();
            let mut m = [[0.0; 4]; 4];
            m[0][0] = ag + b[s];
            m[0][1] = -b[s];
            m[1][0] = -b[s];
            m[1][1] = a[s + 1] + b[s];
            m[0][2] = phi[0];
            m[1][2] = phi[s + 1];
            m[2][0] = phi[0];
            m[2][1] = phi[s + 1];
            let mut r = [0.0, 1.0, 0.0, 0.0];
            let x = dense_solve(&mut m, &mut r, 3);
            assert!((x[1] - e).abs() < 1e-12 * e, "{s}: {} vs {e}", x[1]);
            assert!((x[0] - sh[0]).abs() < 1e-12 * e);
            // The gas-solid volume flux is unchanged; other solids stay.
            assert!((phi[0] * sh[0] + phi[s + 1] * sh[s + 1]).abs() < 1e-15);
            for j in 0..3 {
                if j != s {
                    assert_eq!(sh[j + 1], 0.0);
                }
            }
            // Never above the unconstrained self response.
            assert!(e > 0.0 && e <= solid_self_response(&a, &b, s) * (1.0 + 1e-12));
        }
    }

    #[test]
    fn infinite_drag_limit_moves_phases_together() {
        // Very strong drag: both phases take the mixture velocity (r_g + r_s)/(a_g + a_s).
        let a = [1.0, 3.0];
        let b = [1e12];
        let r = [2.0, 10.0];
        let mut u = [0.0; 2];
        solve_coupled(&a, &b, &r, &mut u);
        assert!((u[0] - 3.0).abs() < 1e-9 && (u[1] - 3.0).abs() < 1e-9);
    }
}
