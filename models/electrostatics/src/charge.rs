//! Volume charge density of the mixture (physics.md sec. 2):
//! `q_v = sum_s q_s alpha_s`, `q_s = rho_s chi_s`.

/// Charge per particle volume q_s [C/m^3] of a solid of density `rho_s`
/// [kg/m^3] carrying `chi_s` [C/kg]: `q_s = rho_s chi_s`.
pub fn charge_density_from_charge_per_mass(rho_s: f64, charge_per_mass: f64) -> f64 {
    rho_s * charge_per_mass
}

/// Volume charge density of the mixture per cell, q_v = sum_s q_s alpha_s
/// [C/m^3 of mixture], from per-phase volume fractions `alpha_s` [-] and
/// per-phase charge densities `q_s` [C/m^3 of particle volume] (one array per
/// phase, one value per cell; lengths checked by the caller).
pub fn volume_charge_density<A: AsRef<[f64]>, Q: AsRef<[f64]>>(
    n_cells: usize,
    alpha_s: &[A],
    q_s: &[Q],
) -> Vec<f64> {
    let mut q_v = vec![0.0; n_cells];
    for (a, q) in alpha_s.iter().zip(q_s) {
        for ((out, &a), &q) in q_v.iter_mut().zip(a.as_ref()).zip(q.as_ref()) {
            *out += q * a;
        }
    }
    q_v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sums_over_phases() {
        // MGB at chi = -0.222 uC/kg: q_s = 2476.1 * -0.222e-6 C/m^3.
        let q = charge_density_from_charge_per_mass(2476.1, -0.222e-6);
        assert!((q + 5.496942e-4).abs() < 1e-10);
        let alpha = [vec![0.1, 0.2], vec![0.3, 0.0]];
        let qs = [vec![1.0, 2.0], vec![-1.0, 5.0]];
        let qv = volume_charge_density(2, &alpha, &qs);
        assert!((qv[0] - (0.1 - 0.3)).abs() < 1e-15);
        assert!((qv[1] - 0.4).abs() < 1e-15);
    }
}
