//! Statistical and reference checks of the charging-kinetics fit (physics.md 3.7).
//!
//! The random numbers come from a small seeded generator (SplitMix64 + Box-Muller)
//! defined here, so the tests are reproducible and need no extra dependency.

use lab_analysis::csv::read_charge_kinetics;
use lab_analysis::kinetics_fit::{
    fit_charging_curve, fit_group, group_charge_samples, ChargingCurveFit, FitFailure, Weighting,
};
use std::path::PathBuf;

/// SplitMix64 (Steele, Lea, Flood 2014) with Box-Muller normals.
struct Rng(u64);
impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in (0, 1).
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

/// The MGB sampling plan: three repeats at 2, 5, 13, 15 min, two at 30, one at 50 [s].
fn mgb_times_s() -> Vec<f64> {
    [
        2.0, 2.0, 2.0, 5.0, 5.0, 5.0, 13.0, 13.0, 13.0, 15.0, 15.0, 15.0, 30.0, 30.0, 50.0,
    ]
    .iter()
    .map(|m| 60.0 * m)
    .collect()
}

fn curve(q_eq: f64, tau: f64, t: f64) -> f64 {
    q_eq * (1.0 - (-t / tau).exp())
}

struct Coverage {
    within1: [usize; 2],
    within2: [usize; 2],
    max_z: [f64; 2],
    estimates: [Vec<f64>; 2],
    ses: [Vec<f64>; 2],
}

fn run_monte_carlo(
    n_sets: usize,
    seed: u64,
    truth: [f64; 2],
    t: &[f64],
    sigma: &[f64],
    weighted: bool,
) -> Coverage {
    let mut rng = Rng(seed);
    let mut c = Coverage {
        within1: [0; 2],
        within2: [0; 2],
        max_z: [0.0; 2],
        estimates: [Vec::new(), Vec::new()],
        ses: [Vec::new(), Vec::new()],
    };
    for set in 0..n_sets {
        let q: Vec<f64> = t
            .iter()
            .zip(sigma)
            .map(|(&t, &s)| curve(truth[0], truth[1], t) + s * rng.normal())
            .collect();
        let fit: ChargingCurveFit = fit_charging_curve(t, &q, weighted.then_some(sigma))
            .unwrap_or_else(|e| panic!("data set {set}: {e}"));
        let est = [fit.q_eq_uc_per_kg, fit.tau_s];
        let se = [fit.q_eq_se_uc_per_kg, fit.tau_se_s];
        for k in 0..2 {
            let z = (est[k] - truth[k]).abs() / se[k];
            assert!(se[k] > 0.0 && se[k].is_finite(), "set {set}: SE {se:?}");
            c.within1[k] += (z <= 1.0) as usize;
            c.within2[k] += (z <= 2.0) as usize;
            c.max_z[k] = c.max_z[k].max(z);
            c.estimates[k].push(est[k]);
            c.ses[k].push(se[k]);
        }
    }
    c
}

fn std_dev(x: &[f64]) -> f64 {
    let m = x.iter().sum::<f64>() / x.len() as f64;
    (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (x.len() - 1) as f64).sqrt()
}

/// Checks coverage and SE calibration over `n` data sets. With 13 degrees of freedom a
/// +-1 SE interval (Student t) covers ~66 %, +-2 SE ~93 %; binomial sd over 200 sets is
/// ~3.4 % and ~1.8 %, so the bands below are ~3 sd wide.
fn assert_calibrated(c: &Coverage, n: usize, what: &str) {
    for (k, name) in ["Q_eq", "tau"].iter().enumerate() {
        let f1 = c.within1[k] as f64 / n as f64;
        let f2 = c.within2[k] as f64 / n as f64;
        assert!(
            (0.56..=0.77).contains(&f1),
            "{what} {name}: +-1 SE coverage {f1}"
        );
        assert!(
            (0.87..=0.985).contains(&f2),
            "{what} {name}: +-2 SE coverage {f2}"
        );
        assert!(
            c.max_z[k] < 6.0,
            "{what} {name}: max |error|/SE {}",
            c.max_z[k]
        );
        // Brute force: the spread of the estimates over the data sets is what the
        // standard error claims to be (within the ~5 % precision of 200 sets, plus the
        // E[s] < sigma bias and nonlinearity).
        let mc = std_dev(&c.estimates[k]);
        let mean_se = c.ses[k].iter().sum::<f64>() / n as f64;
        let ratio = mean_se / mc;
        eprintln!(
            "{what} {name}: +-1 SE coverage {f1:.3}, +-2 SE {f2:.3}, max |z| {:.2}, mean SE / MC sd {ratio:.3}",
            c.max_z[k]
        );
        assert!(
            (0.82..=1.18).contains(&ratio),
            "{what} {name}: mean SE / MC sd = {ratio}"
        );
    }
}

#[test]
fn unweighted_fit_recovers_truth_within_standard_errors() {
    let t = mgb_times_s();
    let sigma = vec![0.015; t.len()]; // uC/kg, like the MGB dropped scatter
    let truth = [-0.22, 224.0];
    let n = 200;
    let c = run_monte_carlo(n, 20261214, truth, &t, &sigma, false);
    assert_calibrated(&c, n, "unweighted");
    // Unbiased to well within the Monte Carlo error.
    for (k, truth_k) in truth.iter().enumerate() {
        let mean = c.estimates[k].iter().sum::<f64>() / n as f64;
        let se_of_mean = std_dev(&c.estimates[k]) / (n as f64).sqrt();
        assert!(
            (mean - truth_k).abs() < 4.0 * se_of_mean,
            "bias {k}: {mean}"
        );
    }
}

#[test]
fn weighted_fit_is_calibrated_and_beats_unweighted_on_heteroscedastic_data() {
    // Error bars that vary tenfold across the points (as the wall samples' do).
    let t = mgb_times_s();
    let sigma: Vec<f64> = (0..t.len())
        .map(|i| 1.0 + 9.0 * ((i * 7) % 5) as f64 / 4.0)
        .collect();
    let truth = [-80.0, 250.0];
    let n = 200;
    let w = run_monte_carlo(n, 7, truth, &t, &sigma, true);
    assert_calibrated(&w, n, "weighted");
    // Same data (same seed) fitted unweighted: the weighted estimates must scatter less.
    let u = run_monte_carlo(n, 7, truth, &t, &sigma, false);
    for k in 0..2 {
        assert!(
            std_dev(&w.estimates[k]) < std_dev(&u.estimates[k]),
            "parameter {k}: weighted sd {} vs unweighted {}",
            std_dev(&w.estimates[k]),
            std_dev(&u.estimates[k])
        );
    }
}

#[test]
fn standard_errors_match_a_finite_difference_covariance() {
    // One noisy data set; recompute s^2 (J^T J)^-1 with a central-difference Jacobian at
    // the reported optimum, and check that the optimum is a minimum of the SSR.
    let t = mgb_times_s();
    let mut rng = Rng(99);
    let q: Vec<f64> = t
        .iter()
        .map(|&t| curve(-0.4, 180.0, t) + 0.02 * rng.normal())
        .collect();
    let f = fit_charging_curve(&t, &q, None).unwrap();
    let p = [f.q_eq_uc_per_kg, f.tau_s];
    let ssr = |p: [f64; 2]| -> f64 {
        t.iter()
            .zip(&q)
            .map(|(&t, &y)| (y - curve(p[0], p[1], t)).powi(2))
            .sum()
    };
    let h = [1e-6 * p[0].abs(), 1e-6 * p[1]];
    let mut jtj = [0.0; 4];
    for &ti in &t {
        let dq = (curve(p[0] + h[0], p[1], ti) - curve(p[0] - h[0], p[1], ti)) / (2.0 * h[0]);
        let dt = (curve(p[0], p[1] + h[1], ti) - curve(p[0], p[1] - h[1], ti)) / (2.0 * h[1]);
        jtj[0] += dq * dq;
        jtj[1] += dq * dt;
        jtj[3] += dt * dt;
    }
    jtj[2] = jtj[1];
    let det = jtj[0] * jtj[3] - jtj[1] * jtj[2];
    let s2 = ssr(p) / (t.len() - 2) as f64;
    let se_q = (s2 * jtj[3] / det).sqrt();
    let se_tau = (s2 * jtj[0] / det).sqrt();
    assert!(
        (se_q / f.q_eq_se_uc_per_kg - 1.0).abs() < 1e-6,
        "{se_q} vs {}",
        f.q_eq_se_uc_per_kg
    );
    assert!(
        (se_tau / f.tau_se_s - 1.0).abs() < 1e-6,
        "{se_tau} vs {}",
        f.tau_se_s
    );
    let corr = -s2 * jtj[1] / det / (se_q * se_tau);
    assert!((corr - f.correlation).abs() < 1e-6);
    for k in 0..2 {
        for sgn in [-1.0, 1.0] {
            let mut pk = p;
            pk[k] += sgn * 1e-3 * p[k].abs();
            assert!(ssr(pk) > ssr(p));
        }
    }
}

fn lab_csv() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../data/lab/charge_kinetics.csv")
}

#[test]
fn mgb_rh5_dropped_equilibrium_matches_cases_md() {
    // cases.md scene A: "0.222 is the measured dropped-particle equilibrium charge of MGB
    // at RH 5 %" (uC/kg, negative).
    let samples = read_charge_kinetics(&lab_csv()).unwrap();
    let groups = group_charge_samples(&samples);
    let g = groups
        .iter()
        .find(|g| {
            g.key.material == "MGB"
                && g.key.category == "dropped"
                && g.key.rh_percent == 5.0
                && g.key.u_over_umf == 2.2
        })
        .unwrap();
    let f = fit_group(g, Weighting::Unweighted).result.unwrap();
    assert!(
        (f.q_eq_uc_per_kg + 0.222).abs() < f.q_eq_se_uc_per_kg,
        "Q_eq {} ± {}",
        f.q_eq_uc_per_kg,
        f.q_eq_se_uc_per_kg
    );
}

#[test]
fn lab_series_copies_are_not_double_counted() {
    // data/lab/README.md: the MGB rh_sweep at RH 20 % and the velocity_sweep at 2.2 Umf
    // are the same experiments: 15 + 9 rows, the 9 velocity_sweep rows are copies.
    let samples = read_charge_kinetics(&lab_csv()).unwrap();
    let groups = group_charge_samples(&samples);
    for cat in ["dropped", "wall"] {
        let g = groups
            .iter()
            .find(|g| {
                g.key.material == "MGB"
                    && g.key.category == cat
                    && g.key.rh_percent == 20.0
                    && g.key.u_over_umf == 2.2
            })
            .unwrap();
        assert_eq!(
            (g.rows_read, g.samples.len(), g.duplicates_dropped),
            (24, 15, 9),
            "{cat}"
        );
        assert!(g.samples.iter().all(|s| s.series == "rh_sweep"));
    }
    let rows: usize = groups.iter().map(|g| g.rows_read).sum();
    assert_eq!(rows, samples.len());
}

#[test]
fn group_with_too_few_points_is_skipped_by_name() {
    let samples = read_charge_kinetics(&lab_csv()).unwrap();
    let mut g = group_charge_samples(&samples).remove(0);
    g.samples.truncate(2);
    let fit = fit_group(&g, Weighting::Unweighted);
    match fit.result {
        Err(FitFailure::Skipped(r)) => assert!(r.contains("2 point(s)"), "{r}"),
        other => panic!("expected a skip, got {other:?}"),
    }
}

#[test]
fn compact_table_groups_and_fits_like_the_samples() {
    // The CLI's path (rows read one line at a time into 48-byte rows, groups by sorting)
    // against the owned samples of `read_charge_kinetics` + `group_charge_samples`.
    use lab_analysis::kinetics_fit::fit_measurements;
    use lab_analysis::kinetics_table::{ChargeTable, Measurement};
    assert!(std::mem::size_of::<Measurement>() <= 48);
    let samples = read_charge_kinetics(&lab_csv()).unwrap();
    let groups = group_charge_samples(&samples);
    let table = ChargeTable::read(&lab_csv()).unwrap();
    assert_eq!(table.len(), samples.len());
    let grouped = table.into_groups();
    assert_eq!(grouped.groups.len(), groups.len());
    for (c, g) in grouped.groups.iter().zip(&groups) {
        assert_eq!(c.key, g.key);
        assert_eq!(c.series, g.series);
        assert_eq!(
            (c.rows_read, c.duplicates_dropped),
            (g.rows_read, g.duplicates_dropped)
        );
        let kept = grouped.kept(c);
        let lines: Vec<(u64, &str)> = kept
            .iter()
            .map(|m| (m.line, grouped.series_of(m)))
            .collect();
        let expected: Vec<(u64, &str)> = g
            .samples
            .iter()
            .map(|s| (s.line as u64, s.series.as_str()))
            .collect();
        assert_eq!(lines, expected, "{}", g.key);
        for w in [Weighting::Unweighted, Weighting::InstrumentError] {
            let (a, b) = (fit_measurements(kept, w), fit_group(g, w));
            assert_eq!(a.t_s, b.t_s);
            assert_eq!(a.charge_per_mass_uc_per_kg, b.charge_per_mass_uc_per_kg);
            assert_eq!(a.half_width_uc_per_kg, b.half_width_uc_per_kg);
            assert_eq!(format!("{:?}", a.result), format!("{:?}", b.result));
        }
    }
}
