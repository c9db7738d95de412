//! FMI 3.0 Co-Simulation FMU of the tribocharging unit: a thin shell over
//! the 0-D charging model [`tribocharging::zero_d::ZeroDModel`] (scene F,
//! physics.md 3.6/3.7): bed-averaged charge per mass of the dropped (bulk)
//! and wall-layer particles, each relaxing under the chosen wall-flux law
//! (plain 3.3, enhanced eq. 5.14, reduced eq. 5.15), integrated exactly.
//!
//! Defaults (assumptions, documented in the variable table): MGB at RH 5 %,
//! dropped Q_eq = -0.222 uC/kg with tau = 225 s (physics.md 3.7), wall
//! particles charged 300 times more per mass with the same tau, a 2 kg bed
//! of which 98.5 % is dropped. The library is an rlib; the FMU's shared
//! library is the `tribocharging_fmu` cdylib example (see fmu-electrostatics
//! for why).
//!
//! The field form (charge transport on the grid, physics.md 3.5, with the
//! wall's own charge) is the separate tribocharge field unit,
//! fmus/tribocharge-field; this 0-D unit stays as scene F's quick variant.

use fmu_glue::state_bytes::{StateReader, StateWriter};
use fmu_glue::{CoSimUnit, ModelFacts, Scenario, StepReport, UnitError};
use tribocharging::enhanced_flux::WallFluxLaw;
use tribocharging::zero_d::{ChargingCompartment, ZeroDConfig, ZeroDModel, ZeroDState};

/// Measured equilibrium charge per mass of dropped MGB at RH 5 % [C/kg].
pub const DEFAULT_CHI_EQ_DROPPED: f64 = -0.222e-6;
/// Measured charging time [s] (physics.md 3.7).
pub const DEFAULT_TAU: f64 = 225.0;
/// Wall particles charge per mass relative to dropped ones (physics.md 3.7: 170-460).
pub const DEFAULT_WALL_FACTOR: f64 = 300.0;
/// Bed mass [kg] (scene A inventory) and the dropped share (98-99 %).
pub const DEFAULT_BED_MASS: f64 = 2.0;
pub const DEFAULT_DROPPED_SHARE: f64 = 0.985;

/// The 0-D tribocharging unit behind the FMI interface.
#[derive(Debug, Clone)]
pub struct TribochargingUnit {
    /// 0: plain (3.3), 1: enhanced 5.14, 2: reduced 5.15.
    flux_law: u64,
    /// Wall-collision rates r [1/s] (dropped, wall).
    rate: [f64; 2],
    /// Equilibrium charges per mass chi_eq [C/kg] (dropped, wall).
    chi_eq: [f64; 2],
    /// Inhibition limits chi_lim [C/kg] (dropped, wall).
    chi_limit: [f64; 2],
    /// Masses [kg] (dropped, wall).
    mass: [f64; 2],
    /// Initial charges per mass [C/kg] (dropped, wall).
    chi_start: [f64; 2],
    model: Option<ZeroDModel>,
}

impl Default for TribochargingUnit {
    fn default() -> Self {
        let wall = DEFAULT_CHI_EQ_DROPPED * DEFAULT_WALL_FACTOR;
        Self {
            flux_law: 0,
            rate: [1.0 / DEFAULT_TAU; 2],
            chi_eq: [DEFAULT_CHI_EQ_DROPPED, wall],
            chi_limit: [DEFAULT_CHI_EQ_DROPPED, wall],
            mass: [
                DEFAULT_BED_MASS * DEFAULT_DROPPED_SHARE,
                DEFAULT_BED_MASS * (1.0 - DEFAULT_DROPPED_SHARE),
            ],
            chi_start: [0.0; 2],
            model: None,
        }
    }
}

fn law(code: u64) -> Result<WallFluxLaw, UnitError> {
    match code {
        0 => Ok(WallFluxLaw::Plain),
        1 => Ok(WallFluxLaw::Enhanced5_14),
        2 => Ok(WallFluxLaw::Reduced5_15),
        _ => Err(UnitError::InvalidValue {
            name: "flux_law".into(),
            reason: format!("{code} is not 0 (plain), 1 (eq. 5.14) or 2 (eq. 5.15)"),
        }),
    }
}

impl TribochargingUnit {
    fn config(&self) -> Result<ZeroDConfig, UnitError> {
        let law = law(self.flux_law)?;
        let c = |i: usize| ChargingCompartment {
            law,
            rate: self.rate[i],
            chi_eq: self.chi_eq[i],
            chi_limit: self.chi_limit[i],
        };
        let config = ZeroDConfig {
            dropped: c(0),
            wall: c(1),
            dropped_mass: self.mass[0],
            wall_mass: self.mass[1],
        };
        config.validate().map_err(|e| UnitError::InvalidValue {
            name: "charging parameters".into(),
            reason: e.to_string(),
        })?;
        Ok(config)
    }

    /// Parameters are fixed once the model is built (enterInitializationMode).
    fn fixed(&self) -> Result<(), UnitError> {
        if self.model.is_some() {
            Err(UnitError::NotAllowed(
                "parameters after initialization".into(),
            ))
        } else {
            Ok(())
        }
    }

    fn model(&self) -> Result<&ZeroDModel, UnitError> {
        self.model
            .as_ref()
            .ok_or_else(|| UnitError::NotAllowed("outputs before initialization".into()))
    }
}

/// A parameter's value, checked: finite, and >= 0 where `non_negative`.
fn checked(
    u: &TribochargingUnit,
    name: &str,
    x: f64,
    non_negative: bool,
) -> Result<f64, UnitError> {
    u.fixed()?;
    if !x.is_finite() || (non_negative && x < 0.0) {
        return Err(UnitError::InvalidValue {
            name: name.into(),
            reason: format!(
                "{x} must be finite{}",
                if non_negative { " and >= 0" } else { "" }
            ),
        });
    }
    Ok(x)
}

fmu_glue::variables! {
    unit TribochargingUnit, facts ModelFacts {
        model_name: "tribocharging",
        instantiation_token: "{tribobed-tribocharging-0d-1}",
        description: "0-D tribocharging of dropped and wall-layer particles (physics.md 3.6, 3.7; scene F)",
        default_step: 1.0,
    };
    TIME = 0 => time();
    FLUX_LAW = 1 => parameter("flux_law", None, "Wall flux law: 0 plain (physics.md 3.3), 1 enhanced (eq. 5.14), 2 reduced (eq. 5.15)", |u| Ok(u.flux_law), |u, code| {
        u.fixed()?;
        law(code)?;
        u.flux_law = code;
        Ok(())
    });
    RATE_DROPPED = 2 => parameter("rate_dropped", Some("1/s"), "Wall-collision rate r = (S_wall/V) k of the dropped particles", |u| Ok(u.rate[0]), |u, x| {
        u.rate[0] = checked(u, "rate_dropped", x, true)?;
        Ok(())
    });
    CHI_EQ_DROPPED = 3 => parameter("chi_eq_dropped", Some("C/kg"), "Equilibrium charge per mass of the dropped particles", |u| Ok(u.chi_eq[0]), |u, x| {
        u.chi_eq[0] = checked(u, "chi_eq_dropped", x, false)?;
        Ok(())
    });
    CHI_LIMIT_DROPPED = 4 => parameter("chi_limit_dropped", Some("C/kg"), "Inhibition limit (q_wall of eq. 5.14/5.15) of the dropped particles", |u| Ok(u.chi_limit[0]), |u, x| {
        u.chi_limit[0] = checked(u, "chi_limit_dropped", x, false)?;
        Ok(())
    });
    RATE_WALL = 5 => parameter("rate_wall", Some("1/s"), "Wall-collision rate of the wall-layer particles", |u| Ok(u.rate[1]), |u, x| {
        u.rate[1] = checked(u, "rate_wall", x, true)?;
        Ok(())
    });
    CHI_EQ_WALL = 6 => parameter("chi_eq_wall", Some("C/kg"), "Equilibrium charge per mass of the wall-layer particles", |u| Ok(u.chi_eq[1]), |u, x| {
        u.chi_eq[1] = checked(u, "chi_eq_wall", x, false)?;
        Ok(())
    });
    CHI_LIMIT_WALL = 7 => parameter("chi_limit_wall", Some("C/kg"), "Inhibition limit of the wall-layer particles", |u| Ok(u.chi_limit[1]), |u, x| {
        u.chi_limit[1] = checked(u, "chi_limit_wall", x, false)?;
        Ok(())
    });
    DROPPED_MASS = 8 => parameter("dropped_mass", Some("kg"), "Mass of the dropped particles", |u| Ok(u.mass[0]), |u, x| {
        u.mass[0] = checked(u, "dropped_mass", x, true)?;
        Ok(())
    });
    WALL_MASS = 9 => parameter("wall_mass", Some("kg"), "Mass of the wall-layer particles", |u| Ok(u.mass[1]), |u, x| {
        u.mass[1] = checked(u, "wall_mass", x, true)?;
        Ok(())
    });
    CHI_DROPPED_START = 10 => parameter("chi_dropped_start", Some("C/kg"), "Initial charge per mass of the dropped particles", |u| Ok(u.chi_start[0]), |u, x| {
        u.chi_start[0] = checked(u, "chi_dropped_start", x, false)?;
        Ok(())
    });
    CHI_WALL_START = 11 => parameter("chi_wall_start", Some("C/kg"), "Initial charge per mass of the wall-layer particles", |u| Ok(u.chi_start[1]), |u, x| {
        u.chi_start[1] = checked(u, "chi_wall_start", x, false)?;
        Ok(())
    });
    CHI_DROPPED = 20 => scalar_output("chi_dropped", Some("C/kg"), "Bed-averaged charge per mass of the dropped particles", |u| Ok(u.model()?.state().chi_dropped));
    CHI_WALL = 21 => scalar_output("chi_wall", Some("C/kg"), "Charge per mass of the wall-layer particles", |u| Ok(u.model()?.state().chi_wall));
    Q_DROPPED = 22 => scalar_output("q_dropped", Some("C"), "Total charge of the dropped particles", |u| Ok(u.model()?.dropped_charge()));
    Q_WALL = 23 => scalar_output("q_wall", Some("C"), "Total charge of the wall-layer particles", |u| Ok(u.model()?.wall_charge()));
    Q_TOTAL = 24 => scalar_output("q_total", Some("C"), "Total charge of the bed Q(t)", |u| {
        let m = u.model()?;
        Ok(m.dropped_charge() + m.wall_charge())
    });
}

impl CoSimUnit for TribochargingUnit {
    fmu_glue::dispatch_variables!();

    fn enter_initialization(&mut self, start_time: f64) -> Result<(), UnitError> {
        let state = ZeroDState {
            time: start_time,
            chi_dropped: self.chi_start[0],
            chi_wall: self.chi_start[1],
        };
        let model =
            ZeroDModel::with_state(self.config()?, state).map_err(|e| UnitError::InvalidValue {
                name: "initial state".into(),
                reason: e.to_string(),
            })?;
        self.model = Some(model);
        Ok(())
    }

    fn do_step(&mut self, _t: f64, dt: f64) -> Result<StepReport, UnitError> {
        let model = self
            .model
            .as_mut()
            .ok_or_else(|| UnitError::NotAllowed("step before initialization".into()))?;
        model
            .step(dt)
            .map_err(|e| UnitError::StepFailed(e.to_string()))?;
        Ok(StepReport::default())
    }

    fn serialize_state(&self) -> Vec<u8> {
        let s = self.model.as_ref().map(|m| m.state()).unwrap_or_default();
        StateWriter::new()
            .f64(s.time)
            .f64(s.chi_dropped)
            .f64(s.chi_wall)
            .finish()
    }

    fn deserialize_state(&mut self, state: &[u8]) -> Result<(), UnitError> {
        let mut r = StateReader::new(state);
        let values = [r.f64()?, r.f64()?, r.f64()?];
        r.finish()?;
        let s =
            ZeroDState::from_array(values).map_err(|e| UnitError::InvalidState(e.to_string()))?;
        self.model
            .as_mut()
            .ok_or_else(|| UnitError::NotAllowed("restore before initialization".into()))?
            .set_state(s)
            .map_err(|e| UnitError::InvalidState(e.to_string()))
    }
}

/// The regression reference (tests/data/tribocharging_*.csv, native and
/// fmpy): faster charging from a non-zero start, 30 steps of 10 s; closed-form
/// kinetics, so a tolerance of 1e-12 of each variable's largest magnitude.
pub fn reference_scenario() -> Scenario {
    Scenario {
        step: 10.0,
        steps: 30,
        tolerance: 1e-12,
        parameters: vec![
            ("rate_dropped".into(), 1.0 / 120.0),
            ("chi_dropped_start".into(), 0.05e-6),
        ],
        inputs: vec![],
    }
}
