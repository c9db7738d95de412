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

use fmu_glue::checks::{finite, invalid, not_initialized, positive};
use fmu_glue::grid::Domain;
use fmu_glue::state_bytes::{StateReader, StateWriter};
use fmu_glue::{
    CoSimUnit, Dimension, ModelFacts, Place, Scenario, StepReport, UnitError, ValueRef, Variable,
};
use solver::two_fluid::{
    ClosureUpdate, FrictionModel, GranularTemperatureModel, InitialState, Inlet,
    MomentumTimeScheme, SolidPhase, TwoFluidConfig, TwoFluidModel,
};
use solver::Grid;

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
    /// BDF2 (true) or implicit Euler (false) in the momentum equations.
    momentum_bdf2: bool,
    /// Every closure and the whole momentum assembly in every outer
    /// iteration (true), or the coefficients linearised once per step
    /// (false, the default).
    closures_every_iteration: bool,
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
            momentum_bdf2: cfg.time_step.momentum_scheme == MomentumTimeScheme::Bdf2,
            closures_every_iteration: cfg.outer.closure_update == ClosureUpdate::EveryIteration,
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
        fmu_glue::memory_budget::rezero(
            &mut [("f_es_x", &mut self.f_es_x), ("f_es_z", &mut self.f_es_z)],
            n,
        )?;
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
        let (cells, lengths) = ((self.nx, self.nz), (self.lx, self.lz));
        let column = !self.closed;
        Domain::new(cells, lengths, self.axisymmetric, column).grid("nx/nz/lx/lz")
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
        cfg.time_step.momentum_scheme = if self.momentum_bdf2 {
            MomentumTimeScheme::Bdf2
        } else {
            MomentumTimeScheme::ImplicitEuler
        };
        cfg.outer.closure_update = if self.closures_every_iteration {
            ClosureUpdate::EveryIteration
        } else {
            ClosureUpdate::DragAndSolidsPressure
        };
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
        positive("lx", self.lx)?;
        positive("lz", self.lz)?;
        positive("gas_density", self.gas_density)?;
        positive("gas_viscosity", self.gas_viscosity)?;
        positive("courant_target", self.courant_target)?;
        positive("gas_courant_target", self.gas_courant_target)?;
        positive("dt_max", self.dt_max)?;
        positive("outer_tolerance", self.outer_tolerance)?;
        positive("theta_tolerance", self.theta_tolerance)?;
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
        let p = &self.phases;
        for s in 0..self.n() {
            positive(&format!("density[{s}]"), p.density[s])?;
            positive(&format!("diameter[{s}]"), p.diameter[s])?;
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

    /// A scalar Float64 parameter, finite, fixed after initialization.
    fn set(
        &mut self,
        name: &str,
        x: f64,
        slot: fn(&mut Self) -> &mut f64,
    ) -> Result<(), UnitError> {
        not_initialized(self.model.is_some())?;
        *slot(self) = finite(name, x)?;
        Ok(())
    }

    /// A Boolean or UInt64 parameter, fixed after initialization.
    fn set_fixed<T>(&mut self, x: T, slot: fn(&mut Self) -> &mut T) -> Result<(), UnitError> {
        not_initialized(self.model.is_some())?;
        *slot(self) = x;
        Ok(())
    }

    /// A per-phase parameter array (the table has checked its length),
    /// finite, fixed after initialization; ranges are checked on building.
    fn set_phase(
        &mut self,
        name: &str,
        values: &[f64],
        slot: fn(&mut Phases) -> &mut Vec<f64>,
    ) -> Result<(), UnitError> {
        not_initialized(self.model.is_some())?;
        if let Some(x) = values.iter().find(|x| !x.is_finite()) {
            return Err(invalid(name, format!("{x} must be finite")));
        }
        slot(&mut self.phases).copy_from_slice(values);
        Ok(())
    }

    /// A structural size (nx, nz, n_phases), before initialization only;
    /// resizes the inputs and resets the per-phase parameters.
    fn set_size(&mut self, which: ValueRef, value: u64) -> Result<(), UnitError> {
        let (name, min, max) = match which {
            vr::NX => ("nx", 1, MAX_CELLS_PER_SIDE),
            vr::NZ => ("nz", 2, MAX_CELLS_PER_SIDE),
            _ => ("n_phases", 1, MAX_PHASES),
        };
        let value = fmu_glue::checks::size(self.configured, name, value, min..=max)?;
        match which {
            vr::NX => self.nx = value,
            vr::NZ => self.nz = value,
            _ => self.n_phases = value,
        }
        self.resize()
    }

    /// A Lorentz-force input (the table has checked its length); applied to
    /// the model's faces at once.
    fn set_force(&mut self, name: &str, values: &[f64], z: bool) -> Result<(), UnitError> {
        if let Some(p) = values.iter().position(|x| !x.is_finite()) {
            return Err(invalid(
                name,
                format!("element {p} = {} is not finite", values[p]),
            ));
        }
        if z {
            self.f_es_z.copy_from_slice(values);
        } else {
            self.f_es_x.copy_from_slice(values);
        }
        self.apply_forces()
    }

    /// The `charge` parameter broadcast to every cell of its phase [C/m3].
    fn q_s(&self) -> Vec<f64> {
        let n = self.cells();
        self.phases
            .charge
            .iter()
            .flat_map(|q| std::iter::repeat_n(*q, n))
            .collect()
    }

    /// Solids x velocity on the west faces (`east`: on the east boundary
    /// face of each row) per phase [m/s].
    fn u_face(&self, east: bool) -> Result<Vec<f64>, UnitError> {
        let (nx, nz) = (self.nx as usize, self.nz as usize);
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
        })
    }

    /// Solids z velocity on the south faces (`north`: on the top boundary
    /// face of each column) per phase [m/s].
    fn w_face(&self, north: bool) -> Result<Vec<f64>, UnitError> {
        let (nx, nz) = (self.nx as usize, self.nz as usize);
        self.per_phase(|m, s| {
            let w = &m.state().w[s + 1];
            if north {
                w[nz * nx..].to_vec()
            } else {
                w[..nz * nx].to_vec()
            }
        })
    }

    /// The mass balance of each solid phase: current mass [kg] or relative error.
    fn mass_balance(&self, error: bool) -> Result<Vec<f64>, UnitError> {
        let m = self.model()?;
        Ok((0..self.n())
            .map(|s| {
                let b = m.mass_balance(s);
                if error {
                    b.relative_error()
                } else {
                    b.current
                }
            })
            .collect())
    }

    /// The smallest (`min`) or largest a_s over phases and cells.
    fn alpha_s_extreme(&self, min: bool) -> Result<f64, UnitError> {
        let st = self.model()?.state();
        let it = st.alpha[1..].iter().flatten().copied();
        Ok(if min {
            it.fold(f64::INFINITY, f64::min)
        } else {
            it.fold(f64::NEG_INFINITY, f64::max)
        })
    }

    /// A quantity of the last accepted CFD step (after initialization).
    fn last_step(&self, pick: fn(&LastStep) -> f64) -> Result<f64, UnitError> {
        self.model().map(|_| pick(&self.last))
    }
}

/// The shapes of the arrays: (n_phases, nz, nx), (nz, nx) and (n_phases).
const PHASE_CELLS: &[ValueRef] = &[vr::N_PHASES, vr::NZ, vr::NX];
const CELLS: &[ValueRef] = &[vr::NZ, vr::NX];
const PER_PHASE: &[ValueRef] = &[vr::N_PHASES];

fmu_glue::variables! {
    unit CfdUnit, facts ModelFacts {
        model_name: "cfd",
        instantiation_token: "{tribobed-cfd-1}",
        description: "Two-fluid (Euler-Euler) CFD: gas + N solids, kinetic theory, friction, staggered 2-D grid (physics.md sec. 1)",
        default_step: 1e-3,
    };
    TIME = 0 => time();
    NX = 1 => structural("nx", "Cells in x (or r)", |u| Ok(u.nx), |u, n| u.set_size(vr::NX, n));
    NZ = 2 => structural("nz", "Cells in z", |u| Ok(u.nz), |u, n| u.set_size(vr::NZ, n));
    N_PHASES = 3 => structural("n_phases", "Solid phases (1..3)", |u| Ok(u.n_phases), |u, n| u.set_size(vr::N_PHASES, n));
    SEED = 4 => parameter("seed", None, "Seed of the SplitMix64 stream behind `noise` (the r of cell c is its c-th draw, phase by phase)", |u| Ok(u.seed), |u, x| u.set_fixed(x, |u| &mut u.seed));
    MAX_OUTER = 5 => parameter("max_outer_iterations", None, "Most outer iterations of one CFD step before it is rejected and retried smaller", |u| Ok(u.max_outer), |u, x| u.set_fixed(x, |u| &mut u.max_outer));
    LX = 10 => parameter("lx", Some("m"), "Domain width (x, or radius r)", |u| Ok(u.lx), |u, x| u.set("lx", x, |u| &mut u.lx));
    LZ = 11 => parameter("lz", Some("m"), "Domain height", |u| Ok(u.lz), |u, x| u.set("lz", x, |u| &mut u.lz));
    GRAVITY = 12 => parameter("gravity", Some("m/s2"), "Gravitational acceleration along -z (0: off)", |u| Ok(u.gravity), |u, x| u.set("gravity", x, |u| &mut u.gravity));
    U0 = 13 => parameter("U0", Some("m/s"), "Superficial gas velocity at the distributor (column only)", |u| Ok(u.u0), |u, x| u.set("U0", x, |u| &mut u.u0));
    GAS_DENSITY = 14 => parameter("gas_density", Some("kg/m3"), "Gas density", |u| Ok(u.gas_density), |u, x| u.set("gas_density", x, |u| &mut u.gas_density));
    GAS_VISCOSITY = 15 => parameter("gas_viscosity", Some("Pa.s"), "Gas dynamic viscosity", |u| Ok(u.gas_viscosity), |u, x| u.set("gas_viscosity", x, |u| &mut u.gas_viscosity));
    ALPHA_MAX = 16 => parameter("alpha_max", None, "Maximum packing", |u| Ok(u.alpha_max), |u, x| u.set("alpha_max", x, |u| &mut u.alpha_max));
    FRICTION_ONSET = 17 => parameter("friction_onset", None, "Total solids fraction where the Johnson-Jackson frictional pressure starts", |u| Ok(u.friction_onset), |u, x| u.set("friction_onset", x, |u| &mut u.friction_onset));
    COURANT_TARGET = 18 => parameter("courant_target", None, "Target outflow Courant number of the solids in the CFD's own step", |u| Ok(u.courant_target), |u, x| u.set("courant_target", x, |u| &mut u.courant_target));
    GAS_COURANT_TARGET = 36 => parameter("gas_courant_target", None, "Target outflow Courant number of the gas (accuracy only: a step above it is not rejected)", |u| Ok(u.gas_courant_target), |u, x| u.set("gas_courant_target", x, |u| &mut u.gas_courant_target));
    DT_MAX = 19 => parameter("dt_max", Some("s"), "Largest internal CFD step", |u| Ok(u.dt_max), |u, x| u.set("dt_max", x, |u| &mut u.dt_max));
    THETA0 = 20 => parameter("theta0", Some("m2/s2"), "Initial granular temperature", |u| Ok(u.theta0), |u, x| u.set("theta0", x, |u| &mut u.theta0));
    NOISE = 21 => parameter("noise", None, "Bubbling trigger: relative seeded noise on the initial a_s (0.01: +-1 %)", |u| Ok(u.noise), |u, x| u.set("noise", x, |u| &mut u.noise));
    JET_FACTOR = 22 => parameter("jet_factor", None, "Bubbling trigger: inlet velocity multiplier over the jet (1: no jet; cases.md: 1.5, 3)", |u| Ok(u.jet_factor), |u, x| u.set("jet_factor", x, |u| &mut u.jet_factor));
    JET_START = 23 => parameter("jet_start", None, "Start of the jet as a fraction of the distributor width", |u| Ok(u.jet_start), |u, x| u.set("jet_start", x, |u| &mut u.jet_start));
    JET_WIDTH = 24 => parameter("jet_width", None, "Width of the jet as a fraction of the distributor width", |u| Ok(u.jet_width), |u, x| u.set("jet_width", x, |u| &mut u.jet_width));
    AXISYMMETRIC = 25 => parameter("axisymmetric", None, "true: r-z axisymmetric (axis at r = 0 on the west side)", |u| Ok(u.axisymmetric), |u, b| u.set_fixed(b, |u| &mut u.axisymmetric));
    ALGEBRAIC_THETA = 37 => parameter("algebraic_theta", None, "true: local-equilibrium (algebraic) granular temperature instead of its transport equation (physics.md 1.3)", |u| Ok(u.algebraic_theta), |u, b| u.set_fixed(b, |u| &mut u.algebraic_theta));
    MOMENTUM_BDF2 = 38 => parameter("momentum_bdf2", None, "true: second-order backward differences (variable-step BDF2) for the momentum equations' time derivative; false: implicit Euler", |u| Ok(u.momentum_bdf2), |u, b| u.set_fixed(b, |u| &mut u.momentum_bdf2));
    CLOSURES_EVERY_ITERATION = 39 => parameter("closures_every_iteration", None, "true: every closure and the whole momentum assembly in every outer iteration; false: the coefficients linearised once per step, only g0, the solids pressure and the drag following the outer iterations (docs/two-fluid.md; BDF2 always takes every iteration)", |u| Ok(u.closures_every_iteration), |u, b| u.set_fixed(b, |u| &mut u.closures_every_iteration));
    CLOSED = 26 => parameter("closed", None, "true: walls all round (scenes C, D); false: a column with inlet below and outlet above", |u| Ok(u.closed), |u, b| u.set_fixed(b, |u| &mut u.closed));
    OUTER_TOLERANCE = 28 => parameter("outer_tolerance", None, "Outer-iteration tolerance: largest volume-fraction change and mixture imbalance per step", |u| Ok(u.outer_tolerance), |u, x| u.set("outer_tolerance", x, |u| &mut u.outer_tolerance));
    THETA_TOLERANCE = 29 => parameter("theta_tolerance", None, "Outer-iteration tolerance of Theta, relative to the largest Theta", |u| Ok(u.theta_tolerance), |u, x| u.set("theta_tolerance", x, |u| &mut u.theta_tolerance));
    HALVES = 27 => parameter("halves", None, "true: phase 0 fills the left half and phase 1 the right half (scene D); further phases everywhere", |u| Ok(u.halves), |u, b| u.set_fixed(b, |u| &mut u.halves));
    DENSITY = 30 => array_parameter("density", Some("kg/m3"), "Particle density per solid phase", Dimension::shape(PER_PHASE), |u| Ok(&u.phases.density), |u, v| u.set_phase("density", v, |p| &mut p.density));
    DIAMETER = 31 => array_parameter("diameter", Some("m"), "Particle diameter per solid phase", Dimension::shape(PER_PHASE), |u| Ok(&u.phases.diameter), |u, v| u.set_phase("diameter", v, |p| &mut p.diameter));
    RESTITUTION = 32 => array_parameter("restitution", None, "Particle-particle restitution per solid phase", Dimension::shape(PER_PHASE), |u| Ok(&u.phases.restitution), |u, v| u.set_phase("restitution", v, |p| &mut p.restitution));
    ALPHA_INIT = 33 => array_parameter("alpha_init", None, "Initial volume fraction per solid phase (below bed_height_init)", Dimension::shape(PER_PHASE), |u| Ok(&u.phases.alpha_init), |u, v| u.set_phase("alpha_init", v, |p| &mut p.alpha_init));
    BED_HEIGHT_INIT = 34 => array_parameter("bed_height_init", Some("m"), "Initial bed height per solid phase", Dimension::shape(PER_PHASE), |u| Ok(&u.phases.bed_height), |u, v| u.set_phase("bed_height_init", v, |p| &mut p.bed_height));
    CHARGE = 35 => array_parameter("charge", Some("C/m3"), "Charge density per solid phase (per particle volume), published as q_s", Dimension::shape(PER_PHASE), |u| Ok(&u.phases.charge), |u, v| u.set_phase("charge", v, |p| &mut p.charge));
    F_ES_X = 40 => input("f_es_x", Some("N/m3"), Dimension::shape(PHASE_CELLS), vec![0.0], "x component of the Lorentz force on each phase, at cell centres (interpolated to the faces)", |u| Ok(&u.f_es_x), |u, v| u.set_force("f_es_x", v, false));
    F_ES_Z = 41 => input("f_es_z", Some("N/m3"), Dimension::shape(PHASE_CELLS), vec![0.0], "z component of the Lorentz force on each phase, at cell centres (interpolated to the faces)", |u| Ok(&u.f_es_z), |u, v| u.set_force("f_es_z", v, true));
    ALPHA_S = 50 => custom(|r| Variable::output(r, "alpha_s", None, Dimension::shape(PHASE_CELLS), "Solid volume fraction per phase and cell"), Place::Float64Computed(|u| u.per_phase(|m, s| m.state().alpha[s + 1].clone())));
    U_S = 51 => custom(|r| Variable::output(r, "u_s", Some("m/s"), Dimension::shape(PHASE_CELLS), "Solids x (r) velocity per phase at cell centres"), Place::Float64Computed(|u| u.per_phase(|m, s| m.cell_velocities(s + 1).0)));
    W_S = 52 => custom(|r| Variable::output(r, "w_s", Some("m/s"), Dimension::shape(PHASE_CELLS), "Solids z velocity per phase at cell centres"), Place::Float64Computed(|u| u.per_phase(|m, s| m.cell_velocities(s + 1).1)));
    U_FACE = 53 => custom(|r| Variable::output(r, "u_face", Some("m/s"), Dimension::shape(PHASE_CELLS), "Solids x velocity on the west face of each cell"), Place::Float64Computed(|u| u.u_face(false)));
    U_FACE_EAST = 54 => custom(|r| Variable::output(r, "u_face_east", Some("m/s"), Dimension::shape(&[vr::N_PHASES, vr::NZ]), "Solids x velocity on the east boundary face of each row"), Place::Float64Computed(|u| u.u_face(true)));
    W_FACE = 55 => custom(|r| Variable::output(r, "w_face", Some("m/s"), Dimension::shape(PHASE_CELLS), "Solids z velocity on the south face of each cell"), Place::Float64Computed(|u| u.w_face(false)));
    W_FACE_NORTH = 56 => custom(|r| Variable::output(r, "w_face_north", Some("m/s"), Dimension::shape(&[vr::N_PHASES, vr::NX]), "Solids z velocity on the top boundary face of each column"), Place::Float64Computed(|u| u.w_face(true)));
    THETA = 57 => custom(|r| Variable::output(r, "theta", Some("m2/s2"), Dimension::shape(PHASE_CELLS), "Granular temperature per phase"), Place::Float64Computed(|u| u.per_phase(|m, s| m.state().theta[s].clone())));
    Q_S = 58 => custom(|r| Variable::output(r, "q_s", Some("C/m3"), Dimension::shape(PHASE_CELLS), "Charge density per phase and cell (the `charge` parameter, broadcast)"), Place::Float64Computed(|u| Ok(u.q_s())));
    ALPHA_G = 60 => custom(|r| Variable::output(r, "alpha_g", None, Dimension::shape(CELLS), "Gas volume fraction"), Place::Float64Computed(|u| Ok(u.model()?.state().alpha[0].clone())));
    U_G = 61 => custom(|r| Variable::output(r, "u_g", Some("m/s"), Dimension::shape(CELLS), "Gas x velocity at cell centres"), Place::Float64Computed(|u| Ok(u.model()?.cell_velocities(0).0)));
    W_G = 62 => custom(|r| Variable::output(r, "w_g", Some("m/s"), Dimension::shape(CELLS), "Gas z velocity at cell centres"), Place::Float64Computed(|u| Ok(u.model()?.cell_velocities(0).1)));
    PRESSURE = 63 => custom(|r| Variable::output(r, "pressure", Some("Pa"), Dimension::shape(CELLS), "Gas pressure (0 at the outlet)"), Place::Float64Computed(|u| Ok(u.model()?.state().pressure.clone())));
    PRESSURE_DROP = 70 => scalar_output("pressure_drop", Some("Pa"), "Bed pressure drop, distributor to outlet, minus the gas column", |u| Ok(u.model()?.pressure_drop()));
    PRESSURE_DROP_TAP = 71 => scalar_output("pressure_drop_tap", Some("Pa"), "Pressure drop from the first tap (z = 3 cm) to the outlet, minus the gas column", |u| Ok(u.model()?.pressure_drop_from(TAP_HEIGHT)));
    BED_HEIGHT = 72 => scalar_output("bed_height", Some("m"), "Where the lateral-mean total a_s falls below 0.1 (instantaneous)", |u| Ok(u.model()?.bed_height()));
    MAX_STABLE_STEP = 73 => scalar_output("max_stable_step", Some("s"), "The step the CFD's Courant policy proposes next", |u| Ok(u.model()?.max_stable_step()));
    MASS = 74 => custom(|r| Variable::output(r, "mass", Some("kg"), Dimension::shape(PER_PHASE), "Mass of each solid phase (per m depth in planar geometry)"), Place::Float64Computed(|u| u.mass_balance(false)));
    MASS_ERROR = 75 => custom(|r| Variable::output(r, "mass_error", None, Dimension::shape(PER_PHASE), "|dM + outflow| / M0 per solid phase"), Place::Float64Computed(|u| u.mass_balance(true)));
    ALPHA_S_MIN = 76 => scalar_output("alpha_s_min", None, "Smallest a_s over phases and cells", |u| u.alpha_s_extreme(true));
    ALPHA_S_MAX = 77 => scalar_output("alpha_s_max", None, "Largest a_s over phases and cells", |u| u.alpha_s_extreme(false));
    ALPHA_TOTAL_MAX = 78 => scalar_output("alpha_total_max", None, "Largest total solids fraction over cells", |u| Ok(u.model()?.state().alpha[0].iter().map(|g| 1.0 - g).fold(0.0, f64::max)));
    DT = 79 => scalar_output("dt", Some("s"), "Last accepted internal CFD step", |u| u.last_step(|l| l.dt));
    COURANT = 80 => scalar_output("courant", None, "Courant number of the last accepted CFD step", |u| u.last_step(|l| l.courant));
    OUTER_ITERATIONS = 81 => scalar_output("outer_iterations", None, "Outer iterations of the last accepted CFD step", |u| u.last_step(|l| l.outer_iterations));
    REJECTED_STEPS = 82 => scalar_output("rejected_steps", None, "CFD step attempts rejected and retried so far", |u| Ok(u.model()?.step_counts().1 as f64));
    CFD_STEPS = 83 => scalar_output("cfd_steps", None, "Accepted internal CFD steps so far", |u| Ok(u.model()?.step_counts().0 as f64));
    ALPHA_VARIANCE = 84 => scalar_output("alpha_variance", None, "Variance of the total a_s inside the bed (regime)", |u| Ok(u.model()?.regime().0));
    BUBBLE_COUNT = 85 => scalar_output("bubble_count", None, "Connected regions of a_g > 0.8 inside the bed", |u| Ok(u.model()?.regime().1 as f64));
    MIXTURE_RESIDUAL = 86 => scalar_output("mixture_residual", None, "Gas volume balance residual of the last accepted step (largest per cell, volume fraction per step)", |u| u.last_step(|l| l.mixture_residual));
}

impl CoSimUnit for CfdUnit {
    /// The model's arrays (solver::two_fluid::memory::estimated_bytes) plus
    /// twice the declared input and output arrays (the unit's buffers and
    /// the values the model copies into them) [bytes].
    fn memory_need(&self, size: &dyn Fn(ValueRef) -> Option<u64>) -> u64 {
        let get = |vr, current| size(vr).unwrap_or(current);
        let cells = get(vr::NX, self.nx).saturating_mul(get(vr::NZ, self.nz));
        let model =
            solver::two_fluid::memory::estimated_bytes(cells, get(vr::N_PHASES, self.n_phases));
        let io = fmu_glue::memory_budget::declared_bytes(&self.info(), size);
        model.saturating_add(io.saturating_mul(2))
    }

    fmu_glue::dispatch_variables!();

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
