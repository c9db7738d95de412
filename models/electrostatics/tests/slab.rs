//! The 1-D slab of physics.md sec. 2 (x in [0, D], phi = 0 at both walls,
//! uniform q_v and eps_m):
//!   phi(x) = q_v x (D - x) / (2 eps_m eps0),  |dphi/dx|_wall = D q_v / (2 eps_m eps0),
//! Gauss's law on the discrete fluxes, and the field energy
//!   W = q_v^2 D^3 / (24 eps_m eps0) per unit wall area.
//!
//! Run: `cargo test --release -p electrostatics --test slab -- --nocapture`

mod common;

use common::{cells, config, error_norms, orders};
use electrostatics::{
    charge_density_from_charge_per_mass, Backend, ElectrostaticsModel, PermittivityModel,
    VACUUM_PERMITTIVITY as EPS0,
};
use solver::{Boundaries, Geometry, Grid, Side};

const D: f64 = 0.1; // m, slab width
const HEIGHT: f64 = 0.02; // m, extent along z (zero-gradient top and bottom)
const ALPHA: f64 = 0.4164;

#[test]
fn slab_potential_wall_field_gauss_and_energy() {
    let q_s = charge_density_from_charge_per_mass(2476.1, -0.222e-6); // C/m^3
    let q_v = q_s * ALPHA;
    let eps_m = PermittivityModel::LinearFit
        .mixture_permittivity(ALPHA)
        .unwrap();
    let exact = |x: f64, _z: f64| q_v * x * (D - x) / (2.0 * eps_m * EPS0);
    let wall_exact = D * q_v.abs() / (2.0 * eps_m * EPS0);
    let energy_exact = q_v * q_v * D.powi(3) / (24.0 * eps_m * EPS0) * HEIGHT;
    let ns = [16, 32, 64, 128];
    let (mut l2, mut mx, mut de) = (Vec::new(), Vec::new(), Vec::new());
    println!("1-D slab, D = {D} m, q_v = {q_v:.4e} C/m^3, eps_m = {eps_m:.4}");
    println!(
        "  exact: phi(D/2) = {:.2} V, |E|_wall = {wall_exact:.4e} V/m",
        exact(0.5 * D, 0.0)
    );
    for &n in &ns {
        let g = Grid::uniform(Geometry::Planar, n, 2, D, HEIGHT, Boundaries::column()).unwrap();
        let mut m = ElectrostaticsModel::new(
            g.clone(),
            config(PermittivityModel::LinearFit, Backend::Cg, 1e-12),
        )
        .unwrap();
        let s = m
            .solve(&[vec![ALPHA; g.n_cells()]], &[vec![q_s; g.n_cells()]])
            .unwrap();
        let d = &s.diagnostics;
        // Gauss's law to solver tolerance on the discrete fluxes.
        assert!(
            d.gauss_residual < 1e-10,
            "Gauss residual {:e}",
            d.gauss_residual
        );
        // The total charge is exact: q_v * D * HEIGHT per m depth.
        assert!((d.total_charge - q_v * D * HEIGHT).abs() < 1e-12 * (q_v * D * HEIGHT).abs());
        // By symmetry each wall carries half the charge, so the discrete wall
        // field equals the exact D q_v / (2 eps_m eps0) at every resolution.
        for side in [Side::West, Side::East] {
            for en in s.wall.normal_field_on(side) {
                // Negative bed: E points from the wall into the bed, E.n < 0.
                assert!(en < 0.0);
                assert!(
                    (en.abs() - wall_exact).abs() < 1e-9 * wall_exact,
                    "n = {n}: |E.n| = {} vs {wall_exact}",
                    en.abs()
                );
            }
        }
        assert!(s.wall.on_side(Side::South).next().is_none());
        let (e2, em) = error_norms(&g, &s.phi, &cells(&g, exact));
        l2.push(e2);
        mx.push(em);
        de.push((d.field_energy - energy_exact).abs());
        println!(
            "  n = {n:>4}: L2 {e2:.3e} V, max {em:.3e} V, energy {:.6e} J/m (exact {energy_exact:.6e}), Gauss {:.1e}, {} it",
            d.field_energy, d.gauss_residual, d.iterations
        );
    }
    let (o2, om, oe) = (orders(&l2), orders(&mx), orders(&de));
    println!("  orders: L2 {o2:.3?}, max {om:.3?}, energy {oe:.3?}");
    for o in o2.iter().chain(&om).chain(&oe) {
        assert!(*o >= 1.9, "order {o} < 1.9");
    }
    // The error is small in absolute terms too (peak |phi| is ~12.6 kV here).
    assert!(mx[3] < 1e-4 * exact(0.5 * D, 0.0).abs());
}

/// The discrete field energy equals (1/2) sum q_v phi V (Green's identity
/// with grounded walls and no-flux sides) on a 2-D, non-uniform charge.
#[test]
fn field_energy_equals_half_charge_times_potential() {
    let g = Grid::uniform(Geometry::Planar, 24, 60, 0.1, 0.5, Boundaries::column()).unwrap();
    let alpha = cells(&g, |x, z| if z < 0.247 { 0.4 + 0.5 * x } else { 0.01 });
    let q = cells(&g, |x, z| -1e-4 * (1.0 + 10.0 * x * z));
    let mut m = ElectrostaticsModel::new(
        g.clone(),
        config(
            PermittivityModel::bruggeman_glass_in_air(),
            Backend::Cg,
            1e-12,
        ),
    )
    .unwrap();
    let s = m.solve(&[alpha], &[q]).unwrap();
    let mut half_q_phi = 0.0;
    for k in 0..g.nz() {
        for i in 0..g.nx() {
            let p = g.idx(i, k);
            half_q_phi += 0.5 * s.charge_density[p] * s.phi[p] * g.cell_volume(i, k);
        }
    }
    let w = s.diagnostics.field_energy;
    assert!(w > 0.0);
    assert!((w - half_q_phi).abs() < 1e-9 * w, "{w} vs {half_q_phi}");
    assert!(s.diagnostics.gauss_residual < 1e-9);
}
