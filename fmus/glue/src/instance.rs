//! One FMU instance: a [`CoSimUnit`] behind the FMI 3.0 Co-Simulation state
//! machine (FMI 3.0 section 4.2, without Event Mode).
//!
//! Every method checks that the call is allowed in the current state and
//! that its arguments are valid before touching the unit. A refused call
//! returns `Err(message)` (fmi3Error at the C boundary) and leaves the state
//! unchanged, so the instance stays usable. A model failure inside
//! `do_step` also leaves the state as it was (the unit promises its state is
//! unchanged or restorable); only a panic moves the instance to
//! [`MachineState::Error`], from which `Reset`, `SetFMUState`, `Terminate`,
//! `FreeInstance` and reads are allowed.

use crate::unit::{CoSimUnit, UnitInfo};
use crate::variable::{Causality, Dimension, ValueRef, VarType, Variability, Variable};
use std::collections::HashMap;

/// The FMI 3.0 Co-Simulation states this glue implements.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MachineState {
    Instantiated,
    ConfigurationMode,
    InitializationMode,
    StepMode,
    Terminated,
    /// After a panic inside the unit: the unit may be inconsistent.
    Error,
}

impl MachineState {
    pub(crate) fn to_byte(self) -> u8 {
        match self {
            Self::Instantiated => 0,
            Self::ConfigurationMode => 1,
            Self::InitializationMode => 2,
            Self::StepMode => 3,
            Self::Terminated => 4,
            Self::Error => 5,
        }
    }
    pub(crate) fn from_byte(b: u8) -> Option<Self> {
        Some(match b {
            0 => Self::Instantiated,
            1 => Self::ConfigurationMode,
            2 => Self::InitializationMode,
            3 => Self::StepMode,
            4 => Self::Terminated,
            5 => Self::Error,
            _ => return None,
        })
    }
}

/// A saved FMU state (behind an `fmi3FMUState` pointer).
#[derive(Debug, Clone, PartialEq)]
pub struct SavedState {
    pub(crate) machine: MachineState,
    pub(crate) time: f64,
    pub(crate) unit: Vec<u8>,
}

/// Prefix of a serialized FMU state; followed by the token length (u32 LE),
/// the instantiation token, the machine state byte, the time (f64 LE), the
/// unit's byte count (u64 LE), its FNV-1a checksum (u64 LE) and the unit's
/// bytes.
const MAGIC: &[u8; 8] = b"TBFMUST1";

/// 64-bit FNV-1a hash (detects truncated or corrupted serialized states).
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The call was refused; the message says why.
pub type CallResult<T> = Result<T, String>;

/// A unit inside the state machine.
pub struct Instance<U: CoSimUnit> {
    unit: U,
    info: UnitInfo,
    index: HashMap<ValueRef, usize>,
    state: MachineState,
    time: f64,
    /// Scratch for reading outputs back ([`Instance::check_outputs`]).
    scratch: Vec<f64>,
}

impl<U: CoSimUnit + Default> Instance<U> {
    /// A fresh instance with the unit's defaults (= XML start values).
    pub fn new() -> Self {
        Self::from_unit(U::default())
    }

    /// fmi3Reset: back to Instantiated with every default, from any state.
    pub fn reset(&mut self) {
        *self = Self::new();
    }
}

impl<U: CoSimUnit + Default> Default for Instance<U> {
    fn default() -> Self {
        Self::new()
    }
}

impl<U: CoSimUnit> Instance<U> {
    /// Wraps a unit that is in its freshly constructed state.
    pub fn from_unit(unit: U) -> Self {
        let info = unit.info();
        let index = info
            .variables
            .iter()
            .enumerate()
            .map(|(i, v)| (v.vr, i))
            .collect();
        Self {
            unit,
            info,
            index,
            state: MachineState::Instantiated,
            time: 0.0,
            scratch: Vec::new(),
        }
    }

    pub fn state(&self) -> MachineState {
        self.state
    }
    pub fn info(&self) -> &UnitInfo {
        &self.info
    }
    pub fn unit(&self) -> &U {
        &self.unit
    }
    /// Current communication point [s].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Marks the instance unusable after a panic.
    pub fn poison(&mut self) {
        self.state = MachineState::Error;
    }

    fn expect_state(&self, call: &str, allowed: &[MachineState]) -> CallResult<()> {
        if allowed.contains(&self.state) {
            Ok(())
        } else {
            Err(format!(
                "{call} is not allowed in state {:?} (allowed in {allowed:?})",
                self.state
            ))
        }
    }

    fn variable(&self, vr: ValueRef, ty: VarType) -> CallResult<&Variable> {
        let v = self
            .index
            .get(&vr)
            .map(|&i| &self.info.variables[i])
            .ok_or_else(|| format!("unknown value reference {vr}"))?;
        if v.ty != ty {
            return Err(format!(
                "value reference {vr} ('{}') is {:?}, not {ty:?}",
                v.name, v.ty
            ));
        }
        Ok(v)
    }

    /// Current number of values of `v` (structural parameters' current values).
    pub fn len_of(&self, v: &Variable) -> CallResult<usize> {
        let mut failed = None;
        let len = v.len_with(|vr| match self.unit.get_uint64(vr) {
            Ok(n) => Some(n),
            Err(e) => {
                failed = Some(e.to_string());
                None
            }
        });
        match (len, failed) {
            (Some(n), None) => Ok(n),
            (_, Some(e)) => Err(format!("size of '{}': {e}", v.name)),
            (None, None) => Err(format!("size of '{}' overflows", v.name)),
        }
    }

    fn check_get(&self, v: &Variable) -> CallResult<()> {
        use MachineState::*;
        match self.state {
            InitializationMode | StepMode | Terminated | Error => Ok(()),
            Instantiated | ConfigurationMode => match v.causality {
                Causality::Parameter | Causality::StructuralParameter | Causality::Independent => {
                    Ok(())
                }
                _ => Err(format!(
                    "'{}' ({:?}) cannot be read before initialization",
                    v.name, v.causality
                )),
            },
        }
    }

    fn check_set(&self, v: &Variable) -> CallResult<()> {
        use MachineState::*;
        let allowed: &[MachineState] = match (v.causality, v.variability) {
            (_, Variability::Constant) => &[],
            (Causality::StructuralParameter, _) => &[Instantiated, ConfigurationMode],
            (Causality::Parameter, Variability::Tunable) => {
                &[Instantiated, InitializationMode, StepMode]
            }
            (Causality::Parameter, _) => &[Instantiated, InitializationMode],
            (Causality::Input, _) => &[Instantiated, InitializationMode, StepMode],
            (Causality::Output | Causality::Local | Causality::Independent, _) => &[],
        };
        if allowed.contains(&self.state) {
            Ok(())
        } else if allowed.is_empty() {
            Err(format!(
                "'{}' ({:?}, {:?}) can never be set",
                v.name, v.causality, v.variability
            ))
        } else {
            Err(format!(
                "'{}' ({:?}) cannot be set in state {:?}",
                v.name, v.causality, self.state
            ))
        }
    }

    /// Looks up every value reference for reading or writing and checks the
    /// total number of values; returns (variable index, length) per vr.
    fn plan(
        &self,
        vrs: &[ValueRef],
        ty: VarType,
        n_values: usize,
        write: bool,
    ) -> CallResult<Vec<(usize, usize)>> {
        let mut plan = Vec::with_capacity(vrs.len());
        let mut total = 0usize;
        for &vr in vrs {
            let v = self.variable(vr, ty)?;
            if write {
                self.check_set(v)?;
            } else {
                self.check_get(v)?;
            }
            let len = self.len_of(v)?;
            total = total.saturating_add(len);
            plan.push((self.index[&vr], len));
        }
        if total != n_values {
            return Err(format!(
                "nValues = {n_values}, but the {} variable(s) {vrs:?} hold {total} values",
                vrs.len()
            ));
        }
        Ok(plan)
    }

    /// fmi3GetFloat64.
    pub fn get_float64(&self, vrs: &[ValueRef], values: &mut [f64]) -> CallResult<()> {
        let plan = self.plan(vrs, VarType::Float64, values.len(), false)?;
        let mut offset = 0;
        for (i, len) in plan {
            let v = &self.info.variables[i];
            let out = &mut values[offset..offset + len];
            if v.causality == Causality::Independent {
                out[0] = self.time;
            } else {
                self.unit
                    .get_float64(v.vr, out)
                    .map_err(|e| e.to_string())?;
            }
            offset += len;
        }
        Ok(())
    }

    /// fmi3SetFloat64: every value must be finite.
    pub fn set_float64(&mut self, vrs: &[ValueRef], values: &[f64]) -> CallResult<()> {
        let plan = self.plan(vrs, VarType::Float64, values.len(), true)?;
        let mut offset = 0;
        for &(i, len) in &plan {
            let chunk = &values[offset..offset + len];
            if let Some(bad) = chunk.iter().position(|x| !x.is_finite()) {
                return Err(format!(
                    "'{}'[{bad}] = {} is not a finite number",
                    self.info.variables[i].name, chunk[bad]
                ));
            }
            offset += len;
        }
        let mut offset = 0;
        for (i, len) in plan {
            let vr = self.info.variables[i].vr;
            self.unit
                .set_float64(vr, &values[offset..offset + len])
                .map_err(|e| e.to_string())?;
            offset += len;
        }
        Ok(())
    }

    /// fmi3GetUInt64 (only scalars exist).
    pub fn get_uint64(&self, vrs: &[ValueRef], values: &mut [u64]) -> CallResult<()> {
        let plan = self.plan(vrs, VarType::UInt64, values.len(), false)?;
        for (k, (i, _)) in plan.into_iter().enumerate() {
            values[k] = self
                .unit
                .get_uint64(self.info.variables[i].vr)
                .map_err(|e| e.to_string())?;
        }
        Ok(())
    }

    /// fmi3SetUInt64 (only scalars exist). A structural parameter that sizes
    /// arrays must be > 0.
    pub fn set_uint64(&mut self, vrs: &[ValueRef], values: &[u64]) -> CallResult<()> {
        let plan = self.plan(vrs, VarType::UInt64, values.len(), true)?;
        for (k, &(i, _)) in plan.iter().enumerate() {
            let v = &self.info.variables[i];
            let sizes_arrays = self
                .info
                .variables
                .iter()
                .any(|w| w.dimensions.contains(&Dimension::Structural(v.vr)));
            if sizes_arrays && values[k] == 0 {
                return Err(format!("'{}' sizes arrays and must be > 0", v.name));
            }
        }
        // The new sizes must fit the memory budget before the unit allocates
        // anything of that size.
        let structural: Vec<(ValueRef, u64)> = plan
            .iter()
            .enumerate()
            .map(|(k, &(i, _))| (&self.info.variables[i], values[k]))
            .filter(|(v, _)| v.causality == Causality::StructuralParameter)
            .map(|(v, x)| (v.vr, x))
            .collect();
        if !structural.is_empty() {
            let what = structural
                .iter()
                .map(|(vr, x)| format!("'{}' = {x}", self.info.variables[self.index[vr]].name))
                .collect::<Vec<_>>()
                .join(", ");
            self.check_memory(&what, &structural)?;
        }
        for (k, (i, _)) in plan.into_iter().enumerate() {
            let vr = self.info.variables[i].vr;
            self.unit
                .set_uint64(vr, values[k])
                .map_err(|e| e.to_string())?;
        }
        Ok(())
    }

    /// Checks the unit's memory need with the structural parameters
    /// `changed` (vr, value) and the current values of the others against
    /// the memory budget; `what` names the sizes in the refusal.
    fn check_memory(&self, what: &str, changed: &[(ValueRef, u64)]) -> CallResult<()> {
        let size = |vr: ValueRef| {
            changed
                .iter()
                .find(|(c, _)| *c == vr)
                .map(|(_, x)| *x)
                .or_else(|| self.unit.get_uint64(vr).ok())
        };
        let need = self.unit.memory_need(&size);
        crate::memory_budget::check(&format!("{} with {what}", self.info.model_name), need)
    }

    /// fmi3GetBoolean (only scalars exist).
    pub fn get_boolean(&self, vrs: &[ValueRef], values: &mut [bool]) -> CallResult<()> {
        let plan = self.plan(vrs, VarType::Boolean, values.len(), false)?;
        for (k, (i, _)) in plan.into_iter().enumerate() {
            values[k] = self
                .unit
                .get_boolean(self.info.variables[i].vr)
                .map_err(|e| e.to_string())?;
        }
        Ok(())
    }

    /// fmi3SetBoolean (only scalars exist).
    pub fn set_boolean(&mut self, vrs: &[ValueRef], values: &[bool]) -> CallResult<()> {
        let plan = self.plan(vrs, VarType::Boolean, values.len(), true)?;
        for (k, (i, _)) in plan.into_iter().enumerate() {
            let vr = self.info.variables[i].vr;
            self.unit
                .set_boolean(vr, values[k])
                .map_err(|e| e.to_string())?;
        }
        Ok(())
    }

    /// fmi3EnterConfigurationMode (from Instantiated only: no tunable
    /// structural parameters exist, so no Reconfiguration Mode).
    pub fn enter_configuration_mode(&mut self) -> CallResult<()> {
        self.expect_state("fmi3EnterConfigurationMode", &[MachineState::Instantiated])?;
        if !self
            .info
            .variables
            .iter()
            .any(|v| v.causality == Causality::StructuralParameter)
        {
            return Err("this FMU has no structural parameters to configure".into());
        }
        self.state = MachineState::ConfigurationMode;
        Ok(())
    }

    /// fmi3ExitConfigurationMode.
    pub fn exit_configuration_mode(&mut self) -> CallResult<()> {
        self.expect_state(
            "fmi3ExitConfigurationMode",
            &[MachineState::ConfigurationMode],
        )?;
        self.state = MachineState::Instantiated;
        Ok(())
    }

    /// fmi3EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self, start_time: f64) -> CallResult<()> {
        self.expect_state("fmi3EnterInitializationMode", &[MachineState::Instantiated])?;
        if !start_time.is_finite() {
            return Err(format!("start time {start_time} is not finite"));
        }
        // The unit allocates its model now: memory may have gone elsewhere
        // since its sizes were set.
        self.check_memory("its structural parameters", &[])?;
        self.unit
            .enter_initialization(start_time)
            .map_err(|e| e.to_string())?;
        self.time = start_time;
        self.state = MachineState::InitializationMode;
        Ok(())
    }

    /// fmi3ExitInitializationMode.
    pub fn exit_initialization_mode(&mut self) -> CallResult<()> {
        self.expect_state(
            "fmi3ExitInitializationMode",
            &[MachineState::InitializationMode],
        )?;
        self.unit.exit_initialization().map_err(|e| e.to_string())?;
        self.check_outputs()
            .map_err(|m| format!("fmi3ExitInitializationMode: {m}"))?;
        self.state = MachineState::StepMode;
        Ok(())
    }

    /// Every Float64 output must be finite once computed: a unit whose
    /// result holds NaN or infinity has failed, whatever it reported. The
    /// message names the first output and element at fault.
    fn check_outputs(&mut self) -> CallResult<()> {
        let mut scratch = std::mem::take(&mut self.scratch);
        let mut result = Ok(());
        for v in self
            .info
            .variables
            .iter()
            .filter(|v| v.ty == VarType::Float64 && v.causality == Causality::Output)
        {
            let len = match self.len_of(v) {
                Ok(n) => n,
                Err(e) => {
                    result = Err(e);
                    break;
                }
            };
            scratch.clear();
            scratch.resize(len, 0.0);
            if let Err(e) = self.unit.get_float64(v.vr, &mut scratch) {
                result = Err(format!("reading output '{}': {e}", v.name));
                break;
            }
            if let Some(p) = scratch.iter().position(|x| !x.is_finite()) {
                result = Err(format!(
                    "the unit's result is not finite: output '{}'[{p}] = {}",
                    v.name, scratch[p]
                ));
                break;
            }
        }
        self.scratch = scratch;
        result
    }

    /// fmi3DoStep from `t` to `t + dt`; returns whether the unit skipped
    /// the solve. On a model failure the state is unchanged. A step that
    /// the unit reports as done but whose outputs are not all finite is
    /// refused too, and the instance moves to [`MachineState::Error`] (the
    /// unit has advanced to a state that is no result): only a restored
    /// state (fmi3SetFMUState), Reset, Terminate or reads are allowed then.
    pub fn do_step(&mut self, t: f64, dt: f64) -> CallResult<bool> {
        self.expect_state("fmi3DoStep", &[MachineState::StepMode])?;
        if !t.is_finite() || !dt.is_finite() || dt <= 0.0 {
            return Err(format!(
                "communication point {t} and step {dt} must be finite with step > 0"
            ));
        }
        let report = self.unit.do_step(t, dt).map_err(|e| e.to_string())?;
        if let Err(m) = self.check_outputs() {
            self.state = MachineState::Error;
            return Err(format!(
                "fmi3DoStep from t = {t} s: {m} (step rejected; restore a saved state to go on)"
            ));
        }
        self.time = t + dt;
        Ok(report.skipped)
    }

    /// fmi3Terminate.
    pub fn terminate(&mut self) -> CallResult<()> {
        self.expect_state(
            "fmi3Terminate",
            &[MachineState::StepMode, MachineState::Error],
        )?;
        self.state = MachineState::Terminated;
        Ok(())
    }

    /// fmi3GetFMUState.
    pub fn get_state(&self) -> CallResult<SavedState> {
        self.expect_state(
            "fmi3GetFMUState",
            &[MachineState::StepMode, MachineState::Terminated],
        )?;
        Ok(SavedState {
            machine: self.state,
            time: self.time,
            unit: self.unit.serialize_state(),
        })
    }

    /// fmi3SetFMUState: restores unit, time and machine state.
    pub fn set_state(&mut self, saved: &SavedState) -> CallResult<()> {
        self.expect_state(
            "fmi3SetFMUState",
            &[
                MachineState::StepMode,
                MachineState::Terminated,
                MachineState::Error,
            ],
        )?;
        self.unit
            .deserialize_state(&saved.unit)
            .map_err(|e| e.to_string())?;
        self.time = saved.time;
        self.state = saved.machine;
        Ok(())
    }

    /// The unit's own state bytes, under fmi3GetFMUState's state check (the
    /// orchestrator's native backend keeps these in its checkpoints).
    pub fn save_unit_state(&self) -> CallResult<Vec<u8>> {
        self.get_state().map(|saved| saved.unit)
    }

    /// Restores bytes from [`Instance::save_unit_state`] under
    /// fmi3SetFMUState's state check; the machine state and time stay.
    pub fn restore_unit_state(&mut self, bytes: &[u8]) -> CallResult<()> {
        // Such bytes come from Step Mode (or Terminated): restored after a
        // rejected step (Error), the instance is back in Step Mode.
        let machine = match self.state {
            MachineState::Error => MachineState::StepMode,
            s => s,
        };
        let saved = SavedState {
            machine,
            time: self.time,
            unit: bytes.to_vec(),
        };
        self.set_state(&saved)
    }

    /// Bytes of fmi3SerializeFMUState for `saved`.
    pub fn serialize(&self, saved: &SavedState) -> Vec<u8> {
        let token = self.info.instantiation_token.as_bytes();
        let mut out = Vec::with_capacity(8 + 4 + token.len() + 1 + 8 + saved.unit.len());
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&(token.len() as u32).to_le_bytes());
        out.extend_from_slice(token);
        out.push(saved.machine.to_byte());
        out.extend_from_slice(&saved.time.to_le_bytes());
        out.extend_from_slice(&(saved.unit.len() as u64).to_le_bytes());
        out.extend_from_slice(&fnv1a(&saved.unit).to_le_bytes());
        out.extend_from_slice(&saved.unit);
        out
    }

    /// fmi3DeserializeFMUState: checks the header (and that the state came
    /// from this model); the unit's bytes are checked when the state is set.
    pub fn deserialize(&self, bytes: &[u8]) -> CallResult<SavedState> {
        let bad = |why: &str| format!("serialized FMU state rejected: {why}");
        let rest = bytes
            .strip_prefix(MAGIC.as_slice())
            .ok_or_else(|| bad("not a tribobed FMU state"))?;
        if rest.len() < 4 {
            return Err(bad("truncated"));
        }
        let (len, rest) = rest.split_at(4);
        let len = u32::from_le_bytes(len.try_into().expect("4 bytes")) as usize;
        if rest.len() < len + 25 {
            return Err(bad("truncated"));
        }
        let (token, rest) = rest.split_at(len);
        if token != self.info.instantiation_token.as_bytes() {
            return Err(bad(
                "it belongs to another model (instantiation token differs)",
            ));
        }
        let machine =
            MachineState::from_byte(rest[0]).ok_or_else(|| bad("unknown machine state"))?;
        let time = f64::from_le_bytes(rest[1..9].try_into().expect("8 bytes"));
        let n = u64::from_le_bytes(rest[9..17].try_into().expect("8 bytes"));
        let sum = u64::from_le_bytes(rest[17..25].try_into().expect("8 bytes"));
        let unit = &rest[25..];
        if unit.len() as u64 != n {
            return Err(bad("truncated or padded (byte count differs)"));
        }
        if fnv1a(unit) != sum {
            return Err(bad("corrupted (checksum differs)"));
        }
        Ok(SavedState {
            machine,
            time,
            unit: unit.to_vec(),
        })
    }
}
