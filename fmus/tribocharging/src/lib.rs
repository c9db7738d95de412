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
//! Not yet exposed: the charge transport field equation (models/tribocharging
//! `transport`), which needs the CFD fields.

use fmu_glue::state_bytes::{StateReader, StateWriter};
use fmu_glue::{CoSimUnit, Scenario, Start, StepReport, UnitError, UnitInfo, ValueRef, Variable};
use tribocharging::enhanced_flux::WallFluxLaw;
use tribocharging::zero_d::{ChargingCompartment, ZeroDConfig, ZeroDModel, ZeroDState};

/// Value references.
pub mod vr {
    use fmu_glue::ValueRef;
    pub const TIME: ValueRef = 0;
    pub const FLUX_LAW: ValueRef = 1;
    pub const RATE_DROPPED: ValueRef = 2;
    pub const CHI_EQ_DROPPED: ValueRef = 3;
    pub const CHI_LIMIT_DROPPED: ValueRef = 4;
    pub const RATE_WALL: ValueRef = 5;
    pub const CHI_EQ_WALL: ValueRef = 6;
    pub const CHI_LIMIT_WALL: ValueRef = 7;
    pub const DROPPED_MASS: ValueRef = 8;
    pub const WALL_MASS: ValueRef = 9;
    pub const CHI_DROPPED_START: ValueRef = 10;
    pub const CHI_WALL_START: ValueRef = 11;
    pub const CHI_DROPPED: ValueRef = 20;
    pub const CHI_WALL: ValueRef = 21;
    pub const Q_DROPPED: ValueRef = 22;
    pub const Q_WALL: ValueRef = 23;
    pub const Q_TOTAL: ValueRef = 24;
}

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

    fn model(&self) -> Result<&ZeroDModel, UnitError> {
        self.model
            .as_ref()
            .ok_or_else(|| UnitError::NotAllowed("outputs before initialization".into()))
    }

    /// The parameter slot of a Float64 value reference.
    fn slot(&mut self, vr: ValueRef) -> Option<&mut f64> {
        Some(match vr {
            vr::RATE_DROPPED => &mut self.rate[0],
            vr::RATE_WALL => &mut self.rate[1],
            vr::CHI_EQ_DROPPED => &mut self.chi_eq[0],
            vr::CHI_EQ_WALL => &mut self.chi_eq[1],
            vr::CHI_LIMIT_DROPPED => &mut self.chi_limit[0],
            vr::CHI_LIMIT_WALL => &mut self.chi_limit[1],
            vr::DROPPED_MASS => &mut self.mass[0],
            vr::WALL_MASS => &mut self.mass[1],
            vr::CHI_DROPPED_START => &mut self.chi_start[0],
            vr::CHI_WALL_START => &mut self.chi_start[1],
            _ => return None,
        })
    }
}

impl CoSimUnit for TribochargingUnit {
    fn info(&self) -> UnitInfo {
        let d = Self::default();
        let p = Variable::parameter;
        let mut flux_law = p(
            vr::FLUX_LAW,
            "flux_law",
            0.0,
            None,
            "Wall flux law: 0 plain (physics.md 3.3), 1 enhanced (eq. 5.14), 2 reduced (eq. 5.15)",
        );
        flux_law.ty = fmu_glue::VarType::UInt64;
        flux_law.start = Start::UInt64(d.flux_law);
        let out = |vr, name: &str, unit: &str, description: &str| {
            Variable::output(vr, name, Some(unit), vec![], description)
        };
        UnitInfo {
            model_name: "tribocharging".into(),
            instantiation_token: "{tribobed-tribocharging-0d-1}".into(),
            description: "0-D tribocharging of dropped and wall-layer particles (physics.md 3.6, 3.7; scene F)".into(),
            default_step: 1.0,
            variables: vec![
                Variable::time(vr::TIME),
                flux_law,
                p(vr::RATE_DROPPED, "rate_dropped", d.rate[0], Some("1/s"), "Wall-collision rate r = (S_wall/V) k of the dropped particles"),
                p(vr::CHI_EQ_DROPPED, "chi_eq_dropped", d.chi_eq[0], Some("C/kg"), "Equilibrium charge per mass of the dropped particles"),
                p(vr::CHI_LIMIT_DROPPED, "chi_limit_dropped", d.chi_limit[0], Some("C/kg"), "Inhibition limit (q_wall of eq. 5.14/5.15) of the dropped particles"),
                p(vr::RATE_WALL, "rate_wall", d.rate[1], Some("1/s"), "Wall-collision rate of the wall-layer particles"),
                p(vr::CHI_EQ_WALL, "chi_eq_wall", d.chi_eq[1], Some("C/kg"), "Equilibrium charge per mass of the wall-layer particles"),
                p(vr::CHI_LIMIT_WALL, "chi_limit_wall", d.chi_limit[1], Some("C/kg"), "Inhibition limit of the wall-layer particles"),
                p(vr::DROPPED_MASS, "dropped_mass", d.mass[0], Some("kg"), "Mass of the dropped particles"),
                p(vr::WALL_MASS, "wall_mass", d.mass[1], Some("kg"), "Mass of the wall-layer particles"),
                p(vr::CHI_DROPPED_START, "chi_dropped_start", d.chi_start[0], Some("C/kg"), "Initial charge per mass of the dropped particles"),
                p(vr::CHI_WALL_START, "chi_wall_start", d.chi_start[1], Some("C/kg"), "Initial charge per mass of the wall-layer particles"),
                out(vr::CHI_DROPPED, "chi_dropped", "C/kg", "Bed-averaged charge per mass of the dropped particles"),
                out(vr::CHI_WALL, "chi_wall", "C/kg", "Charge per mass of the wall-layer particles"),
                out(vr::Q_DROPPED, "q_dropped", "C", "Total charge of the dropped particles"),
                out(vr::Q_WALL, "q_wall", "C", "Total charge of the wall-layer particles"),
                out(vr::Q_TOTAL, "q_total", "C", "Total charge of the bed Q(t)"),
            ],
        }
    }

    fn set_float64(&mut self, vr: ValueRef, values: &[f64]) -> Result<(), UnitError> {
        if self.model.is_some() {
            return Err(UnitError::NotAllowed(
                "parameters after initialization".into(),
            ));
        }
        let x = match values {
            [x] => *x,
            _ => {
                return Err(UnitError::WrongLength {
                    name: format!("vr {vr}"),
                    vr,
                    expected: 1,
                    got: values.len(),
                })
            }
        };
        let non_negative = matches!(
            vr,
            vr::RATE_DROPPED | vr::RATE_WALL | vr::DROPPED_MASS | vr::WALL_MASS
        );
        if !x.is_finite() || (non_negative && x < 0.0) {
            return Err(UnitError::InvalidValue {
                name: format!("vr {vr}"),
                reason: format!(
                    "{x} must be finite{}",
                    if non_negative { " and >= 0" } else { "" }
                ),
            });
        }
        *self.slot(vr).ok_or(UnitError::UnknownValueReference(vr))? = x;
        Ok(())
    }

    fn get_float64(&self, vr: ValueRef, out: &mut [f64]) -> Result<(), UnitError> {
        let value = match vr {
            vr::CHI_DROPPED => self.model()?.state().chi_dropped,
            vr::CHI_WALL => self.model()?.state().chi_wall,
            vr::Q_DROPPED => self.model()?.dropped_charge(),
            vr::Q_WALL => self.model()?.wall_charge(),
            vr::Q_TOTAL => {
                let m = self.model()?;
                m.dropped_charge() + m.wall_charge()
            }
            _ => *self
                .clone()
                .slot(vr)
                .ok_or(UnitError::UnknownValueReference(vr))?,
        };
        match out {
            [o] => {
                *o = value;
                Ok(())
            }
            _ => Err(UnitError::WrongLength {
                name: format!("vr {vr}"),
                vr,
                expected: 1,
                got: out.len(),
            }),
        }
    }

    fn set_uint64(&mut self, vr: ValueRef, value: u64) -> Result<(), UnitError> {
        if vr != vr::FLUX_LAW {
            return Err(UnitError::UnknownValueReference(vr));
        }
        if self.model.is_some() {
            return Err(UnitError::NotAllowed(
                "parameters after initialization".into(),
            ));
        }
        law(value)?;
        self.flux_law = value;
        Ok(())
    }

    fn get_uint64(&self, vr: ValueRef) -> Result<u64, UnitError> {
        match vr {
            vr::FLUX_LAW => Ok(self.flux_law),
            _ => Err(UnitError::UnknownValueReference(vr)),
        }
    }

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

    fn exit_initialization(&mut self) -> Result<(), UnitError> {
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

/// The fmpy check: faster charging from a non-zero start, 30 steps of 10 s.
pub fn fmpy_scenario() -> Scenario {
    Scenario {
        step: 10.0,
        steps: 30,
        parameters: vec![
            ("rate_dropped".into(), 1.0 / 120.0),
            ("chi_dropped_start".into(), 0.05e-6),
        ],
        inputs: vec![],
    }
}
