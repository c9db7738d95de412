//! The natural logarithm and the exponential over slices, in a form the
//! compiler vectorises (the closures' powers x^c = exp(c ln x) in hot loops:
//! the radial distribution g0, the Wen-Yu voidage a_g^-1.7 and Re^0.687).
//!
//! `f64::ln` / `f64::exp` call the C library once per value, one value at a
//! time (5-10 ns each here). [`ln_in_place`] and [`exp_in_place`] evaluate
//! the same functions with fdlibm's algorithms (the reference
//! implementations behind most C libraries, error below 1 ulp) written
//! without branches, so that a loop over a row computes two (SSE2) or four
//! (AVX2, chosen at run time) values at once. Arguments outside the range
//! the branch-free form covers (zero, negative, subnormal, infinite or NaN
//! arguments of `ln`; |x| > 708 for `exp`) are passed to the C library in a
//! second pass, so every value is defined as the standard functions define
//! it. The AVX2 and SSE2 paths perform the same IEEE operations in the same
//! order (no fused multiply-adds), so results do not depend on the machine.
//!
//! Tests compare both functions with the C library's to 1 ulp (each is
//! within 1 ulp of the exact value) over their whole ranges.

// The constants are fdlibm's, given by their bits as fdlibm gives them
// (its decimal forms carry more digits than a double holds).

/// ln 2, split so that k ln2_hi is exact for |k| < 2^21 (6.93147180369e-1;
/// fdlibm e_log.c, e_exp.c).
const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
/// ln 2 - LN2_HI (1.90821492927e-10).
const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);

/// fdlibm's minimax coefficients Lg1..Lg7 of R(z) = (2 atanh(s) - 2 s) / s,
/// z = s^2, |s| <= 0.1716 (error below 2^-58.45; 6.667e-1 .. 1.480e-1).
const LG: [f64; 7] = [
    f64::from_bits(0x3fe5_5555_5555_5593),
    f64::from_bits(0x3fd9_9999_9997_fa04),
    f64::from_bits(0x3fd2_4924_9422_9359),
    f64::from_bits(0x3fcc_71c5_1d8e_78af),
    f64::from_bits(0x3fc7_4664_96cb_03de),
    f64::from_bits(0x3fc3_9a09_d078_c69f),
    f64::from_bits(0x3fc2_f112_df3e_5244),
];

/// 1 / ln 2 (1.44269504089).
const INV_LN2: f64 = f64::from_bits(0x3ff7_1547_652b_82fe);

/// fdlibm's minimax coefficients P1..P5 of the exponential's remez form on
/// |r| <= ln2 / 2 (e_exp.c, error below 2^-59; 1.667e-1 .. 4.138e-8).
const P: [f64; 5] = [
    f64::from_bits(0x3fc5_5555_5555_553e),
    f64::from_bits(0xbf66_c16c_16be_bd93),
    f64::from_bits(0x3f11_566a_af25_de2c),
    f64::from_bits(0xbebb_bd41_c5d2_6bf1),
    f64::from_bits(0x3e66_3769_72be_a4d0),
];

/// 1.5 * 2^52: adding it rounds a double of magnitude below 2^51 to an
/// integer, which then sits in the low bits of the sum's mantissa.
const ROUND_SHIFT: f64 = 6_755_399_441_055_744.0;

/// The arguments the branch-free exponential takes: 2^k with k from -1021
/// to 1023 stays a normal number (beyond it: the C library).
const EXP_RANGE: f64 = 708.0;

/// ln x for a positive, normal, finite `x` (fdlibm e_log.c without its
/// branches): x = 2^k (1 + f) with 1 + f in [sqrt(2)/2, sqrt(2)),
/// ln(1 + f) = f - (f^2/2 - s (f^2/2 + R(s^2))), s = f / (2 + f).
#[inline(always)]
fn ln_normal(x: f64) -> f64 {
    const MANTISSA: u64 = 0x000f_ffff_ffff_ffff;
    const ONE: u64 = 0x3ff0_0000_0000_0000;
    const HIDDEN: u64 = 0x0010_0000_0000_0000;
    let bits = x.to_bits();
    let mantissa = bits & MANTISSA;
    // HIDDEN when the mantissa is at least sqrt(2) - 1: then 1 + f is taken
    // in [sqrt(2)/2, 1) and the exponent is one more.
    let up = (mantissa + 0x0009_5f64_0000_0000) & HIDDEN;
    let f = f64::from_bits(mantissa | (up ^ ONE)) - 1.0;
    // k + 1023 as a double without an integer conversion: 2^52 + n - 2^52.
    let biased = (bits >> 52) + (up >> 52);
    let k = f64::from_bits(0x4330_0000_0000_0000 | biased) - (4_503_599_627_370_496.0 + 1023.0);
    let s = f / (2.0 + f);
    let z = s * s;
    let w = z * z;
    let t1 = w * (LG[1] + w * (LG[3] + w * LG[5]));
    let t2 = z * (LG[0] + w * (LG[2] + w * (LG[4] + w * LG[6])));
    let r = t2 + t1;
    let hfsq = 0.5 * f * f;
    k * LN2_HI - ((hfsq - (s * (hfsq + r) + k * LN2_LO)) - f)
}

/// e^x for |x| <= [`EXP_RANGE`] (fdlibm e_exp.c without its branches):
/// x = k ln2 + r, |r| <= ln2/2, e^r = 1 - ((lo - r c / (2 - c)) - hi).
#[inline(always)]
fn exp_in_range(x: f64) -> f64 {
    let shifted = x * INV_LN2 + ROUND_SHIFT;
    let k = shifted - ROUND_SHIFT;
    let hi = x - k * LN2_HI;
    let lo = k * LN2_LO;
    let r = hi - lo;
    let t = r * r;
    let c = r - t * (P[0] + t * (P[1] + t * (P[2] + t * (P[3] + t * P[4]))));
    let y = 1.0 - ((lo - (r * c) / (2.0 - c)) - hi);
    // 2^k from k's bits in the shifted sum: its mantissa holds 2^51 + k.
    let k_bits = shifted
        .to_bits()
        .wrapping_sub(ROUND_SHIFT.to_bits())
        .wrapping_add(1023);
    y * f64::from_bits(k_bits << 52)
}

/// Whether `ln_normal` covers `x` (positive, normal, finite).
#[inline(always)]
fn ln_covers(x: f64) -> bool {
    (f64::MIN_POSITIVE..=f64::MAX).contains(&x)
}

/// Whether `exp_in_range` covers `x`.
#[inline(always)]
fn exp_covers(x: f64) -> bool {
    x.abs() <= EXP_RANGE
}

/// ln x, as [`ln_in_place`] computes it (to the bit), for one value.
#[inline]
pub fn ln(x: f64) -> f64 {
    if ln_covers(x) {
        ln_normal(x)
    } else {
        x.ln()
    }
}

/// e^x, as [`exp_in_place`] computes it (to the bit), for one value.
#[inline]
pub fn exp(x: f64) -> f64 {
    if exp_covers(x) {
        exp_in_range(x)
    } else {
        x.exp()
    }
}

/// Replaces every value of `v` by its natural logarithm, as `f64::ln` does
/// (within 1 ulp; ln 0 = -inf, ln of a negative number NaN).
pub fn ln_in_place(v: &mut [f64]) {
    map_branch_free(v, ln_normal, ln_covers, f64::ln);
}

/// Replaces every value of `v` by its exponential, as `f64::exp` does
/// (within 1 ulp; e^-inf = 0, overflow to +inf).
pub fn exp_in_place(v: &mut [f64]) {
    map_branch_free(v, exp_in_range, exp_covers, f64::exp);
}

/// `v[i] = fast(v[i])` for all i in a vectorisable loop (AVX2 when the CPU
/// has it), then `v[i] = exact(x)` where `covers(x)` is false.
#[inline(always)]
fn map_branch_free(
    v: &mut [f64],
    fast: impl Fn(f64) -> f64 + Copy,
    covers: impl Fn(f64) -> bool + Copy,
    exact: impl Fn(f64) -> f64,
) {
    // The arguments, kept before the pass overwrites them, and whether any
    // lies outside the branch-free range (a row at a time: callers pass
    // short slices).
    const CHUNK: usize = 64;
    let mut kept = [0.0; CHUNK];
    for chunk in v.chunks_mut(CHUNK) {
        let kept = &mut kept[..chunk.len()];
        let mut any_outside = false;
        for (k, &x) in kept.iter_mut().zip(chunk.iter()) {
            *k = x;
            any_outside |= !covers(x);
        }
        map_vectorised(chunk, fast);
        if any_outside {
            for (y, &x) in chunk.iter_mut().zip(kept.iter()) {
                if !covers(x) {
                    *y = exact(x);
                }
            }
        }
    }
}

/// `v[i] = f(v[i])`, compiled for AVX2 where the CPU has it.
#[inline(always)]
fn map_vectorised(v: &mut [f64], f: impl Fn(f64) -> f64 + Copy) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2 (checked just above).
        unsafe { map_avx2(v, f) };
        return;
    }
    map_plain(v, f);
}

#[inline(always)]
fn map_plain(v: &mut [f64], f: impl Fn(f64) -> f64) {
    for x in v.iter_mut() {
        *x = f(*x);
    }
}

/// [`map_plain`] compiled with AVX2 (no FMA: the same roundings as SSE2).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn map_avx2(v: &mut [f64], f: impl Fn(f64) -> f64) {
    map_plain(v, f);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::SplitMix64;

    /// Distance in units in the last place between two finite doubles of
    /// the same sign.
    fn ulps(a: f64, b: f64) -> u64 {
        if a == b {
            return 0;
        }
        assert!(a.signum() == b.signum(), "{a:e} and {b:e} differ in sign");
        a.to_bits().abs_diff(b.to_bits())
    }

    fn log_uniform(rng: &mut SplitMix64, lo: f64, hi: f64) -> f64 {
        (lo.ln() + (hi.ln() - lo.ln()) * rng.uniform()).exp()
    }

    #[test]
    fn ln_is_the_c_library_ln_to_one_ulp_over_the_normal_range() {
        let mut rng = SplitMix64::new(7);
        let mut x: Vec<f64> = (0..200_000)
            .map(|_| log_uniform(&mut rng, f64::MIN_POSITIVE, f64::MAX))
            .collect();
        // Around 1, where ln x ~ x - 1 is small, and the branch points of
        // the reduction (sqrt(2)/2, sqrt(2)) and exact powers of two.
        x.extend((0..100_000).map(|_| 1.0 + (rng.uniform() - 0.5) * 1e-3));
        x.extend((0..100_000).map(|_| 0.5 + 1.5 * rng.uniform()));
        x.extend((-1022..1024).map(|e| 2f64.powi(e)));
        for b in [0.5f64.sqrt(), 2f64.sqrt()] {
            let bits = b.to_bits();
            x.extend((0..200).map(|d| f64::from_bits(bits - 100 + d)));
        }
        let mut y = x.clone();
        ln_in_place(&mut y);
        let worst = x.iter().zip(&y).map(|(x, y)| ulps(*y, x.ln())).max();
        assert!(worst <= Some(1), "worst {worst:?} ulp");
        let mut one = [1.0];
        ln_in_place(&mut one);
        assert_eq!(one[0], 0.0);
    }

    #[test]
    fn exp_is_the_c_library_exp_to_one_ulp_over_its_range() {
        let mut rng = SplitMix64::new(11);
        let mut x: Vec<f64> = (0..200_000)
            .map(|_| (rng.uniform() - 0.5) * 2.0 * 709.0)
            .collect();
        x.extend((0..100_000).map(|_| (rng.uniform() - 0.5) * 4.0));
        x.extend((0..100_000).map(|_| (rng.uniform() - 0.5) * 1e-6));
        // Where the rounding of x / ln 2 switches k.
        x.extend((-100..100).map(|k| (k as f64 + 0.5) * std::f64::consts::LN_2));
        let mut y = x.clone();
        exp_in_place(&mut y);
        let worst = x.iter().zip(&y).map(|(x, y)| ulps(*y, x.exp())).max();
        assert!(worst <= Some(1), "worst {worst:?} ulp");
        let mut zero = [0.0];
        exp_in_place(&mut zero);
        assert_eq!(zero[0], 1.0);
    }

    #[test]
    fn special_arguments_give_what_the_standard_functions_give() {
        let x = [
            0.0,
            -0.0,
            -1.0,
            5e-324,
            1e-310,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::MAX,
            708.5,
            -708.5,
            709.7,
            710.0,
            -745.0,
            -746.0,
            -1e300,
            1e300,
        ];
        let same = |a: f64, b: f64| (a.is_nan() && b.is_nan()) || a == b;
        // More than one chunk, the specials scattered through a row.
        let mut args: Vec<f64> = (0..150).map(|i| 0.37 + i as f64).collect();
        for (j, &s) in x.iter().enumerate() {
            args[j * 8 + 3] = s;
        }
        let mut ln = args.clone();
        ln_in_place(&mut ln);
        let mut exp = args.clone();
        exp_in_place(&mut exp);
        for (i, &a) in args.iter().enumerate() {
            assert!(ulps_or_same(ln[i], a.ln(), same), "ln({a:e}) = {:e}", ln[i]);
            assert!(
                ulps_or_same(exp[i], a.exp(), same),
                "exp({a:e}) = {:e}",
                exp[i]
            );
        }
    }

    fn ulps_or_same(a: f64, b: f64, same: impl Fn(f64, f64) -> bool) -> bool {
        same(a, b) || (a.is_finite() && b.is_finite() && ulps(a, b) <= 1)
    }

    #[test]
    fn one_value_is_what_a_slice_of_it_gives() {
        let mut rng = SplitMix64::new(5);
        let mut x: Vec<f64> = (0..1000).map(|_| (rng.uniform() - 0.5) * 1500.0).collect();
        x.extend([
            0.0,
            -1.0,
            1e-310,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ]);
        let mut l = x.clone();
        ln_in_place(&mut l);
        let mut e = x.clone();
        exp_in_place(&mut e);
        for (i, &v) in x.iter().enumerate() {
            assert_eq!(ln(v).to_bits(), l[i].to_bits(), "ln({v:e})");
            assert_eq!(exp(v).to_bits(), e[i].to_bits(), "exp({v:e})");
        }
    }

    #[test]
    fn the_avx2_and_plain_paths_round_alike() {
        let mut rng = SplitMix64::new(3);
        let x: Vec<f64> = (0..10_000)
            .map(|_| (rng.uniform() - 0.5) * 1400.0)
            .collect();
        let pos: Vec<f64> = x.iter().map(|v| v.abs().exp().min(f64::MAX)).collect();
        for (args, f) in [(&x, exp_in_range as fn(f64) -> f64), (&pos, ln_normal)] {
            let mut plain = args.clone();
            map_plain(&mut plain, f);
            let mut dispatched = args.clone();
            map_vectorised(&mut dispatched, f);
            assert!(plain
                .iter()
                .zip(&dispatched)
                .all(|(a, b)| a.to_bits() == b.to_bits()));
        }
    }
}
