//! The insulating-wall boundary condition (issue 11 item 5; eqs. W1-W3 of
//! `electrostatics::wall_bc`) against the exact solution of a 1-D slab.
//!
//! Slab `0 < x < L` (planar, walls west and east, no flux south/north),
//! uniform `k = eps0 eps_m` and `q_v`; each wall a dielectric layer with
//! `R_w = t / (eps0 eps_w)` and its own charge `sigma_W`, `sigma_E`. With
//! `k phi'' = -q_v`,
//!
//! ```text
//!   phi(x) = -q_v x^2 / (2k) + a x + b
//!   west (n = -x):  -k a + b / R_w = sigma_W                                  (W2)
//!   east (n = +x):   k phi'(L) + phi(L) / R_w = sigma_E
//!   =>  a (k + L/R_w + k) = sigma_E + q_v L + q_v L^2 / (2 k R_w) - sigma_W,  b = R_w (sigma_W + k a)
//! ```
//!
//! so `F_W = k a`, `F_E = q_v L - k a` (outward D), `E.n = F / k` and
//! `phi_s = R_w (F + sigma)`. The cell-centred scheme is second order here,
//! and more: its interior equations hold exactly for any parabola of the
//! right curvature, and the boundary cell's balance then reads
//! `-k a' + b' / R_w = sigma + q_v h^2 / (2 k R_w)` (h = dx/2), so the
//! discrete phi equals at the cell centres the exact solution for the wall
//! charges shifted by `q_v h^2 / (2 k R_w)` — checked to round-off. The
//! equal shift leaves `a` (so the wall field) and `phi_s` exact (round-off),
//! and moves phi by the constant `q_v h^2 / (2k)`: O(h^2), measured over
//! three grids (the same error as the grounded wall's).
//!
//! Run: `cargo test --release -p electrostatics --test insulating_wall -- --nocapture`

mod common;

use common::config;
use electrostatics::{
    Backend, ElectrostaticsConfig, ElectrostaticsError, ElectrostaticsModel,
    ElectrostaticsSolution, PermittivityModel, WallCharge, WallModel, VACUUM_PERMITTIVITY,
};
use solver::{Boundaries, Geometry, Grid, Side};

const L: f64 = 0.1;
const EPS_M: f64 = 2.0;
const Q_V: f64 = 1e-5;
const T: f64 = 5e-3;
const EPS_W: f64 = 3.0;
const SIGMA_W: f64 = -4e-6;
const SIGMA_E: f64 = 2.5e-6;

fn insulating(t: f64, eps_w: f64) -> ElectrostaticsConfig {
    ElectrostaticsConfig {
        wall: WallModel::Insulating {
            thickness: t,
            permittivity: eps_w,
        },
        ..config(PermittivityModel::Constant(EPS_M), Backend::Direct, 1e-13)
    }
}

/// The exact slab solution: (a, b) of phi = -q x^2/(2k) + a x + b.
fn exact(r_w: f64, sigma_w: f64, sigma_e: f64) -> (f64, f64) {
    let k = VACUUM_PERMITTIVITY * EPS_M;
    let a = (sigma_e + Q_V * L + Q_V * L * L / (2.0 * k * r_w) - sigma_w) / (2.0 * k + L / r_w);
    (a, r_w * (sigma_w + k * a))
}

fn phi_exact((a, b): (f64, f64), x: f64) -> f64 {
    let k = VACUUM_PERMITTIVITY * EPS_M;
    -Q_V * x * x / (2.0 * k) + a * x + b
}

/// Solves the slab on `nx` cells (2 rows, so the z direction is exercised too).
fn slab(
    nx: usize,
    cfg: ElectrostaticsConfig,
    sigma_w: f64,
    sigma_e: f64,
) -> (Grid, ElectrostaticsSolution) {
    let g = Grid::uniform(Geometry::Planar, nx, 2, L, 0.05, Boundaries::column()).unwrap();
    let n = g.n_cells();
    let mut m = ElectrostaticsModel::new(g.clone(), cfg).unwrap();
    m.set_wall_charge(WallCharge {
        west: vec![sigma_w; 2],
        east: vec![sigma_e; 2],
        ..WallCharge::default()
    })
    .unwrap();
    // One phase, alpha = 0.5, q_s = 2 q_v: q_v = q_s alpha uniform.
    let sol = m
        .solve(&[vec![0.5; n]], &[vec![2.0 * Q_V; n]])
        .unwrap()
        .clone();
    (g, sol)
}

struct Errors {
    phi: f64,
    e_wall: f64,
    phi_s: f64,
    shifted: f64,
}

fn errors(nx: usize) -> Errors {
    let k = VACUUM_PERMITTIVITY * EPS_M;
    let r_w = T / (VACUUM_PERMITTIVITY * EPS_W);
    let (g, sol) = slab(nx, insulating(T, EPS_W), SIGMA_W, SIGMA_E);
    let ab = exact(r_w, SIGMA_W, SIGMA_E);
    let h = 0.5 * L / nx as f64;
    let shift = Q_V * h * h / (2.0 * k * r_w);
    let ab_shifted = exact(r_w, SIGMA_W + shift, SIGMA_E + shift);
    let scale = sol.phi.iter().fold(0.0f64, |m, p| m.max(p.abs()));
    let (mut e_phi, mut e_shift) = (0.0f64, 0.0f64);
    for kz in 0..g.nz() {
        for i in 0..g.nx() {
            let p = sol.phi[g.idx(i, kz)];
            e_phi = e_phi.max((p - phi_exact(ab, g.xc(i))).abs() / scale);
            e_shift = e_shift.max((p - phi_exact(ab_shifted, g.xc(i))).abs() / scale);
        }
    }
    // Exact wall fields and surface potentials.
    let (f_w, f_e) = (k * ab.0, Q_V * L - k * ab.0);
    let (mut e_wall, mut e_phis) = (0.0f64, 0.0f64);
    let e_scale = (f_w / k).abs().max((f_e / k).abs());
    for (side, f, sigma, phis) in [
        (Side::West, f_w, SIGMA_W, phi_exact(ab, 0.0)),
        (Side::East, f_e, SIGMA_E, phi_exact(ab, L)),
    ] {
        assert!(
            (phis - r_w * (f + sigma)).abs() <= 1e-12 * scale,
            "W2 holds for the exact solution"
        );
        for face in sol.wall.on_side(side) {
            e_wall = e_wall.max((face.e_normal - f / k).abs() / e_scale);
            e_phis = e_phis.max((face.surface_potential - phis).abs() / scale);
            assert_eq!(face.surface_charge, sigma);
        }
    }
    Errors {
        phi: e_phi,
        e_wall,
        phi_s: e_phis,
        shifted: e_shift,
    }
}

#[test]
fn slab_matches_the_exact_robin_solution_at_second_order() {
    let grids = [16, 32, 64];
    let errs: Vec<Errors> = grids.iter().map(|&n| errors(n)).collect();
    for (n, e) in grids.iter().zip(&errs) {
        println!(
            "nx {n:3}: phi {:.3e}  E.n wall {:.3e}  phi_s {:.3e}  (vs shifted-sigma exact: {:.3e})",
            e.phi, e.e_wall, e.phi_s, e.shifted
        );
        // The discrete solution is the exact one with shifted wall charges (round-off).
        assert!(e.shifted < 1e-10, "{}", e.shifted);
    }
    // The wall field and phi_s are exact: with the same shift on both walls
    // a' = a (a depends on sigma_E - sigma_W only), and
    // phi_s = R_w (k a' + sigma) is the exact R_w (k a + sigma).
    for e in &errs {
        assert!(
            e.e_wall < 1e-12 && e.phi_s < 1e-12,
            "{} {}",
            e.e_wall,
            e.phi_s
        );
    }
    // phi at the cells: b' - b = R_w shift = q_v h^2 / (2k), second order.
    for w in errs.windows(2) {
        let order = (w[0].phi / w[1].phi).log2();
        println!("phi: order {order:.4}");
        assert!((order - 2.0).abs() < 0.01, "phi: order {order}");
    }
}

#[test]
fn thin_wall_limit_is_the_grounded_solution() {
    let grounded = slab(
        32,
        config(PermittivityModel::Constant(EPS_M), Backend::Direct, 1e-13),
        SIGMA_W,
        SIGMA_E,
    )
    .1;
    let scale = grounded.phi.iter().fold(0.0f64, |m, p| m.max(p.abs()));
    let mut last = f64::INFINITY;
    for t in [1e-4, 1e-6, 1e-8] {
        let thin = slab(32, insulating(t, EPS_W), SIGMA_W, SIGMA_E).1;
        let d = thin
            .phi
            .iter()
            .zip(&grounded.phi)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
            / scale;
        println!("t {t:.0e}: max |phi - phi_grounded| / max |phi| = {d:.3e}");
        // The difference is O(t): k R_w / L and sigma R_w / phi both scale with t.
        assert!(d < last / 50.0, "{d} vs {last}");
        last = d;
    }
    assert!(last < 1e-5, "{last}");
}

#[test]
fn grounded_walls_ignore_the_wall_charge_bit_for_bit() {
    let cfg = config(PermittivityModel::Constant(EPS_M), Backend::Cg, 1e-12);
    assert_eq!(cfg.wall, WallModel::Grounded);
    assert_eq!(ElectrostaticsConfig::default().wall, WallModel::Grounded);
    let (_, charged) = slab(24, cfg.clone(), SIGMA_W, SIGMA_E);
    let (_, plain) = slab(24, cfg, 0.0, 0.0);
    assert_eq!(charged.phi, plain.phi);
    assert_eq!(charged.field, plain.field);
    assert_eq!(charged.wall, plain.wall);
    assert_eq!(charged.diagnostics.wall_charge, 0.0);
    assert!(charged
        .wall
        .faces
        .iter()
        .all(|f| f.surface_potential == 0.0));
}

/// Gauss over bed and walls on a 2-D box with non-uniform eps_m, q_v and
/// sigma: the displacement flux into the ground, `sum (F + sigma) A` with
/// `F = k E.n` bed-side, equals bed charge plus wall charge; it is also
/// `sum phi_s / R_w A` (W2), and the bed's own Gauss law still holds.
#[test]
fn charge_is_conserved_over_bed_and_walls() {
    let (nx, nz) = (20, 28);
    let g = Grid::uniform(Geometry::Planar, nx, nz, 0.2, 0.3, Boundaries::closed_box()).unwrap();
    let cfg = ElectrostaticsConfig {
        wall: WallModel::Insulating {
            thickness: 4e-3,
            permittivity: 3.5,
        },
        ..config(PermittivityModel::LinearFit, Backend::Cg, 1e-13)
    };
    let r_w = 4e-3 / (VACUUM_PERMITTIVITY * 3.5);
    let mut m = ElectrostaticsModel::new(g.clone(), cfg).unwrap();
    let sig = |n: usize, a: f64| -> Vec<f64> {
        (0..n).map(|j| a * (1.0 + (j as f64 * 0.7).sin())).collect()
    };
    m.set_wall_charge(WallCharge {
        west: sig(nz, -3e-6),
        east: sig(nz, 1e-6),
        south: sig(nx, -2e-6),
        north: sig(nx, 0.5e-6),
    })
    .unwrap();
    let alpha = common::cells(&g, |x, z| if z < 0.15 { 0.4 + 0.2 * x } else { 0.02 });
    let q = common::cells(&g, |x, z| -1e-4 * (1.0 + 3.0 * x - z));
    let sol = m.solve(&[&alpha], &[&q]).unwrap().clone();
    let d = &sol.diagnostics;
    let (mut to_ground, mut via_phis, mut wall_q) = (0.0, 0.0, 0.0);
    for face in &sol.wall.faces {
        // Bed-side eps_m on the wall face: the adjacent cell's (harmonic mean at a boundary).
        let c = match face.side {
            Side::West => g.idx(0, face.index),
            Side::East => g.idx(nx - 1, face.index),
            Side::South => g.idx(face.index, 0),
            Side::North => g.idx(face.index, nz - 1),
        };
        let k = VACUUM_PERMITTIVITY * sol.eps_m[c];
        to_ground += (k * face.e_normal + face.surface_charge) * face.area;
        via_phis += face.surface_potential / r_w * face.area;
        wall_q += face.surface_charge * face.area;
    }
    let total = d.total_charge + d.wall_charge;
    println!(
        "Q_bed {:.6e}  Q_wall {:.6e}  sum (F + sigma) A {:.6e}  sum phi_s/R_w A {:.6e}",
        d.total_charge, d.wall_charge, to_ground, via_phis
    );
    assert!((wall_q - d.wall_charge).abs() <= 1e-14 * wall_q.abs());
    let scale = d.total_charge.abs() + d.wall_charge.abs();
    assert!(
        (to_ground - total).abs() < 1e-10 * scale,
        "{to_ground} vs {total}"
    );
    assert!(
        (via_phis - total).abs() < 1e-10 * scale,
        "{via_phis} vs {total}"
    );
    assert!(d.gauss_residual < 1e-10, "{}", d.gauss_residual);
}

#[test]
fn bad_wall_parameters_are_refused_naming_the_key() {
    let g = Grid::uniform(Geometry::Planar, 4, 4, 1.0, 1.0, Boundaries::column()).unwrap();
    for (t, e, key) in [
        (0.0, 3.0, "wall_thickness"),
        (-1e-3, 3.0, "wall_thickness"),
        (f64::NAN, 3.0, "wall_thickness"),
        (f64::INFINITY, 3.0, "wall_thickness"),
        (1e-3, 0.0, "wall_permittivity"),
        (1e-3, f64::NAN, "wall_permittivity"),
        (1e-3, -2.0, "wall_permittivity"),
    ] {
        match ElectrostaticsModel::new(g.clone(), insulating(t, e)) {
            Err(ElectrostaticsError::InvalidConfig(msg)) => assert!(msg.contains(key), "{msg}"),
            other => panic!("({t}, {e}) accepted: {other:?}"),
        }
    }
    let mut m = ElectrostaticsModel::new(g, insulating(1e-3, 3.0)).unwrap();
    for (charge, key) in [
        (
            WallCharge {
                west: vec![0.0; 3],
                ..WallCharge::default()
            },
            "sigma_wall_west",
        ),
        (
            WallCharge {
                north: vec![0.0, f64::NAN, 0.0, 0.0],
                ..WallCharge::default()
            },
            "sigma_wall_north",
        ),
    ] {
        match m.set_wall_charge(charge) {
            Err(ElectrostaticsError::InvalidInput(msg)) => assert!(msg.contains(key), "{msg}"),
            other => panic!("accepted: {other:?}"),
        }
    }
    assert_eq!(m.wall_charge(), &WallCharge::default());
}

/// Skipping compares the wall charge too: a changed sigma forces a solve,
/// an unchanged one allows the skip.
#[test]
fn a_changed_wall_charge_is_not_skipped() {
    let g = Grid::uniform(Geometry::Planar, 8, 2, L, 0.05, Boundaries::column()).unwrap();
    let n = g.n_cells();
    let cfg = ElectrostaticsConfig {
        skip_tolerance: 1e-6,
        ..insulating(T, EPS_W)
    };
    let mut m = ElectrostaticsModel::new(g, cfg).unwrap();
    let (a, q) = (vec![0.5; n], vec![0.0; n]);
    let first = m.solve(&[&a], &[&q]).unwrap().phi.clone();
    assert!(first.iter().all(|p| *p == 0.0));
    m.set_wall_charge(WallCharge {
        west: vec![SIGMA_W; 2],
        ..WallCharge::default()
    })
    .unwrap();
    let s = m.solve(&[&a], &[&q]).unwrap();
    assert!(!s.diagnostics.skipped);
    assert!(
        s.phi.iter().all(|p| *p < 0.0),
        "a negative wall charge alone: phi < 0"
    );
    let s = m.solve(&[&a], &[&q]).unwrap();
    assert!(s.diagnostics.skipped);
}

/// r-z column, wall at r = R (east): the layer is a cylindrical shell, so
/// `R_w = R ln(1 + t/R) / (eps0 eps_w)` (W1). With uniform q_v,
/// `phi = -q_v r^2 / (4k) + c`, the outward flux is `F = q_v R / 2` (Gauss)
/// and `phi_s = R_w (q_v R / 2 + sigma)` (W2): checked with t/R = 0.4, where
/// the planar `t / (eps0 eps_w)` would be 19 % off; phi is second order.
#[test]
fn cylindrical_wall_uses_the_shell_resistance() {
    let (r, t, sigma): (f64, f64, f64) = (0.05, 0.02, 1.5e-6);
    let k = VACUUM_PERMITTIVITY * EPS_M;
    let r_w = r * (t / r).ln_1p() / (VACUUM_PERMITTIVITY * EPS_W);
    let phi_s = r_w * (Q_V * r / 2.0 + sigma);
    let mut errs = Vec::new();
    for nx in [16, 32, 64] {
        let g = Grid::uniform(
            Geometry::Axisymmetric,
            nx,
            2,
            r,
            0.05,
            Boundaries::axisymmetric_column(),
        )
        .unwrap();
        let n = g.n_cells();
        let mut m = ElectrostaticsModel::new(g.clone(), insulating(t, EPS_W)).unwrap();
        m.set_wall_charge(WallCharge {
            east: vec![sigma; 2],
            ..WallCharge::default()
        })
        .unwrap();
        let sol = m.solve(&[vec![0.5; n]], &[vec![2.0 * Q_V; n]]).unwrap();
        for face in sol.wall.on_side(Side::East) {
            assert!(
                (face.e_normal - Q_V * r / (2.0 * k)).abs() < 1e-12 * face.e_normal.abs(),
                "{}",
                face.e_normal
            );
            assert!(
                (face.surface_potential - phi_s).abs() < 1e-12 * phi_s.abs(),
                "{} vs {phi_s}",
                face.surface_potential
            );
        }
        let e = (0..nx)
            .map(|i| {
                let x = g.xc(i);
                (sol.phi[i] - (phi_s + Q_V * (r * r - x * x) / (4.0 * k))).abs()
            })
            .fold(0.0f64, f64::max)
            / phi_s.abs();
        println!("r-z nx {nx}: phi max rel error {e:.3e}");
        errs.push(e);
    }
    for w in errs.windows(2) {
        let order = (w[0] / w[1]).log2();
        println!("r-z phi: order {order:.4}");
        assert!((order - 2.0).abs() < 0.1, "order {order}");
    }
    let planar = t / (VACUUM_PERMITTIVITY * EPS_W);
    assert!((planar / r_w - 1.0) > 0.15);
}

/// The multigrid backends (whose hierarchy reads the boundary-face
/// coefficients, here k_eff) reach the direct solve's phi with insulating
/// walls, thin and thick (k R_w / h from 0.4 to 70 on this grid).
#[test]
fn multigrid_backends_agree_with_the_direct_solve() {
    let g = Grid::uniform(Geometry::Planar, 40, 56, 0.2, 0.3, Boundaries::closed_box()).unwrap();
    let alpha = common::cells(&g, |x, z| if z < 0.15 { 0.4 + 0.2 * x } else { 0.02 });
    let q = common::cells(&g, |x, z| -1e-4 * (1.0 + 3.0 * x - z));
    let sigma = WallCharge {
        west: vec![-2e-6; 56],
        north: vec![1e-6; 40],
        ..WallCharge::default()
    };
    for t in [1e-3, 0.2] {
        let solve = |backend: Backend| {
            let cfg = ElectrostaticsConfig {
                wall: WallModel::Insulating {
                    thickness: t,
                    permittivity: 3.0,
                },
                ..config(PermittivityModel::LinearFit, backend, 1e-12)
            };
            let mut m = ElectrostaticsModel::new(g.clone(), cfg).unwrap();
            m.set_wall_charge(sigma.clone()).unwrap();
            m.solve(&[&alpha], &[&q]).unwrap().clone()
        };
        let direct = solve(Backend::Direct);
        let scale = direct.phi.iter().fold(0.0f64, |m, p| m.max(p.abs()));
        for backend in [
            Backend::Multigrid,
            Backend::MultigridCg,
            Backend::GalerkinCg,
        ] {
            let name = format!("{backend:?}");
            let s = solve(backend);
            let d = s
                .phi
                .iter()
                .zip(&direct.phi)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
                / scale;
            println!(
                "t {t}: {name} {} iterations, max diff {d:.2e}",
                s.diagnostics.iterations
            );
            assert!(d < 1e-9, "{name}: {d}");
        }
    }
}
