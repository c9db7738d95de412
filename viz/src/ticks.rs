//! Tick-label formatting shared by every plot.

/// Compact tick label for `v` on an axis spanning `span` (data units):
/// values below `1e-9 span` in magnitude print as `0` (rounding noise), small
/// and large magnitudes in scientific notation, others with a few decimals.
pub fn format_tick(v: f64, span: f64) -> String {
    let a = v.abs();
    if a == 0.0 || a < 1e-9 * span.abs() {
        "0".into()
    } else if !(1e-3..1e5).contains(&a) {
        let s = format!("{v:.2e}");
        // "1.00e3" -> "1e3"
        s.replace(".00e", "e")
    } else if a >= 100.0 {
        format!("{v:.0}")
    } else if a >= 1.0 {
        trim(format!("{v:.2}"))
    } else {
        trim(format!("{v:.4}"))
    }
}

fn trim(s: String) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels() {
        assert_eq!(format_tick(0.0, 1.0), "0");
        assert_eq!(format_tick(-1.11e-16, 1.2), "0");
        assert_eq!(format_tick(-1234.4, 1.0), "-1234");
        assert_eq!(format_tick(2.5, 1.0), "2.5");
        assert_eq!(format_tick(0.0200, 1.0), "0.02");
        assert_eq!(format_tick(100.0, 1.0), "100");
        assert_eq!(format_tick(1.5e6, 1.0), "1.50e6");
        assert_eq!(format_tick(1e-4, 1e-3), "1e-4");
    }
}
