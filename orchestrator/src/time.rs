//! Simulation time as an integer count of ticks (1 tick = 1 ns), so that
//! multirate steps meet exactly and time never drifts (architecture.md,
//! "Time and state"). Units see seconds, computed from ticks each time
//! (never accumulated in floating point).

/// Ticks per second: one tick is 1 ns.
pub const TICKS_PER_SECOND: u64 = 1_000_000_000;

/// Simulation time or a time span in ticks (1 ns).
pub type Ticks = u64;

/// Seconds of a tick count [s].
pub fn ticks_to_seconds(ticks: Ticks) -> f64 {
    // Split to keep the conversion exact for long runs: whole seconds are
    // exact in f64, the nanosecond part is a single rounding.
    let whole = (ticks / TICKS_PER_SECOND) as f64;
    let frac = (ticks % TICKS_PER_SECOND) as f64 / TICKS_PER_SECOND as f64;
    whole + frac
}

/// Converts a time in seconds to ticks. The value must be finite, >= 0, at most
/// ~584 years, and a whole number of nanoseconds (to 1e-3 tick, so that decimal
/// inputs such as 1e-3 s, which are not exact in binary, are accepted).
pub fn seconds_to_ticks(seconds: f64) -> Result<Ticks, String> {
    let shown = crate::number::num(seconds);
    if !seconds.is_finite() {
        return Err(format!("{shown} s is not a finite time"));
    }
    if seconds < 0.0 {
        return Err(format!("{shown} s is negative"));
    }
    let ticks = seconds * TICKS_PER_SECOND as f64;
    if ticks >= u64::MAX as f64 / 2.0 {
        return Err(format!("{shown} s is too long (at most ~292 years)"));
    }
    let rounded = ticks.round();
    if (ticks - rounded).abs() > 1e-3_f64.max(ticks * 1e-12) {
        return Err(format!(
            "{shown} s is not a whole number of nanoseconds (time is counted in 1 ns ticks)"
        ));
    }
    Ok(rounded as Ticks)
}

/// Greatest common divisor of two tick counts.
pub fn gcd(mut a: Ticks, mut b: Ticks) -> Ticks {
    while b != 0 {
        let r = a % b;
        a = b;
        b = r;
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimal_steps_convert_exactly() {
        assert_eq!(seconds_to_ticks(1e-3).unwrap(), 1_000_000);
        assert_eq!(seconds_to_ticks(0.1).unwrap(), 100_000_000);
        assert_eq!(seconds_to_ticks(420.0).unwrap(), 420 * TICKS_PER_SECOND);
        assert_eq!(seconds_to_ticks(2.5e-9).ok(), None);
        assert!(matches!(
            seconds_to_ticks(-1.0),
            Err(e) if e.to_string().contains("-1 s is negative")
        ));
        assert!(matches!(
            seconds_to_ticks(f64::NAN),
            Err(e) if e.to_string().contains("NaN s is not a finite time")
        ));
        assert!(matches!(
            seconds_to_ticks(1e300),
            Err(e) if e.to_string().contains("1e300 s is too long")
        ));
    }

    #[test]
    fn ticks_to_seconds_is_exact_for_whole_seconds_and_rounds_once() {
        assert_eq!(ticks_to_seconds(3 * TICKS_PER_SECOND), 3.0);
        assert_eq!(ticks_to_seconds(1_000_000), 1e-3);
        // One rounding only: the result is the f64 nearest to the decimal.
        let t = 123 * TICKS_PER_SECOND + 456_789;
        assert_eq!(ticks_to_seconds(t), 123.0 + 456_789e-9);
    }

    #[test]
    fn gcd_of_steps() {
        assert_eq!(gcd(1_000_000, 250_000), 250_000);
        assert_eq!(gcd(7, 0), 7);
    }
}
