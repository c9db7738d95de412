//! SI unit strings ("C/m3", "m2/s2", "V/m") as exponents of the SI base
//! units, for the `<UnitDefinitions>` of modelDescription.xml (FMI 3.0
//! section 2.4.3: `<BaseUnit kg= m= s= A= K= mol= cd= rad=>`).

use thiserror::Error;

/// Exponents of the SI base units (and rad, which FMI lists separately).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct BaseExponents {
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub a: i32,
    pub k: i32,
    pub mol: i32,
    pub cd: i32,
    pub rad: i32,
}

impl BaseExponents {
    const fn new(kg: i32, m: i32, s: i32, a: i32) -> Self {
        Self {
            kg,
            m,
            s,
            a,
            k: 0,
            mol: 0,
            cd: 0,
            rad: 0,
        }
    }

    fn add_scaled(&mut self, other: &Self, times: i32) {
        self.kg += other.kg * times;
        self.m += other.m * times;
        self.s += other.s * times;
        self.a += other.a * times;
        self.k += other.k * times;
        self.mol += other.mol * times;
        self.cd += other.cd * times;
        self.rad += other.rad * times;
    }
}

/// A unit string that is not understood.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("cannot parse SI unit '{unit}': {reason}")]
pub struct UnitParseError {
    pub unit: String,
    pub reason: String,
}

/// The base-unit exponents of one symbol (coherent SI units only: no
/// prefixes other than the `kg` base unit itself, so the factor is always 1).
fn symbol(sym: &str) -> Option<BaseExponents> {
    let mut e = match sym {
        "kg" => BaseExponents::new(1, 0, 0, 0),
        "m" => BaseExponents::new(0, 1, 0, 0),
        "s" => BaseExponents::new(0, 0, 1, 0),
        "A" => BaseExponents::new(0, 0, 0, 1),
        "Hz" => BaseExponents::new(0, 0, -1, 0),
        "N" => BaseExponents::new(1, 1, -2, 0),
        "Pa" => BaseExponents::new(1, -1, -2, 0),
        "J" => BaseExponents::new(1, 2, -2, 0),
        "W" => BaseExponents::new(1, 2, -3, 0),
        "C" => BaseExponents::new(0, 0, 1, 1),
        "V" => BaseExponents::new(1, 2, -3, -1),
        "F" => BaseExponents::new(-1, -2, 4, 2),
        "Ohm" => BaseExponents::new(1, 2, -3, -2),
        "S" => BaseExponents::new(-1, -2, 3, 2),
        "K" | "mol" | "cd" | "rad" => BaseExponents::default(),
        _ => return None,
    };
    match sym {
        "K" => e.k = 1,
        "mol" => e.mol = 1,
        "cd" => e.cd = 1,
        "rad" => e.rad = 1,
        _ => {}
    }
    Some(e)
}

/// Parses a product of factors like `kg.m2` or `m`, `s-1`, `1`.
fn product(text: &str, unit: &str) -> Result<BaseExponents, UnitParseError> {
    let err = |reason: String| UnitParseError {
        unit: unit.to_string(),
        reason,
    };
    let mut total = BaseExponents::default();
    if text == "1" {
        return Ok(total);
    }
    for factor in text.split('.') {
        let split = factor
            .find(|c: char| c.is_ascii_digit() || c == '-')
            .unwrap_or(factor.len());
        let (sym, exp) = factor.split_at(split);
        let exp: i32 = if exp.is_empty() {
            1
        } else {
            exp.parse()
                .map_err(|_| err(format!("bad exponent '{exp}' in '{factor}'")))?
        };
        let base = symbol(sym).ok_or_else(|| err(format!("unknown symbol '{sym}'")))?;
        total.add_scaled(&base, exp);
    }
    Ok(total)
}

/// Parses `numerator[/denominator]`, each a `.`-separated product of symbols
/// with optional integer exponents: "C/m3", "m2/s2", "kg/m.s", "1/s", "V".
pub fn parse_si_unit(unit: &str) -> Result<BaseExponents, UnitParseError> {
    let err = |reason: &str| UnitParseError {
        unit: unit.to_string(),
        reason: reason.to_string(),
    };
    if unit.is_empty() || unit.contains(char::is_whitespace) {
        return Err(err("empty or contains whitespace"));
    }
    let mut parts = unit.split('/');
    let num = parts.next().unwrap_or_default();
    let den = parts.next();
    if parts.next().is_some() {
        return Err(err("more than one '/'"));
    }
    let mut e = product(num, unit)?;
    if let Some(den) = den {
        e.add_scaled(&product(den, unit)?, -1);
    }
    Ok(e)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derived_units_reduce_to_their_base_exponents() {
        // V = kg m2 s-3 A-1, so V/m = kg m s-3 A-1; C/m3 = A s m-3.
        assert_eq!(
            parse_si_unit("V/m").unwrap(),
            BaseExponents::new(1, 1, -3, -1)
        );
        assert_eq!(
            parse_si_unit("C/m3").unwrap(),
            BaseExponents::new(0, -3, 1, 1)
        );
        assert_eq!(
            parse_si_unit("m2/s2").unwrap(),
            BaseExponents::new(0, 2, -2, 0)
        );
        assert_eq!(
            parse_si_unit("1/s").unwrap(),
            BaseExponents::new(0, 0, -1, 0)
        );
        // F/m (permittivity) = kg-1 m-3 s4 A2; N/m3 = kg m-2 s-2.
        assert_eq!(
            parse_si_unit("F/m").unwrap(),
            BaseExponents::new(-1, -3, 4, 2)
        );
        assert_eq!(
            parse_si_unit("N/m3").unwrap(),
            BaseExponents::new(1, -2, -2, 0)
        );
        assert_eq!(
            parse_si_unit("kg/m.s").unwrap(),
            BaseExponents::new(1, -1, -1, 0)
        );
    }

    #[test]
    fn consistency_of_derived_symbols() {
        // C/V must be F; V.A must be W; N.m must be J.
        assert_eq!(parse_si_unit("C/V").unwrap(), parse_si_unit("F").unwrap());
        assert_eq!(parse_si_unit("V.A").unwrap(), parse_si_unit("W").unwrap());
        assert_eq!(parse_si_unit("N.m").unwrap(), parse_si_unit("J").unwrap());
        assert_eq!(parse_si_unit("s-1").unwrap(), parse_si_unit("Hz").unwrap());
    }

    #[test]
    fn garbage_is_an_error() {
        for bad in ["", "m/s/s", "furlong", "m^2", "C / m3", "mx"] {
            assert!(
                matches!(parse_si_unit(bad), Err(e) if e.unit == bad),
                "{bad} accepted"
            );
        }
    }
}
