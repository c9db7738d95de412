//! Collision frequency and collisional dissipation (physics.md 1.3).

use std::f64::consts::PI;

/// Collision frequency 1/tau_c = 24 a_s g0 / d sqrt(Theta/pi) [1/s].
#[inline]
pub fn collision_frequency(alpha_s: f64, g0: f64, d: f64, theta: f64) -> f64 {
    24.0 * alpha_s * g0 / d * (theta.max(0.0) / PI).sqrt()
}

/// Dissipation rate per unit Theta equation, eps_c = (1/3)(1 - e^2) Theta / tau_c
/// [m^2/s^3] (physics.md 1.3), so that a_s rho_s eps_c =
/// 8 (1 - e^2) g0 a_s^2 rho_s Theta^1.5 / (d sqrt(pi)).
#[inline]
pub fn collisional_dissipation_rate(alpha_s: f64, g0: f64, d: f64, e: f64, theta: f64) -> f64 {
    (1.0 - e * e) / 3.0 * theta * collision_frequency(alpha_s, g0, d, theta)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dissipation_equals_closed_form_of_physics_md() {
        let (a, g0, d, e, th): (f64, f64, f64, f64, f64) = (0.4, 2.7, 264e-6, 0.9, 1e-2);
        let closed = 8.0 * (1.0 - e * e) * g0 * a * th.powf(1.5) / (d * PI.sqrt());
        let got = collisional_dissipation_rate(a, g0, d, e, th);
        assert!((got - closed).abs() < 1e-12 * closed);
    }
}
