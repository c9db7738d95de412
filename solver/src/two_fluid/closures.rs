//! The closure pass (cfd-algorithm.md step 1): every closure evaluated once
//! per outer iteration into cell arrays, from the current iterate.

use super::config::TwoFluidConfig;
use super::drag::slip_times_drag_coefficient_row;
use super::friction::PACKING_GAP;
use super::kinetic_theory as kt;
use super::mesh::Mesh;
use super::state::FlowState;

/// Closure values per solid phase and cell (or face).
#[derive(Debug, Clone)]
pub struct Closures {
    /// Gas-solid exchange coefficient K_gs at cells [kg/(m^3 s)], per solid.
    pub drag: Vec<Vec<f64>>,
    /// Particle relaxation time tau_F [s].
    pub tau_f: Vec<Vec<f64>>,
    /// Radial distribution g0 of the total solids fraction [-].
    pub g0: Vec<f64>,
    /// Collision frequency 1/tau_c per solid [1/s].
    pub inv_tau_c: Vec<Vec<f64>>,
    /// Solids pressure, kinetic + frictional share [Pa].
    pub solids_pressure: Vec<Vec<f64>>,
    /// dP_s / da_s at fixed Theta [Pa] (for the implicit volume-fraction correction).
    pub solids_pressure_derivative: Vec<Vec<f64>>,
    /// Frictional pressure of the total solids fraction [Pa].
    pub frictional_pressure: Vec<f64>,
    /// Effective shear viscosity per phase (gas: a_g mu_g; solids: mu_s + frictional) [Pa s].
    pub viscosity: Vec<Vec<f64>>,
    /// Kinetic-collisional shear viscosity per solid (enters Theta production) [Pa s].
    pub kinetic_viscosity: Vec<Vec<f64>>,
    /// Bulk viscosity lambda_s per solid [Pa s].
    pub bulk_viscosity: Vec<Vec<f64>>,
    /// a_s rho_s (K_kin + K_col) per solid [kg/(m s)].
    pub conductivity: Vec<Vec<f64>>,
    /// Strain invariants of each solid phase at cells.
    pub strain: Vec<Strain>,
    /// Cell rows (from the bottom) whose solids closures were evaluated last;
    /// every row above holds the absent values of [`Closures::new`]
    /// ([`super::solids_region`]).
    live_rows: usize,
}

/// Cell-centred velocity-gradient invariants of one phase.
#[derive(Debug, Clone)]
pub struct Strain {
    /// div U [1/s] (finite-volume, exact in r-z).
    pub divergence: Vec<f64>,
    /// 2 S:S [1/s^2] (S the strain-rate tensor).
    pub two_s_s: Vec<f64>,
    /// Second invariant of the strain-rate deviator I_2D [1/s^2].
    pub i2d: Vec<f64>,
}

impl Strain {
    fn new(n: usize) -> Self {
        Self {
            divergence: vec![0.0; n],
            two_s_s: vec![0.0; n],
            i2d: vec![0.0; n],
        }
    }
}

impl Closures {
    /// Allocates the arrays (once, when the model is built).
    pub fn new(mesh: &Mesh, n_solids: usize) -> Self {
        let nc = mesh.n_cells();
        let per = |n: usize, m: usize| vec![vec![0.0; n]; m];
        Self {
            drag: per(nc, n_solids),
            tau_f: per(nc, n_solids),
            g0: vec![1.0; nc],
            inv_tau_c: per(nc, n_solids),
            solids_pressure: per(nc, n_solids),
            solids_pressure_derivative: per(nc, n_solids),
            frictional_pressure: vec![0.0; nc],
            viscosity: per(nc, n_solids + 1),
            kinetic_viscosity: per(nc, n_solids),
            bulk_viscosity: per(nc, n_solids),
            conductivity: per(nc, n_solids),
            strain: (0..n_solids).map(|_| Strain::new(nc)).collect(),
            live_rows: 0,
        }
    }

    /// Puts the absent values of [`Closures::new`] (no solids) into the
    /// solids closures of the rows from `rows` up to the last evaluated ones,
    /// and records `rows` as the evaluated extent.
    fn set_live_rows(&mut self, mesh: &Mesh, rows: usize) {
        if rows < self.live_rows {
            let cells = rows * mesh.nx..self.live_rows * mesh.nx;
            let zero = |v: &mut Vec<f64>| v[cells.clone()].iter_mut().for_each(|x| *x = 0.0);
            for s in 0..self.drag.len() {
                zero(&mut self.drag[s]);
                zero(&mut self.tau_f[s]);
                zero(&mut self.inv_tau_c[s]);
                zero(&mut self.solids_pressure[s]);
                zero(&mut self.solids_pressure_derivative[s]);
                zero(&mut self.viscosity[s + 1]);
                zero(&mut self.kinetic_viscosity[s]);
                zero(&mut self.bulk_viscosity[s]);
                zero(&mut self.conductivity[s]);
            }
            zero(&mut self.frictional_pressure);
            self.g0[cells].iter_mut().for_each(|x| *x = 1.0);
        }
        self.live_rows = rows;
    }

    /// Evaluates every closure from `state`: the gas's everywhere, the
    /// solids' in the first `rows` cell rows (the rows the solids can reach
    /// this step, [`super::solids_region::solids_rows`]; `mesh.nz` for all).
    pub fn evaluate(&mut self, mesh: &Mesh, cfg: &TwoFluidConfig, state: &FlowState, rows: usize) {
        // Compiled for AVX2 where the CPU has it (the same bits: crate::simd).
        evaluate_dispatched(self, mesh, cfg, state, rows)
    }

    /// [`Self::evaluate`]'s body.
    #[inline(always)]
    fn evaluate_inline(
        &mut self,
        mesh: &Mesh,
        cfg: &TwoFluidConfig,
        state: &FlowState,
        rows: usize,
    ) {
        let n_s = cfg.n_solids();
        let nc = mesh.n_cells();
        let rows = rows.min(mesh.nz);
        let live = rows * mesh.nx;
        let gas = &cfg.gas;
        for c in 0..nc {
            self.viscosity[0][c] = state.alpha[0][c] * gas.viscosity;
        }
        // g0, the frictional pressure and each solid's P_s, cell by cell;
        // then each solid's transport closures, row by row over slices
        // (the same values in the same order as one pass per cell).
        self.solids_pressure_cells(cfg, state, live);
        let nx = mesh.nx;
        for s in 0..n_s {
            let ph = &cfg.solids[s];
            let e = ph.restitution;
            for k in 0..rows {
                let cells = k * nx..k * nx + nx;
                let velocities = RowVelocities::of(state, s, k, nx);
                let a_row = &state.alpha[s + 1][cells.clone()];
                let a_g_row = &state.alpha[0][cells.clone()];
                let theta_row = &state.theta[s][cells.clone()];
                let g0_row = &self.g0[cells.clone()];
                let drag = &mut self.drag[s][cells.clone()];
                let tau_f_row = &mut self.tau_f[s][cells.clone()];
                drag_and_relaxation_times(cfg, s, a_row, a_g_row, &velocities, drag, tau_f_row);
                let itc_row = &mut self.inv_tau_c[s][cells.clone()];
                let kinetic = &mut self.kinetic_viscosity[s][cells.clone()];
                let bulk = &mut self.bulk_viscosity[s][cells.clone()];
                let conductivity = &mut self.conductivity[s][cells];
                for i in 0..nx {
                    let g0 = g0_row[i];
                    let a = a_row[i];
                    let th = theta_row[i].max(0.0);
                    let tau_f = tau_f_row[i];
                    let itc = kt::collision_frequency(a, g0, ph.diameter, th);
                    itc_row[i] = itc;
                    let st = kt::CollisionalState {
                        alpha_s: a,
                        g0,
                        theta: th,
                        tau_f,
                        inv_tau_c: itc,
                    };
                    kinetic[i] = kt::shear_viscosity(st, ph.density, ph.diameter, e);
                    bulk[i] = kt::bulk_viscosity(a, ph.density, ph.diameter, e, g0, th);
                    conductivity[i] =
                        a * ph.density * kt::granular_conductivity(st, ph.diameter, e);
                }
            }
        }
        for s in 0..n_s {
            // The row above the solved ones too: the solids' z-faces at
            // their top read its divergence (solids_region.rs).
            let strain_rows = (rows + 1).min(mesh.nz);
            let (u, w) = (&state.u[s + 1], &state.w[s + 1]);
            strain_invariants(mesh, u, w, &mut self.strain[s], strain_rows);
            for c in 0..live {
                let alpha_t: f64 = (1..=n_s).map(|p| state.alpha[p][c]).sum();
                let share = if alpha_t > 0.0 {
                    state.alpha[s + 1][c] / alpha_t
                } else {
                    0.0
                };
                let mu_f = cfg
                    .frictional_viscosity
                    .viscosity(share * self.frictional_pressure[c], self.strain[s].i2d[c]);
                self.viscosity[s + 1][c] = self.kinetic_viscosity[s][c] + mu_f;
            }
        }
        self.set_live_rows(mesh, rows);
    }
}

impl Closures {
    /// Re-evaluates g0, P_s with dP_s/da_s, and the drag (K_gs and tau_F)
    /// from `state`; the transport closures stay as last evaluated.
    pub fn update_drag_and_solids_pressure(
        &mut self,
        mesh: &Mesh,
        cfg: &TwoFluidConfig,
        state: &FlowState,
        rows: usize,
    ) {
        // Compiled for AVX2 where the CPU has it (the same bits: crate::simd).
        update_drag_dispatched(self, mesh, cfg, state, rows)
    }

    /// [`Self::update_drag_and_solids_pressure`]'s body.
    #[inline(always)]
    fn update_drag_inline(
        &mut self,
        mesh: &Mesh,
        cfg: &TwoFluidConfig,
        state: &FlowState,
        rows: usize,
    ) {
        self.update_solids_pressure(mesh, cfg, state, rows);
        let rows = rows.min(mesh.nz);
        let nx = mesh.nx;
        for s in 0..cfg.n_solids() {
            for k in 0..rows {
                let cells = k * nx..k * nx + nx;
                let velocities = RowVelocities::of(state, s, k, nx);
                let a_row = &state.alpha[s + 1][cells.clone()];
                let a_g_row = &state.alpha[0][cells.clone()];
                let drag = &mut self.drag[s][cells.clone()];
                let tau_f_row = &mut self.tau_f[s][cells];
                drag_and_relaxation_times(cfg, s, a_row, a_g_row, &velocities, drag, tau_f_row);
            }
        }
    }

    /// Re-evaluates only g0, the frictional pressure and each solid's
    /// pressure P_s and dP_s/da_s from `state` (the closures that must follow
    /// the iterate for the implicit volume-fraction correction to converge to
    /// the nonlinear P_s; the others stay as last evaluated), in the first
    /// `rows` cell rows (those of the last [`Closures::evaluate`] of the step).
    pub fn update_solids_pressure(
        &mut self,
        mesh: &Mesh,
        cfg: &TwoFluidConfig,
        state: &FlowState,
        rows: usize,
    ) {
        // Compiled for AVX2 where the CPU has it (the same bits: crate::simd).
        solids_pressure_dispatched(self, mesh, cfg, state, rows)
    }

    /// [`Self::update_solids_pressure`]'s body.
    #[inline(always)]
    fn solids_pressure_inline(
        &mut self,
        mesh: &Mesh,
        cfg: &TwoFluidConfig,
        state: &FlowState,
        rows: usize,
    ) {
        let rows = rows.min(mesh.nz);
        self.solids_pressure_cells(cfg, state, rows * mesh.nx);
        self.set_live_rows(mesh, rows);
    }

    /// g0, the frictional pressure and each solid's P_s with dP_s/da_s in
    /// the first `cells` cells: g0 of them all at once (its power
    /// vectorised, [`kt::radial_distribution_in_place`]), then the rest
    /// cell by cell.
    #[inline(always)]
    fn solids_pressure_cells(&mut self, cfg: &TwoFluidConfig, state: &FlowState, cells: usize) {
        let n_s = cfg.n_solids();
        let total = |c: usize| -> f64 { (1..=n_s).map(|p| state.alpha[p][c]).sum() };
        // g0 diverges at a_max: an iterate that overshoots it takes g0 (and
        // its slope, for the implicit correction) at a_max - PACKING_GAP.
        let cap = cfg.alpha_max - PACKING_GAP;
        let g0 = &mut self.g0[..cells];
        for (c, g) in g0.iter_mut().enumerate() {
            *g = total(c).min(cap);
        }
        kt::radial_distribution_in_place(g0, cfg.alpha_max);
        if n_s == 1 {
            return self.one_solid_pressure(cfg, state, cells);
        }
        for c in 0..cells {
            self.solids_pressure_at(cfg, state, c, total(c));
        }
    }

    /// [`Closures::solids_pressure_at`] of every cell for a single solid
    /// phase, to the bit (a_t = a_s, so its share of the frictional pressure
    /// is the whole of it): the frictional pressure cell by cell, then the
    /// kinetic part in a loop over slices that the compiler vectorises.
    #[inline(always)]
    fn one_solid_pressure(&mut self, cfg: &TwoFluidConfig, state: &FlowState, cells: usize) {
        let ph = &cfg.solids[0];
        let (rho, e, a_max) = (ph.density, ph.restitution, cfg.alpha_max);
        let cap = a_max - PACKING_GAP;
        let (a, theta) = (&state.alpha[1][..cells], &state.theta[0][..cells]);
        let g0 = &self.g0[..cells];
        let pf = &mut self.frictional_pressure[..cells];
        let p = &mut self.solids_pressure[0][..cells];
        let dp = &mut self.solids_pressure_derivative[0][..cells];
        // dP_f/da_s into `dp` first.
        for c in 0..cells {
            (pf[c], dp[c]) = cfg.friction.pressure(a[c], a_max);
        }
        for c in 0..cells {
            let dg0 = kt::radial_distribution_slope(g0[c], a[c].min(cap), a_max);
            let th = theta[c].max(0.0);
            p[c] = kt::granular_pressure(a[c], rho, th, e, g0[c]) + pf[c];
            dp[c] += kt::granular_pressure_derivative(a[c], rho, th, e, g0[c], dg0);
        }
    }

    /// The frictional pressure of the total solids fraction `alpha_t` and
    /// each solid's P_s (kinetic + its a_s / a_t share of the frictional)
    /// with dP_s/da_s at fixed Theta, in cell `c`, with g0 already in
    /// `self.g0[c]` (of `alpha_t`, capped as [`Closures::solids_pressure_cells`]
    /// caps it).
    fn solids_pressure_at(
        &mut self,
        cfg: &TwoFluidConfig,
        state: &FlowState,
        c: usize,
        alpha_t: f64,
    ) {
        let g0_fraction = alpha_t.min(cfg.alpha_max - PACKING_GAP);
        let g0 = self.g0[c];
        let dg0 = kt::radial_distribution_slope(g0, g0_fraction, cfg.alpha_max);
        let (pf, dpf) = cfg.friction.pressure(alpha_t, cfg.alpha_max);
        self.frictional_pressure[c] = pf;
        for (s, ph) in cfg.solids.iter().enumerate() {
            let a = state.alpha[s + 1][c];
            let th = state.theta[s][c].max(0.0);
            let e = ph.restitution;
            let share = if alpha_t > 0.0 { a / alpha_t } else { 0.0 };
            self.solids_pressure[s][c] =
                kt::granular_pressure(a, ph.density, th, e, g0) + share * pf;
            self.solids_pressure_derivative[s][c] =
                kt::granular_pressure_derivative(a, ph.density, th, e, g0, dg0) + share * dpf;
        }
    }
}

/// The face velocities of the gas and of solid `s` around one row of cells,
/// as row slices (the x-faces of the row, the z-faces below and above it).
struct RowVelocities<'a> {
    u_g: &'a [f64],
    w_g: (&'a [f64], &'a [f64]),
    u_s: &'a [f64],
    w_s: (&'a [f64], &'a [f64]),
}

impl<'a> RowVelocities<'a> {
    fn of(state: &'a FlowState, s: usize, k: usize, nx: usize) -> Self {
        let u_faces = k * (nx + 1)..k * (nx + 1) + nx + 1;
        let (lo, hi) = (k * nx..k * nx + nx, (k + 1) * nx..(k + 1) * nx + nx);
        let (w_g, w_s) = (&state.w[0], &state.w[s + 1]);
        Self {
            u_g: &state.u[0][u_faces.clone()],
            w_g: (&w_g[lo.clone()], &w_g[hi.clone()]),
            u_s: &state.u[s + 1][u_faces],
            w_s: (&w_s[lo], &w_s[hi]),
        }
    }

    /// The cell-centre velocities (u, w) of the gas and of the solid in
    /// cell `i` of the row (as [`cell_velocity_at`]) [m/s].
    #[inline(always)]
    fn at(&self, i: usize) -> ((f64, f64), (f64, f64)) {
        (
            (
                x_face_mean(self.u_g, i),
                z_face_mean(self.w_g.0, self.w_g.1, i),
            ),
            (
                x_face_mean(self.u_s, i),
                z_face_mean(self.w_s.0, self.w_s.1, i),
            ),
        )
    }
}

/// The gas-solid exchange coefficients K_gs [kg/(m^3 s)] and the particle
/// relaxation times tau_F [s] of solid `s` along one row of cells, at volume
/// fractions `a`, gas fractions `a_g` and the row's cell-centre velocities:
/// one drag evaluation serves both (drag.rs: K = (3/4) a_s rho_g X / d,
/// tau_F = rho_s / ((3/4) rho_g X / d)), its powers a row at a time.
#[inline(always)]
fn drag_and_relaxation_times(
    cfg: &TwoFluidConfig,
    s: usize,
    a: &[f64],
    a_g: &[f64],
    velocities: &RowVelocities,
    drag: &mut [f64],
    tau_f: &mut [f64],
) {
    let (gas, ph) = (&cfg.gas, &cfg.solids[s]);
    // The slips first (into `tau_f`), then X = |dU| Cd (into `drag`).
    for (i, slip) in tau_f.iter_mut().enumerate() {
        let ((ug, wg), (us, ws)) = velocities.at(i);
        *slip = ((ug - us).powi(2) + (wg - ws).powi(2)).sqrt();
    }
    let properties = (gas.density, gas.viscosity, ph.diameter);
    slip_times_drag_coefficient_row(cfg.drag, a_g, properties, tau_f, drag);
    for i in 0..drag.len() {
        let per_volume = 0.75 * gas.density * drag[i] / ph.diameter;
        (drag[i], tau_f[i]) = (a[i].max(ALPHA_FLOOR) * per_volume, ph.density / per_volume);
    }
}

/// Smallest volume fraction used in the momentum equations of a phase, so that
/// a phase absent from a cell still has a defined (drag-dominated) velocity.
/// Fluxes and masses always use the true volume fraction.
pub const ALPHA_FLOOR: f64 = 1e-8;

/// Cell-centre velocity (mean of the two faces in each direction) [m/s].
#[inline]
pub fn cell_velocity(mesh: &Mesh, u: &[f64], w: &[f64], c: usize) -> (f64, f64) {
    cell_velocity_at(mesh, u, w, (c % mesh.nx, c / mesh.nx))
}

/// Cell-centre velocity of cell (i, k), as [`cell_velocity`] [m/s].
#[inline]
pub fn cell_velocity_at(mesh: &Mesh, u: &[f64], w: &[f64], (i, k): (usize, usize)) -> (f64, f64) {
    let (nx, row) = (mesh.nx, k * (mesh.nx + 1));
    let uc = x_face_mean(&u[row..row + nx + 1], i);
    let wc = z_face_mean(&w[k * nx..(k + 1) * nx], &w[(k + 1) * nx..(k + 2) * nx], i);
    (uc, wc)
}

/// The cell-centre value of cell `i` of a row from the row's x-face values
/// (`nx + 1` of them): the mean of its west and east faces.
#[inline(always)]
fn x_face_mean(x_faces: &[f64], i: usize) -> f64 {
    0.5 * (x_faces[i] + x_faces[i + 1])
}

/// The cell-centre value of cell `i` of a row from the z-face values below
/// and above the row: the mean of its south and north faces.
#[inline(always)]
fn z_face_mean(south: &[f64], north: &[f64], i: usize) -> f64 {
    0.5 * (south[i] + north[i])
}

/// Velocity-gradient invariants at cell centres from the face velocities,
/// in the first `rows` cell rows (the rest keep what they held). Normal
/// rates from the two faces; shear rates from centred differences of the
/// cell-centre velocities (one-sided at the boundaries).
#[inline(always)]
pub fn strain_invariants(mesh: &Mesh, u: &[f64], w: &[f64], out: &mut Strain, rows: usize) {
    let (nx, nz) = (mesh.nx, mesh.nz);
    // Row slices: the x-faces of row k (nx + 1) and the z-faces below and
    // above it (nx each).
    let u_row = |k: usize| &u[k * (nx + 1)..(k + 1) * (nx + 1)];
    let w_row = |k: usize| &w[k * nx..(k + 1) * nx];
    for k in 0..rows.min(nz) {
        let (k0, k1) = (k.saturating_sub(1), (k + 1).min(nz - 1));
        let (uk, u0, u1) = (u_row(k), u_row(k0), u_row(k1));
        let (w_s, w_n) = (w_row(k), w_row(k + 1));
        let ax = &mesh.area_x[k * (nx + 1)..(k + 1) * (nx + 1)];
        let cells = k * nx..(k + 1) * nx;
        let volume = &mesh.volume[cells.clone()];
        let divergence = &mut out.divergence[cells.clone()];
        let two_s_s = &mut out.two_s_s[cells.clone()];
        let i2d = &mut out.i2d[cells];
        // Cell-centre velocities: u of cell i in a row, w of cell i in row k.
        let uc = x_face_mean;
        let wc = |i: usize| z_face_mean(w_s, w_n, i);
        for i in 0..nx {
            let ux = (uk[i + 1] - uk[i]) / mesh.dx[i];
            let wz = (w_n[i] - w_s[i]) / mesh.dz[k];
            let hoop = if mesh.axisymmetric {
                uc(uk, i) / mesh.xc[i]
            } else {
                0.0
            };
            let div = (ax[i + 1] * uk[i + 1] - ax[i] * uk[i] + mesh.area_z[i] * (w_n[i] - w_s[i]))
                / volume[i];
            let uz = if k1 > k0 {
                (uc(u1, i) - uc(u0, i)) / (mesh.zc[k1] - mesh.zc[k0])
            } else {
                0.0
            };
            let (i0, i1) = (i.saturating_sub(1), (i + 1).min(nx - 1));
            let wx = if i1 > i0 {
                (wc(i1) - wc(i0)) / (mesh.xc[i1] - mesh.xc[i0])
            } else {
                0.0
            };
            let shear = uz + wx;
            divergence[i] = div;
            two_s_s[i] = 2.0 * (ux * ux + wz * wz + hoop * hoop) + shear * shear;
            i2d[i] = ((ux - wz).powi(2) + (wz - hoop).powi(2) + (hoop - ux).powi(2)) / 6.0
                + 0.25 * shear * shear;
        }
    }
}

/// The closures' entry points as free functions, for
/// [`crate::simd::avx2_variant`].
#[inline(always)]
fn evaluate_body(
    c: &mut Closures,
    mesh: &Mesh,
    cfg: &TwoFluidConfig,
    state: &FlowState,
    rows: usize,
) {
    c.evaluate_inline(mesh, cfg, state, rows)
}

#[inline(always)]
fn update_drag_body(
    c: &mut Closures,
    mesh: &Mesh,
    cfg: &TwoFluidConfig,
    state: &FlowState,
    rows: usize,
) {
    c.update_drag_inline(mesh, cfg, state, rows)
}

#[inline(always)]
fn solids_pressure_body(
    c: &mut Closures,
    mesh: &Mesh,
    cfg: &TwoFluidConfig,
    state: &FlowState,
    rows: usize,
) {
    c.solids_pressure_inline(mesh, cfg, state, rows)
}

crate::simd::avx2_variant!(fn evaluate_dispatched = evaluate_body(
    c: &mut Closures,
    mesh: &Mesh,
    cfg: &TwoFluidConfig,
    state: &FlowState,
    rows: usize,
));
crate::simd::avx2_variant!(fn update_drag_dispatched = update_drag_body(
    c: &mut Closures,
    mesh: &Mesh,
    cfg: &TwoFluidConfig,
    state: &FlowState,
    rows: usize,
));
crate::simd::avx2_variant!(fn solids_pressure_dispatched = solids_pressure_body(
    c: &mut Closures,
    mesh: &Mesh,
    cfg: &TwoFluidConfig,
    state: &FlowState,
    rows: usize,
));

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Boundaries, Geometry, Grid};

    /// An outer-iteration iterate at or above a_max (which the step's bound
    /// check never accepts) still gets finite closures with a solids
    /// pressure and slope that keep rising with a_s, so the next correction
    /// pushes it back instead of the step failing on a NaN.
    #[test]
    fn closures_stay_finite_and_rising_past_packing() {
        let grid =
            Grid::uniform(Geometry::Planar, 4, 1, 0.04, 0.01, Boundaries::closed_box()).unwrap();
        let mesh = Mesh::new(&grid);
        let cfg = TwoFluidConfig::bubbling_bed();
        let a_max = cfg.alpha_max;
        let alpha = vec![vec![0.55, a_max - 1e-3, a_max, a_max + 0.02]];
        let theta = vec![vec![1e-3; 4]];
        let state = FlowState::at_rest(4, mesh.n_xfaces(), mesh.n_zfaces(), &alpha, &theta);
        let mut cl = Closures::new(&mesh, 1);
        cl.evaluate(&mesh, &cfg, &state, mesh.nz);
        for c in 0..4 {
            for v in [
                cl.solids_pressure[0][c],
                cl.solids_pressure_derivative[0][c],
                cl.g0[c],
                cl.viscosity[1][c],
                cl.conductivity[0][c],
                cl.drag[0][c],
            ] {
                assert!(v.is_finite(), "cell {c}: {v}");
            }
            if c > 0 {
                assert!(cl.solids_pressure[0][c] > cl.solids_pressure[0][c - 1]);
                assert!(cl.solids_pressure_derivative[0][c] > 0.0);
            }
        }
        // Far above the bed weight per area of any scene (2.5 kPa in scene A).
        assert!(cl.solids_pressure[0][1] > 1e7);
    }
}
