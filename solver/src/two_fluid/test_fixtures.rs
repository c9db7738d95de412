//! Seeded random inputs shared by the unit tests of the momentum
//! equations (the assembly, the lagged refresh and the sweeps compare
//! their fast forms against reference forms on these).

use super::mesh::Mesh;
use super::momentum::FaceSystem;
use super::state::FlowState;
use crate::random::SplitMix64;

/// A face system of `n_p` phases with random coefficients (diagonally
/// dominant: a_P = sum a_nb + a positive rest), right-hand sides and
/// pressure coefficients, a random drag per solid, every face inactive.
pub(crate) fn random_face_system(n_faces: usize, n_p: usize, rng: &mut SplitMix64) -> FaceSystem {
    let mut sys = FaceSystem::new(n_faces, n_p);
    let mut r = || 0.1 + rng.uniform();
    for f in 0..n_faces {
        for kp in 0..n_p {
            let nb = [r(), r(), r(), r()];
            sys.aw[kp][f] = nb[0];
            sys.ae[kp][f] = nb[1];
            sys.a_s[kp][f] = nb[2];
            sys.an[kp][f] = nb[3];
            sys.ap[kp][f] = nb.iter().sum::<f64>() + r();
            sys.b[kp][f] = r() - 0.6;
            sys.pcoef[kp][f] = r();
        }
        for s in 0..n_p - 1 {
            sys.drag[s][f] = 10.0 * r();
        }
    }
    sys
}

/// A step of gas + one solid in the middle of its outer iterations: the
/// state at its start (`old`: random a_s up to 0.55, Theta up to 1e-3,
/// face velocities in [-0.5, 0.5)) and the iterate (`state`: a_s moved by
/// up to 10 %).
pub(crate) fn random_step(mesh: &Mesh, rng: &mut SplitMix64) -> (FlowState, FlowState) {
    let nc = mesh.n_cells();
    let alpha: Vec<f64> = (0..nc).map(|_| 0.55 * rng.uniform()).collect();
    let theta = vec![(0..nc).map(|_| 1e-3 * rng.uniform()).collect::<Vec<f64>>()];
    let mut old = FlowState::at_rest(
        nc,
        mesh.n_xfaces(),
        mesh.n_zfaces(),
        std::slice::from_ref(&alpha),
        &theta,
    );
    for v in old.u.iter_mut().chain(old.w.iter_mut()) {
        v.iter_mut().for_each(|x| *x = rng.uniform() - 0.5);
    }
    let mut state = old.clone();
    for (a, b) in state.alpha[1].iter_mut().zip(&alpha) {
        *a = b * (0.9 + 0.2 * rng.uniform());
    }
    state.update_gas_fraction();
    (old, state)
}

/// Two random face fields per phase (gas + one solid), values in
/// [-0.5, 0.5): mass fluxes or forces on `n` faces.
pub(crate) fn random_face_fields(n: usize, rng: &mut SplitMix64) -> Vec<Vec<f64>> {
    (0..2)
        .map(|_| (0..n).map(|_| rng.uniform() - 0.5).collect())
        .collect()
}
