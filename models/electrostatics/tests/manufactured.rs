//! Manufactured solutions with variable permittivity (through a spatially
//! varying volume fraction) on planar and axisymmetric grids: the measured
//! order of accuracy of phi must be >= 1.9 in the L2 and max norms.
//!
//! Run: `cargo test --release -p electrostatics --test manufactured -- --nocapture`

mod common;

use common::{cells, config, error_norms, orders, solve_one_phase};
use electrostatics::permittivity::{LINEAR_FIT_INTERCEPT, LINEAR_FIT_SLOPE};
use electrostatics::{Backend, PermittivityModel, VACUUM_PERMITTIVITY as EPS0};
use solver::{Boundaries, Geometry, Grid};
use std::f64::consts::PI;

const PHI0: f64 = 1000.0; // V
const RESOLUTIONS: [usize; 4] = [16, 32, 64, 128];

fn report(name: &str, l2: &[f64], max: &[f64]) {
    let (o2, om) = (orders(l2), orders(max));
    println!("{name}: manufactured solution, phi errors and observed orders");
    println!(
        "  {:>5} {:>12} {:>7} {:>12} {:>7}",
        "n", "L2 [V]", "order", "max [V]", "order"
    );
    for (j, n) in RESOLUTIONS.iter().enumerate() {
        let (a, b) = if j == 0 {
            ("-".to_string(), "-".to_string())
        } else {
            (format!("{:.3}", o2[j - 1]), format!("{:.3}", om[j - 1]))
        };
        println!("  {n:>5} {:>12.4e} {a:>7} {:>12.4e} {b:>7}", l2[j], max[j]);
    }
    for (j, (a, b)) in o2.iter().zip(&om).enumerate() {
        assert!(
            *a >= 1.9 && *b >= 1.9,
            "{name}: order between n = {} and {} is {a:.3} (L2), {b:.3} (max), below 1.9",
            RESOLUTIONS[j],
            RESOLUTIONS[j + 1]
        );
    }
}

/// Solves the single-phase problem with volume fraction `alpha` and charge
/// density `q_v` (C/m3), functions of (x, z) in m, on the grids `grid(n)`
/// for n in [`RESOLUTIONS`] (CG to 1e-12, `model` permittivity), and
/// reports and checks the orders of the errors against the exact `phi` (V).
fn measure_orders(
    name: &str,
    grid: impl Fn(usize) -> Grid,
    model: PermittivityModel,
    alpha: impl Fn(f64, f64) -> f64,
    q_v: impl Fn(f64, f64) -> f64,
    phi: impl Fn(f64, f64) -> f64,
) {
    let (mut l2, mut mx) = (Vec::new(), Vec::new());
    for &n in &RESOLUTIONS {
        let g = grid(n);
        let a = cells(&g, &alpha);
        let q: Vec<f64> = cells(&g, &q_v).iter().zip(&a).map(|(q, a)| q / a).collect();
        let sol = solve_one_phase(&g, config(model, Backend::Cg, 1e-12), a, q);
        assert!(
            sol.diagnostics.gauss_residual < 1e-8,
            "{:?}",
            sol.diagnostics
        );
        let (e2, em) = error_norms(&g, &sol.phi, &cells(&g, &phi));
        l2.push(e2);
        mx.push(em);
    }
    report(name, &l2, &mx);
}

/// Planar closed box 0.1 m x 0.1 m (scene B), phi = PHI0 sin(pi x/L) sin(pi z/L),
/// alpha = 0.3 + 0.2 (x/L)(z/L) + 0.05 sin(2 pi x / L), linear-fit eps_m (variable).
#[test]
fn planar_manufactured_solution_is_second_order() {
    let l = 0.1;
    let alpha = |x: f64, z: f64| 0.3 + 0.2 * (x / l) * (z / l) + 0.05 * (2.0 * PI * x / l).sin();
    let dalpha_dx =
        |x: f64, z: f64| 0.2 * z / (l * l) + 0.05 * 2.0 * PI / l * (2.0 * PI * x / l).cos();
    let dalpha_dz = |x: f64, _z: f64| 0.2 * x / (l * l);
    let eps = |x: f64, z: f64| LINEAR_FIT_SLOPE * alpha(x, z) + LINEAR_FIT_INTERCEPT;
    let k = PI / l;
    let phi = |x: f64, z: f64| PHI0 * (k * x).sin() * (k * z).sin();
    // q_v = -eps0 (eps lap phi + grad eps . grad phi)
    let q_v = |x: f64, z: f64| {
        let lap = -2.0 * k * k * phi(x, z);
        let px = PHI0 * k * (k * x).cos() * (k * z).sin();
        let pz = PHI0 * k * (k * x).sin() * (k * z).cos();
        let ex = LINEAR_FIT_SLOPE * dalpha_dx(x, z);
        let ez = LINEAR_FIT_SLOPE * dalpha_dz(x, z);
        -EPS0 * (eps(x, z) * lap + ex * px + ez * pz)
    };
    measure_orders(
        "planar 0.1 m box, linear-fit eps_m",
        |n| Grid::uniform(Geometry::Planar, n, n, l, l, Boundaries::closed_box()).unwrap(),
        PermittivityModel::LinearFit,
        alpha,
        q_v,
        phi,
    );
}

/// Axisymmetric column R = 0.05 m, H = 0.2 m (axis, wall at R, zero gradient
/// at bottom and top), phi = PHI0 cos(pi r / 2R) cos(pi z / H),
/// alpha = 0.25 + 0.3 (r/R)^2 (z/H), Bruggeman eps_m (eps_p 6, eps_g 1).
#[test]
fn axisymmetric_manufactured_solution_is_second_order() {
    let (rr, h) = (0.05, 0.2);
    let (eps_p, eps_g) = (6.0, 1.0);
    let alpha = |r: f64, z: f64| 0.25 + 0.3 * (r / rr).powi(2) * (z / h);
    let da_dr = |r: f64, z: f64| 0.6 * r / (rr * rr) * (z / h);
    let da_dz = |r: f64, _z: f64| 0.3 * (r / rr).powi(2) / h;
    // Bruggeman: y = eps^(1/3) solves y^3 + c y - eps_p = 0, c = (1 - a) K.
    let kk = (eps_p - eps_g) / f64::cbrt(eps_g);
    let brug = |a: f64| electrostatics::bruggeman_permittivity(a, eps_p, eps_g).unwrap();
    let deps_da = |a: f64| {
        let y = brug(a).cbrt();
        let c = (1.0 - a) * kk;
        3.0 * y * y * (kk * y / (3.0 * y * y + c))
    };
    let (kr, kz) = (PI / (2.0 * rr), PI / h);
    let phi = |r: f64, z: f64| PHI0 * (kr * r).cos() * (kz * z).cos();
    let q_v = |r: f64, z: f64| {
        let a = alpha(r, z);
        let e = brug(a);
        let de = deps_da(a);
        let pr = -PHI0 * kr * (kr * r).sin() * (kz * z).cos();
        let prr = -kr * kr * phi(r, z);
        let pzz = -kz * kz * phi(r, z);
        let pz = -PHI0 * kz * (kr * r).cos() * (kz * z).sin();
        // (1/r) d/dr (r eps phi_r) + d/dz (eps phi_z)
        let div = e * (prr + pr / r + pzz) + de * (da_dr(r, z) * pr + da_dz(r, z) * pz);
        -EPS0 * div
    };
    measure_orders(
        "axisymmetric column, Bruggeman eps_m",
        |n| {
            Grid::uniform(
                Geometry::Axisymmetric,
                n,
                2 * n,
                rr,
                h,
                Boundaries::axisymmetric_column(),
            )
            .unwrap()
        },
        PermittivityModel::Bruggeman {
            eps_particle: eps_p,
            eps_gas: eps_g,
        },
        alpha,
        q_v,
        phi,
    );
}
