//! `cargo xtask validate scene-a`: scene A neutral (cases.md), the long
//! validation of the two-fluid unit. For each trigger (none, +-1 % seeded
//! a_s noise, 1.5x jet, 3x jet over 10 % of the distributor) x friction
//! onset x Courant target on the planar mesh, and the default trigger on the
//! r-z mesh: the bed pressure drop (distributor to outlet minus the gas
//! column) averaged over [t_avg, t_end] with its batch-means standard error,
//! against W/A = 2498 Pa; bed height from the time-averaged lateral-mean
//! profile; the mean pressure gradient in the bed; P at the lab's taps; the
//! regime (a_s variance in the bed, bubble count, dP std); dt statistics and
//! every retried step. Prints a table and writes report/validate-scene-a.csv.
//!
//! `cargo run -p solver --release --example validate_scene_a -- [--t-end 30]
//!  [--t-avg 10] [--mesh 40x167] [--quick] [--triggers none,noise,jet1.5,jet3]
//!  [--onsets 0.5,0.55] [--courants 0.5,0.2] [--rz with|without|only]
//!  [--csv report/validate-scene-a.csv]` (`--quick`: 3 s on 20 x 84, one
//! friction onset and Courant 0.5, to see the table's shape in minutes; the
//! lists pick a part of the matrix, so that parts can run side by side into
//! their own CSV files). The CSV is rewritten after every case, so a run cut
//! off keeps the rows it finished.

mod support {
    pub mod args;
}
use solver::two_fluid::{
    BatchMeans, FrictionModel, InitialState, Inlet, TwoFluidConfig, TwoFluidModel,
};
use solver::{Boundaries, Geometry, Grid};
use std::fmt::Write as _;
use support::args::{fail, Args};

#[derive(Clone, Copy, Debug)]
enum Trigger {
    None,
    Noise,
    Jet(f64),
}

impl Trigger {
    fn name(self) -> String {
        match self {
            Trigger::None => "none".into(),
            Trigger::Noise => "noise1%".into(),
            Trigger::Jet(f) => format!("jet{f}x"),
        }
    }
}

struct Case {
    geometry: Geometry,
    nx: usize,
    nz: usize,
    trigger: Trigger,
    onset: f64,
    courant: f64,
}

impl Case {
    fn label(&self) -> String {
        format!(
            "{:?} {}x{} {} onset {} Co {}",
            self.geometry,
            self.nx,
            self.nz,
            self.trigger.name(),
            self.onset,
            self.courant
        )
    }
}

fn build(c: &Case) -> TwoFluidModel {
    let (bounds, lx) = match c.geometry {
        Geometry::Planar => (Boundaries::column(), 0.1),
        Geometry::Axisymmetric => (Boundaries::axisymmetric_column(), 0.05),
    };
    let grid = Grid::uniform(c.geometry, c.nx, c.nz, lx, 0.5, bounds).unwrap();
    let mut cfg = TwoFluidConfig::bubbling_bed();
    cfg.time_step.courant_target = c.courant;
    cfg.friction = FrictionModel::JohnsonJackson {
        fr: 0.05,
        r: 2.0,
        s: 5.0,
        alpha_min: c.onset,
    };
    let mut init = InitialState::layered(&grid, &[0.4164], 0.247, 1e-4);
    match c.trigger {
        Trigger::None => {}
        Trigger::Noise => init = init.with_noise(1, 0.01),
        Trigger::Jet(f) => {
            // Off-centre (a quarter of the width from the west side; in r-z, on the axis).
            let start = if c.geometry == Geometry::Planar {
                0.25
            } else {
                0.0
            };
            cfg.inlet = Some(Inlet::with_jet(0.1417, c.nx, start, 0.1, f));
        }
    }
    TwoFluidModel::new(grid, cfg, init).unwrap()
}

fn main() {
    let args = Args::from_env();
    let quick = args.flag("--quick");
    let t_end: f64 = args.value("--t-end", if quick { 3.0 } else { 30.0 });
    let t_avg: f64 = args.value("--t-avg", if quick { 1.0 } else { 10.0 });
    let default_mesh = if quick { "20x84" } else { "40x167" };
    let (nx, nz) = match args.meshes("--mesh", default_mesh)[..] {
        [one] => one,
        _ => fail("--mesh: one mesh NXxNZ"),
    };
    let triggers: Vec<Trigger> = args
        .list("--triggers", "none,noise,jet1.5,jet3")
        .iter()
        .map(|t| match t.as_str() {
            "none" => Trigger::None,
            "noise" => Trigger::Noise,
            jet => match jet.strip_prefix("jet").map(str::parse::<f64>) {
                Some(Ok(f)) if f > 0.0 => Trigger::Jet(f),
                _ => fail(&format!(
                    "--triggers: '{jet}' is none, noise or jet<factor> (e.g. jet1.5)"
                )),
            },
        })
        .collect();
    let numbers = |key: &str, default: &str| -> Vec<f64> {
        args.list(key, default)
            .iter()
            .map(|v| match v.parse::<f64>() {
                Ok(x) if x > 0.0 && x < 1.0 => x,
                _ => fail(&format!("{key}: '{v}' is not a number in (0, 1)")),
            })
            .collect()
    };
    let onsets = numbers("--onsets", if quick { "0.5" } else { "0.5,0.55" });
    let courants = numbers("--courants", if quick { "0.5" } else { "0.5,0.2" });
    let rz = args.text("--rz").unwrap_or_else(|| "with".into());
    if !matches!(rz.as_str(), "with" | "without" | "only") {
        fail(&format!("--rz: '{rz}' is with, without or only"));
    }
    let path = args
        .text("--csv")
        .unwrap_or_else(|| "report/validate-scene-a.csv".into());
    let mut cases = Vec::new();
    for &trigger in triggers.iter().filter(|_| rz != "only") {
        for &onset in &onsets {
            for &courant in &courants {
                cases.push(Case {
                    geometry: Geometry::Planar,
                    nx,
                    nz,
                    trigger,
                    onset,
                    courant,
                });
            }
        }
    }
    if rz != "without" {
        cases.push(Case {
            geometry: Geometry::Axisymmetric,
            nx: nx / 2,
            nz,
            trigger: Trigger::Noise,
            onset: 0.5,
            courant: 0.5,
        });
    }
    if let Some(dir) = std::path::Path::new(&path).parent() {
        if let Err(e) = std::fs::create_dir_all(dir) {
            fail(&format!("--csv: cannot create {}: {e}", dir.display()));
        }
    }
    let weight = 2498.0;
    let mut csv = String::from("geometry,mesh,trigger,friction_onset,courant,dp_mean_pa,dp_stderr_pa,dp_error_percent,dp_std_pa,bed_height_m,bed_gradient_pa_per_m,alpha_variance,bubbles,dt_mean_s,dt_min_s,steps,rejected,wall_s,taps_pa\n");
    println!("scene A neutral, t in [{t_avg}, {t_end}] s, W/A = {weight} Pa");
    println!("{:>5} {:>7} {:>8} {:>5} {:>4} | {:>8} {:>6} {:>7} {:>6} | {:>6} {:>8} {:>8} {:>5} | {:>8} {:>8} {:>6} {:>4} {:>6}", "geom", "mesh", "trigger", "onset", "Co", "dP [Pa]", "+-", "err %", "std", "H [m]", "dP/dz", "var a_s", "bub", "dt mean", "dt min", "steps", "rej", "wall s");
    for c in &cases {
        let started = std::time::Instant::now();
        let mut m = build(c);
        let (mut dp, mut var, mut bub) = (
            BatchMeans::default(),
            BatchMeans::default(),
            BatchMeans::default(),
        );
        let mut prof = vec![0.0; c.nz];
        let taps = m.tap_heights();
        let mut tap_sum = vec![0.0; taps.len()];
        let (mut dt_min, mut span, mut window_steps) = (f64::INFINITY, 0.0, 0usize);
        let mut failed = None;
        let mut next_report = 1.0;
        while m.time() < t_end {
            if m.time() >= next_report {
                eprintln!("  {}: t = {:.1} s", c.label(), m.time());
                next_report += 1.0;
            }
            let r = match m.step(t_end - m.time()) {
                Ok(r) => r,
                Err(e) => {
                    failed = Some(e.to_string());
                    break;
                }
            };
            if m.time() > t_avg {
                dp.push(m.pressure_drop(), r.dt);
                let (v, b) = m.regime();
                var.push(v, r.dt);
                bub.push(b as f64, r.dt);
                for (p, a) in prof.iter_mut().zip(m.solids_profile()) {
                    *p += a * r.dt;
                }
                for (s, z) in tap_sum.iter_mut().zip(&taps) {
                    *s += m.pressure_at(*z) * r.dt;
                }
                span += r.dt;
                window_steps += 1;
                dt_min = dt_min.min(r.dt);
            }
        }
        let (steps, rejected) = m.step_counts();
        if let Some(e) = failed {
            println!("{}: FAILED at t = {:.3}: {e}", c.label(), m.time());
            continue;
        }
        for p in prof.iter_mut() {
            *p /= span;
        }
        let h = m.bed_height_of(&prof);
        let (mean, err) = dp.mean_and_error(10);
        let taps_mean: Vec<f64> = tap_sum.iter().map(|s| s / span).collect();
        // Mean gradient between the taps at 3 and 9 cm (inside the bed).
        let grad = (taps_mean[0] - taps_mean[2]) / (taps[2] - taps[0]);
        let geom = if c.geometry == Geometry::Planar {
            "xz"
        } else {
            "rz"
        };
        let cells = format!("{}x{}", c.nx, c.nz);
        let (trigger, onset, courant) = (c.trigger.name(), c.onset, c.courant);
        let (dp_err, dp_std) = (100.0 * (mean - weight) / weight, dp.std_dev());
        // The mean accepted dt over the averaging window (steps and rejections:
        // the whole run).
        let (var_mean, bub_mean) = (var.mean(), bub.mean());
        let dt_mean = span / window_steps.max(1) as f64;
        let wall = started.elapsed().as_secs_f64();
        println!(
            "{geom:>5} {cells:>7} {trigger:>8} {onset:>5.2} {courant:>4.1} | {mean:>8.1} {err:>6.1} {dp_err:>7.2} {dp_std:>6.1} | {h:>6.4} {grad:>8.0} {var_mean:>8.2e} {bub_mean:>5.2} | {dt_mean:>8.2e} {dt_min:>8.2e} {steps:>6} {rejected:>4} {wall:>6.0}"
        );
        let taps_s: Vec<String> = taps_mean.iter().map(|p| format!("{p:.1}")).collect();
        let _ = writeln!(
            csv,
            "{geom},{cells},{trigger},{onset},{courant},{mean:.3},{err:.3},{dp_err:.4},{dp_std:.3},{h:.5},{grad:.1},{var_mean:.5e},{bub_mean:.3},{dt_mean:.4e},{dt_min:.4e},{steps},{rejected},{wall:.1},{}",
            taps_s.join(";")
        );
        // Rewritten after every case: a run cut off keeps what it finished.
        if let Err(e) = std::fs::write(&path, &csv) {
            eprintln!("could not write {path}: {e}");
        }
    }
    println!("wrote {path}");
}
