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
//! The library is an rlib (so tests and the orchestrator's native backend can
//! use [`ElectrostaticsUnit`] directly); the FMU's shared library is the
//! `electrostatics_fmu` cdylib example (examples/electrostatics_fmu.rs), which
//! holds the only `export_fmu!` call, so linking several FMU crates into one
//! program never duplicates the fmi3 symbols.

use electrostatics::{ElectrostaticsConfig, ElectrostaticsModel, PermittivityModel};
use fmu_glue::state_bytes::{StateReader, StateWriter};
use fmu_glue::{
    CoSimUnit, Dimension, Scenario, Start, StepReport, UnitError, UnitInfo, ValueRef, VarType,
    Variable,
};
use solver::{Boundaries, Geometry, Grid, Side};

/// Value references.
pub mod vr {
    use fmu_glue::ValueRef;
    pub const TIME: ValueRef = 0;
    pub const NX: ValueRef = 1;
    pub const NZ: ValueRef = 2;
    pub const N_PHASES: ValueRef = 3;
    pub const LX: ValueRef = 10;
    pub const LZ: ValueRef = 11;
    pub const EPS_PARTICLE: ValueRef = 12;
    pub const EPS_GAS: ValueRef = 13;
    pub const REL_TOL: ValueRef = 14;
    pub const SKIP_TOLERANCE: ValueRef = 15;
    pub const COLUMN: ValueRef = 16;
    pub const AXISYMMETRIC: ValueRef = 17;
    pub const ALPHA_S: ValueRef = 20;
    pub const Q_S: ValueRef = 21;
    pub const PHI: ValueRef = 30;
    pub const EX: ValueRef = 31;
    pub const EZ: ValueRef = 32;
    pub const F_ES_X: ValueRef = 33;
    pub const F_ES_Z: ValueRef = 34;
    pub const E_WALL_WEST: ValueRef = 35;
    pub const E_WALL_EAST: ValueRef = 36;
    pub const E_WALL_SOUTH: ValueRef = 37;
    pub const E_WALL_NORTH: ValueRef = 38;
    pub const GAUSS_RESIDUAL: ValueRef = 39;
    pub const TOTAL_CHARGE: ValueRef = 40;
    pub const FIELD_ENERGY: ValueRef = 41;
    pub const ITERATIONS: ValueRef = 42;
    pub const SKIPPED: ValueRef = 43;
}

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
    gauss_residual: f64,
    total_charge: f64,
    field_energy: f64,
    iterations: u64,
    skipped: bool,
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
    /// Particle relative permittivity (Bruggeman) [-].
    eps_particle: f64,
    /// Gas relative permittivity (Bruggeman) [-].
    eps_gas: f64,
    /// Relative residual of the Poisson solve [-].
    rel_tol: f64,
    /// Skip tolerance on the relative input change [-] (0: never skip).
    skip_tolerance: f64,
    /// Walls west/east, inlet south, outlet north (else walls all round).
    column: bool,
    /// Axisymmetric r-z (axis at r = 0 on the west side; implies a column).
    axisymmetric: bool,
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
        let (eps_particle, eps_gas) = match config.permittivity {
            PermittivityModel::Bruggeman {
                eps_particle,
                eps_gas,
            } => (eps_particle, eps_gas),
            _ => (6.0, 1.0006),
        };
        Self {
            nx: DEFAULT_NX,
            nz: DEFAULT_NZ,
            n_phases: DEFAULT_N_PHASES,
            lx: DEFAULT_LX,
            lz: DEFAULT_LZ,
            eps_particle,
            eps_gas,
            rel_tol: config.rel_tol,
            skip_tolerance: config.skip_tolerance,
            column: false,
            axisymmetric: false,
            alpha_s: vec![0.0; cells],
            q_s: vec![0.0; cells],
            model: None,
            out: Outputs::default(),
        }
    }
}

fn invalid(name: &str, reason: impl Into<String>) -> UnitError {
    UnitError::InvalidValue {
        name: name.into(),
        reason: reason.into(),
    }
}

fn model_err(e: electrostatics::ElectrostaticsError) -> UnitError {
    UnitError::StepFailed(e.to_string())
}

fn scalar(vr: ValueRef, name: &str, v: &[f64]) -> Result<f64, UnitError> {
    match v {
        [x] => Ok(*x),
        _ => Err(UnitError::WrongLength {
            name: name.into(),
            vr,
            expected: 1,
            got: v.len(),
        }),
    }
}

fn positive(name: &str, x: f64) -> Result<f64, UnitError> {
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(invalid(name, format!("{x} must be finite and > 0")))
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

impl ElectrostaticsUnit {
    fn cells(&self) -> usize {
        (self.nx * self.nz) as usize
    }
    fn phase_cells(&self) -> usize {
        self.cells() * self.n_phases as usize
    }
    fn resize_inputs(&mut self) {
        let n = self.phase_cells();
        self.alpha_s = vec![0.0; n];
        self.q_s = vec![0.0; n];
    }
    fn initialized(&self) -> bool {
        self.model.is_some()
    }
    fn config(&self) -> ElectrostaticsConfig {
        ElectrostaticsConfig {
            permittivity: PermittivityModel::Bruggeman {
                eps_particle: self.eps_particle,
                eps_gas: self.eps_gas,
            },
            rel_tol: self.rel_tol,
            skip_tolerance: self.skip_tolerance,
            ..ElectrostaticsConfig::default()
        }
    }
    fn grid(&self) -> Result<Grid, UnitError> {
        let (geometry, boundaries) = if self.axisymmetric {
            (Geometry::Axisymmetric, Boundaries::axisymmetric_column())
        } else if self.column {
            (Geometry::Planar, Boundaries::column())
        } else {
            (Geometry::Planar, Boundaries::closed_box())
        };
        Grid::uniform(
            geometry,
            self.nx as usize,
            self.nz as usize,
            self.lx,
            self.lz,
            boundaries,
        )
        .map_err(|e| invalid("grid", e.to_string()))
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
        }
        self.out = out;
        Ok(())
    }
}

impl CoSimUnit for ElectrostaticsUnit {
    fn info(&self) -> UnitInfo {
        let cells = vec![Dimension::Structural(vr::NZ), Dimension::Structural(vr::NX)];
        let phase_cells = vec![
            Dimension::Structural(vr::N_PHASES),
            Dimension::Structural(vr::NZ),
            Dimension::Structural(vr::NX),
        ];
        let d = Self::default();
        let mut column = Variable::parameter(
            vr::COLUMN,
            "column",
            0.0,
            None,
            "true: walls west/east, inlet south, outlet north; false: walls all round",
        );
        column.ty = VarType::Boolean;
        column.start = Start::Boolean(d.column);
        let mut axisymmetric = Variable::parameter(
            vr::AXISYMMETRIC,
            "axisymmetric",
            0.0,
            None,
            "true: r-z axisymmetric column (axis at r = 0 on the west side)",
        );
        axisymmetric.ty = VarType::Boolean;
        axisymmetric.start = Start::Boolean(d.axisymmetric);
        let wall = |vr, name: &str, dim: ValueRef, side: &str| {
            Variable::output(
                vr,
                name,
                Some("V/m"),
                vec![Dimension::Structural(dim)],
                &format!("Outward wall-normal field E.n on the {side} faces (0 if not a wall)"),
            )
        };
        UnitInfo {
            model_name: "electrostatics".into(),
            instantiation_token: "{tribobed-electrostatics-1}".into(),
            description: "Poisson for phi with eps_m(alpha), E = -grad phi, Lorentz force per solid phase (physics.md sec. 2)".into(),
            default_step: 1e-3,
            variables: vec![
                Variable::time(vr::TIME),
                Variable::structural(vr::NX, "nx", d.nx, "Cells in x (or r)"),
                Variable::structural(vr::NZ, "nz", d.nz, "Cells in z"),
                Variable::structural(vr::N_PHASES, "n_phases", d.n_phases, "Solid phases"),
                Variable::parameter(vr::LX, "lx", d.lx, Some("m"), "Domain width (x or r)"),
                Variable::parameter(vr::LZ, "lz", d.lz, Some("m"), "Domain height"),
                Variable::parameter(
                    vr::EPS_PARTICLE,
                    "eps_particle",
                    d.eps_particle,
                    None,
                    "Particle relative permittivity (Bruggeman mixture)",
                ),
                Variable::parameter(
                    vr::EPS_GAS,
                    "eps_gas",
                    d.eps_gas,
                    None,
                    "Gas relative permittivity (Bruggeman mixture)",
                ),
                Variable::parameter(
                    vr::REL_TOL,
                    "rel_tol",
                    d.rel_tol,
                    None,
                    "Relative residual the Poisson solve must reach",
                ),
                Variable::parameter(
                    vr::SKIP_TOLERANCE,
                    "skip_tolerance",
                    d.skip_tolerance,
                    None,
                    "Skip the solve when eps_m and q_v changed less than this (0: never)",
                ),
                column,
                axisymmetric,
                Variable::input(
                    vr::ALPHA_S,
                    "alpha_s",
                    vec![0.0],
                    None,
                    phase_cells.clone(),
                    "Solid volume fraction per phase and cell",
                ),
                Variable::input(
                    vr::Q_S,
                    "q_s",
                    vec![0.0],
                    Some("C/m3"),
                    phase_cells.clone(),
                    "Charge density of each solid phase (per particle volume, q_s = rho_s chi_s)",
                ),
                Variable::output(vr::PHI, "phi", Some("V"), cells.clone(), "Potential"),
                Variable::output(vr::EX, "ex", Some("V/m"), cells.clone(), "E_x at cells"),
                Variable::output(vr::EZ, "ez", Some("V/m"), cells.clone(), "E_z at cells"),
                Variable::output(
                    vr::F_ES_X,
                    "f_es_x",
                    Some("N/m3"),
                    phase_cells.clone(),
                    "x component of the Lorentz force on each phase",
                ),
                Variable::output(
                    vr::F_ES_Z,
                    "f_es_z",
                    Some("N/m3"),
                    phase_cells,
                    "z component of the Lorentz force on each phase",
                ),
                wall(vr::E_WALL_WEST, "e_wall_west", vr::NZ, "west"),
                wall(vr::E_WALL_EAST, "e_wall_east", vr::NZ, "east"),
                wall(vr::E_WALL_SOUTH, "e_wall_south", vr::NX, "south"),
                wall(vr::E_WALL_NORTH, "e_wall_north", vr::NX, "north"),
                Variable::output(
                    vr::GAUSS_RESIDUAL,
                    "gauss_residual",
                    None,
                    vec![],
                    "Relative residual of Gauss's law on the discrete fluxes",
                ),
                Variable::output(
                    vr::TOTAL_CHARGE,
                    "total_charge",
                    Some("C"),
                    vec![],
                    "Total charge (per m depth in planar geometry)",
                ),
                Variable::output(
                    vr::FIELD_ENERGY,
                    "field_energy",
                    Some("J"),
                    vec![],
                    "Field energy (per m depth in planar geometry)",
                ),
                Variable::discrete_output(
                    vr::ITERATIONS,
                    "iterations",
                    VarType::UInt64,
                    "Linear-solver iterations of the last solve",
                ),
                Variable::discrete_output(
                    vr::SKIPPED,
                    "skipped",
                    VarType::Boolean,
                    "The last step reused the previous potential (inputs changed less than skip_tolerance)",
                ),
            ],
        }
    }

    fn set_float64(&mut self, vr: ValueRef, values: &[f64]) -> Result<(), UnitError> {
        let fixed = |s: &Self| -> Result<(), UnitError> {
            if s.initialized() {
                Err(UnitError::NotAllowed(
                    "parameter after initialization".into(),
                ))
            } else {
                Ok(())
            }
        };
        match vr {
            vr::LX => {
                fixed(self)?;
                self.lx = positive("lx", scalar(vr, "lx", values)?)?
            }
            vr::LZ => {
                fixed(self)?;
                self.lz = positive("lz", scalar(vr, "lz", values)?)?
            }
            vr::EPS_PARTICLE => {
                fixed(self)?;
                self.eps_particle = positive("eps_particle", scalar(vr, "eps_particle", values)?)?
            }
            vr::EPS_GAS => {
                fixed(self)?;
                self.eps_gas = positive("eps_gas", scalar(vr, "eps_gas", values)?)?
            }
            vr::REL_TOL => {
                fixed(self)?;
                let x = scalar(vr, "rel_tol", values)?;
                if !(x > 0.0 && x < 1.0) {
                    return Err(invalid("rel_tol", format!("{x} must be in (0, 1)")));
                }
                self.rel_tol = x;
            }
            vr::SKIP_TOLERANCE => {
                fixed(self)?;
                let x = scalar(vr, "skip_tolerance", values)?;
                if !(x.is_finite() && x >= 0.0) {
                    return Err(invalid("skip_tolerance", format!("{x} must be >= 0")));
                }
                self.skip_tolerance = x;
            }
            vr::ALPHA_S | vr::Q_S => {
                let n = self.phase_cells();
                let name = if vr == vr::ALPHA_S { "alpha_s" } else { "q_s" };
                if values.len() != n {
                    return Err(UnitError::WrongLength {
                        name: name.into(),
                        vr,
                        expected: n,
                        got: values.len(),
                    });
                }
                if vr == vr::ALPHA_S {
                    if let Some(p) = values.iter().position(|a| !(0.0..=1.0).contains(a)) {
                        return Err(invalid(
                            "alpha_s",
                            format!("element {p} = {} is outside [0, 1]", values[p]),
                        ));
                    }
                    self.alpha_s.copy_from_slice(values);
                } else {
                    self.q_s.copy_from_slice(values);
                }
            }
            _ => return Err(UnitError::UnknownValueReference(vr)),
        }
        Ok(())
    }

    fn get_float64(&self, vr: ValueRef, out: &mut [f64]) -> Result<(), UnitError> {
        let o = &self.out;
        let needs_solution = matches!(vr, vr::PHI..=vr::FIELD_ENERGY);
        if needs_solution && o.phi.is_empty() {
            return Err(UnitError::NotAllowed(
                "outputs are available after exitInitializationMode".into(),
            ));
        }
        match vr {
            vr::LX => copy_out(vr, "lx", &[self.lx], out),
            vr::LZ => copy_out(vr, "lz", &[self.lz], out),
            vr::EPS_PARTICLE => copy_out(vr, "eps_particle", &[self.eps_particle], out),
            vr::EPS_GAS => copy_out(vr, "eps_gas", &[self.eps_gas], out),
            vr::REL_TOL => copy_out(vr, "rel_tol", &[self.rel_tol], out),
            vr::SKIP_TOLERANCE => copy_out(vr, "skip_tolerance", &[self.skip_tolerance], out),
            vr::ALPHA_S => copy_out(vr, "alpha_s", &self.alpha_s, out),
            vr::Q_S => copy_out(vr, "q_s", &self.q_s, out),
            vr::PHI => copy_out(vr, "phi", &o.phi, out),
            vr::EX => copy_out(vr, "ex", &o.ex, out),
            vr::EZ => copy_out(vr, "ez", &o.ez, out),
            vr::F_ES_X => copy_out(vr, "f_es_x", &o.f_es_x, out),
            vr::F_ES_Z => copy_out(vr, "f_es_z", &o.f_es_z, out),
            vr::E_WALL_WEST => copy_out(vr, "e_wall_west", &o.e_wall[0], out),
            vr::E_WALL_EAST => copy_out(vr, "e_wall_east", &o.e_wall[1], out),
            vr::E_WALL_SOUTH => copy_out(vr, "e_wall_south", &o.e_wall[2], out),
            vr::E_WALL_NORTH => copy_out(vr, "e_wall_north", &o.e_wall[3], out),
            vr::GAUSS_RESIDUAL => copy_out(vr, "gauss_residual", &[o.gauss_residual], out),
            vr::TOTAL_CHARGE => copy_out(vr, "total_charge", &[o.total_charge], out),
            vr::FIELD_ENERGY => copy_out(vr, "field_energy", &[o.field_energy], out),
            _ => Err(UnitError::UnknownValueReference(vr)),
        }
    }

    fn set_uint64(&mut self, vr: ValueRef, value: u64) -> Result<(), UnitError> {
        if self.initialized() {
            return Err(UnitError::NotAllowed(
                "structural parameters after initialization".into(),
            ));
        }
        let (name, max) = match vr {
            vr::NX => ("nx", MAX_CELLS_PER_SIDE),
            vr::NZ => ("nz", MAX_CELLS_PER_SIDE),
            vr::N_PHASES => ("n_phases", MAX_PHASES),
            _ => return Err(UnitError::UnknownValueReference(vr)),
        };
        if value == 0 || value > max {
            return Err(invalid(name, format!("{value} must be in 1..={max}")));
        }
        match vr {
            vr::NX => self.nx = value,
            vr::NZ => self.nz = value,
            _ => self.n_phases = value,
        }
        self.resize_inputs();
        Ok(())
    }

    fn get_uint64(&self, vr: ValueRef) -> Result<u64, UnitError> {
        match vr {
            vr::NX => Ok(self.nx),
            vr::NZ => Ok(self.nz),
            vr::N_PHASES => Ok(self.n_phases),
            vr::ITERATIONS => Ok(self.out.iterations),
            _ => Err(UnitError::UnknownValueReference(vr)),
        }
    }

    fn set_boolean(&mut self, vr: ValueRef, value: bool) -> Result<(), UnitError> {
        if self.initialized() {
            return Err(UnitError::NotAllowed(
                "parameter after initialization".into(),
            ));
        }
        match vr {
            vr::COLUMN => self.column = value,
            vr::AXISYMMETRIC => self.axisymmetric = value,
            _ => return Err(UnitError::UnknownValueReference(vr)),
        }
        Ok(())
    }

    fn get_boolean(&self, vr: ValueRef) -> Result<bool, UnitError> {
        match vr {
            vr::COLUMN => Ok(self.column),
            vr::AXISYMMETRIC => Ok(self.axisymmetric),
            vr::SKIPPED => Ok(self.out.skipped),
            _ => Err(UnitError::UnknownValueReference(vr)),
        }
    }

    fn enter_initialization(&mut self, _start_time: f64) -> Result<(), UnitError> {
        let model = ElectrostaticsModel::new(self.grid()?, self.config())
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
        let s = self
            .model
            .as_ref()
            .map(|m| m.state().clone())
            .unwrap_or_default();
        w.f64s(&s.phi)
            .f64s(&s.last_eps_m)
            .f64s(&s.last_charge_density);
        let o = &self.out;
        w.f64s(&o.phi)
            .f64s(&o.ex)
            .f64s(&o.ez)
            .f64s(&o.f_es_x)
            .f64s(&o.f_es_z);
        for side in &o.e_wall {
            w.f64s(side);
        }
        w.f64(o.gauss_residual)
            .f64(o.total_charge)
            .f64(o.field_energy)
            .u64(o.iterations)
            .bool(o.skipped);
        w.finish()
    }

    fn deserialize_state(&mut self, state: &[u8]) -> Result<(), UnitError> {
        let mut r = StateReader::new(state);
        let dims = (r.u64()?, r.u64()?, r.u64()?);
        if dims != (self.nx, self.nz, self.n_phases) {
            return Err(UnitError::InvalidState(format!(
                "state is for (nx, nz, n_phases) = {dims:?}, this instance has ({}, {}, {})",
                self.nx, self.nz, self.n_phases
            )));
        }
        let (n, np) = (self.cells(), self.phase_cells());
        let alpha_s = r.f64s(Some(np))?;
        let q_s = r.f64s(Some(np))?;
        let model_state = electrostatics::ElectrostaticsState {
            phi: r.f64s(Some(n))?,
            last_eps_m: r.f64s(None)?,
            last_charge_density: r.f64s(None)?,
        };
        let mut out = Outputs {
            phi: r.f64s(None)?,
            ex: r.f64s(None)?,
            ez: r.f64s(None)?,
            f_es_x: r.f64s(None)?,
            f_es_z: r.f64s(None)?,
            ..Outputs::default()
        };
        for side in out.e_wall.iter_mut() {
            *side = r.f64s(None)?;
        }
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
        self.out = out;
        Ok(())
    }
}

/// The fmpy check on the default grid (one phase): a dense blob in a
/// dilute bed, with a charge density that changes sign across the box.
pub fn fmpy_scenario() -> Scenario {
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
        parameters: vec![("lx".into(), 0.3), ("rel_tol".into(), 1e-11)],
        inputs: vec![("alpha_s".into(), alpha), ("q_s".into(), q)],
    }
}
