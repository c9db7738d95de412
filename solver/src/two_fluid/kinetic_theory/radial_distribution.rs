//! Radial distribution function at contact (physics.md 1.3).

use crate::elementary::{exp, exp_in_place, ln, ln_in_place};

/// g0 = (1 - a_s/a_max)^(-2.5 a_max) [-], for 0 <= a_s < a_max.
///
/// Returns +infinity at and above a_max: callers keep a_s below a_max (the
/// frictional pressure of [`crate::two_fluid::friction`] makes sure of it).
#[inline]
pub fn radial_distribution(alpha_s: f64, alpha_max: f64) -> f64 {
    let x = 1.0 - alpha_s / alpha_max;
    if x <= 0.0 {
        return f64::INFINITY;
    }
    // x^(-2.5 a_max) by exp/ln (cfd-algorithm.md: powers in hot loops;
    // cheaper than powf), as the row form computes it.
    exp(-2.5 * alpha_max * ln(x))
}

/// Replaces each solids fraction of `v` by its [`radial_distribution`], to
/// the bit, with the power computed for the whole slice by the vectorised
/// [`ln_in_place`] / [`exp_in_place`].
pub fn radial_distribution_in_place(v: &mut [f64], alpha_max: f64) {
    v.iter_mut().for_each(|a| *a = 1.0 - *a / alpha_max);
    // The slice now holds x = 1 - a_s / a_max; where x <= 0, g0 is infinite.
    let packed = v.iter().any(|&x| x <= 0.0);
    let mut x_kept = Vec::new();
    if packed {
        x_kept = v.to_vec();
    }
    ln_in_place(v);
    let power = -2.5 * alpha_max;
    v.iter_mut().for_each(|l| *l *= power);
    exp_in_place(v);
    for (g, x) in v.iter_mut().zip(&x_kept) {
        if *x <= 0.0 {
            *g = f64::INFINITY;
        }
    }
}

/// d g0 / d a_s = 2.5 g0 / (a_max (1 - a_s/a_max)) * a_max = 2.5 g0 / (1 - a_s/a_max) [-].
#[inline]
pub fn radial_distribution_derivative(alpha_s: f64, alpha_max: f64) -> f64 {
    radial_distribution_and_derivative(alpha_s, alpha_max).1
}

/// (g0, d g0 / d a_s) with one power: d g0 / d a_s = 2.5 g0 / (1 - a_s/a_max).
#[inline]
pub fn radial_distribution_and_derivative(alpha_s: f64, alpha_max: f64) -> (f64, f64) {
    let x = 1.0 - alpha_s / alpha_max;
    if x <= 0.0 {
        return (f64::INFINITY, f64::INFINITY);
    }
    let g0 = radial_distribution(alpha_s, alpha_max);
    (g0, radial_distribution_slope(g0, alpha_s, alpha_max))
}

/// d g0 / d a_s = 2.5 g0 / (1 - a_s/a_max) from g0 itself (already
/// evaluated at `alpha_s`, below a_max) [-].
#[inline(always)]
pub fn radial_distribution_slope(g0: f64, alpha_s: f64, alpha_max: f64) -> f64 {
    2.5 * g0 / (1.0 - alpha_s / alpha_max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_slice_form_is_the_cell_form_to_the_bit() {
        let a: Vec<f64> = (0..200).map(|i| i as f64 * 0.0033).collect();
        let mut g = a.clone();
        radial_distribution_in_place(&mut g, 0.64);
        for (a, g) in a.iter().zip(&g) {
            assert_eq!(
                g.to_bits(),
                radial_distribution(*a, 0.64).to_bits(),
                "a_s {a}"
            );
        }
        assert!(g[194..].iter().all(|g| g.is_infinite()));
    }

    #[test]
    fn the_pair_equals_the_separate_functions() {
        for a in [0.0, 0.1, 0.4, 0.6, 0.639] {
            let (g, dg) = radial_distribution_and_derivative(a, 0.64);
            assert!((g - radial_distribution(a, 0.64)).abs() <= 1e-14 * g);
            // The closed form 2.5 (1 - a/a_max)^(-2.5 a_max - 1).
            let d = 2.5 * (1.0 - a / 0.64f64).powf(-2.5 * 0.64 - 1.0);
            assert!((dg - d).abs() <= 1e-13 * d, "{a}: {dg} vs {d}");
        }
    }

    #[test]
    fn dilute_limit_is_one_and_diverges_at_packing() {
        assert_eq!(radial_distribution(0.0, 0.64), 1.0);
        assert!(radial_distribution(0.6399999, 0.64) > 1e10);
        assert!(radial_distribution(0.64, 0.64).is_infinite());
        // Closed form at a_s = a_max / 2: 0.5^(-1.6) = 3.0314...
        let g = radial_distribution(0.32, 0.64);
        assert!((g - 0.5f64.powf(-1.6)).abs() < 1e-14);
    }

    #[test]
    fn derivative_matches_finite_difference() {
        for &a in &[0.01, 0.1, 0.4, 0.6] {
            let h = 1e-7;
            let fd =
                (radial_distribution(a + h, 0.64) - radial_distribution(a - h, 0.64)) / (2.0 * h);
            let ex = radial_distribution_derivative(a, 0.64);
            assert!(
                (fd - ex).abs() <= 1e-5 * ex.abs(),
                "a {a}: fd {fd} exact {ex}"
            );
        }
    }
}
