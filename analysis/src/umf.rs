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

use crate::csv::PressureDropPoint;
use crate::error::AnalysisError;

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
/// RH ascending within a material.
pub fn group_pressure_drop(points: &[PressureDropPoint]) -> Vec<PressureDropCurve> {
    let mut materials: Vec<&str> = Vec::new();
    let mut curves: Vec<PressureDropCurve> = Vec::new();
    for p in points {
        if !materials.contains(&p.material.as_str()) {
            materials.push(&p.material);
        }
        let i = match curves
            .iter()
            .position(|c| c.material == p.material && c.rh_percent == p.rh_percent)
        {
            Some(i) => i,
            None => {
                curves.push(PressureDropCurve {
                    material: p.material.clone(),
                    rh_percent: p.rh_percent,
                    u_m_per_s: Vec::new(),
                    dp_mbar: Vec::new(),
                });
                curves.len() - 1
            }
        };
        curves[i].u_m_per_s.push(p.u_superficial_m_per_s);
        curves[i].dp_mbar.push(p.dp_mbar);
    }
    for c in &mut curves {
        let mut idx: Vec<usize> = (0..c.u_m_per_s.len()).collect();
        idx.sort_by(|&a, &b| c.u_m_per_s[a].total_cmp(&c.u_m_per_s[b]));
        c.u_m_per_s = idx.iter().map(|&i| c.u_m_per_s[i]).collect();
        c.dp_mbar = idx.iter().map(|&i| c.dp_mbar[i]).collect();
    }
    let order = |m: &str| materials.iter().position(|x| *x == m).unwrap_or(0);
    curves.sort_by(|a, b| {
        order(&a.material)
            .cmp(&order(&b.material))
            .then(a.rh_percent.total_cmp(&b.rh_percent))
    });
    curves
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
    let mut best: Option<(f64, UmfFit)> = None;
    for k in 2..=n - 2 {
        let (suu, sud) = (0..k).fold((0.0, 0.0), |(a, b), i| (a + u[i] * u[i], b + u[i] * dp[i]));
        let slope = sud / suu;
        let sse_fixed: f64 = (0..k).map(|i| (dp[i] - slope * u[i]).powi(2)).sum();
        let plateau = dp[k..].iter().sum::<f64>() / (n - k) as f64;
        let sse_plateau: f64 = dp[k..].iter().map(|d| (d - plateau).powi(2)).sum();
        let total = sse_fixed + sse_plateau;
        if slope <= 0.0 || best.as_ref().is_some_and(|(b, _)| total >= *b) {
            continue;
        }
        let umf = plateau / slope;
        best = Some((
            total,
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
        ));
    }
    best.map(|(_, f)| f).ok_or_else(|| {
        AnalysisError::BadFitInput("no split gives a positive fixed-bed slope".into())
    })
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
    for p in points {
        if p.flow_nm3_per_h <= 0.0 || p.flow_m3_per_s <= 0.0 {
            continue;
        }
        let factor = p.flow_m3_per_s / (p.flow_nm3_per_h / 3600.0);
        let dev = (p.u_superficial_m_per_s / (p.flow_m3_per_s / area) - 1.0).abs();
        match out.iter_mut().find(|c| c.material == p.material) {
            Some(c) => {
                c.factor_min = c.factor_min.min(factor);
                c.factor_max = c.factor_max.max(factor);
                c.max_u_deviation = c.max_u_deviation.max(dev);
            }
            None => out.push(FlowConsistency {
                material: p.material.clone(),
                factor_min: factor,
                factor_max: factor,
                max_u_deviation: dev,
            }),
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

    #[test]
    fn rejects_too_few_points() {
        assert!(fit_umf(&[0.01, 0.02, 0.03], &[1.0, 2.0, 2.0]).is_err());
        assert!(fit_umf(&[0.03, 0.02, 0.01, 0.04], &[1.0, 2.0, 2.0, 2.0]).is_err());
    }
}
