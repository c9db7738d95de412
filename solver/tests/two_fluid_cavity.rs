//! Lid-driven cavity, gas only, Re = 100, 128 x 128, marched to steady state
//! through the full two-fluid step: u on the vertical and v on the horizontal
//! centre line within 0.01 of Ghia et al. (1982) at all 17 + 17 points of
//! data/reference/cavity_ghia1982_re100.csv.

use solver::two_fluid::{TimeStepPolicy, TwoFluidModel};

mod common;

const GHIA: &str = include_str!("../../data/reference/cavity_ghia1982_re100.csv");

fn ghia(profile: &str) -> Vec<(f64, f64)> {
    GHIA.lines()
        .skip(1)
        .filter(|l| l.starts_with(profile))
        .map(|l| {
            let v: Vec<&str> = l.split(',').collect();
            (v[1].parse().unwrap(), v[2].parse().unwrap())
        })
        .collect()
}

/// Linear interpolation of (x, y) samples (x increasing) at `x`.
fn interpolate(samples: &[(f64, f64)], x: f64) -> f64 {
    let j = samples
        .partition_point(|s| s.0 < x)
        .clamp(1, samples.len() - 1);
    let (a, b) = (samples[j - 1], samples[j]);
    a.1 + (b.1 - a.1) * (x - a.0) / (b.0 - a.0)
}

fn cavity(n: usize) -> TwoFluidModel {
    let (grid, mut cfg, init) = common::re100_cavity(n);
    cfg.time_step = TimeStepPolicy {
        courant_target: 2.0,
        courant_max: 4.0,
        dt_initial: 1e-3,
        dt_max: 0.05,
        ..Default::default()
    };
    cfg.outer.max_iterations = 30;
    cfg.outer.tolerance = 1e-4;
    TwoFluidModel::new(grid, cfg, init).unwrap()
}

#[test]
fn lid_driven_cavity_matches_ghia_at_re_100() {
    let n = 128;
    let mut model = cavity(n);
    let mut prev = model.state().u[0].clone();
    let mut steady = false;
    while model.time() < 60.0 {
        let rep = model.step(f64::INFINITY).unwrap();
        let u = &model.state().u[0];
        let change = u
            .iter()
            .zip(&prev)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
            / rep.dt;
        prev.copy_from_slice(u);
        if model.time() > 5.0 && change < 1e-4 {
            steady = true;
            break;
        }
    }
    let (steps, rejected) = model.step_counts();
    println!(
        "cavity {n}^2: t = {:.2}, {steps} steps, {rejected} rejected, last dt {:.3e}",
        model.time(),
        model.last_step().dt
    );
    assert!(steady, "no steady state by t = 60");
    let st = model.state();
    let h = 1.0 / n as f64;
    // u on the x-face column at x = 0.5 (face index n/2), at cell-centre heights.
    let mut u_line = vec![(0.0, 0.0)];
    for k in 0..n {
        u_line.push(((k as f64 + 0.5) * h, st.u[0][k * (n + 1) + n / 2]));
    }
    u_line.push((1.0, 1.0));
    // v on the z-face row at y = 0.5 (face index n/2), at cell-centre abscissae.
    let mut v_line = vec![(0.0, 0.0)];
    for i in 0..n {
        v_line.push(((i as f64 + 0.5) * h, st.w[0][(n / 2) * n + i]));
    }
    v_line.push((1.0, 0.0));
    let mut worst: f64 = 0.0;
    for (y, u_ref) in ghia("u_at_x0.5") {
        let e = (interpolate(&u_line, y) - u_ref).abs();
        println!(
            "u(0.5, {y:.4}) = {:+.5}  Ghia {u_ref:+.5}  |e| {e:.4}",
            interpolate(&u_line, y)
        );
        worst = worst.max(e);
    }
    for (x, v_ref) in ghia("v_at_y0.5") {
        let e = (interpolate(&v_line, x) - v_ref).abs();
        println!(
            "v({x:.4}, 0.5) = {:+.5}  Ghia {v_ref:+.5}  |e| {e:.4}",
            interpolate(&v_line, x)
        );
        worst = worst.max(e);
    }
    println!("worst |error| {worst:.4}");
    assert_eq!(ghia("u_at_x0.5").len() + ghia("v_at_y0.5").len(), 34);
    assert!(worst <= 0.01, "worst deviation from Ghia {worst}");
}
