//! Granular shear and bulk viscosity (physics.md 1.3).

use super::CollisionalState;
use std::f64::consts::PI;

/// Shear viscosity mu_s = a_s rho_s (nu_kin + nu_col) [Pa s], with
/// nu_kin = [(1/2) tau_F Theta (1 + a_s g0 phi_visc)] / [1 + (tau_F/2) sigma_c / tau_c],
/// nu_col = (4/5) a_s g0 (1+e) (nu_kin + d sqrt(Theta/pi)),
/// phi_visc = (2/5)(1+e)(3e-1), sigma_c = (1/5)(1+e)(3-e).
///
/// for grains of density `rho_s`, diameter `d` and restitution `e` in the
/// local state `st`.
#[inline]
pub fn shear_viscosity(st: CollisionalState, rho_s: f64, d: f64, e: f64) -> f64 {
    let phi_visc = 0.4 * (1.0 + e) * (3.0 * e - 1.0);
    let sigma_c = 0.2 * (1.0 + e) * (3.0 - e);
    let nu_kin = 0.5 * st.tau_f * st.theta * (1.0 + st.alpha_s * st.g0 * phi_visc)
        / (1.0 + 0.5 * st.tau_f * sigma_c * st.inv_tau_c);
    let nu_col = 0.8 * st.alpha_s * st.g0 * (1.0 + e) * (nu_kin + d * (st.theta / PI).sqrt());
    st.alpha_s * rho_s * (nu_kin + nu_col)
}

/// Bulk viscosity lam_s = a_s rho_s (4/3) a_s g0 (1+e) d sqrt(Theta/pi) [Pa s].
#[inline]
pub fn bulk_viscosity(alpha_s: f64, rho_s: f64, d: f64, e: f64, g0: f64, theta: f64) -> f64 {
    alpha_s * rho_s * (4.0 / 3.0) * alpha_s * g0 * (1.0 + e) * d * (theta / PI).sqrt()
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    pub(crate) fn state(
        alpha_s: f64,
        g0: f64,
        theta: f64,
        tau_f: f64,
        inv_tau_c: f64,
    ) -> CollisionalState {
        CollisionalState {
            alpha_s,
            g0,
            theta,
            tau_f,
            inv_tau_c,
        }
    }

    #[test]
    fn dilute_limit_is_kinetic_nu() {
        // a_s -> 0 with no collisions: nu = (1/2) tau_F Theta.
        let mu = shear_viscosity(state(1e-12, 1.0, 0.01, 0.2, 0.0), 1000.0, 1e-4, 0.9);
        let nu = mu / (1e-12 * 1000.0);
        assert!((nu - 0.5 * 0.2 * 0.01).abs() < 1e-12);
    }

    #[test]
    fn collision_dominated_limit() {
        // tau_F -> infinity: nu_kin -> Theta (1 + a g0 phi) / (sigma_c / tau_c).
        let (a, g0, e, th, itc) = (0.4, 3.0, 0.9, 0.01, 500.0);
        let phi = 0.4 * (1.0 + e) * (3.0 * e - 1.0);
        let sig = 0.2 * (1.0 + e) * (3.0 - e);
        let nu_kin = th * (1.0 + a * g0 * phi) / (sig * itc);
        let d = 2e-4;
        let expect =
            a * 2500.0 * (nu_kin + 0.8 * a * g0 * (1.0 + e) * (nu_kin + d * (th / PI).sqrt()));
        let got = shear_viscosity(state(a, g0, th, 1e12, itc), 2500.0, d, e);
        assert!((got - expect).abs() < 1e-9 * expect);
    }
}
