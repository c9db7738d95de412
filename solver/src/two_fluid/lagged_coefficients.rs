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
        x_faces(inp, state, kp, &mut Store::of(sys_x, lag_x, kp));
        z_faces(inp, state, kp, &mut Store::of(sys_z, lag_z, kp));
    }
}

/// The face equations of a later outer iteration from the stored ones and
/// the current iterate (`state`, `inp.closures`), instead of an assembly.
pub fn refresh(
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

/// [`store`]'s pass over one phase's faces.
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

/// [`refresh`]'s pass over one phase's faces.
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
