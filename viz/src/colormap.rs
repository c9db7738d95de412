//! Colour maps: viridis (sequential, perceptually uniform) and cool-warm
//! (diverging, for signed data centred on 0).

use plotters::style::RGBColor;

/// Which colour map a heat map uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Colormap {
    /// Diverging (symmetric about 0) when the data have both signs, viridis otherwise.
    #[default]
    Auto,
    /// Sequential viridis over `[min, max]`.
    Viridis,
    /// Diverging cool-warm over `[-m, m]`, `m = max |value|`; 0 is the neutral grey.
    CoolWarm,
}

/// viridis (matplotlib, van der Walt & Smith) sampled at 11 equidistant points.
const VIRIDIS: [(u8, u8, u8); 11] = [
    (0x44, 0x01, 0x54),
    (0x48, 0x24, 0x75),
    (0x41, 0x44, 0x87),
    (0x35, 0x5f, 0x8d),
    (0x2a, 0x78, 0x8e),
    (0x21, 0x90, 0x8c),
    (0x22, 0xa8, 0x84),
    (0x44, 0xbf, 0x70),
    (0x7a, 0xd1, 0x51),
    (0xbd, 0xdf, 0x26),
    (0xfd, 0xe7, 0x25),
];

/// Moreland's smooth cool-warm diverging map sampled at 9 equidistant points.
const COOL_WARM: [(u8, u8, u8); 9] = [
    (59, 76, 192),
    (98, 130, 234),
    (141, 176, 254),
    (184, 208, 249),
    (221, 221, 221),
    (245, 196, 173),
    (244, 154, 123),
    (222, 96, 77),
    (180, 4, 38),
];

fn sample(table: &[(u8, u8, u8)], t: f64) -> RGBColor {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = t * (table.len() - 1) as f64;
    let j = (s.floor() as usize).min(table.len() - 2);
    let f = s - j as f64;
    let lerp = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (table[j], table[j + 1]);
    RGBColor(lerp(a.0, b.0), lerp(a.1, b.1), lerp(a.2, b.2))
}

/// A colour map resolved against the data range: maps a value to a colour.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColorScale {
    /// Value at the bottom of the colour bar.
    pub min: f64,
    /// Value at the top of the colour bar.
    pub max: f64,
    diverging: bool,
}

impl ColorScale {
    /// Resolves `map` for data spanning `[lo, hi]` (finite, `lo <= hi`). A
    /// constant field gets a small symmetric range around its value.
    pub fn new(map: Colormap, lo: f64, hi: f64) -> Self {
        let diverging = match map {
            Colormap::Auto => lo < 0.0 && hi > 0.0,
            Colormap::Viridis => false,
            Colormap::CoolWarm => true,
        };
        let (mut min, mut max) = if diverging {
            let m = lo.abs().max(hi.abs());
            (-m, m)
        } else {
            (lo, hi)
        };
        if max - min <= f64::EPSILON * min.abs().max(max.abs()) || max <= min {
            let pad = if min.abs() > 0.0 {
                0.5 * min.abs()
            } else {
                1.0
            };
            min -= pad;
            max += pad;
        }
        Self {
            min,
            max,
            diverging,
        }
    }

    /// True for the diverging (signed) map.
    pub fn is_diverging(&self) -> bool {
        self.diverging
    }

    /// The colour of `value` (clamped to the range).
    pub fn color(&self, value: f64) -> RGBColor {
        let t = (value - self.min) / (self.max - self.min);
        if self.diverging {
            sample(&COOL_WARM, t)
        } else {
            sample(&VIRIDIS, t)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn endpoints_and_interpolation() {
        let s = ColorScale::new(Colormap::Viridis, 0.0, 10.0);
        assert_eq!(s.color(0.0), RGBColor(0x44, 0x01, 0x54));
        assert_eq!(s.color(10.0), RGBColor(0xfd, 0xe7, 0x25));
        assert_eq!(s.color(-5.0), s.color(0.0));
        // Halfway between samples 0 and 1 (t = 0.05).
        assert_eq!(s.color(0.5), RGBColor(0x46, 0x13, 0x65));
        // Viridis lightness grows monotonically (perceptual ordering).
        let lum = |c: RGBColor| 0.2126 * c.0 as f64 + 0.7152 * c.1 as f64 + 0.0722 * c.2 as f64;
        for j in 0..100 {
            assert!(lum(s.color(j as f64 / 10.0)) <= lum(s.color((j + 1) as f64 / 10.0)));
        }
    }

    #[test]
    fn auto_is_diverging_and_symmetric_for_signed_data() {
        let s = ColorScale::new(Colormap::Auto, -1.0, 3.0);
        assert!(s.is_diverging());
        assert_eq!((s.min, s.max), (-3.0, 3.0));
        assert_eq!(s.color(0.0), RGBColor(221, 221, 221));
        let p = ColorScale::new(Colormap::Auto, 1.0, 3.0);
        assert!(!p.is_diverging());
        let c = ColorScale::new(Colormap::Auto, 2.0, 2.0);
        assert!(c.max > c.min);
    }
}
