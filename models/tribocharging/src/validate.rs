//! Parameter checks shared by the physics modules: every public function
//! validates its inputs with these and returns [`TribochargingError::InvalidParameter`]
//! instead of panicking or silently producing NaN.

use crate::error::{Result, TribochargingError};

/// `value` must be finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(TribochargingError::InvalidParameter {
            name,
            value,
            reason: "must be finite and > 0",
        })
    }
}

/// `value` must be finite and >= 0.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(TribochargingError::InvalidParameter {
            name,
            value,
            reason: "must be finite and >= 0",
        })
    }
}

/// `value` must be finite (any sign).
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(TribochargingError::InvalidParameter {
            name,
            value,
            reason: "must be finite",
        })
    }
}

/// `value` must be finite and non-zero.
pub(crate) fn nonzero(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value != 0.0 {
        Ok(value)
    } else {
        Err(TribochargingError::InvalidParameter {
            name,
            value,
            reason: "must be finite and non-zero",
        })
    }
}

/// `value` must lie in the half-open interval `[lo, hi)`.
pub(crate) fn in_range(
    name: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    reason: &'static str,
) -> Result<f64> {
    if value.is_finite() && value >= lo && value < hi {
        Ok(value)
    } else {
        Err(TribochargingError::InvalidParameter {
            name,
            value,
            reason,
        })
    }
}

/// `value` must be a Poisson ratio, in `(-1, 0.5]`.
pub(crate) fn poisson_ratio(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value > -1.0 && value <= 0.5 {
        Ok(value)
    } else {
        Err(TribochargingError::InvalidParameter {
            name,
            value,
            reason: "a Poisson ratio must lie in (-1, 0.5]",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checks_reject_what_they_should() {
        assert!(positive("d", 1.0).is_ok());
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                positive("d", bad),
                Err(e) if e.to_string().contains("invalid parameter `d`")
            ));
        }
        assert!(non_negative("x", 0.0).is_ok());
        assert!(matches!(
            non_negative("x", -1e-300),
            Err(e) if e.to_string().contains("invalid parameter `x`")
        ));
        assert!(finite("x", -3.0).is_ok());
        assert!(matches!(
            finite("x", f64::NEG_INFINITY),
            Err(e) if e.to_string().contains("invalid parameter `x`")
        ));
        assert!(matches!(
            nonzero("q", 0.0),
            Err(e) if e.to_string().contains("invalid parameter `q`")
        ));
        assert!(nonzero("q", -2.0).is_ok());
        assert!(matches!(
            in_range("a", 0.64, 0.0, 0.64, "r"),
            Err(e) if e.to_string().contains("invalid parameter `a`")
        ));
        assert!(in_range("a", 0.0, 0.0, 0.64, "r").is_ok());
        assert!(poisson_ratio("nu", 0.5).is_ok());
        assert!(matches!(
            poisson_ratio("nu", -1.0),
            Err(e) if e.to_string().contains("invalid parameter `nu`")
        ));
        let e = positive("particle_diameter", -2.0).unwrap_err().to_string();
        assert!(e.contains("particle_diameter") && e.contains("-2"), "{e}");
    }
}
