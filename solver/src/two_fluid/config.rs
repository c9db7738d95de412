//! Configuration of the two-fluid model: phases, closures, boundary data,
//! and the numerical policy. Every field has a documented default
//! ([`TwoFluidConfig::bubbling_bed`] is scene A's set-up) and is validated by
//! [`TwoFluidConfig::validate`], which names the offending key.

use super::drag::DragLaw;
use super::error::TwoFluidError;
use super::friction::{FrictionModel, FrictionalViscosity};
use super::time_step::TimeStepPolicy;
use crate::linear::Backend;
use crate::operators::Limiter;

/// The continuous gas phase (laminar, incompressible).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GasPhase {
    /// Density rho_g [kg/m^3] (default 1.18, air at ambient conditions).
    pub density: f64,
    /// Dynamic viscosity mu_g [Pa s] (default 1.8e-5).
    pub viscosity: f64,
}

impl Default for GasPhase {
    fn default() -> Self {
        Self {
            density: 1.18,
            viscosity: 1.8e-5,
        }
    }
}

/// One solid phase (monodisperse spheres).
#[derive(Debug, Clone, PartialEq)]
pub struct SolidPhase {
    /// Name used in outputs and messages.
    pub name: String,
    /// Particle density rho_s [kg/m^3].
    pub density: f64,
    /// Particle diameter d_s [m].
    pub diameter: f64,
    /// Particle-particle restitution coefficient e [-] (default 0.9).
    pub restitution: f64,
}

impl SolidPhase {
    /// MGB glass beads of cases.md: rho 2476.1 kg/m^3, d_Sauter 264 um, e 0.9.
    pub fn mgb() -> Self {
        Self {
            name: "MGB".into(),
            density: 2476.1,
            diameter: 264e-6,
            restitution: 0.9,
        }
    }
}

/// Gas inflow through the south side.
#[derive(Debug, Clone, PartialEq)]
pub struct Inlet {
    /// Superficial gas velocity U0 = a_g U_g [m/s] (scene A: 0.1417).
    pub superficial_velocity: f64,
    /// Optional multiplier per inlet face (length nx), e.g. an off-centre jet;
    /// its area-weighted mean need not be 1 (the inflow is U0 times it).
    pub profile: Option<Vec<f64>>,
}

impl Inlet {
    /// U0 [m/s] with a steady jet (cases.md scene A trigger): the faces of the
    /// `nx` whose centres lie in `[start, start + width)` of the distributor
    /// width (fractions, 0..1) get `factor` times U0, the others U0.
    pub fn with_jet(
        superficial_velocity: f64,
        nx: usize,
        start: f64,
        width: f64,
        factor: f64,
    ) -> Self {
        let profile = (0..nx)
            .map(|i| {
                let x = (i as f64 + 0.5) / nx as f64;
                if x >= start && x < start + width {
                    factor
                } else {
                    1.0
                }
            })
            .collect();
        Self {
            superficial_velocity,
            profile: Some(profile),
        }
    }
}

/// Outer-iteration controls of one time step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OuterIteration {
    /// Most outer iterations per step before the step is rejected (default
    /// 30). An attempt that diverges is abandoned at once
    /// (`divergence_limit`), so this limit only meets slowly converging
    /// steps, which a retry at half the step pays for twice: on scene A 20 x
    /// 84 to 1 s, 12 rejected 7 steps and took 7 % more outer iterations
    /// than 30 (62 % more at a tolerance of 1e-4).
    pub max_iterations: usize,
    /// Convergence tolerance: the largest change of a volume fraction in an
    /// outer iteration and the largest gas volume balance residual of the
    /// result (both as a volume fraction per step) [-] (default 3e-3; with
    /// the gas Courant target 0.5 the bench's rows then match a Courant-0.1
    /// run converged to 1e-4, docs/two-fluid.md "Run time", its "Defaults" part).
    pub tolerance: f64,
    /// Convergence tolerance of the pressure: the largest pressure correction
    /// of an outer iteration relative to the pressure range of the domain [-]
    /// (default 3e-3: 7.5 Pa in scene A's 2.5 kPa bed, against a dP std of
    /// 9-75 Pa. At the gas Courant target 0.5 it is what ends most steps'
    /// iterations; with 3e-3 / 3e-3 instead of 1e-3 / 3e-4 scene A on 20 x 84
    /// took 4.08 instead of 5.39 outer iterations per step for the same dP
    /// std within its sampling error).
    pub pressure_change_tolerance: f64,
    /// Convergence tolerance of the granular temperature: largest change in an
    /// outer iteration relative to the largest Theta where the phase is
    /// present [-] (default 2e-2: Theta is a secondary variable, and its
    /// convergence does not affect mass conservation).
    pub theta_tolerance: f64,
    /// Under-relaxation of Theta between outer iterations, in (0, 1] (default 1).
    pub theta_relaxation: f64,
    /// Under-relaxation of Theta for the rest of a step's outer iterations
    /// once Theta oscillates (from the third iteration on, while its change
    /// is above `theta_tolerance`, an iterate lies closer to the one two
    /// iterations back than to the last one): it removes the period-2
    /// cycle Theta's iteration can lock into (scene D to 0.5 s: the 2 steps
    /// rejected for a Theta change of 0.3 with everything else converged)
    /// and leaves monotone convergence alone. 1 switches it off [-]
    /// (default 0.5).
    pub theta_stall_relaxation: f64,
    /// Sweeps of the momentum equations per outer iteration (default 2).
    pub momentum_sweeps: usize,
    /// The order in which a sweep visits the faces (default
    /// [`SweepOrder::RowJacobi`]).
    pub momentum_sweep_order: SweepOrder,
    /// Pressure corrections per outer iteration, each after fresh momentum
    /// sweeps with the same coefficients (PISO-like; default 1: on scene A a
    /// second corrector cut the outer iterations by only 4 %).
    pub pressure_correctors: usize,
    /// Under-relaxation of the pressure correction (default 1: the
    /// transient term keeps the correction well scaled at Courant <= 1).
    pub pressure_relaxation: f64,
    /// Relative residual reduction of each pressure-correction solve
    /// (default 1e-1, about one MG-PCG iteration: the correction is solved
    /// afresh in each outer iteration; on scene A with the defaults 1e-1 took
    /// the same steps and 0.3-1.7 % more outer iterations than 1e-2, with
    /// half the solver iterations and the same regime statistics within
    /// their sampling errors, docs/two-fluid.md "Run time").
    pub pressure_tolerance: f64,
    /// Relative residual reduction of the implicit solids-pressure
    /// correction's CG solve (default 1e-4; mass conservation does not depend
    /// on it).
    pub volume_fraction_tolerance: f64,
    /// Relative residual of each Theta solve, by symmetric Gauss-Seidel
    /// sweeps (default 1e-4; Theta is iterated to `theta_tolerance` by the
    /// outer iterations anyway). On scene A 20 x 84 to 0.5 s (`NOISE=1
    /// THLIN=T target/release/examples/bubbling_bed 20 84 0.5`) 1e-4 took
    /// 1.0 sweeps per solve against 2.5 with the former 1e-9, and the same
    /// 89 steps, 705 outer iterations, dP and bed height.
    pub theta_solver_tolerance: f64,
    /// Which closures follow the outer iterations (default
    /// [`ClosureUpdate::DragAndSolidsPressure`]; until 2026-12-17
    /// [`ClosureUpdate::EveryIteration`]).
    pub closure_update: ClosureUpdate,
    /// How the implicit solids-pressure correction moves the phases
    /// (default [`SolidsPressureResponse::MixtureConstrained`]).
    pub solids_pressure_response: SolidsPressureResponse,
    /// Divergence limit: from the second outer iteration on, a gas volume
    /// balance residual above this (a volume fraction per step) ends the
    /// attempt at once; the step is rejected and retried smaller without
    /// spending the remaining iterations [-] (default 0.05, 50x the
    /// tolerance; on scene A converging steps show 1e-4 or less from the
    /// second iteration, diverging ones 0.1 to 1e6).
    pub divergence_limit: f64,
    /// Skip the solids work (closures, solids momentum, continuity, Theta)
    /// in the cell rows above the highest row holding a solids fraction of
    /// at least [`super::volume_fraction::EMPTY`] plus
    /// [`super::solids_region::MARGIN`]: those rows keep their solids
    /// fractions (zero, or traces below EMPTY, which send nothing) exactly
    /// through the step ([`super::solids_region`] says why). Default true;
    /// false solves every row (for comparison).
    pub skip_solids_free_rows: bool,
}

/// The granular-temperature model (physics.md 1.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GranularTemperatureModel {
    /// The Theta transport equation: accumulation, convection, conduction,
    /// shear production, compression work, dissipation, drag sink.
    #[default]
    Transport,
    /// Local equilibrium (physics.md 1.3's "algebraic Theta"): production
    /// by shear and compression balances collisional dissipation and the
    /// drag sink in each cell, with no accumulation, convection or
    /// conduction; cheaper, and Theta has no memory between steps.
    Algebraic,
    /// Theta held at its initial field for the whole run (no transport, no
    /// equilibrium): a granular temperature imposed from outside. For
    /// verification (the manufactured-solution test prescribes a smooth
    /// Theta(x, z) so that the solids pressure and viscosity are known
    /// closures of the manufactured fields) and for studies of the flow at
    /// a given granular temperature.
    Prescribed,
}

/// How a momentum sweep visits the faces of each family (both converge to
/// the same discrete equations through the outer iterations; the order
/// changes only the iterate of each sweep).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SweepOrder {
    /// Jacobi along each row of faces, Gauss-Seidel from row to row (the
    /// row below just solved): each row in loops that vectorise
    /// (`row_jacobi_sweep.rs`). The default since 2026-12-18: on scene A
    /// 40 x 167 4 % less CPU per outer iteration than `GaussSeidel`, the
    /// same outer iterations per step and the same regime statistics within
    /// their errors (docs/two-fluid.md "Twelfth session").
    #[default]
    RowJacobi,
    /// Lexicographic Gauss-Seidel, each face with the one just solved
    /// beside it (`momentum::sweep_xz`; the default until 2026-12-18).
    GaussSeidel,
}

/// Which closures are re-evaluated in the outer iterations after the first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ClosureUpdate {
    /// Only g0 and the solids pressure P_s with dP_s/da_s follow the iterate
    /// (the implicit volume-fraction correction converges to the nonlinear
    /// P_s, whose stiffness near packing keeps a_s below a_max); drag,
    /// viscosities, conductivities and the strain invariants are those of the
    /// step's first iteration, i.e. of the start of the step (a semi-implicit
    /// step, first order in time like the rest). Cheaper outer iterations
    /// (scene A, 20 x 84: closures 15 % -> 7 % of the step), but more of
    /// them and smaller steps: with the +-1 % noise to t = 3 s
    /// (`NOISE=1 [CLOSURES_SOLIDS_PRESSURE=1] bubbling_bed 20 84 3`) 623
    /// steps, 15 rejected and 4775 outer iterations against 506, 7 and 3664,
    /// and 17 % more CPU.
    SolidsPressureOnly,
    /// Every closure is re-evaluated from each iterate (fully implicit).
    EveryIteration,
    /// g0, the solids pressure P_s with dP_s/da_s, and the drag follow the
    /// iterate; the transport closures (viscosities, conductivities, strain
    /// invariants) and, with them, the momentum equations' convection and
    /// viscous coefficients and lagged sources are those of the step's first
    /// outer iteration. The later iterations renew only what follows the
    /// iterate in the face equations (the solids-pressure gradient, the
    /// weight, the pressure coefficient and the drag:
    /// `lagged_coefficients::refresh`) instead of assembling them again:
    /// the coefficients are linearised once per step, as in OpenFOAM's
    /// PIMPLE with one outer corrector, and the step stays first order in
    /// time. Under BDF2 (`time_step.momentum_scheme`), which a once-per-step
    /// linearisation would take down to first order, the model uses
    /// [`ClosureUpdate::EveryIteration`] instead.
    #[default]
    DragAndSolidsPressure,
}

/// How a solids-pressure correction in the volume-fraction step changes the
/// face velocities (volume_fraction.rs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SolidsPressureResponse {
    /// The solids move relative to the gas at a fixed mixture volume flux per
    /// face (the gas and the other solids take the counter-flow): the
    /// correction does not undo the pressure correction's mixture balance,
    /// and near packing the response is the drag-limited (Darcy) one. On
    /// scene A it cuts the outer iterations per step severalfold.
    #[default]
    MixtureConstrained,
    /// Only the corrected solid phase moves, by its own response (M^-1)_ss
    /// (MFiX's form); the next pressure correction restores the mixture
    /// balance, at the cost of more outer iterations where drag is strong.
    SolidsOnly,
}

impl Default for OuterIteration {
    fn default() -> Self {
        Self {
            max_iterations: 30,
            tolerance: 3e-3,
            pressure_change_tolerance: 3e-3,
            theta_tolerance: 2e-2,
            theta_relaxation: 1.0,
            theta_stall_relaxation: 0.5,
            momentum_sweeps: 2,
            momentum_sweep_order: SweepOrder::RowJacobi,
            pressure_correctors: 1,
            pressure_relaxation: 1.0,
            pressure_tolerance: 1e-1,
            solids_pressure_response: SolidsPressureResponse::MixtureConstrained,
            closure_update: ClosureUpdate::DragAndSolidsPressure,
            volume_fraction_tolerance: 1e-4,
            theta_solver_tolerance: 1e-4,
            divergence_limit: 0.05,
            skip_solids_free_rows: true,
        }
    }
}

/// Everything the two-fluid model needs besides the grid and initial state.
#[derive(Debug, Clone, PartialEq)]
pub struct TwoFluidConfig {
    pub gas: GasPhase,
    /// The solid phases (1 to 3 in the scenes; none for a gas-only verification case).
    pub solids: Vec<SolidPhase>,
    /// Maximum packing a_max [-] (default 0.64).
    pub alpha_max: f64,
    /// Gravitational acceleration along -z [m/s^2] (9.81; 0 switches gravity off).
    pub gravity: f64,
    pub drag: DragLaw,
    pub friction: FrictionModel,
    pub frictional_viscosity: FrictionalViscosity,
    /// Limiter of the volume-fraction convection (default van Leer).
    pub convection: Limiter,
    /// Limiter of the momentum convection (default upwind). Anything but
    /// upwind adds the limited face velocities by deferred correction: the
    /// upwind part stays implicit and the difference to the limited face
    /// value, from the current iterate, goes into the source, so the
    /// matrices and their diagonal dominance are those of upwind and the
    /// converged step is second order in smooth flow (the manufactured-
    /// solution test, solver/tests/two_fluid_manufactured.rs, needs it). The
    /// bed scenes keep upwind, their measured baseline.
    pub momentum_convection: Limiter,
    /// How Theta is found (default the transport equation).
    pub granular_temperature: GranularTemperatureModel,
    /// Gas inflow (required when the south side is an inlet).
    pub inlet: Option<Inlet>,
    /// Tangential velocity of a north wall (a lid-driven cavity) [m/s] (default 0).
    pub lid_velocity: f64,
    pub time_step: TimeStepPolicy,
    pub outer: OuterIteration,
    /// Linear solver of the pressure correction (default
    /// [`Backend::MultigridCyclesCg`]: standalone V(2,2) cycles, which reach
    /// the per-iteration tolerance in about one cycle on bubbling-bed
    /// operators, and multigrid-preconditioned CG where they do not converge
    /// in three cycles: plain V-cycles can stall on high coefficient
    /// contrasts, docs/multigrid.md; `MultigridCg` until 2026-12-18).
    pub pressure_backend: Backend,
    /// The full viscous stress of physics.md 1.1, mu (grad U + grad U^T)
    /// plus (lam - 2/3 mu) div U I, with the transpose part div(mu grad U^T)
    /// explicit ([`super::viscous_transpose`]). Default false (the transpose
    /// part dropped): on scene A 40 x 167 (t in [1, 2] s, `cargo bench -p
    /// solver --bench cfd -- --quick` with and without
    /// `--transpose-stress`, one run each) the explicit transpose part
    /// with the frictional viscosity took 18 and 13 rejected steps against
    /// 0 and 1, 45 % and 34 % more CPU, and moved the mean bed dP from
    /// 2503.5 / 2490.5 Pa to 2488.2 / 2461.6 Pa (noise / 3x jet; W/A =
    /// 2498). It needs an implicit or better-damped treatment first.
    pub full_viscous_stress: bool,
}

impl TwoFluidConfig {
    /// Scene A's physics: air, one MGB phase, U0 = 0.1417 m/s, gravity on,
    /// Wen-Yu/Ergun drag, Johnson-Jackson friction from a_s = 0.5.
    pub fn bubbling_bed() -> Self {
        Self {
            gas: GasPhase::default(),
            solids: vec![SolidPhase::mgb()],
            alpha_max: super::kinetic_theory::DEFAULT_ALPHA_MAX,
            gravity: 9.81,
            drag: DragLaw::default(),
            friction: FrictionModel::default(),
            frictional_viscosity: FrictionalViscosity::default(),
            convection: Limiter::default(),
            momentum_convection: Limiter::Upwind,
            granular_temperature: GranularTemperatureModel::default(),
            inlet: Some(Inlet {
                superficial_velocity: 0.1417,
                profile: None,
            }),
            lid_velocity: 0.0,
            time_step: TimeStepPolicy::default(),
            outer: OuterIteration::default(),
            pressure_backend: Backend::MultigridCyclesCg,
            full_viscous_stress: false,
        }
    }

    /// Number of solid phases.
    pub fn n_solids(&self) -> usize {
        self.solids.len()
    }

    /// Checks every value, naming the key of the first bad one.
    pub fn validate(&self) -> Result<(), TwoFluidError> {
        let pos = |key: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(TwoFluidError::input(
                    key,
                    format!("must be positive and finite, got {v}"),
                ))
            }
        };
        pos("gas.density", self.gas.density)?;
        pos("gas.viscosity", self.gas.viscosity)?;
        if self.solids.len() > 8 {
            return Err(TwoFluidError::input(
                "solids",
                format!("at most 8 solid phases, got {}", self.solids.len()),
            ));
        }
        for (s, p) in self.solids.iter().enumerate() {
            pos(&format!("solids[{s}].density"), p.density)?;
            pos(&format!("solids[{s}].diameter"), p.diameter)?;
            if !(p.restitution > 0.0 && p.restitution <= 1.0) {
                return Err(TwoFluidError::input(
                    format!("solids[{s}].restitution"),
                    format!("must lie in (0, 1], got {}", p.restitution),
                ));
            }
        }
        if !(self.alpha_max > 0.0 && self.alpha_max < 1.0) {
            return Err(TwoFluidError::input(
                "alpha_max",
                format!("must lie in (0, 1), got {}", self.alpha_max),
            ));
        }
        if !(self.gravity.is_finite() && self.gravity >= 0.0) {
            return Err(TwoFluidError::input(
                "gravity",
                format!("must be finite and >= 0, got {}", self.gravity),
            ));
        }
        if !self.lid_velocity.is_finite() {
            return Err(TwoFluidError::input("lid_velocity", "must be finite"));
        }
        match self.friction {
            FrictionModel::None => {}
            FrictionModel::JohnsonJackson {
                fr,
                r,
                s,
                alpha_min,
            } => {
                pos("friction.fr", fr)?;
                pos("friction.r", r)?;
                pos("friction.s", s)?;
                if !(alpha_min > 0.0 && alpha_min < self.alpha_max) {
                    return Err(TwoFluidError::input(
                        "friction.alpha_min",
                        format!(
                            "must lie in (0, alpha_max = {}), got {alpha_min}",
                            self.alpha_max
                        ),
                    ));
                }
            }
            FrictionModel::PlasticPower {
                coefficient,
                exponent,
                alpha_onset,
            } => {
                pos("friction.coefficient", coefficient)?;
                pos("friction.exponent", exponent)?;
                if !(alpha_onset > 0.0 && alpha_onset < self.alpha_max) {
                    return Err(TwoFluidError::input(
                        "friction.alpha_onset",
                        format!(
                            "must lie in (0, alpha_max = {}), got {alpha_onset}",
                            self.alpha_max
                        ),
                    ));
                }
            }
        }
        pos(
            "frictional_viscosity.max_viscosity",
            self.frictional_viscosity.max_viscosity,
        )?;
        if !(self.frictional_viscosity.angle_deg >= 0.0
            && self.frictional_viscosity.angle_deg < 90.0)
        {
            return Err(TwoFluidError::input(
                "frictional_viscosity.angle_deg",
                "must lie in [0, 90) degrees",
            ));
        }
        if let Some(inlet) = &self.inlet {
            if !(inlet.superficial_velocity.is_finite() && inlet.superficial_velocity >= 0.0) {
                return Err(TwoFluidError::input(
                    "inlet.superficial_velocity",
                    format!(
                        "must be finite and >= 0, got {}",
                        inlet.superficial_velocity
                    ),
                ));
            }
            if let Some(p) = &inlet.profile {
                if let Some(v) = p.iter().find(|v| !(v.is_finite() && **v >= 0.0)) {
                    return Err(TwoFluidError::input(
                        "inlet.profile",
                        format!("multipliers must be finite and >= 0, got {v}"),
                    ));
                }
            }
        }
        self.time_step.validate()?;
        if !self.solids.is_empty() && self.time_step.courant_max > 1.0 {
            return Err(TwoFluidError::input(
                "time_step.courant_max",
                format!(
                    "must be <= 1 with solid phases (the explicit volume-fraction update is positive only below 1), got {}",
                    self.time_step.courant_max
                ),
            ));
        }
        let o = &self.outer;
        if o.max_iterations == 0 || o.momentum_sweeps == 0 || o.pressure_correctors == 0 {
            return Err(TwoFluidError::input(
                "outer.max_iterations / outer.momentum_sweeps / outer.pressure_correctors",
                "must be at least 1",
            ));
        }
        pos("outer.tolerance", o.tolerance)?;
        pos("outer.theta_tolerance", o.theta_tolerance)?;
        pos(
            "outer.pressure_change_tolerance",
            o.pressure_change_tolerance,
        )?;
        pos(
            "outer.volume_fraction_tolerance",
            o.volume_fraction_tolerance,
        )?;
        pos("outer.pressure_tolerance", o.pressure_tolerance)?;
        pos("outer.theta_solver_tolerance", o.theta_solver_tolerance)?;
        pos("outer.divergence_limit", o.divergence_limit)?;
        if !(o.theta_relaxation > 0.0 && o.theta_relaxation <= 1.0) {
            return Err(TwoFluidError::input(
                "outer.theta_relaxation",
                format!("must lie in (0, 1], got {}", o.theta_relaxation),
            ));
        }
        if !(o.theta_stall_relaxation > 0.0 && o.theta_stall_relaxation <= 1.0) {
            return Err(TwoFluidError::input(
                "outer.theta_stall_relaxation",
                format!("must lie in (0, 1], got {}", o.theta_stall_relaxation),
            ));
        }
        if !(o.pressure_relaxation > 0.0 && o.pressure_relaxation <= 1.0) {
            return Err(TwoFluidError::input(
                "outer.pressure_relaxation",
                format!("must lie in (0, 1], got {}", o.pressure_relaxation),
            ));
        }
        Ok(())
    }
}
