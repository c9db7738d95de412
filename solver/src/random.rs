//! One small seeded random stream for the whole house (no dependency):
//! SplitMix64 (Steele, Lea & Flood 2014). Bubbling triggers and synthetic
//! test fields use it, so a seed names the same numbers everywhere.

/// The SplitMix64 generator; `SplitMix64::new(seed)` starts the stream.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A stream from `seed`.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1) (53 random bits).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [-1, 1).
    pub fn symmetric(&mut self) -> f64 {
        self.uniform() * 2.0 - 1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_values_and_range() {
        // First output of SplitMix64 from seed 0 (the published reference stream).
        assert_eq!(SplitMix64::new(0).next_u64(), 0xE220_A839_7B1D_CDAF);
        let mut r = SplitMix64::new(7);
        let (mut lo, mut hi, mut sum) = (f64::MAX, f64::MIN, 0.0);
        for _ in 0..10_000 {
            let v = r.symmetric();
            lo = lo.min(v);
            hi = hi.max(v);
            sum += v;
        }
        assert!(lo >= -1.0 && hi < 1.0 && (sum / 10_000.0).abs() < 0.03);
    }
}
