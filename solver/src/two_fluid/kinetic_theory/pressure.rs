//! Granular (kinetic + collisional) pressure (physics.md 1.3).

/// P_s = a_s rho_s Theta [1 + 2 (1 + e) a_s g0] [Pa].
#[inline]
pub fn granular_pressure(alpha_s: f64, rho_s: f64, theta: f64, e: f64, g0: f64) -> f64 {
    alpha_s * rho_s * theta * (1.0 + 2.0 * (1.0 + e) * alpha_s * g0)
}

/// dP_s/da_s at fixed Theta [Pa]: rho_s Theta [1 + 4 (1+e) a_s g0 + 2 (1+e) a_s^2 g0'].
#[inline]
pub fn granular_pressure_derivative(
    alpha_s: f64,
    rho_s: f64,
    theta: f64,
    e: f64,
    g0: f64,
    dg0: f64,
) -> f64 {
    rho_s
        * theta
        * (1.0 + 4.0 * (1.0 + e) * alpha_s * g0 + 2.0 * (1.0 + e) * alpha_s * alpha_s * dg0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::two_fluid::kinetic_theory::{radial_distribution, radial_distribution_derivative};

    #[test]
    fn derivative_matches_finite_difference() {
        let p = |a: f64| granular_pressure(a, 2476.0, 1e-2, 0.9, radial_distribution(a, 0.64));
        for &a in &[0.05, 0.3, 0.55, 0.62] {
            let h = 1e-7;
            let fd = (p(a + h) - p(a - h)) / (2.0 * h);
            let g0 = radial_distribution(a, 0.64);
            let ex = granular_pressure_derivative(
                a,
                2476.0,
                1e-2,
                0.9,
                g0,
                radial_distribution_derivative(a, 0.64),
            );
            assert!((fd - ex).abs() < 1e-6 * ex, "a {a}: {fd} vs {ex}");
        }
    }

    #[test]
    fn dilute_limit_is_ideal_gas_law() {
        // a_s -> 0: P_s -> a_s rho_s Theta.
        let a = 1e-9;
        let p = granular_pressure(a, 2476.0, 0.01, 0.9, 1.0);
        assert!((p / (a * 2476.0 * 0.01) - 1.0).abs() < 1e-8);
    }
}
