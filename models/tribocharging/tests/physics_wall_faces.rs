//! The per-wall-face interface of the charge transport (the tribocharge field
//! unit's): the face fluxes add up to the step's wall inflow, a per-face
//! chi_eq and an inactive face do what they say, the wall-charge feedback is
//! the exact elimination of an end-of-step chi_eq, and the 0-D backward-Euler
//! step converges to the exact solution at first order.

mod common;
use common::*;

use solver::{Boundaries, Field, Geometry, Grid, Location, Side};
use tribocharging::enhanced_flux::WallFluxLaw;
use tribocharging::transport::{
    wall_faces, ChargeTransport, ChargeTransportConfig, TransportInputs, WallFaceInputs,
    WallFluxForm,
};
use tribocharging::zero_d::ChargingCompartment;

struct Still {
    m: Field,
    ux: Field,
    uz: Field,
    d: Field,
    theta: Field,
}

impl Still {
    fn new(g: &Grid) -> Self {
        let mut m = Field::zeros(g, Location::Cell);
        let mut theta = Field::zeros(g, Location::Cell);
        for k in 0..g.nz() {
            for i in 0..g.nx() {
                *m.at_mut(i, k) = 900.0 + 50.0 * i as f64 + 10.0 * k as f64;
                *theta.at_mut(i, k) = 1e-3 * (1.0 + i as f64);
            }
        }
        Self {
            m,
            ux: Field::zeros(g, Location::FaceX),
            uz: Field::zeros(g, Location::FaceZ),
            d: Field::constant(g, Location::Cell, 1e-5),
            theta,
        }
    }
    fn view(&self) -> TransportInputs<'_> {
        TransportInputs {
            mass_concentration_old: &self.m,
            mass_concentration_new: &self.m,
            velocity_x: &self.ux,
            velocity_z: &self.uz,
            dispersion: &self.d,
            granular_temperature: &self.theta,
        }
    }
}

#[test]
fn face_fluxes_add_up_and_follow_their_per_face_values() {
    let g = Grid::uniform(Geometry::Planar, 4, 5, 0.1, 0.2, Boundaries::column()).unwrap();
    let faces = wall_faces(&g);
    // Column: walls west and east only, nz each, in the canonical order.
    assert_eq!(faces.len(), 10);
    assert!(faces[..5]
        .iter()
        .all(|f| f.side == Side::West && f.cell.0 == 0));
    assert!(faces[5..]
        .iter()
        .all(|f| f.side == Side::East && f.cell.0 == 3));
    assert_eq!(faces[7].index, 2);
    let inputs = Still::new(&g);
    let mut chi_eq = vec![CHI_EQ; faces.len()];
    chi_eq[1] = 2.0 * CHI_EQ;
    let mut active = vec![true; faces.len()];
    active[7] = false;
    let feedback = vec![0.0; faces.len()];
    let walls = WallFaceInputs {
        chi_eq: &chi_eq,
        active: &active,
        feedback: &feedback,
    };
    let mut t = ChargeTransport::new(
        g.clone(),
        ChargeTransportConfig::new(wall(WallFluxLaw::Plain)),
    )
    .unwrap();
    let mut chi = Field::zeros(&g, Location::Cell);
    let dt = 50.0;
    let (report, j) = t
        .step_with_walls(&mut chi, &inputs.view(), dt, Some(&walls))
        .unwrap();
    let inflow: f64 = faces.iter().zip(&j).map(|(f, j)| f.area * j * dt).sum();
    assert!(
        (inflow - report.wall_charge_in).abs() <= 1e-14 * inflow.abs(),
        "{inflow} vs {}",
        report.wall_charge_in
    );
    assert!(report.balance_error().abs() <= 1e-14 * inflow.abs());
    assert_eq!(j[7], 0.0);
    assert!(
        j.iter().enumerate().all(|(f, j)| f == 7 || *j < 0.0),
        "{j:?}"
    );
    // Face 1 (twice chi_eq) draws more than face 0 and 2 around it.
    assert!(j[1] < 1.5 * j[0] && j[1] < 1.5 * j[2], "{j:?}");
    // Without per-face values: the boundary's chi_eq on every face, as before.
    let mut a = Field::zeros(&g, Location::Cell);
    let mut b = Field::zeros(&g, Location::Cell);
    let same = vec![CHI_EQ; faces.len()];
    let all = vec![true; faces.len()];
    t.step(&mut a, &inputs.view(), dt).unwrap();
    t.step_with_walls(
        &mut b,
        &inputs.view(),
        dt,
        Some(&WallFaceInputs {
            chi_eq: &same,
            active: &all,
            feedback: &feedback,
        }),
    )
    .unwrap();
    assert_eq!(a.as_slice(), b.as_slice());
    // Wrong lengths and a 5.15 chi_eq below |chi_wall| are refused.
    let short = WallFaceInputs {
        chi_eq: &chi_eq[..3],
        active: &active,
        feedback: &feedback,
    };
    assert!(matches!(
        t .step_with_walls(&mut a, &inputs.view(), dt, Some(&short)),
        Err(e) if e.to_string().contains("outside the validity range: per-face wall values")
    ));
    let mut t15 = ChargeTransport::new(
        g.clone(),
        ChargeTransportConfig::new(wall(WallFluxLaw::Reduced5_15)),
    )
    .unwrap();
    let tiny = vec![-1e-6; faces.len()];
    let e = t15
        .step_with_walls(
            &mut a,
            &inputs.view(),
            dt,
            Some(&WallFaceInputs {
                chi_eq: &tiny,
                active: &all,
                feedback: &feedback,
            }),
        )
        .unwrap_err();
    assert!(e.to_string().contains("5.15"), "{e}");
}

#[test]
fn the_feedback_is_the_exact_end_of_step_chi_eq() {
    // One cell, direct flux: with chi_eq' = chi_eq + c (sigma' - sigma),
    // sigma' = sigma - dt J, the step must satisfy
    //   M V (chi' - chi)/dt = A M k (chi_eq + c (sigma' - sigma) - chi').
    let (lx, lz) = (0.02, 0.03);
    let g = Grid::uniform(Geometry::Planar, 1, 1, lx, lz, Boundaries::closed_box()).unwrap();
    let inputs = Still::new(&g);
    let mut cfg = ChargeTransportConfig::new(wall(WallFluxLaw::Plain));
    cfg.wall_flux_form = WallFluxForm::DirectFlux;
    let mut t = ChargeTransport::new(g.clone(), cfg).unwrap();
    let (dt, c) = (100.0, 4.5);
    let n = wall_faces(&g).len();
    let feedback = vec![dt * c; n];
    let chi_eq = vec![CHI_EQ; n];
    let active = vec![true; n];
    let mut chi = Field::constant(&g, Location::Cell, -1e-4);
    let (_, j) = t
        .step_with_walls(
            &mut chi,
            &inputs.view(),
            dt,
            Some(&WallFaceInputs {
                chi_eq: &chi_eq,
                active: &active,
                feedback: &feedback,
            }),
        )
        .unwrap();
    let m = inputs.m.at(0, 0);
    let k = wall_charging_velocity(inputs.theta.at(0, 0));
    let x = chi.at(0, 0);
    for jf in &j {
        // Every face: J = M k (chi_eq + c (-dt J) - chi').
        let want = m * k * (CHI_EQ - c * dt * jf - x);
        assert!((jf - want).abs() <= 1e-12 * jf.abs(), "{jf} vs {want}");
    }
    let area = 2.0 * (lx + lz);
    let lhs = m * lx * lz * (x - (-1e-4)) / dt;
    let rhs: f64 = j.iter().sum::<f64>() / n as f64 * area;
    assert!((lhs - rhs).abs() <= 1e-12 * lhs.abs(), "{lhs} vs {rhs}");
}

#[test]
fn zero_d_backward_euler_converges_at_first_order_to_the_exact_step() {
    let law_cases = [
        (WallFluxLaw::Plain, 0.0),
        (WallFluxLaw::Enhanced5_14, 2e-5),
        (WallFluxLaw::Reduced5_15, 0.0),
    ];
    for (law, start) in law_cases {
        let c = ChargingCompartment {
            law,
            rate: 2e-4,
            chi_eq: CHI_EQ,
            chi_limit: -6e-5,
        };
        let t_end = 600.0;
        let exact = c.advance(start, t_end);
        let errors: Vec<f64> = [20usize, 40, 80, 160]
            .iter()
            .map(|&steps| {
                let dt = t_end / steps as f64;
                let mut chi = start;
                for _ in 0..steps {
                    chi = c.advance_backward_euler(chi, dt);
                }
                (chi - exact).abs()
            })
            .collect();
        for w in errors.windows(2) {
            let order = (w[0] / w[1]).log2();
            assert!((0.9..1.1).contains(&order), "{law:?}: errors {errors:?}");
        }
        eprintln!("{law:?}: BE errors {errors:?}");
    }
}
