//! The two-fluid model: one time step as outer iterations over the
//! equations (cfd-algorithm.md "One time step"), and the step policy around
//! it (rejection, retry, diagnosis).

use super::closures::Closures;
use super::config::{ClosureUpdate, GranularTemperatureModel, SweepOrder, TwoFluidConfig};
use super::error::TwoFluidError;
use super::five_point::FivePoint;
use super::granular_energy::{
    solve_algebraic_granular_temperature, solve_granular_temperature, ThetaInputs,
};
use super::lagged_coefficients::{self, LaggedFaces};
use super::mesh::{CellRates, Mesh};
use super::momentum::{assemble_x, assemble_z, sweep_xz, Bdf2History, FaceSystem, MomentumInputs};
use super::pressure_correction::{net_outflow, PressureCorrection};
use super::row_jacobi_sweep::sweep_xz_row_jacobi;
use super::solids_region::solids_rows;
use super::state::FlowState;
use super::time_step::MomentumTimeScheme;
use super::volume_fraction::{live_face_volume_fluxes, solve_solid_continuity};
use crate::grid::Grid;
use crate::operators::advection::UpwindCandidates;
use crate::operators::DiffusionOperator;
use std::time::Instant;

/// Whether an iteration oscillates slowly, from its last change |x_k -
/// x_(k-1)| and its distance |x_k - x_(k-2)| to the iterate two back (any
/// norm, the same for both). For a linear iteration e_(k+1) = lambda e_k
/// this holds exactly when lambda < -2/3: a slow oscillation, which an
/// under-relaxation w = 1/2 turns into a factor (1 + lambda)/2 in (-1/6, 0);
/// it never holds for monotone convergence (lambda > 0), however slow.
fn oscillates(change: f64, return_to: f64) -> bool {
    return_to < 0.5 * change
}

/// Volume fraction above which a phase counts as present in a cell for the
/// Courant number [-].
pub const PRESENT: f64 = 1e-3;

/// The initial condition.
#[derive(Debug, Clone, PartialEq)]
pub struct InitialState {
    /// a_s per solid phase and cell [-].
    pub alpha_s: Vec<Vec<f64>>,
    /// Theta per solid phase and cell [m^2/s^2].
    pub theta: Vec<Vec<f64>>,
}

impl InitialState {
    /// A uniform bed of `alpha_s` per phase up to height `bed_height` [m]
    /// (empty above), with uniform `theta`. The cell that holds the bed
    /// surface gets the fraction of `alpha_s` it would hold if the surface
    /// were flat, so the inventory is exactly `alpha_s bed_height` per area.
    pub fn layered(grid: &Grid, alpha_s: &[f64], bed_height: f64, theta: f64) -> Self {
        let (nx, nz) = (grid.nx(), grid.nz());
        let alpha = alpha_s
            .iter()
            .map(|a| {
                (0..nx * nz)
                    .map(|c| a * Self::fill_fraction(grid, c / nx, bed_height))
                    .collect()
            })
            .collect();
        Self {
            alpha_s: alpha,
            theta: vec![vec![theta; nx * nz]; alpha_s.len()],
        }
    }
}

impl InitialState {
    /// Multiplies every solids fraction by (1 + amplitude r), r uniform in
    /// [-1, 1) from [`crate::random::SplitMix64`] started at `seed`, one draw
    /// per cell (empty cells included), phase after phase (scene A's "+-1 %
    /// noise" trigger: amplitude 0.01), so a run is reproducible from its seed.
    pub fn with_noise(mut self, seed: u64, amplitude: f64) -> Self {
        let mut rng = crate::random::SplitMix64::new(seed);
        for field in &mut self.alpha_s {
            for a in field.iter_mut() {
                *a *= 1.0 + amplitude * rng.symmetric();
            }
        }
        self
    }

    /// The fraction of cell row `k` below `height` [m]: 1 under it, 0 above,
    /// partial in the row holding it (a flat surface).
    pub fn fill_fraction(grid: &Grid, k: usize, height: f64) -> f64 {
        let zf = grid.z_faces();
        ((height - zf[k]) / (zf[k + 1] - zf[k])).clamp(0.0, 1.0)
    }
}

/// What one accepted step did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepReport {
    /// Accepted step [s].
    pub dt: f64,
    /// Outer iterations of the accepted attempt.
    pub outer_iterations: usize,
    /// Attempts rejected before it.
    pub rejected: usize,
    /// Outflow Courant number (max over cells of dt sum_out |u| A / V) of the
    /// solid phases where present (of the gas in a gas-only run).
    pub courant: f64,
    /// The same for the gas where solid phases exist (0 in a gas-only run).
    pub gas_courant: f64,
    /// Largest mixture volume imbalance before the last pressure correction,
    /// as a volume fraction per step [-].
    pub mixture_residual: f64,
    /// Largest volume-fraction change in the last outer iteration [-].
    pub alpha_change: f64,
    /// Largest gas volume balance residual of the accepted state,
    /// |a_g^{n+1} - a_g^n + dt/V sum_f a_g,f u_g A| (= the mixture volume
    /// imbalance after the last correction), as a volume fraction per step [-].
    pub gas_residual: f64,
    /// Largest pressure correction of the last outer iteration relative to
    /// the pressure range of the domain [-].
    pub pressure_change: f64,
    /// Largest Theta change of the last outer iteration relative to the
    /// largest Theta where the phase is present [-].
    pub theta_change: f64,
    /// Cells (summed over solid phases) where the positivity limiter of the
    /// volume-fraction update acted in the last outer iteration.
    pub limited_cells: usize,
}

/// Mass bookkeeping of one solid phase [kg].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MassBalance {
    /// Mass at t = 0.
    pub initial: f64,
    /// Mass now.
    pub current: f64,
    /// Integrated outflow through the outlet since t = 0 (inflow is zero: the
    /// inlet is impermeable for solids).
    pub outflow: f64,
}

impl MassBalance {
    /// |dM + outflow| / M0, the relative conservation error [-].
    pub fn relative_error(&self) -> f64 {
        (self.current - self.initial + self.outflow).abs() / self.initial.max(f64::MIN_POSITIVE)
    }
}

/// Wall-clock time spent per part of the step, summed over all attempts [s]
/// (the breakdown `cargo xtask bench cfd` prints).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Timings {
    pub closures: f64,
    pub momentum: f64,
    pub pressure: f64,
    pub volume_fraction: f64,
    pub granular_temperature: f64,
    /// Outer iterations summed over all attempts.
    pub outer_iterations: usize,
    /// Iterations (cycles) of the pressure-correction solver summed over
    /// all solves and attempts.
    pub pressure_iterations: usize,
}

/// Everything needed to restart a model exactly where it was (the FMU's
/// state get/set and the orchestrator's retry and checkpoint use it).
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    pub state: FlowState,
    pub time: f64,
    pub dt_next: f64,
    pub steps: usize,
    pub rejected: usize,
    pub balance: Vec<MassBalance>,
    /// Step n - 1 (the BDF2 momentum transient needs it to continue
    /// exactly).
    pub previous: PreviousStep,
}

/// The face velocities at the start of the last accepted step, u^(n-1) per
/// phase (gas first), and that step's size: what a BDF2 step needs besides
/// the state.
#[derive(Debug, Clone, PartialEq)]
pub struct PreviousStep {
    pub u: Vec<Vec<f64>>,
    pub w: Vec<Vec<f64>>,
    /// The last accepted step [s]; 0 when there is none (the next step is
    /// then implicit Euler).
    pub dt: f64,
}

impl PreviousStep {
    /// Takes the face velocities of `start`, the start of a step of `dt`
    /// that was just accepted, by swapping arrays (no copy): `start` gets
    /// this record's former arrays, so its velocities are stale until the
    /// caller overwrites them (`accept` copies the new state into it).
    fn take_from(&mut self, start: &mut FlowState, dt: f64) {
        assert!(
            self.u.len() == start.u.len()
                && self.w.len() == start.w.len()
                && self.u.iter().zip(&start.u).all(|(p, o)| p.len() == o.len())
                && self.w.iter().zip(&start.w).all(|(p, o)| p.len() == o.len()),
            "the previous step's velocities must have the state's shape"
        );
        std::mem::swap(&mut self.u, &mut start.u);
        std::mem::swap(&mut self.w, &mut start.w);
        self.dt = dt;
    }
}

impl Snapshot {
    /// Flattens to numbers (counts as f64, exact below 2^53), for a byte codec.
    pub fn to_values(&self) -> Vec<f64> {
        let mut v = vec![
            self.time,
            self.dt_next,
            self.steps as f64,
            self.rejected as f64,
            self.previous.dt,
        ];
        for b in &self.balance {
            v.extend([b.initial, b.current, b.outflow]);
        }
        let st = &self.state;
        for f in st
            .alpha
            .iter()
            .chain(&st.u)
            .chain(&st.w)
            .chain(std::iter::once(&st.pressure))
            .chain(&st.theta)
            .chain(&self.previous.u)
            .chain(&self.previous.w)
        {
            v.extend_from_slice(f);
        }
        v
    }
}

/// Whether two sets of per-phase arrays have the same count and lengths.
fn same_shapes(a: &[Vec<f64>], b: &[Vec<f64>]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.len() == y.len())
}

/// Why an attempt at a step failed.
#[derive(Debug, Clone)]
struct Failure(String);

/// The Euler-Euler model of one gas and N solid phases on a staggered grid.
pub struct TwoFluidModel {
    cfg: TwoFluidConfig,
    grid: Grid,
    mesh: Mesh,
    state: FlowState,
    old: FlowState,
    closures: Closures,
    sys_x: FaceSystem,
    sys_z: FaceSystem,
    /// Both limited face values of a^n per phase and face, for either
    /// flow direction (fixed through a step; `update_fluxes` picks by sign).
    alpha_candidates: Vec<UpwindCandidates>,
    alpha_face_x: Vec<Vec<f64>>,
    alpha_face_z: Vec<Vec<f64>>,
    vol_x: Vec<Vec<f64>>,
    vol_z: Vec<Vec<f64>>,
    mass_x: Vec<Vec<f64>>,
    mass_z: Vec<Vec<f64>>,
    /// The first outer iteration's face equations, kept for the later ones
    /// (`ClosureUpdate::DragAndSolidsPressure`).
    lagged_x: LaggedFaces,
    lagged_z: LaggedFaces,
    net: Vec<f64>,
    pressure: PressureCorrection,
    cell_system: FivePoint,
    correction: Vec<f64>,
    /// V / dt and dt / V of the step being attempted (set per attempt).
    rates: CellRates,
    /// Theta per solid two outer iterations back (to tell a two-cycle).
    theta_two_back: Vec<Vec<f64>>,
    force_x: Vec<Vec<f64>>,
    force_z: Vec<Vec<f64>>,
    /// The pressure the external forces could hold up across the domain,
    /// max |f| times the domain's extent along f, over phases [Pa].
    force_pressure: f64,
    /// Superficial gas velocity per inlet face [m/s].
    inlet_superficial: Vec<f64>,
    time: f64,
    dt_next: f64,
    steps: usize,
    rejected_total: usize,
    balance: Vec<MassBalance>,
    last: StepReport,
    timings: Timings,
    /// Print outer-iteration and rejection traces to stderr (environment
    /// variable TRIBOBED_CFD_TRACE set when the model was built).
    trace: bool,
    /// Step n - 1 for the BDF2 momentum transient.
    previous: PreviousStep,
}

impl TwoFluidModel {
    /// Builds the model; validates the configuration and the initial state,
    /// naming the offending key.
    pub fn new(grid: Grid, cfg: TwoFluidConfig, init: InitialState) -> Result<Self, TwoFluidError> {
        cfg.validate()?;
        let mesh = Mesh::new(&grid);
        let (nx, nz) = (mesh.nx, mesh.nz);
        if nx < 2 && nz < 2 {
            return Err(TwoFluidError::input(
                "grid",
                "needs at least 2 cells in one direction",
            ));
        }
        use crate::boundary::BoundaryKind as B;
        let sides = mesh.sides;
        if sides[0] == B::Inlet
            || sides[0] == B::Outlet
            || sides[1] == B::Inlet
            || sides[1] == B::Outlet
        {
            return Err(TwoFluidError::input(
                "grid.boundaries",
                "inlets and outlets are supported only on the south (inlet) and north (outlet) sides",
            ));
        }
        if sides[2] == B::Outlet || sides[3] == B::Inlet {
            return Err(TwoFluidError::input(
                "grid.boundaries",
                "the inlet must be the south side and the outlet the north side",
            ));
        }
        let n_s = cfg.n_solids();
        let nc = mesh.n_cells();
        if init.alpha_s.len() != n_s || init.theta.len() != n_s {
            return Err(TwoFluidError::input(
                "initial.alpha_s",
                format!(
                    "needs one field per solid phase ({n_s}), got {} / {}",
                    init.alpha_s.len(),
                    init.theta.len()
                ),
            ));
        }
        for s in 0..n_s {
            if init.alpha_s[s].len() != nc || init.theta[s].len() != nc {
                return Err(TwoFluidError::input(
                    format!("initial.alpha_s[{s}]"),
                    format!("needs {nc} cell values"),
                ));
            }
            for (name, values) in [("alpha_s", &init.alpha_s[s]), ("theta", &init.theta[s])] {
                if let Some(v) = values.iter().find(|v| !(v.is_finite() && **v >= 0.0)) {
                    return Err(TwoFluidError::input(
                        format!("initial.{name}[{s}]"),
                        format!("must be finite and >= 0, got {v}"),
                    ));
                }
            }
        }
        for c in 0..nc {
            let sum: f64 = (0..n_s).map(|s| init.alpha_s[s][c]).sum();
            if sum >= cfg.alpha_max {
                return Err(TwoFluidError::input(
                    "initial.alpha_s",
                    format!(
                        "sum of solids fractions {sum} in cell ({}, {}) is not below alpha_max = {}",
                        c % nx,
                        c / nx,
                        cfg.alpha_max
                    ),
                ));
            }
        }
        let inlet_superficial = if mesh.has_inlet() {
            let inlet = cfg.inlet.as_ref().ok_or_else(|| {
                TwoFluidError::input(
                    "inlet",
                    "the south side is an inlet but no inlet velocity is given",
                )
            })?;
            let prof = match &inlet.profile {
                Some(p) if p.len() != nx => {
                    return Err(TwoFluidError::input(
                        "inlet.profile",
                        format!("needs {nx} values (one per inlet face), got {}", p.len()),
                    ))
                }
                Some(p) => p.clone(),
                None => vec![1.0; nx],
            };
            // An inlet that would push more than the column's volume in one first step.
            let u_max = prof.iter().cloned().fold(0.0, f64::max) * inlet.superficial_velocity;
            if u_max * cfg.time_step.dt_initial > grid.lz() {
                return Err(TwoFluidError::input(
                    "inlet.superficial_velocity",
                    format!(
                        "{u_max} m/s would sweep the {} m column in one initial step of {} s",
                        grid.lz(),
                        cfg.time_step.dt_initial
                    ),
                ));
            }
            prof.iter()
                .map(|p| p * inlet.superficial_velocity)
                .collect()
        } else {
            vec![0.0; nx]
        };
        let mut state = FlowState::at_rest(
            nc,
            mesh.n_xfaces(),
            mesh.n_zfaces(),
            &init.alpha_s,
            &init.theta,
        );
        hydrostatic_pressure(&mesh, &cfg, &mut state);
        let n_p = n_s + 1;
        let solver = cfg.pressure_backend.build();
        let pressure = PressureCorrection::new(&grid, &mesh, solver);
        let mut model = Self {
            closures: Closures::new(&mesh, n_s),
            sys_x: FaceSystem::new(mesh.n_xfaces(), n_p),
            sys_z: FaceSystem::new(mesh.n_zfaces(), n_p),
            alpha_candidates: vec![UpwindCandidates::new(mesh.nx, mesh.nz); n_p],
            alpha_face_x: vec![vec![0.0; mesh.n_xfaces()]; n_p],
            alpha_face_z: vec![vec![0.0; mesh.n_zfaces()]; n_p],
            vol_x: vec![vec![0.0; mesh.n_xfaces()]; n_p],
            vol_z: vec![vec![0.0; mesh.n_zfaces()]; n_p],
            mass_x: vec![vec![0.0; mesh.n_xfaces()]; n_p],
            mass_z: vec![vec![0.0; mesh.n_zfaces()]; n_p],
            lagged_x: LaggedFaces::default(),
            lagged_z: LaggedFaces::default(),
            net: vec![0.0; nc],
            pressure,
            cell_system: FivePoint::new(nx, nz),
            correction: vec![0.0; nc],
            rates: CellRates::default(),
            theta_two_back: vec![vec![0.0; nc]; n_s],
            force_x: vec![vec![0.0; mesh.n_xfaces()]; n_s + 1],
            force_z: vec![vec![0.0; mesh.n_zfaces()]; n_s + 1],
            force_pressure: 0.0,
            inlet_superficial,
            time: 0.0,
            dt_next: cfg.time_step.dt_initial,
            steps: 0,
            rejected_total: 0,
            balance: vec![MassBalance::default(); n_s],
            last: StepReport::default(),
            timings: Timings::default(),
            trace: std::env::var_os("TRIBOBED_CFD_TRACE").is_some(),
            previous: PreviousStep {
                u: state.u.clone(),
                w: state.w.clone(),
                dt: 0.0,
            },
            old: state.clone(),
            state,
            mesh,
            grid,
            cfg,
        };
        model.set_inlet_velocity();
        model.old.copy_from(&model.state);
        for s in 0..n_s {
            let m = model.solid_mass(s);
            model.balance[s] = MassBalance {
                initial: m,
                current: m,
                outflow: 0.0,
            };
        }
        Ok(model)
    }

    /// Sets the velocity of the gas at the inlet faces from U0 and the gas
    /// fraction of the first row (so that a_g u_g = U0 there).
    fn set_inlet_velocity(&mut self) {
        if !self.mesh.has_inlet() {
            return;
        }
        for i in 0..self.mesh.nx {
            let f = self.mesh.zface(i, 0);
            let ag = self.state.alpha[0][self.mesh.cell(i, 0)];
            self.state.w[0][f] = self.inlet_superficial[i] / ag;
            for kp in 1..self.state.n_phases() {
                self.state.w[kp][f] = 0.0;
            }
        }
    }

    /// Simulated time [s].
    pub fn time(&self) -> f64 {
        self.time
    }
    /// The configuration.
    pub fn config(&self) -> &TwoFluidConfig {
        &self.cfg
    }
    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }
    /// The closures of the last outer iteration.
    pub(crate) fn closures(&self) -> &Closures {
        &self.closures
    }
    /// The cached staggered-mesh metric.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }
    /// The current flow state.
    pub fn state(&self) -> &FlowState {
        &self.state
    }
    /// The last accepted step.
    pub fn last_step(&self) -> StepReport {
        self.last
    }
    /// The pressure-correction system `A p' = b` of the last outer iteration
    /// (of the last attempt, accepted or not): the operator `sum_k a_k d_k`
    /// on the faces with its boundary conditions, and `b`, minus the net
    /// volume outflow per cell [m^3/s]. `None` before the first step. For
    /// the linear-solver benches and tests, which take real operators of a
    /// bubbling bed from here.
    pub fn pressure_correction_system(&self) -> Option<(&DiffusionOperator, &[f64])> {
        self.pressure.system()
    }
    /// Accepted steps and rejected attempts so far.
    pub fn step_counts(&self) -> (usize, usize) {
        (self.steps, self.rejected_total)
    }
    /// The step the policy proposes next [s] (the `max_stable_step` the
    /// orchestrator's adaptive exchange reads).
    pub fn max_stable_step(&self) -> f64 {
        self.dt_next
    }
    /// Time spent per part of the step so far.
    pub fn timings(&self) -> Timings {
        self.timings
    }
    /// Mass bookkeeping of solid phase `s`.
    pub fn mass_balance(&self, s: usize) -> MassBalance {
        self.balance[s]
    }
    /// Final volume fluxes of phase `k` on the x- and z-faces of the last step [m^3/s].
    pub fn volume_fluxes(&self, k: usize) -> (&[f64], &[f64]) {
        (&self.vol_x[k], &self.vol_z[k])
    }

    /// Changes the superficial gas velocity U0 of the inlet [m/s] (the
    /// profile, if any, scales with it), e.g. for a velocity sweep.
    pub fn set_superficial_velocity(&mut self, u0: f64) -> Result<(), TwoFluidError> {
        if !(u0.is_finite() && u0 >= 0.0) {
            return Err(TwoFluidError::input(
                "inlet.superficial_velocity",
                format!("must be finite and >= 0, got {u0}"),
            ));
        }
        let inlet = self
            .cfg
            .inlet
            .as_mut()
            .ok_or_else(|| TwoFluidError::input("inlet", "this model has no inlet"))?;
        inlet.superficial_velocity = u0;
        for (i, v) in self.inlet_superficial.iter_mut().enumerate() {
            let profile = inlet.profile.as_ref().map(|p| p[i]).unwrap_or(1.0);
            *v = u0 * profile;
        }
        Ok(())
    }

    /// A copy of the model's evolving state.
    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            state: self.state.clone(),
            time: self.time,
            dt_next: self.dt_next,
            steps: self.steps,
            rejected: self.rejected_total,
            balance: self.balance.clone(),
            previous: self.previous.clone(),
        }
    }

    /// Returns to a snapshot taken from a model of the same grid and phases.
    pub fn restore(&mut self, snap: &Snapshot) -> Result<(), TwoFluidError> {
        let same = snap.state.alpha.len() == self.state.alpha.len()
            && snap.state.theta.len() == self.state.theta.len()
            && snap.state.pressure.len() == self.state.pressure.len()
            && same_shapes(&snap.state.u, &self.state.u)
            && same_shapes(&snap.state.w, &self.state.w)
            && snap.balance.len() == self.balance.len()
            && same_shapes(&snap.previous.u, &self.state.u)
            && same_shapes(&snap.previous.w, &self.state.w);
        if !same {
            return Err(TwoFluidError::input(
                "state",
                "snapshot does not match this model's grid and phases",
            ));
        }
        self.state.copy_from(&snap.state);
        self.old.copy_from(&snap.state);
        self.previous.clone_from(&snap.previous);
        self.time = snap.time;
        self.dt_next = snap.dt_next;
        self.steps = snap.steps;
        self.rejected_total = snap.rejected;
        self.balance.clone_from(&snap.balance);
        Ok(())
    }

    /// Rebuilds a snapshot from [`Snapshot::to_values`] for this model's sizes.
    pub fn snapshot_from_values(&self, v: &[f64]) -> Result<Snapshot, TwoFluidError> {
        let mut snap = self.snapshot();
        let need = snap.to_values().len();
        if v.len() != need {
            return Err(TwoFluidError::input(
                "state",
                format!("expected {need} values, got {}", v.len()),
            ));
        }
        snap.time = v[0];
        snap.dt_next = v[1];
        snap.steps = v[2] as usize;
        snap.rejected = v[3] as usize;
        snap.previous.dt = v[4];
        let mut at = 5;
        for b in snap.balance.iter_mut() {
            b.initial = v[at];
            b.current = v[at + 1];
            b.outflow = v[at + 2];
            at += 3;
        }
        let st = &mut snap.state;
        for f in st
            .alpha
            .iter_mut()
            .chain(st.u.iter_mut())
            .chain(st.w.iter_mut())
            .chain(std::iter::once(&mut st.pressure))
            .chain(st.theta.iter_mut())
            .chain(snap.previous.u.iter_mut())
            .chain(snap.previous.w.iter_mut())
        {
            let n = f.len();
            f.copy_from_slice(&v[at..at + n]);
            at += n;
        }
        if !(snap.time.is_finite() && snap.dt_next > 0.0 && snap.previous.dt >= 0.0)
            || v.iter().any(|x| !x.is_finite())
        {
            return Err(TwoFluidError::input(
                "state",
                "non-finite or impossible values",
            ));
        }
        Ok(snap)
    }

    /// Sets the external force density on solid phase `s` (the Lorentz force)
    /// on the x- and z-faces [N/m^3]; it stays until changed.
    pub fn set_external_force(
        &mut self,
        s: usize,
        fx: &[f64],
        fz: &[f64],
    ) -> Result<(), TwoFluidError> {
        if s >= self.cfg.n_solids() {
            return Err(TwoFluidError::input(
                "external_force",
                format!("no solid phase {s}"),
            ));
        }
        self.set_phase_force(s + 1, fx, fz)
    }

    /// Sets the external force density on phase `k` (0 the gas, 1.. the
    /// solids) on the x- and z-faces [N/m^3]: a body-force source in the
    /// phase's momentum equation (physics.md 1.1's F term), e.g. the
    /// momentum source of a manufactured solution; it stays until changed.
    pub fn set_phase_force(
        &mut self,
        k: usize,
        fx: &[f64],
        fz: &[f64],
    ) -> Result<(), TwoFluidError> {
        if k >= self.force_x.len() {
            return Err(TwoFluidError::input(
                "external_force",
                format!(
                    "no phase {k} (0 is the gas, 1..={} the solids)",
                    self.cfg.n_solids()
                ),
            ));
        }
        if fx.len() != self.force_x[k].len() || fz.len() != self.force_z[k].len() {
            return Err(TwoFluidError::input(
                "external_force",
                format!(
                    "needs {} x-face and {} z-face values, got {} and {}",
                    self.force_x[k].len(),
                    self.force_z[k].len(),
                    fx.len(),
                    fz.len()
                ),
            ));
        }
        if fx.iter().chain(fz).any(|v| !v.is_finite()) {
            return Err(TwoFluidError::input(
                "external_force",
                "values must be finite",
            ));
        }
        self.force_x[k].copy_from_slice(fx);
        self.force_z[k].copy_from_slice(fz);
        let largest = |f: &[Vec<f64>]| f.iter().flatten().fold(0.0, |m: f64, v| m.max(v.abs()));
        let (lx, lz) = (
            self.mesh.dx.iter().sum::<f64>(),
            self.mesh.dz.iter().sum::<f64>(),
        );
        self.force_pressure = (largest(&self.force_x) * lx).max(largest(&self.force_z) * lz);
        Ok(())
    }

    fn solid_mass(&self, s: usize) -> f64 {
        let rho = self.cfg.solids[s].density;
        self.state.alpha[s + 1]
            .iter()
            .zip(&self.mesh.volume)
            .map(|(a, v)| rho * a * v)
            .sum()
    }

    /// Advances to `t_end` [s] with as many accepted steps as needed.
    pub fn advance_to(&mut self, t_end: f64) -> Result<(), TwoFluidError> {
        while self.time < t_end * (1.0 - 1e-14) {
            let dt_max = t_end - self.time;
            self.step(dt_max)?;
        }
        Ok(())
    }

    /// One accepted step of at most `dt_max` [s]; failing attempts are
    /// rejected and retried smaller, down to dt_min.
    pub fn step(&mut self, dt_max: f64) -> Result<StepReport, TwoFluidError> {
        if dt_max.is_nan() || dt_max <= 0.0 {
            return Err(TwoFluidError::input(
                "dt_max",
                format!("a step needs a positive bound, got {dt_max}"),
            ));
        }
        let policy = self.cfg.time_step;
        let proposal = self.dt_next;
        let mut dt = proposal.min(dt_max);
        let mut rejected = 0;
        loop {
            match self.attempt(dt) {
                Ok(mut report) => {
                    report.rejected = rejected;
                    self.accept(&report);
                    // Without a rejection the step was the proposal, or the
                    // proposal cut short by `dt_max`, and grows as if it
                    // had been the proposal (TimeStepPolicy::next_after_cut,
                    // which is `next` for an uncut step); after one, it
                    // grows from the retried step.
                    let proposed = if rejected == 0 { proposal } else { dt };
                    self.dt_next = policy.next_after_cut(
                        dt,
                        proposed,
                        report.courant,
                        report.gas_courant,
                        report.outer_iterations,
                    );
                    self.last = report;
                    return Ok(report);
                }
                Err(Failure(why)) => {
                    if self.trace {
                        eprintln!("reject t {:.4} dt {dt:.3e}: {why}", self.time);
                    }
                    self.state.copy_from(&self.old);
                    rejected += 1;
                    self.rejected_total += 1;
                    dt *= policy.shrink;
                    if dt < policy.dt_min {
                        return Err(TwoFluidError::StepFailed {
                            time: self.time,
                            dt,
                            dt_min: policy.dt_min,
                            diagnosis: why,
                        });
                    }
                }
            }
        }
    }

    fn accept(&mut self, report: &StepReport) {
        self.time += report.dt;
        self.steps += 1;
        let nz = self.mesh.nz;
        for s in 0..self.cfg.n_solids() {
            if self.mesh.has_outlet() {
                let out: f64 = (0..self.mesh.nx)
                    .map(|i| self.vol_z[s + 1][self.mesh.zface(i, nz)])
                    .sum();
                self.balance[s].outflow += report.dt * self.cfg.solids[s].density * out;
            }
            self.balance[s].current = self.solid_mass(s);
        }
        // The step's start becomes the previous step (by a swap), then the
        // accepted state the start of the next one (every field copied).
        self.previous.take_from(&mut self.old, report.dt);
        self.old.copy_from(&self.state);
    }

    /// Face volume fractions (TVD of a^n, upwinded by the current velocity)
    /// and volume/mass fluxes of every phase; a solid's only on the faces of
    /// the first `solids_rows` cell rows, zero above them (their cells hold
    /// less than `volume_fraction::EMPTY`, whose traces send nothing).
    /// Always inlined: into `attempt`'s AVX2 copy (crate::simd).
    #[inline(always)]
    fn update_fluxes(&mut self, solids_rows: usize) {
        let nx = self.mesh.nx;
        for kp in 0..self.state.n_phases() {
            let m = &self.mesh;
            let rows = phase_rows(m.nz, solids_rows, kp);
            self.alpha_candidates[kp].select_rows(
                &self.state.u[kp],
                &self.state.w[kp],
                (&mut self.alpha_face_x[kp], &mut self.alpha_face_z[kp]),
                rows,
            );
            if m.has_inlet() {
                for i in 0..nx {
                    let f = m.zface(i, 0);
                    self.alpha_face_z[kp][f] = if kp == 0 {
                        self.state.alpha[0][m.cell(i, 0)]
                    } else {
                        0.0
                    };
                }
            }
            self.phase_fluxes(kp, rows);
        }
    }

    /// Volume and mass fluxes of phase `kp` from its current face volume
    /// fractions and face velocities, on the faces of the first `rows` cell
    /// rows (zero above them). Always inlined: into the AVX2 copies of
    /// `attempt` and the gas residual (crate::simd).
    #[inline(always)]
    fn phase_fluxes(&mut self, kp: usize, rows: usize) {
        live_face_volume_fluxes(
            &self.mesh,
            (&self.alpha_face_x[kp], &self.alpha_face_z[kp]),
            (&self.state.u[kp], &self.state.w[kp]),
            (&mut self.vol_x[kp], &mut self.vol_z[kp]),
            rows,
        );
        let rho = if kp == 0 {
            self.cfg.gas.density
        } else {
            self.cfg.solids[kp - 1].density
        };
        for (mass, vol) in self.mass_x[kp].iter_mut().zip(&self.vol_x[kp]) {
            *mass = rho * vol;
        }
        for (mass, vol) in self.mass_z[kp].iter_mut().zip(&self.vol_z[kp]) {
            *mass = rho * vol;
        }
    }

    /// One attempt at a step of size `dt` from `self.old`.
    fn attempt(&mut self, dt: f64) -> Result<StepReport, Failure> {
        // Compiled for AVX2 where the CPU has it (the same bits: crate::simd):
        // the loops of the outer iteration written here (the convergence
        // tests, Theta's relaxation); the passes it calls dispatch on their
        // own.
        attempt_dispatched(self, dt)
    }

    /// [`Self::attempt`]'s body.
    #[inline(always)]
    fn attempt_inline(&mut self, dt: f64) -> Result<StepReport, Failure> {
        let n_s = self.cfg.n_solids();
        let outer = self.cfg.outer;
        let mut report = StepReport {
            dt,
            ..Default::default()
        };
        let mut converged = false;
        // Theta's iteration can lock into a period-2 cycle (scene D: Theta
        // alternating between two fields 30 % apart while everything else
        // has converged). Once an iterate is closer to the one two
        // iterations back than to the last one, Theta is under-relaxed by
        // `outer.theta_stall_relaxation` for the rest of the attempt, which
        // removes a two-cycle (a factor -1 becomes 1 - 2 w = 0) and leaves
        // monotone convergence alone.
        let mut theta_damped = false;
        self.rates.set(&self.mesh, dt);
        // The rows the solids can reach this step (all of them unless the
        // freeboard is skipped).
        let solids_rows = if outer.skip_solids_free_rows {
            solids_rows(self.mesh.nx, self.mesh.nz, &self.old.alpha[1..])
        } else {
            self.mesh.nz
        };
        for kp in 0..self.alpha_candidates.len() {
            let inflow = if kp == 0 { 1.0 } else { 0.0 };
            let rows = phase_rows(self.mesh.nz, solids_rows, kp);
            self.alpha_candidates[kp].compute_rows(
                self.cfg.convection,
                &self.old.alpha[kp],
                inflow,
                rows,
            );
        }
        // The coefficients linearised once per step (ClosureUpdate::
        // DragAndSolidsPressure; not under BDF2, see there).
        let lag = outer.closure_update == ClosureUpdate::DragAndSolidsPressure
            && self.cfg.time_step.momentum_scheme == MomentumTimeScheme::ImplicitEuler;
        let every_iteration = outer.closure_update == ClosureUpdate::EveryIteration
            || (outer.closure_update == ClosureUpdate::DragAndSolidsPressure && !lag);
        for it in 0..outer.max_iterations {
            let t0 = Instant::now();
            self.timings.outer_iterations += 1;
            self.set_inlet_velocity();
            if it == 0 || every_iteration {
                self.closures
                    .evaluate(&self.mesh, &self.cfg, &self.state, solids_rows);
            } else if lag {
                self.closures.update_drag_and_solids_pressure(
                    &self.mesh,
                    &self.cfg,
                    &self.state,
                    solids_rows,
                );
            } else {
                self.closures.update_solids_pressure(
                    &self.mesh,
                    &self.cfg,
                    &self.state,
                    solids_rows,
                );
            }
            let t1 = Instant::now();
            self.timings.closures += (t1 - t0).as_secs_f64();
            // The assembly's mass fluxes; a refresh reads none (the sweeps'
            // fluxes are formed after them).
            if !(lag && it > 0) {
                self.update_fluxes(solids_rows);
            }
            {
                let inp = MomentumInputs {
                    mesh: &self.mesh,
                    cfg: &self.cfg,
                    closures: &self.closures,
                    old: &self.old,
                    mass_x: &self.mass_x,
                    mass_z: &self.mass_z,
                    force_x: &self.force_x,
                    force_z: &self.force_z,
                    dt,
                    solids_rows,
                    bdf2: (self.cfg.time_step.momentum_scheme == MomentumTimeScheme::Bdf2
                        && self.previous.dt > 0.0)
                        .then(|| Bdf2History {
                            u: &self.previous.u,
                            w: &self.previous.w,
                            omega: dt / self.previous.dt,
                        }),
                };
                let lagged = (&mut self.lagged_x, &mut self.lagged_z);
                if lag && it > 0 {
                    let kept = (&*lagged.0, &*lagged.1);
                    lagged_coefficients::refresh(
                        &inp,
                        &self.state,
                        (&mut self.sys_x, &mut self.sys_z),
                        kept,
                    );
                } else {
                    assemble_x(&inp, &self.state, &mut self.sys_x);
                    assemble_z(&inp, &self.state, &mut self.sys_z);
                    if lag {
                        lagged_coefficients::store(
                            &inp,
                            &self.state,
                            (&self.sys_x, &self.sys_z),
                            lagged,
                        );
                    }
                }
            }
            self.sys_x.update_dhat();
            self.sys_z.update_dhat();
            let t2 = Instant::now();
            self.timings.momentum += (t2 - t1).as_secs_f64();
            let mut imbalance = 0.0;
            let mut pressure_change: f64 = 0.0;
            // Momentum sweeps and pressure corrections, PISO-like: later
            // correctors re-sweep the momentum equations with the same
            // coefficients before correcting again (cheaper than another
            // outer iteration: no closures, continuity or Theta).
            for corrector in 0..outer.pressure_correctors {
                for _ in 0..outer.momentum_sweeps {
                    let sweep = match outer.momentum_sweep_order {
                        SweepOrder::RowJacobi => sweep_xz_row_jacobi,
                        // sweep_x then sweep_z, in one pass (bit for bit).
                        SweepOrder::GaussSeidel => sweep_xz,
                    };
                    sweep(
                        &self.mesh,
                        (&self.sys_x, &self.sys_z),
                        &self.state.pressure,
                        (&mut self.state.u, &mut self.state.w),
                    );
                }
                // Mixture volume balance of the predicted velocities.
                self.update_fluxes(solids_rows);
                net_outflow(&self.mesh, &self.vol_x, &self.vol_z, &mut self.net);
                let imbalance_now = self
                    .net
                    .iter()
                    .zip(&self.rates.dt_per_volume)
                    .map(|(n, dt_per_v)| (n * dt_per_v).abs())
                    .fold(0.0, f64::max);
                if corrector == 0 {
                    imbalance = imbalance_now;
                    report.mixture_residual = imbalance;
                }
                // The multigrid preconditioner's coarse levels are made in
                // the step's first solve; the later ones renew only its
                // finest level (docs/two-fluid.md "Run time", seventh
                // session: 3.6 % fewer instructions, the same outer
                // iterations).
                self.pressure.reuse_coarse_levels(it > 0 || corrector > 0);
                let stats = self
                    .pressure
                    .solve(
                        &self.mesh,
                        &self.net,
                        &self.alpha_face_x,
                        &self.alpha_face_z,
                        &self.sys_x,
                        &self.sys_z,
                        outer.pressure_tolerance,
                    )
                    .map_err(|e| Failure(format!("pressure correction: {e}")))?;
                self.timings.pressure_iterations += stats.iterations;
                pressure_change += self
                    .pressure
                    .correction
                    .iter()
                    .fold(0.0, |m: f64, v| m.max(v.abs()));
                self.apply_pressure_correction(outer.pressure_relaxation);
            }
            pressure_change /= self.pressure_scale();
            let t3 = Instant::now();
            // Sweeps and pressure solves of the correctors, together.
            self.timings.pressure += (t3 - t2).as_secs_f64();
            // Solids continuity with the implicit solids-pressure correction.
            let mut alpha_change: f64 = 0.0;
            let mut limited = 0;
            for s in 0..n_s {
                let kp = s + 1;
                let rep = solve_solid_continuity(
                    &self.mesh,
                    s,
                    &self.rates,
                    outer.solids_pressure_response,
                    &self.old.alpha[kp],
                    &mut self.state.alpha[kp],
                    &self.alpha_face_x,
                    &self.alpha_face_z,
                    &mut self.state.u,
                    &mut self.state.w,
                    &self.closures.solids_pressure_derivative[s],
                    &self.sys_x,
                    &self.sys_z,
                    &mut self.cell_system,
                    &mut self.correction,
                    &mut self.vol_x,
                    &mut self.vol_z,
                    outer.volume_fraction_tolerance,
                    solids_rows,
                );
                alpha_change = alpha_change.max(rep.max_change);
                limited += rep.limited_cells;
            }
            self.state.update_gas_fraction();
            let gas_residual = self.gas_volume_residual();
            let t4 = Instant::now();
            self.timings.volume_fraction += (t4 - t3).as_secs_f64();
            // Granular temperature.
            let mut theta_change: f64 = 0.0;
            for s in 0..n_s {
                let mut theta = std::mem::take(&mut self.state.theta[s]);
                self.correction.copy_from_slice(&theta);
                let inp = ThetaInputs {
                    mesh: &self.mesh,
                    phase: &self.cfg.solids[s],
                    s,
                    closures: &self.closures,
                    alpha_old: &self.old.alpha[s + 1],
                    alpha: &self.state.alpha[s + 1],
                    theta_old: &self.old.theta[s],
                    vol_x: &self.vol_x[s + 1],
                    vol_z: &self.vol_z[s + 1],
                    dt,
                    rows: solids_rows,
                    tolerance: outer.theta_solver_tolerance,
                };
                match self.cfg.granular_temperature {
                    GranularTemperatureModel::Transport => {
                        solve_granular_temperature(&inp, &mut theta, &mut self.cell_system);
                    }
                    GranularTemperatureModel::Algebraic => {
                        solve_algebraic_granular_temperature(&inp, &mut theta);
                    }
                    GranularTemperatureModel::Prescribed => {}
                }
                // Under-relaxation of Theta between outer iterations (damps the
                // Theta - solids stress - strain feedback of the iteration).
                let w = if theta_damped {
                    outer.theta_relaxation.min(outer.theta_stall_relaxation)
                } else {
                    outer.theta_relaxation
                };
                if w < 1.0 {
                    for (t, prev) in theta.iter_mut().zip(&self.correction) {
                        *t = prev + w * (*t - prev);
                    }
                }
                // Convergence of Theta where the phase is present, relative to its
                // largest value there.
                let alpha = &self.state.alpha[s + 1];
                let back = &mut self.theta_two_back[s];
                let mut scale: f64 = 1e-300;
                let mut change: f64 = 0.0;
                let mut return_to: f64 = 0.0;
                for c in 0..theta.len() {
                    if alpha[c] >= PRESENT {
                        scale = scale.max(theta[c]);
                        change = change.max((theta[c] - self.correction[c]).abs());
                        return_to = return_to.max((theta[c] - back[c]).abs());
                    }
                }
                back.copy_from_slice(&self.correction);
                theta_change = theta_change.max(change / scale);
                if it >= 2
                    && change / scale >= outer.theta_tolerance
                    && oscillates(change, return_to)
                {
                    theta_damped = true;
                }
                self.state.theta[s] = theta;
            }
            self.timings.granular_temperature += t4.elapsed().as_secs_f64();
            report.outer_iterations = it + 1;
            report.alpha_change = alpha_change;
            report.gas_residual = gas_residual;
            report.pressure_change = pressure_change;
            report.theta_change = theta_change;
            report.limited_cells = limited;
            if self.trace {
                eprintln!("  it {it}: dalpha {alpha_change:.2e} imbalance {imbalance:.2e} gas residual {gas_residual:.2e} dp {pressure_change:.2e} dtheta {theta_change:.2e} limited {limited}");
            }
            // NaN counts as diverging.
            let within = gas_residual <= outer.divergence_limit;
            if it >= 1 && !within {
                return Err(Failure(format!(
                    "outer iterations diverge: gas volume residual {gas_residual:.3e} after iteration {} (divergence limit {:.1e}; volume-fraction change {alpha_change:.3e}, pressure change {pressure_change:.3e})",
                    it + 1,
                    outer.divergence_limit
                )));
            }
            if it >= 1
                && alpha_change < outer.tolerance
                && gas_residual < outer.tolerance
                && pressure_change < outer.pressure_change_tolerance
                && theta_change < outer.theta_tolerance
            {
                converged = true;
                break;
            }
        }
        self.check_state()?;
        if !converged {
            return Err(Failure(format!(
                "outer iterations did not converge in {} (volume-fraction change {:.3e} and gas volume residual {:.3e}, tolerance {:.1e}; pressure change {:.3e}, tolerance {:.1e}; Theta change {:.3e}, tolerance {:.1e})",
                outer.max_iterations,
                report.alpha_change,
                report.gas_residual,
                outer.tolerance,
                report.pressure_change,
                outer.pressure_change_tolerance,
                report.theta_change,
                outer.theta_tolerance
            )));
        }
        (report.courant, report.gas_courant) = self.courant(dt);
        if report.courant > self.cfg.time_step.courant_max {
            return Err(Failure(format!(
                "Courant number {:.3} above courant_max {}",
                report.courant, self.cfg.time_step.courant_max
            )));
        }
        Ok(report)
    }

    /// The pressure scale of the convergence test: the range of p over the
    /// cells (the bed's weight per area in a fluidized bed), and at least the
    /// pressure the external forces could hold up across the domain (in a
    /// closed box without gravity, scene D, the range is only the flow's
    /// own, a small fraction of what the Lorentz force drives), and 1e-12 Pa
    /// [Pa].
    fn pressure_scale(&self) -> f64 {
        let (lo, hi) = self
            .state
            .pressure
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                (a.min(*p), b.max(*p))
            });
        (hi - lo).max(self.force_pressure).max(1e-12)
    }

    /// Recomputes the gas volume fluxes from the final gas velocities and
    /// returns the largest gas volume balance residual per cell as a volume
    /// fraction per step (a_g = 1 - sum a_s, so it is the mixture imbalance
    /// of the final fluxes) [-], for the step being attempted (the step of
    /// `rates`).
    fn gas_volume_residual(&mut self) -> f64 {
        // Compiled for AVX2 where the CPU has it (the same bits: crate::simd).
        gas_residual_dispatched(self)
    }

    /// [`Self::gas_volume_residual`]'s body.
    #[inline(always)]
    fn gas_volume_residual_inline(&mut self) -> f64 {
        self.phase_fluxes(0, self.mesh.nz);
        let m = &self.mesh;
        self.net.iter_mut().for_each(|v| *v = 0.0);
        super::pressure_correction::accumulate_outflow(
            m,
            &self.vol_x[0],
            &self.vol_z[0],
            &mut self.net,
        );
        let n = m.n_cells();
        let (a, a_old) = (&self.state.alpha[0][..n], &self.old.alpha[0][..n]);
        let (dt_per_v, net) = (&self.rates.dt_per_volume[..n], &self.net[..n]);
        let mut worst: f64 = 0.0;
        for c in 0..n {
            let r = a[c] - a_old[c] + dt_per_v[c] * net[c];
            worst = worst.max(r.abs());
        }
        worst
    }

    /// u_k -= d_k (p'_+ - p'_-) on every active face; p += relaxation p'.
    fn apply_pressure_correction(&mut self, relaxation: f64) {
        // Compiled for AVX2 where the CPU has it (the same bits: crate::simd).
        pressure_correction_dispatched(self, relaxation)
    }

    /// [`Self::apply_pressure_correction`]'s body.
    #[inline(always)]
    fn apply_pressure_correction_inline(&mut self, relaxation: f64) {
        let m = &self.mesh;
        let (nx, nz) = (m.nx, m.nz);
        let pc = &self.pressure.correction;
        // Phase by phase over row slices (each face velocity changes once, so
        // the order does not matter; the rows index without checks per face).
        for (u, d) in self.state.u.iter_mut().zip(&self.sys_x.dhat) {
            for k in 0..nz {
                let (u, d) = (
                    &mut u[k * (nx + 1)..(k + 1) * (nx + 1)],
                    &d[k * (nx + 1)..(k + 1) * (nx + 1)],
                );
                let p = &pc[k * nx..(k + 1) * nx];
                for i in 1..nx {
                    u[i] -= d[i] * (p[i] - p[i - 1]);
                }
            }
        }
        // One row of z-faces, without a branch on the inactive faces (they
        // keep w); `above` is None for the outlet's row, where p' = 0.
        let correct_row =
            |w: &mut [f64], d: &[f64], active: &[bool], above: Option<&[f64]>, below: &[f64]| {
                let n = w.len();
                let (d, active, below) = (&d[..n], &active[..n], &below[..n]);
                match above {
                    Some(above) => {
                        let above = &above[..n];
                        for i in 0..n {
                            let corrected = w[i] - d[i] * (above[i] - below[i]);
                            w[i] = if active[i] { corrected } else { w[i] };
                        }
                    }
                    None => {
                        for i in 0..n {
                            let corrected = w[i] - d[i] * (0.0 - below[i]);
                            w[i] = if active[i] { corrected } else { w[i] };
                        }
                    }
                }
            };
        for (w, d) in self.state.w.iter_mut().zip(&self.sys_z.dhat) {
            for k in 1..=nz {
                let faces = k * nx..(k + 1) * nx;
                let above = (k < nz).then(|| &pc[k * nx..(k + 1) * nx]);
                correct_row(
                    &mut w[faces.clone()],
                    &d[faces.clone()],
                    &self.sys_z.active[faces],
                    above,
                    &pc[(k - 1) * nx..k * nx],
                );
            }
        }
        for (p, c) in self.state.pressure.iter_mut().zip(pc) {
            *p += relaxation * c;
        }
    }

    /// Outflow Courant numbers of the current velocities for a step `dt`:
    /// max over the cells where the phase is present (a_k >= [`PRESENT`]) of
    /// dt sum_out |u| A / V, (over the solid phases, of the gas); in a
    /// gas-only run (gas, 0). Where a phase is nearly absent the positivity
    /// limiter keeps its update bounded instead.
    fn courant(&self, dt: f64) -> (f64, f64) {
        let n_p = self.state.n_phases();
        let gas = self.phase_courant(0, dt);
        if n_p == 1 {
            return (gas, 0.0);
        }
        let solids = (1..n_p)
            .map(|kp| self.phase_courant(kp, dt))
            .fold(0.0, f64::max);
        (solids, gas)
    }

    /// Outflow Courant number of phase `kp` where it is present: by rows
    /// of cells, each cell's ratio formed as before (out dt / V) and the
    /// row's largest taken without a branch, so that a row vectorises.
    fn phase_courant(&self, kp: usize, dt: f64) -> f64 {
        let m = &self.mesh;
        let nx = m.nx;
        let (u, w) = (&self.state.u[kp], &self.state.w[kp]);
        let mut co: f64 = 0.0;
        for k in 0..m.nz {
            let cells = k * nx..(k + 1) * nx;
            let (alpha, volume) = (&self.old.alpha[kp][cells.clone()], &m.volume[cells]);
            let xf = k * (nx + 1)..(k + 1) * (nx + 1);
            let (ux, ax) = (&u[xf.clone()], &m.area_x[xf]);
            let (w_below, w_above) = (&w[k * nx..(k + 1) * nx], &w[(k + 1) * nx..(k + 2) * nx]);
            let area_z = &m.area_z[..nx];
            for i in 0..nx {
                let out = (ux[i + 1].max(0.0) * ax[i + 1])
                    + ((-ux[i]).max(0.0) * ax[i])
                    + (w_above[i].max(0.0) + (-w_below[i]).max(0.0)) * area_z[i];
                let ratio = out * dt / volume[i];
                // Where the phase is absent the ratio does not count (0 is
                // the fold's start, so it changes no maximum).
                let counted = if alpha[i] < PRESENT { 0.0 } else { ratio };
                co = co.max(counted);
            }
        }
        co
    }

    /// Bounds and finiteness of the state (cfd-algorithm.md invariants).
    fn check_state(&self) -> Result<(), Failure> {
        let m = &self.mesh;
        let n_s = self.cfg.n_solids();
        let at = |c: usize| format!("cell ({}, {})", c % m.nx, c / m.nx);
        for c in 0..m.n_cells() {
            let mut sum = 0.0;
            for s in 0..n_s {
                let a = self.state.alpha[s + 1][c];
                if a.is_nan() || a < 0.0 {
                    return Err(Failure(format!("alpha_s[{s}] = {a:e} < 0 in {}", at(c))));
                }
                sum += a;
                let th = self.state.theta[s][c];
                if !(th.is_finite() && th >= 0.0) {
                    return Err(Failure(format!("theta[{s}] = {th:e} in {}", at(c))));
                }
            }
            if sum.is_nan() || sum >= self.cfg.alpha_max {
                return Err(Failure(format!(
                    "sum of alpha_s = {sum} reaches alpha_max {} in {}",
                    self.cfg.alpha_max,
                    at(c)
                )));
            }
            let p = self.state.pressure[c];
            if !p.is_finite() {
                return Err(Failure(format!("pressure = {p} in {}", at(c))));
            }
        }
        for kp in 0..self.state.n_phases() {
            if let Some(v) = self.state.u[kp]
                .iter()
                .chain(&self.state.w[kp])
                .find(|v| !v.is_finite())
            {
                return Err(Failure(format!("velocity of phase {kp} = {v}")));
            }
        }
        Ok(())
    }
}

/// Hydrostatic initial pressure of the mixture, zero at the outlet face.
fn hydrostatic_pressure(mesh: &Mesh, cfg: &TwoFluidConfig, state: &mut FlowState) {
    let (nx, nz) = (mesh.nx, mesh.nz);
    for i in 0..nx {
        let mut p = 0.0;
        for k in (0..nz).rev() {
            let c = mesh.cell(i, k);
            let rho_mix = state.alpha[0][c] * cfg.gas.density
                + cfg
                    .solids
                    .iter()
                    .enumerate()
                    .map(|(s, ph)| state.alpha[s + 1][c] * ph.density)
                    .sum::<f64>();
            // Half a cell above the centre, then half below at the next cell.
            p += rho_mix * cfg.gravity * 0.5 * mesh.dz[k];
            state.pressure[c] = p;
            p += rho_mix * cfg.gravity * 0.5 * mesh.dz[k];
        }
    }
}

/// The cell rows whose faces phase `kp`'s fluxes are formed on, of `nz`:
/// every row for the gas, the solids' `solids_rows` for a solid.
fn phase_rows(nz: usize, solids_rows: usize, kp: usize) -> usize {
    if kp == 0 {
        nz
    } else {
        solids_rows
    }
}

/// The model's per-iteration passes as free functions, for
/// [`crate::simd::avx2_variant`].
#[inline(always)]
fn pressure_correction_body(m: &mut TwoFluidModel, relaxation: f64) {
    m.apply_pressure_correction_inline(relaxation)
}

#[inline(always)]
fn gas_residual_body(m: &mut TwoFluidModel) -> f64 {
    m.gas_volume_residual_inline()
}

#[inline(always)]
fn attempt_body(m: &mut TwoFluidModel, dt: f64) -> Result<StepReport, Failure> {
    m.attempt_inline(dt)
}

crate::simd::avx2_variant!(fn attempt_dispatched = attempt_body(
    m: &mut TwoFluidModel,
    dt: f64,
) -> Result<StepReport, Failure>);
crate::simd::avx2_variant!(fn pressure_correction_dispatched = pressure_correction_body(
    m: &mut TwoFluidModel,
    relaxation: f64,
));
crate::simd::avx2_variant!(fn gas_residual_dispatched = gas_residual_body(
    m: &mut TwoFluidModel,
) -> f64);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Boundaries, Geometry};

    /// A 0.4 m x 0.2 m closed box on 8 x 4 cells, a_s = 0.3 at rest, no gravity.
    fn closed_box_without_gravity() -> TwoFluidModel {
        let grid =
            Grid::uniform(Geometry::Planar, 8, 4, 0.4, 0.2, Boundaries::closed_box()).unwrap();
        let mut cfg = TwoFluidConfig::bubbling_bed();
        cfg.gravity = 0.0;
        cfg.inlet = None;
        let init = InitialState::layered(&grid, &[0.3], 1.0, 1e-4);
        TwoFluidModel::new(grid, cfg, init).unwrap()
    }

    /// The pressure scale of the convergence test is the pressure range,
    /// but at least what the external force could hold up across the box.
    #[test]
    fn the_pressure_scale_counts_the_external_force() {
        let mut model = closed_box_without_gravity();
        // At rest without gravity: no range, the floor.
        assert_eq!(model.pressure_scale(), 1e-12);
        let (nxf, nzf) = (model.mesh().n_xfaces(), model.mesh().n_zfaces());
        let mut fx = vec![0.0; nxf];
        fx[3] = -2e3;
        let mut fz = vec![0.0; nzf];
        fz[5] = 1e3;
        model.set_external_force(0, &fx, &fz).unwrap();
        // max(2e3 N/m^3 x 0.4 m, 1e3 N/m^3 x 0.2 m).
        assert!((model.pressure_scale() - 800.0).abs() < 1e-9);
        // A pressure range above it wins.
        model.state.pressure[0] = 1e4;
        assert!((model.pressure_scale() - 1e4).abs() < 1e-9);
    }

    /// The oscillation test of Theta's iteration, on linear iterations
    /// e_(k+1) = lambda e_k: it fires for lambda below -2/3 only.
    #[test]
    fn only_slow_oscillations_count_as_oscillating() {
        let fires = |lambda: f64| {
            // Errors of three successive iterates from e = 1.
            let (e0, e1, e2) = (1.0, lambda, lambda * lambda);
            oscillates((e2 - e1).abs(), (e2 - e0).abs())
        };
        for lambda in [-1.0, -0.95, -0.8, -0.7] {
            assert!(fires(lambda), "lambda {lambda}");
        }
        for lambda in [-0.6, -0.3, 0.0, 0.3, 0.55, 0.8, 0.95, 0.999] {
            assert!(!fires(lambda), "lambda {lambda}");
        }
    }

    /// A body force on the gas (phase 0) counts like a solid's; a phase or
    /// a length that does not exist is refused, naming what was wrong, and
    /// leaves the forces as they were.
    #[test]
    fn phase_forces_reach_the_gas_and_bad_ones_are_refused() {
        let mut model = closed_box_without_gravity();
        let (nxf, nzf) = (model.mesh().n_xfaces(), model.mesh().n_zfaces());
        let mut fz = vec![0.0; nzf];
        fz[5] = 1e3;
        model.set_phase_force(0, &vec![0.0; nxf], &fz).unwrap();
        assert!((model.pressure_scale() - 200.0).abs() < 1e-9);
        let e = model.set_phase_force(2, &vec![0.0; nxf], &fz).unwrap_err();
        assert!(e.to_string().contains("no phase 2"), "{e}");
        let e = model.set_phase_force(1, &[0.0; 3], &fz).unwrap_err();
        assert!(e.to_string().contains("needs 36 x-face"), "{e}");
        let e = model
            .set_external_force(1, &vec![0.0; nxf], &fz)
            .unwrap_err();
        assert!(e.to_string().contains("no solid phase 1"), "{e}");
        assert_eq!(model.force_z[0][5], 1e3);
        assert!(model.force_z[1].iter().all(|f| *f == 0.0));
    }
}
