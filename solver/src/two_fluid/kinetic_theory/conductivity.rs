//! Granular-temperature conductivity (physics.md 1.3).

use super::CollisionalState;
use std::f64::consts::PI;

/// Diffusivity of Theta, K_kin + K_col [m^2/s] (multiply by a_s rho_s for the
/// conductivity), with phi_cond = (3/5)(1+e)^2 (2e-1), xi_c = (1+e)(49-33e)/100,
/// K_kin = [(5/9) tau_F Theta (1 + a_s g0 phi_cond)] / [1 + (5/9) tau_F xi_c / tau_c],
/// K_col = a_s g0 (1+e) [(6/5) K_kin + (4/3) d sqrt(Theta/pi)].
/// for grains of diameter `d` and restitution `e` in the local state `st`.
#[inline]
pub fn granular_conductivity(st: CollisionalState, d: f64, e: f64) -> f64 {
    let phi_cond = 0.6 * (1.0 + e) * (1.0 + e) * (2.0 * e - 1.0);
    let xi_c = (1.0 + e) * (49.0 - 33.0 * e) / 100.0;
    let k_kin = (5.0 / 9.0) * st.tau_f * st.theta * (1.0 + st.alpha_s * st.g0 * phi_cond)
        / (1.0 + (5.0 / 9.0) * st.tau_f * xi_c * st.inv_tau_c);
    let k_col =
        st.alpha_s * st.g0 * (1.0 + e) * (1.2 * k_kin + (4.0 / 3.0) * d * (st.theta / PI).sqrt());
    k_kin + k_col
}

#[cfg(test)]
mod tests {
    use super::super::viscosity::tests::state;
    use super::*;

    #[test]
    fn dilute_limit() {
        let k = granular_conductivity(state(0.0, 1.0, 0.02, 0.3, 0.0), 1e-4, 0.9);
        assert!((k - 5.0 / 9.0 * 0.3 * 0.02).abs() < 1e-15);
    }

    #[test]
    fn positive_and_grows_with_theta() {
        let k1 = granular_conductivity(state(0.5, 4.0, 1e-3, 0.5, 300.0), 2.6e-4, 0.9);
        let k2 = granular_conductivity(state(0.5, 4.0, 1e-2, 0.5, 950.0), 2.6e-4, 0.9);
        assert!(k1 > 0.0 && k2 > k1);
    }
}
