//! Bruggeman effective-medium permittivity of a gas-particle mixture
//! (physics.md sec. 2).
//!
//! For spherical inclusions of permittivity `eps_p` in a host `eps_g`, the
//! Bruggeman (asymmetric, "Hanai-Bruggeman") relation reads
//!
//! ```text
//!   a_g = ((eps_p - eps_m) / (eps_p - eps_g)) (eps_g / eps_m)^(1/3)
//! ```
//!
//! with `a_g = 1 - a_p` the gas volume fraction. With `y = eps_m^(1/3)` it is the
//! depressed cubic
//!
//! ```text
//!   g(y) = y^3 + c y - eps_p = 0,      c = a_g (eps_p - eps_g) / eps_g^(1/3) >= 0,
//! ```
//!
//! strictly increasing in `y` (`g' = 3 y^2 + c > 0`), with `g(eps_g^(1/3)) <= 0`
//! and `g(eps_p^(1/3)) >= 0`: exactly one root between eps_g and eps_p. Because
//! `c` falls as `a_p` grows, the root (eps_m) rises monotonically with `a_p`
//! from eps_g (a_p = 0) to eps_p (a_p = 1). We find it by Newton's method kept
//! inside the bracket (a bisection step whenever Newton would leave it).

use crate::error::ElectrostaticsError;

/// Checks a Bruggeman parameter pair of relative permittivities: finite, with
/// `0 < eps_gas <= eps_particle`.
pub fn check_parameters(eps_particle: f64, eps_gas: f64) -> Result<(), ElectrostaticsError> {
    if !(eps_gas.is_finite() && eps_gas > 0.0) {
        return Err(ElectrostaticsError::InvalidPermittivity(format!(
            "Bruggeman: gas relative permittivity must be positive and finite, got {eps_gas}"
        )));
    }
    if !(eps_particle.is_finite() && eps_particle >= eps_gas) {
        return Err(ElectrostaticsError::InvalidPermittivity(format!(
            "Bruggeman: particle relative permittivity must be finite and >= the gas value {eps_gas}, got {eps_particle}"
        )));
    }
    Ok(())
}

/// The Bruggeman mixture relative permittivity eps_m [-] at particle volume
/// fraction `alpha_p` [-] (0..=1), for particle and gas relative permittivities
/// `eps_particle >= eps_gas > 0`.
pub fn bruggeman_permittivity(
    alpha_p: f64,
    eps_particle: f64,
    eps_gas: f64,
) -> Result<f64, ElectrostaticsError> {
    check_parameters(eps_particle, eps_gas)?;
    if !(alpha_p.is_finite() && (0.0..=1.0).contains(&alpha_p)) {
        return Err(ElectrostaticsError::InvalidInput(format!(
            "Bruggeman: particle volume fraction must be in [0, 1], got {alpha_p}"
        )));
    }
    Ok(solve_unchecked(alpha_p, eps_particle, eps_gas))
}

/// The root of the cubic for validated inputs.
pub(crate) fn solve_unchecked(alpha_p: f64, eps_p: f64, eps_g: f64) -> f64 {
    if eps_p == eps_g || alpha_p >= 1.0 {
        return eps_p;
    }
    let alpha_g = 1.0 - alpha_p;
    let c = alpha_g * (eps_p - eps_g) / eps_g.cbrt();
    let g = |y: f64| y * y * y + c * y - eps_p;
    let (mut lo, mut hi) = (eps_g.cbrt(), eps_p.cbrt());
    if alpha_p <= 0.0 {
        return eps_g;
    }
    // Start from the mixture of the cube roots (exact at both ends).
    let mut y = alpha_g * lo + alpha_p * hi;
    for _ in 0..100 {
        let gy = g(y);
        if gy == 0.0 {
            break;
        }
        if gy < 0.0 {
            lo = y;
        } else {
            hi = y;
        }
        let newton = y - gy / (3.0 * y * y + c);
        let next = if newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        let converged = (next - y).abs() <= 4.0 * f64::EPSILON * y || hi - lo <= f64::EPSILON * hi;
        y = next;
        if converged {
            break;
        }
    }
    (y * y * y).clamp(eps_g, eps_p)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Bruggeman relation solved for a_g, to check roots against.
    fn alpha_gas_of(eps_m: f64, eps_p: f64, eps_g: f64) -> f64 {
        (eps_p - eps_m) / (eps_p - eps_g) * (eps_g / eps_m).cbrt()
    }

    /// Cardano's formula for the one real root of y^3 + c y - p (c > 0).
    fn cardano(alpha_p: f64, eps_p: f64, eps_g: f64) -> f64 {
        let c = (1.0 - alpha_p) * (eps_p - eps_g) / eps_g.cbrt();
        let half = 0.5 * eps_p;
        let disc = (half * half + c * c * c / 27.0).sqrt();
        // u v = -c/3 for the two cube roots: the stable form of u + v.
        let u = (half + disc).cbrt();
        let y = u - c / (3.0 * u);
        y * y * y
    }

    #[test]
    fn root_satisfies_the_relation_and_matches_cardano() {
        for &(eps_p, eps_g) in &[(6.0, 1.0), (6.0, 1.0006), (80.0, 1.0), (2.0, 1.9)] {
            for j in 0..=100 {
                let a = j as f64 / 100.0;
                let e = bruggeman_permittivity(a, eps_p, eps_g).unwrap();
                assert!(
                    e >= eps_g && e <= eps_p,
                    "root {e} outside [{eps_g}, {eps_p}]"
                );
                let back = alpha_gas_of(e, eps_p, eps_g);
                assert!((back - (1.0 - a)).abs() < 1e-12, "a_p {a}: a_g {back}");
                let c = cardano(a, eps_p, eps_g);
                assert!((e - c).abs() < 1e-9 * eps_p, "a_p {a}: {e} vs Cardano {c}");
            }
        }
    }

    #[test]
    fn limits_and_monotone_in_alpha() {
        let (eps_p, eps_g) = (6.0, 1.0);
        assert_eq!(bruggeman_permittivity(0.0, eps_p, eps_g).unwrap(), eps_g);
        assert_eq!(bruggeman_permittivity(1.0, eps_p, eps_g).unwrap(), eps_p);
        // Close to the ends the root approaches the limits continuously.
        let e0 = bruggeman_permittivity(1e-9, eps_p, eps_g).unwrap();
        let e1 = bruggeman_permittivity(1.0 - 1e-9, eps_p, eps_g).unwrap();
        assert!((e0 - eps_g).abs() < 1e-7 && (e1 - eps_p).abs() < 1e-7);
        let mut prev = 0.0;
        for j in 0..=1000 {
            let e = bruggeman_permittivity(j as f64 / 1000.0, eps_p, eps_g).unwrap();
            assert!(
                e > prev,
                "not strictly increasing at a_p = {}",
                j as f64 / 1000.0
            );
            prev = e;
        }
        // Dilute limit (Maxwell Garnett): eps_m ~ eps_g (1 + 3 a (eps_p - eps_g)/(eps_p + 2 eps_g)).
        let a = 1e-4;
        let e = bruggeman_permittivity(a, eps_p, eps_g).unwrap();
        let mg = eps_g * (1.0 + 3.0 * a * (eps_p - eps_g) / (eps_p + 2.0 * eps_g));
        assert!((e - mg).abs() < 1e-7, "{e} vs {mg}");
    }

    #[test]
    fn bad_parameters_are_errors() {
        assert!(matches!(
            bruggeman_permittivity(f64::NAN, 6.0, 1.0),
            Err(e) if e.to_string().contains("invalid electrostatics input: Bruggeman: particle volume fraction")
        ));
        assert!(matches!(
            bruggeman_permittivity(-0.1, 6.0, 1.0),
            Err(e) if e.to_string().contains("invalid electrostatics input: Bruggeman: particle volume fraction")
        ));
        assert!(matches!(
            bruggeman_permittivity(1.1, 6.0, 1.0),
            Err(e) if e.to_string().contains("invalid electrostatics input: Bruggeman: particle volume fraction")
        ));
        assert!(matches!(
            bruggeman_permittivity(0.5, 0.5, 1.0),
            Err(e) if e.to_string().contains("invalid permittivity: Bruggeman: particle relative permittivity")
        ));
        assert!(matches!(
            bruggeman_permittivity(0.5, 6.0, 0.0),
            Err(e) if e.to_string().contains("invalid permittivity: Bruggeman: gas relative permittivity")
        ));
        assert!(matches!(
            bruggeman_permittivity(0.5, f64::INFINITY, 1.0),
            Err(e) if e.to_string().contains("invalid permittivity: Bruggeman: particle relative permittivity")
        ));
        assert_eq!(bruggeman_permittivity(0.3, 2.0, 2.0).unwrap(), 2.0);
    }
}
