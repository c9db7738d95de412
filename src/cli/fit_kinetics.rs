//! `tribobed fit-kinetics`: fits Q_m(t) = Q_eq (1 - exp(-t/tau)) (physics.md 3.7) to the
//! charging-kinetics measurements, one fit per (material, category, RH, u/Umf) group.
//!
//! Prints a table, writes `fit_kinetics.csv` (one row per group) and
//! `fit_kinetics_points.csv` (every point used, with its error bar and residual) into the
//! output folder, and with `--plot` one PNG per group (points with instrument error bars,
//! fitted curve). Grouping, deduplication of series, starting values, convergence and
//! standard errors are documented in `lab_analysis::kinetics_fit`.

use anyhow::{Context, Result};
use atomic_write::csv_file;
use lab_analysis::kinetics_fit::{fit_measurements, FitFailure, GroupKey, PointsFit, Weighting};
use lab_analysis::kinetics_table::ChargeTable;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Arguments of `tribobed fit-kinetics`.
#[derive(clap::Args)]
pub struct Args {
    /// Charging-kinetics CSV (columns: material, category, rh_percent, u_over_umf,
    /// fluidization_time_min, charge_nC, sample_mass_g, series), e.g.
    /// data/lab/charge_kinetics.csv.
    pub csv: PathBuf,
    /// Weight each point by 1/h^2, h the instrument half-width of physics.md 3.7
    /// (10 nC, 0.1 g); standard errors are then scaled by the reduced chi2. Default:
    /// unweighted, standard errors from s^2 (J^T J)^-1.
    #[arg(long)]
    pub weighted: bool,
    /// Output folder for fit_kinetics.csv, fit_kinetics_points.csv and the PNGs
    /// (created if missing).
    #[arg(long, value_name = "DIR", default_value = "out/fit_kinetics")]
    pub out: PathBuf,
    /// Also write one PNG per group: points with error bars and the fitted curve.
    #[arg(long)]
    pub plot: bool,
}

/// Formats `value ± se` with the decimals set by two significant digits of `se`.
pub(crate) fn with_error(value: f64, se: f64) -> String {
    if !(se.is_finite() && se > 0.0) {
        return format!("{value:.4e} ± {se:.1e}");
    }
    let decimals = (1 - se.log10().floor() as i32).clamp(0, 12) as usize;
    format!("{value:.decimals$} ± {se:.decimals$}")
}

fn file_stem(k: &GroupKey) -> String {
    format!(
        "kinetics_{}_{}_rh{}_u{}",
        k.material, k.category, k.rh_percent, k.u_over_umf
    )
    .chars()
    .map(|c| {
        if c.is_ascii_alphanumeric() || c == '.' || c == '_' {
            c
        } else {
            '-'
        }
    })
    .collect()
}

/// Runs the subcommand. The rows are held compactly (`ChargeTable`, 48 bytes a row),
/// each group's points only while it is fitted, and both CSVs are streamed to their
/// temporary files (renamed at the end), so the memory used stays about the size of the
/// input (more with `--plot`, which keeps every group's points for the images).
/// When no group could be fitted the files are still written (they say why per
/// group) and the command fails.
pub fn exec(args: Args) -> Result<()> {
    let table = ChargeTable::read(&args.csv)?;
    let n_rows = table.len();
    let grouped = table.into_groups();
    let groups = &grouped.groups;
    let weighting = if args.weighted {
        Weighting::InstrumentError
    } else {
        Weighting::Unweighted
    };
    let dropped: usize = groups.iter().map(|g| g.duplicates_dropped).sum();

    let mut table = String::new();
    writeln!(
        table,
        "fit-kinetics: {} ({} rows, {} groups, {} rows dropped as copies of another series' rows)",
        args.csv.display(),
        n_rows,
        groups.len(),
        dropped
    )?;
    writeln!(
        table,
        "model Q_m(t) = Q_eq (1 - exp(-t/tau)), t_eq = 5 tau; ± is one standard error, {}",
        match weighting {
            Weighting::Unweighted => "unweighted: cov = s^2 (J^T J)^-1, s^2 = SSR/(n-2)",
            Weighting::InstrumentError =>
                "weighted by 1/h^2 (instrument half-widths): cov = chi2/(n-2) (J^T W J)^-1",
        }
    )?;
    writeln!(
        table,
        "{:<8} {:<8} {:>5} {:>5} {:>3}  {:<20} {:<16} {:<14} {:<16} {:>10} {:>9}  notes",
        "material",
        "category",
        "RH%",
        "u/Umf",
        "n",
        "Q_eq [uC/kg]",
        "tau [min]",
        "tau [s]",
        "t_eq [min]",
        "rms[uC/kg]",
        match weighting {
            Weighting::Unweighted => "s[uC/kg]",
            Weighting::InstrumentError => "chi2/dof",
        }
    )?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating output folder {}", args.out.display()))?;
    // The folder is this command's until its files are written.
    let _lock = orchestrator::observer::output_lock::OutputLock::acquire(&args.out)?;
    let csv_path = args.out.join("fit_kinetics.csv");
    let points_path = args.out.join("fit_kinetics_points.csv");
    let mut csv = csv_file::create(&csv_path)?;
    csv_file::record(
        &mut csv,
        [
            "material",
            "category",
            "rh_percent",
            "u_over_umf",
            "series",
            "rows_read",
            "duplicates_dropped",
            "n_points",
            "weighting",
            "status",
            "q_eq_uc_per_kg",
            "q_eq_se_uc_per_kg",
            "tau_s",
            "tau_se_s",
            "tau_min",
            "tau_se_min",
            "t_eq_s",
            "t_eq_se_s",
            "t_eq_min",
            "t_eq_se_min",
            "correlation_q_eq_tau",
            "residual_rms_uc_per_kg",
            "reduced_chi2",
            "iterations",
            "notes",
        ],
    )?;
    let mut points = csv_file::create(&points_path)?;
    csv_file::record(
        &mut points,
        [
            "material",
            "category",
            "rh_percent",
            "u_over_umf",
            "csv_line",
            "series",
            "fluidization_time_min",
            "charge_per_mass_uc_per_kg",
            "instrument_half_width_uc_per_kg",
            "fitted_uc_per_kg",
            "residual_uc_per_kg",
        ],
    )?;
    let mut plots: Vec<(&GroupKey, PointsFit)> = Vec::new();
    let weighting_name = match weighting {
        Weighting::Unweighted => "unweighted",
        Weighting::InstrumentError => "instrument_error",
    };
    // Groups fitted, skipped, not converged: a run that fitted none fails.
    let (mut fitted, mut skipped, mut not_converged) = (0usize, 0usize, 0usize);
    for g in groups {
        let kept = grouped.kept(g);
        let f = fit_measurements(kept, weighting);
        let k = &g.key;
        let mut notes: Vec<String> = Vec::new();
        if g.series.len() > 1 {
            notes.push(format!(
                "merged series {} ({} copies dropped)",
                g.series.join("+"),
                g.duplicates_dropped
            ));
        }
        let lead = format!(
            "{:<8} {:<8} {:>5} {:>5} {:>3}",
            k.material,
            k.category,
            k.rh_percent,
            k.u_over_umf,
            kept.len()
        );
        let prefix = [
            k.material.clone(),
            k.category.clone(),
            k.rh_percent.to_string(),
            k.u_over_umf.to_string(),
            g.series.join("+"),
            g.rows_read.to_string(),
            g.duplicates_dropped.to_string(),
            kept.len().to_string(),
            weighting_name.to_string(),
        ];
        match &f.result {
            Ok(r) => {
                fitted += 1;
                notes.extend(r.warnings.iter().cloned());
                writeln!(
                    table,
                    "{lead}  {:<20} {:<16} {:<14} {:<16} {:>10.4} {:>9.4}  {}",
                    with_error(r.q_eq_uc_per_kg, r.q_eq_se_uc_per_kg),
                    with_error(r.tau_min(), r.tau_se_min()),
                    with_error(r.tau_s, r.tau_se_s),
                    with_error(r.t_eq_s() / 60.0, r.t_eq_se_s() / 60.0),
                    r.residual_rms_uc_per_kg,
                    match weighting {
                        // s = sqrt(SSR / (n - 2)), the residual standard deviation.
                        Weighting::Unweighted => r.reduced_chi2.sqrt(),
                        Weighting::InstrumentError => r.reduced_chi2,
                    },
                    notes.join("; ")
                )?;
                let values = [
                    r.q_eq_uc_per_kg,
                    r.q_eq_se_uc_per_kg,
                    r.tau_s,
                    r.tau_se_s,
                    r.tau_min(),
                    r.tau_se_min(),
                    r.t_eq_s(),
                    r.t_eq_se_s(),
                    r.t_eq_s() / 60.0,
                    r.t_eq_se_s() / 60.0,
                    r.correlation,
                    r.residual_rms_uc_per_kg,
                    r.reduced_chi2,
                ];
                let fields = prefix
                    .iter()
                    .cloned()
                    .chain(["ok".to_string()])
                    .chain(values.iter().map(f64::to_string))
                    .chain([r.iterations.to_string(), notes.join("; ")]);
                csv_file::record(&mut csv, fields)?;
            }
            Err(e) => {
                let (status, shout, reason) = match e {
                    FitFailure::Skipped(r) => {
                        skipped += 1;
                        ("skipped", "SKIPPED", r)
                    }
                    FitFailure::NotConverged(r) => {
                        not_converged += 1;
                        ("not_converged", "NOT CONVERGED", r)
                    }
                };
                writeln!(table, "{lead}  {shout}: {reason} (group {k})")?;
                notes.insert(0, e.to_string());
                // No values: the 14 result columns stay empty.
                let fields = prefix
                    .iter()
                    .cloned()
                    .chain([status.to_string()])
                    .chain(std::iter::repeat_n(String::new(), 14))
                    .chain([notes.join("; ")]);
                csv_file::record(&mut csv, fields)?;
                warnln!("tribobed fit-kinetics: group {k}: {e}");
            }
        }
        for (i, s) in kept.iter().enumerate() {
            let q = f.charge_per_mass_uc_per_kg[i];
            let h = f.half_width_uc_per_kg[i]
                .map(|h| h.to_string())
                .unwrap_or_default();
            let (fitted, resid) = match &f.result {
                Ok(r) => {
                    let y = r.charge_per_mass_at(f.t_s[i]);
                    (y.to_string(), (q - y).to_string())
                }
                Err(_) => (String::new(), String::new()),
            };
            csv_file::record(
                &mut points,
                [
                    k.material.clone(),
                    k.category.clone(),
                    k.rh_percent.to_string(),
                    k.u_over_umf.to_string(),
                    s.line.to_string(),
                    grouped.series_of(s).to_string(),
                    s.fluidization_time_min.to_string(),
                    q.to_string(),
                    h,
                    fitted,
                    resid,
                ],
            )?;
        }
        if args.plot {
            plots.push((k, f));
        }
    }
    out!("{table}");
    csv_file::commit(csv)?;
    csv_file::commit(points)?;
    outln!("wrote {} and {}", csv_path.display(), points_path.display());

    if args.plot {
        let mut written = 0;
        for (k, f) in &plots {
            let path = args.out.join(format!("{}.png", file_stem(k)));
            match viz::write_xy_png(&path, &plot_of(k, f)) {
                Ok(()) => written += 1,
                Err(e) => return Err(e).with_context(|| format!("plotting group {k}")),
            }
        }
        outln!("wrote {written} PNG(s) into {}", args.out.display());
    }
    if fitted == 0 {
        // The files say why per group; the exit status must not say "done".
        anyhow::bail!(
            "no group of {} could be fitted ({} groups: {skipped} skipped, {not_converged} not converged; see {})",
            args.csv.display(),
            groups.len(),
            csv_path.display()
        );
    }
    Ok(())
}

/// Points with error bars (physics.md 3.7) and, if fitted, the curve.
fn plot_of(key: &GroupKey, f: &PointsFit) -> viz::XyPlot {
    let t_min: Vec<f64> = f.t_s.iter().map(|t| t / 60.0).collect();
    let err: Vec<f64> = f
        .half_width_uc_per_kg
        .iter()
        .map(|h| h.unwrap_or(0.0))
        .collect();
    let mut series = vec![viz::Series {
        label: format!("measured ({} points, instrument error bars)", t_min.len()),
        x: t_min.clone(),
        y: f.charge_per_mass_uc_per_kg.clone(),
        y_err: Some(err),
        style: viz::SeriesStyle::Points,
    }];
    let mut title = format!("{key}");
    if let Ok(r) = &f.result {
        let t_end = t_min.iter().copied().fold(0.0, f64::max) * 1.05;
        let x: Vec<f64> = (0..=200).map(|i| t_end * i as f64 / 200.0).collect();
        let y: Vec<f64> = x.iter().map(|t| r.charge_per_mass_at(60.0 * t)).collect();
        series.push(viz::Series {
            label: format!(
                "fit: Q_eq {} uC/kg, tau {} min",
                with_error(r.q_eq_uc_per_kg, r.q_eq_se_uc_per_kg),
                with_error(r.tau_min(), r.tau_se_min())
            ),
            x,
            y,
            y_err: None,
            style: viz::SeriesStyle::Line,
        });
    } else if let Err(e) = &f.result {
        title.push_str(&format!(" ({e})"));
    }
    viz::XyPlot {
        title,
        x_label: "fluidization time t [min]".into(),
        y_label: "charge per mass Q_m [uC/kg]".into(),
        series,
        log_x: false,
        log_y: false,
    }
}
