//! Kynch sedimentation through the full two-fluid step: a closed 1-D column
//! (symmetry sides) of SGB in air at a_s = 0.2 settles (fine beads: their
//! relaxation time, ~0.01 s, is short beside the settling time, so the
//! inertia Kynch's theory leaves out stays below a cell). The reference is the
//! Kynch conservation law a_t + F(a)_z = 0 for the same drag law (F = a u_s
//! from the steady force balance with zero net volume flux), capped at the
//! mean packing of the static sediment of the same frictional pressure,
//! solved by a fine Godunov scheme; the top and bottom
//! fronts must lie within 2 cells of it. The final sediment height must lie
//! within 1 % of the static equilibrium of the same frictional pressure.

use solver::two_fluid::drag::exchange_coefficient;
use solver::two_fluid::{FrictionModel, InitialState, TwoFluidConfig, TwoFluidModel};
use solver::{Boundaries, BoundaryKind, Geometry, Grid};

const ALPHA0: f64 = 0.2;
const HEIGHT: f64 = 0.5;
const NZ: usize = 100;

fn config() -> TwoFluidConfig {
    let mut cfg = TwoFluidConfig::bubbling_bed();
    cfg.inlet = None;
    cfg.solids[0].name = "SGB".into();
    cfg.solids[0].diameter = 81e-6;
    cfg
}

/// Settling flux F(a) = a u_s(a) [m/s] (negative: downward) of the two-fluid
/// force balance: K (u_g - u_s) = a a_g (rho_s - rho_g) g with a u_s + a_g u_g = 0.
fn kynch_flux(cfg: &TwoFluidConfig, a: f64) -> f64 {
    if a <= 0.0 {
        return 0.0;
    }
    let ph = &cfg.solids[0];
    let ag = 1.0 - a;
    let weight = a * ag * (ph.density - cfg.gas.density) * cfg.gravity;
    // Bisection on the slip s = u_g - u_s > 0: K(s) s = weight.
    let (mut lo, mut hi) = (0.0, 50.0);
    for _ in 0..200 {
        let s = 0.5 * (lo + hi);
        let k = exchange_coefficient(
            cfg.drag,
            a,
            ag,
            cfg.gas.density,
            cfg.gas.viscosity,
            ph.diameter,
            s,
        );
        if k * s > weight {
            hi = s;
        } else {
            lo = s;
        }
    }
    let slip = 0.5 * (lo + hi);
    a * (-ag * slip)
}

/// Godunov solution of the Kynch law on `n` cells at time `t`, packing cap `a_p`.
fn kynch_reference(cfg: &TwoFluidConfig, n: usize, t: f64, a_p: f64) -> Vec<f64> {
    let flux = |a: f64| if a >= a_p { 0.0 } else { kynch_flux(cfg, a) };
    // Tabulate F for the Godunov min/max.
    let table: Vec<f64> = (0..=2000).map(|j| flux(a_p * j as f64 / 2000.0)).collect();
    let godunov = |al: f64, ar: f64| {
        let (ja, jb) = (
            (al / a_p * 2000.0).round() as usize,
            (ar / a_p * 2000.0).round() as usize,
        );
        let (lo, hi) = (ja.min(jb).min(2000), ja.max(jb).min(2000));
        let slice = &table[lo..=hi];
        if al <= ar {
            slice.iter().cloned().fold(f64::INFINITY, f64::min)
        } else {
            slice.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        }
    };
    let dz = HEIGHT / n as f64;
    // Largest characteristic speed of the smooth part (the cap is a jump).
    let smax = table[..1999]
        .windows(2)
        .map(|w| ((w[1] - w[0]) / (a_p / 2000.0)).abs())
        .fold(0.0, f64::max);
    let dt = 0.4 * dz / smax;
    let mut a = vec![ALPHA0; n];
    let mut time = 0.0;
    let mut f = vec![0.0; n + 1];
    while time < t {
        let h = dt.min(t - time);
        for j in 1..n {
            f[j] = godunov(a[j - 1], a[j]);
        }
        for j in 0..n {
            a[j] = (a[j] - h / dz * (f[j + 1] - f[j])).clamp(0.0, a_p);
        }
        time += h;
    }
    a
}

/// Height of the highest cell centre where `a` exceeds `level` [m].
fn front(a: &[f64], level: f64) -> f64 {
    let dz = HEIGHT / a.len() as f64;
    (0..a.len())
        .rev()
        .find(|&k| a[k] > level)
        .map(|k| (k as f64 + 1.0) * dz)
        .unwrap_or(0.0)
}

/// Static sediment height of the frictional pressure: P_f(a) = buoyant
/// weight of the solids above, P_f(a_min) = 0 at the surface.
fn equilibrium_height(cfg: &TwoFluidConfig) -> f64 {
    let ph = &cfg.solids[0];
    let dw = (ph.density - cfg.gas.density) * cfg.gravity;
    let onset = cfg.friction.onset().unwrap();
    let alpha_of = |p: f64| {
        let (mut lo, mut hi) = (onset, cfg.alpha_max);
        for _ in 0..200 {
            let m = 0.5 * (lo + hi);
            if cfg.friction.pressure(m, cfg.alpha_max).0 > p {
                hi = m;
            } else {
                lo = m;
            }
        }
        0.5 * (lo + hi)
    };
    let inventory = ALPHA0 * HEIGHT;
    let (mut p, mut held, mut depth) = (0.0, 0.0, 0.0);
    let ds = 1e-6;
    while held < inventory {
        let a = alpha_of(p);
        held += a * ds;
        p += a * dw * ds;
        depth += ds;
    }
    depth
}

#[test]
fn kynch_sedimentation_fronts_and_final_height() {
    let cfg = config();
    let bounds = Boundaries {
        west: BoundaryKind::Symmetry,
        east: BoundaryKind::Symmetry,
        south: BoundaryKind::Wall,
        north: BoundaryKind::Wall,
    };
    let grid = Grid::uniform(Geometry::Planar, 1, NZ, 0.01, HEIGHT, bounds).unwrap();
    let init = InitialState::layered(&grid, &[ALPHA0], 1.0, 1e-6);
    let mut model = TwoFluidModel::new(grid, cfg.clone(), init).unwrap();
    let dz = HEIGHT / NZ as f64;
    // The sediment concentration Kynch's construction takes as given: the mean
    // packing of the static sediment under the same frictional pressure.
    assert!(matches!(cfg.friction, FrictionModel::JohnsonJackson { .. }));
    let onset = ALPHA0 * HEIGHT / equilibrium_height(&cfg);
    println!("sediment packing of the friction law: {onset:.4}");
    let mut worst: f64 = 0.0;
    for t in [0.4, 0.8, 1.2] {
        model.advance_to(t).unwrap();
        let a = &model.state().alpha[1];
        let reference = kynch_reference(&cfg, 2000, t, onset);
        let top = (front(a, 0.5 * ALPHA0), front(&reference, 0.5 * ALPHA0));
        let level = 0.5 * (ALPHA0 + onset);
        let bottom = (front(a, level), front(&reference, level));
        println!(
            "t {t:.2}: top front {:.4} (Kynch {:.4}) m, bottom front {:.4} (Kynch {:.4}) m",
            top.0, top.1, bottom.0, bottom.1
        );
        worst = worst
            .max((top.0 - top.1).abs() / dz)
            .max((bottom.0 - bottom.1).abs() / dz);
    }
    println!("worst front distance {worst:.2} cells");
    assert!(worst <= 2.0, "fronts {worst} cells from Kynch");
    model.advance_to(5.0).unwrap();
    let h = model.bed_height();
    let h_eq = equilibrium_height(&cfg);
    let mb = model.mass_balance(0);
    println!(
        "final sediment height {h:.5} m, static equilibrium {h_eq:.5} m, mass error {:.2e}",
        mb.relative_error()
    );
    assert!(mb.relative_error() < 1e-12);
    assert!(
        (h - h_eq).abs() <= 0.01 * h_eq,
        "final height {h} vs {h_eq}"
    );
}
