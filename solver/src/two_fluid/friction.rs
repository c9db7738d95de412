//! Frictional (plastic) solids stress near packing, so that a_s never reaches
//! a_max (issue: "a frictional / plastic solids stress near packing").
//!
//! The frictional pressure acts on the total solids fraction a_t = sum_s a_s
//! and is shared among the solid phases in proportion to a_s / a_t. Its
//! derivative dP_f/da_t enters the implicit volume-fraction correction
//! ([`super::volume_fraction`]), never explicitly, so its stiffness does not
//! limit the time step.

/// The frictional pressure law and its onset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FrictionModel {
    /// No frictional stress: only the kinetic pressure resists compaction (it
    /// vanishes with Theta, so a settled bed can overpack: use for tests only).
    None,
    /// Johnson & Jackson (1987): P_f = Fr (a - a_min)^r / (a_max - a)^s for
    /// a > a_min, rising without bound towards a_max; within
    /// [`PACKING_GAP`] of a_max it is continued linearly (C1), so that an
    /// outer-iteration iterate that overshoots a_max still sees a finite,
    /// steeply rising pressure that pushes it back.
    JohnsonJackson {
        /// Fr [Pa] (default 0.05).
        fr: f64,
        /// Exponent r (default 2).
        r: f64,
        /// Exponent s (default 5).
        s: f64,
        /// Onset a_min [-] (default 0.5).
        alpha_min: f64,
    },
    /// MFiX-style plastic pressure P* = A (a - a_onset)^n for a > a_onset
    /// (MFiX: A = 1e25 dyn/cm^2 = 1e24 Pa, n = 10), with a cap at a_max by the
    /// kinetic g0.
    PlasticPower {
        /// A [Pa] (default 1e24).
        coefficient: f64,
        /// n (default 10).
        exponent: f64,
        /// Onset a_onset [-] (default 0.6).
        alpha_onset: f64,
    },
}

impl Default for FrictionModel {
    fn default() -> Self {
        Self::JohnsonJackson {
            fr: 0.05,
            r: 2.0,
            s: 5.0,
            alpha_min: 0.5,
        }
    }
}

/// Frictional viscosity settings (Schaeffer 1987): mu_f = P_f sin(phi) / (2 sqrt(I_2D)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionalViscosity {
    /// Internal friction angle phi [degrees] (default 28.5, glass beads).
    pub angle_deg: f64,
    /// Upper bound on mu_f [Pa s] (default 10; MFiX caps at 1000 poise = 100 Pa s).
    pub max_viscosity: f64,
}

impl Default for FrictionalViscosity {
    fn default() -> Self {
        Self {
            angle_deg: 28.5,
            max_viscosity: 10.0,
        }
    }
}

/// Distance below a_max [-] from which the closures are continued instead of
/// diverging: the Johnson-Jackson pressure linearly (C1), and the radial
/// distribution function held at its value at a_max - PACKING_GAP
/// ([`super::closures`]). Only outer-iteration iterates reach this range:
/// with the defaults P_f there is already ~2.5e8 Pa (10^5 times scene A's
/// bed weight per area), and an accepted state must keep a_s < a_max
/// anyway (the step's bound check). Without it an iterate at or above a_max
/// made g0 infinite and the step was rejected on a NaN.
pub const PACKING_GAP: f64 = 5e-3;

/// x^n, by repeated multiplication when n is a small whole number (the
/// defaults r = 2, s = 5, n = 10: cheaper than `powf` in the closure loop).
#[inline]
fn power(x: f64, n: f64) -> f64 {
    if n.fract() == 0.0 && (0.0..=16.0).contains(&n) {
        powi_by_squaring(x, n as u32)
    } else {
        x.powf(n)
    }
}

/// x^n by binary exponentiation, the multiplications in the order of the
/// runtime library's `__powidf2` (libgcc and compiler-rt alike: y starts at
/// x or 1, x is squared and multiplied into y per set bit of n, from the
/// lowest), so the same bits as `f64::powi` with an exponent not known when
/// compiled, which calls that function; inlined, it costs no call.
#[inline(always)]
fn powi_by_squaring(mut x: f64, mut n: u32) -> f64 {
    let mut y = if n % 2 == 1 { x } else { 1.0 };
    n >>= 1;
    while n > 0 {
        x *= x;
        if n % 2 == 1 {
            y *= x;
        }
        n >>= 1;
    }
    y
}

impl FrictionModel {
    /// (P_f [Pa], dP_f/da_t [Pa]) at total solids fraction `alpha_t`.
    #[inline(always)]
    pub fn pressure(&self, alpha_t: f64, alpha_max: f64) -> (f64, f64) {
        match *self {
            FrictionModel::None => (0.0, 0.0),
            FrictionModel::JohnsonJackson {
                fr,
                r,
                s,
                alpha_min,
            } => {
                if alpha_t <= alpha_min {
                    return (0.0, 0.0);
                }
                let gap = alpha_max - alpha_t;
                let law = |gap: f64, x: f64| {
                    let p = fr * power(x, r) / power(gap, s);
                    (p, p * (r / x + s / gap))
                };
                if gap >= PACKING_GAP || alpha_max - PACKING_GAP <= alpha_min {
                    return law(gap.max(1e-12), alpha_t - alpha_min);
                }
                // Linear continuation from a_c = a_max - PACKING_GAP.
                let a_c = alpha_max - PACKING_GAP;
                let (p_c, dp_c) = law(PACKING_GAP, a_c - alpha_min);
                (p_c + dp_c * (alpha_t - a_c), dp_c)
            }
            FrictionModel::PlasticPower {
                coefficient,
                exponent,
                alpha_onset,
            } => {
                if alpha_t <= alpha_onset {
                    return (0.0, 0.0);
                }
                let x = alpha_t - alpha_onset;
                let p = coefficient * power(x, exponent);
                (p, exponent * p / x)
            }
        }
    }

    /// Onset of the frictional regime (total solids fraction) [-].
    pub fn onset(&self) -> Option<f64> {
        match *self {
            FrictionModel::None => None,
            FrictionModel::JohnsonJackson { alpha_min, .. } => Some(alpha_min),
            FrictionModel::PlasticPower { alpha_onset, .. } => Some(alpha_onset),
        }
    }
}

impl FrictionalViscosity {
    /// mu_f [Pa s] for frictional pressure `p_f` [Pa] and the second invariant
    /// of the strain-rate deviator `i2d` [1/s^2].
    #[inline]
    pub fn viscosity(&self, p_f: f64, i2d: f64) -> f64 {
        if p_f <= 0.0 {
            return 0.0;
        }
        let mu = p_f * self.angle_deg.to_radians().sin() / (2.0 * i2d.max(1e-12).sqrt());
        mu.min(self.max_viscosity)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The inlined powers are `f64::powi`'s (its runtime library call, the
    /// exponent not being known when compiled) to the bit, for every whole
    /// exponent `power` takes and arguments over many magnitudes.
    #[test]
    fn powers_by_squaring_are_powi_to_the_bit() {
        let mut rng = crate::random::SplitMix64::new(17);
        let exponents: Vec<i32> = std::hint::black_box((0..=16).collect());
        for _ in 0..2000 {
            let x = (rng.uniform() - 0.3) * 10f64.powi((rng.uniform() * 12.0) as i32 - 6);
            for &n in &exponents {
                assert_eq!(
                    powi_by_squaring(x, n as u32).to_bits(),
                    x.powi(n).to_bits(),
                    "{x:e}^{n}"
                );
            }
        }
    }

    #[test]
    fn johnson_jackson_rises_steeply_at_packing_and_derivative_is_exact() {
        let m = FrictionModel::default();
        assert_eq!(m.pressure(0.45, 0.64), (0.0, 0.0));
        let (p1, _) = m.pressure(0.634, 0.64);
        assert!(p1 > 1e8, "{p1}");
        for &a in &[0.52, 0.58, 0.63, 0.6375, 0.65] {
            let h = 1e-8;
            let fd = (m.pressure(a + h, 0.64).0 - m.pressure(a - h, 0.64).0) / (2.0 * h);
            let (_, dp) = m.pressure(a, 0.64);
            assert!((fd - dp).abs() < 1e-5 * dp, "{a}: {fd} vs {dp}");
        }
    }

    /// Within PACKING_GAP of a_max (and beyond it) the law is the tangent at
    /// a_c = a_max - PACKING_GAP: continuous in value and slope there, finite
    /// and increasing above a_max.
    #[test]
    fn johnson_jackson_is_continued_linearly_near_packing() {
        let m = FrictionModel::default();
        let a_c = 0.64 - PACKING_GAP;
        let (p_below, dp_below) = m.pressure(a_c - 1e-12, 0.64);
        let (p_c, dp_c) = m.pressure(a_c + 1e-12, 0.64);
        assert!((p_c - p_below).abs() <= 1e-6 * p_c);
        assert!((dp_c - dp_below).abs() <= 1e-6 * dp_c);
        for &a in &[0.638, 0.64, 0.70, 1.0] {
            let (p, dp) = m.pressure(a, 0.64);
            assert!(p.is_finite() && dp.is_finite());
            assert!((p - (p_c + dp_c * (a - a_c))).abs() <= 1e-9 * p, "{a}");
            assert!((dp - dp_c).abs() <= 1e-9 * dp_c);
        }
    }

    #[test]
    fn plastic_power_value_and_derivative() {
        let m = FrictionModel::PlasticPower {
            coefficient: 1e24,
            exponent: 10.0,
            alpha_onset: 0.6,
        };
        let (p, dp) = m.pressure(0.62, 0.64);
        assert!((p - 1e24 * 0.02f64.powi(10)).abs() < 1e-9 * p);
        assert!((dp - 10.0 * 1e24 * 0.02f64.powi(9)).abs() < 1e-9 * dp);
    }

    #[test]
    fn schaeffer_viscosity_is_capped() {
        let v = FrictionalViscosity::default();
        assert_eq!(v.viscosity(0.0, 1.0), 0.0);
        let mu = v.viscosity(1.0, 1.0);
        assert!((mu - 28.5f64.to_radians().sin() / 2.0).abs() < 1e-14);
        assert_eq!(v.viscosity(1e9, 1e-6), v.max_viscosity);
    }
}
