//! Minimum fluidization through the full two-fluid step: a slow velocity
//! sweep of an MGB bed in a 1-D column rises along the Ergun line of the
//! same drag law and saturates at the bed's buoyant weight per area; the
//! Umf where the two meet lies within 5 % of the value of the same drag law
//! at the simulated fixed-bed voidage.

use solver::two_fluid::drag::exchange_coefficient;
use solver::two_fluid::{InitialState, Inlet, TwoFluidConfig, TwoFluidModel};
use solver::{Boundaries, BoundaryKind, Geometry, Grid};

#[test]
fn velocity_sweep_follows_ergun_and_saturates_at_the_weight() {
    let bounds = Boundaries {
        west: BoundaryKind::Symmetry,
        east: BoundaryKind::Symmetry,
        ..Boundaries::column()
    };
    let (lz, nz, h0, a0) = (0.25, 50, 0.1, 0.55);
    let grid = Grid::uniform(Geometry::Planar, 1, nz, 0.01, lz, bounds).unwrap();
    let mut cfg = TwoFluidConfig::bubbling_bed();
    cfg.inlet = Some(Inlet {
        superficial_velocity: 0.0,
        profile: None,
    });
    let init = InitialState::layered(&grid, &[a0], h0, 1e-6);
    let mut model = TwoFluidModel::new(grid, cfg.clone(), init).unwrap();
    let ph = cfg.solids[0].clone();
    let area = 0.01;
    let weight =
        model.mass_balance(0).initial * (1.0 - cfg.gas.density / ph.density) * cfg.gravity / area;
    // Settle at rest first, then sweep up slowly.
    model.advance_to(0.6).unwrap();
    let velocities: Vec<f64> = (1..=14).map(|j| 0.01 * j as f64).collect();
    let mut points = Vec::new();
    let dz = lz / nz as f64;
    // Ergun pressure drop of the same drag law over a solids profile:
    // sum over the bed of K(a_s, U/a_g) U / a_g^2 dz.
    let ergun = |u: f64, profile: &[f64]| {
        profile
            .iter()
            .filter(|a| **a > 0.1)
            .map(|&a| {
                let eps = 1.0 - a;
                exchange_coefficient(
                    cfg.drag,
                    a,
                    eps,
                    cfg.gas.density,
                    cfg.gas.viscosity,
                    ph.diameter,
                    u / eps,
                ) * u
                    / (eps * eps)
                    * dz
            })
            .sum::<f64>()
    };
    for &u in &velocities {
        model.set_superficial_velocity(u).unwrap();
        let t = model.time();
        model.advance_to(t + 0.4).unwrap();
        let dp = model.pressure_drop();
        let profile = model.solids_profile();
        let erg = ergun(u, &profile);
        println!(
            "U0 {u:.3} m/s: dP {dp:8.2} Pa, Ergun of the profile {erg:8.2} Pa, W/A {weight:.2} Pa"
        );
        points.push((u, dp, profile));
    }
    let fixed: Vec<_> = points.iter().filter(|p| p.1 < 0.85 * weight).collect();
    let plateau: Vec<_> = points
        .iter()
        .filter(|p| ergun(p.0, &points[0].2) > 1.5 * weight)
        .collect();
    assert!(
        fixed.len() >= 3 && plateau.len() >= 3,
        "sweep does not bracket Umf"
    );
    for (u, dp, prof) in &fixed {
        let e = ergun(*u, prof);
        assert!(
            (dp - e).abs() < 0.05 * e,
            "fixed bed at {u}: dP {dp} vs Ergun {e}"
        );
    }
    for (u, dp, _) in &plateau {
        assert!(
            (dp - weight).abs() < 0.02 * weight,
            "fluidized at {u}: dP {dp} vs W/A {weight}"
        );
    }
    // Umf of the drag law at the simulated voidage (the profile of the last
    // fixed-bed point): Ergun(U) = W/A, by bisection.
    let last_fixed = &fixed[fixed.len() - 1].2;
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..100 {
        let m = 0.5 * (lo + hi);
        if ergun(m, last_fixed) > weight {
            hi = m;
        } else {
            lo = m;
        }
    }
    let umf_law = 0.5 * (lo + hi);
    let eps = 1.0
        - last_fixed.iter().filter(|a| **a > 0.1).sum::<f64>()
            / last_fixed.iter().filter(|a| **a > 0.1).count() as f64;
    let height = last_fixed.iter().filter(|a| **a > 0.1).count() as f64 * dz;
    // Simulated Umf: the curve dP = c U + d U^2 fitted to the fixed-bed points
    // meets the plateau.
    let level = plateau.iter().map(|p| p.1).sum::<f64>() / plateau.len() as f64;
    let (s11, s12, s22, b1, b2) = fixed.iter().fold((0.0, 0.0, 0.0, 0.0, 0.0), |a, p| {
        let (u, y) = (p.0, p.1);
        (
            a.0 + u * u,
            a.1 + u * u * u,
            a.2 + u.powi(4),
            a.3 + u * y,
            a.4 + u * u * y,
        )
    });
    let det = s11 * s22 - s12 * s12;
    let (c, d) = ((b1 * s22 - b2 * s12) / det, (s11 * b2 - s12 * b1) / det);
    let umf_sim = (-c + (c * c + 4.0 * d * level).sqrt()) / (2.0 * d);
    println!("voidage {eps:.4}, bed height {height:.4} m: Umf simulated {umf_sim:.5} m/s, drag law {umf_law:.5} m/s");
    assert!(
        (umf_sim - umf_law).abs() <= 0.05 * umf_law,
        "Umf {umf_sim} vs {umf_law}"
    );
}
