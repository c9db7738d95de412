//! `cargo xtask validate umf`: minimum fluidization of MGB through the full
//! two-fluid step, beside the lab's pressure-drop curve.
//!
//! A 1-D column (one cell wide, symmetry sides) holds as much MGB as the
//! lab's fluidized plateau says (its mean dP above 1.3 Umf, from
//! data/lab/umf_pressure_drop.csv); it settles at rest, then the superficial
//! velocity climbs in steps of 5 mm/s, each held 0.4 s, and the bed dP is
//! the mean over the last 0.1 s of each hold. Writes report/umf-sweep.csv
//! and report/umf-sweep.png (simulated dP and the lab's MGB points, every RH)
//! and prints the simulated Umf (the fixed-bed fit meeting the plateau) beside
//! the lab's (cases.md: 0.1417 / 2.2 = 0.0644 m/s).

use solver::two_fluid::{InitialState, Inlet, TwoFluidConfig, TwoFluidModel};
use solver::{Boundaries, BoundaryKind, Geometry, Grid};
use std::path::Path;

/// Lab points of one material: (RH %, U [m/s], dP [Pa]).
fn lab_points(path: &Path, material: &str) -> Result<Vec<(f64, f64, f64)>, String> {
    let out: Vec<_> = lab_analysis::csv::read_pressure_drop(path)
        .map_err(|e| e.to_string())?
        .into_iter()
        .filter(|p| p.material == material)
        .map(|p| (p.rh_percent, p.u_superficial_m_per_s, 100.0 * p.dp_mbar))
        .collect();
    if out.is_empty() {
        return Err(format!("{}: no {material} rows", path.display()));
    }
    Ok(out)
}

fn main() -> Result<(), String> {
    let lab_umf = 0.1417 / 2.2;
    let lab = lab_points(Path::new("data/lab/umf_pressure_drop.csv"), "MGB")?;
    let plateau_pts: Vec<f64> = lab
        .iter()
        .filter(|p| p.1 > 1.3 * lab_umf)
        .map(|p| p.2)
        .collect();
    let plateau = plateau_pts.iter().sum::<f64>() / plateau_pts.len().max(1) as f64;
    let mut cfg = TwoFluidConfig::bubbling_bed();
    let ph = cfg.solids[0].clone();
    // Solids height per area that weighs the lab plateau (buoyant weight).
    let solids_height = plateau / ((ph.density - cfg.gas.density) * cfg.gravity);
    let (lz, nz, a0) = (0.25, 50, 0.55);
    let bounds = Boundaries {
        west: BoundaryKind::Symmetry,
        east: BoundaryKind::Symmetry,
        ..Boundaries::column()
    };
    let grid =
        Grid::uniform(Geometry::Planar, 1, nz, 0.01, lz, bounds).map_err(|e| e.to_string())?;
    cfg.inlet = Some(Inlet {
        superficial_velocity: 0.0,
        profile: None,
    });
    let init = InitialState::layered(&grid, &[a0], solids_height / a0, 1e-6);
    let mut model = TwoFluidModel::new(grid, cfg, init).map_err(|e| e.to_string())?;
    model.advance_to(0.6).map_err(|e| e.to_string())?;
    let mut sim = Vec::new();
    for j in 1..=24 {
        let u = 0.005 * j as f64;
        model
            .set_superficial_velocity(u)
            .map_err(|e| e.to_string())?;
        let t = model.time();
        model.advance_to(t + 0.3).map_err(|e| e.to_string())?;
        let (mut sum, mut span) = (0.0, 0.0);
        while model.time() < t + 0.4 - 1e-12 {
            let r = model
                .step(t + 0.4 - model.time())
                .map_err(|e| e.to_string())?;
            sum += model.pressure_drop() * r.dt;
            span += r.dt;
        }
        let dp = sum / span;
        println!("U0 {u:.3} m/s: dP {dp:8.1} Pa (lab plateau {plateau:.1} Pa)");
        sim.push((u, dp));
    }
    // Simulated Umf: a least-squares line through the origin of the points
    // below 85 % of the plateau, met with the mean of those above 98 %.
    let fixed: Vec<_> = sim.iter().filter(|p| p.1 < 0.85 * plateau).collect();
    let top: Vec<_> = sim.iter().filter(|p| p.1 > 0.98 * plateau).collect();
    let umf = if fixed.len() >= 2 && !top.is_empty() {
        let slope = fixed.iter().map(|p| p.0 * p.1).sum::<f64>()
            / fixed.iter().map(|p| p.0 * p.0).sum::<f64>();
        let level = top.iter().map(|p| p.1).sum::<f64>() / top.len() as f64;
        Some(level / slope)
    } else {
        None
    };
    match umf {
        Some(u) => println!(
            "Umf: simulated {u:.4} m/s, lab {lab_umf:.4} m/s ({:+.1} %); plateau: simulated {:.1} Pa, lab {plateau:.1} Pa",
            100.0 * (u / lab_umf - 1.0),
            top.iter().map(|p| p.1).sum::<f64>() / top.len() as f64
        ),
        None => println!("Umf: the sweep does not bracket it"),
    }
    std::fs::create_dir_all("report").map_err(|e| format!("report: {e}"))?;
    let write_csv = || -> Result<(), atomic_write::AtomicError> {
        use atomic_write::csv_file::{commit, create, record};
        let mut csv = create(Path::new("report/umf-sweep.csv"))?;
        record(
            &mut csv,
            ["source", "rh_percent", "u_superficial_m_per_s", "dp_pa"],
        )?;
        for (u, dp) in &sim {
            record(
                &mut csv,
                [
                    "simulated".into(),
                    String::new(),
                    u.to_string(),
                    dp.to_string(),
                ],
            )?;
        }
        for (rh, u, dp) in &lab {
            record(
                &mut csv,
                ["lab".into(), rh.to_string(), u.to_string(), dp.to_string()],
            )?;
        }
        commit(csv)
    };
    write_csv().map_err(|e| e.to_string())?;
    let mut series = vec![viz::Series {
        label: "two-fluid model (Wen-Yu/Ergun, 1-D)".into(),
        x: sim.iter().map(|p| p.0).collect(),
        y: sim.iter().map(|p| p.1).collect(),
        y_err: None,
        style: viz::SeriesStyle::LineAndPoints,
    }];
    let mut rhs: Vec<f64> = lab.iter().map(|p| p.0).collect();
    rhs.sort_by(f64::total_cmp);
    rhs.dedup();
    for rh in rhs {
        let pts: Vec<_> = lab.iter().filter(|p| p.0 == rh).collect();
        series.push(viz::Series {
            label: format!("lab MGB, RH {rh} %"),
            x: pts.iter().map(|p| p.1).collect(),
            y: pts.iter().map(|p| p.2).collect(),
            y_err: None,
            style: viz::SeriesStyle::Points,
        });
    }
    let plot = viz::XyPlot {
        title: "Minimum fluidization of MGB: bed pressure drop".into(),
        x_label: "superficial gas velocity U0 [m/s]".into(),
        y_label: "bed pressure drop [Pa]".into(),
        series,
        log_x: false,
        log_y: false,
    };
    viz::write_xy_png(Path::new("report/umf-sweep.png"), &plot).map_err(|e| e.to_string())?;
    println!("wrote report/umf-sweep.csv and report/umf-sweep.png");
    Ok(())
}
