//! `tribobed umf`: minimum fluidization velocity per material and RH from the
//! pressure-drop curves, beside the Wen-Yu and Thonglimp correlations (physics.md 1.8).
//!
//! The measured U_mf is the intersection of the fixed-bed line through the origin and the
//! fluidized plateau, with the split between the two chosen to minimise the total squared
//! error (`lab_analysis::umf`). Prints a table, writes `umf.csv` into the
//! output folder and, with `--plot`, one PNG per (material, RH): dp against u, the two
//! fitted lines and the correlations' U_mf marked.

use anyhow::{Context, Result};
use atomic_write::csv_file;
use lab_analysis::csv::read_pressure_drop;
use lab_analysis::umf::{
    bed_weight_per_area_mbar, fit_umf, flow_consistency, group_pressure_drop, PressureDropCurve,
    UmfFit,
};
use lab_analysis::umf_correlations::{archimedes_number, UmfCorrelation};
use materials::{air, powder as material, Powder};
use std::fmt::Write as _;
use std::path::PathBuf;

/// Which particle diameter the correlations use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Diameter {
    /// Sauter mean diameter d32 (cases.md), the usual choice for Ergun-type correlations.
    Sauter,
    /// Median diameter d50 (cases.md).
    D50,
}

/// Arguments of `tribobed umf`.
#[derive(clap::Args)]
pub struct Args {
    /// Pressure-drop CSV (columns: material, rh_percent, flow_nm3_per_h, flow_m3_per_s,
    /// u_superficial_m_per_s, dp_mbar), e.g. data/lab/umf_pressure_drop.csv.
    pub csv: PathBuf,
    /// Output folder for umf.csv and the PNGs (created if missing).
    #[arg(long, value_name = "DIR", default_value = "out/umf")]
    pub out: PathBuf,
    /// Also write one PNG per (material, RH): dp vs u, fitted lines, correlations' U_mf.
    #[arg(long)]
    pub plot: bool,
    /// Particle diameter used in the correlations (materials table of cases.md).
    #[arg(long, value_enum, default_value_t = Diameter::Sauter)]
    pub diameter: Diameter,
    /// Gas density rho_g [kg/m^3] in the correlations.
    #[arg(long, default_value_t = air::DENSITY)]
    pub rho_g: f64,
    /// Gas viscosity mu_g [Pa s] in the correlations.
    #[arg(long, default_value_t = air::VISCOSITY)]
    pub mu_g: f64,
}

/// U_mf of both correlations for a material, with the diameter used.
struct Correlated {
    d_m: f64,
    archimedes: f64,
    wen_yu: f64,
    thonglimp: f64,
}

fn correlate(m: &Powder, args: &Args) -> Correlated {
    let d_m = match args.diameter {
        Diameter::Sauter => m.d_sauter,
        Diameter::D50 => m.d50,
    };
    let rho_s = m.density;
    Correlated {
        d_m,
        archimedes: archimedes_number(args.rho_g, rho_s, d_m, args.mu_g),
        wen_yu: UmfCorrelation::WenYu.u_mf(args.rho_g, rho_s, d_m, args.mu_g),
        thonglimp: UmfCorrelation::Thonglimp.u_mf(args.rho_g, rho_s, d_m, args.mu_g),
    }
}

/// Runs the subcommand.
pub fn exec(args: Args) -> Result<()> {
    anyhow::ensure!(
        args.rho_g > 0.0 && args.mu_g > 0.0,
        "--rho-g and --mu-g must be > 0"
    );
    let points = read_pressure_drop(&args.csv)?;
    let curves = group_pressure_drop(&points);
    let w_over_a = bed_weight_per_area_mbar();
    let d_name = match args.diameter {
        Diameter::Sauter => "d_Sauter",
        Diameter::D50 => "d50",
    };

    let mut table = String::new();
    writeln!(
        table,
        "umf: {} ({} rows, {} curves); U_mf = plateau / fixed-bed slope, split minimising the total squared error",
        args.csv.display(),
        points.len(),
        curves.len()
    )?;
    writeln!(
        table,
        "correlations (physics.md 1.8) with {d_name}, rho_g {} kg/m^3, mu_g {:e} Pa s; bed m g / S = {:.2} mbar",
        args.rho_g, args.mu_g, w_over_a
    )?;
    writeln!(
        table,
        "{:<8} {:>4} {:>9} {:>12} {:>13} {:>11} {:>9} {:>12} {:>12} {:>11} {:>10}  notes",
        "material",
        "RH%",
        "fixed+pl",
        "s[mbar s/m]",
        "plateau[mbar]",
        "plateau/W/A",
        "rms[mbar]",
        "U_mf [m/s]",
        "Wen-Yu[m/s]",
        "Thongl[m/s]",
        "meas/WY"
    )?;
    // Rows of umf.csv, written once the table is printed.
    let mut rows: Vec<Vec<String>> = vec![[
        "material",
        "rh_percent",
        "n_points",
        "n_fixed",
        "n_plateau",
        "slope_mbar_s_per_m",
        "plateau_mbar",
        "plateau_over_bed_weight",
        "rms_fixed_mbar",
        "rms_plateau_mbar",
        "umf_m_per_s",
        "split_consistent",
        "diameter_kind",
        "diameter_m",
        "archimedes",
        "umf_wen_yu_m_per_s",
        "umf_thonglimp_m_per_s",
        "status",
    ]
    .map(String::from)
    .to_vec()];
    let mut fitted: Vec<(&PressureDropCurve, UmfFit, Option<Correlated>)> = Vec::new();
    for c in &curves {
        let corr = material(&c.material).map(|m| correlate(m, &args));
        let (wy, th, ratio) = match &corr {
            Some(k) => (
                format!("{:.5}", k.wen_yu),
                format!("{:.5}", k.thonglimp),
                k.wen_yu,
            ),
            None => ("-".into(), "-".into(), f64::NAN),
        };
        let corr_fields: Vec<String> = std::iter::once(d_name.to_string())
            .chain(match &corr {
                Some(k) => [k.d_m, k.archimedes, k.wen_yu, k.thonglimp].map(|x| x.to_string()),
                None => Default::default(),
            })
            .collect();
        match fit_umf(&c.u_m_per_s, &c.dp_mbar) {
            Ok(f) => {
                let mut notes = Vec::new();
                if !f.consistent {
                    notes.push("U_mf outside the split interval".to_string());
                }
                if corr.is_none() {
                    notes.push("material not in cases.md: no correlation".to_string());
                }
                // The fit's numbers, in the order of the table and of umf.csv.
                let fit_values = [
                    f.slope_mbar_s_per_m,
                    f.plateau_mbar,
                    f.plateau_mbar / w_over_a,
                    f.rms_fixed_mbar,
                    f.rms_plateau_mbar,
                    f.umf_m_per_s,
                ];
                let [slope, plateau, plateau_ratio, rms_fixed, rms_plateau, umf] = fit_values;
                writeln!(
                    table,
                    "{:<8} {:>4} {:>9} {slope:>12.1} {plateau:>13.2} {plateau_ratio:>11.3} {rms_fixed:>4.2}/{rms_plateau:<4.2} {umf:>12.5} {wy:>12} {th:>11} {:>10.3}  {}",
                    c.material,
                    c.rh_percent,
                    format!("{}+{}", f.n_fixed, f.n_plateau),
                    umf / ratio,
                    notes.join("; ")
                )?;
                let mut row = vec![
                    c.material.clone(),
                    c.rh_percent.to_string(),
                    c.u_m_per_s.len().to_string(),
                    f.n_fixed.to_string(),
                    f.n_plateau.to_string(),
                ];
                row.extend(fit_values.map(|x| x.to_string()));
                row.push(f.consistent.to_string());
                row.extend(corr_fields);
                row.push("ok".into());
                rows.push(row);
                fitted.push((c, f, corr));
            }
            Err(e) => {
                writeln!(
                    table,
                    "{:<8} {:>4}  SKIPPED: {e} ({} points)",
                    c.material,
                    c.rh_percent,
                    c.u_m_per_s.len()
                )?;
                warnln!(
                    "tribobed umf: curve {} RH {} %: {e}",
                    c.material,
                    c.rh_percent
                );
                // No fit: its 9 columns (n_fixed .. split_consistent) stay empty.
                let mut row = vec![
                    c.material.clone(),
                    c.rh_percent.to_string(),
                    c.u_m_per_s.len().to_string(),
                ];
                row.extend(std::iter::repeat_n(String::new(), 9));
                row.extend(corr_fields);
                row.push(format!("skipped: {e}"));
                rows.push(row);
            }
        }
    }

    // Per material: mean over RH of the measured U_mf.
    writeln!(
        table,
        "\nper material (mean ± sample std. dev. over RH of the measured U_mf):"
    )?;
    let mut seen: Vec<&str> = Vec::new();
    for (c, _, _) in &fitted {
        if seen.contains(&c.material.as_str()) {
            continue;
        }
        seen.push(&c.material);
        let u: Vec<f64> = fitted
            .iter()
            .filter(|(d, _, _)| d.material == c.material)
            .map(|(_, f, _)| f.umf_m_per_s)
            .collect();
        let mean = u.iter().sum::<f64>() / u.len() as f64;
        let sd = if u.len() > 1 {
            (u.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (u.len() - 1) as f64).sqrt()
        } else {
            0.0
        };
        let corr = material(&c.material).map(|m| correlate(m, &args));
        let tail = match corr {
            Some(k) => format!(
                "Wen-Yu {:.5} m/s, Thonglimp {:.5} m/s ({d_name} {:.0} um, Ar {:.1})",
                k.wen_yu,
                k.thonglimp,
                k.d_m * 1e6,
                k.archimedes
            ),
            None => "no correlation (unknown material)".into(),
        };
        writeln!(
            table,
            "  {:<6} U_mf {:.5} ± {:.5} m/s over {} RH;  {tail}",
            c.material,
            mean,
            sd,
            u.len()
        )?;
    }
    writeln!(
        table,
        "\ncolumn check: flow_m3_per_s / (flow_nm3_per_h / 3600) and u vs flow / (pi D^2/4):"
    )?;
    for fc in flow_consistency(&points) {
        writeln!(
            table,
            "  {:<6} factor {:.3}..{:.3}, u deviates from flow/S by at most {:.2} %",
            fc.material,
            fc.factor_min,
            fc.factor_max,
            100.0 * fc.max_u_deviation
        )?;
    }
    out!("{table}");

    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating output folder {}", args.out.display()))?;
    // The folder is this command's until its files are written.
    let _lock = orchestrator::observer::output_lock::OutputLock::acquire(&args.out)?;
    let csv_path = args.out.join("umf.csv");
    let mut csv = csv_file::create(&csv_path)?;
    for row in &rows {
        csv_file::record(&mut csv, row)?;
    }
    csv_file::commit(csv)?;
    outln!("wrote {}", csv_path.display());

    if args.plot {
        for (c, f, corr) in &fitted {
            let stem: String = format!("umf_{}_rh{}", c.material, c.rh_percent)
                .chars()
                .map(|ch| {
                    if ch.is_ascii_alphanumeric() || ch == '.' || ch == '_' {
                        ch
                    } else {
                        '-'
                    }
                })
                .collect();
            let path = args.out.join(format!("{stem}.png"));
            viz::write_xy_png(&path, &plot_of(c, f, corr.as_ref()))
                .with_context(|| format!("plotting {} RH {} %", c.material, c.rh_percent))?;
        }
        outln!("wrote {} PNG(s) into {}", fitted.len(), args.out.display());
    }
    Ok(())
}

fn plot_of(c: &PressureDropCurve, f: &UmfFit, corr: Option<&Correlated>) -> viz::XyPlot {
    let u_max = c.u_m_per_s.iter().copied().fold(0.0, f64::max);
    let dp_max = c.dp_mbar.iter().copied().fold(0.0, f64::max) * 1.05;
    let line = |label: String, x: Vec<f64>, y: Vec<f64>| viz::Series {
        label,
        x,
        y,
        y_err: None,
        style: viz::SeriesStyle::Line,
    };
    let mut series = vec![
        viz::Series {
            label: "measured".into(),
            x: c.u_m_per_s.clone(),
            y: c.dp_mbar.clone(),
            y_err: None,
            style: viz::SeriesStyle::Points,
        },
        line(
            format!("fixed bed dp = {:.1} u", f.slope_mbar_s_per_m),
            vec![0.0, f.umf_m_per_s],
            vec![0.0, f.plateau_mbar],
        ),
        line(
            format!(
                "plateau {:.2} mbar, U_mf {:.4} m/s",
                f.plateau_mbar, f.umf_m_per_s
            ),
            vec![f.umf_m_per_s, u_max.max(f.umf_m_per_s)],
            vec![f.plateau_mbar, f.plateau_mbar],
        ),
    ];
    if let Some(k) = corr {
        series.push(line(
            format!("Wen-Yu U_mf {:.4} m/s", k.wen_yu),
            vec![k.wen_yu, k.wen_yu],
            vec![0.0, dp_max],
        ));
        series.push(line(
            format!("Thonglimp U_mf {:.4} m/s", k.thonglimp),
            vec![k.thonglimp, k.thonglimp],
            vec![0.0, dp_max],
        ));
    }
    viz::XyPlot {
        title: format!(
            "{} RH {} %: bed pressure drop (decreasing flow)",
            c.material, c.rh_percent
        ),
        x_label: "superficial velocity u [m/s]".into(),
        y_label: "pressure drop dp [mbar]".into(),
        series,
        log_x: false,
        log_y: false,
    }
}
