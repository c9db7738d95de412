//! Momentum predictor of every phase on the staggered faces
//! (cfd-algorithm.md step 2), with the drag eliminated face by face
//! ([`super::partial_elimination`]).
//!
//! Per phase k and face f (control volume V, centre distance d), in the
//! non-conservative form (conservative convection minus u times continuity,
//! upwind, physics.md 1.1; a limited scheme adds its difference to upwind
//! to b by deferred correction, [`super::momentum_convection`]):
//!
//! ```text
//!   a_P u_P = sum_nb a_nb u_nb + b - a_f V (p_+ - p_-)/d + sum K_gs V (u_other - u_P)
//!   a_P = rho a_f^n V/dt + sum_nb a_nb (+ 2 mu V / r^2 for u_r in r-z)
//!   b   = rho a_f^n V/dt u^n + rho a_f g V + F_ext V - V (P_s+ - P_s-)/d   (F_ext: every phase)
//!         + V (q_+ - q_-)/d,   q = (lambda_s - 2/3 mu_s) div U_s   (solids)
//! ```
//!
//! (implicit Euler; with `time_step.momentum_scheme = Bdf2` the transient
//! pair rho a_f^n V/dt and its u^n source take the BDF2 weights, see
//! `transient`).
//!
//! Viscous fluxes use the phase's effective viscosity (a_g mu_g for the gas,
//! mu_s + frictional for solids): the Laplacian part div(mu grad u) is
//! implicit; the bulk and -2/3 div parts are explicit (lagged), and so is
//! the transpose part div(mu grad u^T) ([`super::viscous_transpose`]) when
//! `full_viscous_stress` is on (off by default: see its documentation). No-slip walls use a ghost value at half a cell; a north wall
//! may move tangentially (lid). The inlet face carries the gas inflow (no
//! slip for the gas along it) and is impermeable for solids, which slip
//! along it (physics.md 1.4); the outlet face is solved on half a cell against
//! the fixed outlet pressure with zero-gradient velocity.

use super::closures::{Closures, ALPHA_FLOOR};
use super::config::TwoFluidConfig;
use super::mesh::{FaceFamily, Mesh};
use super::momentum_convection::{self, CvFluxes};
use super::partial_elimination::{solve_coupled, MAX_PHASES};
use super::state::FlowState;
use super::viscous_transpose;
use crate::boundary::{BoundaryKind, Side};
use crate::operators::Limiter;

/// The assembled momentum equations of all phases on one family of faces.
#[derive(Debug, Clone)]
pub struct FaceSystem {
    /// Diagonal without drag, per phase and face [kg/s].
    pub ap: Vec<Vec<f64>>,
    /// Neighbour coefficients (west, east, south, north) [kg/s].
    pub aw: Vec<Vec<f64>>,
    pub ae: Vec<Vec<f64>>,
    pub a_s: Vec<Vec<f64>>,
    pub an: Vec<Vec<f64>>,
    /// Source [N].
    pub b: Vec<Vec<f64>>,
    /// Pressure-gradient coefficient a_f V / d [m^2], per phase and face.
    pub pcoef: Vec<Vec<f64>>,
    /// Drag coupling K_gs V [kg/s], per solid and face.
    pub drag: Vec<Vec<f64>>,
    /// Whether the face velocity is solved (false: prescribed by a boundary).
    pub active: Vec<bool>,
    /// Velocity correction per unit pressure-correction difference, d_k [m/(s Pa)].
    pub dhat: Vec<Vec<f64>>,
    /// The faces, counted from the first in index order (whole rows of
    /// faces from the bottom), on which the solids' equations are solved;
    /// on the faces after them (the solids-free freeboard,
    /// [`super::solids_region`]) the solids' rows are identities that keep
    /// the velocity, with no drag and no pressure coefficient, so the sweeps
    /// and `dhat` solve the gas alone there. Set by the assembly.
    pub solid_faces: usize,
    /// Scratch of the assembly: one row's control-volume viscosities [Pa s].
    mu_pairs: Vec<f64>,
}

impl FaceSystem {
    pub fn new(n_faces: usize, n_phases: usize) -> Self {
        let per = || vec![vec![0.0; n_faces]; n_phases];
        Self {
            ap: per(),
            aw: per(),
            ae: per(),
            a_s: per(),
            an: per(),
            b: per(),
            pcoef: per(),
            drag: vec![vec![0.0; n_faces]; n_phases - 1],
            active: vec![false; n_faces],
            dhat: per(),
            solid_faces: n_faces,
            mu_pairs: Vec::new(),
        }
    }

    /// Computes `dhat` from the diagonals, drag and pressure coefficients, in
    /// the SIMPLEC form: the neighbours' corrections are taken equal to the
    /// face's own, so the diagonal is a_P - sum a_nb (transient, drag, wall
    /// and hoop terms), which needs no pressure under-relaxation.
    pub fn update_dhat(&mut self) {
        // Compiled for AVX2 where the CPU has it (the same bits: crate::simd).
        update_dhat_dispatched(self)
    }

    /// How many whole rows of `row_len` faces, of at most `rows`, lie within
    /// [`Self::solid_faces`] (the rows the sweeps solve for every phase).
    pub(super) fn solid_rows(&self, row_len: usize, rows: usize) -> usize {
        (self.solid_faces / row_len).min(rows)
    }

    /// [`Self::update_dhat`] in two passes, each with few arrays live (so
    /// that they stay in registers and the loops vectorise): first, phase
    /// by phase, the SIMPLEC diagonal a_P - sum a_nb (floored at 1e-12 a_P)
    /// into `dhat` itself, on the faces where the phase is solved; then, face
    /// by face, the coupled solve of those diagonals with the pressure
    /// coefficients, in place (0 on the inactive faces and, past
    /// [`Self::solid_faces`], for the solids). The operations of each face
    /// are those of a face-by-face solve.
    #[inline(always)]
    fn update_dhat_phases(&mut self, n_p: usize) {
        let n_faces = self.active.len();
        let mut dhat = std::mem::take(&mut self.dhat);
        assert_sweep_shapes(self, &dhat, n_faces);
        let solid_faces = self.solid_faces.min(n_faces);
        for (k, d) in dhat.iter_mut().enumerate().take(n_p) {
            let end = if k == 0 { n_faces } else { solid_faces };
            let (ap, aw, ae) = (&self.ap[k][..end], &self.aw[k][..end], &self.ae[k][..end]);
            let (a_s, an, d) = (&self.a_s[k][..end], &self.an[k][..end], &mut d[..end]);
            for f in 0..end {
                let nb = aw[f] + ae[f] + a_s[f] + an[f];
                d[f] = (ap[f] - nb).max(1e-12 * ap[f]);
            }
        }
        if n_p == 2 {
            // Gas + one solid (the scenes' case) over plain slices, which
            // the compiler vectorises: each face as `dhat_at` solves it.
            let (d_g, d_s) = dhat.split_at_mut(1);
            let (d_g, d_s) = (&mut d_g[0][..n_faces], &mut d_s[0][..n_faces]);
            let (pc_g, pc_s) = (&self.pcoef[0][..n_faces], &self.pcoef[1][..n_faces]);
            let (drag, active) = (&self.drag[0][..n_faces], &self.active[..n_faces]);
            for f in 0..solid_faces {
                let mut out = [0.0; 2];
                solve_coupled(&[d_g[f], d_s[f]], &[drag[f]], &[pc_g[f], pc_s[f]], &mut out);
                d_g[f] = if active[f] { out[0] } else { 0.0 };
                d_s[f] = if active[f] { out[1] } else { 0.0 };
            }
            for f in solid_faces..n_faces {
                let mut out = [0.0; 1];
                solve_coupled(&[d_g[f]], &[], &[pc_g[f]], &mut out);
                d_g[f] = if active[f] { out[0] } else { 0.0 };
                d_s[f] = 0.0;
            }
        } else {
            let c = SweepRows::new(self, n_p);
            let mut d = velocity_rows(&mut dhat);
            // SAFETY: the shapes were asserted above.
            unsafe {
                for f in 0..solid_faces {
                    dhat_at(&self.active, &c, &mut d, f, n_p, n_p);
                }
                for f in solid_faces..n_faces {
                    dhat_at(&self.active, &c, &mut d, f, 1, n_p);
                }
            }
        }
        self.dhat = dhat;
    }
}

/// [`FaceSystem::update_dhat`]'s body, for [`crate::simd::avx2_variant`].
#[inline(always)]
fn update_dhat_body(sys: &mut FaceSystem) {
    with_phase_count!(sys.ap.len(), |n_p| sys.update_dhat_phases(n_p))
}

crate::simd::avx2_variant!(fn update_dhat_dispatched = update_dhat_body(sys: &mut FaceSystem));

/// `dhat` at face `f` ([`FaceSystem::update_dhat`]) solving its first `n`
/// of `n_p` phases (all of them, or the gas alone where the solids' rows
/// are identities: their d_k is then 0) with the diagonals the first pass
/// left in `d`, in place; always inlined, so that each call compiles for
/// its constant `n`. Without a branch on `active`: an inactive face is
/// solved too (whatever its coefficients give) and gets 0.
///
/// SAFETY: `f` is below the length of `active` and of every array of `c`
/// and `d`, which have `n_p >= n` phases (`assert_sweep_shapes`).
#[inline(always)]
unsafe fn dhat_at(
    active: &[bool],
    c: &SweepRows,
    d: &mut [&mut [f64]; MAX_PHASES],
    f: usize,
    n: usize,
    n_p: usize,
) {
    let mut a = [0.0; MAX_PHASES];
    let mut r = [0.0; MAX_PHASES];
    let mut b = [0.0; MAX_PHASES];
    let mut out = [0.0; MAX_PHASES];
    for k in 0..n {
        a[k] = *d.get_unchecked(k).get_unchecked(f);
        r[k] = row_at(&c.pcoef, k, f);
    }
    for s in 0..n - 1 {
        b[s] = row_at(&c.drag, s, f);
    }
    solve_coupled(&a[..n], &b[..n - 1], &r[..n], &mut out[..n]);
    let on = *active.get_unchecked(f);
    for (k, dk) in d.iter_mut().enumerate().take(n_p) {
        *dk.get_unchecked_mut(f) = if on && k < n { out[k] } else { 0.0 };
    }
}

/// One assembled face equation of one phase (the coefficients of
/// [`FaceSystem`] but the drag).
struct Row {
    ap: f64,
    /// The neighbour coefficients [a_e, a_w, a_n, a_s].
    nb: [f64; 4],
    b: f64,
    pcoef: f64,
}

/// Phase `kp`'s rows of a [`FaceSystem`], borrowed for the assembly (one
/// bounds check per access instead of two).
struct PhaseRows<'a> {
    ap: &'a mut [f64],
    ae: &'a mut [f64],
    aw: &'a mut [f64],
    an: &'a mut [f64],
    a_s: &'a mut [f64],
    b: &'a mut [f64],
    pcoef: &'a mut [f64],
    /// K_gs V of this solid (None for the gas) [kg/s].
    drag: Option<&'a mut [f64]>,
}

impl FaceSystem {
    fn phase_rows(&mut self, kp: usize) -> PhaseRows<'_> {
        PhaseRows {
            ap: &mut self.ap[kp],
            ae: &mut self.ae[kp],
            aw: &mut self.aw[kp],
            an: &mut self.an[kp],
            a_s: &mut self.a_s[kp],
            b: &mut self.b[kp],
            pcoef: &mut self.pcoef[kp],
            drag: if kp > 0 {
                Some(&mut self.drag[kp - 1])
            } else {
                None
            },
        }
    }
}

impl PhaseRows<'_> {
    /// Stores the equation at face `f`.
    #[inline(always)]
    fn set(&mut self, f: usize, r: Row) {
        let [ae, aw, an, a_s] = r.nb;
        self.ap[f] = r.ap;
        self.ae[f] = ae;
        self.aw[f] = aw;
        self.an[f] = an;
        self.a_s[f] = a_s;
        self.b[f] = r.b;
        self.pcoef[f] = r.pcoef;
    }

    /// The equation u = u_now of a solid phase on a face of the solids-free
    /// freeboard ([`super::solids_region`]): no neighbours, no pressure, no
    /// drag, so the sweeps keep the velocity and the gas there is solved on
    /// its own.
    #[inline(always)]
    fn keep_velocity(&mut self, f: usize, u_now: f64) {
        self.set(
            f,
            Row {
                ap: 1.0,
                nb: [0.0; 4],
                b: u_now,
                pcoef: 0.0,
            },
        );
        if let Some(drag) = self.drag.as_deref_mut() {
            drag[f] = 0.0;
        }
    }
}

/// What the face equations of one phase read of it, as slices (also the
/// refresh of [`super::lagged_coefficients`]).
pub(super) struct PhaseFields<'a> {
    /// Density [kg/m^3].
    pub(super) rho: f64,
    /// Floor of the face volume fraction (ALPHA_FLOOR for solids, 0 gas) [-].
    pub(super) floor: f64,
    /// Effective viscosity per cell [Pa s].
    mu: &'a [f64],
    /// Mass fluxes on x- and z-faces [kg/s].
    pub(super) fx: &'a [f64],
    pub(super) fz: &'a [f64],
    /// Volume fraction per cell at the start of the step and now [-].
    pub(super) alpha_old: &'a [f64],
    pub(super) alpha_now: &'a [f64],
    /// The face velocity of this family at the start of the step and now [m/s].
    vel_old: &'a [f64],
    vel: &'a [f64],
    /// External force density on this family's faces [N/m^3].
    force: &'a [f64],
    /// The solid's stresses (None for the gas).
    pub(super) solid: Option<SolidStress<'a>>,
}

/// A solid phase's cell closures that enter its face equations.
pub(super) struct SolidStress<'a> {
    /// Solids pressure P_s [Pa].
    pub(super) pressure: &'a [f64],
    /// Drag coefficient beta per volume [kg/(m^3 s)].
    pub(super) drag: &'a [f64],
    /// Bulk and kinetic shear viscosity [Pa s] and div U_s [1/s].
    bulk: &'a [f64],
    kinetic: &'a [f64],
    divergence: &'a [f64],
}

impl SolidStress<'_> {
    /// The solids-pressure force -V (P_s,hi - P_s,lo) / d on the face
    /// between cells `lo` and `hi` of volume over centre distance `v_per_d` [N].
    #[inline(always)]
    pub(super) fn pressure_force(&self, (lo, hi): (usize, usize), v_per_d: f64) -> f64 {
        -v_per_d * (self.pressure[hi] - self.pressure[lo])
    }

    /// The drag coupling K_gs,f V of the face between cells `lo` and `hi`
    /// of volume `v`: the two cells' mean [kg/s].
    #[inline(always)]
    pub(super) fn face_drag(&self, (lo, hi): (usize, usize), v: f64) -> f64 {
        0.5 * (self.drag[lo] + self.drag[hi]).max(0.0) * v
    }

    /// Explicit normal-stress potential q = (lambda - 2/3 mu) div U at cell
    /// c [Pa].
    #[inline(always)]
    fn normal_stress(&self, c: usize) -> f64 {
        (self.bulk[c] - 2.0 / 3.0 * self.kinetic[c]) * self.divergence[c]
    }
}

impl<'a> PhaseFields<'a> {
    pub(super) fn new(
        inp: &'a MomentumInputs,
        state: &'a FlowState,
        kp: usize,
        family: FaceFamily,
    ) -> Self {
        let cl = inp.closures;
        let (vel_old, vel, force) = match family {
            FaceFamily::X => (&inp.old.u[kp], &state.u[kp], &inp.force_x[kp]),
            FaceFamily::Z => (&inp.old.w[kp], &state.w[kp], &inp.force_z[kp]),
        };
        Self {
            rho: density(inp.cfg, kp),
            floor: if kp == 0 { 0.0 } else { ALPHA_FLOOR },
            mu: &cl.viscosity[kp],
            fx: &inp.mass_x[kp],
            fz: &inp.mass_z[kp],
            alpha_old: &inp.old.alpha[kp],
            alpha_now: &state.alpha[kp],
            vel_old,
            vel,
            force,
            solid: (kp > 0).then(|| {
                let s = kp - 1;
                SolidStress {
                    pressure: &cl.solids_pressure[s],
                    drag: &cl.drag[s],
                    bulk: &cl.bulk_viscosity[s],
                    kinetic: &cl.kinetic_viscosity[s],
                    divergence: &cl.strain[s].divergence,
                }
            }),
        }
    }

    /// The face volume fractions between cells lo and hi at the start of the
    /// step and now, floored [-].
    #[inline(always)]
    pub(super) fn face_fractions(&self, lo: usize, hi: usize) -> (f64, f64) {
        (
            (0.5 * (self.alpha_old[lo] + self.alpha_old[hi])).max(self.floor),
            (0.5 * (self.alpha_now[lo] + self.alpha_now[hi])).max(self.floor),
        )
    }
}

/// Inputs of the momentum assembly besides the state.
pub struct MomentumInputs<'a> {
    pub mesh: &'a Mesh,
    pub cfg: &'a TwoFluidConfig,
    pub closures: &'a Closures,
    /// State at the start of the step.
    pub old: &'a FlowState,
    /// Mass fluxes per phase [kg/s] on x- and z-faces (current iterate).
    pub mass_x: &'a [Vec<f64>],
    pub mass_z: &'a [Vec<f64>],
    /// External force density per phase (gas first) on x- and z-faces [N/m^3].
    pub force_x: &'a [Vec<f64>],
    pub force_z: &'a [Vec<f64>],
    pub dt: f64,
    /// Cell rows (from the bottom) in which the solid phases are solved; on
    /// faces above them the solids keep their velocity
    /// ([`super::solids_region`]).
    pub solids_rows: usize,
    /// Step n - 1 for the BDF2 transient (None: implicit Euler).
    pub bdf2: Option<Bdf2History<'a>>,
}

/// What a BDF2 step needs of step n - 1.
#[derive(Clone, Copy)]
pub struct Bdf2History<'a> {
    /// The x- and z-face velocities at its start, u^(n-1), per phase [m/s].
    pub u: &'a [Vec<f64>],
    pub w: &'a [Vec<f64>],
    /// The step ratio omega = dt_n / dt_(n-1) [-].
    pub omega: f64,
}

pub(super) fn density(cfg: &TwoFluidConfig, k: usize) -> f64 {
    if k == 0 {
        cfg.gas.density
    } else {
        cfg.solids[k - 1].density
    }
}

/// The control volume of a face equation: face `f` between cells `lo` and
/// `hi` (lower and higher index along the face normal), its volume `v`
/// [m^3] over the centre distance d [m], `v_per_d` [m^2]
/// ([`Mesh::volume_per_dist_u`] / `_w`).
#[derive(Clone, Copy)]
struct FaceCv {
    f: usize,
    lo: usize,
    hi: usize,
    v: f64,
    v_per_d: f64,
}

/// Completes and stores the phase's equation on face `cv`: for a solid,
/// minus the solids-pressure gradient and plus the gradient of the normal
/// viscous stress across the face (physics.md 1.1; left out when not
/// `gradients`, e.g. on the outlet face) and its drag coefficient beta V;
/// the external force per volume times V; and the pressure coefficient
/// a_k V / d of the velocity correction.
#[inline(always)]
fn close_row(
    rows: &mut PhaseRows,
    ph: &PhaseFields,
    cv: FaceCv,
    gradients: bool,
    a_now: f64,
    mut row: Row,
) {
    let FaceCv {
        f,
        lo,
        hi,
        v,
        v_per_d,
    } = cv;
    if let Some(sd) = &ph.solid {
        if gradients {
            row.b += sd.pressure_force((lo, hi), v_per_d);
            row.b += v_per_d * (sd.normal_stress(hi) - sd.normal_stress(lo));
        }
        if let Some(drag) = rows.drag.as_deref_mut() {
            drag[f] = sd.face_drag((lo, hi), v);
        }
    }
    row.b += v * ph.force[f];
    row.pcoef = a_now * v_per_d;
    rows.set(f, row);
}

/// Adds to `b` the sources lagged from the current iterate on the interior
/// face (i, k) of `family`: the transpose part of the viscous stress (with
/// `full_viscous_stress`, viscous_transpose.rs) and the deferred correction
/// of limited momentum convection (momentum_convection.rs), whose control
/// volume passes the mass fluxes `f4` [N].
#[inline(always)]
fn lagged_sources(
    inp: &MomentumInputs,
    state: &FlowState,
    kp: usize,
    family: FaceFamily,
    (i, k): (usize, usize),
    f4: CvFluxes,
    b: &mut f64,
) {
    let m = inp.mesh;
    let (u, w) = (&state.u[kp], &state.w[kp]);
    if inp.cfg.full_viscous_stress {
        let mu = &inp.closures.viscosity[kp];
        *b += match family {
            FaceFamily::X => viscous_transpose::x_face_source(m, mu, u, w, i, k),
            FaceFamily::Z => viscous_transpose::z_face_source(m, mu, u, w, i, k),
        };
    }
    let lim = inp.cfg.momentum_convection;
    if lim != Limiter::Upwind {
        let vel = if family == FaceFamily::X { u } else { w };
        *b += momentum_convection::face_source(lim, m, family, vel, (i, k), f4);
    }
}

/// The transient coefficient and source: implicit Euler (a0, a0 u^n), or
/// BDF2 with step ratio omega, ((1 + 2 omega) / (1 + omega) a0,
/// a0 ((1 + omega) u^n - omega^2 / (1 + omega) u^(n-1))).
#[inline(always)]
fn transient(
    inp: &MomentumInputs,
    kp: usize,
    family: FaceFamily,
    f: usize,
    a0: f64,
    u_n: f64,
) -> (f64, f64) {
    match inp.bdf2 {
        None => (a0, a0 * u_n),
        Some(h) => {
            let om = h.omega;
            let u_nm1 = if family == FaceFamily::X {
                h.u[kp][f]
            } else {
                h.w[kp][f]
            };
            let c0 = (1.0 + 2.0 * om) / (1.0 + om);
            let c2 = om * om / (1.0 + om);
            (c0 * a0, a0 * ((1.0 + om) * u_n - c2 * u_nm1))
        }
    }
}

/// Assembles the x-face (u) equations of every phase, row of faces by row
/// (the fields read through row slices).
pub fn assemble_x(inp: &MomentumInputs, state: &FlowState, sys: &mut FaceSystem) {
    // Compiled for AVX2 where the CPU has it (the same bits: crate::simd).
    assemble_x_dispatched(inp, state, sys)
}

crate::simd::avx2_variant!(fn assemble_x_dispatched = assemble_x_inline(
    inp: &MomentumInputs,
    state: &FlowState,
    sys: &mut FaceSystem,
));

#[inline(always)]
fn assemble_x_inline(inp: &MomentumInputs, state: &FlowState, sys: &mut FaceSystem) {
    assemble_x_rows(inp, state, sys, true);
}

/// [`assemble_x`], with `by_rows` the interior rows (0 < k < nz - 1) of
/// the implicit Euler step without lagged sources by
/// [`x_interior_row`] (loops over row slices that the AVX2 copy
/// vectorises), and without it every face by the general code (the same
/// bits: the test `the_interior_rows_are_the_general_assembly_to_the_bit`).
#[inline(always)]
fn assemble_x_rows(inp: &MomentumInputs, state: &FlowState, sys: &mut FaceSystem, by_rows: bool) {
    let m = inp.mesh;
    let (nx, nz) = (m.nx, m.nz);
    let south = m.side(Side::South);
    let north = m.side(Side::North);
    for k in 0..nz {
        for i in 0..=nx {
            sys.active[m.xface(i, k)] = i > 0 && i < nx;
        }
    }
    // The rows k < solids_rows are solved for the solids (below).
    sys.solid_faces = inp.solids_rows.min(nz) * (nx + 1);
    let lagged = inp.cfg.full_viscous_stress || inp.cfg.momentum_convection != Limiter::Upwind;
    // The interior rows by row slices: implicit Euler, no lagged sources.
    let fast_rows = !lagged && inp.bdf2.is_none();
    let inv_dt = 1.0 / inp.dt;
    for kp in 0..state.n_phases() {
        let ph = PhaseFields::new(inp, state, kp, FaceFamily::X);
        let mut rows = sys.phase_rows(kp);
        let (mu, fx, fz) = (ph.mu, ph.fx, ph.fz);
        // No slip on a wall, and for the gas at the inlet (its inflow is
        // normal); the solids slip along the distributor (physics.md 1.4:
        // impermeable, slip).
        let no_slip_south =
            south == BoundaryKind::Wall || (south == BoundaryKind::Inlet && kp == 0);
        for k in 0..nz {
            if kp > 0 && k >= inp.solids_rows {
                for i in 1..nx {
                    let f = m.xface(i, k);
                    rows.keep_velocity(f, ph.vel[f]);
                }
                continue;
            }
            // This row's cells and the rows below and above (this row's
            // again where there is none: not read then), and the z-faces
            // below and above it.
            let mu_here = &mu[k * nx..(k + 1) * nx];
            let mu_below = if k > 0 {
                &mu[(k - 1) * nx..k * nx]
            } else {
                mu_here
            };
            let mu_above = if k + 1 < nz {
                &mu[(k + 1) * nx..(k + 2) * nx]
            } else {
                mu_here
            };
            let fz_below = &fz[k * nx..(k + 1) * nx];
            let fz_above = &fz[(k + 1) * nx..(k + 2) * nx];
            let fx_row = &fx[k * (nx + 1)..(k + 1) * (nx + 1)];
            if by_rows && fast_rows && k > 0 && k + 1 < nz {
                let row = XRow {
                    k,
                    mu: (mu_below, mu_here, mu_above),
                    fx: fx_row,
                    fz: (fz_below, fz_above),
                    inv_dt,
                };
                match (m.axisymmetric, ph.solid.is_some()) {
                    (false, false) => x_interior_row::<false, false>(m, &ph, &mut rows, &row),
                    (false, true) => x_interior_row::<false, true>(m, &ph, &mut rows, &row),
                    (true, false) => x_interior_row::<true, false>(m, &ph, &mut rows, &row),
                    (true, true) => x_interior_row::<true, true>(m, &ph, &mut rows, &row),
                }
                continue;
            }
            for i in 1..nx {
                let f = m.xface(i, k);
                let (cw, ce) = (m.cell(i - 1, k), m.cell(i, k));
                let v = m.volume_u[f];
                let face = FaceCv {
                    f,
                    lo: cw,
                    hi: ce,
                    v,
                    v_per_d: m.volume_per_dist_u[f],
                };
                let a_ns = 0.5 * (m.area_z[i - 1] + m.area_z[i]);
                let (a_old, a_now) = ph.face_fractions(cw, ce);
                let fe = 0.5 * (fx_row[i] + fx_row[i + 1]);
                let fw = 0.5 * (fx_row[i - 1] + fx_row[i]);
                let fn_ = 0.5 * (fz_above[i - 1] + fz_above[i]);
                let fs = 0.5 * (fz_below[i - 1] + fz_below[i]);
                let (mu_w, mu_e) = (mu_here[i - 1], mu_here[i]);
                // Through the cell centres (the u-CV's east/west faces).
                let de = mu_e * m.centre_conductance_x[ce];
                let dw = mu_w * m.centre_conductance_x[cw];
                let ae = de + (-fe).max(0.0);
                let aw = dw + fw.max(0.0);
                let a0 = ph.rho * a_old * v * inv_dt;
                let (a0, mut b) = transient(inp, kp, FaceFamily::X, f, a0, ph.vel_old[f]);
                let mut ap = a0 + ae + aw;
                // North neighbour or boundary.
                let (an, ghost_n) = if k + 1 < nz {
                    let mc = 0.25 * (mu_w + mu_e + mu_above[i - 1] + mu_above[i]);
                    (mc * a_ns * m.inv_dist_z[k + 1] + (-fn_).max(0.0), None)
                } else {
                    match north {
                        BoundaryKind::Wall => {
                            let mc = 0.5 * (mu_w + mu_e);
                            (
                                mc * a_ns * m.inv_dist_z[nz] + (-fn_).max(0.0),
                                Some(inp.cfg.lid_velocity),
                            )
                        }
                        _ => (0.0, None),
                    }
                };
                let (a_s, ghost_s) = if k > 0 {
                    let mc = 0.25 * (mu_w + mu_e + mu_below[i - 1] + mu_below[i]);
                    (mc * a_ns * m.inv_dist_z[k] + fs.max(0.0), None)
                } else if no_slip_south {
                    let mc = 0.5 * (mu_w + mu_e);
                    (mc * a_ns * m.inv_dist_z[0] + fs.max(0.0), Some(0.0))
                } else {
                    (0.0, None)
                };
                ap += an + a_s;
                let (mut an_c, mut as_c) = (an, a_s);
                if let Some(g) = ghost_n {
                    b += an * g;
                    an_c = 0.0;
                }
                if let Some(g) = ghost_s {
                    b += a_s * g;
                    as_c = 0.0;
                }
                if m.axisymmetric {
                    // 2 mu V / r^2 of u_r (physics.md 1.1 in r-z).
                    ap += 2.0 * 0.5 * (mu_w + mu_e) * m.hoop_u[f];
                }
                if lagged {
                    let f4 = CvFluxes::new(fe, fw, fn_, fs);
                    lagged_sources(inp, state, kp, FaceFamily::X, (i, k), f4, &mut b);
                }
                let row = Row {
                    ap,
                    nb: [ae, aw, an_c, as_c],
                    b,
                    pcoef: 0.0,
                };
                close_row(&mut rows, &ph, face, true, a_now, row);
            }
        }
    }
}

/// A solid's cell fields on the lower (`lo`) and higher (`hi`) cells of a
/// row's interior faces (the gas: slices of the length, never read).
struct SolidRow<'a> {
    pressure: (&'a [f64], &'a [f64]),
    drag: (&'a [f64], &'a [f64]),
    bulk: (&'a [f64], &'a [f64]),
    kinetic: (&'a [f64], &'a [f64]),
    divergence: (&'a [f64], &'a [f64]),
}

impl<'a> SolidRow<'a> {
    #[inline(always)]
    fn new<const SOLID: bool>(
        ph: &PhaseFields<'a>,
        (lo, hi): (std::ops::Range<usize>, std::ops::Range<usize>),
    ) -> Self {
        let (p, d, b, k, v) = match &ph.solid {
            Some(sd) if SOLID => (sd.pressure, sd.drag, sd.bulk, sd.kinetic, sd.divergence),
            _ => (ph.mu, ph.mu, ph.mu, ph.mu, ph.mu),
        };
        let pair = |a: &'a [f64]| (&a[lo.clone()], &a[hi.clone()]);
        Self {
            pressure: pair(p),
            drag: pair(d),
            bulk: pair(b),
            kinetic: pair(k),
            divergence: pair(v),
        }
    }

    /// Adds the solids-pressure force and the normal viscous stress of face
    /// j to `b` and returns its drag coupling, as
    /// [`SolidStress::pressure_force`], [`SolidStress::normal_stress`] and
    /// [`SolidStress::face_drag`] form them (`vd` = V / d, `v` = V).
    #[inline(always)]
    fn add_to(&self, b: &mut f64, j: usize, vd: f64, v: f64) -> f64 {
        let q = |c: &(&[f64], &[f64]), lo: bool| if lo { c.0[j] } else { c.1[j] };
        let stress = |lo: bool| {
            (q(&self.bulk, lo) - 2.0 / 3.0 * q(&self.kinetic, lo)) * q(&self.divergence, lo)
        };
        *b += -vd * (self.pressure.1[j] - self.pressure.0[j]);
        let (q_hi, q_lo) = (stress(false), stress(true));
        *b += vd * (q_hi - q_lo);
        0.5 * (self.drag.0[j] + self.drag.1[j]).max(0.0) * v
    }
}

/// One phase's coefficient rows of a row's interior faces, to store into.
struct OutRow<'a> {
    ap: &'a mut [f64],
    nb: [&'a mut [f64]; 4],
    b: &'a mut [f64],
    pcoef: &'a mut [f64],
}

impl<'a> OutRow<'a> {
    /// The rows of `faces`, and the solid's drag row (empty for the gas).
    #[inline(always)]
    fn new<'r, const SOLID: bool>(
        rows: &'r mut PhaseRows<'a>,
        faces: std::ops::Range<usize>,
    ) -> (OutRow<'r>, &'r mut [f64]) {
        let drag: &'r mut [f64] = match rows.drag.as_deref_mut() {
            Some(d) if SOLID => &mut d[faces.clone()],
            _ => &mut [],
        };
        let out = OutRow {
            ap: &mut rows.ap[faces.clone()],
            nb: [
                &mut rows.ae[faces.clone()],
                &mut rows.aw[faces.clone()],
                &mut rows.an[faces.clone()],
                &mut rows.a_s[faces.clone()],
            ],
            b: &mut rows.b[faces.clone()],
            pcoef: &mut rows.pcoef[faces],
        };
        (out, drag)
    }

    /// Stores face j's equation (neighbours [a_e, a_w, a_n, a_s]).
    #[inline(always)]
    fn store(&mut self, j: usize, ap: f64, nb: [f64; 4], b: f64, pcoef: f64) {
        self.ap[j] = ap;
        for (o, v) in self.nb.iter_mut().zip(nb) {
            o[j] = v;
        }
        self.b[j] = b;
        self.pcoef[j] = pcoef;
    }
}

/// The first `n` values of `a` and the `n` after its first: the west and
/// east neighbours of a row's interior faces.
#[inline(always)]
fn west_east(a: &[f64], n: usize) -> (&[f64], &[f64]) {
    (&a[..n], &a[1..n + 1])
}

/// What [`x_interior_row`] reads of one row k of x-faces besides the
/// mesh and the phase: the cell viscosities of rows k - 1, k, k + 1, the
/// row's x-face mass fluxes (nx + 1) and the z-face ones below and above
/// it (nx each), and 1 / dt.
struct XRow<'a> {
    k: usize,
    mu: (&'a [f64], &'a [f64], &'a [f64]),
    fx: &'a [f64],
    fz: (&'a [f64], &'a [f64]),
    inv_dt: f64,
}

/// The x-face equations of an interior row (0 < k < nz - 1: neighbours
/// above and below) of one phase, implicit Euler, no lagged sources: each
/// face as the general loop of [`assemble_x_rows`] forms it, operation for
/// operation, but over slices of the row (faces i = 1..nx - 1, index j =
/// i - 1; the cells west and east of face i are j and j + 1 of the row), so
/// that the loop has no branch and no bounds check and vectorises. `AXI`:
/// the r-z hoop term; `SOLID`: the solids' pressure, normal stress and drag.
#[inline(always)]
fn x_interior_row<const AXI: bool, const SOLID: bool>(
    m: &Mesh,
    ph: &PhaseFields,
    rows: &mut PhaseRows,
    row: &XRow,
) {
    let (nx, k) = (m.nx, row.k);
    let n = nx - 1;
    // Faces i = 1..nx of the row, cells of the row, and cell pairs (w, e).
    let faces = k * (nx + 1) + 1..k * (nx + 1) + nx;
    let (c_w, c_e) = (k * nx..k * nx + n, k * nx + 1..k * nx + nx);
    let pair = |a| west_east(a, n);
    let (v, v_per_d) = (
        &m.volume_u[faces.clone()],
        &m.volume_per_dist_u[faces.clone()],
    );
    let hoop = if AXI { &m.hoop_u[faces.clone()] } else { v };
    let (vel_old, force) = (&ph.vel_old[faces.clone()], &ph.force[faces.clone()]);
    let (area_w, area_e) = pair(&m.area_z[..nx]);
    let (ao_w, ao_e) = (&ph.alpha_old[c_w.clone()], &ph.alpha_old[c_e.clone()]);
    let (an_w, an_e) = (&ph.alpha_now[c_w.clone()], &ph.alpha_now[c_e.clone()]);
    let (cc_w, cc_e) = (
        &m.centre_conductance_x[c_w.clone()],
        &m.centre_conductance_x[c_e.clone()],
    );
    let (mu_below, mu_here, mu_above) = row.mu;
    let (mu_w, mu_e) = pair(mu_here);
    let (mua_w, mua_e) = pair(mu_above);
    let (mub_w, mub_e) = pair(mu_below);
    let (fx_w, fx_c, fx_e) = (&row.fx[..n], &row.fx[1..n + 1], &row.fx[2..n + 2]);
    let (fzb_w, fzb_e) = pair(row.fz.0);
    let (fza_w, fza_e) = pair(row.fz.1);
    let (idz_s, idz_n) = (m.inv_dist_z[k], m.inv_dist_z[k + 1]);
    let (rho, floor, inv_dt) = (ph.rho, ph.floor, row.inv_dt);
    let solid = SolidRow::new::<SOLID>(ph, (c_w.clone(), c_e.clone()));
    let (mut out, drag_out) = OutRow::new::<SOLID>(rows, faces);
    for j in 0..n {
        let v = v[j];
        let a_ns = 0.5 * (area_w[j] + area_e[j]);
        let a_old = (0.5 * (ao_w[j] + ao_e[j])).max(floor);
        let a_now = (0.5 * (an_w[j] + an_e[j])).max(floor);
        let fe = 0.5 * (fx_c[j] + fx_e[j]);
        let fw = 0.5 * (fx_w[j] + fx_c[j]);
        let fn_ = 0.5 * (fza_w[j] + fza_e[j]);
        let fs = 0.5 * (fzb_w[j] + fzb_e[j]);
        let (mw, me) = (mu_w[j], mu_e[j]);
        let de = me * cc_e[j];
        let dw = mw * cc_w[j];
        let ae = de + (-fe).max(0.0);
        let aw = dw + fw.max(0.0);
        let a0 = rho * a_old * v * inv_dt;
        let mut b = a0 * vel_old[j];
        let mut ap = a0 + ae + aw;
        let mc = 0.25 * (mw + me + mua_w[j] + mua_e[j]);
        let an = mc * a_ns * idz_n + (-fn_).max(0.0);
        let mc = 0.25 * (mw + me + mub_w[j] + mub_e[j]);
        let a_s = mc * a_ns * idz_s + fs.max(0.0);
        ap += an + a_s;
        if AXI {
            ap += 2.0 * 0.5 * (mw + me) * hoop[j];
        }
        let vd = v_per_d[j];
        if SOLID {
            drag_out[j] = solid.add_to(&mut b, j, vd, v);
        }
        b += v * force[j];
        out.store(j, ap, [ae, aw, an, a_s], b, a_now * vd);
    }
}

/// Assembles the z-face (w) equations of every phase (interior faces and,
/// with a north outlet, the outlet faces), row of faces by row: each row's
/// cell-pair viscosities are formed once into `sys.mu_pairs`, and the
/// fields are read through row slices.
pub fn assemble_z(inp: &MomentumInputs, state: &FlowState, sys: &mut FaceSystem) {
    // Compiled for AVX2 where the CPU has it (the same bits: crate::simd).
    assemble_z_dispatched(inp, state, sys)
}

crate::simd::avx2_variant!(fn assemble_z_dispatched = assemble_z_inline(
    inp: &MomentumInputs,
    state: &FlowState,
    sys: &mut FaceSystem,
));

#[inline(always)]
fn assemble_z_inline(inp: &MomentumInputs, state: &FlowState, sys: &mut FaceSystem) {
    assemble_z_rows(inp, state, sys, true);
}

/// [`assemble_z`], with `by_rows` the interior faces (0 < i < nx - 1) of
/// the rows below the outlet, implicit Euler and without lagged sources,
/// by [`z_interior_row`] (as [`assemble_x_rows`]; the same bits: the test
/// `the_interior_rows_are_the_general_assembly_to_the_bit`).
#[inline(always)]
fn assemble_z_rows(inp: &MomentumInputs, state: &FlowState, sys: &mut FaceSystem, by_rows: bool) {
    let m = inp.mesh;
    let (nx, nz) = (m.nx, m.nz);
    let west = m.side(Side::West);
    let east = m.side(Side::East);
    let outlet = m.has_outlet();
    let g = inp.cfg.gravity;
    for k in 0..=nz {
        for i in 0..nx {
            sys.active[m.zface(i, k)] = (k > 0 && k < nz) || (k == nz && outlet);
        }
    }
    // The face rows k <= solids_rows are solved for the solids (below).
    sys.solid_faces = (inp.solids_rows.min(nz) + 1) * nx;
    let lagged = inp.cfg.full_viscous_stress || inp.cfg.momentum_convection != Limiter::Upwind;
    // The interior faces by row slices: implicit Euler, no lagged sources.
    let fast_rows = by_rows && !lagged && inp.bdf2.is_none() && nx >= 3;
    let mut mu_pair = std::mem::take(&mut sys.mu_pairs);
    mu_pair.resize(nx, 0.0);
    // The solved rows of faces: the interior ones and the outlet's.
    let top = if outlet { nz } else { nz - 1 };
    let inv_dt = 1.0 / inp.dt;
    for kp in 0..state.n_phases() {
        let ph = PhaseFields::new(inp, state, kp, FaceFamily::Z);
        let mut rows = sys.phase_rows(kp);
        let (mu, fx, fz) = (ph.mu, ph.fx, ph.fz);
        for k in 1..=top {
            let is_outlet = k == nz;
            // The face between rows k - 1 and k: solids-free when both rows
            // are (the outlet face k = nz is solved when the top row is live).
            if kp > 0 && k > inp.solids_rows {
                for i in 0..nx {
                    let f = m.zface(i, k);
                    rows.keep_velocity(f, ph.vel[f]);
                }
                continue;
            }
            // The viscosity of each column's w-CV: the mean of its two
            // cells (the lower cell alone at the outlet).
            let mu_lo = &mu[(k - 1) * nx..k * nx];
            if is_outlet {
                mu_pair.copy_from_slice(mu_lo);
            } else {
                let mu_hi = &mu[k * nx..(k + 1) * nx];
                for ((mp, lo), hi) in mu_pair.iter_mut().zip(mu_lo).zip(mu_hi) {
                    *mp = 0.5 * (lo + hi);
                }
            }
            // The z-faces below, at and above this row, and the x-faces
            // of the rows k - 1 and k that bound the w-CVs (half of each;
            // only row k - 1 at the outlet).
            let fz_below = &fz[(k - 1) * nx..k * nx];
            let fz_here = &fz[k * nx..(k + 1) * nx];
            let fz_above = if is_outlet {
                fz_here
            } else {
                &fz[(k + 1) * nx..(k + 2) * nx]
            };
            let x_rows = [(k - 1) * (nx + 1), k * (nx + 1)];
            let x_rows = if is_outlet { &x_rows[..1] } else { &x_rows[..] };
            let half = 0.5;
            let fast = fast_rows && !is_outlet;
            if fast {
                let row = ZRow {
                    k,
                    mu_pair: &mu_pair,
                    fz: (fz_below, fz_here, fz_above),
                    g,
                    inv_dt,
                };
                if ph.solid.is_some() {
                    z_interior_row::<true>(m, &ph, &mut rows, &row);
                } else {
                    z_interior_row::<false>(m, &ph, &mut rows, &row);
                }
            }
            // The faces by the general code: every face, or the two at the
            // side walls of a row whose interior faces went by rows.
            for i in (0..nx).filter(|&i| !fast || i == 0 || i + 1 == nx) {
                let f = m.zface(i, k);
                let cs = m.cell(i, k - 1);
                let cn = if is_outlet { cs } else { m.cell(i, k) };
                let v = m.volume_w[f];
                let face = FaceCv {
                    f,
                    lo: cs,
                    hi: cn,
                    v,
                    v_per_d: m.volume_per_dist_w[f],
                };
                let (a_old, a_now) = ph.face_fractions(cs, cn);
                let fs = 0.5 * (fz_below[i] + fz_here[i]);
                let ds = mu[cs] * m.area_z[i] * m.inv_dz[k - 1];
                let a0 = ph.rho * a_old * v * inv_dt;
                let a_s = ds + fs.max(0.0);
                // North mass flux and coefficient (none through the outlet face's CV top).
                let (fn_, an) = if is_outlet {
                    (0.0, 0.0)
                } else {
                    let fn_ = 0.5 * (fz_here[i] + fz_above[i]);
                    (fn_, mu[cn] * m.area_z[i] * m.inv_dz[k] + (-fn_).max(0.0))
                };
                // East / west: mass flux, viscous coefficient, area.
                let mut fe = 0.0;
                let mut fw = 0.0;
                let mut area_e = 0.0;
                let mut area_w = 0.0;
                for &row in x_rows {
                    fe += half * fx[row + i + 1];
                    fw += half * fx[row + i];
                    area_e += half * m.area_x[row + i + 1];
                    area_w += half * m.area_x[row + i];
                }
                let (a0, mut b) = transient(inp, kp, FaceFamily::Z, f, a0, ph.vel_old[f]);
                let mut ap = a0 + a_s + an;
                let ae = if i + 1 < nx {
                    let mc = 0.5 * (mu_pair[i] + mu_pair[i + 1]);
                    mc * area_e * m.inv_dist_x[i + 1] + (-fe).max(0.0)
                } else if east == BoundaryKind::Wall {
                    ap += mu_pair[i] * area_e * m.inv_dist_x[nx];
                    0.0
                } else {
                    0.0
                };
                let aw = if i > 0 {
                    let mc = 0.5 * (mu_pair[i] + mu_pair[i - 1]);
                    mc * area_w * m.inv_dist_x[i] + fw.max(0.0)
                } else if west == BoundaryKind::Wall {
                    ap += mu_pair[i] * area_w * m.inv_dist_x[0];
                    0.0
                } else {
                    0.0
                };
                ap += ae + aw;
                b -= ph.rho * a_now * g * v;
                if lagged && !is_outlet {
                    let f4 = CvFluxes::new(fe, fw, fn_, fs);
                    lagged_sources(inp, state, kp, FaceFamily::Z, (i, k), f4, &mut b);
                }
                let row = Row {
                    ap,
                    nb: [ae, aw, an, a_s],
                    b,
                    pcoef: 0.0,
                };
                close_row(&mut rows, &ph, face, !is_outlet, a_now, row);
            }
        }
    }
    sys.mu_pairs = mu_pair;
}

/// What [`z_interior_row`] reads of one row k (0 < k < nz) of z-faces
/// besides the mesh and the phase: each column's w-CV viscosity (nx), the
/// z-face mass fluxes below, at and above the row (nx each), gravity
/// [m/s^2] and 1 / dt.
struct ZRow<'a> {
    k: usize,
    mu_pair: &'a [f64],
    fz: (&'a [f64], &'a [f64], &'a [f64]),
    g: f64,
    inv_dt: f64,
}

/// The z-face equations of the interior faces 0 < i < nx - 1 of a row
/// below the outlet (0 < k < nz) of one phase, implicit Euler, no lagged
/// sources: as the general loop of [`assemble_z_rows`] forms each,
/// operation for operation (the w-CV's east and west fluxes and areas
/// summed from 0 as there), over slices of the row (index j = i - 1), so
/// that the loop vectorises. `SOLID`: the solids' pressure, normal stress
/// and drag.
#[inline(always)]
fn z_interior_row<const SOLID: bool>(m: &Mesh, ph: &PhaseFields, rows: &mut PhaseRows, row: &ZRow) {
    let (nx, k) = (m.nx, row.k);
    let n = nx - 2;
    let faces = k * nx + 1..k * nx + 1 + n;
    let (c_s, c_n) = (
        (k - 1) * nx + 1..(k - 1) * nx + 1 + n,
        k * nx + 1..k * nx + 1 + n,
    );
    let (v, v_per_d) = (
        &m.volume_w[faces.clone()],
        &m.volume_per_dist_w[faces.clone()],
    );
    let (vel_old, force) = (&ph.vel_old[faces.clone()], &ph.force[faces.clone()]);
    let area_z = &m.area_z[1..1 + n];
    let (idx_w, idx_e) = (&m.inv_dist_x[1..1 + n], &m.inv_dist_x[2..2 + n]);
    let (ao_s, ao_n) = (&ph.alpha_old[c_s.clone()], &ph.alpha_old[c_n.clone()]);
    let (an_s, an_n) = (&ph.alpha_now[c_s.clone()], &ph.alpha_now[c_n.clone()]);
    let (mu_s, mu_n) = (&ph.mu[c_s.clone()], &ph.mu[c_n.clone()]);
    let (mp_w, mp_c, mp_e) = (
        &row.mu_pair[..n],
        &row.mu_pair[1..1 + n],
        &row.mu_pair[2..2 + n],
    );
    let (fz_below, fz_here, fz_above) = row.fz;
    let (fzb, fzh, fza) = (&fz_below[1..1 + n], &fz_here[1..1 + n], &fz_above[1..1 + n]);
    // The x-faces of rows k - 1 (0) and k (1) west and east of the w-CVs.
    let (r0, r1) = ((k - 1) * (nx + 1), k * (nx + 1));
    let (fx0_w, fx0_e) = west_east(&ph.fx[r0 + 1..r0 + 2 + n], n);
    let (fx1_w, fx1_e) = west_east(&ph.fx[r1 + 1..r1 + 2 + n], n);
    let (ax0_w, ax0_e) = west_east(&m.area_x[r0 + 1..r0 + 2 + n], n);
    let (ax1_w, ax1_e) = west_east(&m.area_x[r1 + 1..r1 + 2 + n], n);
    let (idz_s, idz_n) = (m.inv_dz[k - 1], m.inv_dz[k]);
    let (rho, floor, inv_dt, g) = (ph.rho, ph.floor, row.inv_dt, row.g);
    let solid = SolidRow::new::<SOLID>(ph, (c_s.clone(), c_n.clone()));
    let (mut out, drag_out) = OutRow::new::<SOLID>(rows, faces);
    let half = 0.5;
    for j in 0..n {
        let v = v[j];
        let a_old = (0.5 * (ao_s[j] + ao_n[j])).max(floor);
        let a_now = (0.5 * (an_s[j] + an_n[j])).max(floor);
        let fs = 0.5 * (fzb[j] + fzh[j]);
        let ds = mu_s[j] * area_z[j] * idz_s;
        let a0 = rho * a_old * v * inv_dt;
        let a_s = ds + fs.max(0.0);
        let fn_ = 0.5 * (fzh[j] + fza[j]);
        let an = mu_n[j] * area_z[j] * idz_n + (-fn_).max(0.0);
        // Summed from zero in the general loop's order (0 + x is not x
        // for x = -0).
        let mut fe = 0.0;
        let mut fw = 0.0;
        let mut area_e = 0.0;
        let mut area_w = 0.0;
        fe += half * fx0_e[j];
        fw += half * fx0_w[j];
        area_e += half * ax0_e[j];
        area_w += half * ax0_w[j];
        fe += half * fx1_e[j];
        fw += half * fx1_w[j];
        area_e += half * ax1_e[j];
        area_w += half * ax1_w[j];
        let mut b = a0 * vel_old[j];
        let mut ap = a0 + a_s + an;
        let ae = 0.5 * (mp_c[j] + mp_e[j]) * area_e * idx_e[j] + (-fe).max(0.0);
        let aw = 0.5 * (mp_c[j] + mp_w[j]) * area_w * idx_w[j] + fw.max(0.0);
        ap += ae + aw;
        b -= rho * a_now * g * v;
        let vd = v_per_d[j];
        if SOLID {
            drag_out[j] = solid.add_to(&mut b, j, vd, v);
        }
        b += v * force[j];
        out.store(j, ap, [ae, aw, an, a_s], b, a_now * vd);
    }
}

/// Checks that every coefficient array of `sys` and every velocity array has
/// `n_faces` entries (and that there is one drag array per solid), so the
/// sweeps may index them unchecked at any face below `n_faces`.
pub(super) fn assert_sweep_shapes(sys: &FaceSystem, vel: &[Vec<f64>], n_faces: usize) {
    let n_p = vel.len();
    let per_phase = [
        &sys.ap, &sys.ae, &sys.aw, &sys.an, &sys.a_s, &sys.b, &sys.pcoef,
    ];
    assert!(
        (1..=MAX_PHASES).contains(&n_p)
            && per_phase.iter().all(|c| c.len() == n_p)
            && sys.drag.len() == n_p - 1
            && sys.active.len() == n_faces,
        "face system and velocities must have one array per phase"
    );
    assert!(
        per_phase
            .iter()
            .flat_map(|c| c.iter())
            .chain(sys.drag.iter())
            .chain(vel.iter())
            .all(|v| v.len() == n_faces),
        "face system and velocity arrays must have one entry per face"
    );
}

/// Coefficient `c[kp][f]` without bounds checks.
///
/// SAFETY: the caller has checked `kp < c.len()` and `f < c[kp].len()`
/// (`assert_sweep_shapes`).
#[inline(always)]
pub(super) unsafe fn at(c: &[Vec<f64>], kp: usize, f: usize) -> f64 {
    *c.get_unchecked(kp).get_unchecked(f)
}

/// The coefficient arrays of a face system as slices, one per phase (gas
/// first; `drag` one per solid), taken once per sweep: indexing
/// `Vec<Vec<f64>>` at every face reloads each inner array's pointer after
/// every velocity store, which the compiler cannot prove leaves it alone.
struct SweepRows<'a> {
    ap: [&'a [f64]; MAX_PHASES],
    aw: [&'a [f64]; MAX_PHASES],
    ae: [&'a [f64]; MAX_PHASES],
    a_s: [&'a [f64]; MAX_PHASES],
    an: [&'a [f64]; MAX_PHASES],
    b: [&'a [f64]; MAX_PHASES],
    pcoef: [&'a [f64]; MAX_PHASES],
    drag: [&'a [f64]; MAX_PHASES],
}

impl<'a> SweepRows<'a> {
    /// The slices of `sys` for its `n_p` phases (`n_p <= MAX_PHASES`,
    /// checked by [`assert_sweep_shapes`]).
    fn new(sys: &'a FaceSystem, n_p: usize) -> Self {
        let take = |c: &'a [Vec<f64>]| {
            let mut out: [&'a [f64]; MAX_PHASES] = [&[]; MAX_PHASES];
            for (o, v) in out.iter_mut().zip(c).take(n_p) {
                *o = v.as_slice();
            }
            out
        };
        Self {
            ap: take(&sys.ap),
            aw: take(&sys.aw),
            ae: take(&sys.ae),
            a_s: take(&sys.a_s),
            an: take(&sys.an),
            b: take(&sys.b),
            pcoef: take(&sys.pcoef),
            drag: take(&sys.drag),
        }
    }
}

/// Entry `f` of phase `kp`'s slice in a [`SweepRows`] field, without
/// bounds checks.
///
/// SAFETY: `kp` is below the system's phase count and `f` below its face
/// count (`assert_sweep_shapes`).
#[inline(always)]
unsafe fn row_at(c: &[&[f64]; MAX_PHASES], kp: usize, f: usize) -> f64 {
    *c.get_unchecked(kp).get_unchecked(f)
}

/// The velocity arrays of every phase as mutable slices (see [`SweepRows`]).
fn velocity_rows(vel: &mut [Vec<f64>]) -> [&mut [f64]; MAX_PHASES] {
    let mut out: [&mut [f64]; MAX_PHASES] = Default::default();
    for (o, v) in out.iter_mut().zip(vel.iter_mut()) {
        *o = v.as_mut_slice();
    }
    out
}

/// Solves the drag-coupled equations of every phase at face `f` (diagonals
/// `a`, right-hand sides `r`, one per phase; `drag` the K_gs V per solid and
/// face) and stores the solution per phase in `out_field`, without bounds
/// checks.
///
/// SAFETY: `drag` has at least `a.len() - 1` slices and `out_field` at
/// least `a.len()`, each of them longer than `f` (`assert_sweep_shapes`).
#[inline(always)]
unsafe fn store_coupled_unchecked(
    drag: &[&[f64]],
    f: usize,
    a: &[f64],
    r: &[f64],
    out_field: &mut [&mut [f64]],
) {
    let n_p = a.len();
    let mut bd = [0.0; MAX_PHASES];
    let mut out = [0.0; MAX_PHASES];
    for s in 0..n_p - 1 {
        bd[s] = *drag.get_unchecked(s).get_unchecked(f);
    }
    solve_coupled(a, &bd[..n_p - 1], r, &mut out[..n_p]);
    for kp in 0..n_p {
        *out_field.get_unchecked_mut(kp).get_unchecked_mut(f) = out[kp];
    }
}

/// One Gauss-Seidel sweep of the x-face equations (neighbours current,
/// phases coupled exactly at each face), with pressure `p` [Pa].
pub fn sweep_x(m: &Mesh, sys: &FaceSystem, p: &[f64], u: &mut [Vec<f64>]) {
    with_phase_count!(u.len(), |n_p| sweep_x_phases(m, sys, p, u, n_p))
}

#[inline(always)]
fn sweep_x_phases(m: &Mesh, sys: &FaceSystem, p: &[f64], u: &mut [Vec<f64>], n_p: usize) {
    let (nx, nz) = (m.nx, m.nz);
    let stride = nx + 1;
    assert_sweep_shapes(sys, u, stride * nz);
    assert_eq!(p.len(), nx * nz, "pressure must have one entry per cell");
    let c = SweepRows::new(sys, n_p);
    let mut u = velocity_rows(u);
    let solid_rows = sys.solid_rows(stride, nz);
    // SAFETY: the shapes were asserted above.
    unsafe {
        for k in 0..solid_rows {
            sweep_x_row(m, &c, p, &mut u, k, n_p);
        }
        for k in solid_rows..nz {
            sweep_x_row(m, &c, p, &mut u, k, 1);
        }
    }
}

/// Row `k` of [`sweep_x`] with the first `n` phases (all of them, or the
/// gas alone above the solids' rows, [`FaceSystem::solid_faces`]); always
/// inlined, so that each call compiles for its constant `n`.
///
/// SAFETY: the shapes of `c` and `u` are those `sweep_x_phases` asserts,
/// with at least `n` phases, and `k < nz`.
#[inline(always)]
unsafe fn sweep_x_row(
    m: &Mesh,
    c: &SweepRows,
    p: &[f64],
    u: &mut [&mut [f64]; MAX_PHASES],
    k: usize,
    n: usize,
) {
    for i in 1..m.nx {
        x_face(m, c, p, u, (i, k), n);
    }
}

/// The x-face (i, k), 1 <= i < nx, of a sweep with the first `n` phases.
///
/// SAFETY: as [`sweep_x_row`].
#[inline(always)]
unsafe fn x_face(
    m: &Mesh,
    c: &SweepRows,
    p: &[f64],
    u: &mut [&mut [f64]; MAX_PHASES],
    (i, k): (usize, usize),
    n: usize,
) {
    let (nx, nz) = (m.nx, m.nz);
    let stride = nx + 1;
    let mut a = [0.0; MAX_PHASES];
    let mut r = [0.0; MAX_PHASES];
    let f = m.xface(i, k);
    let dp = p[m.cell(i, k)] - p[m.cell(i - 1, k)];
    // SAFETY: f = k stride + i with 1 <= i < nx and k < nz, so f - 1,
    // f + 1 and (with the row tests) f - stride and f + stride lie in
    // 0..stride nz, the length of every array of the n_p >= n phases
    // (assert_sweep_shapes).
    unsafe {
        for kp in 0..n {
            let uk = u.get_unchecked(kp);
            let at = |c: &[&[f64]; MAX_PHASES]| row_at(c, kp, f);
            let mut rhs = at(&c.b) + at(&c.ae) * uk.get_unchecked(f + 1) - at(&c.pcoef) * dp;
            if k > 0 {
                rhs += at(&c.a_s) * uk.get_unchecked(f - stride);
            }
            if k + 1 < nz {
                rhs += at(&c.an) * uk.get_unchecked(f + stride);
            }
            // The value just solved at f - 1 last: the only term on the
            // sweep's face-to-face dependency chain.
            a[kp] = at(&c.ap);
            r[kp] = rhs + at(&c.aw) * uk.get_unchecked(f - 1);
        }
        store_coupled_unchecked(&c.drag, f, &a[..n], &r[..n], u);
    }
}

/// One Gauss-Seidel sweep of the z-face equations; the outlet faces (if
/// any) see the outlet pressure 0.
pub fn sweep_z(m: &Mesh, sys: &FaceSystem, p: &[f64], w: &mut [Vec<f64>]) {
    with_phase_count!(w.len(), |n_p| sweep_z_phases(m, sys, p, w, n_p))
}

#[inline(always)]
fn sweep_z_phases(m: &Mesh, sys: &FaceSystem, p: &[f64], w: &mut [Vec<f64>], n_p: usize) {
    let (nx, nz) = (m.nx, m.nz);
    assert_sweep_shapes(sys, w, nx * (nz + 1));
    assert_eq!(p.len(), nx * nz, "pressure must have one entry per cell");
    let c = SweepRows::new(sys, n_p);
    let mut w = velocity_rows(w);
    let solid_rows = sys.solid_rows(nx, nz + 1);
    // SAFETY: the shapes were asserted above.
    unsafe {
        for k in 1..solid_rows {
            sweep_z_row(m, sys, &c, p, &mut w, k, n_p);
        }
        for k in solid_rows.max(1)..=nz {
            sweep_z_row(m, sys, &c, p, &mut w, k, 1);
        }
    }
}

/// Row `k` of [`sweep_z`] with the first `n` phases (see [`sweep_x_row`]).
///
/// SAFETY: the shapes of `sys`, `c` and `w` are those `sweep_z_phases`
/// asserts, with at least `n` phases, and `1 <= k <= nz`.
#[inline(always)]
unsafe fn sweep_z_row(
    m: &Mesh,
    sys: &FaceSystem,
    c: &SweepRows,
    p: &[f64],
    w: &mut [&mut [f64]; MAX_PHASES],
    k: usize,
    n: usize,
) {
    for i in 0..m.nx {
        z_face(m, sys, c, p, w, (i, k), n);
    }
}

/// The z-face (i, k), 1 <= k <= nz, of a sweep with the first `n` phases
/// (nothing if it is inactive).
///
/// SAFETY: as [`sweep_z_row`].
#[inline(always)]
unsafe fn z_face(
    m: &Mesh,
    sys: &FaceSystem,
    c: &SweepRows,
    p: &[f64],
    w: &mut [&mut [f64]; MAX_PHASES],
    (i, k): (usize, usize),
    n: usize,
) {
    let (nx, nz) = (m.nx, m.nz);
    let mut a = [0.0; MAX_PHASES];
    let mut r = [0.0; MAX_PHASES];
    let f = m.zface(i, k);
    if !sys.active[f] {
        return;
    }
    let p_n = if k < nz { p[m.cell(i, k)] } else { 0.0 };
    let dp = p_n - p[m.cell(i, k - 1)];
    // SAFETY: f = k nx + i with i < nx and 1 <= k <= nz, so f - nx and
    // (with the tests) f + nx, f - 1 and f + 1 lie in 0..nx (nz + 1), the
    // length of every array of the n_p >= n phases (assert_sweep_shapes).
    unsafe {
        for kp in 0..n {
            let wk = w.get_unchecked(kp);
            let at = |c: &[&[f64]; MAX_PHASES]| row_at(c, kp, f);
            let mut rhs = at(&c.b) + at(&c.a_s) * wk.get_unchecked(f - nx) - at(&c.pcoef) * dp;
            if k < nz {
                rhs += at(&c.an) * wk.get_unchecked(f + nx);
            }
            if i + 1 < nx {
                rhs += at(&c.ae) * wk.get_unchecked(f + 1);
            }
            // The value just solved at f - 1 last (see sweep_x).
            if i > 0 {
                rhs += at(&c.aw) * wk.get_unchecked(f - 1);
            }
            a[kp] = at(&c.ap);
            r[kp] = rhs;
        }
        store_coupled_unchecked(&c.drag, f, &a[..n], &r[..n], w);
    }
}

/// One Gauss-Seidel sweep of the x-face and one of the z-face equations
/// together: [`sweep_x`] then [`sweep_z`] to the bit, in one pass. The two
/// families share no unknown (they couple only through the pressure, which
/// a sweep does not change), so their faces may be visited in any
/// interleaving; this one takes x-face (i, k) beside z-face (i, k + 1),
/// which puts the two sweeps' face-to-face dependency chains (each face
/// waits for the one just solved) side by side for the CPU to overlap.
pub fn sweep_xz(
    m: &Mesh,
    (sys_x, sys_z): (&FaceSystem, &FaceSystem),
    p: &[f64],
    (u, w): (&mut [Vec<f64>], &mut [Vec<f64>]),
) {
    with_phase_count!(u.len(), |n_p| sweep_xz_phases(
        m,
        (sys_x, sys_z),
        p,
        (u, w),
        n_p
    ))
}

#[inline(always)]
fn sweep_xz_phases(
    m: &Mesh,
    (sys_x, sys_z): (&FaceSystem, &FaceSystem),
    p: &[f64],
    (u, w): (&mut [Vec<f64>], &mut [Vec<f64>]),
    n_p: usize,
) {
    let (nx, nz) = (m.nx, m.nz);
    assert_sweep_shapes(sys_x, u, (nx + 1) * nz);
    assert_sweep_shapes(sys_z, w, nx * (nz + 1));
    assert_eq!(w.len(), n_p, "one z-face velocity array per phase");
    assert_eq!(p.len(), nx * nz, "pressure must have one entry per cell");
    let (cx, cz) = (SweepRows::new(sys_x, n_p), SweepRows::new(sys_z, n_p));
    let (mut u, mut w) = (velocity_rows(u), velocity_rows(w));
    let (live_x, live_z) = (sys_x.solid_rows(nx + 1, nz), sys_z.solid_rows(nx, nz + 1));
    // SAFETY: the shapes were asserted above; k < nz, so x-row k and z-row
    // k + 1 <= nz exist.
    unsafe {
        for k in 0..nz {
            let rows = (m, sys_z, (&cx, &cz), p, (&mut u, &mut w), k);
            match (k < live_x, k + 1 < live_z) {
                (true, true) => sweep_xz_row(rows, (n_p, n_p)),
                (false, false) => sweep_xz_row(rows, (1, 1)),
                (true, false) => sweep_xz_row(rows, (n_p, 1)),
                (false, true) => sweep_xz_row(rows, (1, n_p)),
            }
        }
    }
}

/// What [`sweep_xz_row`] works on: the mesh, the z-face system, the x- and
/// z-face coefficient rows, the pressure, the x- and z-face velocities, and
/// the pair index k.
type XzRows<'a, 'b> = (
    &'a Mesh,
    &'a FaceSystem,
    (&'a SweepRows<'b>, &'a SweepRows<'b>),
    &'a [f64],
    (
        &'a mut [&'b mut [f64]; MAX_PHASES],
        &'a mut [&'b mut [f64]; MAX_PHASES],
    ),
    usize,
);

/// x-row k and z-row k + 1 of [`sweep_xz`], face beside face, with `n_x`
/// and `n_z` phases (constants in each call, see [`sweep_x_row`]).
///
/// SAFETY: the shapes [`sweep_xz_phases`] asserts, k < nz.
#[inline(always)]
unsafe fn sweep_xz_row((m, sys_z, (cx, cz), p, (u, w), k): XzRows, (n_x, n_z): (usize, usize)) {
    z_face(m, sys_z, cz, p, w, (0, k + 1), n_z);
    for i in 1..m.nx {
        x_face(m, cx, p, u, (i, k), n_x);
        z_face(m, sys_z, cz, p, w, (i, k + 1), n_z);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::SplitMix64;
    use crate::{Boundaries, Geometry, Grid};

    /// A face system of gas + one solid whose solids' rows past
    /// `solid_faces` are identities (as the assembly leaves the solids-free
    /// freeboard), with random coefficients elsewhere.
    fn freeboard_system(n_faces: usize, solid_faces: usize, rng: &mut SplitMix64) -> FaceSystem {
        let mut sys = super::super::test_fixtures::random_face_system(n_faces, 2, rng);
        for f in 0..n_faces {
            if f >= solid_faces {
                // FaceRows::keep_velocity.
                sys.ap[1][f] = 1.0;
                for c in [
                    &mut sys.aw,
                    &mut sys.ae,
                    &mut sys.a_s,
                    &mut sys.an,
                    &mut sys.pcoef,
                ] {
                    c[1][f] = 0.0;
                }
                sys.drag[0][f] = 0.0;
            }
        }
        sys.solid_faces = solid_faces;
        sys
    }

    /// The fused sweep of both families is sweep_x then sweep_z, bit for bit,
    /// with and without a solids-free freeboard, on a column with an outlet.
    /// The assembly by row slices (the interior rows) gives every
    /// coefficient of the face-by-face loop bit for bit: planar and r-z, a
    /// column with an outlet, the solids live in the lower rows only or in
    /// all of them, random fields, fluxes and forces on every phase.
    #[test]
    fn the_interior_rows_are_the_general_assembly_to_the_bit() {
        use crate::two_fluid::closures::Closures;
        use crate::two_fluid::config::TwoFluidConfig;
        use crate::two_fluid::test_fixtures::{random_face_fields, random_step};
        let (nx, nz) = (7, 9);
        let cfg = TwoFluidConfig::bubbling_bed();
        // The row path runs for this configuration (no lagged sources).
        assert!(!cfg.full_viscous_stress && cfg.momentum_convection == Limiter::Upwind);
        let mut rng = SplitMix64::new(37);
        for geometry in [Geometry::Planar, Geometry::Axisymmetric] {
            let sides = match geometry {
                Geometry::Planar => Boundaries::column(),
                Geometry::Axisymmetric => Boundaries::axisymmetric_column(),
            };
            let grid = Grid::uniform(geometry, nx, nz, 0.07, 0.09, sides).unwrap();
            let mesh = Mesh::new(&grid);
            for solids_rows in [4, nz] {
                let (old, state) = random_step(&mesh, &mut rng);
                let mut closures = Closures::new(&mesh, 1);
                closures.evaluate(&mesh, &cfg, &state, solids_rows);
                let field = random_face_fields;
                let (mass_x, mass_z) = (
                    field(mesh.n_xfaces(), &mut rng),
                    field(mesh.n_zfaces(), &mut rng),
                );
                let (force_x, force_z) = (
                    field(mesh.n_xfaces(), &mut rng),
                    field(mesh.n_zfaces(), &mut rng),
                );
                let inp = MomentumInputs {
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
                let mut by_rows = FaceSystem::new(mesh.n_xfaces(), 2);
                let mut by_faces = FaceSystem::new(mesh.n_xfaces(), 2);
                assemble_x_rows(&inp, &state, &mut by_rows, true);
                assemble_x_rows(&inp, &state, &mut by_faces, false);
                let mut z_rows = FaceSystem::new(mesh.n_zfaces(), 2);
                let mut z_faces = FaceSystem::new(mesh.n_zfaces(), 2);
                assemble_z_rows(&inp, &state, &mut z_rows, true);
                assemble_z_rows(&inp, &state, &mut z_faces, false);
                let bits = |v: &[Vec<f64>]| -> Vec<Vec<u64>> {
                    v.iter()
                        .map(|p| p.iter().map(|x| x.to_bits()).collect())
                        .collect()
                };
                for (family, rows, faces, f) in [
                    ("x", &by_rows, &by_faces, mesh.xface(3, 4)),
                    ("z", &z_rows, &z_faces, mesh.zface(3, 4)),
                ] {
                    let what = format!("{family}-faces, {geometry:?}, {solids_rows} solids rows");
                    for (name, a, b) in [
                        ("ap", &rows.ap, &faces.ap),
                        ("ae", &rows.ae, &faces.ae),
                        ("aw", &rows.aw, &faces.aw),
                        ("an", &rows.an, &faces.an),
                        ("as", &rows.a_s, &faces.a_s),
                        ("b", &rows.b, &faces.b),
                        ("pcoef", &rows.pcoef, &faces.pcoef),
                        ("drag", &rows.drag, &faces.drag),
                    ] {
                        assert_eq!(bits(a), bits(b), "{name}, {what}");
                    }
                    // An interior face was assembled (no coefficient left
                    // at the new system's zero).
                    assert!(rows.ap.iter().all(|ap| ap[f] > 0.0), "{what}");
                }
            }
        }
    }

    #[test]
    fn the_fused_sweep_is_the_two_sweeps_to_the_bit() {
        let (nx, nz) = (6, 7);
        let grid =
            Grid::uniform(Geometry::Planar, nx, nz, 0.06, 0.07, Boundaries::column()).unwrap();
        let m = Mesh::new(&grid);
        let mut rng = SplitMix64::new(29);
        let p: Vec<f64> = (0..nx * nz).map(|_| 100.0 * rng.uniform()).collect();
        for live in [3, nz] {
            let mut sx = freeboard_system(m.n_xfaces(), live * (nx + 1), &mut rng);
            let mut sz = freeboard_system(m.n_zfaces(), (live + 1).min(nz + 1) * nx, &mut rng);
            for f in 0..m.n_xfaces() {
                sx.active[f] = f % (nx + 1) != 0 && f % (nx + 1) != nx;
            }
            for f in 0..m.n_zfaces() {
                sz.active[f] = f >= nx;
            }
            let field = |n: usize, rng: &mut SplitMix64| -> Vec<Vec<f64>> {
                (0..2)
                    .map(|_| (0..n).map(|_| rng.uniform() - 0.5).collect())
                    .collect()
            };
            let (mut u, mut w) = (field(m.n_xfaces(), &mut rng), field(m.n_zfaces(), &mut rng));
            let (mut u2, mut w2) = (u.clone(), w.clone());
            for _ in 0..2 {
                sweep_x(&m, &sx, &p, &mut u);
                sweep_z(&m, &sz, &p, &mut w);
                sweep_xz(&m, (&sx, &sz), &p, (&mut u2, &mut w2));
            }
            let bits = |v: &[Vec<f64>]| -> Vec<Vec<u64>> {
                v.iter()
                    .map(|p| p.iter().map(|x| x.to_bits()).collect())
                    .collect()
            };
            assert_eq!(bits(&u), bits(&u2), "u, {live} live rows");
            assert_eq!(bits(&w), bits(&w2), "w, {live} live rows");
        }
    }

    /// Above the solids' rows the sweeps and `dhat` solve the gas alone:
    /// the gas comes out bit for bit as the coupled solve of every face
    /// gives it (the identity rows do not couple), the solids' velocities
    /// there are kept bit for bit (the coupled solve returns (a_g u) / a_g,
    /// which can round off u) and their d_k is zero.
    #[test]
    fn the_freeboard_rows_solve_the_gas_alone() {
        let (nx, nz) = (6, 5);
        let grid = Grid::uniform(
            Geometry::Planar,
            nx,
            nz,
            0.06,
            0.05,
            Boundaries::closed_box(),
        )
        .unwrap();
        let m = Mesh::new(&grid);
        let mut rng = SplitMix64::new(23);
        let p: Vec<f64> = (0..nx * nz).map(|_| 100.0 * rng.uniform()).collect();
        for (family, n_faces, stride) in [(0, m.n_xfaces(), nx + 1), (1, m.n_zfaces(), nx)] {
            let live_rows = 2 + family;
            let mut sys = freeboard_system(n_faces, live_rows * stride, &mut rng);
            for f in 0..n_faces {
                let (i, k) = (f % stride, f / stride);
                sys.active[f] = if family == 0 {
                    i > 0 && i < nx
                } else {
                    k > 0 && k < nz
                };
            }
            // The solids' kept velocities are the identity rows' b.
            let mut vel: Vec<Vec<f64>> = (0..2)
                .map(|_| (0..n_faces).map(|_| rng.uniform() - 0.5).collect())
                .collect();
            for f in live_rows * stride..n_faces {
                vel[1][f] = sys.b[1][f];
            }
            let mut coupled = sys.clone();
            coupled.solid_faces = n_faces;
            let mut vel_coupled = vel.clone();
            for _ in 0..2 {
                if family == 0 {
                    sweep_x(&m, &sys, &p, &mut vel);
                    sweep_x(&m, &coupled, &p, &mut vel_coupled);
                } else {
                    sweep_z(&m, &sys, &p, &mut vel);
                    sweep_z(&m, &coupled, &p, &mut vel_coupled);
                }
            }
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&vel[0]), bits(&vel_coupled[0]), "gas, family {family}");
            let free = live_rows * stride..n_faces;
            assert_eq!(bits(&vel[1][free.clone()]), bits(&sys.b[1][free.clone()]));
            // The coupled solve of the identity rows rounds some of them off
            // (what the skip of the freeboard's solids used to do).
            assert_ne!(
                bits(&vel_coupled[1][free.clone()]),
                bits(&sys.b[1][free.clone()])
            );
            assert_eq!(
                bits(&vel[1][..free.start]),
                bits(&vel_coupled[1][..free.start])
            );
            sys.update_dhat();
            coupled.update_dhat();
            assert_eq!(bits(&sys.dhat[0]), bits(&coupled.dhat[0]));
            assert!(sys.dhat[1][free].iter().all(|d| *d == 0.0));
            assert!(sys.dhat[1][..live_rows * stride].iter().any(|d| *d != 0.0));
        }
    }
}
