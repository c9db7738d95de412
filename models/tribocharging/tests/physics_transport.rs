//! Charge transport (physics.md 3.5): conservation, boundedness, upwind order, exact
//! diffusion solutions with measured orders, and the wall flux against the
//! 0-D bulk balance of physics.md 3.4.
//!
//! Run with `cargo test -p tribocharging --release --test physics_transport -- --nocapture`
//! to see the measured errors and orders.

mod common;
use common::*;

use solver::{Boundaries, BoundaryKind, Field, Geometry, Grid, Location};
use std::f64::consts::PI;
use tribocharging::enhanced_flux::WallFluxLaw;
use tribocharging::transport::{
    AdvectionForm, ChargeTransport, ChargeTransportConfig, TransportInputs, WallFluxForm,
};

struct Inputs {
    m_old: Field,
    m_new: Field,
    ux: Field,
    uz: Field,
    d: Field,
    theta: Field,
}

impl Inputs {
    fn view(&self) -> TransportInputs<'_> {
        TransportInputs {
            mass_concentration_old: &self.m_old,
            mass_concentration_new: &self.m_new,
            velocity_x: &self.ux,
            velocity_z: &self.uz,
            dispersion: &self.d,
            granular_temperature: &self.theta,
        }
    }

    fn still(g: &Grid, m: f64, d: f64, theta: f64) -> Self {
        Self {
            m_old: Field::constant(g, Location::Cell, m),
            m_new: Field::constant(g, Location::Cell, m),
            ux: Field::zeros(g, Location::FaceX),
            uz: Field::zeros(g, Location::FaceZ),
            d: Field::constant(g, Location::Cell, d),
            theta: Field::constant(g, Location::Cell, theta),
        }
    }
}

/// Shape of the (Stokes, in r-z) stream function on the unit square: vanishes on
/// the boundary; in r-z it goes as r^2 at the axis so the velocity stays regular.
fn psi_shape(geometry: Geometry, x: f64, z: f64) -> f64 {
    let planar = x * (1.0 - x) * z * (1.0 - z) * (1.0 + 0.5 * x);
    match geometry {
        Geometry::Planar => planar,
        Geometry::Axisymmetric => planar * x,
    }
}

/// A recirculating solid flow whose upwinded mass flux is exactly divergence-free:
/// the face mass flow rates are differences of a node stream function psi that
/// vanishes on the boundary (and on the axis), and U = F / M_upwind.
fn recirculation(g: &Grid, m: &Field, strength: f64) -> (Field, Field) {
    let (nx, nz) = (g.nx(), g.nz());
    let (lx, lz) = (g.lx(), g.lz());
    let x0 = g.x_faces()[0];
    let psi = |i: usize, k: usize| {
        let x = (g.x_faces()[i] - x0) / lx;
        let z = g.z_faces()[k] / lz;
        strength * psi_shape(g.geometry(), x, z)
    };
    let mut ux = Field::zeros(g, Location::FaceX);
    let mut uz = Field::zeros(g, Location::FaceZ);
    for k in 0..nz {
        for i in 1..nx {
            let rate = psi(i, k + 1) - psi(i, k); // mass flow rate through the face [kg/s]
            let f = rate / g.x_face_area(i, k);
            let m_up = if f > 0.0 { m.at(i - 1, k) } else { m.at(i, k) };
            *ux.at_mut(i, k) = f / m_up;
        }
    }
    for k in 1..nz {
        for i in 0..nx {
            let rate = -(psi(i + 1, k) - psi(i, k));
            let f = rate / g.z_face_area(i);
            let m_up = if f > 0.0 { m.at(i, k - 1) } else { m.at(i, k) };
            *uz.at_mut(i, k) = f / m_up;
        }
    }
    (ux, uz)
}

fn column(geometry: Geometry, nx: usize, nz: usize) -> Grid {
    let b = match geometry {
        Geometry::Planar => Boundaries::column(),
        Geometry::Axisymmetric => Boundaries::axisymmetric_column(),
    };
    Grid::from_faces(
        geometry,
        Grid::stretched_faces(nx, 0.05, 0.93).unwrap(),
        Grid::stretched_faces(nz, 0.25, 1.04).unwrap(),
        b,
    )
    .unwrap()
}

fn pseudo_random(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed;
    (0..n)
        .map(|_| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        })
        .collect()
}

#[test]
fn charge_is_conserved_to_round_off() {
    let mut worst = 0.0f64;
    for geometry in [Geometry::Planar, Geometry::Axisymmetric] {
        let g = column(geometry, 12, 20);
        let n = g.n_cells();
        let r = pseudo_random(4 * n, 7);
        let m = Field::from_vec(
            &g,
            Location::Cell,
            (0..n).map(|p| 900.0 + 300.0 * r[p]).collect(),
        )
        .unwrap();
        let (ux, uz) = recirculation(&g, &m, 0.02);
        let inputs = Inputs {
            m_old: m.clone(),
            m_new: m.clone(),
            ux,
            uz,
            d: Field::from_vec(
                &g,
                Location::Cell,
                (0..n).map(|p| 1e-6 * (0.5 + r[n + p])).collect(),
            )
            .unwrap(),
            theta: Field::from_vec(
                &g,
                Location::Cell,
                (0..n).map(|p| 1e-2 * (0.5 + r[2 * n + p])).collect(),
            )
            .unwrap(),
        };
        for form in [
            AdvectionForm::ContinuityCorrected,
            AdvectionForm::Conservative,
        ] {
            for wall_form in [WallFluxForm::Robin, WallFluxForm::DirectFlux] {
                for law in [WallFluxLaw::Plain, WallFluxLaw::Reduced5_15] {
                    let mut cfg = ChargeTransportConfig::new(wall(law));
                    cfg.advection_form = form;
                    cfg.wall_flux_form = wall_form;
                    let mut t = ChargeTransport::new(g.clone(), cfg).unwrap();
                    let mut chi = Field::from_vec(
                        &g,
                        Location::Cell,
                        (0..n).map(|p| -1e-5 * r[3 * n + p]).collect(),
                    )
                    .unwrap();
                    for _ in 0..5 {
                        let rep = t.step(&mut chi, &inputs.view(), 2.0).unwrap();
                        // Consistent inputs: the continuity residual vanishes, both forms conserve.
                        let scale = rep.charge_after.abs().max(rep.wall_charge_in.abs());
                        let err = (rep.charge_after - rep.charge_before - rep.wall_charge_in).abs()
                            / scale;
                        assert!(
                            err < 1e-12,
                            "{geometry:?} {form:?} {wall_form:?} {law:?}: {err:e}"
                        );
                        worst = worst.max(err);
                        assert!(rep.continuity_source.abs() < 1e-12 * scale);
                        assert!(rep.wall_charge_in < 0.0); // chi_eq < 0: negative charge flows in
                        assert_eq!(rep.outlet_charge_out, 0.0);
                    }
                }
            }
        }
    }
    println!("conservation: worst |dQ - wall inflow| / |Q| over 80 steps (planar + axisymmetric, all forms) = {worst:.2e}");
}

#[test]
fn balance_closes_with_inconsistent_inputs_and_an_outflow() {
    // M and U that do not satisfy continuity, plus solids leaving through the outlet:
    // the conservative form conserves exactly; the corrected form's balance closes
    // once the reported continuity source is included.
    for geometry in [Geometry::Planar, Geometry::Axisymmetric] {
        let g = column(geometry, 10, 14);
        let n = g.n_cells();
        let r = pseudo_random(8 * n + 200, 11);
        let cell = |o: usize, a: f64, b: f64| {
            Field::from_vec(
                &g,
                Location::Cell,
                (0..n).map(|p| a + b * r[o + p]).collect(),
            )
            .unwrap()
        };
        let nfx = (g.nx() + 1) * g.nz();
        let nfz = g.nx() * (g.nz() + 1);
        let inputs = Inputs {
            m_old: cell(0, 800.0, 400.0),
            m_new: cell(n, 800.0, 400.0),
            ux: Field::from_vec(
                &g,
                Location::FaceX,
                (0..nfx).map(|p| 0.1 * (r[2 * n + p] - 0.5)).collect(),
            )
            .unwrap(),
            uz: Field::from_vec(
                &g,
                Location::FaceZ,
                (0..nfz).map(|p| 0.1 * r[4 * n + p]).collect(),
            )
            .unwrap(),
            d: cell(6 * n, 1e-7, 1e-6),
            theta: cell(7 * n, 1e-3, 1e-2),
        };
        for form in [
            AdvectionForm::ContinuityCorrected,
            AdvectionForm::Conservative,
        ] {
            let mut cfg = ChargeTransportConfig::new(wall(WallFluxLaw::Plain));
            cfg.advection_form = form;
            let mut t = ChargeTransport::new(g.clone(), cfg).unwrap();
            let mut chi = Field::constant(&g, Location::Cell, -2e-6);
            let rep = t.step(&mut chi, &inputs.view(), 0.5).unwrap();
            let scale = rep.charge_before.abs();
            assert!(rep.outlet_charge_out < 0.0); // negative charge leaves with the solids
            println!("{geometry:?} {form:?}, inconsistent inputs + outflow: balance error / Q = {:.2e}, continuity source / Q = {:.2e}", rep.balance_error() / scale, rep.continuity_source / scale);
            assert!(
                rep.balance_error().abs() < 1e-12 * scale,
                "{geometry:?} {form:?}: {:e}",
                rep.balance_error() / scale
            );
            match form {
                AdvectionForm::Conservative => assert_eq!(rep.continuity_source, 0.0),
                AdvectionForm::ContinuityCorrected => {
                    assert!(rep.continuity_source.abs() > 1e-6 * scale)
                }
            }
        }
    }
}

#[test]
fn advective_form_is_bounded_and_keeps_a_uniform_charge() {
    let g = column(Geometry::Axisymmetric, 10, 14);
    let n = g.n_cells();
    let r = pseudo_random(8 * n, 3);
    let nfx = (g.nx() + 1) * g.nz();
    let nfz = g.nx() * (g.nz() + 1);
    let mut inputs = Inputs {
        m_old: Field::from_vec(
            &g,
            Location::Cell,
            (0..n).map(|p| 10.0 + 1000.0 * r[p]).collect(),
        )
        .unwrap(),
        m_new: Field::from_vec(
            &g,
            Location::Cell,
            (0..n).map(|p| 10.0 + 1000.0 * r[n + p]).collect(),
        )
        .unwrap(),
        ux: Field::from_vec(
            &g,
            Location::FaceX,
            (0..nfx).map(|p| 0.3 * (r[2 * n + p] - 0.5)).collect(),
        )
        .unwrap(),
        uz: Field::from_vec(
            &g,
            Location::FaceZ,
            (0..nfz).map(|p| 0.3 * (r[4 * n + p] - 0.5)).collect(),
        )
        .unwrap(),
        d: Field::constant(&g, Location::Cell, 1e-6),
        theta: Field::constant(&g, Location::Cell, 0.0), // k = 0: no wall flux
    };
    let mut t = ChargeTransport::new(
        g.clone(),
        ChargeTransportConfig::new(wall(WallFluxLaw::Plain)),
    )
    .unwrap();
    // Uniform stays uniform.
    let mut chi = Field::constant(&g, Location::Cell, -3e-6);
    t.step(&mut chi, &inputs.view(), 1.0).unwrap();
    assert!(chi.as_slice().iter().all(|v| (v + 3e-6).abs() < 1e-17));
    // Random data in [-1e-5, 0] stays in that interval (discrete maximum principle).
    let mut chi = Field::from_vec(
        &g,
        Location::Cell,
        (0..n).map(|p| -1e-5 * r[6 * n + p]).collect(),
    )
    .unwrap();
    for _ in 0..3 {
        t.step(&mut chi, &inputs.view(), 5.0).unwrap();
        assert!(chi
            .as_slice()
            .iter()
            .all(|v| *v <= 1e-20 && *v >= -1e-5 - 1e-20));
    }
    // With a huge charging velocity the Robin wall value never overshoots chi_eq.
    inputs.theta = Field::constant(&g, Location::Cell, 1e3);
    inputs.d = Field::constant(&g, Location::Cell, 1e-9);
    let mut chi = Field::constant(&g, Location::Cell, 0.0);
    t.step(&mut chi, &inputs.view(), 1e6).unwrap();
    assert!(chi
        .as_slice()
        .iter()
        .all(|v| *v >= CHI_EQ * (1.0 + 1e-12) && *v <= 0.0));
}

/// Pure advection (D = 0, no wall flux) of chi = psi(x, z), a function of the
/// stream function of the recirculation: an exact steady solution, U.grad psi = 0.
/// Returns the volume-weighted L1 change after `t_end` at a Courant number of 0.5.
fn advected_stream_function_error(geometry: Geometry, n: usize) -> f64 {
    let b = match geometry {
        Geometry::Planar => Boundaries::closed_box(),
        Geometry::Axisymmetric => Boundaries {
            west: BoundaryKind::Axis,
            ..Boundaries::closed_box()
        },
    };
    let g = Grid::uniform(geometry, n, n, 0.1, 0.1, b).unwrap();
    let m = Field::constant(&g, Location::Cell, 1000.0);
    let strength = match geometry {
        Geometry::Planar => 0.5,
        Geometry::Axisymmetric => 0.05,
    };
    let (ux, uz) = recirculation(&g, &m, strength);
    let u_max = ux
        .as_slice()
        .iter()
        .chain(uz.as_slice())
        .fold(0.0f64, |a, v| a.max(v.abs()));
    let inputs = Inputs {
        m_old: m.clone(),
        m_new: m,
        ux,
        uz,
        d: Field::zeros(&g, Location::Cell),
        theta: Field::zeros(&g, Location::Cell),
    };
    let psi = |x: f64, z: f64| 16.0 * psi_shape(geometry, x / 0.1, z / 0.1);
    let chi0 = Field::from_fn_cells(&g, psi);
    let mut chi = chi0.clone();
    let mut t = ChargeTransport::new(
        g.clone(),
        ChargeTransportConfig::new(wall(WallFluxLaw::Plain)),
    )
    .unwrap();
    let h = 0.1 / n as f64;
    let dt = 0.5 * h / u_max;
    let t_end = 0.05 / u_max; // half the box at the fastest speed
    let steps = (t_end / dt).round() as usize;
    for _ in 0..steps {
        t.step(&mut chi, &inputs.view(), dt).unwrap();
    }
    let mut e = 0.0;
    for k in 0..n {
        for i in 0..n {
            e += (chi.at(i, k) - chi0.at(i, k)).abs() * g.cell_volume(i, k);
        }
    }
    e / g.total_volume()
}

#[test]
fn upwind_advection_of_a_steady_solution_is_first_order() {
    for geometry in [Geometry::Planar, Geometry::Axisymmetric] {
        let mut prev: Option<f64> = None;
        for n in [12usize, 24, 48] {
            let e = advected_stream_function_error(geometry, n);
            if let Some(p) = prev {
                let order = (p / e).log2();
                println!("advection of chi = psi ({geometry:?}), n = {n:3}, Courant 0.5: L1 error {e:.3e}, observed order {order:.3}");
                assert!(order > 0.85 && order < 1.2, "advection order {order}");
            } else {
                println!("advection of chi = psi ({geometry:?}), n = {n:3}, Courant 0.5: L1 error {e:.3e}");
            }
            prev = Some(e);
        }
    }
}

/// Backward-Euler diffusion of the cosine mode on [0, 1] with zero flux at both ends:
/// returns (max error vs the continuous exact solution, max error vs the semi-discrete one).
fn cosine_mode_errors(n: usize, steps: usize, along_z: bool) -> (f64, f64, f64) {
    let d = 1e-3;
    let t_end = 1.0 / (PI * PI * d); // one e-folding
    let dt = t_end / steps as f64;
    let b = Boundaries {
        west: BoundaryKind::Symmetry,
        east: BoundaryKind::Symmetry,
        south: BoundaryKind::Inlet,
        north: BoundaryKind::Outlet,
    };
    let (nx, nz) = if along_z { (1, n) } else { (n, 1) };
    let g = Grid::uniform(Geometry::Planar, nx, nz, 1.0, 1.0, b).unwrap();
    let inputs = Inputs::still(&g, 1200.0, d, 1e-2);
    let mut t = ChargeTransport::new(
        g.clone(),
        ChargeTransportConfig::new(wall(WallFluxLaw::Plain)),
    )
    .unwrap();
    let coord = |x: f64, z: f64| if along_z { z } else { x };
    let mut chi = Field::from_fn_cells(&g, |x, z| (PI * coord(x, z)).cos());
    for _ in 0..steps {
        t.step(&mut chi, &inputs.view(), dt).unwrap();
    }
    let h = 1.0 / n as f64;
    let lambda_h = 4.0 / (h * h) * (0.5 * PI * h).sin().powi(2);
    let amp_exact = (-d * PI * PI * t_end).exp();
    let amp_semi = (-d * lambda_h * t_end).exp();
    let amp_be = (1.0 + d * lambda_h * dt).powi(-(steps as i32));
    let mut e = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..g.nz() {
        for i in 0..g.nx() {
            let c = (PI * coord(g.xc(i), g.zc(k))).cos();
            let v = chi.at(i, k);
            e.0 = e.0.max((v - amp_exact * c).abs());
            e.1 = e.1.max((v - amp_semi * c).abs());
            e.2 = e.2.max((v - amp_be * c).abs());
        }
    }
    e
}

#[test]
fn diffusion_of_a_cosine_mode_has_second_order_in_space_first_in_time() {
    for along_z in [false, true] {
        // The discrete mode is an exact eigenvector: the solution is (1 + D lambda_h dt)^-n cos.
        let (_, _, e_be) = cosine_mode_errors(24, 10, along_z);
        assert!(e_be < 1e-13, "{e_be:e}");
        // Space: dt ~ h^2 so the time error shrinks at the same rate.
        let mut prev: Option<f64> = None;
        for n in [16usize, 32, 64] {
            let steps = n * n / 16;
            let (e, _, _) = cosine_mode_errors(n, steps, along_z);
            if let Some(p) = prev {
                let order = (p / e).log2();
                println!("cosine mode ({}), n = {n:3}, dt ~ h^2: max error {e:.3e}, observed order {order:.3}", if along_z { "z" } else { "x" });
                assert!((order - 2.0).abs() < 0.1, "space order {order}");
            } else {
                println!(
                    "cosine mode ({}), n = {n:3}, dt ~ h^2: max error {e:.3e}",
                    if along_z { "z" } else { "x" }
                );
            }
            prev = Some(e);
        }
    }
    // Time: against the semi-discrete exact solution exp(-D lambda_h t) the error is
    // purely temporal.
    let mut prev: Option<f64> = None;
    for steps in [20usize, 40, 80, 160] {
        let (_, e, _) = cosine_mode_errors(32, steps, false);
        if let Some(p) = prev {
            let order = (p / e).log2();
            println!("cosine mode, n = 32, {steps:3} steps: error vs semi-discrete {e:.3e}, observed time order {order:.3}");
            assert!((order - 1.0).abs() < 0.05, "time order {order}");
        } else {
            println!("cosine mode, n = 32, {steps:3} steps: error vs semi-discrete {e:.3e}");
        }
        prev = Some(e);
    }
}

/// J0 by its power series (|x| < 4 here).
fn bessel_j0(x: f64) -> f64 {
    let mut term = 1.0;
    let mut sum = 1.0;
    for m in 1..60 {
        term *= -(x * x / 4.0) / (m * m) as f64;
        sum += term;
    }
    sum
}

#[test]
fn radial_diffusion_of_a_bessel_mode_is_second_order() {
    // chi = J0(j r / R) exp(-D j^2 t / R^2), j = 3.8317... the first zero of J1 (zero flux at R).
    let j11 = 3.831_705_970_207_512_3;
    let (radius, d) = (0.05, 1e-6);
    let t_end = 0.5 * radius * radius / (d * j11 * j11);
    let b = Boundaries {
        west: BoundaryKind::Axis,
        east: BoundaryKind::Symmetry,
        south: BoundaryKind::Inlet,
        north: BoundaryKind::Outlet,
    };
    let mut prev: Option<f64> = None;
    for n in [16usize, 32, 64] {
        let g = Grid::uniform(Geometry::Axisymmetric, n, 1, radius, 0.01, b).unwrap();
        let inputs = Inputs::still(&g, 1000.0, d, 1e-2);
        let mut t = ChargeTransport::new(
            g.clone(),
            ChargeTransportConfig::new(wall(WallFluxLaw::Plain)),
        )
        .unwrap();
        let mut chi = Field::from_fn_cells(&g, |r, _| bessel_j0(j11 * r / radius));
        let steps = n * n / 8;
        for _ in 0..steps {
            t.step(&mut chi, &inputs.view(), t_end / steps as f64)
                .unwrap();
        }
        let amp = (-d * j11 * j11 * t_end / (radius * radius)).exp();
        let e = (0..n)
            .map(|i| (chi.at(i, 0) - amp * bessel_j0(j11 * g.xc(i) / radius)).abs())
            .fold(0.0, f64::max);
        if let Some(p) = prev {
            let order = (p / e).log2();
            println!("Bessel mode (axisymmetric), n = {n:3}, dt ~ h^2: max error {e:.3e}, observed order {order:.3}");
            assert!((order - 2.0).abs() < 0.15, "order {order}");
        } else {
            println!("Bessel mode (axisymmetric), n = {n:3}, dt ~ h^2: max error {e:.3e}");
        }
        prev = Some(e);
    }
}

#[test]
fn well_mixed_column_charges_with_the_bulk_time_constant() {
    // D so large that chi is uniform: d<chi>/dt = (S/V) k (chi_eq - chi) with S/V = 2/R
    // (= 4/D, physics.md 3.4); backward Euler gives (1 + dt/tau)^-n exactly for the mean.
    let radius = 0.05;
    let g = Grid::uniform(
        Geometry::Axisymmetric,
        8,
        4,
        radius,
        0.1,
        Boundaries::axisymmetric_column(),
    )
    .unwrap();
    let theta = 1e-2;
    let k = wall_charging_velocity(theta);
    let tau = radius / (2.0 * k);
    for (law, target, rate) in [
        (WallFluxLaw::Plain, CHI_EQ, k),
        (WallFluxLaw::Reduced5_15, -6e-5, k * CHI_EQ / -6e-5),
    ] {
        let tau_law = radius / (2.0 * rate);
        let inputs = Inputs::still(&g, 1000.0, 1e3 * rate * radius, theta);
        let mut t = ChargeTransport::new(g.clone(), ChargeTransportConfig::new(wall(law))).unwrap();
        let mut chi = Field::constant(&g, Location::Cell, 0.0);
        let (steps, dt) = (50, tau_law / 10.0);
        for _ in 0..steps {
            t.step(&mut chi, &inputs.view(), dt).unwrap();
        }
        let mean = chi
            .as_slice()
            .iter()
            .zip(0..)
            .map(|(v, p)| v * g.cell_volume(p % 8, p / 8))
            .sum::<f64>()
            / g.total_volume();
        let expect = target * (1.0 - (1.0 + dt / tau_law).powi(-steps));
        println!("well-mixed column {law:?}: mean chi {mean:.6e}, 0-D backward Euler {expect:.6e} (tau = {tau_law:.4e} s)");
        assert!(
            ((mean - expect) / expect).abs() < 1e-4,
            "{mean} vs {expect}"
        );
    }
    assert!(tau > 0.0);
}

#[test]
fn bad_inputs_are_errors() {
    let g = column(Geometry::Planar, 4, 5);
    let inputs = Inputs::still(&g, 1000.0, 1e-6, 1e-2);
    let mut t = ChargeTransport::new(
        g.clone(),
        ChargeTransportConfig::new(wall(WallFluxLaw::Plain)),
    )
    .unwrap();
    let mut chi = Field::zeros(&g, Location::Cell);
    assert!(matches!(
        t.step(&mut chi, &inputs.view(), 0.0),
        Err(e) if e.to_string().contains("invalid parameter `dt`")
    ));
    assert!(matches!(
        t.step(&mut chi, &inputs.view(), f64::NAN),
        Err(e) if e.to_string().contains("invalid parameter `dt`")
    ));
    let mut wrong = Field::zeros(&g, Location::FaceX);
    assert!(matches!(
        t.step(&mut wrong, &inputs.view(), 1.0),
        Err(e) if e.to_string().contains("size mismatch for charge per mass")
    ));
    let mut bad = Inputs::still(&g, 1000.0, 1e-6, 1e-2);
    *bad.d.at_mut(1, 1) = -1.0;
    assert!(matches!(
        t.step(&mut chi, &bad.view(), 1.0),
        Err(e) if e.to_string().contains("invalid parameter `dispersion`")
    ));
    let mut bad = Inputs::still(&g, 1000.0, 1e-6, 1e-2);
    *bad.m_new.at_mut(0, 0) = f64::NAN;
    assert!(matches!(
        t.step(&mut chi, &bad.view(), 1.0),
        Err(e) if e.to_string().contains("invalid value: mass concentration (new) is")
    ));
    let other = column(Geometry::Planar, 5, 5);
    let mismatched = Inputs::still(&other, 1000.0, 1e-6, 1e-2);
    assert!(matches!(
        t.step(&mut chi, &mismatched.view(), 1.0),
        Err(e) if e.to_string().contains("size mismatch for mass concentration (old)")
    ));
    // 5.15 outside its validity, 5.14 with opposite signs or a zero charge
    // are configuration errors; 5.14 with |chi_wall| > |chi_eq| is allowed.
    let mut w = wall(WallFluxLaw::Reduced5_15);
    w.chi_wall = -1e-2;
    assert!(matches!(
        ChargeTransport::new(g.clone(), ChargeTransportConfig::new(w)),
        Err(e) if e.to_string().contains("outside the validity range: eq. 5.15 needs chi_eq and chi_wall of one sign")
    ));
    let mut w = wall(WallFluxLaw::Enhanced5_14);
    w.chi_wall = -1e-2;
    assert!(ChargeTransport::new(g.clone(), ChargeTransportConfig::new(w)).is_ok());
    for (chi_eq, chi_wall, why) in [
        (
            -1.2e-3,
            6e-5,
            "eq. 5.14 needs chi_eq and chi_wall of one sign",
        ),
        (0.0, -6e-5, "invalid parameter `chi_eq`"),
        (-1.2e-3, 0.0, "invalid parameter `chi_wall`"),
    ] {
        let mut w = wall(WallFluxLaw::Enhanced5_14);
        (w.chi_eq, w.chi_wall) = (chi_eq, chi_wall);
        assert!(matches!(
            ChargeTransport::new(g.clone(), ChargeTransportConfig::new(w)),
            Err(e) if e.to_string().contains(why)
        ));
    }
    let mut w = wall(WallFluxLaw::Plain);
    w.particle_density = -1.0;
    assert!(matches!(
        ChargeTransport::new(g, ChargeTransportConfig::new(w)),
        Err(e) if e.to_string().contains("invalid parameter `particle_density`")
    ));
}

/// Eq. 5.14 of physics.md 3.6 through the field transport: (a) with charges of
/// the sign of chi_eq and |chi_wall| <= |chi_eq| it is 5.15, (b) with
/// |chi_wall| > |chi_eq| it is the plain flux, on a stretched grid with a
/// recirculating flow and a Theta gradient, in both wall forms.
#[test]
fn enhanced_5_14_is_5_15_or_plain_where_its_max_says() {
    let g = column(Geometry::Planar, 6, 5);
    let mut inputs = Inputs::still(&g, 1000.0, 1e-6, 1e-2);
    let (ux, uz) = recirculation(&g, &inputs.m_new, 1e-3);
    (inputs.ux, inputs.uz) = (ux, uz);
    for (p, v) in inputs.theta.as_mut_slice().iter_mut().enumerate() {
        *v = 1e-3 * (1.0 + p as f64); // a Theta gradient: k differs per wall face
    }
    let run = |law: WallFluxLaw, chi_wall: f64, form: WallFluxForm| {
        let mut w = wall(law);
        w.chi_wall = chi_wall;
        let mut config = ChargeTransportConfig::new(w);
        config.wall_flux_form = form;
        let mut t = ChargeTransport::new(g.clone(), config).unwrap();
        let mut chi = Field::zeros(&g, Location::Cell);
        for _ in 0..20 {
            let r = t.step(&mut chi, &inputs.view(), 50.0).unwrap();
            assert!(r.balance_error().abs() <= 1e-12 * r.charge_after.abs().max(1e-30));
        }
        chi
    };
    for form in [WallFluxForm::Robin, WallFluxForm::DirectFlux] {
        let a = run(WallFluxLaw::Enhanced5_14, -6e-5, form);
        let b = run(WallFluxLaw::Reduced5_15, -6e-5, form);
        let c = run(WallFluxLaw::Plain, -6e-5, form);
        let scale = a.as_slice().iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(scale > 1e-7, "the bed charged: {scale}");
        let diff = |x: &Field, y: &Field| {
            x.as_slice()
                .iter()
                .zip(y.as_slice())
                .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()))
        };
        assert!(
            diff(&a, &b) <= 1e-14 * scale,
            "5.14 vs 5.15 ({form:?}): {}",
            diff(&a, &b)
        );
        assert!(
            diff(&a, &c) > 1e-3 * scale,
            "5.15 must differ from plain here"
        );
        // |chi_wall| > |chi_eq|: max picks chi/chi_eq, the plain flux.
        let d = run(WallFluxLaw::Enhanced5_14, -1e-2, form);
        assert!(diff(&d, &c) <= 1e-14 * scale, "5.14 vs plain ({form:?})");
    }
}

/// A charge of the opposite sign crossing zero within one step: the backward-Euler
/// step of one closed cell satisfies (chi' - chi) V/dt = A J_5.14(chi_w) with the
/// library's [`tribocharging::enhanced_flux::enhanced_flux`], chi_w the wall
/// charge (chi' for the direct flux, the Robin face value otherwise), whichever
/// branch the step ends on; neither linear law alone does when the branch changes.
#[test]
fn enhanced_5_14_step_solves_the_piecewise_law_across_zero() {
    use tribocharging::enhanced_flux::enhanced_flux;
    let h_len = 0.01;
    let g = closed_cell(h_len);
    let a_over_v = 4.0 / h_len; // four wall faces of area h per m depth, V = h^2
    let theta = 1e-2;
    let k = wall_charging_velocity(theta);
    let chi_wall = -6e-5;
    let chi0 = 2e-4; // positive: opposite to chi_eq < 0
    let d = 1e-7;
    let h = d / (0.5 * h_len); // D/dn, centre to face
    let inputs = Inputs::still(&g, 1000.0, d, theta);
    // (dt such that A/V k dt = a): a = 0.01 stays positive (plain branch), a = 1 crosses.
    for a in [0.01, 1.0, 30.0] {
        let dt = a / (a_over_v * k);
        for form in [WallFluxForm::DirectFlux, WallFluxForm::Robin] {
            let mut w = wall(WallFluxLaw::Enhanced5_14);
            w.chi_wall = chi_wall;
            let mut config = ChargeTransportConfig::new(w);
            config.wall_flux_form = form;
            let mut t = ChargeTransport::new(g.clone(), config).unwrap();
            let mut chi = Field::constant(&g, Location::Cell, chi0);
            let r = t.step(&mut chi, &inputs.view(), dt).unwrap();
            let x = chi.at(0, 0);
            // The wall charge chi_w: chi' itself, or the Robin face value solving
            // h (chi_w - chi') = J_5.14(chi_w) (branch by its sign).
            let chi_w = match form {
                WallFluxForm::DirectFlux => x,
                WallFluxForm::Robin => {
                    let r1 = k * CHI_EQ / chi_wall;
                    let inhibited = (h * x + r1 * chi_wall) / (h + r1);
                    if inhibited < 0.0 {
                        inhibited
                    } else {
                        (h * x + k * CHI_EQ) / (h + k)
                    }
                }
            };
            let j = enhanced_flux(k, chi_w, CHI_EQ, chi_wall).unwrap();
            if form == WallFluxForm::Robin {
                assert!((h * (chi_w - x) - j).abs() <= 1e-12 * j.abs(), "face value");
            }
            let lhs = (x - chi0) / dt;
            let rhs = a_over_v * j;
            assert!(
                (lhs - rhs).abs() <= 1e-10 * rhs.abs(),
                "a {a}, {form:?}: (chi' - chi)/dt = {lhs:e} vs (A/V) J_5.14 = {rhs:e}"
            );
            // Charge bookkeeping of the step: the wall inflow is A M J dt.
            let inflow = 4.0 * h_len * 1000.0 * j * dt;
            assert!((r.wall_charge_in - inflow).abs() <= 1e-10 * inflow.abs());
            println!("5.14, a = {a}, {form:?}: chi {chi0:e} -> {x:e} (wall charge {chi_w:e})");
            if a >= 1.0 && form == WallFluxForm::DirectFlux {
                assert!(x < 0.0, "crossed zero");
                // Neither linear law alone solves this step.
                let plain = (chi0 + a * CHI_EQ) / (1.0 + a);
                let r1 = a * CHI_EQ / chi_wall;
                let reduced = (chi0 + r1 * chi_wall) / (1.0 + r1);
                assert!(
                    (x - reduced).abs() < 1e-12 * x.abs() && (x - plain).abs() > 1e-3 * x.abs()
                );
            }
            if a < 0.1 {
                assert!(x > 0.0, "stays on the plain branch");
            }
        }
    }
}

/// Mixed signs on a real grid: a positive charge near one wall, negative
/// elsewhere, charging under 5.14; the charge balance closes every step.
#[test]
fn enhanced_5_14_conserves_charge_with_mixed_signs() {
    let g = column(Geometry::Axisymmetric, 8, 6);
    let mut inputs = Inputs::still(&g, 1000.0, 1e-6, 1e-2);
    let (ux, uz) = recirculation(&g, &inputs.m_new, 1e-3);
    (inputs.ux, inputs.uz) = (ux, uz);
    let mut w = wall(WallFluxLaw::Enhanced5_14);
    w.chi_wall = -6e-5;
    let mut t = ChargeTransport::new(g.clone(), ChargeTransportConfig::new(w)).unwrap();
    let noise = pseudo_random(48, 7);
    let mut chi = Field::zeros(&g, Location::Cell);
    for k in 0..6 {
        for i in 0..8 {
            // Positive towards the wall (east), negative near the axis.
            *chi.at_mut(i, k) = 1e-4 * (i as f64 / 7.0 - 0.5) + 1e-5 * noise[i + 8 * k];
        }
    }
    let mut crossed = false;
    for _ in 0..40 {
        let before_positive = (0..6).any(|k| chi.at(7, k) > 0.0);
        let r = t.step(&mut chi, &inputs.view(), 20.0).unwrap();
        let scale = r
            .charge_before
            .abs()
            .max(r.charge_after.abs())
            .max(r.wall_charge_in.abs());
        assert!(
            r.balance_error().abs() <= 1e-12 * scale,
            "balance {:e}",
            r.balance_error()
        );
        if before_positive && (0..6).all(|k| chi.at(7, k) < 0.0) {
            crossed = true;
        }
    }
    assert!(crossed, "the wall cells changed sign during the run");
}

/// A 5.14 step that ends on the kink (chi' = 0, where both branches give the
/// same flux) settles instead of alternating between the branches on round-off.
#[test]
fn enhanced_5_14_step_ending_on_the_kink_settles() {
    let h_len = 0.01;
    let g = closed_cell(h_len);
    let theta = 1e-2;
    let k = wall_charging_velocity(theta);
    let inputs = Inputs::still(&g, 1000.0, 1e-7, theta);
    let mut w = wall(WallFluxLaw::Enhanced5_14);
    w.chi_wall = -6e-5;
    let mut config = ChargeTransportConfig::new(w);
    config.wall_flux_form = WallFluxForm::DirectFlux;
    for a in [0.3, 1.0, 7.0] {
        // chi0 = -a chi_eq: the plain step lands on 0, and so does the 5.15 one.
        let dt = a / (4.0 / h_len * k);
        let mut t = ChargeTransport::new(g.clone(), config).unwrap();
        let mut chi = Field::constant(&g, Location::Cell, -a * CHI_EQ);
        t.step(&mut chi, &inputs.view(), dt).unwrap();
        assert!(
            chi.at(0, 0).abs() <= 1e-15 * CHI_EQ.abs() * a,
            "{}",
            chi.at(0, 0)
        );
    }
}
