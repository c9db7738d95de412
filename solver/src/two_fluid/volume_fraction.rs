//! Solids continuity with the implicit solids-pressure correction
//! (cfd-algorithm.md step 5; MFiX's solids volume-fraction correction).
//!
//! Convection is explicit in the volume fraction (TVD face values of a_s^n,
//! bounded at outflow Courant numbers below 1), implicit in the velocity of
//! the current outer iteration. The solids pressure is linearised about the
//! current iterate a_s^(m): a change a' = a_s^{n+1} - a_s^(m) changes the
//! face velocity by -e_s dP_s/da_s (a'_N - a'_P)/d, with e_s the phase's own
//! momentum response (its row of the eliminated face system). That gives the
//! symmetric positive definite correction
//!
//! ```text
//!   (V/dt) a'_P + sum_f G_f (a'_P - a'_N) = (V/dt)(a^n_P - a^(m)_P) - sum_f F*_f
//!   G_f = a_f e_s,f A_f (dP_s/da_s)_f
//! ```
//!
//! so a cell near packing, where dP_s/da_s is huge, resists further
//! compaction without any explicit stiffness limit. The new volume fraction
//! is then computed from the final face fluxes, a^{n+1} = a^n - dt/V sum_f F_f,
//! so solids mass is conserved to round-off whatever the solver tolerance;
//! nothing is clipped.

use super::config::SolidsPressureResponse;
use super::five_point::FivePoint;
use super::mesh::{CellRates, Mesh, RowOutflow};
use super::momentum::{assert_sweep_shapes, at, FaceSystem};
use super::partial_elimination::{
    gas_diagonal_with_other_drag, mixture_constrained_self_response, solid_self_response,
    MAX_PHASES,
};

/// What one volume-fraction solve did.
#[derive(Debug, Clone, Copy, Default)]
pub struct VolumeFractionReport {
    /// max |a^{n+1} - a^(m)| [-].
    pub max_change: f64,
    /// CG iterations of the correction.
    pub iterations: usize,
    /// Cells whose outgoing fluxes the positivity limiter scaled down.
    pub limited_cells: usize,
}

/// Response e_s of solid `s`'s face velocity to a unit solids-pressure force
/// at face `f`, multiplied by `v_per_d`, the face's V / d (0 on an inactive
/// face) [m/(s Pa)]: its
/// own (M^-1)_ss, or with the mixture constraint the drag-limited
/// [`mixture_constrained_response`](super::partial_elimination::mixture_constrained_response).
///
/// `n_p` is the phase count, `sys.ap.len()`: inlined with a literal (see
/// the caller), the phase loops unroll.
///
/// # Safety
/// `sys` and `alpha_face` must have passed [`assert_sweep_shapes`] (the
/// caller checks once per solve): the face's entries are read unchecked.
#[inline(always)]
unsafe fn response(
    sys: &FaceSystem,
    mode: SolidsPressureResponse,
    alpha_face: &[Vec<f64>],
    s: usize,
    f: usize,
    v_per_d: f64,
    n_p: usize,
) -> f64 {
    if !sys.active[f] {
        return 0.0;
    }
    debug_assert_eq!(n_p, sys.ap.len());
    // SAFETY: f < sys.active.len() (indexed, so checked, above), the length
    // of every array of sys and of alpha_face, which have n_p (drag n_p - 1)
    // arrays, and s < n_p - 1: the caller's contract.
    let e = unsafe {
        match mode {
            SolidsPressureResponse::SolidsOnly => {
                let mut a = [0.0; MAX_PHASES];
                let mut b = [0.0; MAX_PHASES];
                for k in 0..n_p {
                    a[k] = at(&sys.ap, k, f);
                }
                for j in 0..n_p - 1 {
                    b[j] = at(&sys.drag, j, f);
                }
                solid_self_response(&a[..n_p], &b[..n_p - 1], s)
            }
            SolidsPressureResponse::MixtureConstrained => {
                let a_gas = gas_diagonal_with_other_drag(
                    at(&sys.ap, 0, f),
                    s,
                    (0..n_p - 1).map(|j| at(&sys.drag, j, f)),
                );
                mixture_constrained_self_response(
                    a_gas,
                    at(&sys.ap, s + 1, f),
                    at(&sys.drag, s, f),
                    at(alpha_face, 0, f),
                    at(alpha_face, s + 1, f),
                )
            }
        }
    };
    e * v_per_d
}

crate::simd::avx2_fn! {
    /// Updates solid phase `s` (0-based): its volume fraction `alpha` (in: the
    /// iterate a^(m), out: a^{n+1}), the face velocities `u`, `w` (indexed by
    /// phase, gas 0; the solid's and, with
    /// [`SolidsPressureResponse::MixtureConstrained`], every phase's, corrected
    /// consistently) and the final volume fluxes `vol_x`, `vol_z` [m^3/s]
    /// (likewise per phase). `tolerance` is the relative residual of the CG
    /// solve of the correction. Only the first `rows` cell rows are solved: the
    /// rows above hold no solids and receive none this step
    /// ([`super::solids_region`]), so their a_s stays zero.
    ///
    /// Compiled for AVX2 where the CPU has it (the same bits: crate::simd).
    pub fn solve_solid_continuity(
        mesh: &Mesh,
        s: usize,
        rates: &CellRates,
        mode: SolidsPressureResponse,
        alpha_old: &[f64],
        alpha: &mut [f64],
        alpha_face_x: &[Vec<f64>],
        alpha_face_z: &[Vec<f64>],
        u: &mut [Vec<f64>],
        w: &mut [Vec<f64>],
        dps_dalpha: &[f64],
        sys_x: &FaceSystem,
        sys_z: &FaceSystem,
        system: &mut FivePoint,
        correction: &mut [f64],
        vol_x: &mut [Vec<f64>],
        vol_z: &mut [Vec<f64>],
        tolerance: f64,
        rows: usize,
    ) -> VolumeFractionReport {
        let (nx, nz) = (mesh.nx, rows.min(mesh.nz));
        let kp = s + 1;
        let dt = rates.dt;
        assert!(
            rates.volume_per_dt.len() == mesh.n_cells() && rates.dt_per_volume.len() == mesh.n_cells(),
            "one step factor per cell"
        );
        assert_sweep_shapes(sys_x, alpha_face_x, mesh.n_xfaces());
        assert_sweep_shapes(sys_z, alpha_face_z, mesh.n_zfaces());
        // Predicted fluxes F* = a_f u A (zero on walls, the inlet and the axis,
        // where the face velocity of a solid is zero), and zero on the faces
        // above the live rows, whose cells hold less than EMPTY and send nothing
        // (what the positivity limiter would make of them).
        live_face_volume_fluxes(
            mesh,
            (&alpha_face_x[kp], &alpha_face_z[kp]),
            (&u[kp], &w[kp]),
            (&mut vol_x[kp], &mut vol_z[kp]),
            nz,
        );
        // Assemble, row by row over slices (every coefficient of the live rows
        // is written, so no clearing pass): the right-hand side, the couplings
        // G_f on interior faces (not the faces to the solids-free rows above,
        // where the face fraction is zero), then the diagonal V/dt + sum G_f
        // (added west, east, south, north: the order of FivePoint::couple).
        system.set_active_rows(nz);
        for k in 0..nz {
            let cells = k * nx..(k + 1) * nx;
            let row = RowOutflow::of(nx, &vol_x[kp], &vol_z[kp], k);
            let (v_per_dt, a_old, a) = (
                &rates.volume_per_dt[cells.clone()],
                &alpha_old[cells.clone()],
                &alpha[cells.clone()],
            );
            let rhs = &mut system.rhs[cells];
            for i in 0..nx {
                rhs[i] = v_per_dt[i] * (a_old[i] - a[i]) - row.at(i);
            }
        }
        // The coupling of a face's two cells `lo` and `hi` through the
        // solids-pressure response, a_f e A dP_s/da_s (the two cells' mean)
        // [m^3/s], for face `f` of volume per centre distance `v_per_d` and area
        // `area`.
        let coupling = |sys: &FaceSystem, alpha_face: &[Vec<f64>], f, (v_per_d, area), (lo, hi)| {
            // SAFETY: both face systems and face-fraction sets passed
            // assert_sweep_shapes at the top of this function.
            let e = with_phase_count!(sys.ap.len(), |n_p| unsafe {
                response(sys, mode, alpha_face, s, f, v_per_d, n_p)
            });
            alpha_face[kp][f] * e * area * 0.5 * (dps_dalpha[lo] + dps_dalpha[hi])
        };
        // Gas + one solid under the mixture constraint (the default) by plain
        // loops over row slices, which the compiler vectorises; the general
        // response face by face otherwise. The same values either way.
        let two_phase_mixture =
            sys_x.ap.len() == 2 && mode == SolidsPressureResponse::MixtureConstrained;
        for k in 0..nz {
            let row = k * nx;
            system.west[row] = 0.0;
            system.east[row + nx - 1] = 0.0;
            if two_phase_mixture {
                let faces = k * (nx + 1) + 1..(k + 1) * (nx + 1) - 1;
                let face = MixtureFaces::of(sys_x, alpha_face_x, faces.clone());
                let geometry = (&mesh.volume_per_dist_u[faces.clone()], &mesh.area_x[faces]);
                let dps = (
                    &dps_dalpha[row..row + nx - 1],
                    &dps_dalpha[row + 1..row + nx],
                );
                let east = &mut system.east[row..row + nx - 1];
                face.couplings(geometry, dps, east);
                let (west, east) = (
                    &mut system.west[row + 1..row + nx],
                    &system.east[row..row + nx - 1],
                );
                west.copy_from_slice(east);
                continue;
            }
            for i in 1..nx {
                let f = mesh.xface(i, k);
                let cells = (row + i - 1, row + i);
                let geometry = (mesh.volume_per_dist_u[f], mesh.area_x[f]);
                let g = coupling(sys_x, alpha_face_x, f, geometry, cells);
                system.east[cells.0] = g;
                system.west[cells.1] = g;
            }
        }
        system.south[..nx.min(nz * nx)]
            .iter_mut()
            .for_each(|g| *g = 0.0);
        system.north[nz.saturating_sub(1) * nx..nz * nx]
            .iter_mut()
            .for_each(|g| *g = 0.0);
        for k in 1..nz {
            if two_phase_mixture {
                let (lo, hi) = ((k - 1) * nx..k * nx, k * nx..(k + 1) * nx);
                let faces = k * nx..(k + 1) * nx;
                let face = MixtureFaces::of(sys_z, alpha_face_z, faces.clone());
                let geometry = (&mesh.volume_per_dist_w[faces], &mesh.area_z[..nx]);
                let dps = (&dps_dalpha[lo.clone()], &dps_dalpha[hi.clone()]);
                face.couplings(geometry, dps, &mut system.north[lo.clone()]);
                let (south, north) = (&mut system.south[hi], &system.north[lo]);
                south.copy_from_slice(north);
                continue;
            }
            for i in 0..nx {
                let f = mesh.zface(i, k);
                let cells = ((k - 1) * nx + i, k * nx + i);
                let geometry = (mesh.volume_per_dist_w[f], mesh.area_z[i]);
                let g = coupling(sys_z, alpha_face_z, f, geometry, cells);
                system.north[cells.0] = g;
                system.south[cells.1] = g;
            }
        }
        {
            let live = nz * nx;
            let (diag, v_per_dt) = (&mut system.diag[..live], &rates.volume_per_dt[..live]);
            let (west, east) = (&system.west[..live], &system.east[..live]);
            let (south, north) = (&system.south[..live], &system.north[..live]);
            for c in 0..live {
                diag[c] = v_per_dt[c] + west[c] + east[c] + south[c] + north[c];
            }
        }
        // From zero on the live rows (the solve and the flux corrections read no
        // other).
        correction[..nz * nx].iter_mut().for_each(|v| *v = 0.0);
        // The correction only sets the solids-pressure part of the fluxes (the
        // update itself is conservative whatever its accuracy), so a relative
        // residual of `tolerance` (1e-4 by default: on scene A 1e-8 gave the same
        // steps and outer iterations at 40 % more cost) is ample; without any
        // coupling it is a diagonal solve.
        let live = nz * nx;
        let coupled = system.east[..live]
            .iter()
            .chain(&system.north[..live])
            .any(|g| *g > 0.0);
        let iterations = if coupled {
            system.solve_cg(correction, tolerance, 2000).0
        } else {
            for (x, (r, d)) in correction[..live]
                .iter_mut()
                .zip(system.rhs.iter().zip(&system.diag))
            {
                *x = r / d;
            }
            0
        };
        // Final fluxes and consistent velocity corrections. The solid's flux
        // changes by G_f (a'_- - a'_+) (= phi_s A du_s); with the mixture
        // constraint the gas takes the opposite volume flux (phi_g du_g = -phi_s
        // du_s, partial_elimination::mixture_constrained_response), the other
        // solids none.
        let counter_flow = mode == SolidsPressureResponse::MixtureConstrained;
        {
            let mut x = CorrectedFaces::of(vol_x, u, alpha_face_x, kp, counter_flow);
            for k in 0..nz {
                let (row, faces) = (k * nx, k * (nx + 1) + 1..(k + 1) * (nx + 1) - 1);
                let g = &system.west[row + 1..row + nx];
                let (a_w, a_e) = (
                    &correction[row..row + nx - 1],
                    &correction[row + 1..row + nx],
                );
                x.add_row(faces.clone(), &mesh.area_x[faces], g, (a_w, a_e));
            }
        }
        {
            let mut z = CorrectedFaces::of(vol_z, w, alpha_face_z, kp, counter_flow);
            for k in 1..nz {
                let (lo, hi) = ((k - 1) * nx..k * nx, k * nx..(k + 1) * nx);
                let g = &system.south[hi.clone()];
                let (a_s, a_n) = (&correction[lo], &correction[hi]);
                z.add_row(k * nx..(k + 1) * nx, &mesh.area_z[..nx], g, (a_s, a_n));
            }
        }
        let limited_cells = {
            let (gas_x, solid_x) = vol_x.split_at_mut(kp);
            let (gas_z, solid_z) = vol_z.split_at_mut(kp);
            let (gas_u, gas_w) = (&mut u[0], &mut w[0]);
            let counter = counter_flow.then_some(CounterFlow {
                x: GasFaces {
                    vol: &mut gas_x[0],
                    vel: gas_u,
                    alpha_face: &alpha_face_x[0],
                },
                z: GasFaces {
                    vol: &mut gas_z[0],
                    vel: gas_w,
                    alpha_face: &alpha_face_z[0],
                },
            });
            limit_for_positivity(
                mesh,
                (dt, nz),
                alpha_old,
                &mut solid_x[0],
                &mut solid_z[0],
                counter,
                system,
            )
        };
        let mut max_change: f64 = 0.0;
        for k in 0..nz {
            let cells = k * nx..(k + 1) * nx;
            let row = RowOutflow::of(nx, &vol_x[kp], &vol_z[kp], k);
            let (dt_per_v, a_old) = (
                &rates.dt_per_volume[cells.clone()],
                &alpha_old[cells.clone()],
            );
            let a = &mut alpha[cells];
            for i in 0..nx {
                let new = a_old[i] - dt_per_v[i] * row.at(i);
                max_change = max_change.max((new - a[i]).abs());
                a[i] = new;
            }
        }
        VolumeFractionReport {
            max_change,
            iterations,
            limited_cells,
        }
    }
}

/// A run of faces of a gas + one solid system, for the couplings of the
/// mixture-constrained response ([`response`] with two phases, as slices).
struct MixtureFaces<'a> {
    ap_g: &'a [f64],
    ap_s: &'a [f64],
    drag: &'a [f64],
    phi_g: &'a [f64],
    phi_s: &'a [f64],
    active: &'a [bool],
}

impl<'a> MixtureFaces<'a> {
    fn of(sys: &'a FaceSystem, alpha_face: &'a [Vec<f64>], faces: std::ops::Range<usize>) -> Self {
        Self {
            ap_g: &sys.ap[0][faces.clone()],
            ap_s: &sys.ap[1][faces.clone()],
            drag: &sys.drag[0][faces.clone()],
            phi_g: &alpha_face[0][faces.clone()],
            phi_s: &alpha_face[1][faces.clone()],
            active: &sys.active[faces],
        }
    }

    /// G_f = a_f e_s V/d A (dP_s/da_s)_f of each face of the run into
    /// `out`, as `solve_solid_continuity`'s `coupling` forms it: `geometry`
    /// the faces' V / d and areas, `dps` the two cells' dP_s/da_s.
    #[inline(always)]
    fn couplings(
        &self,
        (v_per_d, area): (&[f64], &[f64]),
        (dps_lo, dps_hi): (&[f64], &[f64]),
        out: &mut [f64],
    ) {
        let n = out.len();
        let (ap_g, ap_s, drag) = (&self.ap_g[..n], &self.ap_s[..n], &self.drag[..n]);
        let (phi_g, phi_s, active) = (&self.phi_g[..n], &self.phi_s[..n], &self.active[..n]);
        let (v_per_d, area) = (&v_per_d[..n], &area[..n]);
        let (dps_lo, dps_hi) = (&dps_lo[..n], &dps_hi[..n]);
        for i in 0..n {
            // The gas diagonal has no other solid's drag to add.
            let (pg, ps) = (phi_g[i], phi_s[i]);
            let e = if active[i] {
                mixture_constrained_self_response(ap_g[i], ap_s[i], drag[i], pg, ps)
            } else {
                0.0
            };
            out[i] = ps * (e * v_per_d[i]) * area[i] * 0.5 * (dps_lo[i] + dps_hi[i]);
        }
    }
}

/// One family of faces of the solid (`kp`) and the gas, as the final flux
/// correction of [`solve_solid_continuity`] changes them.
struct CorrectedFaces<'a> {
    vol_s: &'a mut [f64],
    vel_s: &'a mut [f64],
    vol_g: &'a mut [f64],
    vel_g: &'a mut [f64],
    phi_s: &'a [f64],
    phi_g: &'a [f64],
    /// The gas takes the opposite volume flux (the mixture constraint).
    counter_flow: bool,
}

impl<'a> CorrectedFaces<'a> {
    fn of(
        vol: &'a mut [Vec<f64>],
        vel: &'a mut [Vec<f64>],
        faces: &'a [Vec<f64>],
        kp: usize,
        counter_flow: bool,
    ) -> Self {
        let (gas_vol, solid_vol) = vol.split_at_mut(kp);
        let (gas_vel, solid_vel) = vel.split_at_mut(kp);
        Self {
            vol_s: &mut solid_vol[0],
            vel_s: &mut solid_vel[0],
            vol_g: &mut gas_vol[0],
            vel_g: &mut gas_vel[0],
            phi_s: &faces[kp],
            phi_g: &faces[0],
            counter_flow,
        }
    }

    /// The faces `faces` (areas `area`) between the cells with corrections
    /// `lo` and `hi` and couplings `g`: the solid's flux changes by extra =
    /// G_f (a'_lo - a'_hi) [m^3/s], its face velocity consistently; with the
    /// counter-flow the gas takes the opposite change (nothing changes
    /// where extra is zero). Branch-free, so the compiler vectorises it.
    #[inline(always)]
    fn add_row(
        &mut self,
        faces: std::ops::Range<usize>,
        area: &[f64],
        g: &[f64],
        (lo, hi): (&[f64], &[f64]),
    ) {
        let n = faces.len();
        let vol_s = &mut self.vol_s[faces.clone()];
        let vel_s = &mut self.vel_s[faces.clone()];
        let vol_g = &mut self.vol_g[faces.clone()];
        let vel_g = &mut self.vel_g[faces.clone()];
        let (phi_s, phi_g) = (&self.phi_s[faces.clone()], &self.phi_g[faces]);
        let (area, g, lo, hi) = (&area[..n], &g[..n], &lo[..n], &hi[..n]);
        for i in 0..n {
            let extra = g[i] * (lo[i] - hi[i]);
            let on = extra != 0.0;
            let a_s = phi_s[i] * area[i];
            let a_g = phi_g[i] * area[i];
            let gas_on = on && self.counter_flow && a_g > 0.0;
            let (vs, us, vg, ug) = (vol_s[i], vel_s[i], vol_g[i], vel_g[i]);
            vol_s[i] = if on { vs + extra } else { vs };
            vel_s[i] = if on && a_s > 0.0 {
                us + extra / a_s
            } else {
                us
            };
            vol_g[i] = if gas_on { vg - extra } else { vg };
            vel_g[i] = if gas_on { ug - extra / a_g } else { ug };
        }
    }
}

/// The volume fluxes a_f u A [m^3/s] of one phase, from its face volume
/// fractions and face velocities, on the faces of the first `rows` cell
/// rows (the x-faces of those rows, the z-faces below each of them, and
/// with every row live the outlet's row of faces too) and zero on the faces
/// above:
/// where the cells of row `rows - 1` and of every row above hold less than
/// [`EMPTY`], as the live rows of [`super::solids_region::solids_rows`]
/// leave them, zero is what the positivity limiter makes of those fluxes.
pub(super) fn live_face_volume_fluxes(
    mesh: &Mesh,
    alpha_face: (&[f64], &[f64]),
    velocity: (&[f64], &[f64]),
    vol: (&mut [f64], &mut [f64]),
    rows: usize,
) {
    // Compiled for AVX2 where the CPU has it (the same bits: crate::simd).
    live_fluxes_dispatched(mesh, alpha_face, velocity, vol, rows)
}

crate::simd::avx2_variant!(fn live_fluxes_dispatched = live_fluxes_inline(
    mesh: &Mesh,
    alpha_face: (&[f64], &[f64]),
    velocity: (&[f64], &[f64]),
    vol: (&mut [f64], &mut [f64]),
    rows: usize,
));

#[inline(always)]
fn live_fluxes_inline(
    mesh: &Mesh,
    (alpha_face_x, alpha_face_z): (&[f64], &[f64]),
    (u, w): (&[f64], &[f64]),
    (vol_x, vol_z): (&mut [f64], &mut [f64]),
    rows: usize,
) {
    let (n_x, n_z) = (mesh.n_xfaces(), mesh.n_zfaces());
    assert!(
        [alpha_face_x.len(), u.len(), vol_x.len()]
            .iter()
            .all(|&l| l == n_x)
            && [alpha_face_z.len(), w.len(), vol_z.len()]
                .iter()
                .all(|&l| l == n_z),
        "face arrays must have one entry per face"
    );
    let (nx, nz) = (mesh.nx, mesh.nz);
    let rows = rows.min(nz);
    let x_live = rows * (nx + 1);
    let z_live = if rows == nz { (nz + 1) * nx } else { rows * nx };
    let (ax, az) = (&alpha_face_x[..x_live], &alpha_face_z[..z_live]);
    let (u, w) = (&u[..x_live], &w[..z_live]);
    let (vx, vx_above) = vol_x.split_at_mut(x_live);
    let (vz, vz_above) = vol_z.split_at_mut(z_live);
    for (((v, a), u), area) in vx.iter_mut().zip(ax).zip(u).zip(&mesh.area_x) {
        *v = a * u * area;
    }
    for ((v, a), w) in vz
        .chunks_exact_mut(nx)
        .zip(az.chunks_exact(nx))
        .zip(w.chunks_exact(nx))
    {
        for (((v, a), w), area) in v.iter_mut().zip(a).zip(w).zip(&mesh.area_z) {
            *v = a * w * area;
        }
    }
    vx_above.iter_mut().for_each(|v| *v = 0.0);
    vz_above.iter_mut().for_each(|v| *v = 0.0);
}

/// Solids fraction below which a cell counts as empty and sends no flux [-].
pub const EMPTY: f64 = 1e-30;

/// Positivity limiter of the explicit update: a cell may not send out more
/// than it holds, dt sum_out F <= a^n V. Where it would, all its outgoing
/// fluxes are scaled by lambda = a^n V / (dt sum_out F) < 1 (each face flux is
/// outgoing from exactly one cell, so mass stays conserved to round-off and
/// a^{n+1} >= 0 whatever the inflow). This acts only where a phase is nearly
/// absent and moves fast (particles falling through the freeboard); the count
/// is reported. With `counter` (the mixture-constrained response) the gas
/// takes back every volume flux the limiter removes, through its flux and
/// face velocity, so the mixture volume balance of the pressure correction
/// still holds. `scratch` provides workspace (its `rhs` array is overwritten).
/// It works on the first `rows` cell rows, their x-faces and the z-faces up
/// to the top of row `rows - 1`: the caller has no flux above them (the
/// live rows, [`live_face_volume_fluxes`]).
#[inline(always)]
fn limit_for_positivity(
    mesh: &Mesh,
    (dt, rows): (f64, usize),
    alpha_old: &[f64],
    vol_x: &mut [f64],
    vol_z: &mut [f64],
    mut counter: Option<CounterFlow>,
    scratch: &mut FivePoint,
) -> usize {
    let (nx, nz) = (mesh.nx, mesh.nz);
    let rows = rows.min(nz);
    let lambda = &mut scratch.rhs;
    let mut limited = 0;
    for k in 0..rows {
        for i in 0..nx {
            let c = mesh.cell(i, k);
            let out = vol_x[mesh.xface(i + 1, k)].max(0.0)
                + (-vol_x[mesh.xface(i, k)]).max(0.0)
                + vol_z[mesh.zface(i, k + 1)].max(0.0)
                + (-vol_z[mesh.zface(i, k)]).max(0.0);
            // A margin of 1e-12 keeps round-off from leaving -1e-30 behind; a
            // practically empty cell (a < EMPTY) sends nothing, which also keeps
            // subnormal numbers (slow, and round-off of zero) out of the field.
            let held = alpha_old[c] * mesh.volume[c] * (1.0 - 1e-12);
            lambda[c] = if alpha_old[c] < EMPTY {
                if out > 0.0 {
                    limited += 1;
                }
                0.0
            } else if dt * out > held {
                limited += 1;
                held / (dt * out)
            } else {
                1.0
            };
        }
    }
    if limited == 0 {
        return 0;
    }
    for k in 0..rows {
        for i in 0..=nx {
            let f = mesh.xface(i, k);
            let v = vol_x[f];
            let scale = if v > 0.0 && i > 0 {
                lambda[mesh.cell(i - 1, k)]
            } else if v < 0.0 && i < nx {
                lambda[mesh.cell(i, k)]
            } else {
                1.0
            };
            if scale < 1.0 {
                vol_x[f] = v * scale;
                if let Some(g) = counter.as_mut() {
                    g.x.take_back(f, v * (1.0 - scale), mesh.area_x[f]);
                }
            }
        }
    }
    for k in 0..=rows.min(nz) {
        for i in 0..nx {
            let f = mesh.zface(i, k);
            let v = vol_z[f];
            let scale = if v > 0.0 && k > 0 {
                lambda[mesh.cell(i, k - 1)]
            } else if v < 0.0 && k < nz {
                lambda[mesh.cell(i, k)]
            } else {
                1.0
            };
            if scale < 1.0 {
                vol_z[f] = v * scale;
                if let Some(g) = counter.as_mut() {
                    g.z.take_back(f, v * (1.0 - scale), mesh.area_z[i]);
                }
            }
        }
    }
    limited
}

/// The gas's share of a limited solids flux, on the x- and on the z-faces.
struct CounterFlow<'a> {
    x: GasFaces<'a>,
    z: GasFaces<'a>,
}

/// The gas's volume fluxes, face velocities and face volume fractions on one
/// family of faces.
struct GasFaces<'a> {
    vol: &'a mut [f64],
    vel: &'a mut [f64],
    alpha_face: &'a [f64],
}

impl GasFaces<'_> {
    /// The gas takes `removed` [m^3/s] (the solids flux the limiter took off
    /// face `f` of area `area`), through its flux and its face velocity.
    fn take_back(&mut self, f: usize, removed: f64, area: f64) {
        let a_g = self.alpha_face[f] * area;
        if a_g > 0.0 {
            self.vol[f] += removed;
            self.vel[f] += removed / a_g;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Boundaries, Geometry, Grid};

    /// A cell that would send out more solids than it holds has its outgoing
    /// solids fluxes scaled down to what it holds; with the counter-flow the
    /// gas takes back exactly the removed volume flux on those faces, through
    /// a face velocity consistent with its flux, so the mixture volume flux of
    /// every face is unchanged; faces of unlimited cells are untouched.
    #[test]
    fn limited_solids_flux_is_taken_back_by_the_gas() {
        let grid =
            Grid::uniform(Geometry::Planar, 3, 1, 0.03, 0.01, Boundaries::closed_box()).unwrap();
        let mesh = Mesh::new(&grid);
        let nfx = mesh.n_xfaces();
        let nfz = mesh.n_zfaces();
        let dt = 1.0;
        let alpha_old = [0.1, 0.3, 0.3];
        // Cell 0 sends 3x what it holds through its east face; cell 1 sends a
        // little through its east face (no limit there).
        let held0 = alpha_old[0] * mesh.volume[0];
        let mut sx = vec![0.0; nfx];
        sx[mesh.xface(1, 0)] = 3.0 * held0 / dt;
        sx[mesh.xface(2, 0)] = 0.01 * held0 / dt;
        let mut sz = vec![0.0; nfz];
        let phi_g = vec![0.8; nfx];
        let phi_gz = vec![0.8; nfz];
        let mut gu: Vec<f64> = (0..nfx).map(|f| 0.1 * f as f64).collect();
        let mut gw = vec![0.0; nfz];
        let mut gx: Vec<f64> = (0..nfx)
            .map(|f| phi_g[f] * gu[f] * mesh.area_x[f])
            .collect();
        let mut gz = vec![0.0; nfz];
        let mixture_before: Vec<f64> = (0..nfx).map(|f| sx[f] + gx[f]).collect();
        let sx_before = sx.clone();
        let mut scratch = FivePoint::new(3, 1);
        let limited = limit_for_positivity(
            &mesh,
            (dt, mesh.nz),
            &alpha_old,
            &mut sx,
            &mut sz,
            Some(CounterFlow {
                x: GasFaces {
                    vol: &mut gx,
                    vel: &mut gu,
                    alpha_face: &phi_g,
                },
                z: GasFaces {
                    vol: &mut gz,
                    vel: &mut gw,
                    alpha_face: &phi_gz,
                },
            }),
            &mut scratch,
        );
        assert_eq!(limited, 1);
        let f1 = mesh.xface(1, 0);
        assert!((sx[f1] * dt - held0 * (1.0 - 1e-12)).abs() <= 1e-15 * held0);
        assert_eq!(sx[mesh.xface(2, 0)], sx_before[mesh.xface(2, 0)]);
        for f in 0..nfx {
            let mixture = sx[f] + gx[f];
            assert!(
                (mixture - mixture_before[f]).abs() <= 1e-14 * mixture_before[f].abs().max(1e-30),
                "face {f}: {mixture} vs {}",
                mixture_before[f]
            );
            let consistent = phi_g[f] * gu[f] * mesh.area_x[f];
            assert!((gx[f] - consistent).abs() <= 1e-14 * gx[f].abs().max(1e-30));
        }
        assert!(gx[f1] > mixture_before[f1] - sx_before[f1]);
    }
}
