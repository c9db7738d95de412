//! Minimum fluidization velocity from a pressure-drop curve dp(u) (decreasing-flow method).
//!
//! Model: below U_mf the bed is fixed and dp grows linearly with u (Darcy/Ergun at small
//! Re), dp = s u through the origin; above U_mf dp stays at the plateau P (the buoyant
//! weight above the tap). U_mf is the intersection, U_mf = P / s.
//!
//! Split: with the points sorted by u, the k lowest are taken as fixed bed and the rest as
//! plateau. For each k with at least 2 points on each side, s is the least-squares slope
//! through the origin of the fixed-bed points (s = sum u dp / sum u^2) and P the mean dp of
//! the plateau points; the k minimising the total squared error
//! sum_fixed (dp - s u)^2 + sum_plateau (dp - P)^2 is chosen. The split is reported
//! consistent when U_mf lies between the last fixed-bed and the first plateau velocity.
//! Partially fluidized transition points (wide size distributions) fall on whichever side
//! costs less, so those curves are flagged by the inconsistency test or by their errors.
//!
//! Cost: O(n) per curve (after the O(n log n) sort). The total of every split comes from
//! prefix sums in double-double (sum u^2, sum u dp, sum dp^2, and sum dp, sum dp^2 of
//! the plateau), with a bound on how far it can lie from the total summed term by term
//! (about n eps times the split's squared error, far below the differences between
//! splits). Only the splits whose lower bound reaches the lowest upper bound (as a rule
//! one or a few; more only on near-ties) are then summed term by term, and the lowest
//! such total wins (the first on a tie), so the result is bit for bit the one of trying
//! every split term by term (O(n^2)). Values outside 1e-140..1e140 in magnitude (other
//! than 0), where the double-double products would under- or overflow, are refused.

use crate::csv::PressureDropPoint;
use crate::error::AnalysisError;
use std::collections::HashMap;

/// The pressure-drop curve of one (material, RH) experiment, sorted by velocity.
#[derive(Debug, Clone)]
pub struct PressureDropCurve {
    pub material: String,
    /// Relative humidity [%].
    pub rh_percent: f64,
    /// Superficial velocity u [m/s], ascending.
    pub u_m_per_s: Vec<f64>,
    /// Pressure drop [mbar] at each u.
    pub dp_mbar: Vec<f64>,
}

/// Groups points into curves by (material, RH); materials in first-appearance order,
/// RH ascending within a material. RH values are compared with `==` (so 0 and -0 are one
/// curve, named by its first row). O(n log n) (hash look-ups, then sorts).
pub fn group_pressure_drop(points: &[PressureDropPoint]) -> Vec<PressureDropCurve> {
    let mut materials: HashMap<&str, usize> = HashMap::new();
    let mut index: HashMap<(usize, u64), usize> = HashMap::new();
    // (material's first-appearance rank, curve) in creation order.
    let mut curves: Vec<(usize, PressureDropCurve)> = Vec::new();
    for p in points {
        let next = materials.len();
        let m = *materials.entry(p.material.as_str()).or_insert(next);
        let new_curve = |curves: &mut Vec<(usize, PressureDropCurve)>| {
            curves.push((
                m,
                PressureDropCurve {
                    material: p.material.clone(),
                    rh_percent: p.rh_percent,
                    u_m_per_s: Vec::new(),
                    dp_mbar: Vec::new(),
                },
            ));
            curves.len() - 1
        };
        let i = if p.rh_percent.is_nan() {
            // NaN equals nothing: a curve of its own, as with `==`.
            new_curve(&mut curves)
        } else {
            let rh = if p.rh_percent == 0.0 {
                0
            } else {
                p.rh_percent.to_bits()
            };
            match index.get(&(m, rh)) {
                Some(&i) => i,
                None => {
                    let i = new_curve(&mut curves);
                    index.insert((m, rh), i);
                    i
                }
            }
        };
        curves[i].1.u_m_per_s.push(p.u_superficial_m_per_s);
        curves[i].1.dp_mbar.push(p.dp_mbar);
    }
    for (_, c) in &mut curves {
        let mut idx: Vec<usize> = (0..c.u_m_per_s.len()).collect();
        idx.sort_by(|&a, &b| c.u_m_per_s[a].total_cmp(&c.u_m_per_s[b]));
        c.u_m_per_s = idx.iter().map(|&i| c.u_m_per_s[i]).collect();
        c.dp_mbar = idx.iter().map(|&i| c.dp_mbar[i]).collect();
    }
    curves.sort_by(|(ma, a), (mb, b)| ma.cmp(mb).then(a.rh_percent.total_cmp(&b.rh_percent)));
    curves.into_iter().map(|(_, c)| c).collect()
}

/// The fixed-bed line / plateau fit of one curve.
#[derive(Debug, Clone, PartialEq)]
pub struct UmfFit {
    /// Number of lowest-velocity points taken as fixed bed.
    pub n_fixed: usize,
    /// Number of points on the plateau.
    pub n_plateau: usize,
    /// Fixed-bed slope s = dp/u [mbar s/m].
    pub slope_mbar_s_per_m: f64,
    /// Plateau pressure drop P [mbar].
    pub plateau_mbar: f64,
    /// U_mf = P / s [m/s].
    pub umf_m_per_s: f64,
    /// RMS residual of the fixed-bed and of the plateau points [mbar].
    pub rms_fixed_mbar: f64,
    pub rms_plateau_mbar: f64,
    /// Whether U_mf lies between the last fixed-bed and first plateau velocities.
    pub consistent: bool,
}

/// Fits the fixed-bed line through the origin and the plateau (module doc) to points
/// (u [m/s], dp [mbar]) sorted by ascending u.
pub fn fit_umf(u: &[f64], dp: &[f64]) -> Result<UmfFit, AnalysisError> {
    let n = u.len();
    if dp.len() != n {
        return Err(AnalysisError::BadFitInput(
            "u and dp differ in length".into(),
        ));
    }
    if n < 4 {
        return Err(AnalysisError::BadFitInput(format!(
            "{n} points, at least 4 needed (2 fixed-bed, 2 plateau)"
        )));
    }
    if u.iter().chain(dp).any(|v| !v.is_finite())
        || u.windows(2).any(|w| w[0] > w[1])
        || u[0] <= 0.0
    {
        return Err(AnalysisError::BadFitInput(
            "velocities must be finite, positive and sorted ascending (dp finite)".into(),
        ));
    }
    if u.iter()
        .chain(dp)
        .any(|v| *v != 0.0 && !(1e-140..=1e140).contains(&v.abs()))
    {
        return Err(AnalysisError::BadFitInput(
            "values out of range: |u| and |dp| must be 0 or between 1e-140 and 1e140".into(),
        ));
    }
    // Each split's total from prefix sums (O(1) per split), with a bound on how far it
    // can lie from the total summed term by term; only the splits that can be the
    // minimum are then evaluated term by term (module doc, "Cost").
    let eps = f64::EPSILON / 2.0; // unit roundoff
                                  // Running over i < k: sum u^2, u dp (plain, as the slope is summed), and in
                                  // double-double sum u^2, u dp, dp^2; |u dp| for the bound.
    #[derive(Clone, Copy)]
    struct Fixed {
        suu: f64,
        sud: f64,
        dd_uu: Dd,
        dd_ud: Dd,
        dd_dd: Dd,
        sad: f64,
    }
    let mut f = Fixed {
        suu: 0.0,
        sud: 0.0,
        dd_uu: Dd::ZERO,
        dd_ud: Dd::ZERO,
        dd_dd: Dd::ZERO,
        sad: 0.0,
    };
    let mut added = 0; // points in `f`
                       // Over i >= k, in double-double: sum dp, dp^2; sum |dp| for the bound.
    let mut plateau = vec![(Dd::ZERO, Dd::ZERO, 0.0); n + 1];
    for i in (0..n).rev() {
        let (sd, sdd, sa) = plateau[i + 1];
        plateau[i] = (
            sd.add(Dd::from(dp[i])),
            sdd.add(Dd::prod(dp[i], dp[i])),
            sa + dp[i].abs(),
        );
    }
    // (k, total - bound) of each split with a positive slope.
    let mut candidates: Vec<(usize, f64)> = Vec::new();
    let mut lowest_upper = f64::INFINITY;
    for (k, &(sd, sdd_p, sa)) in plateau.iter().enumerate().take(n - 1).skip(2) {
        while added < k {
            let (ui, di) = (u[added], dp[added]);
            f.suu += ui * ui;
            f.sud += ui * di;
            f.dd_uu = f.dd_uu.add(Dd::prod(ui, ui));
            f.dd_ud = f.dd_ud.add(Dd::prod(ui, di));
            f.dd_dd = f.dd_dd.add(Dd::prod(di, di));
            f.sad += (ui * di).abs();
            added += 1;
        }
        let Fixed {
            suu,
            sud,
            dd_uu,
            dd_ud,
            dd_dd,
            sad,
        } = f;
        // Bit for bit the slope of the term-by-term sums (same additions in the same order).
        let slope = sud / suu;
        if slope <= 0.0 {
            continue;
        }
        let (kf, m) = (k as f64, (n - k) as f64);
        // sum (dp - s u)^2 = sum dp^2 - 2 s sum u dp + s^2 sum u^2 and
        // sum (dp - mean)^2 = sum dp^2 - (sum dp)^2 / m, in double-double.
        let t_fixed = dd_dd
            .add(dd_ud.mul(-2.0 * slope))
            .add(dd_uu.mul(slope).mul(slope))
            .value();
        let t_plateau = sdd_p.add(sd.square().div(m).neg()).value();
        let total = t_fixed + t_plateau;
        let s2uu = slope * slope * suu;
        let scale_fixed = dd_dd.value() + 2.0 * slope * sad + s2uu;
        let scale_plateau = sdd_p.value();
        // The double-double totals: rounding to f64, and the n eps^2 of the sums.
        let fast_f = eps * t_fixed.abs() + (4.0 * n as f64 + 64.0) * eps * eps * scale_fixed;
        let fast_p = eps * t_plateau.abs() + (8.0 * n as f64 + 128.0) * eps * eps * scale_plateau;
        // The term-by-term sums (first order in eps, twice over).
        let (hi_f, hi_p) = (t_fixed.max(0.0) + fast_f, t_plateau.max(0.0) + fast_p);
        let old_f = 2.0
            * ((kf + 4.0) * eps * hi_f
                + 2.0 * eps * (hi_f * s2uu).sqrt()
                + 2.0 * eps * eps * (hi_f + s2uu));
        let old_p = 2.0 * ((m + 3.0) * eps * hi_p + (m + 1.0).powi(2) * eps * eps * sa * sa / m);
        let bound = fast_f + fast_p + old_f + old_p + 2.0 * eps * (hi_f + hi_p);
        if !(total.is_finite() && bound.is_finite()) {
            return Err(AnalysisError::BadFitInput(
                "values out of range: their sums of squares over- or underflow".into(),
            ));
        }
        lowest_upper = lowest_upper.min(total + bound);
        candidates.push((k, total - bound));
    }
    let mut best: Option<(f64, UmfFit)> = None;
    for &(k, lower) in &candidates {
        if lower > lowest_upper {
            continue;
        }
        let (total, fit) = split_fit(u, dp, k);
        if best.as_ref().is_some_and(|(b, _)| total >= *b) {
            continue;
        }
        best = Some((total, fit));
    }
    best.map(|(_, f)| f).ok_or_else(|| {
        AnalysisError::BadFitInput("no split gives a positive fixed-bed slope".into())
    })
}

/// A double-double number hi + lo (|lo| <= ulp(hi) / 2): about 106 bits, enough that
/// sums of squares of a curve are exact to far below the rounding of term-by-term sums.
#[derive(Debug, Clone, Copy)]
struct Dd {
    hi: f64,
    lo: f64,
}

impl Dd {
    const ZERO: Dd = Dd { hi: 0.0, lo: 0.0 };

    fn from(x: f64) -> Dd {
        Dd { hi: x, lo: 0.0 }
    }

    /// a + b exactly (Knuth's two-sum).
    fn two_sum(a: f64, b: f64) -> Dd {
        let s = a + b;
        let bb = s - a;
        Dd {
            hi: s,
            lo: (a - (s - bb)) + (b - bb),
        }
    }

    /// a b exactly (fused multiply-add; no under- or overflow in the range allowed).
    fn prod(a: f64, b: f64) -> Dd {
        let p = a * b;
        Dd {
            hi: p,
            lo: a.mul_add(b, -p),
        }
    }

    fn normalized(hi: f64, lo: f64) -> Dd {
        let s = hi + lo;
        Dd {
            hi: s,
            lo: lo - (s - hi),
        }
    }

    fn add(self, o: Dd) -> Dd {
        let s = Dd::two_sum(self.hi, o.hi);
        Dd::normalized(s.hi, s.lo + self.lo + o.lo)
    }

    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }

    fn mul(self, b: f64) -> Dd {
        let p = Dd::prod(self.hi, b);
        Dd::normalized(p.hi, p.lo + self.lo * b)
    }

    fn square(self) -> Dd {
        let p = Dd::prod(self.hi, self.hi);
        Dd::normalized(p.hi, p.lo + 2.0 * self.hi * self.lo)
    }

    fn div(self, b: f64) -> Dd {
        let q1 = self.hi / b;
        let r = self.add(Dd::prod(q1, b).neg());
        Dd::normalized(q1, r.hi / b)
    }

    fn value(self) -> f64 {
        self.hi + self.lo
    }
}

/// The fit of the split with the `k` lowest points as fixed bed, summed term by term,
/// and its total squared error.
fn split_fit(u: &[f64], dp: &[f64], k: usize) -> (f64, UmfFit) {
    let n = u.len();
    let (suu, sud) = (0..k).fold((0.0, 0.0), |(a, b), i| (a + u[i] * u[i], b + u[i] * dp[i]));
    let slope = sud / suu;
    let sse_fixed: f64 = (0..k).map(|i| (dp[i] - slope * u[i]).powi(2)).sum();
    let plateau = dp[k..].iter().sum::<f64>() / (n - k) as f64;
    let sse_plateau: f64 = dp[k..].iter().map(|d| (d - plateau).powi(2)).sum();
    let umf = plateau / slope;
    (
        sse_fixed + sse_plateau,
        UmfFit {
            n_fixed: k,
            n_plateau: n - k,
            slope_mbar_s_per_m: slope,
            plateau_mbar: plateau,
            umf_m_per_s: umf,
            rms_fixed_mbar: (sse_fixed / k as f64).sqrt(),
            rms_plateau_mbar: (sse_plateau / (n - k) as f64).sqrt(),
            consistent: umf >= u[k - 1] && umf <= u[k],
        },
    )
}

/// Bed weight per cross-section m g / S [mbar] for the facility's 2 kg in D = 0.1 m
/// (physics.md 1.8, wall friction neglected): 24.98 mbar.
pub fn bed_weight_per_area_mbar() -> f64 {
    use materials::facility::{BED_MASS, COLUMN_DIAMETER};
    let area = std::f64::consts::PI * COLUMN_DIAMETER * COLUMN_DIAMETER / 4.0;
    BED_MASS * materials::GRAVITY / area / 100.0
}

/// How a material's flow columns relate: the factor flow_m3_per_s / (flow_nm3_per_h /
/// 3600) (range over its rows), and the largest relative deviation of
/// u_superficial from flow_m3_per_s / S with S = pi D^2 / 4.
#[derive(Debug, Clone, PartialEq)]
pub struct FlowConsistency {
    pub material: String,
    pub factor_min: f64,
    pub factor_max: f64,
    pub max_u_deviation: f64,
}

/// The flow consistency of every material (first-appearance order), rows with zero
/// flow excluded.
pub fn flow_consistency(points: &[PressureDropPoint]) -> Vec<FlowConsistency> {
    let area = std::f64::consts::PI * materials::facility::COLUMN_DIAMETER.powi(2) / 4.0;
    let mut out: Vec<FlowConsistency> = Vec::new();
    let mut index: HashMap<&str, usize> = HashMap::new();
    for p in points {
        if p.flow_nm3_per_h <= 0.0 || p.flow_m3_per_s <= 0.0 {
            continue;
        }
        let factor = p.flow_m3_per_s / (p.flow_nm3_per_h / 3600.0);
        let dev = (p.u_superficial_m_per_s / (p.flow_m3_per_s / area) - 1.0).abs();
        match index.get(p.material.as_str()).map(|&i| &mut out[i]) {
            Some(c) => {
                c.factor_min = c.factor_min.min(factor);
                c.factor_max = c.factor_max.max(factor);
                c.max_u_deviation = c.max_u_deviation.max(dev);
            }
            None => {
                index.insert(&p.material, out.len());
                out.push(FlowConsistency {
                    material: p.material.clone(),
                    factor_min: factor,
                    factor_max: factor,
                    max_u_deviation: dev,
                });
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_an_exact_kink() {
        // dp = min(s u, P) with s = 330 mbar s/m, P = 20 mbar: U_mf = 0.060606 m/s.
        let u: Vec<f64> = (1..=15).map(|i| 0.008 * i as f64).collect();
        let dp: Vec<f64> = u.iter().map(|&u| (330.0 * u).min(20.0)).collect();
        let f = fit_umf(&u, &dp).unwrap();
        assert!((f.umf_m_per_s - 20.0 / 330.0).abs() < 1e-12, "{f:?}");
        assert_eq!(f.n_fixed, 7); // u = 0.056 is the last below the kink
        assert!(f.consistent && f.rms_fixed_mbar < 1e-12 && f.rms_plateau_mbar < 1e-12);
    }

    #[test]
    fn bed_weight() {
        // 2 kg * 9.81 / (pi 0.05^2) = 2498.1 Pa (cases.md scene A: 2498 Pa).
        assert!((bed_weight_per_area_mbar() - 24.981).abs() < 1e-3);
    }

    /// The search before prefix sums: every split summed term by term (O(n^2)).
    fn fit_umf_every_split(u: &[f64], dp: &[f64]) -> Option<UmfFit> {
        let n = u.len();
        let mut best: Option<(f64, UmfFit)> = None;
        for k in 2..=n - 2 {
            let (total, fit) = split_fit(u, dp, k);
            if fit.slope_mbar_s_per_m <= 0.0 || best.as_ref().is_some_and(|(b, _)| total >= *b) {
                continue;
            }
            best = Some((total, fit));
        }
        best.map(|(_, f)| f)
    }

    /// SplitMix64 in [-1, 1).
    fn noise(state: &mut u64) -> f64 {
        *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = *state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        2.0 * ((z >> 11) as f64 / (1u64 << 53) as f64) - 1.0
    }

    #[test]
    fn prefix_sums_give_the_split_of_the_term_by_term_search_bit_for_bit() {
        let mut state = 7;
        let mut cases: Vec<(Vec<f64>, Vec<f64>)> = Vec::new();
        // Noisy kinks of every size from 4 to 120 points, noise from 0 to 2 mbar.
        for n in 4..=120 {
            for amp in [0.0, 1e-9, 0.05, 2.0] {
                let u: Vec<f64> = (1..=n).map(|i| 0.12 * i as f64 / n as f64).collect();
                let dp = u
                    .iter()
                    .map(|&u| (330.0 * u).min(20.0) + amp * noise(&mut state))
                    .collect();
                cases.push((u, dp));
            }
        }
        // Exact ties: the kink on a data point fits with it on either side; which split
        // wins is decided by rounding alone.
        for n in 5..=40 {
            for kink in 2..n - 2 {
                let (a, b) = (0.1 + 0.37 * noise(&mut state), 3.0 + noise(&mut state));
                let u = (1..=n).map(|i| a.abs() * i as f64).collect();
                let dp = (1..=n).map(|i| b * i.min(kink) as f64).collect();
                cases.push((u, dp));
            }
        }
        // Longer curves: dense noisy points and dense exact ties.
        for n in [500, 2000] {
            let u: Vec<f64> = (1..=n).map(|i| 0.12 * i as f64 / n as f64).collect();
            let noisy = u
                .iter()
                .map(|&u| (330.0 * u).min(20.0) + 0.1 * noise(&mut state));
            cases.push((u.clone(), noisy.collect()));
            let kink = (1..=n).map(|i| 0.3 * i.min(n / 3) as f64);
            cases.push(((1..=n).map(|i| 0.01 * i as f64).collect(), kink.collect()));
        }
        // Near-ties: a flat curve, repeated velocities, a straight line, negative dp.
        cases.push((vec![0.01, 0.02, 0.03, 0.04, 0.05, 0.06], vec![5.0; 6]));
        cases.push((
            vec![0.01, 0.01, 0.02, 0.02, 0.03, 0.03, 0.04, 0.04],
            vec![3.0, 3.1, 6.0, 6.2, 7.0, 6.9, 7.0, 7.1],
        ));
        cases.push((
            (1..=30).map(|i| i as f64).collect(),
            (1..=30).map(|i| 2.0 * i as f64).collect(),
        ));
        cases.push((
            vec![0.01, 0.02, 0.03, 0.04, 0.05],
            vec![-1.0, 2.0, -3.0, 1.0, 1.0],
        ));
        cases.push((
            vec![0.01, 0.02, 0.03, 0.04, 0.05],
            vec![-1.0, -2.0, -3.0, -4.0, -5.0],
        ));
        let mut compared = 0;
        for (u, dp) in &cases {
            let new = fit_umf(u, dp).ok();
            assert_eq!(new, fit_umf_every_split(u, dp), "u {u:?} dp {dp:?}");
            compared += usize::from(new.is_some());
        }
        assert!(compared > 400, "{compared}");
    }

    #[test]
    fn sums_that_overflow_are_refused() {
        let e = fit_umf(&[0.01, 0.02, 0.03, 0.04], &[1e200, 2e200, 2e200, 2e200]).unwrap_err();
        assert!(e.to_string().contains("out of range"), "{e}");
        let e = fit_umf(&[1e-150, 0.02, 0.03, 0.04], &[1.0, 2.0, 2.0, 2.0]).unwrap_err();
        assert!(e.to_string().contains("between 1e-140 and 1e140"), "{e}");
        assert!(fit_umf(&[0.01, 0.02, 0.03, 0.04], &[1.0, 2.0, 0.0, 2.0]).is_ok());
    }

    fn point(material: &str, rh: f64, u: f64, dp: f64) -> PressureDropPoint {
        PressureDropPoint {
            material: material.into(),
            rh_percent: rh,
            flow_nm3_per_h: 0.5,
            flow_m3_per_s: 1.4e-4,
            u_superficial_m_per_s: u,
            dp_mbar: dp,
            line: 0,
        }
    }

    #[test]
    fn grouping_keeps_material_order_rh_order_and_point_order() {
        let pts = vec![
            point("MGB", 20.0, 0.03, 3.0),
            point("SGB", 5.0, 0.02, 2.0),
            point("MGB", 5.0, 0.01, 1.0),
            point("MGB", 20.0, 0.01, 1.5),
            point("SGB", -0.0, 0.02, 4.0),
            point("SGB", 0.0, 0.01, 5.0),
            point("MGB", 20.0, 0.02, 2.5),
        ];
        let c = group_pressure_drop(&pts);
        let keys: Vec<(&str, f64, usize)> = c
            .iter()
            .map(|c| (c.material.as_str(), c.rh_percent, c.u_m_per_s.len()))
            .collect();
        assert_eq!(
            keys,
            vec![
                ("MGB", 5.0, 1),
                ("MGB", 20.0, 3),
                ("SGB", -0.0, 2),
                ("SGB", 5.0, 1)
            ]
        );
        assert!(c[2].rh_percent.is_sign_negative(), "named by its first row");
        assert_eq!(c[1].u_m_per_s, vec![0.01, 0.02, 0.03]);
        assert_eq!(c[1].dp_mbar, vec![1.5, 2.5, 3.0]);
        assert_eq!(c[2].dp_mbar, vec![5.0, 4.0]);
        let f = flow_consistency(&pts);
        assert_eq!(f.len(), 2);
        assert_eq!(
            (f[0].material.as_str(), f[1].material.as_str()),
            ("MGB", "SGB")
        );
    }

    #[test]
    fn rejects_too_few_points() {
        assert!(matches!(
            fit_umf(&[0.01, 0.02, 0.03], &[1.0, 2.0, 2.0]),
            Err(e) if e.to_string().contains("cannot fit: 3 points, at least 4 needed")
        ));
        assert!(matches!(
            fit_umf(&[0.03, 0.02, 0.01, 0.04], &[1.0, 2.0, 2.0, 2.0]),
            Err(e) if e.to_string().contains("cannot fit: velocities must be finite")
        ));
    }
}
