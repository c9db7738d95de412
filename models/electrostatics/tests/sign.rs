//! The sign check of physics.md sec. 2: a negatively charged bed gives
//! phi < 0 inside and phi = 0 on the walls, E points from the walls to the
//! centre, the force on negative particles points to the walls and the force
//! on positive particles to the centre.

mod common;

use common::{cells, config};
use electrostatics::{Backend, ElectrostaticsModel, PermittivityModel};
use solver::{Boundaries, Geometry, Grid};

const BED_TOP: f64 = 0.247; // m

fn check(geometry: Geometry, boundaries: Boundaries, x0_is_wall: bool) {
    let (w, h) = (0.1, 0.5);
    let lx = if geometry == Geometry::Axisymmetric {
        0.5 * w
    } else {
        w
    };
    let g = Grid::uniform(geometry, 20, 50, lx, h, boundaries).unwrap();
    let in_bed = |z: f64| z < BED_TOP;
    // Phase 0: the bed, negative; phase 1: a dilute positive phase mixed into
    // the bed (q_v < 0 in the bed, 0 above it, so phi < 0 everywhere inside).
    let a_neg = cells(&g, |_, z| if in_bed(z) { 0.4164 } else { 0.0 });
    let q_neg = vec![-5.5e-4; g.n_cells()];
    let a_pos = cells(&g, |_, z| if in_bed(z) { 0.005 } else { 0.0 });
    let q_pos = vec![5.5e-4; g.n_cells()];
    let mut m = ElectrostaticsModel::new(
        g.clone(),
        config(
            PermittivityModel::bruggeman_glass_in_air(),
            Backend::Cg,
            1e-10,
        ),
    )
    .unwrap();
    let s = m.solve(&[a_neg, a_pos], &[q_neg, q_pos]).unwrap();
    assert!(s.diagnostics.total_charge < 0.0);
    assert!(
        s.phi.iter().all(|p| *p < 0.0),
        "phi must be negative inside"
    );
    assert!(!s.wall.faces.is_empty());
    for f in &s.wall.faces {
        assert!(
            f.e_normal < 0.0,
            "E must point from the wall inwards: {f:?}"
        );
    }
    let centre = if x0_is_wall { 0.5 * lx } else { 0.0 };
    let (neg, pos) = (&s.forces[0], &s.forces[1]);
    for k in 0..g.nz() {
        if !in_bed(g.zc(k)) {
            continue;
        }
        for i in 0..g.nx() {
            let p = g.idx(i, k);
            let to_wall = if g.xc(i) > centre { 1.0 } else { -1.0 };
            assert!(
                neg.fx[p] * to_wall > 0.0,
                "negative particles at ({i},{k}) not pushed to the wall"
            );
            assert!(
                pos.fx[p] * to_wall < 0.0,
                "positive particles at ({i},{k}) not pushed to the centre"
            );
        }
        // On the wall faces too (face forces): into the wall for negative particles.
        let ff = &s.face_forces[0].fx_faces;
        assert!(ff.at(g.nx(), k) > 0.0);
        if x0_is_wall {
            assert!(ff.at(0, k) < 0.0);
        }
    }
    // Above the bed no particles: no force there.
    let top = g.idx(3, g.nz() - 1);
    assert_eq!((neg.fx[top], neg.fz[top], pos.fx[top]), (0.0, 0.0, 0.0));
}

#[test]
fn negative_bed_in_a_planar_slab() {
    check(Geometry::Planar, Boundaries::column(), true);
}

#[test]
fn negative_bed_in_an_axisymmetric_column() {
    check(
        Geometry::Axisymmetric,
        Boundaries::axisymmetric_column(),
        false,
    );
}
