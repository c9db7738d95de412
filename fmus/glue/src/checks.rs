//! The checks every FMU shell makes on what it is given, each with the
//! message that names the variable: finite and positive values, parameters
//! fixed after initialization, the range of a structural size.

use crate::error::UnitError;
use std::ops::RangeInclusive;

/// `name` refused for `reason`.
pub fn invalid(name: &str, reason: impl Into<String>) -> UnitError {
    UnitError::InvalidValue {
        name: name.into(),
        reason: reason.into(),
    }
}

/// `x` if it is finite.
pub fn finite(name: &str, x: f64) -> Result<f64, UnitError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(invalid(name, format!("{x} must be finite")))
    }
}

/// `x` if it is finite and > 0.
pub fn positive(name: &str, x: f64) -> Result<f64, UnitError> {
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(invalid(name, format!("{x} must be finite and > 0")))
    }
}

/// Refuses a parameter once the unit is initialized (its model built).
pub fn not_initialized(initialized: bool) -> Result<(), UnitError> {
    if initialized {
        Err(UnitError::NotAllowed(
            "parameter after initialization".into(),
        ))
    } else {
        Ok(())
    }
}

/// The preamble of a structural setter: refused once initialization has
/// begun, and `value` must lie in `range`.
pub fn size(
    initialized: bool,
    name: &str,
    value: u64,
    range: RangeInclusive<u64>,
) -> Result<u64, UnitError> {
    if initialized {
        return Err(UnitError::NotAllowed(
            "structural parameters after initialization".into(),
        ));
    }
    if !range.contains(&value) {
        return Err(invalid(
            name,
            format!("{value} must be in {}..={}", range.start(), range.end()),
        ));
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_check_names_the_variable_and_the_rule() {
        assert_eq!(finite("x", 1.5), Ok(1.5));
        assert_eq!(
            finite("x", f64::NAN).unwrap_err().to_string(),
            invalid("x", "NaN must be finite").to_string()
        );
        assert_eq!(positive("lx", 0.1), Ok(0.1));
        for bad in [0.0, -1.0, f64::INFINITY] {
            let e = positive("lx", bad).unwrap_err();
            assert_eq!(e, invalid("lx", format!("{bad} must be finite and > 0")));
        }
        assert_eq!(not_initialized(false), Ok(()));
        assert!(matches!(
            not_initialized(true),
            Err(UnitError::NotAllowed(m)) if m == "parameter after initialization"
        ));
        assert_eq!(size(false, "nz", 2, 2..=8), Ok(2));
        assert_eq!(
            size(false, "nz", 1, 2..=8).unwrap_err(),
            invalid("nz", "1 must be in 2..=8")
        );
        assert!(matches!(
            size(true, "nz", 4, 2..=8),
            Err(UnitError::NotAllowed(m)) if m.contains("structural")
        ));
    }
}
