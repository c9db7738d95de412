//! Mixture relative permittivity eps_m(alpha_p) (physics.md sec. 2).

use crate::bruggeman::{check_parameters, solve_unchecked};
use crate::error::ElectrostaticsError;
use serde::{Deserialize, Serialize};

/// Slope of the linear fit for glass beads, Tan et al. (2018) [-].
pub const LINEAR_FIT_SLOPE: f64 = 4.2264;
/// Intercept of the linear fit for glass beads, Tan et al. (2018) [-].
pub const LINEAR_FIT_INTERCEPT: f64 = 0.7976;
/// Relative permittivity of air at ambient conditions [-].
pub use materials::air::RELATIVE_PERMITTIVITY as AIR_PERMITTIVITY;
/// An assumed relative permittivity of soda-lime glass beads [-] (6). Neither
/// the source nor physics.md gives one: it only serves
/// [`PermittivityModel::bruggeman_glass_in_air`]; no unit defaults to it.
pub use materials::glass::RELATIVE_PERMITTIVITY as GLASS_PERMITTIVITY;

/// How the mixture relative permittivity eps_m [-] follows from the total
/// particle volume fraction `a_p = sum_s alpha_s` [-].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum PermittivityModel {
    /// Linear fit for glass beads (Tan et al. 2018):
    /// `eps_m = 4.2264 a_p + 0.7976` (physics.md sec. 2), the model the source
    /// used in all its simulations.
    ///
    /// **Valid only in the dense range** (a bed, a_p of roughly 0.3 to 0.64): it
    /// gives 0.80 < 1 in pure gas, which is unphysical, so do not trust it in a
    /// freeboard or a bubble.
    LinearFit,
    /// A linear law `eps_m = slope a_p + intercept` [-] with other constants
    /// than Tan et al.'s (e.g. a fit to another powder); positive at a_p = 0
    /// and a_p = 1, so positive on [0, 1]. With Tan's constants it is
    /// [`PermittivityModel::LinearFit`] bit for bit.
    Linear {
        /// d eps_m / d a_p [-].
        slope: f64,
        /// eps_m at a_p = 0 [-].
        intercept: f64,
    },
    /// Bruggeman effective medium (see [`crate::bruggeman`]), solved per cell:
    /// one root between `eps_gas` and `eps_particle`, monotone in a_p.
    Bruggeman {
        /// Particle relative permittivity [-] (glass ~6).
        eps_particle: f64,
        /// Gas relative permittivity [-] (air ~1.0006).
        eps_gas: f64,
    },
    /// The same eps_m everywhere [-].
    Constant(f64),
}

impl PermittivityModel {
    /// Bruggeman for glass beads in air, with the *assumed* glass permittivity
    /// [`GLASS_PERMITTIVITY`] = 6 (not from the source or physics.md; see there).
    pub fn bruggeman_glass_in_air() -> Self {
        Self::Bruggeman {
            eps_particle: GLASS_PERMITTIVITY,
            eps_gas: AIR_PERMITTIVITY,
        }
    }

    /// Checks the model parameters.
    pub fn validate(&self) -> Result<(), ElectrostaticsError> {
        match *self {
            PermittivityModel::LinearFit => Ok(()),
            PermittivityModel::Linear { slope, intercept } => {
                let ends = [intercept, slope + intercept];
                if slope.is_finite() && intercept.is_finite() && ends.iter().all(|e| *e > 0.0) {
                    Ok(())
                } else {
                    Err(ElectrostaticsError::InvalidPermittivity(format!(
                        "linear permittivity slope {slope} and intercept {intercept} must be finite with eps_m > 0 at a_p = 0 and 1"
                    )))
                }
            }
            PermittivityModel::Bruggeman {
                eps_particle,
                eps_gas,
            } => check_parameters(eps_particle, eps_gas),
            PermittivityModel::Constant(e) => {
                if e.is_finite() && e > 0.0 {
                    Ok(())
                } else {
                    Err(ElectrostaticsError::InvalidPermittivity(format!(
                        "constant relative permittivity must be positive and finite, got {e}"
                    )))
                }
            }
        }
    }

    /// eps_m [-] at total particle volume fraction `alpha_p` [-] in [0, 1].
    pub fn mixture_permittivity(&self, alpha_p: f64) -> Result<f64, ElectrostaticsError> {
        self.validate()?;
        if !(alpha_p.is_finite() && (0.0..=1.0).contains(&alpha_p)) {
            return Err(ElectrostaticsError::InvalidInput(format!(
                "particle volume fraction must be in [0, 1], got {alpha_p}"
            )));
        }
        Ok(self.eval_unchecked(alpha_p))
    }

    /// eps_m [-] per cell from the per-cell total particle volume fraction
    /// (already validated by the caller: finite, in [0, 1]).
    pub fn mixture_permittivity_field(
        &self,
        alpha_p: &[f64],
    ) -> Result<Vec<f64>, ElectrostaticsError> {
        self.validate()?;
        if let Some(p) = alpha_p
            .iter()
            .position(|a| !(a.is_finite() && (0.0..=1.0).contains(a)))
        {
            return Err(ElectrostaticsError::InvalidInput(format!(
                "particle volume fraction in cell {p} must be in [0, 1], got {}",
                alpha_p[p]
            )));
        }
        Ok(alpha_p.iter().map(|&a| self.eval_unchecked(a)).collect())
    }

    fn eval_unchecked(&self, alpha_p: f64) -> f64 {
        match *self {
            PermittivityModel::LinearFit => LINEAR_FIT_SLOPE * alpha_p + LINEAR_FIT_INTERCEPT,
            PermittivityModel::Linear { slope, intercept } => slope * alpha_p + intercept,
            PermittivityModel::Bruggeman {
                eps_particle,
                eps_gas,
            } => solve_unchecked(alpha_p, eps_particle, eps_gas),
            PermittivityModel::Constant(e) => e,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_fit_values_and_its_gas_limit() {
        let m = PermittivityModel::LinearFit;
        assert!((m.mixture_permittivity(0.0).unwrap() - 0.7976).abs() < 1e-15);
        assert!(
            (m.mixture_permittivity(0.4164).unwrap() - (4.2264 * 0.4164 + 0.7976)).abs() < 1e-15
        );
        // The documented weakness: below 1 in pure gas.
        assert!(m.mixture_permittivity(0.0).unwrap() < 1.0);
    }

    #[test]
    fn bruggeman_model_limits_and_field() {
        let m = PermittivityModel::Bruggeman {
            eps_particle: 6.0,
            eps_gas: 1.0,
        };
        let f = m.mixture_permittivity_field(&[0.0, 0.4164, 1.0]).unwrap();
        assert_eq!(f[0], 1.0);
        assert_eq!(f[2], 6.0);
        assert!(f[1] > 1.0 && f[1] < 6.0);
        // Below the volume average (Bruggeman lies under the parallel bound).
        assert!(f[1] < 0.4164 * 6.0 + (1.0 - 0.4164));
    }

    #[test]
    fn linear_with_tan_constants_is_the_linear_fit() {
        let tan = PermittivityModel::Linear {
            slope: LINEAR_FIT_SLOPE,
            intercept: LINEAR_FIT_INTERCEPT,
        };
        let a: Vec<f64> = (0..=20).map(|j| j as f64 / 20.0).collect();
        assert_eq!(
            tan.mixture_permittivity_field(&a).unwrap(),
            PermittivityModel::LinearFit
                .mixture_permittivity_field(&a)
                .unwrap()
        );
        let other = PermittivityModel::Linear {
            slope: 2.0,
            intercept: 1.0,
        };
        assert_eq!(other.mixture_permittivity(0.25).unwrap(), 1.5);
        for (slope, intercept) in [
            (1.0, 0.0),
            (-2.0, 1.5),
            (f64::NAN, 1.0),
            (1.0, f64::INFINITY),
        ] {
            assert!(matches!(
                PermittivityModel::Linear { slope, intercept } .validate(),
                Err(e) if e.to_string().contains("invalid permittivity: linear permittivity slope")
            ));
        }
    }

    #[test]
    fn bad_models_and_fractions_are_errors() {
        for bad in [0.0, -2.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                PermittivityModel::Constant(bad).validate(),
                Err(e) if e.to_string().contains("invalid permittivity: constant relative permittivity")
            ));
        }
        let m = PermittivityModel::Constant(3.0);
        assert!(matches!(
            m.mixture_permittivity(-0.01),
            Err(e) if e.to_string().contains("invalid electrostatics input: particle volume fraction must")
        ));
        assert!(matches!(
            m.mixture_permittivity(f64::NAN),
            Err(e) if e.to_string().contains("invalid electrostatics input: particle volume fraction must")
        ));
        assert!(matches!(
            m.mixture_permittivity_field(&[0.2, 1.5]),
            Err(e) if e.to_string().contains("invalid electrostatics input: particle volume fraction in")
        ));
        let b = PermittivityModel::Bruggeman {
            eps_particle: 1.0,
            eps_gas: 2.0,
        };
        assert!(matches!(
            b.mixture_permittivity(0.3),
            Err(e) if e.to_string().contains("invalid permittivity: Bruggeman: particle relative permittivity")
        ));
    }
}
