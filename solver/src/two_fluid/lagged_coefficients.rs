//! The momentum equations with their coefficients linearised once per step
//! (`ClosureUpdate::DragAndSolidsPressure`, the default under implicit
//! Euler).
//!
//! The step's first outer iteration assembles every face equation in full
//! ([`super::momentum::assemble_x`] / `assemble_z`); [`store`] then keeps
//! what of it does not follow the iterate. The later iterations call
//! [`refresh`] instead of the assembly: the convection and viscous
//! coefficients (from the first iteration's mass fluxes and transport
//! closures) and the lagged sources stay, and only the terms that follow the
//! iterate are renewed from the current a_k and closures (g0, P_s and the
//! drag are re-evaluated every iteration):
//!
//! ```text
//!   b     = b^(0) - rho a_f g V                (z-faces: the weight, g downwards)
//!                 - V (P_s+ - P_s-) / d        (solids)
//!   pcoef = a_f V / d,    drag = K_gs,f V
//!   a_P   = a_P^(0) + rho (a_f - a_f^n) V / dt + sum_out F^(0)
//! ```
//!
//! with b^(0) the first iteration's source less its iterate terms and
//! a_P^(0) its diagonal. The diagonal's correction makes the face equation
//! the conservative
//!
//! ```text
//!   rho (a_f u - a_f^n u^n) V / dt + sum_faces F^(0) u_upwind = ...
//! ```
//!
//! whichever fluxes F^(0) carry the momentum. The assembled a_P = rho a_f^n
//! V/dt + sum max(-F, 0) is that form only where the same fluxes satisfy
//! continuity with the current a_f, which lagged fluxes do not: without the
//! correction the column's momentum balance missed by 3.8e-3 of the bed
//! weight (`two_fluid_bed::distributor_and_walls_together_carry_the_weight_of_a_jetted_bed`,
//! 4.8e-4 with it). The step stays first order in time (the lag is one
//! step's change of the fluxes and closures); BDF2 would not, so the model
//! assembles every iteration under BDF2.

use super::mesh::FaceFamily;
use super::momentum::{FaceSystem, MomentumInputs, PhaseFields};
use super::state::FlowState;

/// What the first outer iteration's face equations keep for the later ones
/// (one family of faces), per phase and face; empty until first stored.
#[derive(Debug, Clone, Default)]
pub struct LaggedFaces {
    /// The source less its iterate terms [N].
    b: Vec<Vec<f64>>,
    /// The diagonal plus the net mass outflow of the face's control volume
    /// through the fluxes it was assembled with [kg/s].
    ap: Vec<Vec<f64>>,
}

impl LaggedFaces {
    fn fit(&mut self, sys: &FaceSystem) {
        if self.b.len() != sys.b.len() || self.b.iter().zip(&sys.b).any(|(a, b)| a.len() != b.len())
        {
            self.b = sys.b.iter().map(|b| vec![0.0; b.len()]).collect();
            self.ap = self.b.clone();
        }
    }
}

/// After the full assembly of a step's first outer iteration (with the
/// inputs `inp` it used): keeps what the later iterations reuse.
pub fn store(
    inp: &MomentumInputs,
    state: &FlowState,
    (sys_x, sys_z): (&FaceSystem, &FaceSystem),
    (lag_x, lag_z): (&mut LaggedFaces, &mut LaggedFaces),
) {
    lag_x.fit(sys_x);
    lag_z.fit(sys_z);
    for kp in 0..state.n_phases() {
        x_rows(inp, state, kp, Pass::Store(sys_x, lag_x));
        z_rows(inp, state, kp, Pass::Store(sys_z, lag_z));
    }
}

/// The face equations of a later outer iteration from the stored ones and
/// the current iterate (`state`, `inp.closures`), instead of an assembly:
/// row by row over slices, with the iterate terms [`store`] took off (the
/// test `the_row_passes_are_the_face_passes_to_the_bit` holds both to the
/// face-by-face form).
pub fn refresh(
    inp: &MomentumInputs,
    state: &FlowState,
    (sys_x, sys_z): (&mut FaceSystem, &mut FaceSystem),
    (lag_x, lag_z): (&LaggedFaces, &LaggedFaces),
) {
    for kp in 0..state.n_phases() {
        x_rows(inp, state, kp, Pass::Refresh(sys_x, lag_x));
        z_rows(inp, state, kp, Pass::Refresh(sys_z, lag_z));
    }
}

/// The cell values one row of faces reads: the fractions at the start of
/// the step and now, and (solids) P_s and the cell drag K_gs, of the cells
/// on the low and the high side of each face.
struct SideCells<'a> {
    old: Sides<'a>,
    now: Sides<'a>,
    /// P_s and K_gs (solids only).
    solid: Option<(Sides<'a>, Sides<'a>)>,
}

/// One cell value on the low and on the high side of each face of a row.
type Sides<'a> = (&'a [f64], &'a [f64]);

/// What a row pass does: [`store`] (keep the first iteration's equations
/// less their iterate terms) or [`refresh`] (put the current iterate terms
/// back).
enum Pass<'a> {
    Store(&'a FaceSystem, &'a mut LaggedFaces),
    Refresh(&'a mut FaceSystem, &'a LaggedFaces),
}

/// The iterate terms of face i's source, as `x_faces` / `z_faces` form
/// them: the weight -rho a_f g V (z-faces: `g` is `Some`), the
/// solids-pressure force -V (P_s+ - P_s-) / d (solids, `interior` faces).
#[inline(always)]
fn iterate_terms(
    cells: &SideCells,
    i: usize,
    (g, interior): (Option<f64>, bool),
    (rho, a_now, v, v_per_d): (f64, f64, f64, f64),
) -> f64 {
    let pressure_force = match cells.solid {
        Some(((p_lo, p_hi), _)) if interior => Some(-v_per_d * (p_hi[i] - p_lo[i])),
        _ => None,
    };
    match (g, pressure_force) {
        (Some(g), Some(f)) => -rho * a_now * g * v + f,
        (Some(g), None) => -rho * a_now * g * v,
        (None, Some(f)) => f,
        (None, None) => 0.0,
    }
}

/// One row of faces of phase `kp`: `n` faces from face `f0`, whose low and
/// high cells are `cells`; the face volumes `v` and V / d `v_per_d`; `g`
/// the gravity of the weight on z-faces (`None` on x-faces); `interior`:
/// the face's control volume lies between two cells (the solids-pressure
/// gradient and the accumulation correction apply; not at the outlet);
/// `net(i)`: the net mass outflow of face i's control volume through the
/// assembly's fluxes (read by the store of interior faces only).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn row_pass(
    pass: &mut Pass,
    kp: usize,
    (f0, n): (usize, usize),
    cells: &SideCells,
    (v, v_per_d): (&[f64], &[f64]),
    (rho, floor, inv_dt): (f64, f64, f64),
    (g, interior): (Option<f64>, bool),
    net: impl Fn(usize) -> f64,
) {
    let faces = f0..f0 + n;
    let (v, v_per_d) = (&v[faces.clone()], &v_per_d[faces.clone()]);
    let (old_lo, old_hi) = (&cells.old.0[..n], &cells.old.1[..n]);
    let (now_lo, now_hi) = (&cells.now.0[..n], &cells.now.1[..n]);
    let fraction = |lo: f64, hi: f64| (0.5 * (lo + hi)).max(floor);
    let kind = (g, interior);
    match pass {
        Pass::Store(sys, lag) => {
            let (b, ap) = (&sys.b[kp][faces.clone()], &sys.ap[kp][faces.clone()]);
            let kept_b = &mut lag.b[kp][faces.clone()];
            let kept_ap = &mut lag.ap[kp][faces];
            for i in 0..n {
                let a_now = fraction(now_lo[i], now_hi[i]);
                let terms = iterate_terms(cells, i, kind, (rho, a_now, v[i], v_per_d[i]));
                kept_b[i] = b[i] - terms;
                kept_ap[i] = ap[i] + if interior { net(i) } else { 0.0 };
            }
        }
        Pass::Refresh(sys, lag) => {
            let (kept_b, kept_ap) = (&lag.b[kp][faces.clone()], &lag.ap[kp][faces.clone()]);
            {
                let b = &mut sys.b[kp][faces.clone()];
                let ap = &mut sys.ap[kp][faces.clone()];
                let pcoef = &mut sys.pcoef[kp][faces.clone()];
                for i in 0..n {
                    let a_old = fraction(old_lo[i], old_hi[i]);
                    let a_now = fraction(now_lo[i], now_hi[i]);
                    let terms = iterate_terms(cells, i, kind, (rho, a_now, v[i], v_per_d[i]));
                    b[i] = kept_b[i] + terms;
                    let accumulation = if interior {
                        rho * (a_now - a_old) * v[i] * inv_dt
                    } else {
                        0.0
                    };
                    ap[i] = kept_ap[i] + accumulation;
                    pcoef[i] = a_now * v_per_d[i];
                }
            }
            if let Some((_, (d_lo, d_hi))) = cells.solid {
                let drag = &mut sys.drag[kp - 1][faces];
                for i in 0..n {
                    drag[i] = 0.5 * (d_lo[i] + d_hi[i]).max(0.0) * v[i];
                }
            }
        }
    }
}

impl<'a> SideCells<'a> {
    /// The values of phase `ph`'s cells `lo` (the low sides of a row of
    /// faces) and `hi` (their high sides).
    fn of(ph: &PhaseFields<'a>, lo: std::ops::Range<usize>, hi: std::ops::Range<usize>) -> Self {
        let sides = |c: &'a [f64]| -> Sides<'a> { (&c[lo.clone()], &c[hi.clone()]) };
        Self {
            old: sides(ph.alpha_old),
            now: sides(ph.alpha_now),
            solid: ph
                .solid
                .as_ref()
                .map(|sd| (sides(sd.pressure), sides(sd.drag))),
        }
    }
}

crate::simd::avx2_variant!(
    /// [`store`] or [`refresh`] of phase `kp`'s x-faces (the interior ones of
    /// the live rows).
    /// Compiled for AVX2 where the CPU has it (the same bits: crate::simd).
    fn x_rows = x_rows_inline(inp: &MomentumInputs, state: &FlowState, kp: usize, pass: Pass)
);

#[inline(always)]
fn x_rows_inline(inp: &MomentumInputs, state: &FlowState, kp: usize, mut pass: Pass) {
    let m = inp.mesh;
    let (nx, nz) = (m.nx, m.nz);
    let ph = PhaseFields::new(inp, state, kp, FaceFamily::X);
    let rows = if kp > 0 { inp.solids_rows.min(nz) } else { nz };
    let constants = (ph.rho, ph.floor, 1.0 / inp.dt);
    let geometry = (&m.volume_u[..], &m.volume_per_dist_u[..]);
    let (fx, fz) = (ph.fx, ph.fz);
    for k in 0..rows {
        // Faces i = 1..nx of row k: low cells i - 1, high cells i.
        let cells = SideCells::of(&ph, k * nx..(k + 1) * nx - 1, k * nx + 1..(k + 1) * nx);
        let faces = (m.xface(1, k), nx - 1);
        // The u-CV's net mass outflow (its east and west faces are the
        // cells' centres, north and south the z-faces above and below).
        let row = &fx[k * (nx + 1)..(k + 1) * (nx + 1)];
        let (below, above) = (&fz[k * nx..(k + 1) * nx], &fz[(k + 1) * nx..(k + 2) * nx]);
        let net = |j: usize| {
            let i = j + 1;
            0.5 * (row[i + 1] - row[i - 1])
                + 0.5 * (above[i - 1] + above[i] - below[i - 1] - below[i])
        };
        row_pass(
            &mut pass,
            kp,
            faces,
            &cells,
            geometry,
            constants,
            (None, true),
            net,
        );
    }
}

crate::simd::avx2_variant!(
    /// [`store`] or [`refresh`] of phase `kp`'s z-faces (the interior ones up
    /// to the live rows, and the outlet's: no P_s gradient, no accumulation
    /// correction).
    /// Compiled for AVX2 where the CPU has it (the same bits: crate::simd).
    fn z_rows = z_rows_inline(inp: &MomentumInputs, state: &FlowState, kp: usize, pass: Pass)
);

#[inline(always)]
fn z_rows_inline(inp: &MomentumInputs, state: &FlowState, kp: usize, mut pass: Pass) {
    let m = inp.mesh;
    let (nx, nz) = (m.nx, m.nz);
    let ph = PhaseFields::new(inp, state, kp, FaceFamily::Z);
    let top = if m.has_outlet() { nz } else { nz - 1 };
    let top = if kp > 0 {
        top.min(inp.solids_rows)
    } else {
        top
    };
    let geometry = (&m.volume_w[..], &m.volume_per_dist_w[..]);
    let constants = (ph.rho, ph.floor, 1.0 / inp.dt);
    let (fx, fz) = (ph.fx, ph.fz);
    for k in 1..=top {
        let is_outlet = k == nz;
        let lo = (k - 1) * nx..k * nx;
        // The outlet face's control volume is the top cell's half: both
        // sides are the top cell.
        let hi = if is_outlet {
            lo.clone()
        } else {
            k * nx..(k + 1) * nx
        };
        let cells = SideCells::of(&ph, lo, hi);
        let faces = (m.zface(0, k), nx);
        let kind = (Some(inp.cfg.gravity), !is_outlet);
        // The w-CV's net mass outflow (interior faces only: its east and
        // west faces are the x-faces of the rows below and above, its
        // north and south the cells' centres).
        let (lo_row, hi_row) = ((k - 1) * (nx + 1), k * (nx + 1));
        let net = |i: usize| {
            let f = faces.0 + i;
            0.5 * (fx[lo_row + i + 1] + fx[hi_row + i + 1] - fx[lo_row + i] - fx[hi_row + i])
                + 0.5 * (fz[f + nx] - fz[f - nx])
        };
        row_pass(&mut pass, kp, faces, &cells, geometry, constants, kind, net);
    }
}

/// The face-by-face form of [`store`] and [`refresh`] (the form before they
/// went row by row), the reference the tests hold the row passes to.
#[cfg(test)]
mod face_by_face {
    use super::*;

    /// [`store`] face by face through [`FacePass`] (the reference form).
    pub(super) fn store_by_faces(
        inp: &MomentumInputs,
        state: &FlowState,
        (sys_x, sys_z): (&FaceSystem, &FaceSystem),
        (lag_x, lag_z): (&mut LaggedFaces, &mut LaggedFaces),
    ) {
        lag_x.fit(sys_x);
        lag_z.fit(sys_z);
        for kp in 0..state.n_phases() {
            x_faces(inp, state, kp, &mut Store::of(sys_x, lag_x, kp));
            z_faces(inp, state, kp, &mut Store::of(sys_z, lag_z, kp));
        }
    }

    /// [`refresh`] face by face through [`FacePass`] (the reference form).
    pub(super) fn refresh_by_faces(
        inp: &MomentumInputs,
        state: &FlowState,
        (sys_x, sys_z): (&mut FaceSystem, &mut FaceSystem),
        (lag_x, lag_z): (&LaggedFaces, &LaggedFaces),
    ) {
        for kp in 0..state.n_phases() {
            x_faces(inp, state, kp, &mut Refresh::of(sys_x, lag_x, kp));
            z_faces(inp, state, kp, &mut Refresh::of(sys_z, lag_z, kp));
        }
    }

    /// What a pass does with one face of one phase: `cells` are its two cells,
    /// `fractions` its face volume fractions (start of the step, now), `terms`
    /// the iterate terms of its source, `net` the net mass outflow of its
    /// control volume (None: no accumulation correction; computed only where
    /// `NET`), `(v, v_per_d, 1/dt)` its volume, volume over centre distance and
    /// 1/dt.
    trait FacePass {
        /// Whether the pass reads `net` (else it is passed as Some(0.0)).
        const NET: bool;
        #[allow(clippy::too_many_arguments)]
        fn face(
            &mut self,
            f: usize,
            ph: &PhaseFields,
            cells: (usize, usize),
            fractions: (f64, f64),
            geometry: (f64, f64, f64),
            terms: f64,
            net: Option<f64>,
        );
    }

    /// [`store`]'s pass over one phase's faces (the face-by-face reference
    /// form of [`store_by_faces`]).
    struct Store<'a> {
        b: &'a [f64],
        ap: &'a [f64],
        kept_b: &'a mut [f64],
        kept_ap: &'a mut [f64],
    }

    impl<'a> Store<'a> {
        fn of(sys: &'a FaceSystem, lag: &'a mut LaggedFaces, kp: usize) -> Self {
            Self {
                b: &sys.b[kp],
                ap: &sys.ap[kp],
                kept_b: &mut lag.b[kp],
                kept_ap: &mut lag.ap[kp],
            }
        }
    }

    impl FacePass for Store<'_> {
        const NET: bool = true;
        #[inline(always)]
        fn face(
            &mut self,
            f: usize,
            _: &PhaseFields,
            _: (usize, usize),
            _: (f64, f64),
            _: (f64, f64, f64),
            terms: f64,
            net: Option<f64>,
        ) {
            self.kept_b[f] = self.b[f] - terms;
            self.kept_ap[f] = self.ap[f] + net.unwrap_or(0.0);
        }
    }

    /// [`refresh`]'s pass over one phase's faces (the face-by-face reference
    /// form of [`refresh_by_faces`]).
    struct Refresh<'a> {
        b: &'a mut [f64],
        ap: &'a mut [f64],
        pcoef: &'a mut [f64],
        drag: Option<&'a mut [f64]>,
        kept_b: &'a [f64],
        kept_ap: &'a [f64],
    }

    impl<'a> Refresh<'a> {
        fn of(sys: &'a mut FaceSystem, lag: &'a LaggedFaces, kp: usize) -> Self {
            let drag = if kp > 0 {
                Some(sys.drag[kp - 1].as_mut_slice())
            } else {
                None
            };
            Self {
                b: &mut sys.b[kp],
                ap: &mut sys.ap[kp],
                pcoef: &mut sys.pcoef[kp],
                drag,
                kept_b: &lag.b[kp],
                kept_ap: &lag.ap[kp],
            }
        }
    }

    impl FacePass for Refresh<'_> {
        const NET: bool = false;
        #[inline(always)]
        fn face(
            &mut self,
            f: usize,
            ph: &PhaseFields,
            cells: (usize, usize),
            (a_old, a_now): (f64, f64),
            (v, v_per_d, inv_dt): (f64, f64, f64),
            terms: f64,
            net: Option<f64>,
        ) {
            self.b[f] = self.kept_b[f] + terms;
            let accumulation = if net.is_some() {
                ph.rho * (a_now - a_old) * v * inv_dt
            } else {
                0.0
            };
            self.ap[f] = self.kept_ap[f] + accumulation;
            self.pcoef[f] = a_now * v_per_d;
            if let (Some(sd), Some(drag)) = (&ph.solid, self.drag.as_deref_mut()) {
                drag[f] = sd.face_drag(cells, v);
            }
        }
    }

    /// The x-faces the assembly solves (interior ones of the live rows).
    fn x_faces<P: FacePass>(inp: &MomentumInputs, state: &FlowState, kp: usize, pass: &mut P) {
        let m = inp.mesh;
        let (nx, nz) = (m.nx, m.nz);
        let ph = PhaseFields::new(inp, state, kp, FaceFamily::X);
        let inv_dt = 1.0 / inp.dt;
        let rows = if kp > 0 { inp.solids_rows.min(nz) } else { nz };
        for k in 0..rows {
            let (below, above) = (k * nx, (k + 1) * nx);
            for i in 1..nx {
                let f = m.xface(i, k);
                let (lo, hi) = (m.cell(i - 1, k), m.cell(i, k));
                let v_per_d = m.volume_per_dist_u[f];
                let terms = match &ph.solid {
                    Some(sd) => sd.pressure_force((lo, hi), v_per_d),
                    None => 0.0,
                };
                let net = if P::NET {
                    0.5 * (ph.fx[f + 1] - ph.fx[f - 1])
                        + 0.5
                            * (ph.fz[above + i - 1] + ph.fz[above + i]
                                - ph.fz[below + i - 1]
                                - ph.fz[below + i])
                } else {
                    0.0
                };
                let fractions = ph.face_fractions(lo, hi);
                let geometry = (m.volume_u[f], v_per_d, inv_dt);
                pass.face(f, &ph, (lo, hi), fractions, geometry, terms, Some(net));
            }
        }
    }

    /// The z-faces the assembly solves (interior ones up to the live rows, and
    /// the outlet's, which has no P_s gradient and no accumulation correction:
    /// its control volume has no top).
    fn z_faces<P: FacePass>(inp: &MomentumInputs, state: &FlowState, kp: usize, pass: &mut P) {
        let m = inp.mesh;
        let (nx, nz) = (m.nx, m.nz);
        let ph = PhaseFields::new(inp, state, kp, FaceFamily::Z);
        let inv_dt = 1.0 / inp.dt;
        let g = inp.cfg.gravity;
        let top = if m.has_outlet() { nz } else { nz - 1 };
        let top = if kp > 0 {
            top.min(inp.solids_rows)
        } else {
            top
        };
        for k in 1..=top {
            let is_outlet = k == nz;
            let (lo_row, hi_row) = ((k - 1) * (nx + 1), k * (nx + 1));
            for i in 0..nx {
                let f = m.zface(i, k);
                let lo = m.cell(i, k - 1);
                let hi = if is_outlet { lo } else { m.cell(i, k) };
                let (v, v_per_d) = (m.volume_w[f], m.volume_per_dist_w[f]);
                let fractions = ph.face_fractions(lo, hi);
                let mut terms = -ph.rho * fractions.1 * g * v;
                let mut net = None;
                if !is_outlet {
                    if let Some(sd) = &ph.solid {
                        terms += sd.pressure_force((lo, hi), v_per_d);
                    }
                    net = Some(if P::NET {
                        0.5 * (ph.fx[lo_row + i + 1] + ph.fx[hi_row + i + 1]
                            - ph.fx[lo_row + i]
                            - ph.fx[hi_row + i])
                            + 0.5 * (ph.fz[f + nx] - ph.fz[f - nx])
                    } else {
                        0.0
                    });
                }
                pass.face(
                    f,
                    &ph,
                    (lo, hi),
                    fractions,
                    (v, v_per_d, inv_dt),
                    terms,
                    net,
                );
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::face_by_face::{refresh_by_faces, store_by_faces};
    use super::*;
    use crate::random::SplitMix64;
    use crate::two_fluid::closures::Closures;
    use crate::two_fluid::config::TwoFluidConfig;
    use crate::two_fluid::mesh::Mesh;
    use crate::two_fluid::momentum::{assemble_x, assemble_z};
    use crate::two_fluid::test_fixtures::{random_face_fields, random_step};
    use crate::{Boundaries, Geometry, Grid};

    /// The row-by-row store and refresh give every coefficient of the
    /// face-by-face forms bit for bit: a column with an outlet (its faces have no P_s
    /// gradient and no accumulation correction), the solids live in the
    /// lower rows only, and the iterate moved from the assembled state.
    #[test]
    fn the_row_passes_are_the_face_passes_to_the_bit() {
        let (nx, nz) = (7, 9);
        let grid =
            Grid::uniform(Geometry::Planar, nx, nz, 0.07, 0.09, Boundaries::column()).unwrap();
        let mesh = Mesh::new(&grid);
        let cfg = TwoFluidConfig::bubbling_bed();
        let mut rng = SplitMix64::new(31);
        for solids_rows in [4, nz] {
            let (old, state) = random_step(&mesh, &mut rng);
            let mut closures = Closures::new(&mesh, 1);
            closures.evaluate(&mesh, &cfg, &old, solids_rows);
            let flux = random_face_fields;
            let (mass_x, mass_z) = (
                flux(mesh.n_xfaces(), &mut rng),
                flux(mesh.n_zfaces(), &mut rng),
            );
            let (force_x, force_z) = (
                vec![vec![0.0; mesh.n_xfaces()]; 2],
                vec![vec![0.0; mesh.n_zfaces()]; 2],
            );
            let mut inp = MomentumInputs {
                mesh: &mesh,
                cfg: &cfg,
                closures: &closures,
                old: &old,
                mass_x: &mass_x,
                mass_z: &mass_z,
                force_x: &force_x,
                force_z: &force_z,
                dt: 1e-3,
                solids_rows,
                bdf2: None,
            };
            let mut sys_x = FaceSystem::new(mesh.n_xfaces(), 2);
            let mut sys_z = FaceSystem::new(mesh.n_zfaces(), 2);
            assemble_x(&inp, &old, &mut sys_x);
            assemble_z(&inp, &old, &mut sys_z);
            let bits = |v: &[Vec<f64>]| -> Vec<Vec<u64>> {
                v.iter()
                    .map(|p| p.iter().map(|x| x.to_bits()).collect())
                    .collect()
            };
            let (mut lag_x, mut lag_z) = (LaggedFaces::default(), LaggedFaces::default());
            store(&inp, &old, (&sys_x, &sys_z), (&mut lag_x, &mut lag_z));
            let (mut face_x, mut face_z) = (LaggedFaces::default(), LaggedFaces::default());
            store_by_faces(&inp, &old, (&sys_x, &sys_z), (&mut face_x, &mut face_z));
            for (row, face) in [(&lag_x, &face_x), (&lag_z, &face_z)] {
                assert_eq!(bits(&row.b), bits(&face.b), "stored b");
                assert_eq!(bits(&row.ap), bits(&face.ap), "stored a_P");
            }
            // The later iteration: the closures of the moved iterate.
            let mut moved = Closures::new(&mesh, 1);
            moved.evaluate(&mesh, &cfg, &state, solids_rows);
            inp.closures = &moved;
            let (mut row_x, mut row_z) = (sys_x.clone(), sys_z.clone());
            let assembled = sys_z.clone();
            refresh(&inp, &state, (&mut row_x, &mut row_z), (&lag_x, &lag_z));
            refresh_by_faces(&inp, &state, (&mut sys_x, &mut sys_z), (&lag_x, &lag_z));
            for (row, face) in [(&row_x, &sys_x), (&row_z, &sys_z)] {
                assert_eq!(bits(&row.b), bits(&face.b));
                assert_eq!(bits(&row.ap), bits(&face.ap));
                assert_eq!(bits(&row.pcoef), bits(&face.pcoef));
                assert_eq!(bits(&row.drag), bits(&face.drag));
            }
            // The refresh changed the equations (the iterate moved).
            assert_ne!(bits(&row_z.b), bits(&assembled.b));
            assert_ne!(bits(&row_z.ap), bits(&assembled.ap));
            assert_ne!(bits(&row_z.drag), bits(&assembled.drag));
        }
    }
}
