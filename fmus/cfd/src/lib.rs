//! FMI 3.0 Co-Simulation FMU of the two-fluid CFD unit: a thin shell over
//! [`solver::two_fluid::TwoFluidModel`] (physics.md sec. 1).
//!
//! One gas and `n_phases` (1..=3) solid phases on a staggered 2-D grid,
//! planar or axisymmetric r-z, as a bubbling-bed column (inlet south, outlet
//! north) or a closed box. `do_step(t, dt)` advances exactly to `t + dt` with
//! as many internal CFD steps as the model's own Courant policy needs; a
//! model failure is an error (`StepFailed`, the state is left as it was
//! before the step), never a silent continuation.
//!
//! Arrays are row-major `[phase][k][i]` with `i` (x or r) fastest, matching
//! the model's and the electrostatics unit's cell order. The Lorentz force
//! inputs `f_es_x`, `f_es_z` [N/m3] are cell-centred, exactly as the
//! electrostatics unit outputs them; the shell interpolates them to the
//! velocity faces (mean of the two neighbouring cells; a boundary face takes
//! its one cell).
//!
//! Face velocities: `u_face[s, k, i]` is the x-face on the west side of
//! cell (i, k) and `u_face_east[s, k]` the east boundary face of row k;
//! `w_face[s, k, i]` the z-face below cell (i, k) and `w_face_north[s, i]`
//! the top face of column i (so the full staggered field is there without
//! an `nx + 1` dimension).
//!
//! Bubbling triggers (cases.md scene A): `noise` multiplies the initial a_s
//! of every cell by `1 + noise * r`, r uniform in [-1, 1) from a SplitMix64
//! stream seeded with `seed` (default 1; the r of cell c is the c-th draw,
//! phase by phase), so a run is reproducible bit for bit; `jet_factor`
//! multiplies the inlet velocity over the faces whose centres lie in
//! `[jet_start, jet_start + jet_width)` (fractions of the distributor width,
//! default 0.25 .. 0.35: off-centre, 10 % of the distributor).
//!
//! The library is an rlib (tests and the orchestrator's native backend use
//! [`CfdUnit`] directly); the FMU's shared library is the `cfd_fmu` cdylib
//! example, which holds the only `export_fmu!` call.

use fmu_glue::state_bytes::{StateReader, StateWriter};
use fmu_glue::{
    Causality, CoSimUnit, Dimension, Scenario, Start, StepReport, UnitError, UnitInfo, ValueRef,
    VarType, Variable,
};
use solver::two_fluid::{
    FrictionModel, GranularTemperatureModel, InitialState, Inlet, SolidPhase, TwoFluidConfig,
    TwoFluidModel,
};
use solver::{Boundaries, BoundaryKind, Geometry, Grid};

/// Value references.
pub mod vr {
    use fmu_glue::ValueRef;
    pub const TIME: ValueRef = 0;
    pub const NX: ValueRef = 1;
    pub const NZ: ValueRef = 2;
    pub const N_PHASES: ValueRef = 3;
    pub const SEED: ValueRef = 4;
    pub const MAX_OUTER: ValueRef = 5;
    pub const LX: ValueRef = 10;
    pub const LZ: ValueRef = 11;
    pub const GRAVITY: ValueRef = 12;
    pub const U0: ValueRef = 13;
    pub const GAS_DENSITY: ValueRef = 14;
    pub const GAS_VISCOSITY: ValueRef = 15;
    pub const ALPHA_MAX: ValueRef = 16;
    pub const FRICTION_ONSET: ValueRef = 17;
    pub const COURANT_TARGET: ValueRef = 18;
    pub const DT_MAX: ValueRef = 19;
    pub const THETA0: ValueRef = 20;
    pub const NOISE: ValueRef = 21;
    pub const JET_FACTOR: ValueRef = 22;
    pub const JET_START: ValueRef = 23;
    pub const JET_WIDTH: ValueRef = 24;
    pub const AXISYMMETRIC: ValueRef = 25;
    pub const CLOSED: ValueRef = 26;
    pub const HALVES: ValueRef = 27;
    pub const OUTER_TOLERANCE: ValueRef = 28;
    pub const THETA_TOLERANCE: ValueRef = 29;
    pub const DENSITY: ValueRef = 30;
    pub const DIAMETER: ValueRef = 31;
    pub const RESTITUTION: ValueRef = 32;
    pub const ALPHA_INIT: ValueRef = 33;
    pub const BED_HEIGHT_INIT: ValueRef = 34;
    pub const CHARGE: ValueRef = 35;
    pub const GAS_COURANT_TARGET: ValueRef = 36;
    pub const ALGEBRAIC_THETA: ValueRef = 37;
    pub const F_ES_X: ValueRef = 40;
    pub const F_ES_Z: ValueRef = 41;
    pub const ALPHA_S: ValueRef = 50;
    pub const U_S: ValueRef = 51;
    pub const W_S: ValueRef = 52;
    pub const U_FACE: ValueRef = 53;
    pub const U_FACE_EAST: ValueRef = 54;
    pub const W_FACE: ValueRef = 55;
    pub const W_FACE_NORTH: ValueRef = 56;
    pub const THETA: ValueRef = 57;
    pub const Q_S: ValueRef = 58;
    pub const ALPHA_G: ValueRef = 60;
    pub const U_G: ValueRef = 61;
    pub const W_G: ValueRef = 62;
    pub const PRESSURE: ValueRef = 63;
    pub const PRESSURE_DROP: ValueRef = 70;
    pub const PRESSURE_DROP_TAP: ValueRef = 71;
    pub const BED_HEIGHT: ValueRef = 72;
    pub const MAX_STABLE_STEP: ValueRef = 73;
    pub const MASS: ValueRef = 74;
    pub const MASS_ERROR: ValueRef = 75;
    pub const ALPHA_S_MIN: ValueRef = 76;
    pub const ALPHA_S_MAX: ValueRef = 77;
    pub const ALPHA_TOTAL_MAX: ValueRef = 78;
    pub const DT: ValueRef = 79;
    pub const COURANT: ValueRef = 80;
    pub const OUTER_ITERATIONS: ValueRef = 81;
    pub const REJECTED_STEPS: ValueRef = 82;
    pub const CFD_STEPS: ValueRef = 83;
    pub const ALPHA_VARIANCE: ValueRef = 84;
    pub const BUBBLE_COUNT: ValueRef = 85;
    pub const MIXTURE_RESIDUAL: ValueRef = 86;
}

/// Default cells in x (or r).
pub const DEFAULT_NX: u64 = 10;
/// Default cells in z.
pub const DEFAULT_NZ: u64 = 40;
/// Default number of solid phases.
pub const DEFAULT_N_PHASES: u64 = 1;
/// Height of the first pressure tap (cases.md: z = 3 cm) [m].
pub const TAP_HEIGHT: f64 = 0.03;

const MAX_CELLS_PER_SIDE: u64 = 4096;
const MAX_PHASES: u64 = 3;

/// Per-phase material and initial-state parameters (length n_phases).
#[derive(Debug, Clone, PartialEq)]
struct Phases {
    density: Vec<f64>,
    diameter: Vec<f64>,
    restitution: Vec<f64>,
    alpha_init: Vec<f64>,
    bed_height: Vec<f64>,
    charge: Vec<f64>,
}

impl Phases {
    fn defaults(n: usize) -> Self {
        let m = SolidPhase::mgb();
        Self {
            density: vec![m.density; n],
            diameter: vec![m.diameter; n],
            restitution: vec![m.restitution; n],
            alpha_init: vec![0.4164 / n as f64; n],
            bed_height: vec![0.247; n],
            charge: vec![0.0; n],
        }
    }
}

/// The last accepted CFD step (kept in the shell so it survives a restore).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct LastStep {
    dt: f64,
    courant: f64,
    outer_iterations: f64,
    mixture_residual: f64,
}

/// The two-fluid CFD unit behind the FMI interface.
pub struct CfdUnit {
    nx: u64,
    nz: u64,
    n_phases: u64,
    seed: u64,
    max_outer: u64,
    outer_tolerance: f64,
    theta_tolerance: f64,
    lx: f64,
    lz: f64,
    gravity: f64,
    u0: f64,
    gas_density: f64,
    gas_viscosity: f64,
    alpha_max: f64,
    friction_onset: f64,
    courant_target: f64,
    /// Target Courant number of the gas (accuracy only, never a rejection) [-].
    gas_courant_target: f64,
    dt_max: f64,
    theta0: f64,
    noise: f64,
    jet_factor: f64,
    jet_start: f64,
    jet_width: f64,
    axisymmetric: bool,
    /// Local-equilibrium (algebraic) Theta instead of its transport equation.
    algebraic_theta: bool,
    closed: bool,
    halves: bool,
    phases: Phases,
    /// Cell-centred Lorentz force per phase [N/m3].
    f_es_x: Vec<f64>,
    f_es_z: Vec<f64>,
    /// Whether the structural parameters are fixed (initialization entered).
    configured: bool,
    /// Start time of the run [s] (the model's clock counts from it).
    t0: f64,
    model: Option<TwoFluidModel>,
    last: LastStep,
}

impl Default for CfdUnit {
    fn default() -> Self {
        let cfg = TwoFluidConfig::bubbling_bed();
        let n = DEFAULT_N_PHASES as usize;
        let cells = (DEFAULT_NX * DEFAULT_NZ) as usize * n;
        Self {
            nx: DEFAULT_NX,
            nz: DEFAULT_NZ,
            n_phases: DEFAULT_N_PHASES,
            seed: 1,
            max_outer: cfg.outer.max_iterations as u64,
            outer_tolerance: cfg.outer.tolerance,
            theta_tolerance: cfg.outer.theta_tolerance,
            lx: 0.1,
            lz: 0.5,
            gravity: cfg.gravity,
            u0: cfg
                .inlet
                .as_ref()
                .map_or(0.1417, |i| i.superficial_velocity),
            gas_density: cfg.gas.density,
            gas_viscosity: cfg.gas.viscosity,
            alpha_max: cfg.alpha_max,
            friction_onset: cfg.friction.onset().unwrap_or(0.5),
            courant_target: cfg.time_step.courant_target,
            gas_courant_target: cfg.time_step.gas_courant_target,
            dt_max: cfg.time_step.dt_max,
            theta0: 1e-4,
            noise: 0.0,
            jet_factor: 1.0,
            jet_start: 0.25,
            jet_width: 0.1,
            axisymmetric: false,
            algebraic_theta: false,
            closed: false,
            halves: false,
            phases: Phases::defaults(n),
            f_es_x: vec![0.0; cells],
            f_es_z: vec![0.0; cells],
            configured: false,
            t0: 0.0,
            model: None,
            last: LastStep::default(),
        }
    }
}

fn invalid(name: &str, reason: impl Into<String>) -> UnitError {
    UnitError::InvalidValue {
        name: name.into(),
        reason: reason.into(),
    }
}

fn scalar(vr: ValueRef, name: &str, v: &[f64]) -> Result<f64, UnitError> {
    match v {
        [x] if x.is_finite() => Ok(*x),
        [x] => Err(invalid(name, format!("{x} must be finite"))),
        _ => Err(UnitError::WrongLength {
            name: name.into(),
            vr,
            expected: 1,
            got: v.len(),
        }),
    }
}

fn copy_out(vr: ValueRef, name: &str, src: &[f64], out: &mut [f64]) -> Result<(), UnitError> {
    if src.len() != out.len() {
        return Err(UnitError::WrongLength {
            name: name.into(),
            vr,
            expected: src.len(),
            got: out.len(),
        });
    }
    out.copy_from_slice(src);
    Ok(())
}

/// Cell-centred values of one phase interpolated to the x-faces ((nx+1) nz)
/// and z-faces (nx (nz+1)).
fn cells_to_faces(nx: usize, nz: usize, fx: &[f64], fz: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut ux = vec![0.0; (nx + 1) * nz];
    for k in 0..nz {
        for i in 0..=nx {
            let l = if i > 0 {
                Some(fx[k * nx + i - 1])
            } else {
                None
            };
            let r = if i < nx { Some(fx[k * nx + i]) } else { None };
            ux[k * (nx + 1) + i] = match (l, r) {
                (Some(a), Some(b)) => 0.5 * (a + b),
                (Some(a), None) | (None, Some(a)) => a,
                (None, None) => 0.0,
            };
        }
    }
    let mut uz = vec![0.0; nx * (nz + 1)];
    for k in 0..=nz {
        for i in 0..nx {
            let b = if k > 0 {
                Some(fz[(k - 1) * nx + i])
            } else {
                None
            };
            let t = if k < nz { Some(fz[k * nx + i]) } else { None };
            uz[k * nx + i] = match (b, t) {
                (Some(a), Some(c)) => 0.5 * (a + c),
                (Some(a), None) | (None, Some(a)) => a,
                (None, None) => 0.0,
            };
        }
    }
    (ux, uz)
}

impl CfdUnit {
    fn cells(&self) -> usize {
        (self.nx * self.nz) as usize
    }
    fn n(&self) -> usize {
        self.n_phases as usize
    }
    fn phase_cells(&self) -> usize {
        self.cells() * self.n()
    }
    /// Resizes the Lorentz-force inputs to the current sizes, fallibly (the
    /// glue has checked the memory budget; a failed allocation is still an
    /// error, never an abort).
    fn resize(&mut self) -> Result<(), UnitError> {
        let n = self.phase_cells();
        let fail = |m: String| invalid("f_es_x, f_es_z", m);
        self.f_es_x = Vec::new();
        self.f_es_z = Vec::new();
        self.f_es_x = fmu_glue::memory_budget::zeroed("f_es_x", n).map_err(fail)?;
        self.f_es_z = fmu_glue::memory_budget::zeroed("f_es_z", n).map_err(fail)?;
        self.phases = Phases::defaults(self.n());
        Ok(())
    }
    fn model(&self) -> Result<&TwoFluidModel, UnitError> {
        self.model.as_ref().ok_or_else(|| {
            UnitError::NotAllowed("outputs are available after exitInitializationMode".into())
        })
    }

    /// The grid the scene's parameters describe.
    pub fn grid(&self) -> Result<Grid, UnitError> {
        let (geometry, boundaries) = match (self.axisymmetric, self.closed) {
            (false, false) => (Geometry::Planar, Boundaries::column()),
            (false, true) => (Geometry::Planar, Boundaries::closed_box()),
            (true, false) => (Geometry::Axisymmetric, Boundaries::axisymmetric_column()),
            (true, true) => (
                Geometry::Axisymmetric,
                Boundaries {
                    west: BoundaryKind::Axis,
                    ..Boundaries::closed_box()
                },
            ),
        };
        Grid::uniform(
            geometry,
            self.nx as usize,
            self.nz as usize,
            self.lx,
            self.lz,
            boundaries,
        )
        .map_err(|e| invalid("nx/nz/lx/lz", e.to_string()))
    }

    /// The model configuration the parameters describe.
    pub fn config(&self) -> TwoFluidConfig {
        let mut cfg = TwoFluidConfig::bubbling_bed();
        cfg.gas.density = self.gas_density;
        cfg.gas.viscosity = self.gas_viscosity;
        let p = &self.phases;
        cfg.solids = (0..self.n())
            .map(|s| SolidPhase {
                name: format!("solid{s}"),
                density: p.density[s],
                diameter: p.diameter[s],
                restitution: p.restitution[s],
            })
            .collect();
        cfg.alpha_max = self.alpha_max;
        cfg.gravity = self.gravity;
        if let FrictionModel::JohnsonJackson { alpha_min, .. } = &mut cfg.friction {
            *alpha_min = self.friction_onset;
        }
        cfg.time_step.courant_target = self.courant_target;
        cfg.time_step.gas_courant_target = self.gas_courant_target;
        if self.algebraic_theta {
            cfg.granular_temperature = GranularTemperatureModel::Algebraic;
        }
        cfg.outer.max_iterations = self.max_outer as usize;
        cfg.outer.tolerance = self.outer_tolerance;
        cfg.outer.theta_tolerance = self.theta_tolerance;
        cfg.time_step.dt_max = self.dt_max;
        cfg.time_step.dt_initial = cfg.time_step.dt_initial.min(self.dt_max);
        cfg.inlet = if self.closed {
            None
        } else {
            let nx = self.nx as usize;
            Some(if self.jet_factor != 1.0 {
                Inlet::with_jet(self.u0, nx, self.jet_start, self.jet_width, self.jet_factor)
            } else {
                Inlet {
                    superficial_velocity: self.u0,
                    profile: None,
                }
            })
        };
        cfg
    }

    /// The initial state the parameters describe (layers or halves, seeded noise).
    pub fn initial_state(&self, grid: &Grid) -> InitialState {
        let (nx, nz) = (grid.nx(), grid.nz());
        let p = &self.phases;
        let alpha_s = (0..self.n())
            .map(|s| {
                (0..nx * nz)
                    .map(|c| {
                        let (i, k) = (c % nx, c / nx);
                        let half_ok = !self.halves
                            || s >= 2
                            || (s == 0 && 2 * i < nx)
                            || (s == 1 && 2 * i >= nx);
                        // The surface row is filled in part, so the inventory
                        // is exactly alpha_init * bed_height per area.
                        let fill = InitialState::fill_fraction(grid, k, p.bed_height[s]);
                        if half_ok {
                            p.alpha_init[s] * fill
                        } else {
                            0.0
                        }
                    })
                    .collect()
            })
            .collect();
        InitialState {
            alpha_s,
            theta: vec![vec![self.theta0; nx * nz]; self.n()],
        }
        .with_noise(self.seed, self.noise)
    }

    /// Checks the scalar parameters, naming the key.
    fn check_scalars(&self) -> Result<(), UnitError> {
        let pos = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(invalid(name, format!("{v} must be finite and > 0")))
            }
        };
        pos("lx", self.lx)?;
        pos("lz", self.lz)?;
        pos("gas_density", self.gas_density)?;
        pos("gas_viscosity", self.gas_viscosity)?;
        pos("courant_target", self.courant_target)?;
        pos("gas_courant_target", self.gas_courant_target)?;
        pos("dt_max", self.dt_max)?;
        pos("outer_tolerance", self.outer_tolerance)?;
        pos("theta_tolerance", self.theta_tolerance)?;
        if self.max_outer == 0 || self.max_outer > 1000 {
            return Err(invalid(
                "max_outer_iterations",
                format!("{} must be in 1..=1000", self.max_outer),
            ));
        }
        if self.gravity < 0.0 {
            return Err(invalid("gravity", format!("{} must be >= 0", self.gravity)));
        }
        if self.u0 < 0.0 {
            return Err(invalid("U0", format!("{} must be >= 0", self.u0)));
        }
        if !(self.alpha_max > 0.0 && self.alpha_max < 1.0) {
            return Err(invalid(
                "alpha_max",
                format!("{} must lie in (0, 1)", self.alpha_max),
            ));
        }
        if !(self.friction_onset > 0.0 && self.friction_onset < self.alpha_max) {
            return Err(invalid(
                "friction_onset",
                format!(
                    "{} must lie in (0, alpha_max = {})",
                    self.friction_onset, self.alpha_max
                ),
            ));
        }
        if self.theta0 < 0.0 {
            return Err(invalid("theta0", format!("{} must be >= 0", self.theta0)));
        }
        if !(0.0..1.0).contains(&self.noise) {
            return Err(invalid(
                "noise",
                format!("{} must lie in [0, 1)", self.noise),
            ));
        }
        if self.jet_factor < 0.0 {
            return Err(invalid(
                "jet_factor",
                format!("{} must be >= 0", self.jet_factor),
            ));
        }
        let jet_ok =
            (0.0..=1.0).contains(&self.jet_start) && self.jet_width > 0.0 && self.jet_width <= 1.0;
        if !jet_ok {
            return Err(invalid(
                "jet_start/jet_width",
                format!(
                    "need 0 <= jet_start <= 1 and 0 < jet_width <= 1, got {} and {}",
                    self.jet_start, self.jet_width
                ),
            ));
        }
        if self.halves && self.n_phases < 2 {
            return Err(invalid(
                "halves",
                "the left/right halves layout needs n_phases >= 2",
            ));
        }
        if self.jet_factor != 1.0 && self.closed {
            return Err(invalid("jet_factor", "a closed box has no inlet for a jet"));
        }
        self.grid().map(|_| ())
    }

    /// Checks the per-phase parameters, naming the key.
    fn check_phases(&self) -> Result<(), UnitError> {
        let pos = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(invalid(name, format!("{v} must be finite and > 0")))
            }
        };
        let p = &self.phases;
        for s in 0..self.n() {
            pos(&format!("density[{s}]"), p.density[s])?;
            pos(&format!("diameter[{s}]"), p.diameter[s])?;
            if !(p.restitution[s] > 0.0 && p.restitution[s] <= 1.0) {
                return Err(invalid(
                    &format!("restitution[{s}]"),
                    format!("{} must lie in (0, 1]", p.restitution[s]),
                ));
            }
            if p.alpha_init[s] < 0.0 {
                return Err(invalid(
                    &format!("alpha_init[{s}]"),
                    format!("{} must be >= 0", p.alpha_init[s]),
                ));
            }
            if p.bed_height[s] < 0.0 {
                return Err(invalid(
                    &format!("bed_height_init[{s}]"),
                    format!("{} must be >= 0", p.bed_height[s]),
                ));
            }
        }
        let top = p.alpha_init.iter().sum::<f64>() * (1.0 + self.noise);
        if !self.halves && top >= self.alpha_max {
            return Err(invalid(
                "alpha_init",
                format!(
                    "the phases' initial fractions sum to {top} (with noise), not below alpha_max = {}",
                    self.alpha_max
                ),
            ));
        }
        Ok(())
    }

    /// Builds the model from the parameters (exitInitializationMode).
    fn build(&mut self) -> Result<(), UnitError> {
        self.check_scalars()?;
        self.check_phases()?;
        let grid = self.grid()?;
        let init = self.initial_state(&grid);
        let model = TwoFluidModel::new(grid, self.config(), init)
            .map_err(|e| invalid("configuration", e.to_string()))?;
        self.model = Some(model);
        self.apply_forces()?;
        Ok(())
    }

    fn apply_forces(&mut self) -> Result<(), UnitError> {
        let (nx, nz, n) = (self.nx as usize, self.nz as usize, self.cells());
        let Some(model) = self.model.as_mut() else {
            return Ok(());
        };
        for s in 0..self.n_phases as usize {
            let (fx, fz) = cells_to_faces(
                nx,
                nz,
                &self.f_es_x[s * n..(s + 1) * n],
                &self.f_es_z[s * n..(s + 1) * n],
            );
            model
                .set_external_force(s, &fx, &fz)
                .map_err(|e| invalid("f_es_x/f_es_z", e.to_string()))?;
        }
        Ok(())
    }

    fn per_phase(
        &self,
        f: impl Fn(&TwoFluidModel, usize) -> Vec<f64>,
    ) -> Result<Vec<f64>, UnitError> {
        let m = self.model()?;
        Ok((0..self.n()).flat_map(|s| f(m, s)).collect())
    }

    fn phase_param(&mut self, vr: ValueRef, values: &[f64]) -> Result<(), UnitError> {
        let (name, slot) = match vr {
            vr::DENSITY => ("density", &mut self.phases.density),
            vr::DIAMETER => ("diameter", &mut self.phases.diameter),
            vr::RESTITUTION => ("restitution", &mut self.phases.restitution),
            vr::ALPHA_INIT => ("alpha_init", &mut self.phases.alpha_init),
            vr::BED_HEIGHT_INIT => ("bed_height_init", &mut self.phases.bed_height),
            _ => ("charge", &mut self.phases.charge),
        };
        let n = slot.len();
        let v: Vec<f64> = match values.len() {
            1 => vec![values[0]; n],
            l if l == n => values.to_vec(),
            l => {
                return Err(UnitError::WrongLength {
                    name: name.into(),
                    vr,
                    expected: n,
                    got: l,
                })
            }
        };
        if let Some(x) = v.iter().find(|x| !x.is_finite()) {
            return Err(invalid(name, format!("{x} must be finite")));
        }
        *slot = v;
        Ok(())
    }
}

fn boolean(vr: ValueRef, name: &str, default: bool, description: &str) -> Variable {
    let mut v = Variable::parameter(vr, name, 0.0, None, description);
    v.ty = VarType::Boolean;
    v.start = Start::Boolean(default);
    v
}

impl CoSimUnit for CfdUnit {
    /// The model's arrays (solver::two_fluid::memory::estimated_bytes) plus
    /// twice the declared input and output arrays (the unit's buffers and
    /// the values the model copies into them) [bytes].
    fn memory_need(&self, size: &dyn Fn(fmu_glue::ValueRef) -> Option<u64>) -> u64 {
        let get = |vr, current| size(vr).unwrap_or(current);
        let cells = get(vr::NX, self.nx).saturating_mul(get(vr::NZ, self.nz));
        let model =
            solver::two_fluid::memory::estimated_bytes(cells, get(vr::N_PHASES, self.n_phases));
        let io = fmu_glue::memory_budget::declared_bytes(&self.info(), size);
        model.saturating_add(io.saturating_mul(2))
    }

    fn info(&self) -> UnitInfo {
        let s = Dimension::Structural;
        let cells = vec![s(vr::NZ), s(vr::NX)];
        let pc = vec![s(vr::N_PHASES), s(vr::NZ), s(vr::NX)];
        let d = Self::default();
        let dp = &d.phases;
        let per_phase = |vr, name: &str, default: f64, unit: Option<&str>, desc: &str| {
            let mut v = Variable::parameter(vr, name, default, unit, desc);
            v.dimensions = vec![s(vr::N_PHASES)];
            v
        };
        let out = |vr, name: &str, unit: Option<&str>, dims: &Vec<Dimension>, desc: &str| {
            Variable::output(vr, name, unit, dims.clone(), desc)
        };
        let scalar_out = |vr, name: &str, unit: Option<&str>, desc: &str| {
            Variable::output(vr, name, unit, vec![], desc)
        };
        let mut seed = Variable::structural(
            vr::SEED,
            "seed",
            d.seed,
            "Seed of the SplitMix64 stream behind `noise` (the r of cell c is its c-th draw, phase by phase)",
        );
        seed.causality = Causality::Parameter;
        let mut max_outer = Variable::structural(
            vr::MAX_OUTER,
            "max_outer_iterations",
            d.max_outer,
            "Most outer iterations of one CFD step before it is rejected and retried smaller",
        );
        max_outer.causality = Causality::Parameter;
        UnitInfo {
            model_name: "cfd".into(),
            instantiation_token: "{tribobed-cfd-1}".into(),
            description: "Two-fluid (Euler-Euler) CFD: gas + N solids, kinetic theory, friction, staggered 2-D grid (physics.md sec. 1)".into(),
            default_step: 1e-3,
            variables: vec![
                Variable::time(vr::TIME),
                Variable::structural(vr::NX, "nx", d.nx, "Cells in x (or r)"),
                Variable::structural(vr::NZ, "nz", d.nz, "Cells in z"),
                Variable::structural(vr::N_PHASES, "n_phases", d.n_phases, "Solid phases (1..3)"),
                seed,
                max_outer,
                Variable::parameter(vr::LX, "lx", d.lx, Some("m"), "Domain width (x, or radius r)"),
                Variable::parameter(vr::LZ, "lz", d.lz, Some("m"), "Domain height"),
                Variable::parameter(vr::GRAVITY, "gravity", d.gravity, Some("m/s2"), "Gravitational acceleration along -z (0: off)"),
                Variable::parameter(vr::U0, "U0", d.u0, Some("m/s"), "Superficial gas velocity at the distributor (column only)"),
                Variable::parameter(vr::GAS_DENSITY, "gas_density", d.gas_density, Some("kg/m3"), "Gas density"),
                Variable::parameter(vr::GAS_VISCOSITY, "gas_viscosity", d.gas_viscosity, Some("Pa.s"), "Gas dynamic viscosity"),
                Variable::parameter(vr::ALPHA_MAX, "alpha_max", d.alpha_max, None, "Maximum packing"),
                Variable::parameter(vr::FRICTION_ONSET, "friction_onset", d.friction_onset, None, "Total solids fraction where the Johnson-Jackson frictional pressure starts"),
                Variable::parameter(vr::COURANT_TARGET, "courant_target", d.courant_target, None, "Target outflow Courant number of the solids in the CFD's own step"),
                Variable::parameter(vr::GAS_COURANT_TARGET, "gas_courant_target", d.gas_courant_target, None, "Target outflow Courant number of the gas (accuracy only: a step above it is not rejected)"),
                Variable::parameter(vr::DT_MAX, "dt_max", d.dt_max, Some("s"), "Largest internal CFD step"),
                Variable::parameter(vr::THETA0, "theta0", d.theta0, Some("m2/s2"), "Initial granular temperature"),
                Variable::parameter(vr::NOISE, "noise", d.noise, None, "Bubbling trigger: relative seeded noise on the initial a_s (0.01: +-1 %)"),
                Variable::parameter(vr::JET_FACTOR, "jet_factor", d.jet_factor, None, "Bubbling trigger: inlet velocity multiplier over the jet (1: no jet; cases.md: 1.5, 3)"),
                Variable::parameter(vr::JET_START, "jet_start", d.jet_start, None, "Start of the jet as a fraction of the distributor width"),
                Variable::parameter(vr::JET_WIDTH, "jet_width", d.jet_width, None, "Width of the jet as a fraction of the distributor width"),
                boolean(vr::AXISYMMETRIC, "axisymmetric", d.axisymmetric, "true: r-z axisymmetric (axis at r = 0 on the west side)"),
                boolean(vr::ALGEBRAIC_THETA, "algebraic_theta", d.algebraic_theta, "true: local-equilibrium (algebraic) granular temperature instead of its transport equation (physics.md 1.3)"),
                boolean(vr::CLOSED, "closed", d.closed, "true: walls all round (scenes C, D); false: a column with inlet below and outlet above"),
                Variable::parameter(vr::OUTER_TOLERANCE, "outer_tolerance", d.outer_tolerance, None, "Outer-iteration tolerance: largest volume-fraction change and mixture imbalance per step"),
                Variable::parameter(vr::THETA_TOLERANCE, "theta_tolerance", d.theta_tolerance, None, "Outer-iteration tolerance of Theta, relative to the largest Theta"),
                boolean(vr::HALVES, "halves", d.halves, "true: phase 0 fills the left half and phase 1 the right half (scene D); further phases everywhere"),
                per_phase(vr::DENSITY, "density", dp.density[0], Some("kg/m3"), "Particle density per solid phase"),
                per_phase(vr::DIAMETER, "diameter", dp.diameter[0], Some("m"), "Particle diameter per solid phase"),
                per_phase(vr::RESTITUTION, "restitution", dp.restitution[0], None, "Particle-particle restitution per solid phase"),
                per_phase(vr::ALPHA_INIT, "alpha_init", dp.alpha_init[0], None, "Initial volume fraction per solid phase (below bed_height_init)"),
                per_phase(vr::BED_HEIGHT_INIT, "bed_height_init", dp.bed_height[0], Some("m"), "Initial bed height per solid phase"),
                per_phase(vr::CHARGE, "charge", dp.charge[0], Some("C/m3"), "Charge density per solid phase (per particle volume), published as q_s"),
                Variable::input(vr::F_ES_X, "f_es_x", vec![0.0], Some("N/m3"), pc.clone(), "x component of the Lorentz force on each phase, at cell centres (interpolated to the faces)"),
                Variable::input(vr::F_ES_Z, "f_es_z", vec![0.0], Some("N/m3"), pc.clone(), "z component of the Lorentz force on each phase, at cell centres (interpolated to the faces)"),
                out(vr::ALPHA_S, "alpha_s", None, &pc, "Solid volume fraction per phase and cell"),
                out(vr::U_S, "u_s", Some("m/s"), &pc, "Solids x (r) velocity per phase at cell centres"),
                out(vr::W_S, "w_s", Some("m/s"), &pc, "Solids z velocity per phase at cell centres"),
                out(vr::U_FACE, "u_face", Some("m/s"), &pc, "Solids x velocity on the west face of each cell"),
                out(vr::U_FACE_EAST, "u_face_east", Some("m/s"), &vec![s(vr::N_PHASES), s(vr::NZ)], "Solids x velocity on the east boundary face of each row"),
                out(vr::W_FACE, "w_face", Some("m/s"), &pc, "Solids z velocity on the south face of each cell"),
                out(vr::W_FACE_NORTH, "w_face_north", Some("m/s"), &vec![s(vr::N_PHASES), s(vr::NX)], "Solids z velocity on the top boundary face of each column"),
                out(vr::THETA, "theta", Some("m2/s2"), &pc, "Granular temperature per phase"),
                out(vr::Q_S, "q_s", Some("C/m3"), &pc, "Charge density per phase and cell (the `charge` parameter, broadcast)"),
                out(vr::ALPHA_G, "alpha_g", None, &cells, "Gas volume fraction"),
                out(vr::U_G, "u_g", Some("m/s"), &cells, "Gas x velocity at cell centres"),
                out(vr::W_G, "w_g", Some("m/s"), &cells, "Gas z velocity at cell centres"),
                out(vr::PRESSURE, "pressure", Some("Pa"), &cells, "Gas pressure (0 at the outlet)"),
                scalar_out(vr::PRESSURE_DROP, "pressure_drop", Some("Pa"), "Bed pressure drop, distributor to outlet, minus the gas column"),
                scalar_out(vr::PRESSURE_DROP_TAP, "pressure_drop_tap", Some("Pa"), "Pressure drop from the first tap (z = 3 cm) to the outlet, minus the gas column"),
                scalar_out(vr::BED_HEIGHT, "bed_height", Some("m"), "Where the lateral-mean total a_s falls below 0.1 (instantaneous)"),
                scalar_out(vr::MAX_STABLE_STEP, "max_stable_step", Some("s"), "The step the CFD's Courant policy proposes next"),
                out(vr::MASS, "mass", Some("kg"), &vec![s(vr::N_PHASES)], "Mass of each solid phase (per m depth in planar geometry)"),
                out(vr::MASS_ERROR, "mass_error", None, &vec![s(vr::N_PHASES)], "|dM + outflow| / M0 per solid phase"),
                scalar_out(vr::ALPHA_S_MIN, "alpha_s_min", None, "Smallest a_s over phases and cells"),
                scalar_out(vr::ALPHA_S_MAX, "alpha_s_max", None, "Largest a_s over phases and cells"),
                scalar_out(vr::ALPHA_TOTAL_MAX, "alpha_total_max", None, "Largest total solids fraction over cells"),
                scalar_out(vr::DT, "dt", Some("s"), "Last accepted internal CFD step"),
                scalar_out(vr::COURANT, "courant", None, "Courant number of the last accepted CFD step"),
                scalar_out(vr::OUTER_ITERATIONS, "outer_iterations", None, "Outer iterations of the last accepted CFD step"),
                scalar_out(vr::REJECTED_STEPS, "rejected_steps", None, "CFD step attempts rejected and retried so far"),
                scalar_out(vr::CFD_STEPS, "cfd_steps", None, "Accepted internal CFD steps so far"),
                scalar_out(vr::ALPHA_VARIANCE, "alpha_variance", None, "Variance of the total a_s inside the bed (regime)"),
                scalar_out(vr::BUBBLE_COUNT, "bubble_count", None, "Connected regions of a_g > 0.8 inside the bed"),
                scalar_out(vr::MIXTURE_RESIDUAL, "mixture_residual", None, "Gas volume balance residual of the last accepted step (largest per cell, volume fraction per step)"),
            ],
        }
    }

    fn set_float64(&mut self, vr: ValueRef, values: &[f64]) -> Result<(), UnitError> {
        if matches!(vr, vr::F_ES_X | vr::F_ES_Z) {
            let n = self.phase_cells();
            let name = if vr == vr::F_ES_X { "f_es_x" } else { "f_es_z" };
            if values.len() != n {
                return Err(UnitError::WrongLength {
                    name: name.into(),
                    vr,
                    expected: n,
                    got: values.len(),
                });
            }
            if let Some(p) = values.iter().position(|x| !x.is_finite()) {
                return Err(invalid(
                    name,
                    format!("element {p} = {} is not finite", values[p]),
                ));
            }
            if vr == vr::F_ES_X {
                self.f_es_x.copy_from_slice(values);
            } else {
                self.f_es_z.copy_from_slice(values);
            }
            return self.apply_forces();
        }
        if self.model.is_some() {
            return Err(UnitError::NotAllowed(
                "parameter after initialization".into(),
            ));
        }
        if matches!(vr, vr::DENSITY..=vr::CHARGE) {
            return self.phase_param(vr, values);
        }
        let (name, slot) = match vr {
            vr::LX => ("lx", &mut self.lx),
            vr::LZ => ("lz", &mut self.lz),
            vr::GRAVITY => ("gravity", &mut self.gravity),
            vr::U0 => ("U0", &mut self.u0),
            vr::GAS_DENSITY => ("gas_density", &mut self.gas_density),
            vr::GAS_VISCOSITY => ("gas_viscosity", &mut self.gas_viscosity),
            vr::ALPHA_MAX => ("alpha_max", &mut self.alpha_max),
            vr::FRICTION_ONSET => ("friction_onset", &mut self.friction_onset),
            vr::COURANT_TARGET => ("courant_target", &mut self.courant_target),
            vr::GAS_COURANT_TARGET => ("gas_courant_target", &mut self.gas_courant_target),
            vr::DT_MAX => ("dt_max", &mut self.dt_max),
            vr::THETA0 => ("theta0", &mut self.theta0),
            vr::NOISE => ("noise", &mut self.noise),
            vr::JET_FACTOR => ("jet_factor", &mut self.jet_factor),
            vr::JET_START => ("jet_start", &mut self.jet_start),
            vr::JET_WIDTH => ("jet_width", &mut self.jet_width),
            vr::OUTER_TOLERANCE => ("outer_tolerance", &mut self.outer_tolerance),
            vr::THETA_TOLERANCE => ("theta_tolerance", &mut self.theta_tolerance),
            _ => return Err(UnitError::UnknownValueReference(vr)),
        };
        *slot = scalar(vr, name, values)?;
        Ok(())
    }

    fn get_float64(&self, vr: ValueRef, out: &mut [f64]) -> Result<(), UnitError> {
        let p = &self.phases;
        let v: Vec<f64> = match vr {
            vr::LX => vec![self.lx],
            vr::LZ => vec![self.lz],
            vr::GRAVITY => vec![self.gravity],
            vr::U0 => vec![self.u0],
            vr::GAS_DENSITY => vec![self.gas_density],
            vr::GAS_VISCOSITY => vec![self.gas_viscosity],
            vr::ALPHA_MAX => vec![self.alpha_max],
            vr::FRICTION_ONSET => vec![self.friction_onset],
            vr::COURANT_TARGET => vec![self.courant_target],
            vr::GAS_COURANT_TARGET => vec![self.gas_courant_target],
            vr::DT_MAX => vec![self.dt_max],
            vr::THETA0 => vec![self.theta0],
            vr::NOISE => vec![self.noise],
            vr::JET_FACTOR => vec![self.jet_factor],
            vr::JET_START => vec![self.jet_start],
            vr::JET_WIDTH => vec![self.jet_width],
            vr::OUTER_TOLERANCE => vec![self.outer_tolerance],
            vr::THETA_TOLERANCE => vec![self.theta_tolerance],
            vr::DENSITY => p.density.clone(),
            vr::DIAMETER => p.diameter.clone(),
            vr::RESTITUTION => p.restitution.clone(),
            vr::ALPHA_INIT => p.alpha_init.clone(),
            vr::BED_HEIGHT_INIT => p.bed_height.clone(),
            vr::CHARGE => p.charge.clone(),
            vr::F_ES_X => self.f_es_x.clone(),
            vr::F_ES_Z => self.f_es_z.clone(),
            vr::Q_S => {
                let n = self.cells();
                p.charge
                    .iter()
                    .flat_map(|q| std::iter::repeat_n(*q, n))
                    .collect()
            }
            vr::ALPHA_S => self.per_phase(|m, s| m.state().alpha[s + 1].clone())?,
            vr::U_S => self.per_phase(|m, s| m.cell_velocities(s + 1).0)?,
            vr::W_S => self.per_phase(|m, s| m.cell_velocities(s + 1).1)?,
            vr::THETA => self.per_phase(|m, s| m.state().theta[s].clone())?,
            vr::U_FACE | vr::U_FACE_EAST => {
                let (nx, nz) = (self.nx as usize, self.nz as usize);
                let east = vr == vr::U_FACE_EAST;
                self.per_phase(|m, s| {
                    let u = &m.state().u[s + 1];
                    (0..nz)
                        .flat_map(|k| {
                            let row = &u[k * (nx + 1)..(k + 1) * (nx + 1)];
                            if east {
                                row[nx..].to_vec()
                            } else {
                                row[..nx].to_vec()
                            }
                        })
                        .collect()
                })?
            }
            vr::W_FACE | vr::W_FACE_NORTH => {
                let (nx, nz) = (self.nx as usize, self.nz as usize);
                let north = vr == vr::W_FACE_NORTH;
                self.per_phase(|m, s| {
                    let w = &m.state().w[s + 1];
                    if north {
                        w[nz * nx..].to_vec()
                    } else {
                        w[..nz * nx].to_vec()
                    }
                })?
            }
            vr::ALPHA_G => self.model()?.state().alpha[0].clone(),
            vr::U_G => self.model()?.cell_velocities(0).0,
            vr::W_G => self.model()?.cell_velocities(0).1,
            vr::PRESSURE => self.model()?.state().pressure.clone(),
            vr::PRESSURE_DROP => vec![self.model()?.pressure_drop()],
            vr::PRESSURE_DROP_TAP => vec![self.model()?.pressure_drop_from(TAP_HEIGHT)],
            vr::BED_HEIGHT => vec![self.model()?.bed_height()],
            vr::MAX_STABLE_STEP => vec![self.model()?.max_stable_step()],
            vr::MASS => {
                let m = self.model()?;
                (0..self.n()).map(|s| m.mass_balance(s).current).collect()
            }
            vr::MASS_ERROR => {
                let m = self.model()?;
                (0..self.n())
                    .map(|s| m.mass_balance(s).relative_error())
                    .collect()
            }
            vr::ALPHA_S_MIN | vr::ALPHA_S_MAX => {
                let st = self.model()?.state();
                let it = st.alpha[1..].iter().flatten().copied();
                vec![if vr == vr::ALPHA_S_MIN {
                    it.fold(f64::INFINITY, f64::min)
                } else {
                    it.fold(f64::NEG_INFINITY, f64::max)
                }]
            }
            vr::ALPHA_TOTAL_MAX => {
                let st = self.model()?.state();
                vec![st.alpha[0].iter().map(|g| 1.0 - g).fold(0.0, f64::max)]
            }
            vr::DT => vec![self.model().map(|_| self.last.dt)?],
            vr::COURANT => vec![self.model().map(|_| self.last.courant)?],
            vr::OUTER_ITERATIONS => vec![self.model().map(|_| self.last.outer_iterations)?],
            vr::MIXTURE_RESIDUAL => vec![self.model().map(|_| self.last.mixture_residual)?],
            vr::REJECTED_STEPS => vec![self.model()?.step_counts().1 as f64],
            vr::CFD_STEPS => vec![self.model()?.step_counts().0 as f64],
            vr::ALPHA_VARIANCE => vec![self.model()?.regime().0],
            vr::BUBBLE_COUNT => vec![self.model()?.regime().1 as f64],
            _ => return Err(UnitError::UnknownValueReference(vr)),
        };
        let name = self
            .info()
            .variables
            .iter()
            .find(|x| x.vr == vr)
            .map_or_else(|| vr.to_string(), |x| x.name.clone());
        copy_out(vr, &name, &v, out)
    }

    fn set_uint64(&mut self, vr: ValueRef, value: u64) -> Result<(), UnitError> {
        if vr == vr::SEED {
            if self.model.is_some() {
                return Err(UnitError::NotAllowed(
                    "parameter after initialization".into(),
                ));
            }
            self.seed = value;
            return Ok(());
        }
        if vr == vr::MAX_OUTER {
            if self.model.is_some() {
                return Err(UnitError::NotAllowed(
                    "parameter after initialization".into(),
                ));
            }
            self.max_outer = value;
            return Ok(());
        }
        if self.configured {
            return Err(UnitError::NotAllowed(
                "structural parameters after initialization".into(),
            ));
        }
        let (name, min, max) = match vr {
            vr::NX => ("nx", 1, MAX_CELLS_PER_SIDE),
            vr::NZ => ("nz", 2, MAX_CELLS_PER_SIDE),
            vr::N_PHASES => ("n_phases", 1, MAX_PHASES),
            _ => return Err(UnitError::UnknownValueReference(vr)),
        };
        if value < min || value > max {
            return Err(invalid(name, format!("{value} must be in {min}..={max}")));
        }
        match vr {
            vr::NX => self.nx = value,
            vr::NZ => self.nz = value,
            _ => self.n_phases = value,
        }
        self.resize()
    }

    fn get_uint64(&self, vr: ValueRef) -> Result<u64, UnitError> {
        match vr {
            vr::NX => Ok(self.nx),
            vr::NZ => Ok(self.nz),
            vr::N_PHASES => Ok(self.n_phases),
            vr::SEED => Ok(self.seed),
            vr::MAX_OUTER => Ok(self.max_outer),
            _ => Err(UnitError::UnknownValueReference(vr)),
        }
    }

    fn set_boolean(&mut self, vr: ValueRef, value: bool) -> Result<(), UnitError> {
        if self.model.is_some() {
            return Err(UnitError::NotAllowed(
                "parameter after initialization".into(),
            ));
        }
        match vr {
            vr::AXISYMMETRIC => self.axisymmetric = value,
            vr::ALGEBRAIC_THETA => self.algebraic_theta = value,
            vr::CLOSED => self.closed = value,
            vr::HALVES => self.halves = value,
            _ => return Err(UnitError::UnknownValueReference(vr)),
        }
        Ok(())
    }

    fn get_boolean(&self, vr: ValueRef) -> Result<bool, UnitError> {
        match vr {
            vr::AXISYMMETRIC => Ok(self.axisymmetric),
            vr::ALGEBRAIC_THETA => Ok(self.algebraic_theta),
            vr::CLOSED => Ok(self.closed),
            vr::HALVES => Ok(self.halves),
            _ => Err(UnitError::UnknownValueReference(vr)),
        }
    }

    fn enter_initialization(&mut self, start_time: f64) -> Result<(), UnitError> {
        if !start_time.is_finite() {
            return Err(invalid(
                "start_time",
                format!("{start_time} must be finite"),
            ));
        }
        self.t0 = start_time;
        // The scalars are final here; the per-phase arrays may still be set
        // (the orchestrator sets array parameters in initialization mode), so
        // the model is built on leaving initialization.
        self.check_scalars()?;
        self.configured = true;
        Ok(())
    }

    fn exit_initialization(&mut self) -> Result<(), UnitError> {
        self.build()
    }

    fn do_step(&mut self, t: f64, dt: f64) -> Result<StepReport, UnitError> {
        let model = self
            .model
            .as_mut()
            .ok_or_else(|| UnitError::NotAllowed("step before initialization".into()))?;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(invalid("dt", format!("{dt} must be finite and > 0")));
        }
        let tol = 1e-9 * (1.0 + t.abs());
        if (self.t0 + model.time() - t).abs() > tol {
            return Err(UnitError::NotAllowed(format!(
                "step from t = {t} s but the CFD state is at t = {} s",
                self.t0 + model.time()
            )));
        }
        // The model's own clock starts at 0 at the unit's start time.
        let target = t + dt - self.t0;
        let before = model.snapshot();
        let mut last = self.last;
        while target - model.time() > 1e-12 * (1.0 + target.abs()) {
            match model.step(target - model.time()) {
                Ok(r) => {
                    last = LastStep {
                        dt: r.dt,
                        courant: r.courant,
                        outer_iterations: r.outer_iterations as f64,
                        mixture_residual: r.gas_residual,
                    };
                }
                Err(e) => {
                    let msg = format!("CFD step from t = {} s: {e}", self.t0 + model.time());
                    model
                        .restore(&before)
                        .map_err(|e| UnitError::InvalidState(e.to_string()))?;
                    return Err(UnitError::StepFailed(msg));
                }
            }
        }
        self.last = last;
        Ok(StepReport::default())
    }

    fn serialize_state(&self) -> Vec<u8> {
        let mut w = StateWriter::new();
        w.u64(self.nx).u64(self.nz).u64(self.n_phases);
        w.f64s(&self.f_es_x).f64s(&self.f_es_z);
        let l = self.last;
        w.f64(l.dt)
            .f64(l.courant)
            .f64(l.outer_iterations)
            .f64(l.mixture_residual);
        let values = self
            .model
            .as_ref()
            .map(|m| m.snapshot().to_values())
            .unwrap_or_default();
        w.f64s(&values);
        w.finish()
    }

    fn deserialize_state(&mut self, state: &[u8]) -> Result<(), UnitError> {
        let mut r = StateReader::new(state);
        r.expect_sizes((self.nx, self.nz, self.n_phases))?;
        let np = self.phase_cells();
        let fx = r.f64s(Some(np))?;
        let fz = r.f64s(Some(np))?;
        let last = LastStep {
            dt: r.f64()?,
            courant: r.f64()?,
            outer_iterations: r.f64()?,
            mixture_residual: r.f64()?,
        };
        let values = r.f64s(None)?;
        r.finish()?;
        let model = self
            .model
            .as_mut()
            .ok_or_else(|| UnitError::NotAllowed("restore before initialization".into()))?;
        let snap = model
            .snapshot_from_values(&values)
            .map_err(|e| UnitError::InvalidState(e.to_string()))?;
        model
            .restore(&snap)
            .map_err(|e| UnitError::InvalidState(e.to_string()))?;
        self.f_es_x = fx;
        self.f_es_z = fz;
        self.last = last;
        self.apply_forces()
    }
}

impl CfdUnit {
    /// The underlying model (after initialization), for diagnostics and tests.
    pub fn two_fluid(&self) -> Option<&TwoFluidModel> {
        self.model.as_ref()
    }
}

/// The regression reference (tests/data/cfd_*.csv, native and fmpy): the
/// default column (10 x 40 cells) with +-1 % seeded noise and a uniform
/// downward force, two exchange steps of 2 ms (tiny: the reference is kept
/// small and moves with every change of the two-fluid numerics). Tolerance
/// 1e-6 of each variable's largest magnitude: far above the round-off of the
/// outer iterations, far below any change of the discretisation.
pub fn reference_scenario() -> Scenario {
    Scenario {
        step: 2e-3,
        steps: 2,
        tolerance: 1e-6,
        parameters: vec![("noise".into(), 0.01)],
        inputs: vec![
            (
                "f_es_x".into(),
                vec![0.0; (DEFAULT_NX * DEFAULT_NZ) as usize],
            ),
            (
                "f_es_z".into(),
                vec![-50.0; (DEFAULT_NX * DEFAULT_NZ) as usize],
            ),
        ],
    }
}
