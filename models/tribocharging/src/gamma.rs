//! The Gamma function, needed by the wall-flux coefficients (physics.md 3.3)
//! and the Montilla dispersion constants (physics.md 3.4).
//!
//! Implemented here with the Lanczos approximation (g = 7, 9 coefficients, the
//! widely published set of Godfrey/Numerical Recipes), which is accurate to a
//! few units in 1e-15 relative for real arguments, plus the reflection formula
//! below 1/2. A dependency (e.g. `libm::tgamma`) would do as well; we keep this
//! ~30-line routine in-crate because it is tested here against independent
//! reference values and the recurrence, and the crate needs Gamma only at a
//! handful of fixed positive arguments.

use crate::error::{Result, TribochargingError};
use std::f64::consts::PI;

const LANCZOS_G: f64 = 7.0;
const LANCZOS_COEFFICIENTS: [f64; 9] = [
    0.999_999_999_999_809_9,
    676.520_368_121_885_1,
    -1_259.139_216_722_402_8,
    771.323_428_777_653_1,
    -176.615_029_162_140_6,
    12.507_343_278_686_905,
    -0.138_571_095_265_720_12,
    9.984_369_578_019_572e-6,
    1.505_632_735_149_311_6e-7,
];

/// Gamma(x) for real `x`; NaN at the poles x = 0, -1, -2, ... and for NaN input
/// (like C's `tgamma`). Use [`try_gamma`] to get an error instead.
pub fn gamma(x: f64) -> f64 {
    if x.is_nan() || (x <= 0.0 && x == x.floor()) {
        return f64::NAN;
    }
    if x < 0.5 {
        // Reflection: Gamma(x) Gamma(1 - x) = pi / sin(pi x).
        return PI / ((PI * x).sin() * gamma(1.0 - x));
    }
    if x > 171.7 {
        return f64::INFINITY;
    }
    let z = x - 1.0;
    let mut series = LANCZOS_COEFFICIENTS[0];
    for (j, c) in LANCZOS_COEFFICIENTS.iter().enumerate().skip(1) {
        series += c / (z + j as f64);
    }
    let t = z + LANCZOS_G + 0.5;
    // t^(z + 1/2) e^-t computed as a square to avoid overflow for large z.
    let half = t.powf(0.5 * (z + 0.5));
    (2.0 * PI).sqrt() * half * (half * (-t).exp()) * series
}

/// Gamma(x), or an error at a pole / for non-finite input.
pub fn try_gamma(x: f64) -> Result<f64> {
    let g = gamma(x);
    if g.is_finite() {
        Ok(g)
    } else {
        Err(TribochargingError::InvalidParameter {
            name: "gamma_argument",
            value: x,
            reason: "Gamma is undefined (pole or overflow) at this argument",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    #[test]
    fn known_values() {
        // Exact values.
        assert!(rel(gamma(0.5), PI.sqrt()) < 1e-14);
        assert!(rel(gamma(1.5), 0.5 * PI.sqrt()) < 1e-14);
        assert!(rel(gamma(5.0), 24.0) < 1e-14);
        assert!(rel(gamma(1.0), 1.0) < 1e-14);
        assert!(rel(gamma(11.0), 3_628_800.0) < 1e-13);
        // Reference values from CPython's math.gamma (an independent implementation).
        for (x, g) in [
            (0.4, 2.218_159_543_757_687_8),
            (1.4, 0.887_263_817_503_075_5),
            (2.4, 1.242_169_344_504_305_2),
            (2.9, 1.827_355_080_624_035_3),
            (0.1, 9.513_507_698_668_732),
            (7.3, 1_271.423_633_663_908_5),
        ] {
            assert!(rel(gamma(x), g) < 1e-13, "Gamma({x}) = {} vs {g}", gamma(x));
        }
        // Reflection branch: Gamma(-1/2) = -2 sqrt(pi).
        assert!(rel(gamma(-0.5), -2.0 * PI.sqrt()) < 1e-14);
    }

    #[test]
    fn recurrence_holds_across_the_range() {
        let mut x = 0.05;
        while x < 30.0 {
            assert!(rel(gamma(x + 1.0), x * gamma(x)) < 1e-13, "x = {x}");
            x += 0.173;
        }
    }

    #[test]
    fn poles_are_errors() {
        assert!(gamma(0.0).is_nan());
        assert!(gamma(-3.0).is_nan());
        assert!(matches!(
            try_gamma(-2.0),
            Err(e) if e.to_string().contains("invalid parameter `gamma_argument`")
        ));
        assert!(matches!(
            try_gamma(f64::NAN),
            Err(e) if e.to_string().contains("invalid parameter `gamma_argument`")
        ));
        assert!(try_gamma(2.0).is_ok());
    }
}
