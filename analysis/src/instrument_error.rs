//! Instrument error bar of a measured charge per mass (physics.md 3.7).
//!
//! The electrometer is accurate to 0.5 % of its 2000 nC full scale (10 nC) and the
//! balance to 0.1 g (cases.md, facility). The error bar of Q_m = Q / m is the half-width
//! ```text
//! max over the four sign choices of |(Q +- dQ)/(m +- dm) - Q/m|.
//! ```

/// Electrometer accuracy dQ [nC] (0.5 % of 2000 nC full scale; cases.md).
pub const CHARGE_ACCURACY_NC: f64 = 10.0;
/// Balance accuracy dm [g] (cases.md).
pub const MASS_ACCURACY_G: f64 = 0.1;

/// Half-width [uC/kg] of the error bar of Q_m = charge_nc / mass_g (physics.md 3.7),
/// or `None` where m - dm <= 0 (the bound is then unbounded).
pub fn charge_per_mass_half_width(charge_nc: f64, mass_g: f64) -> Option<f64> {
    if mass_g - MASS_ACCURACY_G <= 0.0 {
        return None;
    }
    let q_m = charge_nc / mass_g;
    let mut half_width = 0.0_f64;
    for dq in [-CHARGE_ACCURACY_NC, CHARGE_ACCURACY_NC] {
        for dm in [-MASS_ACCURACY_G, MASS_ACCURACY_G] {
            half_width = half_width.max(((charge_nc + dq) / (mass_g + dm) - q_m).abs());
        }
    }
    Some(half_width)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_hand_computed_worst_case() {
        // Q = -4 nC, m = 0.4 g: Q/m = -10; worst case (-4 - 10)/(0.4 - 0.1) = -46.667,
        // half-width 36.667 uC/kg.
        let h = charge_per_mass_half_width(-4.0, 0.4).unwrap();
        assert!((h - (14.0 / 0.3 - 10.0)).abs() < 1e-12, "{h}");
        // A dropped sample, Q = -400 nC, m = 1960 g: worst |(-410)/1959.9 + 400/1960|.
        let h = charge_per_mass_half_width(-400.0, 1960.0).unwrap();
        assert!((h - (410.0 / 1959.9 - 400.0 / 1960.0)).abs() < 1e-15);
        // Symmetric in the sign of the charge.
        assert_eq!(
            charge_per_mass_half_width(25.0, 1.3),
            charge_per_mass_half_width(-25.0, 1.3)
        );
        assert!(charge_per_mass_half_width(1.0, 0.1).is_none());
    }
}
