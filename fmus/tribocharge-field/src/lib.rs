//! FMI 3.0 Co-Simulation FMU of the tribocharge field unit: a thin shell over
//! [`tribocharging::charge_field::ChargeField`] (physics.md 3.2-3.6).
//!
//! It carries the charge per mass chi of each solid phase on the grid
//! (the transport equation of physics.md 3.5, backward Euler, one step per
//! communication step), driven by the CFD unit's `alpha_s`, solid face
//! velocities (`u_face`, `u_face_east`, `w_face`, `w_face_north`) and `theta`,
//! and by the electrostatics unit's outward wall-normal field
//! (`e_wall_west` .. `e_wall_north`): input names and shapes are those of the
//! fmus/cfd and fmus/electrostatics outputs, so a scene connects them one to
//! one. It publishes chi, q_s = rho_s chi for the Poisson unit, the wall
//! charge flux and the wall's own charge sigma_wall per wall face, the bulk,
//! wall-layer and wall-surface charges (their sum is conserved), the
//! air-breakdown check and the trapping-law diagnostics of 3.6.
//!
//! Arrays are row-major: `[phase][k][i]` with `i` (x or r) fastest; the
//! per-side arrays are along the side (k on west/east, i on south/north) with
//! zeros on sides that are not walls. Grid sizes are the structural
//! parameters `nx`, `nz`, `n_phases`; per-phase parameters are arrays of
//! `n_phases` values.
//!
//! Defaults (assumptions, stated in the variable table): medium glass beads
//! (MGB, d 267 um, rho 2476.1 kg/m^3) in a PMMA column (dPhi_wp = -1.5 V,
//! delta_c = 1e-7 m), Y* = Y/(2(1 - nu^2)) of glass (the wall as stiff as
//! glass, physics.md 3.4), plain flux with the corrected C_bc, Montilla
//! dispersion, no wall-charge feedback, E_b = 3 MV/m without a cap.
//!
//! The library is an rlib; the FMU's shared library is the
//! `tribocharge_field_fmu` cdylib example (see fmu-electrostatics for why).

use electrostatics::permittivity::{LINEAR_FIT_INTERCEPT, LINEAR_FIT_SLOPE};
use fmu_glue::checks::{invalid, not_initialized, positive};
use fmu_glue::grid::Domain;
use fmu_glue::state_bytes::{StateReader, StateWriter};
use fmu_glue::{CoSimUnit, Dimension, ModelFacts, Scenario, StepReport, UnitError, ValueRef};
use solver::{Field, Grid, Location, Side};
use tribocharging::charge_field::{
    ChargeField, ChargeFieldConfig, ChargeFieldState, DispersionModel, FieldPhase, PhaseFields,
};
use tribocharging::collision::{CondenserModel, DEFAULT_CUTOFF_DISTANCE};
use tribocharging::contact::HertzBracket;
use tribocharging::enhanced_flux::WallFluxLaw;
use tribocharging::transport::{AdvectionForm, WallFluxForm};
use tribocharging::wall_flux::{ChargingVelocityCoefficient, EquilibriumChargeForm};

/// Default cells in x (or r).
pub const DEFAULT_NX: u64 = 8;
/// Default cells in z.
pub const DEFAULT_NZ: u64 = 16;
/// Default number of solid phases.
pub const DEFAULT_N_PHASES: u64 = 1;
/// Default domain width [m]: the lab column's diameter (cases.md, facility).
pub const DEFAULT_LX: f64 = materials::facility::COLUMN_DIAMETER;
/// Default domain height [m].
pub const DEFAULT_LZ: f64 = 0.4;
/// MGB median diameter [m] (cases.md materials).
pub const DEFAULT_DIAMETER: f64 = materials::powders::MGB.d50;
/// Measured wall-layer charge per mass of MGB at RH 5 % [C/kg]: 300 x the
/// dropped -0.222 uC/kg (physics.md 3.7: 170-460 x).
pub const DEFAULT_CHI_LIMIT: f64 = -0.222e-6 * 300.0;
/// Air breakdown field [V/m].
pub const DEFAULT_BREAKDOWN_FIELD: f64 = 3e6;

const MAX_CELLS_PER_SIDE: u64 = 4096;
const MAX_PHASES: u64 = 16;

/// The effective particle-wall modulus Y* = Y/(2(1 - nu^2)) of glass on a wall
/// as stiff as glass [Pa] (physics.md 3.4: 24.6 GPa).
pub fn default_effective_modulus() -> f64 {
    let nu = materials::glass::POISSON_RATIO;
    materials::glass::YOUNGS_MODULUS / (2.0 * (1.0 - nu * nu))
}

/// The outputs of the last step (recomputed from the state and the inputs).
#[derive(Debug, Clone, Default, PartialEq)]
struct Outputs {
    chi: Vec<f64>,
    q_s: Vec<f64>,
    /// Per side (west, east, south, north): wall flux and sigma_wall.
    j_wall: [Vec<f64>; 4],
    sigma_wall: [Vec<f64>; 4],
    q_bulk: f64,
    q_wall_layer: f64,
    q_wall_surface: f64,
    balance_error: f64,
    e_wall_max: f64,
    breakdown_faces: u64,
    breakdown_time: f64,
    breakdown_x: f64,
    breakdown_z: f64,
    chi_bulk: Vec<f64>,
    chi_wall_layer: Vec<f64>,
    trap_ratio_max: Vec<f64>,
    trapped_fraction: Vec<f64>,
    c_trap_implied: Vec<f64>,
}

/// The tribocharge field unit behind the FMI interface.
#[derive(Debug)]
pub struct TribochargeFieldUnit {
    nx: u64,
    nz: u64,
    n_phases: u64,
    /// Domain width (x or r) and height [m].
    lx: f64,
    lz: f64,
    /// Walls west/east, inlet south, outlet north (else walls all round).
    column: bool,
    /// Axisymmetric r-z column (axis on the west side).
    axisymmetric: bool,
    /// Per phase: density [kg/m^3], diameter [m], chi_wall of 5.14/5.15 [C/kg], initial chi [C/kg].
    density: Vec<f64>,
    diameter: Vec<f64>,
    chi_limit: Vec<f64>,
    chi_start: Vec<f64>,
    /// Codes: flux law, C_bc, bracket, q*_eq form, wall flux form, advection form, dispersion model.
    flux_law: u64,
    coefficient: u64,
    bracket: u64,
    equilibrium_form: u64,
    wall_flux_form: u64,
    advection_form: u64,
    dispersion_model: u64,
    effective_modulus: f64,
    work_function_difference: f64,
    cutoff_distance: f64,
    dispersion: f64,
    restitution: f64,
    alpha_max: f64,
    gas_viscosity: f64,
    wall_restitution: f64,
    column_diameter: f64,
    breakdown_field: f64,
    wall_charge_feedback: bool,
    cap_at_breakdown: bool,
    // Inputs.
    alpha_s: Vec<f64>,
    u_face: Vec<f64>,
    u_face_east: Vec<f64>,
    w_face: Vec<f64>,
    w_face_north: Vec<f64>,
    theta: Vec<f64>,
    e_wall: [Vec<f64>; 4],
    /// Start time given at enterInitializationMode [s].
    start_time: f64,
    /// Built at exitInitializationMode; parameters are fixed from then on.
    model: Option<ChargeField>,
    out: Outputs,
}

impl Default for TribochargeFieldUnit {
    fn default() -> Self {
        let mut u = Self {
            nx: DEFAULT_NX,
            nz: DEFAULT_NZ,
            n_phases: DEFAULT_N_PHASES,
            lx: DEFAULT_LX,
            lz: DEFAULT_LZ,
            column: true,
            axisymmetric: false,
            density: vec![],
            diameter: vec![],
            chi_limit: vec![],
            chi_start: vec![],
            flux_law: 0,
            coefficient: 0,
            bracket: 16,
            equilibrium_form: 0,
            wall_flux_form: 0,
            advection_form: 0,
            dispersion_model: 0,
            effective_modulus: default_effective_modulus(),
            work_function_difference: materials::pmma::WORK_FUNCTION
                - materials::glass::WORK_FUNCTION,
            cutoff_distance: DEFAULT_CUTOFF_DISTANCE,
            dispersion: 1e-5,
            restitution: 0.9,
            alpha_max: 0.64,
            gas_viscosity: materials::air::VISCOSITY,
            wall_restitution: 1.0,
            column_diameter: 0.0,
            breakdown_field: DEFAULT_BREAKDOWN_FIELD,
            wall_charge_feedback: false,
            cap_at_breakdown: false,
            alpha_s: vec![],
            u_face: vec![],
            u_face_east: vec![],
            w_face: vec![],
            w_face_north: vec![],
            theta: vec![],
            e_wall: Default::default(),
            start_time: 0.0,
            model: None,
            out: Outputs::default(),
        };
        u.resize();
        u
    }
}

fn code(name: &str, x: u64, allowed: &[u64], meaning: &str) -> Result<u64, UnitError> {
    if allowed.contains(&x) {
        Ok(x)
    } else {
        Err(invalid(name, format!("{x} is not {meaning}")))
    }
}

/// The model's errors, with the parameter they name when they do.
fn model_err(e: tribocharging::TribochargingError) -> UnitError {
    match &e {
        tribocharging::TribochargingError::InvalidParameter { name, .. } => {
            invalid(name, e.to_string())
        }
        _ => invalid("configuration", e.to_string()),
    }
}

impl TribochargeFieldUnit {
    fn cells(&self) -> usize {
        (self.nx * self.nz) as usize
    }
    fn phases(&self) -> usize {
        self.n_phases as usize
    }
    fn resize(&mut self) {
        let (n, p, nx, nz) = (
            self.cells(),
            self.phases(),
            self.nx as usize,
            self.nz as usize,
        );
        let keep = |v: &[f64], default: f64| -> Vec<f64> {
            (0..p)
                .map(|s| v.get(s).or(v.first()).copied().unwrap_or(default))
                .collect()
        };
        self.density = keep(&self.density, materials::glass::DENSITY);
        self.diameter = keep(&self.diameter, DEFAULT_DIAMETER);
        self.chi_limit = keep(&self.chi_limit, DEFAULT_CHI_LIMIT);
        self.chi_start = keep(&self.chi_start, 0.0);
        self.alpha_s = vec![0.0; n * p];
        self.u_face = vec![0.0; n * p];
        self.w_face = vec![0.0; n * p];
        self.theta = vec![0.0; n * p];
        self.u_face_east = vec![0.0; nz * p];
        self.w_face_north = vec![0.0; nx * p];
        self.e_wall = [vec![0.0; nz], vec![0.0; nz], vec![0.0; nx], vec![0.0; nx]];
    }
    fn fixed(&self) -> Result<(), UnitError> {
        not_initialized(self.model.is_some())
    }
    fn set_size(&mut self, which: ValueRef, value: u64) -> Result<(), UnitError> {
        let (name, max) = match which {
            vr::NX => ("nx", MAX_CELLS_PER_SIDE),
            vr::NZ => ("nz", MAX_CELLS_PER_SIDE),
            _ => ("n_phases", MAX_PHASES),
        };
        let value = fmu_glue::checks::size(self.model.is_some(), name, value, 1..=max)?;
        match which {
            vr::NX => self.nx = value,
            vr::NZ => self.nz = value,
            _ => self.n_phases = value,
        }
        self.resize();
        Ok(())
    }
    fn set_phase(&mut self, which: ValueRef, values: &[f64]) -> Result<(), UnitError> {
        self.fixed()?;
        let (name, slot, positive_only) = match which {
            vr::DENSITY => ("density", &mut self.density, true),
            vr::DIAMETER => ("diameter", &mut self.diameter, true),
            vr::CHI_LIMIT => ("chi_limit", &mut self.chi_limit, false),
            _ => ("chi_start", &mut self.chi_start, false),
        };
        if let Some(p) = values
            .iter()
            .position(|x| !x.is_finite() || (positive_only && *x <= 0.0))
        {
            return Err(invalid(
                name,
                format!(
                    "element {p} = {} must be finite{}",
                    values[p],
                    if positive_only { " and > 0" } else { "" }
                ),
            ));
        }
        slot.copy_from_slice(values);
        Ok(())
    }

    /// The grid (an axisymmetric domain is always a column here).
    fn grid(&self) -> Result<Grid, UnitError> {
        let (cells, lengths) = ((self.nx, self.nz), (self.lx, self.lz));
        let column = self.column || self.axisymmetric;
        Domain::new(cells, lengths, self.axisymmetric, column).grid("grid")
    }

    /// The model configuration the parameters select; errors name the key.
    pub fn config(&self) -> Result<ChargeFieldConfig, UnitError> {
        let law = match self.flux_law {
            0 => WallFluxLaw::Plain,
            1 => WallFluxLaw::Enhanced5_14,
            _ => WallFluxLaw::Reduced5_15,
        };
        let phases = (0..self.phases())
            .map(|s| FieldPhase {
                density: self.density[s],
                diameter: self.diameter[s],
                chi_limit: self.chi_limit[s],
                chi_start: self.chi_start[s],
            })
            .collect();
        let column_diameter = if self.column_diameter > 0.0 {
            self.column_diameter
        } else if self.axisymmetric {
            2.0 * self.lx
        } else {
            self.lx
        };
        let config = ChargeFieldConfig {
            phases,
            law,
            coefficient: if self.coefficient == 0 {
                ChargingVelocityCoefficient::Corrected
            } else {
                ChargingVelocityCoefficient::Source
            },
            bracket: if self.bracket == 16 {
                HertzBracket::Hertz16
            } else {
                HertzBracket::Kolehmainen32
            },
            effective_modulus: self.effective_modulus,
            condenser: CondenserModel {
                work_function_difference: self.work_function_difference,
                cutoff_distance: self.cutoff_distance,
                wall_surface_charge: 0.0,
            },
            equilibrium_form: if self.equilibrium_form == 0 {
                EquilibriumChargeForm::Condenser
            } else {
                EquilibriumChargeForm::Kolehmainen
            },
            wall_flux_form: if self.wall_flux_form == 0 {
                WallFluxForm::Robin
            } else {
                WallFluxForm::DirectFlux
            },
            advection_form: if self.advection_form == 0 {
                AdvectionForm::ContinuityCorrected
            } else {
                AdvectionForm::Conservative
            },
            dispersion: if self.dispersion_model == 0 {
                DispersionModel::Montilla {
                    restitution: self.restitution,
                    alpha_max: self.alpha_max,
                    gas_viscosity: self.gas_viscosity,
                }
            } else {
                DispersionModel::Constant(self.dispersion)
            },
            wall_charge_feedback: self.wall_charge_feedback,
            breakdown_field: self.breakdown_field,
            cap_at_breakdown: self.cap_at_breakdown,
            wall_restitution: self.wall_restitution,
            column_diameter,
            permittivity_slope: LINEAR_FIT_SLOPE,
            permittivity_intercept: LINEAR_FIT_INTERCEPT,
        };
        config.validate().map_err(model_err)?;
        Ok(config)
    }

    /// alpha_s per phase in cell order.
    fn alpha_per_phase(&self) -> Vec<Vec<f64>> {
        self.alpha_s
            .chunks(self.cells())
            .map(<[f64]>::to_vec)
            .collect()
    }

    /// The CFD inputs as per-phase fields on `g`.
    fn phase_fields(&self, g: &Grid) -> Result<Vec<PhaseFields>, UnitError> {
        let (nx, nz, n) = (self.nx as usize, self.nz as usize, self.cells());
        let mut out = Vec::with_capacity(self.phases());
        let field = |loc, data: Vec<f64>| {
            Field::from_vec(g, loc, data).map_err(|e| invalid("inputs", e.to_string()))
        };
        for s in 0..self.phases() {
            let mut ux = Vec::with_capacity((nx + 1) * nz);
            for k in 0..nz {
                ux.extend_from_slice(&self.u_face[s * n + k * nx..s * n + (k + 1) * nx]);
                ux.push(self.u_face_east[s * nz + k]);
            }
            let mut uz = self.w_face[s * n..(s + 1) * n].to_vec();
            uz.extend_from_slice(&self.w_face_north[s * nx..(s + 1) * nx]);
            out.push(PhaseFields {
                alpha: field(Location::Cell, self.alpha_s[s * n..(s + 1) * n].to_vec())?,
                velocity_x: field(Location::FaceX, ux)?,
                velocity_z: field(Location::FaceZ, uz)?,
                theta: field(Location::Cell, self.theta[s * n..(s + 1) * n].to_vec())?,
            });
        }
        Ok(out)
    }

    /// The wall-normal field per wall face of `model`, from the side inputs.
    fn e_wall_faces(&self, model: &ChargeField) -> Vec<f64> {
        model
            .wall_faces()
            .iter()
            .map(|f| self.e_wall[side_slot(f.side)][f.index])
            .collect()
    }

    /// Recomputes the outputs from the model and the current inputs.
    fn refresh(&mut self) -> Result<(), UnitError> {
        let model = self
            .model
            .as_ref()
            .ok_or_else(|| UnitError::NotAllowed("outputs before initialization".into()))?;
        let g = model.grid().clone();
        let st = model.state();
        let (nx, nz, n) = (self.nx as usize, self.nz as usize, self.cells());
        let mut o = Outputs {
            chi: st.chi.concat(),
            ..Outputs::default()
        };
        o.q_s = o
            .chi
            .iter()
            .enumerate()
            .map(|(c, chi)| self.density[c / n] * chi)
            .collect();
        o.j_wall = [vec![0.0; nz], vec![0.0; nz], vec![0.0; nx], vec![0.0; nx]];
        o.sigma_wall = o.j_wall.clone();
        for (f, face) in model.wall_faces().iter().enumerate() {
            o.j_wall[side_slot(face.side)][face.index] = st.wall_flux[f];
            o.sigma_wall[side_slot(face.side)][face.index] = st.sigma[f];
        }
        let t = model.totals();
        o.q_bulk = t.bulk;
        o.q_wall_layer = t.wall_layer;
        o.q_wall_surface = t.wall_surface;
        o.balance_error = model.balance_error();
        o.e_wall_max = st.e_wall_max;
        o.breakdown_faces = st.breakdown_faces;
        o.breakdown_time = st.breakdown_time;
        if let Some(face) = model.wall_faces().get(st.breakdown_face as usize) {
            let (i, k) = face.cell;
            (o.breakdown_x, o.breakdown_z) = match face.side {
                Side::West => (g.x_faces()[0], g.zc(k)),
                Side::East => (g.x_faces()[nx], g.zc(k)),
                Side::South => (g.xc(i), g.z_faces()[0]),
                Side::North => (g.xc(i), g.z_faces()[nz]),
            };
        } else {
            (o.breakdown_x, o.breakdown_z) = (-1.0, -1.0);
        }
        let e = self.e_wall_faces(model);
        for s in 0..self.phases() {
            let theta =
                Field::from_vec(&g, Location::Cell, self.theta[s * n..(s + 1) * n].to_vec())
                    .map_err(|e| invalid("theta", e.to_string()))?;
            let d = model
                .trapping(s, &e, &theta)
                .map_err(|e| UnitError::StepFailed(e.to_string()))?;
            o.chi_bulk.push(d.chi_bulk);
            o.chi_wall_layer.push(d.chi_wall_layer);
            o.trap_ratio_max.push(d.max_ratio);
            o.trapped_fraction.push(d.trapped_fraction);
            o.c_trap_implied.push(d.implied_c_trap);
        }
        self.out = o;
        Ok(())
    }

    fn solved(&self) -> Result<&Outputs, UnitError> {
        if self.out.chi.is_empty() {
            Err(UnitError::NotAllowed(
                "outputs are available after exitInitializationMode".into(),
            ))
        } else {
            Ok(&self.out)
        }
    }
}

/// The slot of a side in the per-side arrays (west, east, south, north).
fn side_slot(side: Side) -> usize {
    match side {
        Side::West => 0,
        Side::East => 1,
        Side::South => 2,
        Side::North => 3,
    }
}

/// The shapes of the arrays: (n_phases, nz, nx) and (n_phases).
const PHASE_CELLS: &[ValueRef] = &[vr::N_PHASES, vr::NZ, vr::NX];
const PER_PHASE: &[ValueRef] = &[vr::N_PHASES];

fmu_glue::variables! {
    unit TribochargeFieldUnit, facts ModelFacts {
        model_name: "tribocharge_field",
        instantiation_token: "{tribobed-tribocharge-field-1}",
        description: "Charge per mass of each solid phase on the grid (physics.md 3.5) with the wall flux of 3.3 / 5.14 / 5.15, the wall's own charge, air breakdown and the trapping-law diagnostics (3.6)",
        default_step: 1e-2,
    };
    TIME = 0 => time();
    NX = 1 => structural("nx", "Cells in x (or r); as the CFD unit's", |u| Ok(u.nx), |u, n| u.set_size(vr::NX, n));
    NZ = 2 => structural("nz", "Cells in z; as the CFD unit's", |u| Ok(u.nz), |u, n| u.set_size(vr::NZ, n));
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
    COLUMN = 12 => parameter("column", None, "true (default): walls west/east, inlet south, outlet north; false: walls all round", |u| Ok(u.column), |u, b| {
        u.fixed()?;
        u.column = b;
        Ok(())
    });
    AXISYMMETRIC = 13 => parameter("axisymmetric", None, "true: r-z axisymmetric column (axis at r = 0 on the west side)", |u| Ok(u.axisymmetric), |u, b| {
        u.fixed()?;
        u.axisymmetric = b;
        Ok(())
    });
    DENSITY = 20 => array_parameter("density", Some("kg/m3"), "Particle density per solid phase (default glass, 2476.1)", Dimension::shape(PER_PHASE), |u| Ok(&u.density), |u, v| u.set_phase(vr::DENSITY, v));
    DIAMETER = 21 => array_parameter("diameter", Some("m"), "Particle diameter per solid phase (default MGB d50, 267 um)", Dimension::shape(PER_PHASE), |u| Ok(&u.diameter), |u, v| u.set_phase(vr::DIAMETER, v));
    CHI_LIMIT = 22 => array_parameter("chi_limit", Some("C/kg"), "Wall-layer charge per mass chi_wall of eqs. 5.14/5.15 per phase (flux_law 1, 2; default 300 x -0.222 uC/kg, the measured MGB wall layer, physics.md 3.7)", Dimension::shape(PER_PHASE), |u| Ok(&u.chi_limit), |u, v| u.set_phase(vr::CHI_LIMIT, v));
    CHI_START = 23 => array_parameter("chi_start", Some("C/kg"), "Initial charge per mass per phase, uniform", Dimension::shape(PER_PHASE), |u| Ok(&u.chi_start), |u, v| u.set_phase(vr::CHI_START, v));
    FLUX_LAW = 30 => parameter("flux_law", None, "Wall flux law: 0 plain (physics.md 3.3, default), 1 enhanced (eq. 5.14), 2 reduced (eq. 5.15)", |u| Ok(u.flux_law), |u, x| {
        u.fixed()?;
        u.flux_law = code("flux_law", x, &[0, 1, 2], "0 (plain), 1 (eq. 5.14) or 2 (eq. 5.15)")?;
        Ok(())
    });
    COEFFICIENT = 31 => parameter("coefficient", None, "C_bc of the charging velocity k (physics.md 3.3): 0 corrected (default, ~0.404), 1 the source's (~0.0765)", |u| Ok(u.coefficient), |u, x| {
        u.fixed()?;
        u.coefficient = code("coefficient", x, &[0, 1], "0 (corrected) or 1 (source)")?;
        Ok(())
    });
    BRACKET = 32 => parameter("bracket", None, "Constant of the A_max bracket (physics.md 3.1): 16 (default) or Kolehmainen's 32", |u| Ok(u.bracket), |u, x| {
        u.fixed()?;
        u.bracket = code("bracket", x, &[16, 32], "16 or 32")?;
        Ok(())
    });
    EQUILIBRIUM_FORM = 33 => parameter("equilibrium_form", None, "q*_eq (physics.md 3.3): 0 condenser (default), 1 Kolehmainen (half)", |u| Ok(u.equilibrium_form), |u, x| {
        u.fixed()?;
        u.equilibrium_form = code("equilibrium_form", x, &[0, 1], "0 (condenser) or 1 (Kolehmainen)")?;
        Ok(())
    });
    WALL_FLUX_FORM = 34 => parameter("wall_flux_form", None, "Wall-face treatment (physics.md 3.3): 0 implicit Robin face value (default), 1 the flux imposed directly with the wall-cell charge", |u| Ok(u.wall_flux_form), |u, x| {
        u.fixed()?;
        u.wall_flux_form = code("wall_flux_form", x, &[0, 1], "0 (Robin) or 1 (direct flux)")?;
        Ok(())
    });
    ADVECTION_FORM = 35 => parameter("advection_form", None, "0 continuity-corrected advective form (default, bounded for any inputs), 1 conservative (charge conserved to round-off for any inputs)", |u| Ok(u.advection_form), |u, x| {
        u.fixed()?;
        u.advection_form = code("advection_form", x, &[0, 1], "0 (continuity-corrected) or 1 (conservative)")?;
        Ok(())
    });
    DISPERSION_MODEL = 36 => parameter("dispersion_model", None, "Dispersion D of physics.md 3.5: 0 Montilla (physics.md 3.4) from a_s and Theta (default), 1 the constant `dispersion`", |u| Ok(u.dispersion_model), |u, x| {
        u.fixed()?;
        u.dispersion_model = code("dispersion_model", x, &[0, 1], "0 (Montilla) or 1 (constant)")?;
        Ok(())
    });
    EFFECTIVE_MODULUS = 40 => parameter("effective_modulus", Some("Pa"), "Effective particle-wall modulus Y* (default Y/(2(1 - nu^2)) of glass, the wall as stiff as glass, physics.md 3.4)", |u| Ok(u.effective_modulus), |u, x| {
        u.fixed()?;
        u.effective_modulus = positive("effective_modulus", x)?;
        Ok(())
    });
    WORK_FUNCTION_DIFFERENCE = 41 => parameter("work_function_difference", Some("V"), "dPhi_wp = Phi_wall - Phi_particle (default PMMA - glass = -1.5 V, physics.md 3.3)", |u| Ok(u.work_function_difference), |u, x| {
        u.fixed()?;
        if !x.is_finite() {
            return Err(invalid("work_function_difference", format!("{x} must be finite")));
        }
        u.work_function_difference = x;
        Ok(())
    });
    CUTOFF_DISTANCE = 42 => parameter("cutoff_distance", Some("m"), "Cut-off distance delta_c of the condenser model (physics.md 3.2)", |u| Ok(u.cutoff_distance), |u, x| {
        u.fixed()?;
        u.cutoff_distance = positive("cutoff_distance", x)?;
        Ok(())
    });
    DISPERSION = 43 => parameter("dispersion", Some("m2/s"), "Constant dispersion coefficient (dispersion_model 1)", |u| Ok(u.dispersion), |u, x| {
        u.fixed()?;
        if !(x.is_finite() && x >= 0.0) {
            return Err(invalid("dispersion", format!("{x} must be finite and >= 0")));
        }
        u.dispersion = x;
        Ok(())
    });
    RESTITUTION = 44 => parameter("restitution", None, "Particle-particle restitution e of the Montilla dispersion (physics.md 1.3: 0.9)", |u| Ok(u.restitution), |u, x| {
        u.fixed()?;
        if !(0.0..=1.0).contains(&x) {
            return Err(invalid("restitution", format!("{x} must be in [0, 1]")));
        }
        u.restitution = x;
        Ok(())
    });
    ALPHA_MAX = 45 => parameter("alpha_max", None, "Maximum packing of g0 in the Montilla dispersion (physics.md 1.3: 0.64; a_s is capped just below it there)", |u| Ok(u.alpha_max), |u, x| {
        u.fixed()?;
        if !(x > 0.0 && x <= 1.0) {
            return Err(invalid("alpha_max", format!("{x} must be in (0, 1]")));
        }
        u.alpha_max = x;
        Ok(())
    });
    GAS_VISCOSITY = 46 => parameter("gas_viscosity", Some("Pa.s"), "Gas viscosity of the Stokes drag time 1/tau_F = 18 mu_g/(rho_p d_p^2) in the Montilla dispersion (air)", |u| Ok(u.gas_viscosity), |u, x| {
        u.fixed()?;
        u.gas_viscosity = positive("gas_viscosity", x)?;
        Ok(())
    });
    WALL_RESTITUTION = 47 => parameter("wall_restitution", None, "Particle-wall restitution e_w of the trapping law (physics.md 3.6; 3.3 takes e_w = 1)", |u| Ok(u.wall_restitution), |u, x| {
        u.fixed()?;
        u.wall_restitution = positive("wall_restitution", x)?;
        Ok(())
    });
    COLUMN_DIAMETER = 48 => parameter("column_diameter", Some("m"), "Column diameter D of the trapping law's C_trap (physics.md 3.6); 0 (default): lx, or 2 lx when axisymmetric", |u| Ok(u.column_diameter), |u, x| {
        u.fixed()?;
        if !(x.is_finite() && x >= 0.0) {
            return Err(invalid("column_diameter", format!("{x} must be finite and >= 0")));
        }
        u.column_diameter = x;
        Ok(())
    });
    BREAKDOWN_FIELD = 49 => parameter("breakdown_field", Some("V/m"), "Air breakdown field E_b: wall faces with |E.n| >= E_b are reported (air: 3 MV/m)", |u| Ok(u.breakdown_field), |u, x| {
        u.fixed()?;
        u.breakdown_field = positive("breakdown_field", x)?;
        Ok(())
    });
    WALL_CHARGE_FEEDBACK = 50 => parameter("wall_charge_feedback", None, "true: the wall's own charge sigma_wall enters chi_eq (physics.md 3.2-3.3); false (default, the source's model): sigma_wall is only accumulated and reported", |u| Ok(u.wall_charge_feedback), |u, b| {
        u.fixed()?;
        u.wall_charge_feedback = b;
        Ok(())
    });
    CAP_AT_BREAKDOWN = 51 => parameter("cap_at_breakdown", None, "true: a wall face at breakdown takes no further charge (k = 0) while |E.n| >= E_b", |u| Ok(u.cap_at_breakdown), |u, b| {
        u.fixed()?;
        u.cap_at_breakdown = b;
        Ok(())
    });
    ALPHA_S = 60 => input("alpha_s", None, Dimension::shape(PHASE_CELLS), vec![0.0], "Solid volume fraction per phase and cell (cfd.alpha_s)", |u| Ok(&u.alpha_s), |u, v| {
        if let Some(p) = v.iter().position(|a| !(0.0..=1.0).contains(a)) {
            return Err(invalid("alpha_s", format!("element {p} = {} is outside [0, 1]", v[p])));
        }
        u.alpha_s.copy_from_slice(v);
        Ok(())
    });
    U_FACE = 61 => input("u_face", Some("m/s"), Dimension::shape(PHASE_CELLS), vec![0.0], "Solids x velocity on the west face of each cell (cfd.u_face)", |u| Ok(&u.u_face), |u, v| {
        u.u_face.copy_from_slice(v);
        Ok(())
    });
    U_FACE_EAST = 62 => input("u_face_east", Some("m/s"), Dimension::shape(&[vr::N_PHASES, vr::NZ]), vec![0.0], "Solids x velocity on the east boundary face of each row (cfd.u_face_east)", |u| Ok(&u.u_face_east), |u, v| {
        u.u_face_east.copy_from_slice(v);
        Ok(())
    });
    W_FACE = 63 => input("w_face", Some("m/s"), Dimension::shape(PHASE_CELLS), vec![0.0], "Solids z velocity on the south face of each cell (cfd.w_face)", |u| Ok(&u.w_face), |u, v| {
        u.w_face.copy_from_slice(v);
        Ok(())
    });
    W_FACE_NORTH = 64 => input("w_face_north", Some("m/s"), Dimension::shape(&[vr::N_PHASES, vr::NX]), vec![0.0], "Solids z velocity on the top boundary face of each column (cfd.w_face_north)", |u| Ok(&u.w_face_north), |u, v| {
        u.w_face_north.copy_from_slice(v);
        Ok(())
    });
    THETA = 65 => input("theta", Some("m2/s2"), Dimension::shape(PHASE_CELLS), vec![0.0], "Granular temperature per phase and cell (cfd.theta); sets k on wall faces", |u| Ok(&u.theta), |u, v| {
        if let Some(p) = v.iter().position(|t| *t < 0.0) {
            return Err(invalid("theta", format!("element {p} = {} is negative", v[p])));
        }
        u.theta.copy_from_slice(v);
        Ok(())
    });
    E_WALL_WEST = 66 => input("e_wall_west", Some("V/m"), Dimension::shape(&[vr::NZ]), vec![0.0], "Outward wall-normal field E.n on the west faces (electrostatics.e_wall_west)", |u| Ok(&u.e_wall[0]), |u, v| {
        u.e_wall[0].copy_from_slice(v);
        Ok(())
    });
    E_WALL_EAST = 67 => input("e_wall_east", Some("V/m"), Dimension::shape(&[vr::NZ]), vec![0.0], "Outward wall-normal field E.n on the east faces (electrostatics.e_wall_east)", |u| Ok(&u.e_wall[1]), |u, v| {
        u.e_wall[1].copy_from_slice(v);
        Ok(())
    });
    E_WALL_SOUTH = 68 => input("e_wall_south", Some("V/m"), Dimension::shape(&[vr::NX]), vec![0.0], "Outward wall-normal field E.n on the south faces (electrostatics.e_wall_south)", |u| Ok(&u.e_wall[2]), |u, v| {
        u.e_wall[2].copy_from_slice(v);
        Ok(())
    });
    E_WALL_NORTH = 69 => input("e_wall_north", Some("V/m"), Dimension::shape(&[vr::NX]), vec![0.0], "Outward wall-normal field E.n on the north faces (electrostatics.e_wall_north)", |u| Ok(&u.e_wall[3]), |u, v| {
        u.e_wall[3].copy_from_slice(v);
        Ok(())
    });
    CHI = 80 => output("chi", Some("C/kg"), Dimension::shape(PHASE_CELLS), "Charge per mass per phase and cell", |u| Ok(&u.solved()?.chi));
    Q_S = 81 => output("q_s", Some("C/m3"), Dimension::shape(PHASE_CELLS), "Charge density per particle volume q_s = rho_s chi (to electrostatics.q_s)", |u| Ok(&u.solved()?.q_s));
    J_WALL_WEST = 82 => output("j_wall_west", Some("C/m2.s"), Dimension::shape(&[vr::NZ]), "Charge flux into the solids on the west wall faces over the last step, all phases (0 if not a wall)", |u| Ok(&u.solved()?.j_wall[0]));
    J_WALL_EAST = 83 => output("j_wall_east", Some("C/m2.s"), Dimension::shape(&[vr::NZ]), "Charge flux into the solids on the east wall faces", |u| Ok(&u.solved()?.j_wall[1]));
    J_WALL_SOUTH = 84 => output("j_wall_south", Some("C/m2.s"), Dimension::shape(&[vr::NX]), "Charge flux into the solids on the south wall faces", |u| Ok(&u.solved()?.j_wall[2]));
    J_WALL_NORTH = 85 => output("j_wall_north", Some("C/m2.s"), Dimension::shape(&[vr::NX]), "Charge flux into the solids on the north wall faces", |u| Ok(&u.solved()?.j_wall[3]));
    SIGMA_WALL_WEST = 86 => output("sigma_wall_west", Some("C/m2"), Dimension::shape(&[vr::NZ]), "The wall's own surface charge on the west faces (minus the charge the particles took there)", |u| Ok(&u.solved()?.sigma_wall[0]));
    SIGMA_WALL_EAST = 87 => output("sigma_wall_east", Some("C/m2"), Dimension::shape(&[vr::NZ]), "The wall's own surface charge on the east faces", |u| Ok(&u.solved()?.sigma_wall[1]));
    SIGMA_WALL_SOUTH = 88 => output("sigma_wall_south", Some("C/m2"), Dimension::shape(&[vr::NX]), "The wall's own surface charge on the south faces", |u| Ok(&u.solved()?.sigma_wall[2]));
    SIGMA_WALL_NORTH = 89 => output("sigma_wall_north", Some("C/m2"), Dimension::shape(&[vr::NX]), "The wall's own surface charge on the north faces", |u| Ok(&u.solved()?.sigma_wall[3]));
    Q_BULK = 90 => scalar_output("q_bulk", Some("C"), "Charge of the particles in the cells without a wall face (per m depth in planar geometry)", |u| Ok(u.solved()?.q_bulk));
    Q_WALL_LAYER = 91 => scalar_output("q_wall_layer", Some("C"), "Charge of the particles in the cells next to a wall (the wall layer)", |u| Ok(u.solved()?.q_wall_layer));
    Q_WALL_SURFACE = 92 => scalar_output("q_wall_surface", Some("C"), "The wall's own charge, sum of sigma_wall A", |u| Ok(u.solved()?.q_wall_surface));
    Q_TOTAL = 93 => scalar_output("q_total", Some("C"), "q_bulk + q_wall_layer + q_wall_surface (conserved but for outlet outflow)", |u| {
        let o = u.solved()?;
        Ok(o.q_bulk + o.q_wall_layer + o.q_wall_surface)
    });
    CHARGE_BALANCE_ERROR = 94 => scalar_output("charge_balance_error", Some("C"), "q_total - q_total(0) + outlet outflow - continuity-correction source since the start: zero to round-off", |u| Ok(u.solved()?.balance_error));
    E_WALL_MAX = 95 => scalar_output("e_wall_max", Some("V/m"), "Largest |E.n| over the wall faces in the last step", |u| Ok(u.solved()?.e_wall_max));
    BREAKDOWN_FACES = 96 => uint64_output("breakdown_faces", "Wall faces with |E.n| >= breakdown_field in the last step", |u| Ok(u.solved()?.breakdown_faces));
    BREAKDOWN_TIME = 97 => scalar_output("breakdown_time", Some("s"), "Start of the step in which a wall face first reached breakdown (-1: never)", |u| Ok(u.solved()?.breakdown_time));
    BREAKDOWN_X = 98 => scalar_output("breakdown_x", Some("m"), "x (r) of the first wall face that reached breakdown (-1: none)", |u| Ok(u.solved()?.breakdown_x));
    BREAKDOWN_Z = 99 => scalar_output("breakdown_z", Some("m"), "z of the first wall face that reached breakdown (-1: none)", |u| Ok(u.solved()?.breakdown_z));
    CHI_BULK = 100 => output("chi_bulk", Some("C/kg"), Dimension::shape(PER_PHASE), "Mass-weighted mean chi of the bulk cells per phase (the 0-D model's chi_dropped)", |u| Ok(&u.solved()?.chi_bulk));
    CHI_WALL_LAYER = 101 => output("chi_wall_layer", Some("C/kg"), Dimension::shape(PER_PHASE), "Mass-weighted mean chi of the wall-layer cells per phase (the 0-D model's chi_wall)", |u| Ok(&u.solved()?.chi_wall_layer));
    TRAP_RATIO_MAX = 102 => output("trap_ratio_max", None, Dimension::shape(PER_PHASE), "Largest q* E.n / F over the wall faces, F = (9/4) e_w^2 Theta m_p a_p/d_p the force that stops a particle within one mean free path (physics.md 3.6): >= 1 traps", |u| Ok(&u.solved()?.trap_ratio_max));
    TRAPPED_FRACTION = 103 => output("trapped_fraction", None, Dimension::shape(PER_PHASE), "Wall area fraction where q* E.n >= F (physics.md 3.6)", |u| Ok(&u.solved()?.trapped_fraction));
    C_TRAP_IMPLIED = 104 => output("c_trap_implied", None, Dimension::shape(PER_PHASE), "q_drop q*_wall over the trapping law's product at C_trap = 1 (slab, eps_m of the linear fit at the bulk a_p; physics.md 3.6): the C_trap the run implies (0 if undefined)", |u| Ok(&u.solved()?.c_trap_implied));
}

impl CoSimUnit for TribochargeFieldUnit {
    fmu_glue::dispatch_variables!();

    fn enter_initialization(&mut self, start_time: f64) -> Result<(), UnitError> {
        // Per-phase parameter arrays may still be set in initialization mode
        // (the orchestrator sets arrays there), so the model is built on exit;
        // the grid is checked now.
        self.grid()?;
        self.start_time = start_time;
        Ok(())
    }

    fn exit_initialization(&mut self) -> Result<(), UnitError> {
        // The initial a_s is the one set during initialization.
        let model = ChargeField::new(
            self.grid()?,
            self.config()?,
            &self.alpha_per_phase(),
            self.start_time,
        )
        .map_err(model_err)?;
        self.model = Some(model);
        self.refresh()
    }

    fn do_step(&mut self, _t: f64, dt: f64) -> Result<StepReport, UnitError> {
        let model = self
            .model
            .as_ref()
            .ok_or_else(|| UnitError::NotAllowed("step before initialization".into()))?;
        let fields = self.phase_fields(model.grid())?;
        let e = self.e_wall_faces(model);
        // On failure the model keeps its state (the step builds the next one aside).
        self.model
            .as_mut()
            .expect("checked above")
            .step(&fields, &e, dt)
            .map_err(|e| UnitError::StepFailed(e.to_string()))?;
        self.refresh()?;
        Ok(StepReport::default())
    }

    fn serialize_state(&self) -> Vec<u8> {
        let mut w = StateWriter::new();
        w.u64(self.nx).u64(self.nz).u64(self.n_phases);
        for v in [
            &self.alpha_s,
            &self.u_face,
            &self.u_face_east,
            &self.w_face,
            &self.w_face_north,
            &self.theta,
        ] {
            w.f64s(v);
        }
        for v in &self.e_wall {
            w.f64s(v);
        }
        if let Some(m) = &self.model {
            let st = m.state();
            w.bool(true).f64(st.time);
            for v in st.chi.iter().chain(&st.alpha_old) {
                w.f64s(v);
            }
            w.f64s(&st.sigma).f64s(&st.wall_flux);
            w.f64(st.initial_charge)
                .f64(st.outlet_charge_out)
                .f64(st.continuity_source)
                .f64(st.breakdown_time)
                .u64(st.breakdown_faces)
                .f64(st.e_wall_max)
                .u64(st.breakdown_face);
        } else {
            w.bool(false);
        }
        w.finish()
    }

    fn deserialize_state(&mut self, state: &[u8]) -> Result<(), UnitError> {
        let mut r = StateReader::new(state);
        r.expect_sizes((self.nx, self.nz, self.n_phases))?;
        let mut inputs = Vec::new();
        for len in [
            self.alpha_s.len(),
            self.u_face.len(),
            self.u_face_east.len(),
            self.w_face.len(),
            self.w_face_north.len(),
            self.theta.len(),
            self.e_wall[0].len(),
            self.e_wall[1].len(),
            self.e_wall[2].len(),
            self.e_wall[3].len(),
        ] {
            inputs.push(r.f64s(Some(len))?);
        }
        if !r.bool()? {
            return Err(UnitError::InvalidState(
                "the state was saved before initialization".into(),
            ));
        }
        let (n, p) = (self.cells(), self.phases());
        let time = r.f64()?;
        let mut fields = Vec::with_capacity(2 * p);
        for _ in 0..2 * p {
            fields.push(r.f64s(Some(n))?);
        }
        let alpha_old = fields.split_off(p);
        let st = ChargeFieldState {
            time,
            chi: fields,
            alpha_old,
            sigma: r.f64s(None)?,
            wall_flux: r.f64s(None)?,
            initial_charge: r.f64()?,
            outlet_charge_out: r.f64()?,
            continuity_source: r.f64()?,
            breakdown_time: r.f64()?,
            breakdown_faces: r.u64()?,
            e_wall_max: r.f64()?,
            breakdown_face: r.u64()?,
        };
        r.finish()?;
        self.model
            .as_mut()
            .ok_or_else(|| UnitError::NotAllowed("restore before initialization".into()))?
            .set_state(st)
            .map_err(|e| UnitError::InvalidState(e.to_string()))?;
        let mut it = inputs.into_iter();
        for slot in [
            &mut self.alpha_s,
            &mut self.u_face,
            &mut self.u_face_east,
            &mut self.w_face,
            &mut self.w_face_north,
            &mut self.theta,
        ] {
            *slot = it.next().expect("ten arrays read");
        }
        for slot in self.e_wall.iter_mut() {
            *slot = it.next().expect("ten arrays read");
        }
        self.refresh()
    }
}

/// The regression reference (tests/data/tribocharge_field_*.csv, native and
/// fmpy; tolerance 1e-9 of each variable's largest magnitude) on the default
/// grid (a column, one phase): a bed in the
/// lower half, solids rising in the middle columns and falling at the walls,
/// Theta growing toward the middle; 5 steps of 1 s. (fmpy stacks the inputs
/// of one type into one table, so the scenario sets only the cell arrays;
/// the wall-field inputs keep their start 0.)
pub fn reference_scenario() -> Scenario {
    let (nx, nz) = (DEFAULT_NX as usize, DEFAULT_NZ as usize);
    let mut alpha = vec![0.0; nx * nz];
    let mut theta = vec![0.0; nx * nz];
    let mut w = vec![0.0; nx * nz];
    for k in 0..nz {
        for i in 0..nx {
            let (x, z) = ((i as f64 + 0.5) / nx as f64, (k as f64 + 0.5) / nz as f64);
            alpha[i + nx * k] = if z < 0.5 { 0.45 } else { 0.01 };
            theta[i + nx * k] = 1e-3 + 9e-3 * (std::f64::consts::PI * x).sin();
            w[i + nx * k] = if k > 0 && z < 0.5 {
                0.02 * (std::f64::consts::PI * 2.0 * x).cos()
            } else {
                0.0
            };
        }
    }
    Scenario {
        step: 1.0,
        steps: 5,
        tolerance: 1e-9,
        parameters: vec![("breakdown_field".into(), 2e5)],
        inputs: vec![
            ("alpha_s".into(), alpha),
            ("theta".into(), theta),
            ("w_face".into(), w),
        ],
    }
}
