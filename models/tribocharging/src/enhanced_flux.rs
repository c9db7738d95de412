//! The wall flux with inhibition by the wall layer (source eq. 5.14) and its
//! reduced form (5.15), physics.md 3.6.
//!
//! ```text
//!   J = k q_eq [1 - max(q/q_eq, q/q_wall)]          (5.14)
//!   J = k (q_eq/q_wall) (q_wall - q)                (5.15, when |q_eq| >= |q_wall|)
//! ```
//!
//! q, q_eq and q_wall are in one unit throughout (all per-particle charges [C],
//! or all charges per mass [C/kg]); J then has that unit times m/s. Multiply a
//! per-mass J by a_p rho_p to get the flux per wall area [C/(m^2 s)] of
//! physics.md 3.3. q_eq and q_wall must be non-zero and of the same sign (the
//! trapping law, physics.md 3.6); the formulas are then sign-correct for
//! negative charges as written: the ratios q/q_eq and q/q_wall are positive for
//! charges of the same sign.

use crate::error::{Result, TribochargingError};
use crate::validate::{finite, non_negative, nonzero};

/// Which wall-flux law drives the charging.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WallFluxLaw {
    /// J = k (q_eq - q), physics.md 3.3 (default).
    #[default]
    Plain,
    /// J = k q_eq [1 - max(q/q_eq, q/q_wall)], eq. 5.14.
    Enhanced5_14,
    /// J = k (q_eq/q_wall)(q_wall - q), eq. 5.15.
    Reduced5_15,
}

fn check_pair(q_eq: f64, q_wall: f64) -> Result<(f64, f64)> {
    let q_eq = nonzero("q_eq", q_eq)?;
    let q_wall = nonzero("q_wall", q_wall)?;
    if q_eq.signum() != q_wall.signum() {
        return Err(TribochargingError::OutOfValidity(format!(
            "wall flux with inhibition: q_eq = {q_eq:e} and q_wall = {q_wall:e} must have the same sign"
        )));
    }
    Ok((q_eq, q_wall))
}

/// Plain wall flux J = k (q_eq - q) (physics.md 3.3), `k` [m/s].
pub fn plain_flux(k: f64, q: f64, q_eq: f64) -> Result<f64> {
    Ok(non_negative("charging_velocity", k)? * (finite("q_eq", q_eq)? - finite("q", q)?))
}

/// Eq. 5.14: J = k q_eq [1 - max(q/q_eq, q/q_wall)] (physics.md 3.6).
pub fn enhanced_flux(k: f64, q: f64, q_eq: f64, q_wall: f64) -> Result<f64> {
    let k = non_negative("charging_velocity", k)?;
    let q = finite("q", q)?;
    let (q_eq, q_wall) = check_pair(q_eq, q_wall)?;
    Ok(k * q_eq * (1.0 - (q / q_eq).max(q / q_wall)))
}

/// Eq. 5.15: J = k (q_eq/q_wall)(q_wall - q) (physics.md 3.6), the reduction
/// of 5.14 for a charge q of the sign of q_eq and q_wall (or zero) with
/// |q_eq| >= |q_wall|. Errors where the reduction does not hold: when
/// |q_eq| < |q_wall|, and when q is non-zero and of the opposite sign (there
/// 5.14 is the plain flux; use [`enhanced_flux`]), instead of returning a branch
/// silently.
pub fn reduced_flux(k: f64, q: f64, q_eq: f64, q_wall: f64) -> Result<f64> {
    let k = non_negative("charging_velocity", k)?;
    let q = finite("q", q)?;
    let (q_eq, q_wall) = check_pair(q_eq, q_wall)?;
    if q_eq.abs() < q_wall.abs() {
        return Err(TribochargingError::OutOfValidity(format!(
            "eq. 5.15 needs |q_eq| >= |q_wall|, got q_eq = {q_eq:e}, q_wall = {q_wall:e}"
        )));
    }
    if q != 0.0 && q.signum() != q_eq.signum() {
        return Err(TribochargingError::OutOfValidity(format!(
            "eq. 5.15 needs the charge q of the sign of q_eq (or zero), got q = {q:e}, q_eq = {q_eq:e}: for opposite signs use eq. 5.14"
        )));
    }
    Ok(k * (q_eq / q_wall) * (q_wall - q))
}

/// The flux of `law` (q_wall is ignored by [`WallFluxLaw::Plain`]).
pub fn wall_flux(law: WallFluxLaw, k: f64, q: f64, q_eq: f64, q_wall: f64) -> Result<f64> {
    match law {
        WallFluxLaw::Plain => plain_flux(k, q, q_eq),
        WallFluxLaw::Enhanced5_14 => enhanced_flux(k, q, q_eq, q_wall),
        WallFluxLaw::Reduced5_15 => reduced_flux(k, q, q_eq, q_wall),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reduced_is_the_enhanced_flux_for_same_sign_charges() {
        let k = 2e-5;
        let (q_eq, q_wall) = (-1.2e-3, -6e-5);
        for q in [0.0, -1e-6, -3e-5, -6e-5, -1e-4, -2e-3] {
            let a = enhanced_flux(k, q, q_eq, q_wall).unwrap();
            let b = reduced_flux(k, q, q_eq, q_wall).unwrap();
            assert!(
                (a - b).abs() <= 1e-15 * a.abs().max(1e-30),
                "q {q}: {a} vs {b}"
            );
        }
        // Zero at q = q_wall, negative (charging negative) below it, positive beyond it.
        assert!(enhanced_flux(k, q_wall, q_eq, q_wall).unwrap().abs() < 1e-22);
        assert!(enhanced_flux(k, 0.0, q_eq, q_wall).unwrap() < 0.0);
        assert!(enhanced_flux(k, 2.0 * q_wall, q_eq, q_wall).unwrap() > 0.0);
        // Speed-up at q = 0: 5.15 starts as fast as the plain flux (k q_eq) but stops at q_wall,
        // so its relaxation rate is k q_eq/q_wall = 20 k.
        let plain0 = plain_flux(k, 0.0, q_eq).unwrap();
        assert!((enhanced_flux(k, 0.0, q_eq, q_wall).unwrap() - plain0).abs() < 1e-20);
    }

    #[test]
    fn opposite_charge_gets_the_plain_flux_and_mirror_symmetry() {
        let k = 1.0;
        let (q_eq, q_wall) = (-1.0, -0.1);
        // q > 0 (opposite sign): max(q/q_eq, q/q_wall) = q/q_eq -> J = k (q_eq - q).
        let j = enhanced_flux(k, 0.5, q_eq, q_wall).unwrap();
        assert!((j - plain_flux(k, 0.5, q_eq).unwrap()).abs() < 1e-15);
        // Mirror: J(-q; -q_eq, -q_wall) = -J(q; q_eq, q_wall).
        for q in [0.3, 0.0, -0.05, -0.7, -2.0] {
            for law in [
                WallFluxLaw::Plain,
                WallFluxLaw::Enhanced5_14,
                WallFluxLaw::Reduced5_15,
            ] {
                if law == WallFluxLaw::Reduced5_15 && q > 0.0 {
                    continue; // refused: see below
                }
                let a = wall_flux(law, k, q, q_eq, q_wall).unwrap();
                let b = wall_flux(law, k, -q, -q_eq, -q_wall).unwrap();
                assert!((a + b).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn reduced_flux_refuses_a_charge_of_the_opposite_sign() {
        // 5.15 is 5.14's branch for q of the sign of q_eq; q = 0 is allowed (both agree).
        let (k, q_eq, q_wall) = (2.0, -1.0, -0.1);
        let (r0, e0) = (
            reduced_flux(k, 0.0, q_eq, q_wall).unwrap(),
            enhanced_flux(k, 0.0, q_eq, q_wall).unwrap(),
        );
        assert!((r0 - e0).abs() < 1e-15, "{r0} vs {e0}");
        assert!((reduced_flux(k, -0.0, q_eq, q_wall).unwrap() - k * q_eq).abs() < 1e-15);
        for (q, q_eq, q_wall) in [(0.3, -1.0, -0.1), (-1e-30, 1.0, 0.1)] {
            let e = reduced_flux(k, q, q_eq, q_wall).unwrap_err().to_string();
            assert!(e.contains("5.15") && e.contains("sign"), "{e}");
            assert!(matches!(
                wall_flux(WallFluxLaw::Reduced5_15, k, q, q_eq, q_wall),
                Err(e) if e.to_string().contains("outside the validity range: eq. 5.15 needs the charge q of the sign of q_eq")
            ));
            // 5.14 is defined there: the plain flux.
            let j = enhanced_flux(k, q, q_eq, q_wall).unwrap();
            assert_eq!(j, plain_flux(k, q, q_eq).unwrap());
        }
    }

    #[test]
    fn invalid_inputs_are_errors() {
        assert!(matches!(
            enhanced_flux(1.0, 0.0, -1.0, 0.1),
            Err(e) if e.to_string().contains("outside the validity range: wall flux with inhibition")
        ));
        assert!(matches!(
            enhanced_flux(1.0, 0.0, -1.0, 0.0),
            Err(e) if e.to_string().contains("invalid parameter `q_wall`")
        ));
        assert!(matches!(
            reduced_flux(1.0, 0.0, -0.1, -1.0),
            Err(e) if e.to_string().contains("outside the validity range: eq. 5.15 needs |q_eq| >= |q_wall|")
        ));
        assert!(matches!(
            plain_flux(-1.0, 0.0, 1.0),
            Err(e) if e.to_string().contains("invalid parameter `charging_velocity`")
        ));
        assert!(matches!(
            enhanced_flux(1.0, f64::NAN, -1.0, -0.1),
            Err(e) if e.to_string().contains("invalid parameter `q`")
        ));
        // Where |q_wall| > |q_eq| 5.14 is still defined: it is the plain flux for same-sign q.
        let j = enhanced_flux(1.0, -0.2, -0.5, -1.0).unwrap();
        assert!((j - plain_flux(1.0, -0.2, -0.5).unwrap()).abs() < 1e-15);
    }
}
