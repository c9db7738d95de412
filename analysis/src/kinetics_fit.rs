//! Fit of the measured charging kinetics Q_m(t) = Q_eq (1 - exp(-t/tau)) (physics.md 3.7).
//!
//! # Groups and duplicates
//! One fit per (material, category, RH, u/Umf) group, to the charge per mass of every
//! repeat (Q_m [uC/kg] = charge_nC / sample_mass_g). Different series of the same group
//! are merged; rows that one series repeats from another are dropped: the data README
//! says the MGB rh_sweep at RH 20 % and the velocity_sweep at 2.2 Umf are the same
//! experiments (the CGB rh_sweep at RH 20 % and velocity_sweep at 2.0 Umf repeat rows the
//! same way). Precisely, a measurement is the tuple (time, charge, mass); within a group
//! the kept multiset is the union over series: each tuple is kept as many times as the
//! series that holds it most often holds it. So identical repeats *within* one series
//! (genuine repeats, cases.md: "Repeated points are separate rows") are all kept, and a
//! row copied into a second series is not counted twice.
//!
//! # Fit
//! Levenberg-Marquardt ([`crate::levenberg_marquardt`]) on p = (Q_eq, tau). Starting
//! values: tau from a scan of 400 log-spaced values between t_min/20 and 20 t_max with
//! Q_eq profiled out (for fixed tau the model is linear in Q_eq), compared with the
//! log-linear estimate (Q_eq from the mean at the latest time, tau from a fit of
//! ln(1 - Q/Q_eq) = -t/tau through the origin); LM starts from whichever has the smaller
//! chi2. A run that does not meet LM's convergence test, or whose J^T W J is singular at
//! the end, is reported as not converged, never printed as a result.
//!
//! # Standard errors
//! From the Jacobian J at the optimum (J_ik = df(t_i)/dp_k), n points, 2 parameters:
//! - unweighted (default): cov = s^2 (J^T J)^-1, s^2 = SSR / (n - 2);
//! - weighted by the instrument error (physics.md 3.7 half-widths h_i, w_i = 1/h_i^2):
//!   cov = (chi2_w / (n - 2)) (J^T W J)^-1 with chi2_w = sum w_i r_i^2. The weights set
//!   only the *relative* precision of the points; the overall scale comes from the scatter
//!   (the half-widths are accuracy bounds, not standard deviations, and the repeat scatter
//!   of the dropped samples is far larger than them). The reduced chi2_w/(n - 2) is
//!   reported so that this can be judged.
//!
//! SE(Q_eq) = sqrt(cov_00), SE(tau) = sqrt(cov_11), t_eq = 5 tau, SE(t_eq) = 5 SE(tau).

use crate::csv::{ChargeRow, ChargeSample};
use crate::instrument_error::charge_per_mass_half_width;
use crate::kinetics_table::{ChargeTable, Measurement};
use crate::levenberg_marquardt::{chi_squared, invert_spd, levenberg_marquardt, LmOptions, Model};

/// Identifies one kinetics experiment: the conditions every repeat shares.
#[derive(Debug, Clone, PartialEq)]
pub struct GroupKey {
    pub material: String,
    /// "dropped" or "wall".
    pub category: String,
    /// Relative humidity [%].
    pub rh_percent: f64,
    /// Superficial velocity over minimum fluidization velocity [-].
    pub u_over_umf: f64,
}

impl std::fmt::Display for GroupKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} {} RH {} % u/Umf {}",
            self.material, self.category, self.rh_percent, self.u_over_umf
        )
    }
}

/// The deduplicated samples of one group.
#[derive(Debug, Clone)]
pub struct KineticsGroup {
    pub key: GroupKey,
    /// Samples kept (file order).
    pub samples: Vec<ChargeSample>,
    /// Names of the series merged into this group (first-appearance order).
    pub series: Vec<String>,
    /// Rows of the file in this group before deduplication.
    pub rows_read: usize,
    /// Rows dropped as copies of a row of another series.
    pub duplicates_dropped: usize,
}

/// Splits samples into (material, category, RH, u/Umf) groups, merging series and
/// dropping cross-series duplicates (module doc). Groups are ordered by material in order
/// of first appearance, then category, RH and u/Umf ascending.
pub fn group_charge_samples(samples: &[ChargeSample]) -> Vec<KineticsGroup> {
    // The one grouping rule is `ChargeTable`'s; rows are numbered by their position here
    // (the slice order is the file order).
    let mut table = ChargeTable::default();
    for (i, s) in samples.iter().enumerate() {
        let row = ChargeRow {
            line: i,
            ..s.map_labels(String::as_str)
        };
        table.push(&row);
    }
    let grouped = table.into_groups();
    grouped
        .groups
        .iter()
        .map(|g| KineticsGroup {
            key: g.key.clone(),
            samples: grouped
                .kept(g)
                .iter()
                .map(|m| samples[m.line as usize].clone())
                .collect(),
            series: g.series.clone(),
            rows_read: g.rows_read,
            duplicates_dropped: g.duplicates_dropped,
        })
        .collect()
}

/// How the points are weighted in the fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Weighting {
    /// Every point weight 1 (default).
    Unweighted,
    /// w_i = 1 / h_i^2 with h_i the instrument half-width of physics.md 3.7.
    InstrumentError,
}

/// A converged fit of Q_m(t) = Q_eq (1 - exp(-t/tau)).
#[derive(Debug, Clone)]
pub struct ChargingCurveFit {
    /// Equilibrium charge per mass Q_eq [uC/kg] and its standard error.
    pub q_eq_uc_per_kg: f64,
    pub q_eq_se_uc_per_kg: f64,
    /// Relaxation time tau [s] and its standard error.
    pub tau_s: f64,
    pub tau_se_s: f64,
    /// Correlation coefficient of the Q_eq and tau estimates [-].
    pub correlation: f64,
    /// Number of points fitted.
    pub n_points: usize,
    /// Unweighted RMS residual sqrt(SSR / n) [uC/kg].
    pub residual_rms_uc_per_kg: f64,
    /// chi2 / (n - 2) of the minimised objective (unweighted: s^2 in (uC/kg)^2).
    pub reduced_chi2: f64,
    /// LM iterations and its stop reason.
    pub iterations: usize,
    pub stop_reason: String,
    /// Cautions on the result (e.g. plateau not reached in the data).
    pub warnings: Vec<String>,
}

impl ChargingCurveFit {
    /// tau [min].
    pub fn tau_min(&self) -> f64 {
        self.tau_s / 60.0
    }
    /// SE of tau [min].
    pub fn tau_se_min(&self) -> f64 {
        self.tau_se_s / 60.0
    }
    /// Time to equilibrium t_eq = 5 tau [s] (physics.md 3.7).
    pub fn t_eq_s(&self) -> f64 {
        5.0 * self.tau_s
    }
    /// SE of t_eq [s].
    pub fn t_eq_se_s(&self) -> f64 {
        5.0 * self.tau_se_s
    }
    /// Q_m of the fitted curve at t [s], in uC/kg.
    pub fn charge_per_mass_at(&self, t_s: f64) -> f64 {
        self.q_eq_uc_per_kg * (1.0 - (-t_s / self.tau_s).exp())
    }
}

/// Why a group has no result.
#[derive(Debug, Clone, PartialEq)]
pub enum FitFailure {
    /// Not enough information in the data (too few points or times, unusable weights).
    Skipped(String),
    /// LM did not converge, or the parameters are not determined at the optimum.
    NotConverged(String),
}

impl std::fmt::Display for FitFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FitFailure::Skipped(r) => write!(f, "skipped: {r}"),
            FitFailure::NotConverged(r) => write!(f, "not converged: {r}"),
        }
    }
}

/// The model Q_eq (1 - exp(-t/tau)), p = (Q_eq, tau), tau > 0.
struct ChargingCurve;

impl Model for ChargingCurve {
    fn n_params(&self) -> usize {
        2
    }
    fn eval(&self, t: f64, p: &[f64], grad: &mut [f64]) -> Option<f64> {
        let (q_eq, tau) = (p[0], p[1]);
        if !(tau.is_finite() && tau > 0.0) {
            return None;
        }
        let e = (-t / tau).exp();
        grad[0] = 1.0 - e;
        grad[1] = -q_eq * e * t / (tau * tau);
        Some(q_eq * (1.0 - e))
    }
}

/// Q_eq minimising chi2 for fixed tau (the model is linear in Q_eq).
fn profiled_q_eq(t: &[f64], q: &[f64], w: &[f64], tau: f64) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..t.len() {
        let f = 1.0 - (-t[i] / tau).exp();
        num += w[i] * f * q[i];
        den += w[i] * f * f;
    }
    if den > 0.0 {
        num / den
    } else {
        0.0
    }
}

/// Log-linear starting estimate (Q_eq from the latest time, tau from ln(1 - Q/Q_eq)).
fn log_linear_start(t: &[f64], q: &[f64]) -> Option<[f64; 2]> {
    let t_max = t.iter().copied().fold(f64::MIN, f64::max);
    let late: Vec<f64> = (0..t.len())
        .filter(|&i| t[i] == t_max)
        .map(|i| q[i])
        .collect();
    let q_eq = late.iter().sum::<f64>() / late.len() as f64;
    if q_eq == 0.0 {
        return None;
    }
    let (mut stt, mut sty) = (0.0, 0.0);
    for i in 0..t.len() {
        let ratio = q[i] / q_eq;
        if t[i] > 0.0 && ratio > 0.0 && ratio < 0.95 {
            stt += t[i] * t[i];
            sty += t[i] * (1.0 - ratio).ln();
        }
    }
    (sty < 0.0).then(|| [q_eq, -stt / sty])
}

/// Fits Q_m(t) = Q_eq (1 - exp(-t/tau)) to points (t_s [s], q [uC/kg]); `half_widths`
/// (same length, uC/kg) switches on instrument-error weighting (module doc).
pub fn fit_charging_curve(
    t_s: &[f64],
    q: &[f64],
    half_widths: Option<&[f64]>,
) -> Result<ChargingCurveFit, FitFailure> {
    let n = t_s.len();
    if q.len() != n || half_widths.is_some_and(|h| h.len() != n) {
        return Err(FitFailure::Skipped(
            "times, charges and error bars differ in length".into(),
        ));
    }
    if n < 3 {
        return Err(FitFailure::Skipped(format!(
            "{n} point(s), at least 3 needed for 2 parameters and a standard error"
        )));
    }
    if t_s.iter().chain(q).any(|v| !v.is_finite()) {
        return Err(FitFailure::Skipped("non-finite time or charge".into()));
    }
    let mut times: Vec<f64> = t_s.iter().copied().filter(|&t| t > 0.0).collect();
    times.sort_by(f64::total_cmp);
    times.dedup();
    if times.len() < 2 {
        return Err(FitFailure::Skipped(format!(
            "{} distinct fluidization time(s) > 0, at least 2 needed to separate Q_eq and tau",
            times.len()
        )));
    }
    let w: Vec<f64> = match half_widths {
        None => vec![1.0; n],
        Some(h) => {
            if h.iter().any(|&h| !(h.is_finite() && h > 0.0)) {
                return Err(FitFailure::Skipped(
                    "an instrument error bar is zero or unbounded (mass <= 0.1 g)".into(),
                ));
            }
            h.iter().map(|h| 1.0 / (h * h)).collect()
        }
    };
    let (t_min, t_max) = (times[0], times[times.len() - 1]);

    // Starting values: profiled scan over tau, and the log-linear estimate.
    let model = ChargingCurve;
    let mut best: Option<([f64; 2], f64)> = None;
    let n_scan = 400;
    let (lo, hi) = ((t_min / 20.0).ln(), (20.0 * t_max).ln());
    let mut candidates: Vec<[f64; 2]> = (0..n_scan)
        .map(|k| {
            let tau = (lo + (hi - lo) * k as f64 / (n_scan - 1) as f64).exp();
            [profiled_q_eq(t_s, q, &w, tau), tau]
        })
        .collect();
    candidates.extend(log_linear_start(t_s, q));
    for c in candidates {
        if let Some(chi2) = chi_squared(&model, t_s, q, &w, &c) {
            if best.is_none_or(|(_, b)| chi2 < b) {
                best = Some((c, chi2));
            }
        }
    }
    let Some((start, _)) = best else {
        return Err(FitFailure::NotConverged("no valid starting point".into()));
    };

    let lm = levenberg_marquardt(&model, t_s, q, &w, &start, &LmOptions::default());
    if !lm.converged {
        return Err(FitFailure::NotConverged(format!(
            "{} after {} iterations (Q_eq {:.4e}, tau {:.4e} s)",
            lm.stop_reason, lm.iterations, lm.params[0], lm.params[1]
        )));
    }
    let dof = (n - 2) as f64;
    let reduced_chi2 = lm.chi2 / dof;
    let Some(inv) = invert_spd(&lm.jtwj, 2) else {
        return Err(FitFailure::NotConverged(format!(
            "J^T W J singular at the optimum (tau {:.4e} s): Q_eq and tau are not both determined by these times",
            lm.params[1]
        )));
    };
    let cov: Vec<f64> = inv.iter().map(|c| c * reduced_chi2).collect();
    let (q_eq, tau) = (lm.params[0], lm.params[1]);
    let (se_q, se_tau) = (cov[0].sqrt(), cov[3].sqrt());
    let correlation = if se_q > 0.0 && se_tau > 0.0 {
        cov[1] / (se_q * se_tau)
    } else {
        0.0
    };
    let ssr: f64 = (0..n)
        .map(|i| {
            let r = q[i] - q_eq * (1.0 - (-t_s[i] / tau).exp());
            r * r
        })
        .sum();
    let mut warnings = Vec::new();
    if tau > t_max {
        warnings.push(format!(
            "tau {:.3} min > latest time {:.3} min: plateau not reached, Q_eq is an extrapolation",
            tau / 60.0,
            t_max / 60.0
        ));
    }
    if tau < t_min / 3.0 {
        warnings.push(format!(
            "tau {:.3} min < earliest time / 3: charged before the first sample, tau poorly determined",
            tau / 60.0
        ));
    }
    if se_tau > tau || se_q > q_eq.abs() {
        warnings.push("a standard error exceeds its estimate".into());
    }
    Ok(ChargingCurveFit {
        q_eq_uc_per_kg: q_eq,
        q_eq_se_uc_per_kg: se_q,
        tau_s: tau,
        tau_se_s: se_tau,
        correlation,
        n_points: n,
        residual_rms_uc_per_kg: (ssr / n as f64).sqrt(),
        reduced_chi2,
        iterations: lm.iterations,
        stop_reason: lm.stop_reason,
        warnings,
    })
}

/// The fit of one group: its points, error bars and result.
#[derive(Debug, Clone)]
pub struct GroupFit {
    pub group: KineticsGroup,
    /// Fluidization times [s], charges per mass [uC/kg] and instrument half-widths
    /// [uC/kg] (`None` where unbounded) of the kept samples.
    pub t_s: Vec<f64>,
    pub charge_per_mass_uc_per_kg: Vec<f64>,
    pub half_width_uc_per_kg: Vec<Option<f64>>,
    pub weighting: Weighting,
    pub result: Result<ChargingCurveFit, FitFailure>,
}

/// Fits one group (times converted from minutes to seconds).
pub fn fit_group(group: &KineticsGroup, weighting: Weighting) -> GroupFit {
    let p = fit_points(
        group
            .samples
            .iter()
            .map(|s| (s.fluidization_time_min, s.charge_nc, s.sample_mass_g)),
        weighting,
    );
    GroupFit {
        group: group.clone(),
        t_s: p.t_s,
        charge_per_mass_uc_per_kg: p.charge_per_mass_uc_per_kg,
        half_width_uc_per_kg: p.half_width_uc_per_kg,
        weighting,
        result: p.result,
    }
}

/// The fit of one group's points, with the points (the fields of [`GroupFit`] without
/// the group's samples).
#[derive(Debug, Clone)]
pub struct PointsFit {
    pub t_s: Vec<f64>,
    pub charge_per_mass_uc_per_kg: Vec<f64>,
    pub half_width_uc_per_kg: Vec<Option<f64>>,
    pub weighting: Weighting,
    pub result: Result<ChargingCurveFit, FitFailure>,
}

/// Fits the kept rows of a group of a `GroupedCharges` (as [`fit_group`]).
pub fn fit_measurements(rows: &[Measurement], weighting: Weighting) -> PointsFit {
    fit_points(
        rows.iter()
            .map(|m| (m.fluidization_time_min, m.charge_nc, m.sample_mass_g)),
        weighting,
    )
}

/// Fits points given as (time [min], charge [nC], mass [g]).
fn fit_points(
    points: impl ExactSizeIterator<Item = (f64, f64, f64)>,
    weighting: Weighting,
) -> PointsFit {
    let n = points.len();
    let (mut t_s, mut q, mut h) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    for (t_min, charge_nc, mass_g) in points {
        t_s.push(60.0 * t_min);
        q.push(charge_nc / mass_g);
        h.push(charge_per_mass_half_width(charge_nc, mass_g));
    }
    let result = match weighting {
        Weighting::Unweighted => fit_charging_curve(&t_s, &q, None),
        Weighting::InstrumentError => match h.iter().copied().collect::<Option<Vec<f64>>>() {
            Some(hw) => fit_charging_curve(&t_s, &q, Some(&hw)),
            None => Err(FitFailure::Skipped(
                "a sample of mass <= 0.1 g has an unbounded instrument error bar".into(),
            )),
        },
    };
    PointsFit {
        t_s,
        charge_per_mass_uc_per_kg: q,
        half_width_uc_per_kg: h,
        weighting,
        result,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    fn sample(series: &str, t: f64, q: f64, m: f64) -> ChargeSample {
        ChargeSample {
            material: "MGB".into(),
            category: "wall".into(),
            rh_percent: 20.0,
            u_over_umf: 2.2,
            fluidization_time_min: t,
            charge_nc: q,
            sample_mass_g: m,
            series: series.into(),
            line: 0,
        }
    }

    /// The grouping before `ChargeTable` (hash maps of every tuple per series and group).
    fn group_with_hash_maps(samples: &[ChargeSample]) -> Vec<KineticsGroup> {
        let mut material_order: Vec<&str> = Vec::new();
        let mut groups: Vec<KineticsGroup> = Vec::new();
        // Per group: counts of each measurement tuple per series, and counts kept.
        type Tuple = (u64, u64, u64);
        let mut seen: Vec<HashMap<(String, Tuple), usize>> = Vec::new();
        let mut kept: Vec<HashMap<Tuple, usize>> = Vec::new();
        for s in samples {
            if !material_order.contains(&s.material.as_str()) {
                material_order.push(&s.material);
            }
            let key = GroupKey {
                material: s.material.clone(),
                category: s.category.clone(),
                rh_percent: s.rh_percent,
                u_over_umf: s.u_over_umf,
            };
            let gi = match groups.iter().position(|g| g.key == key) {
                Some(i) => i,
                None => {
                    groups.push(KineticsGroup {
                        key,
                        samples: Vec::new(),
                        series: Vec::new(),
                        rows_read: 0,
                        duplicates_dropped: 0,
                    });
                    seen.push(HashMap::new());
                    kept.push(HashMap::new());
                    groups.len() - 1
                }
            };
            let g = &mut groups[gi];
            g.rows_read += 1;
            if !g.series.contains(&s.series) {
                g.series.push(s.series.clone());
            }
            let tuple = (
                s.fluidization_time_min.to_bits(),
                s.charge_nc.to_bits(),
                s.sample_mass_g.to_bits(),
            );
            let in_series = seen[gi].entry((s.series.clone(), tuple)).or_insert(0);
            *in_series += 1;
            let k = kept[gi].entry(tuple).or_insert(0);
            if *in_series > *k {
                *k += 1;
                g.samples.push(s.clone());
            } else {
                g.duplicates_dropped += 1;
            }
        }
        let order = |m: &str| material_order.iter().position(|x| *x == m).unwrap_or(0);
        groups.sort_by(|a, b| {
            order(&a.key.material)
                .cmp(&order(&b.key.material))
                .then_with(|| a.key.category.cmp(&b.key.category))
                .then_with(|| a.key.rh_percent.total_cmp(&b.key.rh_percent))
                .then_with(|| a.key.u_over_umf.total_cmp(&b.key.u_over_umf))
        });
        groups
    }

    #[test]
    fn grouping_by_sorting_keeps_exactly_the_rows_of_the_hash_map_rule() {
        // Pseudo-random rows from few values, so that groups interleave, tuples repeat
        // within and across series, and RH 0 appears as -0 too.
        let mut state = 3u64;
        let mut next = |n: u64| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 33) % n
        };
        let mut rows = Vec::new();
        for i in 0..3000 {
            let mut s = sample(["rh", "vel", "extra"][next(3) as usize], 0.0, 0.0, 0.0);
            s.material = ["MGB", "SGB", "CB"][next(3) as usize].into();
            s.category = ["wall", "dropped"][next(2) as usize].into();
            s.rh_percent = [0.0, -0.0, 20.0][next(3) as usize];
            s.u_over_umf = [2.2, 1.9][next(2) as usize];
            s.fluidization_time_min = [2.0, 5.0, 13.0][next(3) as usize];
            s.charge_nc = [-4.0, -75.0][next(2) as usize];
            s.sample_mass_g = [0.4, 1.4][next(2) as usize];
            s.line = i + 2;
            rows.push(s);
        }
        let (new, old) = (group_charge_samples(&rows), group_with_hash_maps(&rows));
        assert_eq!(new.len(), old.len());
        let mut dropped = 0;
        for (a, b) in new.iter().zip(&old) {
            assert_eq!(a.key, b.key);
            assert_eq!(a.key.rh_percent.to_bits(), b.key.rh_percent.to_bits());
            assert_eq!(a.series, b.series);
            assert_eq!(
                (a.rows_read, a.duplicates_dropped),
                (b.rows_read, b.duplicates_dropped)
            );
            assert_eq!(a.samples, b.samples, "{}", a.key);
            dropped += a.duplicates_dropped;
        }
        assert!(
            dropped > 100 && new.len() == 24,
            "{dropped} dropped, {} groups",
            new.len()
        );
    }

    #[test]
    fn cross_series_copies_are_dropped_within_series_repeats_kept() {
        let rows = vec![
            sample("rh", 2.0, -4.0, 0.4),
            sample("rh", 2.0, -4.0, 0.4), // a genuine repeat in the same series
            sample("rh", 5.0, -75.0, 1.4),
            sample("vel", 2.0, -4.0, 0.4),  // copy of one of the above
            sample("vel", 5.0, -75.0, 1.4), // copy
            sample("vel", 5.0, -75.0, 1.4), // a second one: more than rh holds -> kept
            sample("vel", 13.0, -133.0, 2.3), // only in vel: kept
        ];
        let g = group_charge_samples(&rows);
        assert_eq!(g.len(), 1);
        assert_eq!(g[0].rows_read, 7);
        assert_eq!(g[0].duplicates_dropped, 2);
        assert_eq!(g[0].samples.len(), 5);
        assert_eq!(g[0].series, vec!["rh".to_string(), "vel".to_string()]);
        let count = |t: f64| {
            g[0].samples
                .iter()
                .filter(|s| s.fluidization_time_min == t)
                .count()
        };
        assert_eq!((count(2.0), count(5.0), count(13.0)), (2, 2, 1));
    }

    #[test]
    fn exact_data_gives_exact_parameters_and_zero_errors() {
        let t: Vec<f64> = [60.0, 120.0, 300.0, 600.0, 1800.0].to_vec();
        let q: Vec<f64> = t
            .iter()
            .map(|t| -0.4 * (1.0 - (-t / 200.0_f64).exp()))
            .collect();
        let f = fit_charging_curve(&t, &q, None).unwrap();
        assert!((f.q_eq_uc_per_kg + 0.4).abs() < 1e-10, "{f:?}");
        assert!((f.tau_s - 200.0).abs() < 1e-7, "{f:?}");
        assert!(f.q_eq_se_uc_per_kg < 1e-8 && f.tau_se_s < 1e-5);
        assert!((f.t_eq_s() - 1000.0).abs() < 1e-6);
    }

    #[test]
    fn too_little_data_is_skipped_with_a_reason() {
        let e = fit_charging_curve(&[60.0, 120.0], &[1.0, 2.0], None).unwrap_err();
        assert!(
            matches!(&e, FitFailure::Skipped(r) if r.contains("at least 3")),
            "{e}"
        );
        let e = fit_charging_curve(&[60.0, 60.0, 60.0], &[1.0, 2.0, 1.5], None).unwrap_err();
        assert!(
            matches!(&e, FitFailure::Skipped(r) if r.contains("distinct")),
            "{e}"
        );
    }

    #[test]
    fn undetermined_tau_is_reported_not_printed() {
        // No charge at all: Q_eq = 0 fits exactly and tau has no influence (the tau column
        // of J vanishes), so the fit must be refused, not printed with a made-up tau.
        let t = [60.0, 120.0, 300.0, 600.0];
        let e = fit_charging_curve(&t, &[0.0; 4], None).unwrap_err();
        assert!(
            matches!(&e, FitFailure::NotConverged(r) if r.contains("singular")),
            "{e}"
        );
    }

    #[test]
    fn data_that_never_saturates_is_flagged() {
        // A straight line through the origin: the best fit sends tau far past the data;
        // it must be reported (not converged / singular, or a warning), never silently.
        let t = [60.0, 120.0, 180.0, 240.0, 300.0];
        let q: Vec<f64> = t.iter().map(|t| 1e-3 * t).collect();
        match fit_charging_curve(&t, &q, None) {
            Ok(f) => assert!(!f.warnings.is_empty(), "{f:?}"),
            Err(e) => assert!(matches!(e, FitFailure::NotConverged(_)), "{e}"),
        }
    }
}
