//! The tribocharge field model: the charge per mass chi of each solid phase
//! on the grid (physics.md 3.5), charged at the walls by the flux of 3.3 or
//! 3.6 (eqs. 5.14 / 5.15), with the wall's own charge sigma_wall and the
//! air-breakdown check, one [`ChargeTransport`] per phase.
//!
//! Per step of dt, with the CFD's a_s, solid face velocities and Theta and
//! the wall-normal field E.n of the last Poisson solve:
//!
//! ```text
//!   chi_s'             = transport step of 3.5 with M = a_s rho_s (old a_s from the last step)
//!   J_f                = sum_s J_s,f          charge flux into the solids at wall face f [C/(m^2 s)]
//!   sigma_f'           = sigma_f - dt J_f     the wall gives what the particles gain (conservation)
//!   chi_eq,s,f         = chi_eq(q*_eq with sigma_wall = sigma_f) / m_p      (physics.md 3.2-3.3)
//! ```
//!
//! The sigma_wall term of chi_eq is (pi d_p^2/m_p) sigma_f / 2 = 3 sigma_f / (rho_p d_p) in
//! the condenser form (half of it in Kolehmainen's); it enters only with
//! `wall_charge_feedback` (the source has no wall charge), sigma_f is always
//! accumulated so that the charge balance closes. With the feedback, chi_eq
//! is taken at the end of the step (see [`WallFaceInputs::feedback`]): exact
//! for one phase; with several, each phase sees the wall charge its own flux
//! adds in the step and the others' of the step before (the balance closes
//! either way, since sigma_f follows the fluxes actually taken).
//!
//! Charges (C, per metre of depth on a planar grid):
//! - bulk: sum M chi V over the cells without a wall face;
//! - wall layer: the same over the cells next to a wall (the particles within
//!   one cell of the wall, where the wall layer of 3.6 lives);
//! - wall surface: sum sigma_f A_f.
//!
//! Their sum changes only by the outlet outflow and the continuity
//! correction of [`AdvectionForm::ContinuityCorrected`] (zero to round-off
//! when the supplied a_s and velocities satisfy the solid continuity equation,
//! and always in [`AdvectionForm::Conservative`]); [`ChargeField::balance_error`]
//! is what is left.
//!
//! Air breakdown: a wall face where |E.n| >= E_b (default 3 MV/m) is
//! reported (count, first time, where); with `cap_at_breakdown` it takes no
//! further charge (k = 0) while the field stays there.
//!
//! Trapping-law diagnostics (physics.md 3.6), per phase: at each wall face the
//! ratio of the electric force on a wall-cell particle toward the wall,
//! q* E.n (q* = chi m_p), to the stopping force F = (9/4) e_w^2 Theta m_p a_p / d_p;
//! the wall area where it is >= 1; and C_trap implied by the bulk and
//! wall-layer means, q_drop q*_wall / (C_trap = 1 product of [`TrappingBed`]).

use crate::collision::CondenserModel;
use crate::contact::HertzBracket;
use crate::dispersion::{
    montilla_dispersion, DispersionInputs, KineticNumerator, MontillaConstants,
};
use crate::enhanced_flux::WallFluxLaw;
use crate::error::{Result, TribochargingError};
use crate::material::Particle;
use crate::transport::{
    wall_faces, AdvectionForm, ChargeTransport, ChargeTransportConfig, TransportInputs,
    WallChargeBoundary, WallFace, WallFaceInputs, WallFluxForm,
};
use crate::trapping::{TrappingBed, WallFieldEstimate};
use crate::validate::{finite, in_range, non_negative, positive};
use crate::wall_flux::{
    equilibrium_particle_charge, ChargingVelocityCoefficient, EquilibriumChargeForm,
};
use solver::{Field, Grid, Location};

/// How the dispersion coefficient D of physics.md 3.5 is obtained.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DispersionModel {
    /// A constant D [m^2/s] in every cell holding solids.
    Constant(f64),
    /// The Montilla coefficients of physics.md 3.4 from each cell's a_s and
    /// Theta, with particle-particle restitution `restitution`, maximum
    /// packing `alpha_max` (a_s is capped just below it for g0) and the
    /// Stokes drag time 1/tau_F = 18 mu_g / (rho_p d_p^2) of gas viscosity
    /// `gas_viscosity` [Pa s].
    Montilla {
        restitution: f64,
        alpha_max: f64,
        gas_viscosity: f64,
    },
}

/// One solid phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldPhase {
    /// Particle density rho_p [kg/m^3].
    pub density: f64,
    /// Particle diameter d_p [m].
    pub diameter: f64,
    /// Wall-layer charge per mass chi_wall of eqs. 5.14 / 5.15 [C/kg] (unused by Plain).
    pub chi_limit: f64,
    /// Initial charge per mass [C/kg], uniform.
    pub chi_start: f64,
}

impl FieldPhase {
    /// Particle mass m_p = rho_p pi d_p^3 / 6 [kg].
    pub fn mass(&self) -> f64 {
        self.density * std::f64::consts::PI * self.diameter.powi(3) / 6.0
    }
}

/// Configuration of the field model.
#[derive(Debug, Clone, PartialEq)]
pub struct ChargeFieldConfig {
    /// The solid phases.
    pub phases: Vec<FieldPhase>,
    /// Wall flux law (3.3, 5.14, 5.15).
    pub law: WallFluxLaw,
    /// C_bc of the charging velocity (corrected or source, physics.md 3.3).
    pub coefficient: ChargingVelocityCoefficient,
    /// A_max bracket constant (16 or Kolehmainen's 32, physics.md 3.1).
    pub bracket: HertzBracket,
    /// Effective particle-wall modulus Y* [Pa].
    pub effective_modulus: f64,
    /// dPhi_wp and delta_c of the condenser model (its sigma_wall is ignored:
    /// the model's own sigma_f enters, see the module docs).
    pub condenser: CondenserModel,
    /// Condenser or Kolehmainen q*_eq.
    pub equilibrium_form: EquilibriumChargeForm,
    /// Robin face value or direct flux.
    pub wall_flux_form: WallFluxForm,
    /// Continuity-corrected or conservative advection.
    pub advection_form: AdvectionForm,
    /// The dispersion coefficient.
    pub dispersion: DispersionModel,
    /// Whether sigma_wall enters chi_eq (physics.md 3.2-3.3).
    pub wall_charge_feedback: bool,
    /// Breakdown field E_b [V/m] (air: 3e6).
    pub breakdown_field: f64,
    /// Whether a face at breakdown takes no further charge.
    pub cap_at_breakdown: bool,
    /// Particle-wall restitution e_w of the trapping law [-].
    pub wall_restitution: f64,
    /// Column diameter D of the trapping law [m].
    pub column_diameter: f64,
    /// eps_m(a_p) = slope a_p + intercept for the trapping law's C_trap (physics.md 2).
    pub permittivity_slope: f64,
    pub permittivity_intercept: f64,
}

impl ChargeFieldConfig {
    /// Checks every field; errors name the parameter.
    pub fn validate(&self) -> Result<()> {
        if self.phases.is_empty() {
            return Err(TribochargingError::OutOfValidity(
                "the field model needs at least one solid phase".into(),
            ));
        }
        for p in &self.phases {
            positive("density", p.density)?;
            positive("diameter", p.diameter)?;
            finite("chi_limit", p.chi_limit)?;
            finite("chi_start", p.chi_start)?;
        }
        positive("effective_modulus", self.effective_modulus)?;
        self.condenser.validate()?;
        match self.dispersion {
            DispersionModel::Constant(d) => {
                non_negative("dispersion", d)?;
            }
            DispersionModel::Montilla {
                restitution,
                alpha_max,
                gas_viscosity,
            } => {
                in_range("restitution", restitution, 0.0, 1.0, "must lie in [0, 1]")?;
                in_range(
                    "alpha_max",
                    alpha_max,
                    f64::MIN_POSITIVE,
                    1.0,
                    "must lie in (0, 1]",
                )?;
                positive("gas_viscosity", gas_viscosity)?;
            }
        }
        positive("breakdown_field", self.breakdown_field)?;
        positive("wall_restitution", self.wall_restitution)?;
        positive("column_diameter", self.column_diameter)?;
        finite("permittivity_slope", self.permittivity_slope)?;
        positive("permittivity_intercept", self.permittivity_intercept)?;
        for (s, _) in self.phases.iter().enumerate() {
            self.boundary(s)?.validate()?;
        }
        Ok(())
    }

    /// chi_eq [C/kg] of phase `s` next to a wall of surface charge `sigma` [C/m^2].
    pub fn chi_eq(&self, s: usize, sigma: f64) -> Result<f64> {
        let p = &self.phases[s];
        let model = CondenserModel {
            wall_surface_charge: sigma,
            ..self.condenser
        };
        Ok(equilibrium_particle_charge(self.equilibrium_form, p.diameter, &model)? / p.mass())
    }

    fn boundary(&self, s: usize) -> Result<WallChargeBoundary> {
        let p = &self.phases[s];
        Ok(WallChargeBoundary {
            law: self.law,
            coefficient: self.coefficient,
            bracket: self.bracket,
            particle_density: p.density,
            effective_modulus: self.effective_modulus,
            chi_eq: self.chi_eq(s, 0.0)?,
            chi_wall: p.chi_limit,
        })
    }
}

/// The CFD fields of one phase at the end of a step, on the model's grid.
#[derive(Debug, Clone)]
pub struct PhaseFields {
    /// Solid volume fraction a_s, Cell [-].
    pub alpha: Field,
    /// Solid velocity normal to x-faces, FaceX [m/s].
    pub velocity_x: Field,
    /// Solid velocity normal to z-faces, FaceZ [m/s].
    pub velocity_z: Field,
    /// Granular temperature Theta, Cell [m^2/s^2].
    pub theta: Field,
}

/// The state of the model (what a co-simulation unit saves).
#[derive(Debug, Clone, PartialEq)]
pub struct ChargeFieldState {
    /// Simulated time [s].
    pub time: f64,
    /// chi per phase, cell order [C/kg].
    pub chi: Vec<Vec<f64>>,
    /// a_s of the last step per phase (the next step's old a_s) [-].
    pub alpha_old: Vec<Vec<f64>>,
    /// sigma_wall per wall face [C/m^2].
    pub sigma: Vec<f64>,
    /// The last step's wall flux per face [C/(m^2 s)].
    pub wall_flux: Vec<f64>,
    /// Charge of the initial state [C], charge carried out through outlets
    /// and charge created by the continuity correction, since the start [C].
    pub initial_charge: f64,
    pub outlet_charge_out: f64,
    pub continuity_source: f64,
    /// First time a wall face reached breakdown [s] (negative: never).
    pub breakdown_time: f64,
    /// Wall faces at or above breakdown in the last step.
    pub breakdown_faces: u64,
    /// Largest |E.n| over the wall faces in the last step [V/m].
    pub e_wall_max: f64,
    /// Canonical position of the first face that reached breakdown (u64::MAX: none).
    pub breakdown_face: u64,
}

/// The charge totals [C].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ChargeTotals {
    pub bulk: f64,
    pub wall_layer: f64,
    pub wall_surface: f64,
}

impl ChargeTotals {
    /// bulk + wall layer + wall surface.
    pub fn total(&self) -> f64 {
        self.bulk + self.wall_layer + self.wall_surface
    }
}

/// Trapping-law diagnostics of one phase (physics.md 3.6).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrappingDiagnostics {
    /// Largest q* E.n / F over the wall faces [-].
    pub max_ratio: f64,
    /// Wall area fraction where q* E.n >= F [-].
    pub trapped_fraction: f64,
    /// q_drop q*_wall / product of the law at C_trap = 1 (0 if undefined) [-].
    pub implied_c_trap: f64,
    /// Mass-weighted mean chi of the bulk and of the wall layer [C/kg].
    pub chi_bulk: f64,
    pub chi_wall_layer: f64,
}

/// The field model.
#[derive(Debug, Clone)]
pub struct ChargeField {
    grid: Grid,
    config: ChargeFieldConfig,
    transports: Vec<ChargeTransport>,
    faces: Vec<WallFace>,
    /// Cells with a wall face.
    wall_cell: Vec<bool>,
    state: ChargeFieldState,
}

/// Floor on M in the transport (its default).
fn floor_of(t: &ChargeTransport) -> f64 {
    t.config().min_mass_concentration
}

impl ChargeField {
    /// A model on `grid`, its state at `time` [s] with the initial a_s `alpha`
    /// per phase (cell order) and chi_start.
    pub fn new(
        grid: Grid,
        config: ChargeFieldConfig,
        alpha: &[Vec<f64>],
        time: f64,
    ) -> Result<Self> {
        config.validate()?;
        let n = grid.n_cells();
        let phases = config.phases.len();
        check_phase_arrays("alpha_s", alpha, phases, n)?;
        let mut transports = Vec::with_capacity(phases);
        for s in 0..phases {
            let mut c = ChargeTransportConfig::new(config.boundary(s)?);
            c.wall_flux_form = config.wall_flux_form;
            c.advection_form = config.advection_form;
            transports.push(ChargeTransport::new(grid.clone(), c)?);
        }
        let faces = wall_faces(&grid);
        let mut wall_cell = vec![false; n];
        for f in &faces {
            wall_cell[grid.idx(f.cell.0, f.cell.1)] = true;
        }
        let state = ChargeFieldState {
            time,
            chi: config.phases.iter().map(|p| vec![p.chi_start; n]).collect(),
            alpha_old: alpha.to_vec(),
            sigma: vec![0.0; faces.len()],
            wall_flux: vec![0.0; faces.len()],
            initial_charge: 0.0,
            outlet_charge_out: 0.0,
            continuity_source: 0.0,
            breakdown_time: -1.0,
            breakdown_faces: 0,
            e_wall_max: 0.0,
            breakdown_face: u64::MAX,
        };
        let mut model = Self {
            grid,
            config,
            transports,
            faces,
            wall_cell,
            state,
        };
        model.state.initial_charge = model.totals().total();
        Ok(model)
    }

    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }
    /// The configuration.
    pub fn config(&self) -> &ChargeFieldConfig {
        &self.config
    }
    /// The wall faces, in the order of every per-face array.
    pub fn wall_faces(&self) -> &[WallFace] {
        &self.faces
    }
    /// The state.
    pub fn state(&self) -> &ChargeFieldState {
        &self.state
    }

    /// Replaces the state (restore); sizes must match.
    pub fn set_state(&mut self, state: ChargeFieldState) -> Result<()> {
        let (n, phases) = (self.grid.n_cells(), self.config.phases.len());
        check_phase_arrays("chi", &state.chi, phases, n)?;
        check_phase_arrays("alpha_old", &state.alpha_old, phases, n)?;
        if state.sigma.len() != self.faces.len() || state.wall_flux.len() != self.faces.len() {
            return Err(TribochargingError::OutOfValidity(format!(
                "state has {} / {} wall-face values, the grid has {} wall faces",
                state.sigma.len(),
                state.wall_flux.len(),
                self.faces.len()
            )));
        }
        self.state = state;
        Ok(())
    }

    /// M = a_s rho_s of phase `s` at cell `c`, floored as in the transport [kg/m^3].
    fn mass_concentration(&self, s: usize, c: usize) -> f64 {
        (self.state.alpha_old[s][c] * self.config.phases[s].density)
            .max(floor_of(&self.transports[s]))
    }

    /// The charge totals of the current state [C].
    pub fn totals(&self) -> ChargeTotals {
        let g = &self.grid;
        let mut t = ChargeTotals::default();
        for s in 0..self.config.phases.len() {
            for k in 0..g.nz() {
                for i in 0..g.nx() {
                    let c = g.idx(i, k);
                    let q =
                        self.mass_concentration(s, c) * self.state.chi[s][c] * g.cell_volume(i, k);
                    if self.wall_cell[c] {
                        t.wall_layer += q;
                    } else {
                        t.bulk += q;
                    }
                }
            }
        }
        t.wall_surface = self
            .faces
            .iter()
            .zip(&self.state.sigma)
            .map(|(f, s)| f.area * s)
            .sum();
        t
    }

    /// Total charge now minus the initial one, plus the outlet outflow, minus
    /// the continuity source, since the start [C]: zero to round-off.
    pub fn balance_error(&self) -> f64 {
        self.totals().total() - self.state.initial_charge + self.state.outlet_charge_out
            - self.state.continuity_source
    }

    /// The dispersion coefficient field of phase `s` for a_s `alpha` and `theta`.
    fn dispersion(&self, s: usize, alpha: &Field, theta: &Field) -> Result<Field> {
        let g = &self.grid;
        let p = &self.config.phases[s];
        let mut d = Field::zeros(g, Location::Cell);
        for k in 0..g.nz() {
            for i in 0..g.nx() {
                let a = alpha.at(i, k);
                if a <= 0.0 {
                    continue;
                }
                *d.at_mut(i, k) = match self.config.dispersion {
                    DispersionModel::Constant(v) => v,
                    DispersionModel::Montilla {
                        restitution,
                        alpha_max,
                        gas_viscosity,
                    } => {
                        let inputs = DispersionInputs {
                            particle: Particle {
                                diameter: p.diameter,
                                density: p.density,
                                // Only d_p and rho_p enter the coefficients (Y is the contact's).
                                youngs_modulus: self.config.effective_modulus,
                                poisson_ratio: 0.0,
                            },
                            effective_modulus: self.config.effective_modulus,
                            bracket: self.config.bracket,
                            alpha_p: a.min(alpha_max * (1.0 - 1e-9)),
                            alpha_max,
                            granular_temperature: theta.at(i, k),
                            restitution,
                            inverse_drag_relaxation_time: 18.0 * gas_viscosity
                                / (p.density * p.diameter * p.diameter),
                        };
                        montilla_dispersion(
                            &inputs,
                            &MontillaConstants::default(),
                            KineticNumerator::Drop,
                        )?
                        .total()
                    }
                };
            }
        }
        Ok(d)
    }

    /// Advances the state by `dt` [s] to the CFD fields `fields` (one per
    /// phase, at the end of the step) with the outward wall-normal field
    /// `e_wall` [V/m] per wall face (the last Poisson solve's).
    pub fn step(&mut self, fields: &[PhaseFields], e_wall: &[f64], dt: f64) -> Result<()> {
        let dt = positive("dt", dt)?;
        let phases = self.config.phases.len();
        if fields.len() != phases {
            return Err(TribochargingError::OutOfValidity(format!(
                "{} phase fields for {phases} phases",
                fields.len()
            )));
        }
        if e_wall.len() != self.faces.len() {
            return Err(TribochargingError::OutOfValidity(format!(
                "{} wall-normal fields for {} wall faces",
                e_wall.len(),
                self.faces.len()
            )));
        }
        for &e in e_wall {
            finite("e_wall", e)?;
        }
        // Breakdown: from the field at the start of the step.
        let e_b = self.config.breakdown_field;
        let at_breakdown: Vec<bool> = e_wall.iter().map(|e| e.abs() >= e_b).collect();
        let mut next = self.state.clone();
        next.breakdown_faces = at_breakdown.iter().filter(|b| **b).count() as u64;
        next.e_wall_max = e_wall.iter().fold(0.0, |m: f64, e| m.max(e.abs()));
        if next.breakdown_time < 0.0 {
            if let Some(f) = at_breakdown.iter().position(|b| *b) {
                next.breakdown_time = self.state.time;
                next.breakdown_face = f as u64;
            }
        }
        let active: Vec<bool> = at_breakdown
            .iter()
            .map(|b| !(self.config.cap_at_breakdown && *b))
            .collect();
        let g = self.grid.clone();
        let mut flux = vec![0.0; self.faces.len()];
        for (s, f) in fields.iter().enumerate() {
            let rho = self.config.phases[s].density;
            let alpha_old = Field::from_vec(&g, Location::Cell, self.state.alpha_old[s].clone())?;
            let m_old = scaled(&alpha_old, rho);
            let m_new = scaled(&f.alpha, rho);
            let dispersion = self.dispersion(s, &f.alpha, &f.theta)?;
            let chi_eq: Vec<f64> = if self.config.wall_charge_feedback {
                self.state
                    .sigma
                    .iter()
                    .map(|&sigma| self.config.chi_eq(s, sigma))
                    .collect::<Result<_>>()?
            } else {
                vec![self.config.chi_eq(s, 0.0)?; self.faces.len()]
            };
            let inputs = TransportInputs {
                mass_concentration_old: &m_old,
                mass_concentration_new: &m_new,
                velocity_x: &f.velocity_x,
                velocity_z: &f.velocity_z,
                dispersion: &dispersion,
                granular_temperature: &f.theta,
            };
            let mut chi = Field::from_vec(&g, Location::Cell, self.state.chi[s].clone())?;
            // dchi_eq/dsigma is a constant of the phase (chi_eq is linear in sigma).
            let slope = self.config.chi_eq(s, 1.0)? - self.config.chi_eq(s, 0.0)?;
            let feedback = vec![
                if self.config.wall_charge_feedback {
                    dt * slope
                } else {
                    0.0
                };
                self.faces.len()
            ];
            let walls = WallFaceInputs {
                chi_eq: &chi_eq,
                active: &active,
                feedback: &feedback,
            };
            let (report, j) =
                self.transports[s].step_with_walls(&mut chi, &inputs, dt, Some(&walls))?;
            for (total, j) in flux.iter_mut().zip(&j) {
                *total += j;
            }
            next.outlet_charge_out += report.outlet_charge_out;
            next.continuity_source += report.continuity_source;
            next.chi[s] = chi.into_vec();
            next.alpha_old[s] = f.alpha.as_slice().to_vec();
        }
        // The wall gives what the particles gain.
        for (sigma, j) in next.sigma.iter_mut().zip(&flux) {
            *sigma -= dt * j;
        }
        next.wall_flux = flux;
        next.time = self.state.time + dt;
        self.state = next;
        Ok(())
    }

    /// Trapping-law diagnostics of phase `s` for the wall-normal field
    /// `e_wall` [V/m] per face and Theta `theta` (the last step's inputs).
    pub fn trapping(&self, s: usize, e_wall: &[f64], theta: &Field) -> Result<TrappingDiagnostics> {
        let g = &self.grid;
        let p = self.config.phases[s];
        let m_p = p.mass();
        let e_w = self.config.wall_restitution;
        let mut d = TrappingDiagnostics::default();
        let (mut area, mut trapped_area) = (0.0, 0.0);
        let (mut theta_wall, mut mass_wall) = (0.0, 0.0);
        for (f, face) in self.faces.iter().enumerate() {
            let (i, k) = face.cell;
            let c = g.idx(i, k);
            let a = self.state.alpha_old[s][c];
            let th = theta.at(i, k);
            let stop = 2.25 * e_w * e_w * th * m_p * a / p.diameter;
            let push = self.state.chi[s][c] * m_p * e_wall.get(f).copied().unwrap_or(0.0);
            let ratio = if stop > 0.0 { push / stop } else { 0.0 };
            d.max_ratio = d.max_ratio.max(ratio);
            area += face.area;
            if stop > 0.0 && ratio >= 1.0 {
                trapped_area += face.area;
            }
            theta_wall += a * th * face.area;
            mass_wall += a * face.area;
        }
        d.trapped_fraction = if area > 0.0 { trapped_area / area } else { 0.0 };
        let (mut mb, mut qb, mut mw, mut qw, mut ab, mut vb) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for k in 0..g.nz() {
            for i in 0..g.nx() {
                let c = g.idx(i, k);
                let v = g.cell_volume(i, k);
                let m = self.mass_concentration(s, c) * v;
                let q = m * self.state.chi[s][c];
                if self.wall_cell[c] {
                    mw += m;
                    qw += q;
                } else {
                    mb += m;
                    qb += q;
                    ab += self.state.alpha_old[s][c] * v;
                    vb += v;
                }
            }
        }
        d.chi_bulk = if mb > 0.0 { qb / mb } else { 0.0 };
        d.chi_wall_layer = if mw > 0.0 { qw / mw } else { 0.0 };
        let alpha_bulk = if vb > 0.0 { ab / vb } else { 0.0 };
        let theta_mean = if mass_wall > 0.0 {
            theta_wall / mass_wall
        } else {
            0.0
        };
        if alpha_bulk > 0.0 && alpha_bulk < 1.0 && theta_mean > 0.0 {
            let bed = TrappingBed {
                column_diameter: self.config.column_diameter,
                alpha_p: alpha_bulk,
                particle: Particle {
                    diameter: p.diameter,
                    density: p.density,
                    youngs_modulus: self.config.effective_modulus,
                    poisson_ratio: 0.0,
                },
                wall_restitution: e_w,
                granular_temperature: theta_mean,
                mixture_permittivity: self.config.permittivity_slope * alpha_bulk
                    + self.config.permittivity_intercept,
                c_trap: 1.0,
                field_estimate: WallFieldEstimate::Slab,
                equilibrium_particle_charge: self.config.chi_eq(s, 0.0)? * m_p,
            };
            let product = bed.trapping_product()?;
            if product > 0.0 {
                d.implied_c_trap = p.density * d.chi_bulk * d.chi_wall_layer * m_p / product;
            }
        }
        Ok(d)
    }
}

/// `rho` times a field.
fn scaled(f: &Field, rho: f64) -> Field {
    let mut out = f.clone();
    out.as_mut_slice().iter_mut().for_each(|v| *v *= rho);
    out
}

fn check_phase_arrays(name: &str, values: &[Vec<f64>], phases: usize, cells: usize) -> Result<()> {
    if values.len() != phases || values.iter().any(|v| v.len() != cells) {
        return Err(TribochargingError::OutOfValidity(format!(
            "{name}: expected {phases} phases of {cells} cells"
        )));
    }
    Ok(())
}
