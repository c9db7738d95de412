//! FMI 3.0 Co-Simulation FMU of the electrostatics unit: a thin shell over
//! [`electrostatics::ElectrostaticsModel`] (physics.md sec. 2).
//!
//! Each step solves `div(eps0 eps_m grad phi) = -q_v` for the inputs as
//! currently set (quasi-static: the potential follows the charges
//! instantly), and reports phi, E = -grad phi, the Lorentz force
//! F_es,s = q_s alpha_s E per phase, the wall-normal field and diagnostics.
//! Arrays are row-major: `[phase][k][i]` with `i` (x or r) fastest, matching
//! the model's cell order; dimensions are the structural parameters
//! `n_phases`, `nz`, `nx`.
//!
//! The mixture permittivity eps_m(a_p) (physics.md sec. 2) is chosen by the
//! parameter `permittivity_model`: 0 the linear law `linear_slope a_p +
//! linear_intercept` (default, with Tan et al.'s 4.2264 and 0.7976: the model
//! the source used in all its simulations), 1 Bruggeman with `eps_particle`
//! in `eps_gas` (eps_particle has no default: neither the source nor
//! physics.md gives the particle permittivity, so it must be set), 2 a
//! constant `eps_constant`. A scene sets them as unit parameters.
//!
//! The walls are grounded (phi = 0, `wall_model` 0, the default) or, with
//! `wall_model` 1, insulating: a dielectric layer of `wall_thickness` [m] and
//! relative permittivity `wall_permittivity`, grounded outside, carrying the
//! surface charge of the inputs `sigma_wall_west/east/south/north` [C/m2]
//! (the tribocharge field unit's outputs of the same names, connected one to
//! one) — the Robin condition of `electrostatics::wall_bc`. The outputs
//! `phi_wall_*` give the wall surface potential, `wall_charge` the wall's
//! own charge sum sigma A.
//!
//! The library is an rlib (so tests and the orchestrator's native backend can
//! use [`ElectrostaticsUnit`] directly); the FMU's shared library is the
//! `electrostatics_fmu` cdylib example (examples/electrostatics_fmu.rs), which
//! holds the only `export_fmu!` call, so linking several FMU crates into one
//! program never duplicates the fmi3 symbols.

use electrostatics::permittivity::{LINEAR_FIT_INTERCEPT, LINEAR_FIT_SLOPE};
use electrostatics::{
    ElectrostaticsConfig, ElectrostaticsModel, PermittivityModel, WallCharge, WallModel,
};
use fmu_glue::checks::{invalid, not_initialized, positive};
use fmu_glue::grid::Domain;
use fmu_glue::state_bytes::{StateReader, StateWriter};
use fmu_glue::{CoSimUnit, Dimension, ModelFacts, Scenario, StepReport, UnitError};
use solver::{Grid, Side};

/// Default cells in x (or r).
pub const DEFAULT_NX: u64 = 16;
/// Default cells in z.
pub const DEFAULT_NZ: u64 = 16;
/// Default number of solid phases.
pub const DEFAULT_N_PHASES: u64 = 1;
/// Default domain width [m] (scenes C/D: a 0.4 m closed box).
pub const DEFAULT_LX: f64 = 0.4;
/// Default domain height [m].
pub const DEFAULT_LZ: f64 = 0.4;

/// `permittivity_model` code of the linear law eps_m = linear_slope a_p +
/// linear_intercept (default: Tan et al.'s fit, the source's model, physics.md sec. 2).
pub const PERMITTIVITY_LINEAR: u64 = 0;
/// `permittivity_model` code of Bruggeman (eps_particle in eps_gas).
pub const PERMITTIVITY_BRUGGEMAN: u64 = 1;
/// `permittivity_model` code of a constant eps_m = eps_constant.
pub const PERMITTIVITY_CONSTANT: u64 = 2;

fn permittivity_code_reason(code: u64) -> String {
    format!("{code} is not 0 (linear fit), 1 (Bruggeman) or 2 (constant)")
}

/// `wall_model` code of grounded walls, phi = 0 (default).
pub const WALL_GROUNDED: u64 = 0;
/// `wall_model` code of insulating walls (dielectric layer grounded outside,
/// with its own surface charge).
pub const WALL_INSULATING: u64 = 1;

fn wall_code_reason(code: u64) -> String {
    format!("{code} is not 0 (grounded) or 1 (insulating)")
}

const MAX_CELLS_PER_SIDE: u64 = 4096;
const MAX_PHASES: u64 = 16;

/// The outputs of the last solve (kept in the shell so that they survive an
/// FMU state restore bit for bit).
#[derive(Debug, Clone, Default, PartialEq)]
struct Outputs {
    phi: Vec<f64>,
    ex: Vec<f64>,
    ez: Vec<f64>,
    f_es_x: Vec<f64>,
    f_es_z: Vec<f64>,
    /// E.n per side (west, east, south, north); zeros on non-wall sides.
    e_wall: [Vec<f64>; 4],
    /// Wall surface potential per side [V]; zeros on grounded and non-wall sides.
    phi_wall: [Vec<f64>; 4],
    /// The wall's own charge sum sigma A on insulating walls [C].
    wall_charge: f64,
    gauss_residual: f64,
    total_charge: f64,
    field_energy: f64,
    iterations: u64,
    skipped: bool,
}

/// Estimated peak bytes of the unit on `nx` x `nz` cells with `n_phases`
/// phases: the model ([`electrostatics::memory::model_bytes`]) plus the
/// shell's inputs (alpha_s, q_s) and outputs (phi, E, forces per phase),
/// and one output array read back by the FMI layer's finiteness check.
pub fn unit_bytes(nx: u64, nz: u64, n_phases: u64) -> u64 {
    let cells = nx.saturating_mul(nz);
    let shell_values = cells.saturating_mul(5u64.saturating_mul(n_phases).saturating_add(3));
    electrostatics::memory::model_bytes(nx, nz, n_phases)
        .saturating_add(shell_values.saturating_mul(8))
}

/// The electrostatics unit behind the FMI interface.
#[derive(Debug)]
pub struct ElectrostaticsUnit {
    nx: u64,
    nz: u64,
    n_phases: u64,
    /// Domain width (x or r) [m].
    lx: f64,
    /// Domain height [m].
    lz: f64,
    /// Mixture permittivity model (physics.md sec. 2): 0 linear fit (default,
    /// the source's), 1 Bruggeman, 2 constant.
    permittivity_model: u64,
    /// Slope of the linear law eps_m = slope a_p + intercept [-] (Tan et al. 2018: 4.2264).
    linear_slope: f64,
    /// Intercept of the linear law [-] (Tan et al. 2018: 0.7976).
    linear_intercept: f64,
    /// Particle relative permittivity (Bruggeman) [-]; 0 = not set: no
    /// default, since neither the source nor physics.md gives one.
    eps_particle: f64,
    /// Gas relative permittivity (Bruggeman) [-] (air, 1.0006).
    eps_gas: f64,
    /// eps_m of the constant model [-]; 0 = not set.
    eps_constant: f64,
    /// Relative residual of the Poisson solve [-].
    rel_tol: f64,
    /// Skip tolerance on the relative input change [-] (0: never skip).
    skip_tolerance: f64,
    /// Walls west/east, inlet south, outlet north (else walls all round).
    column: bool,
    /// Axisymmetric r-z (axis at r = 0 on the west side; implies a column).
    axisymmetric: bool,
    /// Wall model: 0 grounded (default), 1 insulating.
    wall_model: u64,
    /// Insulating wall thickness [m]; 0 = not set.
    wall_thickness: f64,
    /// Insulating wall relative permittivity [-]; 0 = not set.
    wall_permittivity: f64,
    /// The wall's own surface charge per side (west, east, south, north) [C/m2].
    sigma_wall: [Vec<f64>; 4],
    /// Solid volume fraction per phase and cell [-].
    alpha_s: Vec<f64>,
    /// Charge density per phase and cell [C/m3 of particle volume].
    q_s: Vec<f64>,
    model: Option<ElectrostaticsModel>,
    out: Outputs,
}

impl Default for ElectrostaticsUnit {
    fn default() -> Self {
        let cells = (DEFAULT_NX * DEFAULT_NZ * DEFAULT_N_PHASES) as usize;
        let config = ElectrostaticsConfig::default();
        Self {
            nx: DEFAULT_NX,
            nz: DEFAULT_NZ,
            n_phases: DEFAULT_N_PHASES,
            lx: DEFAULT_LX,
            lz: DEFAULT_LZ,
            permittivity_model: PERMITTIVITY_LINEAR,
            linear_slope: LINEAR_FIT_SLOPE,
            linear_intercept: LINEAR_FIT_INTERCEPT,
            eps_particle: 0.0,
            eps_gas: materials::air::RELATIVE_PERMITTIVITY,
            eps_constant: 0.0,
            rel_tol: config.rel_tol,
            skip_tolerance: config.skip_tolerance,
            column: false,
            axisymmetric: false,
            wall_model: WALL_GROUNDED,
            wall_thickness: 0.0,
            wall_permittivity: 0.0,
            sigma_wall: [
                vec![0.0; DEFAULT_NZ as usize],
                vec![0.0; DEFAULT_NZ as usize],
                vec![0.0; DEFAULT_NX as usize],
                vec![0.0; DEFAULT_NX as usize],
            ],
            alpha_s: vec![0.0; cells],
            q_s: vec![0.0; cells],
            model: None,
            out: Outputs::default(),
        }
    }
}

fn model_err(e: electrostatics::ElectrostaticsError) -> UnitError {
    UnitError::StepFailed(e.to_string())
}

/// A parameter whose start value 0 means "not set" (so setting it to its
/// start is allowed): 0 or finite and > 0.
fn unset_or_positive(name: &str, x: f64) -> Result<f64, UnitError> {
    if x == 0.0 {
        Ok(0.0)
    } else {
        positive(name, x)
    }
}

impl ElectrostaticsUnit {
    fn cells(&self) -> usize {
        (self.nx * self.nz) as usize
    }
    fn phase_cells(&self) -> usize {
        self.cells() * self.n_phases as usize
    }
    /// Resizes the inputs to the current sizes, fallibly (the caller has
    /// checked the memory budget; a failed allocation is still an error).
    fn resize_inputs(&mut self) -> Result<(), UnitError> {
        let n = self.phase_cells();
        fmu_glue::memory_budget::rezero(
            &mut [("alpha_s", &mut self.alpha_s), ("q_s", &mut self.q_s)],
            n,
        )?;
        let (nx, nz) = (self.nx as usize, self.nz as usize);
        self.sigma_wall = [vec![0.0; nz], vec![0.0; nz], vec![0.0; nx], vec![0.0; nx]];
        Ok(())
    }
    fn initialized(&self) -> bool {
        self.model.is_some()
    }
    /// Parameters are fixed once the model is built (enterInitializationMode).
    fn fixed(&self) -> Result<(), UnitError> {
        not_initialized(self.initialized())
    }
    /// The outputs of the last solve.
    fn solved(&self) -> Result<&Outputs, UnitError> {
        if self.out.phi.is_empty() {
            Err(UnitError::NotAllowed(
                "outputs are available after exitInitializationMode".into(),
            ))
        } else {
            Ok(&self.out)
        }
    }
    /// Sets the structural parameter `which` (nx, nz or n_phases) and resizes the inputs.
    fn set_size(&mut self, which: fmu_glue::ValueRef, value: u64) -> Result<(), UnitError> {
        let (name, max) = match which {
            vr::NX => ("nx", MAX_CELLS_PER_SIDE),
            vr::NZ => ("nz", MAX_CELLS_PER_SIDE),
            _ => ("n_phases", MAX_PHASES),
        };
        let value = fmu_glue::checks::size(self.initialized(), name, value, 1..=max)?;
        let old = (self.nx, self.nz, self.n_phases);
        let mut new = old;
        match which {
            vr::NX => new.0 = value,
            vr::NZ => new.1 = value,
            _ => new.2 = value,
        }
        // The budget is checked here too (not only by the FMI state
        // machine), so that a caller of the bare unit (a program linking
        // the rlib, tests) is protected; a refused size leaves the unit as
        // it was.
        fmu_glue::memory_budget::check(
            &format!(
                "electrostatics with nx = {}, nz = {}, n_phases = {}",
                new.0, new.1, new.2
            ),
            unit_bytes(new.0, new.1, new.2),
        )
        .map_err(|m| invalid(name, m))?;
        (self.nx, self.nz, self.n_phases) = new;
        if let Err(e) = self.resize_inputs() {
            (self.nx, self.nz, self.n_phases) = old;
            self.resize_inputs()?;
            return Err(e);
        }
        Ok(())
    }
    /// The permittivity model the parameters select (physics.md sec. 2);
    /// errors name the parameter at fault.
    pub fn permittivity(&self) -> Result<PermittivityModel, UnitError> {
        let model = match self.permittivity_model {
            PERMITTIVITY_LINEAR => PermittivityModel::Linear {
                slope: self.linear_slope,
                intercept: self.linear_intercept,
            },
            PERMITTIVITY_BRUGGEMAN => {
                if self.eps_particle == 0.0 {
                    return Err(invalid(
                        "eps_particle",
                        "permittivity_model = 1 (Bruggeman) needs the particle relative permittivity: it has no default (neither the source nor physics.md gives one)",
                    ));
                }
                PermittivityModel::Bruggeman {
                    eps_particle: self.eps_particle,
                    eps_gas: self.eps_gas,
                }
            }
            PERMITTIVITY_CONSTANT => {
                if self.eps_constant == 0.0 {
                    return Err(invalid(
                        "eps_constant",
                        "permittivity_model = 2 (constant) needs eps_constant > 0",
                    ));
                }
                PermittivityModel::Constant(self.eps_constant)
            }
            other => {
                return Err(invalid(
                    "permittivity_model",
                    permittivity_code_reason(other),
                ))
            }
        };
        model.validate().map_err(|e| {
            let name = match self.permittivity_model {
                PERMITTIVITY_LINEAR => "linear_slope, linear_intercept",
                PERMITTIVITY_BRUGGEMAN => "eps_particle, eps_gas",
                _ => "eps_constant",
            };
            invalid(name, e.to_string())
        })?;
        Ok(model)
    }
    /// The wall model the parameters select; errors name the parameter at fault.
    pub fn wall(&self) -> Result<WallModel, UnitError> {
        match self.wall_model {
            WALL_GROUNDED => Ok(WallModel::Grounded),
            WALL_INSULATING => {
                for (name, v) in [
                    ("wall_thickness", self.wall_thickness),
                    ("wall_permittivity", self.wall_permittivity),
                ] {
                    if v == 0.0 {
                        return Err(invalid(
                            name,
                            "wall_model = 1 (insulating) needs wall_thickness [m] and wall_permittivity, both > 0: they have no default",
                        ));
                    }
                }
                let w = WallModel::Insulating {
                    thickness: self.wall_thickness,
                    permittivity: self.wall_permittivity,
                };
                w.validate()
                    .map_err(|e| invalid("wall_thickness, wall_permittivity", e.to_string()))?;
                Ok(w)
            }
            other => Err(invalid("wall_model", wall_code_reason(other))),
        }
    }
    fn config(&self) -> Result<ElectrostaticsConfig, UnitError> {
        Ok(ElectrostaticsConfig {
            permittivity: self.permittivity()?,
            wall: self.wall()?,
            rel_tol: self.rel_tol,
            skip_tolerance: self.skip_tolerance,
            ..ElectrostaticsConfig::default()
        })
    }
    /// The grid (an axisymmetric domain is always a column here).
    fn grid(&self) -> Result<Grid, UnitError> {
        let (cells, lengths) = ((self.nx, self.nz), (self.lx, self.lz));
        let column = self.column || self.axisymmetric;
        Domain::new(cells, lengths, self.axisymmetric, column).grid("grid")
    }

    /// One Poisson solve with the current inputs; fills the outputs.
    fn solve(&mut self) -> Result<(), UnitError> {
        let n = self.cells();
        let alpha: Vec<&[f64]> = self.alpha_s.chunks(n).collect();
        let q: Vec<&[f64]> = self.q_s.chunks(n).collect();
        let model = self
            .model
            .as_mut()
            .ok_or_else(|| UnitError::NotAllowed("solve before initialization".into()))?;
        let [west, east, south, north] = self.sigma_wall.clone();
        model
            .set_wall_charge(WallCharge {
                west,
                east,
                south,
                north,
            })
            .map_err(model_err)?;
        let sol = model.solve(&alpha, &q).map_err(model_err)?;
        let mut out = Outputs {
            phi: sol.phi.clone(),
            ex: sol.field.ex.as_slice().to_vec(),
            ez: sol.field.ez.as_slice().to_vec(),
            f_es_x: sol
                .forces
                .iter()
                .flat_map(|f| f.fx.iter().copied())
                .collect(),
            f_es_z: sol
                .forces
                .iter()
                .flat_map(|f| f.fz.iter().copied())
                .collect(),
            gauss_residual: sol.diagnostics.gauss_residual,
            total_charge: sol.diagnostics.total_charge,
            field_energy: sol.diagnostics.field_energy,
            wall_charge: sol.diagnostics.wall_charge,
            iterations: sol.diagnostics.iterations as u64,
            skipped: sol.diagnostics.skipped,
            ..Outputs::default()
        };
        let (nx, nz) = (self.nx as usize, self.nz as usize);
        for (slot, (side, len)) in [
            (Side::West, nz),
            (Side::East, nz),
            (Side::South, nx),
            (Side::North, nx),
        ]
        .into_iter()
        .enumerate()
        {
            let v = sol.wall.normal_field_on(side);
            out.e_wall[slot] = if v.is_empty() { vec![0.0; len] } else { v };
            let v = sol.wall.surface_potential_on(side);
            out.phi_wall[slot] = if v.is_empty() { vec![0.0; len] } else { v };
        }
        self.out = out;
        Ok(())
    }
}

/// Sets one side's wall charge input (finite values only).
fn set_sigma(
    u: &mut ElectrostaticsUnit,
    slot: usize,
    name: &str,
    values: &[f64],
) -> Result<(), UnitError> {
    if let Some(p) = values.iter().position(|s| !s.is_finite()) {
        return Err(invalid(
            name,
            format!("element {p} = {} is not finite", values[p]),
        ));
    }
    u.sigma_wall[slot].copy_from_slice(values);
    Ok(())
}

/// The shapes of the cell arrays: (nz, nx) and (n_phases, nz, nx).
const CELLS: &[fmu_glue::ValueRef] = &[vr::NZ, vr::NX];
const PHASE_CELLS: &[fmu_glue::ValueRef] = &[vr::N_PHASES, vr::NZ, vr::NX];

fmu_glue::variables! {
    unit ElectrostaticsUnit, facts ModelFacts {
        model_name: "electrostatics",
        instantiation_token: "{tribobed-electrostatics-1}",
        description: "Poisson for phi with eps_m(alpha), E = -grad phi, Lorentz force per solid phase (physics.md sec. 2)",
        default_step: 1e-3,
    };
    TIME = 0 => time();
    NX = 1 => structural("nx", "Cells in x (or r)", |u| Ok(u.nx), |u, n| u.set_size(vr::NX, n));
    NZ = 2 => structural("nz", "Cells in z", |u| Ok(u.nz), |u, n| u.set_size(vr::NZ, n));
    N_PHASES = 3 => structural("n_phases", "Solid phases", |u| Ok(u.n_phases), |u, n| u.set_size(vr::N_PHASES, n));
    LX = 10 => parameter("lx", Some("m"), "Domain width (x or r)", |u| Ok(u.lx), |u, x| {
        u.fixed()?;
        u.lx = positive("lx", x)?;
        Ok(())
    });
    LZ = 11 => parameter("lz", Some("m"), "Domain height", |u| Ok(u.lz), |u, x| {
        u.fixed()?;
        u.lz = positive("lz", x)?;
        Ok(())
    });
    PERMITTIVITY_MODEL = 4 => parameter("permittivity_model", None, "Mixture permittivity eps_m(a_p) (physics.md sec. 2): 0 linear law linear_slope a_p + linear_intercept (default: the Tan et al. 2018 fit the source used), 1 Bruggeman (eps_particle, eps_gas), 2 constant (eps_constant)", |u| Ok(u.permittivity_model), |u, code| {
        u.fixed()?;
        if code > PERMITTIVITY_CONSTANT {
            return Err(invalid("permittivity_model", permittivity_code_reason(code)));
        }
        u.permittivity_model = code;
        Ok(())
    });
    LINEAR_SLOPE = 5 => parameter("linear_slope", None, "Slope of the linear permittivity law (permittivity_model 0; Tan et al. 2018: 4.2264)", |u| Ok(u.linear_slope), |u, x| {
        u.fixed()?;
        if !x.is_finite() {
            return Err(invalid("linear_slope", format!("{x} must be finite")));
        }
        u.linear_slope = x;
        Ok(())
    });
    LINEAR_INTERCEPT = 6 => parameter("linear_intercept", None, "Intercept of the linear permittivity law, eps_m at a_p = 0 (permittivity_model 0; Tan et al. 2018: 0.7976)", |u| Ok(u.linear_intercept), |u, x| {
        u.fixed()?;
        u.linear_intercept = positive("linear_intercept", x)?;
        Ok(())
    });
    EPS_CONSTANT = 7 => parameter("eps_constant", None, "Mixture relative permittivity of the constant model (permittivity_model 2); 0 = not set", |u| Ok(u.eps_constant), |u, x| {
        u.fixed()?;
        u.eps_constant = unset_or_positive("eps_constant", x)?;
        Ok(())
    });
    EPS_PARTICLE = 12 => parameter("eps_particle", None, "Particle relative permittivity (Bruggeman, permittivity_model 1); 0 = not set: no default, neither the source nor physics.md gives one", |u| Ok(u.eps_particle), |u, x| {
        u.fixed()?;
        u.eps_particle = unset_or_positive("eps_particle", x)?;
        Ok(())
    });
    EPS_GAS = 13 => parameter("eps_gas", None, "Gas relative permittivity (Bruggeman, permittivity_model 1; air 1.0006)", |u| Ok(u.eps_gas), |u, x| {
        u.fixed()?;
        u.eps_gas = positive("eps_gas", x)?;
        Ok(())
    });
    REL_TOL = 14 => parameter("rel_tol", None, "Relative residual the Poisson solve must reach", |u| Ok(u.rel_tol), |u, x| {
        u.fixed()?;
        if !(x > 0.0 && x < 1.0) {
            return Err(invalid("rel_tol", format!("{x} must be in (0, 1)")));
        }
        u.rel_tol = x;
        Ok(())
    });
    SKIP_TOLERANCE = 15 => parameter("skip_tolerance", None, "Skip the solve when eps_m and q_v changed less than this (0: never)", |u| Ok(u.skip_tolerance), |u, x| {
        u.fixed()?;
        if !(x.is_finite() && x >= 0.0) {
            return Err(invalid("skip_tolerance", format!("{x} must be >= 0")));
        }
        u.skip_tolerance = x;
        Ok(())
    });
    COLUMN = 16 => parameter("column", None, "true: walls west/east, inlet south, outlet north; false: walls all round", |u| Ok(u.column), |u, b| {
        u.fixed()?;
        u.column = b;
        Ok(())
    });
    AXISYMMETRIC = 17 => parameter("axisymmetric", None, "true: r-z axisymmetric column (axis at r = 0 on the west side)", |u| Ok(u.axisymmetric), |u, b| {
        u.fixed()?;
        u.axisymmetric = b;
        Ok(())
    });
    WALL_MODEL = 18 => parameter("wall_model", None, "Potential on the walls: 0 grounded, phi = 0 (default); 1 insulating: a dielectric layer (wall_thickness, wall_permittivity) grounded outside, carrying the surface charge sigma_wall_* (a Robin condition)", |u| Ok(u.wall_model), |u, code| {
        u.fixed()?;
        if code > WALL_INSULATING {
            return Err(invalid("wall_model", wall_code_reason(code)));
        }
        u.wall_model = code;
        Ok(())
    });
    WALL_THICKNESS = 19 => parameter("wall_thickness", Some("m"), "Insulating wall thickness (wall_model 1); 0 = not set", |u| Ok(u.wall_thickness), |u, x| {
        u.fixed()?;
        u.wall_thickness = unset_or_positive("wall_thickness", x)?;
        Ok(())
    });
    WALL_PERMITTIVITY = 8 => parameter("wall_permittivity", None, "Insulating wall relative permittivity (wall_model 1); 0 = not set", |u| Ok(u.wall_permittivity), |u, x| {
        u.fixed()?;
        u.wall_permittivity = unset_or_positive("wall_permittivity", x)?;
        Ok(())
    });
    ALPHA_S = 20 => input("alpha_s", None, Dimension::shape(PHASE_CELLS), vec![0.0], "Solid volume fraction per phase and cell", |u| Ok(&u.alpha_s), |u, values| {
        if let Some(p) = values.iter().position(|a| !(0.0..=1.0).contains(a)) {
            return Err(invalid("alpha_s", format!("element {p} = {} is outside [0, 1]", values[p])));
        }
        u.alpha_s.copy_from_slice(values);
        Ok(())
    });
    Q_S = 21 => input("q_s", Some("C/m3"), Dimension::shape(PHASE_CELLS), vec![0.0], "Charge density of each solid phase (per particle volume, q_s = rho_s chi_s)", |u| Ok(&u.q_s), |u, values| {
        u.q_s.copy_from_slice(values);
        Ok(())
    });
    SIGMA_WALL_WEST = 22 => input("sigma_wall_west", Some("C/m2"), Dimension::shape(&[vr::NZ]), vec![0.0], "The wall's own surface charge on the west faces (insulating walls only; the tribocharge field unit's output of the same name)", |u| Ok(&u.sigma_wall[0]), |u, values| set_sigma(u, 0, "sigma_wall_west", values));
    SIGMA_WALL_EAST = 23 => input("sigma_wall_east", Some("C/m2"), Dimension::shape(&[vr::NZ]), vec![0.0], "The wall's own surface charge on the east faces (insulating walls only)", |u| Ok(&u.sigma_wall[1]), |u, values| set_sigma(u, 1, "sigma_wall_east", values));
    SIGMA_WALL_SOUTH = 24 => input("sigma_wall_south", Some("C/m2"), Dimension::shape(&[vr::NX]), vec![0.0], "The wall's own surface charge on the south faces (insulating walls only)", |u| Ok(&u.sigma_wall[2]), |u, values| set_sigma(u, 2, "sigma_wall_south", values));
    SIGMA_WALL_NORTH = 25 => input("sigma_wall_north", Some("C/m2"), Dimension::shape(&[vr::NX]), vec![0.0], "The wall's own surface charge on the north faces (insulating walls only)", |u| Ok(&u.sigma_wall[3]), |u, values| set_sigma(u, 3, "sigma_wall_north", values));
    PHI = 30 => output("phi", Some("V"), Dimension::shape(CELLS), "Potential", |u| Ok(&u.solved()?.phi));
    EX = 31 => output("ex", Some("V/m"), Dimension::shape(CELLS), "E_x at cells", |u| Ok(&u.solved()?.ex));
    EZ = 32 => output("ez", Some("V/m"), Dimension::shape(CELLS), "E_z at cells", |u| Ok(&u.solved()?.ez));
    F_ES_X = 33 => output("f_es_x", Some("N/m3"), Dimension::shape(PHASE_CELLS), "x component of the Lorentz force on each phase", |u| Ok(&u.solved()?.f_es_x));
    F_ES_Z = 34 => output("f_es_z", Some("N/m3"), Dimension::shape(PHASE_CELLS), "z component of the Lorentz force on each phase", |u| Ok(&u.solved()?.f_es_z));
    E_WALL_WEST = 35 => output("e_wall_west", Some("V/m"), Dimension::shape(&[vr::NZ]), "Outward wall-normal field E.n on the west faces (0 if not a wall)", |u| Ok(&u.solved()?.e_wall[0]));
    E_WALL_EAST = 36 => output("e_wall_east", Some("V/m"), Dimension::shape(&[vr::NZ]), "Outward wall-normal field E.n on the east faces (0 if not a wall)", |u| Ok(&u.solved()?.e_wall[1]));
    E_WALL_SOUTH = 37 => output("e_wall_south", Some("V/m"), Dimension::shape(&[vr::NX]), "Outward wall-normal field E.n on the south faces (0 if not a wall)", |u| Ok(&u.solved()?.e_wall[2]));
    E_WALL_NORTH = 38 => output("e_wall_north", Some("V/m"), Dimension::shape(&[vr::NX]), "Outward wall-normal field E.n on the north faces (0 if not a wall)", |u| Ok(&u.solved()?.e_wall[3]));
    GAUSS_RESIDUAL = 39 => scalar_output("gauss_residual", None, "Relative residual of Gauss's law on the discrete fluxes", |u| Ok(u.solved()?.gauss_residual));
    TOTAL_CHARGE = 40 => scalar_output("total_charge", Some("C"), "Total charge (per m depth in planar geometry)", |u| Ok(u.solved()?.total_charge));
    FIELD_ENERGY = 41 => scalar_output("field_energy", Some("J"), "Field energy (per m depth in planar geometry)", |u| Ok(u.solved()?.field_energy));
    PHI_WALL_WEST = 44 => output("phi_wall_west", Some("V"), Dimension::shape(&[vr::NZ]), "Potential of the west wall's inner surface (0 if grounded or not a wall)", |u| Ok(&u.solved()?.phi_wall[0]));
    PHI_WALL_EAST = 45 => output("phi_wall_east", Some("V"), Dimension::shape(&[vr::NZ]), "Potential of the east wall's inner surface (0 if grounded or not a wall)", |u| Ok(&u.solved()?.phi_wall[1]));
    PHI_WALL_SOUTH = 46 => output("phi_wall_south", Some("V"), Dimension::shape(&[vr::NX]), "Potential of the south wall's inner surface (0 if grounded or not a wall)", |u| Ok(&u.solved()?.phi_wall[2]));
    PHI_WALL_NORTH = 47 => output("phi_wall_north", Some("V"), Dimension::shape(&[vr::NX]), "Potential of the north wall's inner surface (0 if grounded or not a wall)", |u| Ok(&u.solved()?.phi_wall[3]));
    WALL_CHARGE = 48 => scalar_output("wall_charge", Some("C"), "The insulating walls' own charge, sum sigma_wall A (0 if grounded; per m depth in planar geometry)", |u| Ok(u.solved()?.wall_charge));
    ITERATIONS = 42 => uint64_output("iterations", "Linear-solver iterations of the last solve", |u| Ok(u.out.iterations));
    SKIPPED = 43 => boolean_output("skipped", "The last step reused the previous potential (inputs changed less than skip_tolerance)", |u| Ok(u.out.skipped));
}

impl CoSimUnit for ElectrostaticsUnit {
    fmu_glue::dispatch_variables!();

    fn memory_need(&self, size: &dyn Fn(fmu_glue::ValueRef) -> Option<u64>) -> u64 {
        let get = |vr, current| size(vr).unwrap_or(current);
        unit_bytes(
            get(vr::NX, self.nx),
            get(vr::NZ, self.nz),
            get(vr::N_PHASES, self.n_phases),
        )
    }

    fn enter_initialization(&mut self, _start_time: f64) -> Result<(), UnitError> {
        let model = ElectrostaticsModel::new(self.grid()?, self.config()?)
            .map_err(|e| invalid("configuration", e.to_string()))?;
        self.model = Some(model);
        Ok(())
    }

    fn exit_initialization(&mut self) -> Result<(), UnitError> {
        self.solve()
    }

    fn do_step(&mut self, _t: f64, _dt: f64) -> Result<StepReport, UnitError> {
        // On failure the model keeps its previous state (the solve checks
        // the inputs before touching it) and the outputs are unchanged.
        self.solve()?;
        Ok(StepReport {
            skipped: self.out.skipped,
        })
    }

    fn serialize_state(&self) -> Vec<u8> {
        let mut w = StateWriter::new();
        w.u64(self.nx).u64(self.nz).u64(self.n_phases);
        w.f64s(&self.alpha_s).f64s(&self.q_s);
        for side in &self.sigma_wall {
            w.f64s(side);
        }
        let s = self
            .model
            .as_ref()
            .map(|m| m.state().clone())
            .unwrap_or_default();
        w.f64s(&s.phi)
            .f64s(&s.last_eps_m)
            .f64s(&s.last_charge_density)
            .f64s(&s.last_wall_charge);
        let o = &self.out;
        w.f64s(&o.phi)
            .f64s(&o.ex)
            .f64s(&o.ez)
            .f64s(&o.f_es_x)
            .f64s(&o.f_es_z);
        for side in o.e_wall.iter().chain(&o.phi_wall) {
            w.f64s(side);
        }
        w.f64(o.wall_charge)
            .f64(o.gauss_residual)
            .f64(o.total_charge)
            .f64(o.field_energy)
            .u64(o.iterations)
            .bool(o.skipped);
        w.finish()
    }

    fn deserialize_state(&mut self, state: &[u8]) -> Result<(), UnitError> {
        let mut r = StateReader::new(state);
        r.expect_sizes((self.nx, self.nz, self.n_phases))?;
        let (n, np) = (self.cells(), self.phase_cells());
        let alpha_s = r.f64s(Some(np))?;
        let q_s = r.f64s(Some(np))?;
        let (nx, nz) = (self.nx as usize, self.nz as usize);
        let sigma_wall = [
            r.f64s(Some(nz))?,
            r.f64s(Some(nz))?,
            r.f64s(Some(nx))?,
            r.f64s(Some(nx))?,
        ];
        let model_state = electrostatics::ElectrostaticsState {
            phi: r.f64s(Some(n))?,
            last_eps_m: r.f64s(None)?,
            last_charge_density: r.f64s(None)?,
            last_wall_charge: r.f64s(None)?,
        };
        let mut out = Outputs {
            phi: r.f64s(None)?,
            ex: r.f64s(None)?,
            ez: r.f64s(None)?,
            f_es_x: r.f64s(None)?,
            f_es_z: r.f64s(None)?,
            ..Outputs::default()
        };
        for side in out.e_wall.iter_mut().chain(out.phi_wall.iter_mut()) {
            *side = r.f64s(None)?;
        }
        out.wall_charge = r.f64()?;
        out.gauss_residual = r.f64()?;
        out.total_charge = r.f64()?;
        out.field_energy = r.f64()?;
        out.iterations = r.u64()?;
        out.skipped = r.bool()?;
        r.finish()?;
        let model = self
            .model
            .as_mut()
            .ok_or_else(|| UnitError::NotAllowed("restore before initialization".into()))?;
        model
            .set_state(model_state)
            .map_err(|e| UnitError::InvalidState(e.to_string()))?;
        self.alpha_s = alpha_s;
        self.q_s = q_s;
        self.sigma_wall = sigma_wall;
        self.out = out;
        Ok(())
    }
}

/// The regression reference (tests/data/electrostatics_*.csv, native and
/// fmpy) on the default grid (one phase): a dense blob in a dilute bed, with
/// a charge density that changes sign across the box. Tolerance 1e-9 of each
/// variable's largest magnitude (the solve stops at rel_tol 1e-11).
pub fn reference_scenario() -> Scenario {
    let (nx, nz) = (DEFAULT_NX as usize, DEFAULT_NZ as usize);
    let cells = nx * nz;
    let n_phases = DEFAULT_N_PHASES as usize;
    let mut alpha = vec![0.0; cells * n_phases];
    let mut q = vec![0.0; cells * n_phases];
    for k in 0..nz {
        for i in 0..nx {
            let (x, z) = ((i as f64 + 0.5) / nx as f64, (k as f64 + 0.5) / nz as f64);
            let c = i + nx * k;
            alpha[c] = 0.05 + 0.4 * (-((x - 0.4).powi(2) + (z - 0.6).powi(2)) / 0.05).exp();
            q[c] = 0.1 * (x - 0.5) - 0.05 * z;
        }
    }
    Scenario {
        step: 1e-3,
        steps: 5,
        tolerance: 1e-9,
        parameters: vec![("lx".into(), 0.3), ("rel_tol".into(), 1e-11)],
        inputs: vec![("alpha_s".into(), alpha), ("q_s".into(), q)],
    }
}
