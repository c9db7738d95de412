//! Checks and summaries of a potential solve: Gauss's law on the discrete
//! fluxes, the field energy, and what the linear solver did.

use solver::operators::DiffusionOperator;
use solver::Grid;

/// What one electrostatics solve gives besides the fields.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Diagnostics {
    /// Total charge `Q = integral q_v dV` [C; per m depth in planar geometry].
    pub total_charge: f64,
    /// Net outward flux of the displacement field through the boundary,
    /// `sum_b eps0 eps_m (dphi/dn)_b A_b` [C; per m depth planar], on the same
    /// discrete face fluxes as the operator.
    pub boundary_flux: f64,
    /// Gauss's law residual `|boundary_flux + Q| / max(|Q|, integral |q_v| dV)`
    /// [-] (absolute [C] if there is no charge at all).
    pub gauss_residual: f64,
    /// Field energy `(1/2) integral eps0 eps_m |E|^2 dV` [J; per m depth
    /// planar], summed over faces (each face holds the volume `A_f d_f`).
    pub field_energy: f64,
    /// Linear-solver name ("cg", "multigrid", ...; "none" when not solved).
    pub method: String,
    /// Iterations (cycles) of the last linear solve (0 when skipped or uncharged).
    pub iterations: usize,
    /// Relative residual `||b - A phi|| / ||b||` at the end of the last solve [-].
    pub relative_residual: f64,
    /// True when the solve was skipped because the inputs changed less than
    /// the skip tolerance, and the previous potential was reused.
    pub skipped: bool,
    /// Relative change of the inputs (eps_m and q_v, max norm) since the last
    /// solve [-] (infinite for the first solve).
    pub input_change: f64,
}

/// `(Q, boundary flux, relative Gauss residual)` for the potential `phi` [V]
/// of the problem `op` with charge density `q_v` [C/m^3].
pub fn gauss_law(op: &DiffusionOperator, phi: &[f64], q_v: &[f64]) -> (f64, f64, f64) {
    let g = op.grid();
    let (mut total, mut total_abs) = (0.0, 0.0);
    for k in 0..g.nz() {
        for i in 0..g.nx() {
            let dq = q_v[g.idx(i, k)] * g.cell_volume(i, k);
            total += dq;
            total_abs += dq.abs();
        }
    }
    let flux = op.boundary_outward_flux(phi);
    let scale = total.abs().max(total_abs);
    let residual = if scale > 0.0 {
        (flux + total).abs() / scale
    } else {
        flux.abs()
    };
    (total, flux, residual)
}

/// Field energy `(1/2) sum_f k_f |dphi/dn|_f^2 A_f d_f` [J; per m depth
/// planar] with `k = eps0 eps_m` on faces and `d_f` the centre-to-centre (or
/// centre-to-boundary) distance: the discrete `(1/2) integral eps0 eps_m |E|^2 dV`,
/// which equals `(1/2) phi . A phi` for grounded walls and no-flux sides.
pub fn field_energy(op: &DiffusionOperator, phi: &[f64]) -> f64 {
    let g: &Grid = op.grid();
    let (gx, gz) = op.face_gradients(phi);
    let (kx, kz) = (op.coeff_x(), op.coeff_z());
    let mut w = 0.0;
    for k in 0..g.nz() {
        for i in 0..=g.nx() {
            let v = gx.at(i, k);
            w += kx.at(i, k) * v * v * g.x_face_area(i, k) * g.x_face_distance(i);
        }
    }
    for k in 0..=g.nz() {
        for i in 0..g.nx() {
            let v = gz.at(i, k);
            w += kz.at(i, k) * v * v * g.z_face_area(i) * g.z_face_distance(k);
        }
    }
    0.5 * w
}
