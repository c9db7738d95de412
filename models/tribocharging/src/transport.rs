//! The charge transport field equation of physics.md 3.5 on a [`solver::Grid`]:
//!
//! ```text
//!   n_p m_p (dchi/dt + U_p.grad chi) = div[ n_p m_p D grad chi ],   D = D_coll + (1 + eta_coll) D_kin
//! ```
//!
//! with n_p m_p = a_p rho_p =: M [kg/m^3], the wall flux of physics.md 3.3 (or
//! eq. 5.14 or 5.15 of 3.6) on wall faces and zero flux at inlet, outlet (except
//! the solids that leave), axis and symmetry sides.
//!
//! Discretisation (finite volume, cell-centred, backward Euler; the dispersion
//! and wall-flux coefficients are stiff):
//!
//! ```text
//!   (M' chi' - M chi) V/dt + sum_f F_f A_f chi'_up - sum_f T_f (chi'_N - chi'_P) - G_w (chi_target - chi'_P) [- chi'_P R_P] = 0
//! ```
//!
//! - F_f = U_f M'_up: the solid mass flux through face f [kg/(m^2 s)] from the
//!   face velocity U_f and the upwind mass concentration, chi_up the upwind value
//!   (first-order upwind: the matrix is an M-matrix, no new extrema).
//! - T_f = (M' D)_f A_f / d_f with the distance-weighted harmonic mean of the
//!   cell values M' D (0 next to an empty cell).
//! - Wall faces: G_w = A_w M'_P k_t with the Robin transfer velocity
//!   k_t = k D/dn / (k + D/dn) of physics.md 3.3 (the face value
//!   chi_face = (D/dn chi_P + k chi_target)/(D/dn + k) eliminated implicitly; never an
//!   explicit extrapolation), or k_t = k when the flux is imposed directly.
//!   Plain: k from Theta of the wall cell, target chi_eq; eq. 5.15: rate
//!   k chi_eq/chi_wall, target chi_wall. Eq. 5.14,
//!   J = k chi_eq [1 - max(chi/chi_eq, chi/chi_wall)], is the larger of those two
//!   linear laws (they meet at chi = 0): the 5.15 branch where the wall charge
//!   chi (the face value, or chi_P for the direct flux) has the sign of chi_eq
//!   and |chi_wall| <= |chi_eq|, the plain branch otherwise. The face value has
//!   the sign of chi_eq exactly when (D/dn chi'_P + k chi_eq) does (chi'_P for
//!   the direct flux), so the branch of each wall face is chosen from chi'_P and
//!   the step is re-solved until no branch changes (policy iteration on a
//!   convex piecewise-linear law: finite, usually none or one re-solve).
//! - R_P = (M' - M) V/dt + sum_f F_f A_f is the discrete solid continuity residual.
//!   [`AdvectionForm::Conservative`] omits the bracketed term: the charge
//!   integral sum M chi V then changes by exactly the wall inflow minus the
//!   outlet outflow, for any inputs. [`AdvectionForm::ContinuityCorrected`]
//!   (default) subtracts chi'_P R_P, which makes the scheme the advective
//!   (non-conservative) form of 3.5: a uniform chi stays uniform and no new
//!   extrema appear even when the supplied M and U do not satisfy the solid
//!   continuity equation exactly; the charge created by the correction,
//!   dt sum chi'_P R_P, is reported (it is 0 to round-off when they do).
//!
//! The nonsymmetric system is solved with faer's sparse LU.

use crate::contact::HertzBracket;
use crate::enhanced_flux::WallFluxLaw;
use crate::error::{Result, TribochargingError};
use crate::validate::{finite, non_negative, nonzero, positive};
use crate::wall_flux::{charging_velocity, ChargingVelocityCoefficient};
use solver::linear::sparse_lu::{FivePointSystem, SparseLu};
use solver::{BoundaryKind, Field, Grid, Location, Side};

/// How the wall flux enters the wall-cell balance (physics.md 3.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WallFluxForm {
    /// Implicit Robin face value, flux A M k D/dn/(k + D/dn) (chi_target - chi_P) (default).
    #[default]
    Robin,
    /// J_wall imposed directly as a flux with the wall-cell charge, A M k (chi_target - chi_P).
    DirectFlux,
}

/// Conservative or continuity-corrected (advective) form; see the module docs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AdvectionForm {
    /// Advective form of physics.md 3.5: bounded for any inputs (default).
    #[default]
    ContinuityCorrected,
    /// Conservative form: charge conserved to round-off for any inputs.
    Conservative,
}

/// The wall charge flux law on wall faces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallChargeBoundary {
    /// [`WallFluxLaw::Plain`] (3.3), [`WallFluxLaw::Enhanced5_14`] or
    /// [`WallFluxLaw::Reduced5_15`] (3.6).
    pub law: WallFluxLaw,
    /// Coefficient of the charging velocity k.
    pub coefficient: ChargingVelocityCoefficient,
    /// The A_max bracket constant in k (physics.md 3.1; 32 gives 2^(-2/5) k).
    pub bracket: HertzBracket,
    /// Particle density rho_p [kg/m^3].
    pub particle_density: f64,
    /// Effective particle-wall modulus Y* [Pa].
    pub effective_modulus: f64,
    /// Equilibrium charge per mass chi_eq [C/kg].
    pub chi_eq: f64,
    /// Wall-layer charge per mass chi_wall of eq. 5.14 / 5.15 [C/kg] (unused by Plain).
    pub chi_wall: f64,
}

impl WallChargeBoundary {
    /// Checks the fields.
    pub fn validate(&self) -> Result<()> {
        positive("particle_density", self.particle_density)?;
        positive("effective_modulus", self.effective_modulus)?;
        finite("chi_eq", self.chi_eq)?;
        match self.law {
            WallFluxLaw::Plain => Ok(()),
            WallFluxLaw::Reduced5_15 => {
                nonzero("chi_eq", self.chi_eq)?;
                nonzero("chi_wall", self.chi_wall)?;
                if self.chi_eq.signum() != self.chi_wall.signum()
                    || self.chi_eq.abs() < self.chi_wall.abs()
                {
                    return Err(TribochargingError::OutOfValidity(format!(
                        "eq. 5.15 needs chi_eq and chi_wall of one sign with |chi_eq| >= |chi_wall|, got {:e}, {:e}",
                        self.chi_eq, self.chi_wall
                    )));
                }
                Ok(())
            }
            WallFluxLaw::Enhanced5_14 => {
                nonzero("chi_eq", self.chi_eq)?;
                nonzero("chi_wall", self.chi_wall)?;
                if self.chi_eq.signum() != self.chi_wall.signum() {
                    return Err(TribochargingError::OutOfValidity(format!(
                        "eq. 5.14 needs chi_eq and chi_wall of one sign, got {:e}, {:e}",
                        self.chi_eq, self.chi_wall
                    )));
                }
                Ok(())
            }
        }
    }

    /// The charging velocity k [m/s] on a wall face whose cell has granular
    /// temperature `theta` [m^2/s^2] (physics.md 3.3).
    fn charging_velocity(&self, theta: f64) -> Result<f64> {
        charging_velocity(
            self.coefficient,
            self.bracket,
            self.particle_density,
            self.effective_modulus,
            theta,
        )
    }

    /// Whether a wall face takes the inhibited (5.15) branch: always for 5.15,
    /// never for the plain flux; for 5.14 when |chi_wall| <= |chi_eq| and the
    /// wall charge has the sign of chi_eq, i.e. (h chi_P + k chi_eq) for the
    /// Robin face value with h = D/dn [m/s], chi_P for the direct flux (`h` None).
    /// `chi_eq` is the face's equilibrium charge (the boundary's own, or
    /// the per-face value of [`WallFaceInputs`]).
    fn inhibited(&self, h: Option<f64>, k: f64, chi_p: f64, chi_eq: f64) -> bool {
        match self.law {
            WallFluxLaw::Plain => false,
            WallFluxLaw::Reduced5_15 => true,
            WallFluxLaw::Enhanced5_14 => {
                let wall_charge_sign = match h {
                    Some(h) => h * chi_p + k * chi_eq,
                    None => chi_p,
                };
                self.chi_wall.abs() <= chi_eq.abs() && wall_charge_sign * chi_eq.signum() > 0.0
            }
        }
    }

    /// The branch a wall face takes next after a solve gave `chi_p`, on
    /// `current` before: [`Self::inhibited`], except that a wall charge within
    /// round-off of zero (the kink, where both branches give the same flux)
    /// keeps `current`, so that the re-solves cannot alternate on round-off.
    fn next_branch(&self, h: Option<f64>, k: f64, chi_p: f64, chi_eq: f64, current: bool) -> bool {
        let (v, scale) = match h {
            Some(h) => (
                h * chi_p + k * chi_eq,
                (h * chi_p).abs() + (k * chi_eq).abs(),
            ),
            None => (chi_p, self.chi_wall.abs()),
        };
        if self.law == WallFluxLaw::Enhanced5_14 && v.abs() <= 1e-12 * scale {
            current
        } else {
            self.inhibited(h, k, chi_p, chi_eq)
        }
    }

    /// (rate velocity [m/s], target charge [C/kg]) of a wall face with
    /// charging velocity `k` [m/s]: (k chi_eq/chi_wall, chi_wall) on the
    /// inhibited branch (5.15), (k, chi_eq) on the plain one (3.3).
    fn rate_and_target(&self, k: f64, inhibited: bool, chi_eq: f64) -> (f64, f64) {
        if inhibited {
            (k * chi_eq / self.chi_wall, self.chi_wall)
        } else {
            (k, chi_eq)
        }
    }

    /// Checks a per-face equilibrium charge `chi_eq` [C/kg] of wall face
    /// `face` against the law (as [`Self::validate`] does the boundary's own).
    fn check_face_chi_eq(&self, face: usize, chi_eq: f64) -> Result<()> {
        let bad = |why: &str| {
            Err(TribochargingError::OutOfValidity(format!(
                "wall face {face}: chi_eq = {chi_eq:e} C/kg {why} (chi_wall = {:e} C/kg)",
                self.chi_wall
            )))
        };
        if !chi_eq.is_finite() {
            return bad("is not finite");
        }
        match self.law {
            WallFluxLaw::Plain => Ok(()),
            _ if chi_eq == 0.0 || chi_eq.signum() != self.chi_wall.signum() => {
                bad("is zero or of the opposite sign to chi_wall: the inhibited laws 5.14 / 5.15 need one sign (the wall charge has cancelled the contact potential)")
            }
            WallFluxLaw::Reduced5_15 if chi_eq.abs() < self.chi_wall.abs() => {
                bad("is below |chi_wall|: eq. 5.15 needs |chi_eq| >= |chi_wall|")
            }
            _ => Ok(()),
        }
    }
}

/// Configuration of the transport step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChargeTransportConfig {
    /// The wall flux.
    pub wall: WallChargeBoundary,
    /// Robin face value (default) or direct flux.
    pub wall_flux_form: WallFluxForm,
    /// Continuity-corrected (default) or conservative.
    pub advection_form: AdvectionForm,
    /// Floor on M = a_p rho_p in the time term [kg/m^3] so that empty cells keep a
    /// regular row (default 1e-9 kg/m^3; it also enters the reported charge integrals).
    pub min_mass_concentration: f64,
    /// A solve whose relative residual exceeds this is an error (default 1e-9).
    pub max_relative_residual: f64,
}

impl ChargeTransportConfig {
    /// Defaults around a wall boundary.
    pub fn new(wall: WallChargeBoundary) -> Self {
        Self {
            wall,
            wall_flux_form: WallFluxForm::Robin,
            advection_form: AdvectionForm::ContinuityCorrected,
            min_mass_concentration: 1e-9,
            max_relative_residual: 1e-9,
        }
    }
}

/// The fields one step needs, all on the transport grid.
#[derive(Debug, Clone, Copy)]
pub struct TransportInputs<'a> {
    /// M = a_p rho_p at the start of the step, Cell [kg/m^3].
    pub mass_concentration_old: &'a Field,
    /// M at the end of the step, Cell [kg/m^3].
    pub mass_concentration_new: &'a Field,
    /// Solid velocity normal to x-faces, FaceX [m/s] (positive along +x / +r).
    pub velocity_x: &'a Field,
    /// Solid velocity normal to z-faces, FaceZ [m/s] (positive along +z).
    pub velocity_z: &'a Field,
    /// Dispersion coefficient D = D_coll + (1 + eta_coll) D_kin, Cell [m^2/s].
    pub dispersion: &'a Field,
    /// Granular temperature Theta, Cell [m^2/s^2] (sets k on wall faces).
    pub granular_temperature: &'a Field,
}

/// What one step did; charges in C (per metre of depth on a planar grid).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TransportStepReport {
    /// sum M chi V at the start.
    pub charge_before: f64,
    /// sum M' chi' V at the end.
    pub charge_after: f64,
    /// Charge that entered through the walls during the step, dt sum G_w (chi_target - chi'_P).
    pub wall_charge_in: f64,
    /// Charge carried out through the outlet by leaving solids.
    pub outlet_charge_out: f64,
    /// Charge created by the continuity correction, dt sum chi'_P R_P (0 for the conservative form).
    pub continuity_source: f64,
    /// Relative residual of the linear solve.
    pub relative_residual: f64,
}

impl TransportStepReport {
    /// charge_after - charge_before - (wall_in - outlet_out + continuity_source): zero to round-off.
    pub fn balance_error(&self) -> f64 {
        self.charge_after
            - self.charge_before
            - (self.wall_charge_in - self.outlet_charge_out + self.continuity_source)
    }
}

/// One wall face of the grid, in the canonical order of [`wall_faces`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallFace {
    /// The side of the domain.
    pub side: Side,
    /// Position along the side: k on west/east, i on south/north.
    pub index: usize,
    /// The cell (i, k) the face belongs to.
    pub cell: (usize, usize),
    /// Face area [m^2] (per metre of depth on a planar grid: [m]).
    pub area: f64,
}

/// The grid's wall faces in the canonical order: west (k = 0..nz), east
/// (k), south (i = 0..nx), north (i), for the sides that are walls (the order
/// of the electrostatics unit's `e_wall_*` outputs, side by side).
pub fn wall_faces(grid: &Grid) -> Vec<WallFace> {
    let (nx, nz) = (grid.nx(), grid.nz());
    let mut faces = Vec::new();
    for side in [Side::West, Side::East, Side::South, Side::North] {
        if grid.boundaries().get(side) != BoundaryKind::Wall {
            continue;
        }
        let n = match side {
            Side::West | Side::East => nz,
            Side::South | Side::North => nx,
        };
        for index in 0..n {
            let (cell, area) = match side {
                Side::West => ((0, index), grid.x_face_area(0, index)),
                Side::East => ((nx - 1, index), grid.x_face_area(nx, index)),
                Side::South => ((index, 0), grid.z_face_area(index)),
                Side::North => ((index, nz - 1), grid.z_face_area(index)),
            };
            faces.push(WallFace {
                side,
                index,
                cell,
                area,
            });
        }
    }
    faces
}

/// The canonical position of the wall face on `side` at `index` (see [`wall_faces`]).
fn wall_face_position(grid: &Grid, side: Side, index: usize) -> usize {
    let mut offset = 0;
    for s in [Side::West, Side::East, Side::South, Side::North] {
        if s == side {
            return offset + index;
        }
        if grid.boundaries().get(s) == BoundaryKind::Wall {
            offset += match s {
                Side::West | Side::East => grid.nz(),
                Side::South | Side::North => grid.nx(),
            };
        }
    }
    offset + index
}

/// Per-wall-face values of one step, in the order of [`wall_faces`].
#[derive(Debug, Clone, Copy)]
pub struct WallFaceInputs<'a> {
    /// chi_eq of each face [C/kg], e.g. moved by the wall's own charge
    /// sigma_wall (physics.md 3.2-3.3); replaces the boundary's chi_eq.
    pub chi_eq: &'a [f64],
    /// false: the face takes no charge this step (k = 0), e.g. where charging
    /// is capped at air breakdown.
    pub active: &'a [bool],
    /// b_f = dt dchi_eq/dsigma_wall [m^2 s/kg] of a wall whose own charge
    /// follows the flux, sigma' = sigma - dt J (0: no feedback). On the
    /// branches with target chi_eq the face's chi_eq is then taken at the end
    /// of the step, chi_eq + (dchi_eq/dsigma)(sigma' - sigma), eliminated
    /// exactly: J = g (chi_eq - chi_P)/(1 + b g), g = M k_t [kg/(m^2 s)]
    /// (a lagged sigma would be unstable once b g > 2).
    pub feedback: &'a [f64],
}

/// One wall face as assembled.
#[derive(Debug, Clone, Copy)]
struct AssembledFace {
    /// Cell index.
    cell: usize,
    /// h = D/dn [m/s], or None for the direct flux.
    h: Option<f64>,
    /// Charging velocity k [m/s].
    k: f64,
    /// The face's chi_eq [C/kg].
    chi_eq: f64,
    /// Canonical position (see [`wall_faces`]).
    position: usize,
    /// Conductance G_w [kg/s] and target [C/kg] of the branch used.
    conductance: f64,
    target: f64,
    /// Face area [m^2].
    area: f64,
}

/// Re-solves of one step allowed while the 5.14 branches settle.
const MAX_BRANCH_ITERATIONS: usize = 100;

/// The assembled system of one step and what the report needs.
struct Assembly {
    sys: FivePointSystem,
    /// Per cell: sum of wall conductances G_w [kg/s] and of G_w chi_target [C/s].
    wall_g: Vec<f64>,
    wall_gt: Vec<f64>,
    /// Per cell: outlet outflow coefficient [kg/s].
    outlet: Vec<f64>,
    /// Per cell: the discrete solid continuity residual R_P [kg/s].
    residual_r: Vec<f64>,
    /// The wall faces in assembly order.
    wall_faces: Vec<AssembledFace>,
    /// The branch each wall face used (see [`WallChargeBoundary::inhibited`]).
    inhibited: Vec<bool>,
}

/// The implicit charge transport operator on one grid.
#[derive(Debug, Clone)]
pub struct ChargeTransport {
    grid: Grid,
    config: ChargeTransportConfig,
    lu: SparseLu,
}

/// Distance-weighted harmonic mean of two non-negative values (0 if either is 0).
fn harmonic(d_a: f64, a: f64, d_b: f64, b: f64) -> f64 {
    if a <= 0.0 || b <= 0.0 {
        0.0
    } else {
        (d_a + d_b) / (d_a / a + d_b / b)
    }
}

impl ChargeTransport {
    /// A transport operator on `grid` with `config`.
    pub fn new(grid: Grid, config: ChargeTransportConfig) -> Result<Self> {
        Self::check_config(&config)?;
        Ok(Self {
            grid,
            config,
            lu: SparseLu::default(),
        })
    }

    fn check_config(config: &ChargeTransportConfig) -> Result<()> {
        config.wall.validate()?;
        positive("min_mass_concentration", config.min_mass_concentration)?;
        positive("max_relative_residual", config.max_relative_residual)?;
        Ok(())
    }

    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The configuration.
    pub fn config(&self) -> &ChargeTransportConfig {
        &self.config
    }

    /// Replaces the configuration (e.g. a new chi_eq or chi_wall).
    pub fn set_config(&mut self, config: ChargeTransportConfig) -> Result<()> {
        Self::check_config(&config)?;
        self.config = config;
        Ok(())
    }

    fn check_inputs(&self, chi: &Field, inputs: &TransportInputs) -> Result<()> {
        let g = &self.grid;
        chi.check_on(g, Location::Cell, "charge per mass chi")?;
        chi.check_finite("charge per mass chi")?;
        for (f, loc, name) in [
            (
                inputs.mass_concentration_old,
                Location::Cell,
                "mass concentration (old)",
            ),
            (
                inputs.mass_concentration_new,
                Location::Cell,
                "mass concentration (new)",
            ),
            (
                inputs.velocity_x,
                Location::FaceX,
                "solid velocity on x-faces",
            ),
            (
                inputs.velocity_z,
                Location::FaceZ,
                "solid velocity on z-faces",
            ),
            (inputs.dispersion, Location::Cell, "dispersion coefficient"),
            (
                inputs.granular_temperature,
                Location::Cell,
                "granular temperature",
            ),
        ] {
            f.check_on(g, loc, name)?;
            f.check_finite(name)?;
        }
        for (f, name) in [
            (inputs.mass_concentration_old, "mass_concentration"),
            (inputs.mass_concentration_new, "mass_concentration"),
            (inputs.dispersion, "dispersion"),
            (inputs.granular_temperature, "granular_temperature"),
        ] {
            if let Some(v) = f.as_slice().iter().find(|v| **v < 0.0) {
                non_negative(name, *v)?;
            }
        }
        Ok(())
    }

    /// Advances chi [C/kg] (a Cell field) by one backward-Euler step of `dt` [s].
    pub fn step(
        &mut self,
        chi: &mut Field,
        inputs: &TransportInputs,
        dt: f64,
    ) -> Result<TransportStepReport> {
        self.step_with_walls(chi, inputs, dt, None)
            .map(|(report, _)| report)
    }

    /// [`Self::step`] with per-face wall values (`walls`, None: the
    /// boundary's chi_eq on every face, all active); also returns the charge
    /// flux into the solids J_w [C/(m^2 s)] of each wall face over the step,
    /// in the order of [`wall_faces`] (J_w A_w dt summed is the report's
    /// `wall_charge_in`).
    pub fn step_with_walls(
        &mut self,
        chi: &mut Field,
        inputs: &TransportInputs,
        dt: f64,
        walls: Option<&WallFaceInputs>,
    ) -> Result<(TransportStepReport, Vec<f64>)> {
        let dt = positive("dt", dt)?;
        self.check_inputs(chi, inputs)?;
        let n_faces = wall_faces(&self.grid).len();
        if let Some(w) = walls {
            if w.chi_eq.len() != n_faces || w.active.len() != n_faces || w.feedback.len() != n_faces
            {
                return Err(TribochargingError::OutOfValidity(format!(
                    "per-face wall values: {} chi_eq, {} flags and {} feedbacks for {n_faces} wall faces",
                    w.chi_eq.len(),
                    w.active.len(),
                    w.feedback.len()
                )));
            }
            if let Some(b) = w.feedback.iter().find(|b| !(b.is_finite() && **b >= 0.0)) {
                non_negative("wall charge feedback", *b)?;
            }
            for (face, &c) in w.chi_eq.iter().enumerate() {
                self.config.wall.check_face_chi_eq(face, c)?;
            }
        }
        let cfg = self.config;
        // Branches of 5.14 first from the old charge, then from the solution
        // until they settle (plain and 5.15: one solve).
        let mut a = self.assemble(chi, inputs, dt, None, walls)?;
        let mut resolves = 0;
        let (x, rel) = loop {
            let (x, rel) = self
                .lu
                .solve(&a.sys)
                .map_err(|e| TribochargingError::LinearSolve(e.to_string()))?;
            if rel.is_nan() || rel > cfg.max_relative_residual {
                return Err(TribochargingError::LinearSolve(format!(
                    "charge transport: relative residual {rel:e} above {:e}",
                    cfg.max_relative_residual
                )));
            }
            let next: Vec<bool> = a
                .wall_faces
                .iter()
                .zip(&a.inhibited)
                .map(|(f, &current)| cfg.wall.next_branch(f.h, f.k, x[f.cell], f.chi_eq, current))
                .collect();
            if next == a.inhibited {
                break (x, rel);
            }
            resolves += 1;
            if resolves > MAX_BRANCH_ITERATIONS {
                return Err(TribochargingError::LinearSolve(format!(
                    "charge transport: the eq. 5.14 wall-flux branches did not settle in {MAX_BRANCH_ITERATIONS} re-solves"
                )));
            }
            a = self.assemble(chi, inputs, dt, Some(&next), walls)?;
        };
        let g = &self.grid;
        let (nx, nz) = (g.nx(), g.nz());
        let floor = cfg.min_mass_concentration;
        let m_old = |i, k| inputs.mass_concentration_old.at(i, k).max(floor);
        let m_new = |i, k| inputs.mass_concentration_new.at(i, k).max(floor);
        let Assembly {
            wall_g,
            wall_gt,
            outlet,
            residual_r,
            wall_faces: assembled_faces,
            ..
        } = a;
        let mut face_flux = vec![0.0; n_faces];
        for f in &assembled_faces {
            face_flux[f.position] = f.conductance * (f.target - x[f.cell]) / f.area;
        }
        let mut report = TransportStepReport {
            charge_before: 0.0,
            charge_after: 0.0,
            wall_charge_in: 0.0,
            outlet_charge_out: 0.0,
            continuity_source: 0.0,
            relative_residual: rel,
        };
        for k in 0..nz {
            for i in 0..nx {
                let p = g.idx(i, k);
                let vol = g.cell_volume(i, k);
                report.charge_before += m_old(i, k) * chi.at(i, k) * vol;
                report.charge_after += m_new(i, k) * x[p] * vol;
                report.wall_charge_in += dt * (wall_gt[p] - wall_g[p] * x[p]);
                report.outlet_charge_out += dt * outlet[p] * x[p];
                if cfg.advection_form == AdvectionForm::ContinuityCorrected {
                    report.continuity_source += dt * residual_r[p] * x[p];
                }
            }
        }
        chi.as_mut_slice().copy_from_slice(&x);
        Ok((report, face_flux))
    }

    /// Assembles the backward-Euler system of one step; `branches` gives the
    /// 5.14 branch of each wall face (in assembly order), None chooses them
    /// from the old charge; `walls` the per-face values (None: the
    /// boundary's chi_eq, every face active).
    fn assemble(
        &self,
        chi: &Field,
        inputs: &TransportInputs,
        dt: f64,
        branches: Option<&[bool]>,
        walls: Option<&WallFaceInputs>,
    ) -> Result<Assembly> {
        let g = &self.grid;
        let (nx, nz) = (g.nx(), g.nz());
        let cfg = self.config;
        let floor = cfg.min_mass_concentration;
        let m_old = |i, k| inputs.mass_concentration_old.at(i, k).max(floor);
        let m_new = |i, k| inputs.mass_concentration_new.at(i, k).max(floor);
        let m_actual = |i, k| inputs.mass_concentration_new.at(i, k);
        let md = |i, k| m_actual(i, k) * inputs.dispersion.at(i, k);

        // Face mass fluxes [kg/(m^2 s)], positive along +x / +z; zero on every
        // boundary face except the outflow through an outlet.
        let mut flux_x = Field::zeros(g, Location::FaceX);
        let mut flux_z = Field::zeros(g, Location::FaceZ);
        for k in 0..nz {
            for i in 0..=nx {
                let u = inputs.velocity_x.at(i, k);
                let f = if i > 0 && i < nx {
                    u * if u > 0.0 {
                        m_actual(i - 1, k)
                    } else {
                        m_actual(i, k)
                    }
                } else if i == 0 && g.boundaries().get(Side::West) == BoundaryKind::Outlet {
                    u.min(0.0) * m_actual(0, k)
                } else if i == nx && g.boundaries().get(Side::East) == BoundaryKind::Outlet {
                    u.max(0.0) * m_actual(nx - 1, k)
                } else {
                    0.0
                };
                *flux_x.at_mut(i, k) = f;
            }
        }
        for k in 0..=nz {
            for i in 0..nx {
                let u = inputs.velocity_z.at(i, k);
                let f = if k > 0 && k < nz {
                    u * if u > 0.0 {
                        m_actual(i, k - 1)
                    } else {
                        m_actual(i, k)
                    }
                } else if k == 0 && g.boundaries().get(Side::South) == BoundaryKind::Outlet {
                    u.min(0.0) * m_actual(i, 0)
                } else if k == nz && g.boundaries().get(Side::North) == BoundaryKind::Outlet {
                    u.max(0.0) * m_actual(i, nz - 1)
                } else {
                    0.0
                };
                *flux_z.at_mut(i, k) = f;
            }
        }

        let mut sys = FivePointSystem::zeros(nx, nz);
        // Per cell: wall conductance sum G_w and sum G_w chi_target, outlet outflow coefficient.
        let mut wall_g = vec![0.0; nx * nz];
        let mut wall_gt = vec![0.0; nx * nz];
        let mut outlet = vec![0.0; nx * nz];
        let mut residual_r = vec![0.0; nx * nz];
        let mut wall_faces = Vec::new();
        let mut inhibited = Vec::new();
        for k in 0..nz {
            for i in 0..nx {
                let p = g.idx(i, k);
                let vol = g.cell_volume(i, k);
                let mut t_sum = 0.0; // sum of diffusion transmissibilities
                let mut out_interior = 0.0; // sum of interior outflows F_f A_f > 0
                let mut in_interior = 0.0; // sum of interior inflows -F_f A_f > 0
                let mut net_out = 0.0; // sum_f F_f A_f, outward, all faces

                // (outward mass flux, face area, neighbour slot, side, has a neighbour)
                let faces = [
                    (
                        -flux_x.at(i, k),
                        g.x_face_area(i, k),
                        0usize,
                        Side::West,
                        i > 0,
                    ),
                    (
                        flux_x.at(i + 1, k),
                        g.x_face_area(i + 1, k),
                        1,
                        Side::East,
                        i + 1 < nx,
                    ),
                    (-flux_z.at(i, k), g.z_face_area(i), 2, Side::South, k > 0),
                    (
                        flux_z.at(i, k + 1),
                        g.z_face_area(i),
                        3,
                        Side::North,
                        k + 1 < nz,
                    ),
                ];
                for (f_out, area, slot, side, interior) in faces {
                    let mass_out = f_out * area;
                    net_out += mass_out;
                    if interior {
                        let (ni, nk, dist, d_p, d_n) = match side {
                            Side::West => (
                                i - 1,
                                k,
                                g.x_face_distance(i),
                                g.xc(i) - g.x_faces()[i],
                                g.x_faces()[i] - g.xc(i - 1),
                            ),
                            Side::East => (
                                i + 1,
                                k,
                                g.x_face_distance(i + 1),
                                g.x_faces()[i + 1] - g.xc(i),
                                g.xc(i + 1) - g.x_faces()[i + 1],
                            ),
                            Side::South => (
                                i,
                                k - 1,
                                g.z_face_distance(k),
                                g.zc(k) - g.z_faces()[k],
                                g.z_faces()[k] - g.zc(k - 1),
                            ),
                            Side::North => (
                                i,
                                k + 1,
                                g.z_face_distance(k + 1),
                                g.z_faces()[k + 1] - g.zc(k),
                                g.zc(k + 1) - g.z_faces()[k + 1],
                            ),
                        };
                        let t = harmonic(d_p, md(i, k), d_n, md(ni, nk)) * area / dist;
                        let out = mass_out.max(0.0);
                        let inn = (-mass_out).max(0.0);
                        t_sum += t;
                        out_interior += out;
                        in_interior += inn;
                        let off = -(t + inn);
                        match slot {
                            0 => sys.west[p] = off,
                            1 => sys.east[p] = off,
                            2 => sys.south[p] = off,
                            _ => sys.north[p] = off,
                        }
                    } else {
                        match g.boundaries().get(side) {
                            BoundaryKind::Wall => {
                                let (dn, along) = match side {
                                    Side::West => (g.x_face_distance(0), k),
                                    Side::East => (g.x_face_distance(nx), k),
                                    Side::South => (g.z_face_distance(0), i),
                                    Side::North => (g.z_face_distance(nz), i),
                                };
                                let position = wall_face_position(g, side, along);
                                let (chi_eq, active, feedback) = match walls {
                                    Some(w) => (
                                        w.chi_eq[position],
                                        w.active[position],
                                        w.feedback[position],
                                    ),
                                    None => (cfg.wall.chi_eq, true, 0.0),
                                };
                                let theta = inputs.granular_temperature.at(i, k);
                                let k_wall = if active {
                                    cfg.wall.charging_velocity(theta)?
                                } else {
                                    0.0
                                };
                                let h = match cfg.wall_flux_form {
                                    WallFluxForm::DirectFlux => None,
                                    WallFluxForm::Robin => Some(inputs.dispersion.at(i, k) / dn),
                                };
                                let inh = match branches {
                                    Some(b) => b[wall_faces.len()],
                                    None => cfg.wall.inhibited(h, k_wall, chi.at(i, k), chi_eq),
                                };
                                inhibited.push(inh);
                                let (rate, target) = cfg.wall.rate_and_target(k_wall, inh, chi_eq);
                                let kt = match h {
                                    None => rate,
                                    Some(h) if h + rate > 0.0 => h * rate / (h + rate),
                                    Some(_) => 0.0,
                                };
                                let g_face = m_actual(i, k) * kt;
                                let g_face = if inh {
                                    g_face
                                } else {
                                    g_face / (1.0 + feedback * g_face)
                                };
                                let gw = area * g_face;
                                wall_faces.push(AssembledFace {
                                    cell: p,
                                    h,
                                    k: k_wall,
                                    chi_eq,
                                    position,
                                    conductance: gw,
                                    target,
                                    area,
                                });
                                wall_g[p] += gw;
                                wall_gt[p] += gw * target;
                            }
                            BoundaryKind::Outlet => {
                                // Only outflow was kept in the face flux.
                                outlet[p] += mass_out.max(0.0);
                            }
                            _ => {}
                        }
                    }
                }
                let r = (m_new(i, k) - m_old(i, k)) * vol / dt + net_out;
                residual_r[p] = r;
                sys.diag[p] = match cfg.advection_form {
                    AdvectionForm::Conservative => {
                        m_new(i, k) * vol / dt + out_interior + outlet[p] + t_sum + wall_g[p]
                    }
                    // (Conservative diagonal) - R_P = M V/dt + sum of inflows + T + G_w,
                    // written without the cancellation.
                    AdvectionForm::ContinuityCorrected => {
                        m_old(i, k) * vol / dt + in_interior + t_sum + wall_g[p]
                    }
                };
                sys.rhs[p] = m_old(i, k) * vol / dt * chi.at(i, k) + wall_gt[p];
            }
        }
        Ok(Assembly {
            sys,
            wall_g,
            wall_gt,
            outlet,
            residual_r,
            wall_faces,
            inhibited,
        })
    }
}
