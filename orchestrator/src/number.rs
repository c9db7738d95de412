//! Numbers in messages: `{}` on an `f64` writes every digit of its integer
//! part (1e300 becomes a 301-character number). [`Num`] writes the shortest
//! text that reads back to the same value, in plain notation for magnitudes
//! from 1e-4 to below 1e15 and in exponent notation (`1e300`, `2.5e-10`)
//! outside; every message that shows a user's number uses it.

use std::fmt;

/// An `f64` shown compactly and exactly (see the module).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        let a = x.abs();
        if !x.is_finite() || a == 0.0 || (1e-4..1e15).contains(&a) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

/// Shorthand for [`Num`].
pub fn num(x: f64) -> Num {
    Num(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compact_and_exact() {
        for (x, s) in [
            (1e300, "1e300"),
            (-1e300, "-1e300"),
            (1e-300, "1e-300"),
            (2.5e-10, "2.5e-10"),
            (1e15, "1e15"),
            (123456789012345.0, "123456789012345"),
            (0.001, "0.001"),
            (1200.0, "1200"),
            (0.0, "0"),
            (f64::INFINITY, "inf"),
            (f64::NAN, "NaN"),
            (f64::MAX, "1.7976931348623157e308"),
        ] {
            assert_eq!(num(x).to_string(), s);
            if x.is_finite() {
                assert_eq!(s.parse::<f64>().unwrap(), x, "{s} reads back");
            }
        }
    }
}
