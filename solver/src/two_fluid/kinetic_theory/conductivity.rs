//! Granular-temperature conductivity (physics.md 1.3).

use std::f64::consts::PI;

/// Diffusivity of Theta, K_kin + K_col [m^2/s] (multiply by a_s rho_s for the
/// conductivity), with phi_cond = (3/5)(1+e)^2 (2e-1), xi_c = (1+e)(49-33e)/100,
/// K_kin = [(5/9) tau_F Theta (1 + a_s g0 phi_cond)] / [1 + (5/9) tau_F xi_c / tau_c],
/// K_col = a_s g0 (1+e) [(6/5) K_kin + (4/3) d sqrt(Theta/pi)].
#[inline]
pub fn granular_conductivity(
    alpha_s: f64,
    d: f64,
    e: f64,
    g0: f64,
    theta: f64,
    tau_f: f64,
    inv_tau_c: f64,
) -> f64 {
    let phi_cond = 0.6 * (1.0 + e) * (1.0 + e) * (2.0 * e - 1.0);
    let xi_c = (1.0 + e) * (49.0 - 33.0 * e) / 100.0;
    let k_kin = (5.0 / 9.0) * tau_f * theta * (1.0 + alpha_s * g0 * phi_cond)
        / (1.0 + (5.0 / 9.0) * tau_f * xi_c * inv_tau_c);
    let k_col = alpha_s * g0 * (1.0 + e) * (1.2 * k_kin + (4.0 / 3.0) * d * (theta / PI).sqrt());
    k_kin + k_col
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dilute_limit() {
        let k = granular_conductivity(0.0, 1e-4, 0.9, 1.0, 0.02, 0.3, 0.0);
        assert!((k - 5.0 / 9.0 * 0.3 * 0.02).abs() < 1e-15);
    }

    #[test]
    fn positive_and_grows_with_theta() {
        let k1 = granular_conductivity(0.5, 2.6e-4, 0.9, 4.0, 1e-3, 0.5, 300.0);
        let k2 = granular_conductivity(0.5, 2.6e-4, 0.9, 4.0, 1e-2, 0.5, 950.0);
        assert!(k1 > 0.0 && k2 > k1);
    }
}
