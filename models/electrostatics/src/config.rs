//! Settings of the electrostatics unit.

use crate::error::ElectrostaticsError;
use crate::permittivity::PermittivityModel;
use crate::wall_bc::WallModel;
use solver::linear::{Backend, SolveOptions};

/// Settings of an [`crate::ElectrostaticsModel`].
#[derive(Debug, Clone, PartialEq)]
pub struct ElectrostaticsConfig {
    /// Mixture permittivity eps_m(a_p).
    pub permittivity: PermittivityModel,
    /// Linear solver for the Poisson system.
    pub backend: Backend,
    /// Relative residual `||b - A phi|| / ||b||` the solve must reach [-].
    pub rel_tol: f64,
    /// Iteration limit of the linear solve (CG iterations or multigrid cycles).
    pub max_iterations: usize,
    /// Skip the solve (reuse phi, report `skipped`) when eps_m and q_v changed by
    /// at most this relative amount (max norm) since the last solve [-];
    /// 0 never skips.
    pub skip_tolerance: f64,
    /// The potential on the grid's walls: grounded (phi = 0, default) or an
    /// insulating dielectric wall with its own charge (see [`crate::wall_bc`]).
    pub wall: WallModel,
}

impl Default for ElectrostaticsConfig {
    /// The linear fit of Tan et al. (the source's permittivity model,
    /// physics.md sec. 2), geometric multigrid with an FMG first cycle
    /// ([`Backend::MultigridFmg`]) to a relative residual of 1e-6, no
    /// skipping, grounded walls.
    ///
    /// The solver setting is the fastest point of the time/error front
    /// (`cargo xtask bench pareto-poisson`, report/pareto-poisson.csv) among
    /// the solves whose error against the exact solution equals the
    /// discretisation error (within 1 % of the direct solve's) at 256^2 and
    /// 512^2: 2.3-2.5x faster than multigrid V-cycles to 1e-10 and 3-18 %
    /// faster than the same F-solve with V(2,2) cycles (the default until
    /// 2026-12-18), with the same error to three digits (docs/multigrid.md
    /// "Electrostatics defaults").
    fn default() -> Self {
        Self {
            permittivity: PermittivityModel::LinearFit,
            backend: Backend::MultigridFmg,
            rel_tol: 1e-6,
            max_iterations: 20_000,
            skip_tolerance: 0.0,
            wall: WallModel::Grounded,
        }
    }
}

impl ElectrostaticsConfig {
    /// Checks every setting.
    pub fn validate(&self) -> Result<(), ElectrostaticsError> {
        self.permittivity.validate()?;
        self.wall.validate()?;
        if !(self.rel_tol.is_finite() && self.rel_tol > 0.0 && self.rel_tol < 1.0) {
            return Err(ElectrostaticsError::InvalidConfig(format!(
                "relative tolerance must be in (0, 1), got {}",
                self.rel_tol
            )));
        }
        if self.max_iterations == 0 {
            return Err(ElectrostaticsError::InvalidConfig(
                "max_iterations must be positive".into(),
            ));
        }
        if !(self.skip_tolerance.is_finite() && self.skip_tolerance >= 0.0) {
            return Err(ElectrostaticsError::InvalidConfig(format!(
                "skip tolerance must be finite and >= 0, got {}",
                self.skip_tolerance
            )));
        }
        Ok(())
    }

    /// The linear solver's stopping criteria.
    pub fn solve_options(&self) -> SolveOptions {
        SolveOptions {
            rel_tol: self.rel_tol,
            abs_tol: 0.0,
            max_iterations: self.max_iterations,
        }
    }
}
