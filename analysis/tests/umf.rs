//! Checks of the U_mf analysis: synthetic kinks and the lab data against cases.md.

use lab_analysis::csv::read_pressure_drop;
use lab_analysis::umf::{fit_umf, group_pressure_drop};
use std::path::PathBuf;

/// A fixed sequence of pseudo-random numbers in [-1, 1) (SplitMix64).
fn noise(seed: u64, n: usize) -> Vec<f64> {
    let mut s = seed;
    (0..n)
        .map(|_| {
            s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = s;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^= z >> 31;
            2.0 * ((z >> 11) as f64 / (1u64 << 53) as f64) - 1.0
        })
        .collect()
}

#[test]
fn noisy_kink_is_recovered() {
    // dp = min(s u, P) + noise of +-0.2 mbar, for a range of kink positions.
    for (case, (slope, plateau)) in [(330.0, 20.0), (80.0, 20.5), (1800.0, 23.7), (1100.0, 20.2)]
        .into_iter()
        .enumerate()
    {
        let umf: f64 = plateau / slope;
        let u: Vec<f64> = (1..=16).map(|i| umf * 0.14 * i as f64).collect(); // up to 2.24 U_mf
        let e = noise(case as u64, u.len());
        let dp: Vec<f64> = u
            .iter()
            .zip(&e)
            .map(|(&u, e)| (slope * u).min(plateau) + 0.2 * e)
            .collect();
        let f = fit_umf(&u, &dp).unwrap();
        assert!(
            (f.umf_m_per_s / umf - 1.0).abs() < 0.02,
            "case {case}: {f:?} vs {umf}"
        );
        // The last fixed-bed point is the last one below the kink (u = 0.98 U_mf).
        assert_eq!(f.n_fixed, 7, "case {case}");
        assert!(f.consistent);
        assert!((f.plateau_mbar - plateau).abs() < 0.2);
    }
}

#[test]
fn mgb_umf_matches_scene_a_velocity() {
    // cases.md scene A: U0 = 2.2 Umf = 0.1417 m/s for MGB, i.e. Umf = 0.0644 m/s.
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../data/lab/umf_pressure_drop.csv");
    let curves = group_pressure_drop(&read_pressure_drop(&path).unwrap());
    let mgb: Vec<_> = curves.iter().filter(|c| c.material == "MGB").collect();
    assert_eq!(mgb.len(), 4);
    for c in mgb {
        let f = fit_umf(&c.u_m_per_s, &c.dp_mbar).unwrap();
        assert!(
            (f.umf_m_per_s / (0.1417 / 2.2) - 1.0).abs() < 0.10,
            "RH {}: {}",
            c.rh_percent,
            f.umf_m_per_s
        );
    }
}
