//! Gas-solid drag: the Wen-Yu / Ergun blend of physics.md 1.2 (NEPTUNE_CFD
//! convention), in the cancelled form that stays finite at zero slip.

use crate::elementary::{exp, exp_in_place, ln, ln_in_place};

/// Which drag law couples the gas to a solid phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DragLaw {
    /// physics.md 1.2: Cd = Cd_WY for a_g >= 0.7, min(Cd_WY, Cd_Erg) below
    /// (discontinuous at a_g = 0.7, as specified).
    #[default]
    WenYuErgun,
    /// Wen-Yu alone at every voidage (a check).
    WenYu,
    /// The same two laws joined smoothly (Huilin & Gidaspow 2003):
    /// phi = 1/2 + arctan(262.5 (a_s - 0.2)) / pi, Cd|dU| = (1 - phi) WY + phi min-form Ergun,
    /// an option for when the discontinuous switch stalls the outer iterations.
    SmoothBlend,
}

/// |U_g - U_s| Cd [m/s] with the Re of Cd cancelled against |dU|.
///
/// `alpha_g` gas fraction [-], `rho_g` gas density [kg/m^3], `mu_g` gas
/// viscosity [Pa s], `d` particle diameter [m], `slip` |U_g - U_s| [m/s].
#[inline]
pub fn slip_times_drag_coefficient(
    law: DragLaw,
    alpha_g: f64,
    rho_g: f64,
    mu_g: f64,
    d: f64,
    slip: f64,
) -> f64 {
    let gas = DragGas::new(rho_g, mu_g, d);
    let (alpha_g, re) = gas.voidage_and_reynolds(alpha_g, slip);
    // a_g^-1.7 and Re^0.687 via exp/ln (cfd-algorithm.md: powers in hot
    // loops; 0 at zero slip: exp(-inf)), as the row form computes them.
    let voidage = exp(VOIDAGE_EXPONENT * ln(alpha_g));
    let re_power = exp(RE_EXPONENT * ln(re));
    gas.with_powers(law, alpha_g, re, slip, voidage, re_power)
}

/// [`slip_times_drag_coefficient`] of a row of cells, `out[i]` from
/// `alpha_g[i]` and `slip[i]`, to the bit, with its powers computed a row at
/// a time by the vectorised [`ln_in_place`] / [`exp_in_place`].
#[inline(always)]
pub fn slip_times_drag_coefficient_row(
    law: DragLaw,
    alpha_g: &[f64],
    (rho_g, mu_g, d): (f64, f64, f64),
    slip: &[f64],
    out: &mut [f64],
) {
    assert!(alpha_g.len() == slip.len() && slip.len() == out.len());
    const CHUNK: usize = 64;
    let gas = DragGas::new(rho_g, mu_g, d);
    // The floored a_g and Re of each cell, and their powers (computed in
    // place from copies of them).
    let (mut a, mut re) = ([0.0; CHUNK], [0.0; CHUNK]);
    let (mut voidage, mut re_power) = ([0.0; CHUNK], [0.0; CHUNK]);
    for start in (0..out.len()).step_by(CHUNK) {
        let n = CHUNK.min(out.len() - start);
        let cells = start..start + n;
        let (a_g, sl) = (&alpha_g[cells.clone()], &slip[cells.clone()]);
        let (a, re) = (&mut a[..n], &mut re[..n]);
        for i in 0..n {
            (a[i], re[i]) = gas.voidage_and_reynolds(a_g[i], sl[i]);
        }
        let (voidage, re_power) = (&mut voidage[..n], &mut re_power[..n]);
        voidage.copy_from_slice(a);
        re_power.copy_from_slice(re);
        ln_in_place(voidage);
        ln_in_place(re_power);
        voidage.iter_mut().for_each(|v| *v *= VOIDAGE_EXPONENT);
        re_power.iter_mut().for_each(|v| *v *= RE_EXPONENT);
        exp_in_place(voidage);
        exp_in_place(re_power);
        for (i, o) in out[cells].iter_mut().enumerate() {
            *o = gas.with_powers(law, a[i], re[i], sl[i], voidage[i], re_power[i]);
        }
    }
}

/// The voidage exponent of Cd_WY (physics.md 1.2: a_g^-1.7).
const VOIDAGE_EXPONENT: f64 = -1.7;
/// The exponent of Re in Schiller-Naumann's Cd.
const RE_EXPONENT: f64 = 0.687;

/// The gas and particle properties of one drag evaluation.
#[derive(Clone, Copy)]
struct DragGas {
    rho_g: f64,
    mu_g: f64,
    d: f64,
}

impl DragGas {
    #[inline(always)]
    fn new(rho_g: f64, mu_g: f64, d: f64) -> Self {
        Self { rho_g, mu_g, d }
    }

    /// The gas fraction (at least 1e-6) and Re = a_g rho_g |dU| d / mu_g.
    #[inline(always)]
    fn voidage_and_reynolds(&self, alpha_g: f64, slip: f64) -> (f64, f64) {
        let alpha_g = alpha_g.max(1e-6);
        (alpha_g, alpha_g * self.rho_g * slip * self.d / self.mu_g)
    }

    /// The law from a_g^-1.7 (`voidage`) and Re^0.687 (`re_power`).
    #[inline(always)]
    fn with_powers(
        &self,
        law: DragLaw,
        alpha_g: f64,
        re: f64,
        slip: f64,
        voidage: f64,
        re_power: f64,
    ) -> f64 {
        // |dU| / Re = mu_g / (a_g rho_g d).
        let per_re = self.mu_g / (alpha_g * self.rho_g * self.d);
        let wen_yu = if re < 1000.0 {
            24.0 * per_re * (1.0 + 0.15 * re_power) * voidage
        } else {
            0.44 * slip * voidage
        };
        if law == DragLaw::WenYu || (law == DragLaw::WenYuErgun && alpha_g >= 0.7) {
            return wen_yu;
        }
        let ergun = 200.0 * (1.0 - alpha_g) * per_re + 7.0 / 3.0 * slip;
        if law == DragLaw::SmoothBlend {
            let phi = 0.5 + (262.5 * (1.0 - alpha_g - 0.2)).atan() / std::f64::consts::PI;
            return (1.0 - phi) * wen_yu + phi * ergun;
        }
        wen_yu.min(ergun)
    }
}

/// Momentum exchange coefficient K_gs = a_s rho_s / tau_F
/// = (3/4) a_s rho_g Cd |dU| / d [kg/(m^3 s)] (physics.md 1.2).
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn exchange_coefficient(
    law: DragLaw,
    alpha_s: f64,
    alpha_g: f64,
    rho_g: f64,
    mu_g: f64,
    d: f64,
    slip: f64,
) -> f64 {
    0.75 * alpha_s * rho_g * slip_times_drag_coefficient(law, alpha_g, rho_g, mu_g, d, slip) / d
}

/// Particle relaxation time tau_F = rho_s / ((3/4) rho_g Cd |dU| / d) [s].
#[inline]
pub fn relaxation_time(
    law: DragLaw,
    alpha_g: f64,
    rho_s: f64,
    rho_g: f64,
    mu_g: f64,
    d: f64,
    slip: f64,
) -> f64 {
    rho_s / (0.75 * rho_g * slip_times_drag_coefficient(law, alpha_g, rho_g, mu_g, d, slip) / d)
}

#[cfg(test)]
mod tests {
    use super::*;

    const RHO_G: f64 = 1.18;
    const MU_G: f64 = 1.8e-5;
    const D: f64 = 264e-6;

    #[test]
    fn finite_at_zero_slip_and_continuous_there() {
        let k0 = exchange_coefficient(DragLaw::WenYuErgun, 0.4, 0.6, RHO_G, MU_G, D, 0.0);
        let k1 = exchange_coefficient(DragLaw::WenYuErgun, 0.4, 0.6, RHO_G, MU_G, D, 1e-9);
        assert!(k0.is_finite() && k0 > 0.0);
        assert!((k1 - k0).abs() < 1e-6 * k0);
    }

    #[test]
    fn dilute_stokes_limit() {
        // a_s -> 0, Re -> 0: K = 18 mu a_s / d^2 (Stokes), a_g^-2.7 -> 1.
        let a = 1e-8;
        let k = exchange_coefficient(DragLaw::WenYuErgun, a, 1.0 - a, RHO_G, MU_G, D, 0.0);
        let stokes = 18.0 * MU_G * a / (D * D);
        assert!((k / stokes - 1.0).abs() < 1e-6, "{k} vs {stokes}");
    }

    #[test]
    fn dense_branch_equals_ergun_form() {
        // physics.md 1.2 check: K_Ergun = 150 a_s^2 mu/(a_g d^2) + 1.75 a_s rho_g |dU|/d.
        let (a_s, slip) = (0.55, 0.2);
        let a_g = 1.0 - a_s;
        let erg = 150.0 * a_s * a_s * MU_G / (a_g * D * D) + 1.75 * a_s * RHO_G * slip / D;
        let k_erg_cd =
            0.75 * a_s * RHO_G * (200.0 * a_s * MU_G / (a_g * RHO_G * D) + 7.0 / 3.0 * slip) / D;
        assert!((erg - k_erg_cd).abs() < 1e-10 * erg);
        let k = exchange_coefficient(DragLaw::WenYuErgun, a_s, a_g, RHO_G, MU_G, D, slip);
        let wy = exchange_coefficient(DragLaw::WenYu, a_s, a_g, RHO_G, MU_G, D, slip);
        assert!((k - erg.min(wy)).abs() < 1e-10 * erg);
    }

    #[test]
    fn the_row_form_is_the_cell_form_to_the_bit() {
        let mut rng = crate::random::SplitMix64::new(17);
        let n = 150;
        // Voidages from packed to empty (and below the 1e-6 floor), slips
        // from zero (Re = 0) to beyond Re = 1000.
        let a_g: Vec<f64> = (0..n)
            .map(|i| if i == 7 { 0.0 } else { rng.uniform() })
            .collect();
        let slip: Vec<f64> = (0..n)
            .map(|i| {
                if i % 10 == 0 {
                    0.0
                } else {
                    100.0 * rng.uniform().powi(3)
                }
            })
            .collect();
        for law in [DragLaw::WenYuErgun, DragLaw::WenYu, DragLaw::SmoothBlend] {
            let mut row = vec![0.0; n];
            slip_times_drag_coefficient_row(law, &a_g, (RHO_G, MU_G, D), &slip, &mut row);
            for i in 0..n {
                let cell = slip_times_drag_coefficient(law, a_g[i], RHO_G, MU_G, D, slip[i]);
                assert_eq!(row[i].to_bits(), cell.to_bits(), "{law:?} cell {i}");
            }
        }
    }

    #[test]
    fn gidaspow_form_in_dilute_branch() {
        // K = (3/4) Cd a_s a_g rho_g |dU| / d a_g^-2.7 with Cd = 24/Re(1+0.15Re^0.687).
        let (a_s, slip) = (0.2, 0.5);
        let a_g = 0.8;
        let re = a_g * RHO_G * slip * D / MU_G;
        let cd = 24.0 / re * (1.0 + 0.15 * re.powf(0.687));
        let gid = 0.75 * cd * a_s * a_g * RHO_G * slip / D * a_g.powf(-2.7);
        let k = exchange_coefficient(DragLaw::WenYuErgun, a_s, a_g, RHO_G, MU_G, D, slip);
        assert!((k / gid - 1.0).abs() < 1e-12);
    }
}
