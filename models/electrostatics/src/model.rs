//! The electrostatics unit as one object: grid + settings + solver state in,
//! potential, field, forces, wall field and diagnostics out.

use crate::charge::volume_charge_density;
use crate::config::ElectrostaticsConfig;
use crate::diagnostics::{field_energy_walls, gauss_law, Diagnostics};
use crate::error::ElectrostaticsError;
use crate::field::ElectricField;
use crate::force::{lorentz_force, lorentz_force_on_faces, PhaseFaceForce, PhaseForce};
use crate::poisson::{assemble_poisson_walls, poisson_rhs, potential_bc, solve_potential};
use crate::wall_bc::WallCharge;
use crate::wall_field::WallField;
use serde::{Deserialize, Serialize};
use solver::linear::LinearSolver;
use solver::operators::DiffusionOperator;
use solver::Grid;

/// Everything one solve produces. Arrays are row-major over cells (`i` fastest).
#[derive(Debug, Clone, PartialEq)]
pub struct ElectrostaticsSolution {
    /// Potential phi per cell [V].
    pub phi: Vec<f64>,
    /// Mixture relative permittivity eps_m per cell [-].
    pub eps_m: Vec<f64>,
    /// Volume charge density q_v = sum_s q_s alpha_s per cell [C/m^3].
    pub charge_density: Vec<f64>,
    /// E = -grad phi on faces and at cells [V/m].
    pub field: ElectricField,
    /// Lorentz force F_es,s = q_s alpha_s E per phase, at cells [N/m^3].
    pub forces: Vec<PhaseForce>,
    /// The same force's normal components on faces, per phase [N/m^3].
    pub face_forces: Vec<PhaseFaceForce>,
    /// Outward wall-normal field E.n on every wall face [V/m].
    pub wall: WallField,
    /// Gauss residual, field energy, solver statistics, skip flag.
    pub diagnostics: Diagnostics,
}

/// The unit's restartable state: plain arrays, serializable as is (for FMI
/// get/set state and checkpoints). The linear solver's internal data is not
/// part of it; it is rebuilt on demand.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ElectrostaticsState {
    /// Potential of the last solve per cell [V] (the warm start of the next).
    pub phi: Vec<f64>,
    /// eps_m of the last solve per cell [-] (empty before the first solve).
    pub last_eps_m: Vec<f64>,
    /// q_v of the last solve per cell [C/m^3] (empty before the first solve).
    pub last_charge_density: Vec<f64>,
    /// The wall surface charge of the last solve with insulating walls, all
    /// sides flattened (west, east, south, north) [C/m^2] (empty otherwise).
    #[serde(default)]
    pub last_wall_charge: Vec<f64>,
}

/// The electrostatics unit (physics.md sec. 2): given per-phase volume
/// fractions alpha_s [-] and charge densities q_s [C/m^3 of particle volume],
/// solves `div(eps0 eps_m grad phi) = -q_v` with phi = 0 on walls (or, with
/// an insulating [`crate::WallModel`], the Robin condition of a charged
/// dielectric wall, the charge set by [`Self::set_wall_charge`]) and zero
/// normal gradient on inlet, outlet, symmetry and axis sides, and returns phi,
/// E, the force on each phase, the wall-normal field and diagnostics.
///
/// The model keeps the linear solver between solves (so a multigrid hierarchy
/// or factorisation can be reused) and warm-starts from the previous phi.
pub struct ElectrostaticsModel {
    grid: Grid,
    config: ElectrostaticsConfig,
    linear: Box<dyn LinearSolver>,
    state: ElectrostaticsState,
    /// The wall's own surface charge (insulating walls only).
    wall_charge: WallCharge,
    solution: Option<ElectrostaticsSolution>,
}

impl std::fmt::Debug for ElectrostaticsModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ElectrostaticsModel")
            .field("grid", &self.grid)
            .field("config", &self.config)
            .field("linear", &self.linear.name())
            .finish_non_exhaustive()
    }
}

/// Largest relative change `||new - old||_inf / ||old||_inf` (0 when both are 0,
/// infinite when only `old` is 0 or the lengths differ).
fn relative_change(new: &[f64], old: &[f64]) -> f64 {
    if new.len() != old.len() {
        return f64::INFINITY;
    }
    let scale = old.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let diff = new
        .iter()
        .zip(old)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    if diff == 0.0 {
        0.0
    } else if scale == 0.0 {
        f64::INFINITY
    } else {
        diff / scale
    }
}

impl ElectrostaticsModel {
    /// A model on `grid` (which must have at least one wall) with `config`.
    pub fn new(grid: Grid, config: ElectrostaticsConfig) -> Result<Self, ElectrostaticsError> {
        config.validate()?;
        potential_bc(&grid)?;
        let linear = config.backend.build();
        let n = grid.n_cells();
        Ok(Self {
            grid,
            config,
            linear,
            state: ElectrostaticsState {
                phi: vec![0.0; n],
                ..Default::default()
            },
            wall_charge: WallCharge::default(),
            solution: None,
        })
    }

    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }
    /// The settings.
    pub fn config(&self) -> &ElectrostaticsConfig {
        &self.config
    }
    /// The result of the last solve, if any.
    pub fn solution(&self) -> Option<&ElectrostaticsSolution> {
        self.solution.as_ref()
    }
    /// Sets the wall's own surface charge sigma [C/m^2] per wall face for the
    /// next solves (acts with an insulating wall only; see [`WallCharge`] for
    /// the face order). Checked (lengths, finite); on error nothing changes.
    pub fn set_wall_charge(&mut self, charge: WallCharge) -> Result<(), ElectrostaticsError> {
        charge.check(&self.grid)?;
        self.wall_charge = charge;
        Ok(())
    }
    /// The wall surface charge set by [`Self::set_wall_charge`].
    pub fn wall_charge(&self) -> &WallCharge {
        &self.wall_charge
    }
    /// The restartable state (potential and last inputs).
    pub fn state(&self) -> &ElectrostaticsState {
        &self.state
    }
    /// Restores a state saved with [`Self::state`]. The next solve warm-starts
    /// from its phi and compares its inputs with the saved ones for skipping;
    /// the last solution is dropped (the next solve recomputes it).
    pub fn set_state(&mut self, state: ElectrostaticsState) -> Result<(), ElectrostaticsError> {
        let n = self.grid.n_cells();
        if state.phi.len() != n
            || !(state.last_eps_m.is_empty() || state.last_eps_m.len() == n)
            || state.last_eps_m.len() != state.last_charge_density.len()
            || !(state.last_wall_charge.is_empty()
                || state.last_wall_charge.len() == 2 * (self.grid.nx() + self.grid.nz()))
        {
            return Err(ElectrostaticsError::InvalidInput(format!(
                "state arrays do not fit a grid of {n} cells (phi {}, eps_m {}, q_v {})",
                state.phi.len(),
                state.last_eps_m.len(),
                state.last_charge_density.len()
            )));
        }
        if state
            .phi
            .iter()
            .chain(&state.last_eps_m)
            .chain(&state.last_charge_density)
            .chain(&state.last_wall_charge)
            .any(|v| !v.is_finite())
        {
            return Err(ElectrostaticsError::InvalidInput(
                "state contains NaN or infinity".into(),
            ));
        }
        self.state = state;
        self.solution = None;
        Ok(())
    }

    /// Checks per-phase inputs: as many charge arrays as volume-fraction arrays,
    /// one value per cell, alpha_s finite in [0, 1], sum_s alpha_s <= 1
    /// (within 1e-9), q_s finite. Returns the total particle fraction a_p per cell.
    fn check_inputs<A: AsRef<[f64]>, Q: AsRef<[f64]>>(
        &self,
        alpha_s: &[A],
        q_s: &[Q],
    ) -> Result<Vec<f64>, ElectrostaticsError> {
        let n = self.grid.n_cells();
        if alpha_s.len() != q_s.len() {
            return Err(ElectrostaticsError::InvalidInput(format!(
                "{} volume-fraction arrays but {} charge arrays (one of each per solid phase)",
                alpha_s.len(),
                q_s.len()
            )));
        }
        let mut alpha_p = vec![0.0; n];
        for (s, (a, q)) in alpha_s.iter().zip(q_s).enumerate() {
            let (a, q) = (a.as_ref(), q.as_ref());
            for (what, v) in [("alpha", a), ("charge density", q)] {
                if v.len() != n {
                    return Err(ElectrostaticsError::InvalidInput(format!(
                        "phase {s}: {what} has {} values for {n} cells",
                        v.len()
                    )));
                }
            }
            if let Some(p) = a
                .iter()
                .position(|v| !(v.is_finite() && (0.0..=1.0).contains(v)))
            {
                return Err(ElectrostaticsError::InvalidInput(format!(
                    "phase {s}: volume fraction in cell ({}, {}) must be in [0, 1], got {}",
                    p % self.grid.nx(),
                    p / self.grid.nx(),
                    a[p]
                )));
            }
            if let Some(p) = q.iter().position(|v| !v.is_finite()) {
                return Err(ElectrostaticsError::InvalidInput(format!(
                    "phase {s}: charge density in cell ({}, {}) is not finite: {}",
                    p % self.grid.nx(),
                    p / self.grid.nx(),
                    q[p]
                )));
            }
            for (t, v) in alpha_p.iter_mut().zip(a) {
                *t += v;
            }
        }
        if let Some(p) = alpha_p.iter().position(|t| *t > 1.0 + 1e-9) {
            return Err(ElectrostaticsError::InvalidInput(format!(
                "sum of solid volume fractions in cell ({}, {}) is {} > 1",
                p % self.grid.nx(),
                p / self.grid.nx(),
                alpha_p[p]
            )));
        }
        // Round-off above 1 is clipped.
        alpha_p.iter_mut().for_each(|t| *t = t.min(1.0));
        Ok(alpha_p)
    }

    /// Solves for the potential with per-phase volume fractions `alpha_s` [-]
    /// and charge densities `q_s = rho_s chi_s` [C/m^3 of particle volume]: one
    /// array per solid phase, one value per cell (row-major). Phases may be
    /// zero in number (pure gas: phi = 0).
    ///
    /// If eps_m and q_v changed by at most `skip_tolerance` since the last
    /// solve, the previous phi is reused (`diagnostics.skipped`); the forces are
    /// still recomputed from the new alpha_s and q_s.
    pub fn solve<A: AsRef<[f64]>, Q: AsRef<[f64]>>(
        &mut self,
        alpha_s: &[A],
        q_s: &[Q],
    ) -> Result<&ElectrostaticsSolution, ElectrostaticsError> {
        let alpha_p = self.check_inputs(alpha_s, q_s)?;
        let eps_m = self
            .config
            .permittivity
            .mixture_permittivity_field(&alpha_p)?;
        let q_v = volume_charge_density(self.grid.n_cells(), alpha_s, q_s);
        // The wall charge acts only on an insulating wall (empty: grounded).
        let sigma = if self.config.wall.is_insulating() {
            let mut s = self.wall_charge.clone();
            for (side, n) in [
                (&mut s.west, self.grid.nz()),
                (&mut s.east, self.grid.nz()),
                (&mut s.south, self.grid.nx()),
                (&mut s.north, self.grid.nx()),
            ] {
                if side.is_empty() {
                    *side = vec![0.0; n];
                }
            }
            s
        } else {
            WallCharge::default()
        };
        let sigma_flat = sigma.flat();
        let mut change = relative_change(&eps_m, &self.state.last_eps_m)
            .max(relative_change(&q_v, &self.state.last_charge_density));
        if !self.state.last_eps_m.is_empty() {
            change = change.max(relative_change(&sigma_flat, &self.state.last_wall_charge));
        }
        let skip = self.config.skip_tolerance > 0.0
            && !self.state.last_eps_m.is_empty()
            && change <= self.config.skip_tolerance;

        // Skipping keeps the operator of the last solve, so the field and the
        // diagnostics stay those of the potential actually solved for.
        let (op_eps, op_q, op_sigma) = if skip {
            let mut last = WallCharge::default();
            if !self.state.last_wall_charge.is_empty() {
                let (nx, nz) = (self.grid.nx(), self.grid.nz());
                let v = &self.state.last_wall_charge;
                last = WallCharge {
                    west: v[..nz].to_vec(),
                    east: v[nz..2 * nz].to_vec(),
                    south: v[2 * nz..2 * nz + nx].to_vec(),
                    north: v[2 * nz + nx..].to_vec(),
                };
            }
            (
                self.state.last_eps_m.clone(),
                self.state.last_charge_density.clone(),
                last,
            )
        } else {
            (eps_m, q_v, sigma)
        };
        let (op, walls) =
            assemble_poisson_walls(&self.grid, &op_eps, &self.config.wall, &op_sigma)?;
        let (phi, method, iterations, relative_residual) = if skip {
            let prev = self.solution.as_ref().map(|s| &s.diagnostics);
            (
                self.state.phi.clone(),
                prev.map_or_else(|| self.linear.name(), |d| d.method.clone()),
                0,
                prev.map_or(0.0, |d| d.relative_residual),
            )
        } else {
            self.solve_phi(&op, &op_q, op_sigma.flat().iter().all(|s| *s == 0.0))?
        };
        let field = ElectricField::from_potential_walls(&op, &phi, &walls);
        let forces = lorentz_force(alpha_s, q_s, &field);
        let face_forces = lorentz_force_on_faces(&self.grid, alpha_s, q_s, &field);
        let wall = WallField::from_field_walls(&self.grid, &field, &walls);
        let (total_charge, boundary_flux, gauss_residual) = gauss_law(&op, &phi, &op_q);
        let diagnostics = Diagnostics {
            total_charge,
            boundary_flux,
            gauss_residual,
            field_energy: field_energy_walls(&op, &phi, &walls),
            wall_charge: walls.total_charge(),
            method,
            iterations,
            relative_residual,
            skipped: skip,
            input_change: change,
        };
        let solution = ElectrostaticsSolution {
            phi,
            eps_m: op_eps,
            charge_density: op_q,
            field,
            forces,
            face_forces,
            wall,
            diagnostics,
        };
        // A result with any non-finite value is an error, and the state stays
        // that of the last good solve.
        check_finite(&solution, self.grid.nx())?;
        if !skip {
            self.state.last_eps_m = solution.eps_m.clone();
            self.state.last_charge_density = solution.charge_density.clone();
            self.state.last_wall_charge = sigma_flat;
        }
        self.state.phi = solution.phi.clone();
        self.solution = Some(solution);
        Ok(self.solution.as_ref().expect("just stored"))
    }

    /// One linear solve from the state's phi (the warm start); returns (phi,
    /// method, iterations, relative residual). The state is not touched.
    fn solve_phi(
        &mut self,
        op: &DiffusionOperator,
        q_v: &[f64],
        uncharged_walls: bool,
    ) -> Result<(Vec<f64>, String, usize, f64), ElectrostaticsError> {
        if uncharged_walls && q_v.iter().all(|q| *q == 0.0) {
            // No charge in the bed nor on the walls: phi = 0 exactly (grounded
            // or uncharged insulating walls, no-flux elsewhere).
            return Ok((vec![0.0; q_v.len()], "none".into(), 0, 0.0));
        }
        let b = poisson_rhs(op, q_v)?;
        if !solver::linear::norm2(&b).is_finite() {
            let q_max = q_v.iter().fold(0.0f64, |m, q| m.max(q.abs()));
            return Err(non_finite(
                &format!("2-norm of the Poisson right-hand side (|q_v| up to {q_max:e} C/m3)"),
                f64::INFINITY,
            ));
        }
        let opts = self.config.solve_options();
        let mut phi = self.state.phi.clone();
        let stats = solve_potential(self.linear.as_mut(), op, &b, &mut phi, &opts)?;
        Ok((
            phi,
            stats.method.clone(),
            stats.iterations,
            stats.relative_residual(),
        ))
    }
}

/// Every value of a solution must be finite: huge (but finite) inputs can
/// overflow in the field, the force or the diagnostics. The error names the
/// first quantity at fault and, for a cell array, the cell (i, k).
fn check_finite(s: &ElectrostaticsSolution, nx: usize) -> Result<(), ElectrostaticsError> {
    let cell = |p: usize| format!(" in cell ({}, {})", p % nx.max(1), p / nx.max(1));
    let mut arrays: Vec<(String, &[f64], bool)> = vec![
        ("potential phi".into(), &s.phi, true),
        ("field E_x".into(), s.field.ex.as_slice(), true),
        ("field E_z".into(), s.field.ez.as_slice(), true),
        ("face field E_x".into(), s.field.ex_faces.as_slice(), false),
        ("face field E_z".into(), s.field.ez_faces.as_slice(), false),
    ];
    for (k, f) in s.forces.iter().enumerate() {
        arrays.push((format!("phase {k}: force F_x"), &f.fx, true));
        arrays.push((format!("phase {k}: force F_z"), &f.fz, true));
    }
    for (k, f) in s.face_forces.iter().enumerate() {
        arrays.push((
            format!("phase {k}: face force F_x"),
            f.fx_faces.as_slice(),
            false,
        ));
        arrays.push((
            format!("phase {k}: face force F_z"),
            f.fz_faces.as_slice(),
            false,
        ));
    }
    for (what, values, on_cells) in arrays {
        if let Some(p) = values.iter().position(|v| !v.is_finite()) {
            let at = if on_cells {
                cell(p)
            } else {
                format!(" at face {p}")
            };
            return Err(non_finite(&format!("{what}{at}"), values[p]));
        }
    }
    if let Some(w) = s.wall.faces.iter().find(|w| !w.e_normal.is_finite()) {
        return Err(non_finite(
            &format!("wall field E.n on the {:?} side, face {}", w.side, w.index),
            w.e_normal,
        ));
    }
    let d = &s.diagnostics;
    for (what, v) in [
        ("total charge", d.total_charge),
        ("boundary flux", d.boundary_flux),
        ("Gauss residual", d.gauss_residual),
        ("field energy", d.field_energy),
        ("relative residual of the solve", d.relative_residual),
    ] {
        if !v.is_finite() {
            return Err(non_finite(what, v));
        }
    }
    Ok(())
}

fn non_finite(what: &str, value: f64) -> ElectrostaticsError {
    ElectrostaticsError::NonFinite(format!(
        "the {what} is {value}: the inputs (charge density, volume fractions) give values f64 cannot hold"
    ))
}
