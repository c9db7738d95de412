//! Checks and summaries of a potential solve: Gauss's law on the discrete
//! fluxes, the field energy, and what the linear solver did.

use crate::wall_bc::{face_of, outward_sign, WallBc};
use solver::operators::DiffusionOperator;
use solver::{Grid, Side};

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
    /// planar], summed over faces (each face holds the volume `A_f d_f`); with
    /// insulating walls plus the energy in the wall layers, `(1/2) D_w^2 R_w A`.
    pub field_energy: f64,
    /// The wall's own charge `sum sigma A` over the insulating wall faces [C;
    /// per m depth planar] (0 with grounded walls). Gauss's law over bed and
    /// walls: the displacement flux into the ground, `sum (F + sigma) A`,
    /// equals `total_charge + wall_charge`.
    pub wall_charge: f64,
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

/// [`field_energy`] for an operator with insulating wall faces `walls`
/// (W1-W3 of [`crate::wall_bc`]): on such a face the bed's half cell holds
/// `k g_bed^2 A h` with `g_bed = (k_eff/k) g_op` instead of the operator's
/// `k_eff g_op^2 A h`, and the layer adds `D_w^2 R_w A`, `D_w = F + sigma`
/// (its energy `integral D^2 / (2 eps0 eps_w) dV`; also for a cylinder).
pub fn field_energy_walls(op: &DiffusionOperator, phi: &[f64], walls: &WallBc) -> f64 {
    let mut w = field_energy(op, phi);
    if walls.is_empty() {
        return w;
    }
    let g = op.grid();
    let (gx, gz) = op.face_gradients(phi);
    for side in Side::ALL {
        for (j, face) in walls.on(side).iter().enumerate() {
            let ((a, b), h, area) = face_of(g, side, j);
            let g_op = match side {
                Side::West | Side::East => gx.at(a, b),
                Side::South | Side::North => gz.at(a, b),
            };
            let k_eff = face.k * face.gradient_ratio();
            let op_term = k_eff * g_op * g_op * area * h;
            // F = -k_eff dphi/dn (outward, operator gradient) (W3).
            let f = -k_eff * outward_sign(side) * g_op;
            let d_w = f + face.sigma;
            w += 0.5 * ((face.gradient_ratio() - 1.0) * op_term + d_w * d_w * face.r_w * area);
        }
    }
    w
}
