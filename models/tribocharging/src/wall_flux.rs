//! The wall charge flux of Maxwellian incident particles, physics.md 3.3.
//!
//! ```text
//!   J_wall = a_p rho_p k (chi_eq - chi-)                    [C/(m^2 s)], into the solid phase
//!   k      = C_bc (rho_p / Y*)^(2/5) Theta^(9/10)           [m/s], the "charging velocity"
//!   chi_eq = (pi d_p^2 / m_p) eps0 (dPhi_wp/delta_c + sigma_wall/(2 eps0))
//! ```
//!
//! `C_bc` is the integral over the incident half-space of a Maxwellian (variance
//! Theta per component) of |c.n| A_max(|c.n|) / (pi d_p^2), the fraction of the
//! condenser charge gap closed per collision (physics.md 3.1, 3.2):
//!
//! ```text
//!   k = (beta'/d_p) int_0^inf c^(9/5) exp(-c^2/(2 Theta)) dc / sqrt(2 pi Theta)
//!     = 2^(9/10) Gamma(2/5)/(5 sqrt(pi)) (5 pi/(16 sqrt 2))^(2/5) (rho_p/Y*)^(2/5) Theta^(9/10)
//! ```
//!
//! The 16 is the constant of the A_max bracket (physics.md 3.1, [`HertzBracket`]):
//! with Kolehmainen's 32, A_max and so C_bc and k are multiplied by
//! (16/32)^(2/5) = 2^(-2/5), so every function here takes the bracket.

use crate::collision::CondenserModel;
use crate::constants::VACUUM_PERMITTIVITY;
use crate::contact::HertzBracket;
use crate::error::Result;
use crate::gamma::gamma;
use crate::material::Particle;
use crate::validate::{finite, non_negative, positive};
use std::f64::consts::{PI, SQRT_2};

/// Which coefficient C_bc the charging velocity uses (physics.md 3.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ChargingVelocityCoefficient {
    /// The exact Maxwellian integral, C_bc ~ 0.404 (default) **[fix]**.
    #[default]
    Corrected,
    /// The source's C_bc = Y_bc / 2 ~ 0.0765, low by 2^(12/5) ~ 5.28.
    Source,
}

impl ChargingVelocityCoefficient {
    /// The value of C_bc [-] with the A_max bracket constant `bracket`
    /// (physics.md 3.1: 16, or Kolehmainen's 32, which multiplies C_bc by 2^(-2/5)).
    pub fn value(self, bracket: HertzBracket) -> f64 {
        match self {
            ChargingVelocityCoefficient::Corrected => corrected_coefficient(bracket),
            ChargingVelocityCoefficient::Source => 0.5 * source_y_bc(bracket),
        }
    }
}

/// (5 pi / (C sqrt 2))^(2/5), C = 16 or 32: the bracket of beta'/d_p per
/// (rho_p/Y*)^(2/5) (physics.md 3.1 with m_p = rho_p pi d_p^3 / 6).
fn bracket_factor(bracket: HertzBracket) -> f64 {
    (5.0 * PI / (bracket.value() * SQRT_2)).powf(0.4)
}

/// Corrected coefficient C_bc = 2^(9/10) Gamma(2/5)/(5 sqrt(pi)) (5 pi/(C sqrt 2))^(2/5)
/// [-] (physics.md 3.3, [fix]): ~0.404 with C = 16, 2^(-2/5) of that with 32.
pub fn corrected_coefficient(bracket: HertzBracket) -> f64 {
    2f64.powf(0.9) * gamma(0.4) / (5.0 * PI.sqrt()) * bracket_factor(bracket)
}

/// The source's Y_bc = Gamma(2/5)/(5 sqrt(2) sqrt(pi)) (5 pi/(C sqrt 2))^(2/5)
/// [-] (physics.md 3.3; ~0.153 with C = 16); the source's coefficient is Y_bc / 2.
pub fn source_y_bc(bracket: HertzBracket) -> f64 {
    gamma(0.4) / (5.0 * SQRT_2 * PI.sqrt()) * bracket_factor(bracket)
}

/// Charging velocity k = C_bc (rho_p / Y*)^(2/5) Theta^(9/10) [m/s]
/// (physics.md 3.3), for particle density `particle_density` [kg/m^3],
/// effective modulus `effective_modulus` Y* [Pa] and granular temperature
/// `granular_temperature` Theta [m^2/s^2] (k = 0 at Theta = 0); C_bc with the
/// A_max bracket constant `bracket` (physics.md 3.1).
pub fn charging_velocity(
    coefficient: ChargingVelocityCoefficient,
    bracket: HertzBracket,
    particle_density: f64,
    effective_modulus: f64,
    granular_temperature: f64,
) -> Result<f64> {
    let rho = positive("particle_density", particle_density)?;
    let y = positive("effective_modulus", effective_modulus)?;
    let theta = non_negative("granular_temperature", granular_temperature)?;
    Ok(coefficient.value(bracket) * (rho / y).powf(0.4) * theta.powf(0.9))
}

/// Equilibrium charge per mass chi_eq = q*_eq / m_p [C/kg] (physics.md 3.3)
/// in the selected q*_eq form ([`equilibrium_particle_charge`]). The condenser
/// form is chi_eq = (pi d_p^2/m_p) eps0 (dPhi_wp/delta_c + sigma_wall/(2 eps0)),
/// the fixed point of the single-collision law of 3.2 (~ -1.2e-3 C/kg for MGB
/// in PMMA); Kolehmainen's is half of it.
pub fn equilibrium_charge_per_mass(
    particle: &Particle,
    model: &CondenserModel,
    form: EquilibriumChargeForm,
) -> Result<f64> {
    particle.validate()?;
    Ok(equilibrium_particle_charge(form, particle.diameter, model)? / particle.mass())
}

/// Which equilibrium particle charge q*_eq to use (physics.md 3.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum EquilibriumChargeForm {
    /// Condenser model: q*_eq = chi_eq m_p = pi eps0 d_p^2 (dPhi_wp/delta_c + sigma_wall/(2 eps0))
    /// (default; consistent with chi_eq).
    #[default]
    Condenser,
    /// Kolehmainen et al.: half of the condenser value (image charge of a conducting wall),
    /// (1/2)(pi eps0/delta_c) dPhi_wp d_p^2 at sigma_wall = 0.
    Kolehmainen,
}

/// Equilibrium charge of one particle, q*_eq [C] (physics.md 3.3), for a
/// particle of diameter `diameter` [m].
pub fn equilibrium_particle_charge(
    form: EquilibriumChargeForm,
    diameter: f64,
    model: &CondenserModel,
) -> Result<f64> {
    let d = positive("particle_diameter", diameter)?;
    model.validate()?;
    let condenser = PI
        * VACUUM_PERMITTIVITY
        * d
        * d
        * (model.work_function_difference / model.cutoff_distance
            + model.wall_surface_charge / (2.0 * VACUUM_PERMITTIVITY));
    Ok(match form {
        EquilibriumChargeForm::Condenser => condenser,
        EquilibriumChargeForm::Kolehmainen => 0.5 * condenser,
    })
}

/// Wall charge flux into the solid phase, J_wall = a_p rho_p k (chi_eq - chi)
/// [C/(m^2 s)] (physics.md 3.3), with `alpha_p` the solid volume fraction at the
/// wall, `particle_density` [kg/m^3], charging velocity `k` [m/s] and charges
/// per mass [C/kg].
pub fn wall_charge_flux(
    alpha_p: f64,
    particle_density: f64,
    charging_velocity: f64,
    chi_eq: f64,
    chi: f64,
) -> Result<f64> {
    let a = non_negative("alpha_p", alpha_p)?;
    let rho = positive("particle_density", particle_density)?;
    let k = non_negative("charging_velocity", charging_velocity)?;
    Ok(a * rho * k * (finite("chi_eq", chi_eq)? - finite("chi", chi)?))
}

/// The series "transfer velocity" of a cell-centred wall cell [m/s]:
/// k D/dn / (k + D/dn), so that the wall flux is a_p rho_p k_t (chi_eq - chi_cell)
/// once the face value of [`wall_face_charge`] is eliminated (physics.md 3.3).
/// `dispersion` D [m^2/s], `wall_distance` dn [m] (centre to face), `k` [m/s].
/// It is 0 when either D or k is 0.
pub fn wall_transfer_velocity(dispersion: f64, wall_distance: f64, k: f64) -> Result<f64> {
    let d = non_negative("dispersion", dispersion)?;
    let dn = positive("wall_distance", wall_distance)?;
    let k = non_negative("charging_velocity", k)?;
    let g = d / dn;
    Ok(if g + k > 0.0 { g * k / (g + k) } else { 0.0 })
}

/// The wall-face value of chi on a cell-centred grid (physics.md 3.3),
/// chi_face = (D/dn chi_cell + k chi_eq) / (D/dn + k) [C/kg], which makes the
/// diffusive flux a_p rho_p D (chi_face - chi_cell)/dn equal J_wall. Bounded
/// between chi_cell and chi_eq for any k, D >= 0 (never the explicit
/// extrapolation chi_cell + J/(D/dn), which overshoots chi_eq when k > D/dn).
/// With D = k = 0 the face takes the cell value.
pub fn wall_face_charge(
    dispersion: f64,
    wall_distance: f64,
    k: f64,
    chi_cell: f64,
    chi_eq: f64,
) -> Result<f64> {
    let d = non_negative("dispersion", dispersion)?;
    let dn = positive("wall_distance", wall_distance)?;
    let k = non_negative("charging_velocity", k)?;
    let chi_cell = finite("chi_cell", chi_cell)?;
    let chi_eq = finite("chi_eq", chi_eq)?;
    let g = d / dn;
    Ok(if g + k > 0.0 {
        (g * chi_cell + k * chi_eq) / (g + k)
    } else {
        chi_cell
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::{particle_wall_modulus, wall_max_contact_area};
    use crate::material::ElasticWall;

    const H16: HertzBracket = HertzBracket::Hertz16;

    #[test]
    fn coefficients_match_their_formulas() {
        // Independent evaluation with CPython's math.gamma(0.4) = 2.2181595437576878.
        let g = 2.218_159_543_757_687_8;
        let bracket = (5.0 * PI / (16.0 * 2f64.sqrt())).powf(0.4);
        let corrected = 2f64.powf(0.9) * g / (5.0 * PI.sqrt()) * bracket;
        let y_bc = g / (5.0 * 2f64.sqrt() * PI.sqrt()) * bracket;
        assert!((corrected_coefficient(H16) - corrected).abs() < 1e-14);
        assert!((source_y_bc(H16) - y_bc).abs() < 1e-14);
        // The spec's rounded values (3 significant digits).
        assert!((corrected_coefficient(H16) - 0.404).abs() < 5e-4);
        assert!((source_y_bc(H16) - 0.153).abs() < 5e-4);
        // Ratio corrected / source = 2^(12/5) ~ 5.28 (physics.md 3.3), for either bracket.
        for b in [H16, HertzBracket::Kolehmainen32] {
            let ratio = ChargingVelocityCoefficient::Corrected.value(b)
                / ChargingVelocityCoefficient::Source.value(b);
            assert!((ratio - 2f64.powf(2.4)).abs() < 1e-12);
        }
        // Kolehmainen's 32 in the bracket: C_bc from the formula with 32.
        let bracket32 = (5.0 * PI / (32.0 * 2f64.sqrt())).powf(0.4);
        let corrected32 = 2f64.powf(0.9) * g / (5.0 * PI.sqrt()) * bracket32;
        assert!((corrected_coefficient(HertzBracket::Kolehmainen32) - corrected32).abs() < 1e-14);
        println!(
            "C_bc corrected = {:.6}, Y_bc = {:.6}, source C_bc = Y_bc/2 = {:.6}, ratio = {:.4}",
            corrected_coefficient(H16),
            source_y_bc(H16),
            0.5 * source_y_bc(H16),
            2f64.powf(2.4)
        );
    }

    #[test]
    fn equilibrium_charge_of_mgb() {
        let p = Particle::glass_bead(267e-6).unwrap();
        let m = CondenserModel::glass_in_pmma();
        let chi_eq = equilibrium_charge_per_mass(&p, &m, EquilibriumChargeForm::Condenser).unwrap();
        // physics.md 3.3: chi_eq ~ -1.2e-3 C/kg for MGB.
        assert!((chi_eq / -1.2e-3 - 1.0).abs() < 0.05, "{chi_eq}");
        // The selected form: Kolehmainen's chi_eq is half, with or without sigma_wall.
        for sigma in [0.0, 2e-6] {
            let ms = CondenserModel::new(-1.5, 1e-7, sigma).unwrap();
            let c = equilibrium_charge_per_mass(&p, &ms, EquilibriumChargeForm::Condenser).unwrap();
            let k =
                equilibrium_charge_per_mass(&p, &ms, EquilibriumChargeForm::Kolehmainen).unwrap();
            assert_eq!(k, 0.5 * c);
        }
        let q =
            equilibrium_particle_charge(EquilibriumChargeForm::Condenser, p.diameter, &m).unwrap();
        assert!((q / p.mass() - chi_eq).abs() < 1e-12 * chi_eq.abs());
        let qk = equilibrium_particle_charge(EquilibriumChargeForm::Kolehmainen, p.diameter, &m)
            .unwrap();
        assert!((qk - 0.5 * q).abs() < 1e-25);
        // Condenser form at sigma = 0 is pi eps0 d^2 dPhi / delta_c.
        let direct = PI * VACUUM_PERMITTIVITY * p.diameter.powi(2) * (-1.5) / 1e-7;
        assert!((q - direct).abs() < 1e-12 * direct.abs());
    }

    /// Composite Gauss-Legendre on [a, b] with `panels` panels of `nodes.len()` points.
    fn gauss_legendre(f: impl Fn(f64) -> f64, a: f64, b: f64, panels: usize, n: usize) -> f64 {
        // Nodes and weights by Newton's method on P_n.
        let mut xs = vec![0.0; n];
        let mut ws = vec![0.0; n];
        let legendre = |x: f64| {
            // (P_n(x), P_n'(x)) by the three-term recurrence.
            let (mut p0, mut p1) = (1.0, x);
            for m in 2..=n {
                let p2 = ((2 * m - 1) as f64 * x * p1 - (m - 1) as f64 * p0) / m as f64;
                p0 = p1;
                p1 = p2;
            }
            (p1, n as f64 * (x * p1 - p0) / (x * x - 1.0))
        };
        for j in 0..n {
            let mut x = (PI * (j as f64 + 0.75) / (n as f64 + 0.5)).cos();
            for _ in 0..50 {
                let (p, dp) = legendre(x);
                let dx = p / dp;
                x -= dx;
                if dx.abs() < 1e-15 {
                    break;
                }
            }
            let (_, dp) = legendre(x);
            xs[j] = x;
            ws[j] = 2.0 / ((1.0 - x * x) * dp * dp);
        }
        assert!((ws.iter().sum::<f64>() - 2.0).abs() < 1e-13);
        let h = (b - a) / panels as f64;
        let mut s = 0.0;
        for p in 0..panels {
            let c = a + (p as f64 + 0.5) * h;
            for j in 0..n {
                s += ws[j] * f(c + 0.5 * h * xs[j]);
            }
        }
        s * 0.5 * h
    }

    #[test]
    fn corrected_coefficient_is_the_maxwellian_integral() {
        // k = int over the incident half-space of |c.n| A_max(|c.n|)/(pi d^2) f(c) d^3c,
        // f a Maxwellian of variance Theta per component (the tangential integrals are 1).
        // Substituting c_n = s^5 removes the c^(9/5) endpoint singularity:
        // int_0^inf c^(9/5) g(c) dc = int_0^inf 5 s^13 g(s^5) ds, smooth.
        let p = Particle::glass_bead(267e-6).unwrap();
        for wall in [ElasticWall::as_stiff_as(&p), ElasticWall::pmma()] {
            let y_star = particle_wall_modulus(&p, &wall).unwrap();
            for theta in [1e-5_f64, 1e-2, 0.3] {
                let sigma = theta.sqrt();
                let maxwellian =
                    |c: f64| (-c * c / (2.0 * theta)).exp() / (2.0 * PI * theta).sqrt();
                let integrand = |s: f64| {
                    let c = s.powi(5);
                    let a = wall_max_contact_area(&p, y_star, c, H16).unwrap();
                    c * a / (PI * p.diameter.powi(2)) * maxwellian(c) * 5.0 * s.powi(4)
                };
                // exp(-c^2/2Theta) < 1e-40 beyond c = 13.6 sigma.
                let s_max = (13.6 * sigma).powf(0.2);
                let quad = gauss_legendre(integrand, 0.0, s_max, 40, 12);
                let closed = charging_velocity(
                    ChargingVelocityCoefficient::Corrected,
                    H16,
                    p.density,
                    y_star,
                    theta,
                )
                .unwrap();
                let rel = (quad - closed).abs() / closed;
                assert!(
                    rel < 1e-6,
                    "Theta {theta}: quadrature {quad} vs closed form {closed}, rel {rel:e}"
                );
                println!("Theta = {theta:e}: k quadrature = {quad:.10e}, closed form = {closed:.10e}, rel. error = {rel:.2e}");
            }
        }
    }

    #[test]
    fn face_value_is_bounded_and_balances_the_flux() {
        let (chi_cell, chi_eq) = (-1e-6, -1.2e-3);
        for (d, dn, k) in [(1e-8, 1e-3, 1e-5), (1e-8, 1e-3, 1e-9), (1e-3, 1e-3, 1e-5)] {
            let f = wall_face_charge(d, dn, k, chi_cell, chi_eq).unwrap();
            assert!(f <= chi_cell && f >= chi_eq);
            // Diffusive flux (into the domain) equals J_wall at the face value.
            let diffusive = d * (f - chi_cell) / dn;
            let j = k * (chi_eq - f);
            assert!((diffusive - j).abs() < 1e-12 * j.abs());
            let kt = wall_transfer_velocity(d, dn, k).unwrap();
            assert!((kt * (chi_eq - chi_cell) - j).abs() < 1e-12 * j.abs());
        }
        assert_eq!(wall_face_charge(0.0, 1e-3, 0.0, 2.0, 5.0).unwrap(), 2.0);
        assert_eq!(wall_transfer_velocity(0.0, 1e-3, 1.0).unwrap(), 0.0);
        assert!(matches!(
            wall_face_charge(1e-8, 0.0, 1e-5, 0.0, 1.0),
            Err(e) if e.to_string().contains("invalid parameter `wall_distance`")
        ));
    }

    #[test]
    fn flux_sign_and_errors() {
        // Glass in PMMA: chi_eq < 0, so an uncharged bed receives negative charge.
        let j = wall_charge_flux(0.4, 2476.0, 2e-8, -1.2e-3, 0.0).unwrap();
        assert!(j < 0.0);
        assert!((j - 0.4 * 2476.0 * 2e-8 * -1.2e-3).abs() < 1e-20);
        assert!(matches!(
            charging_velocity( ChargingVelocityCoefficient::Corrected, H16, 2476.0, 0.0, 1e-5 ),
            Err(e) if e.to_string().contains("invalid parameter `effective_modulus`")
        ));
        assert!(matches!(
            charging_velocity(ChargingVelocityCoefficient::Corrected, H16, -1.0, 1e9, 1e-5),
            Err(e) if e.to_string().contains("invalid parameter `particle_density`")
        ));
        assert!(matches!(
            charging_velocity( ChargingVelocityCoefficient::Corrected, H16, 2476.0, 1e9, -1e-5 ),
            Err(e) if e.to_string().contains("invalid parameter `granular_temperature`")
        ));
        assert_eq!(
            charging_velocity(ChargingVelocityCoefficient::Source, H16, 2476.0, 1e9, 0.0).unwrap(),
            0.0
        );
        assert!(matches!(
            wall_charge_flux(0.4, 2476.0, 2e-8, f64::NAN, 0.0),
            Err(e) if e.to_string().contains("invalid parameter `chi_eq`")
        ));
    }
}
