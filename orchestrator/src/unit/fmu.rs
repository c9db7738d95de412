//! The FMU backend: a .fmu (FMI 3.0 Co-Simulation) loaded through the `fmi`
//! crate.
//!
//! The `fmi` crate unzips the archive and parses modelDescription.xml; the
//! calls go through its raw `fmi3::binding` (fmi-sys) because `fmi` 0.8 has
//! no safe FMU-state (get/set/serialize) API. Known traits of `fmi` 0.8 that
//! shape this file:
//! - [`Fmi3Import`] owns the unpacked folder and deletes it when dropped, so
//!   [`FmuUnit`] keeps it and frees the instance first ([`Drop`]);
//! - an instance is a raw pointer, not `Send`: [`FmuUnit`] is created on the
//!   thread that steps it (the orchestrator's one thread) and is `!Send`;
//! - a missing FMU function would panic when first called, so every function
//!   the orchestrator uses is checked when loading; gaps are an error.
//!
//! Each array crosses once per step (one `fmi3SetFloat64` per input, one
//! `fmi3GetFloat64` per output), straight from and into the exchange buffers.

use super::Unit;
use crate::error::RunError;
use fmi::fmi3::binding as b;
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::schema as s;
use fmi::traits::FmiImport;
use fmu_glue::{
    Causality, Dimension, Initial, Start, StepReport, UnitError, UnitInfo, ValueRef, VarType,
    Variability, Variable,
};
use std::cell::RefCell;
use std::ffi::{CStr, CString};
use std::path::Path;

thread_local! {
    /// Messages the FMUs on this thread logged (the latest few), so that an
    /// error status can say why.
    static LOG: RefCell<Vec<String>> = const { RefCell::new(Vec::new()) };
}

unsafe extern "C" fn log_message(
    _env: b::fmi3InstanceEnvironment,
    status: b::fmi3Status,
    category: b::fmi3String,
    message: b::fmi3String,
) {
    // SAFETY: FMI passes NUL-terminated strings (or null) valid for this call.
    let text = |p: b::fmi3String| {
        if p.is_null() {
            String::new()
        } else {
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    let line = format!(
        "[{}{}] {}",
        status_name(status),
        if category.is_null() {
            String::new()
        } else {
            format!(" {}", text(category))
        },
        text(message)
    );
    LOG.with(|l| {
        let mut l = l.borrow_mut();
        l.push(line);
        if l.len() > 16 {
            l.remove(0);
        }
    });
}

fn status_name(s: b::fmi3Status) -> &'static str {
    match s {
        b::fmi3Status_fmi3OK => "ok",
        b::fmi3Status_fmi3Warning => "warning",
        b::fmi3Status_fmi3Discard => "discard",
        b::fmi3Status_fmi3Error => "error",
        _ => "fatal",
    }
}

fn last_log() -> String {
    LOG.with(|l| l.borrow_mut().drain(..).collect::<Vec<_>>().join("; "))
}

/// The functions the orchestrator calls; an FMU lacking one is refused.
macro_rules! required_functions {
    ($binding:expr, $($f:ident),* $(,)?) => {{
        let mut missing = Vec::new();
        $( if $binding.$f.is_err() { missing.push(stringify!($f)); } )*
        missing
    }};
}

fn unpack(path: &Path) -> Result<Fmi3Import, String> {
    if !path.exists() {
        return Err(format!(
            "{}: no such FMU file (build the FMUs with `cargo xtask fmus`)",
            path.display()
        ));
    }
    let import = fmi::import::from_path::<Fmi3Import>(path)
        .map_err(|e| format!("{}: not a loadable FMI 3.0 FMU: {e}", path.display()))?;
    check_fmi_version(&import.model_description().fmi_version)
        .map_err(|m| format!("{}: {m}", path.display()))?;
    Ok(import)
}

/// This backend speaks FMI 3.0 only: a modelDescription.xml of another
/// major version (FMI 1.0 and 2.0 share the root element, and an FMI 3.0
/// parser reads their files without error but misses their variables) is
/// refused, naming the version it gives.
pub fn check_fmi_version(fmi_version: &str) -> Result<(), String> {
    let major = fmi_version.trim().split(['.', '-']).next().unwrap_or("");
    if major == "3" {
        Ok(())
    } else {
        Err(format!(
            "modelDescription.xml says fmiVersion = \"{fmi_version}\": this backend loads FMI 3.0 FMUs only"
        ))
    }
}

fn causality(c: Option<s::Causality>) -> Causality {
    match c {
        Some(s::Causality::Parameter) => Causality::Parameter,
        Some(s::Causality::StructuralParameter) => Causality::StructuralParameter,
        Some(s::Causality::Input) => Causality::Input,
        Some(s::Causality::Output) => Causality::Output,
        Some(s::Causality::Independent) => Causality::Independent,
        _ => Causality::Local,
    }
}

fn variability(v: Option<s::Variability>) -> Variability {
    match v {
        Some(s::Variability::Constant) => Variability::Constant,
        Some(s::Variability::Fixed) => Variability::Fixed,
        Some(s::Variability::Tunable) => Variability::Tunable,
        Some(s::Variability::Discrete) => Variability::Discrete,
        _ => Variability::Continuous,
    }
}

fn initial(i: Option<s::Initial>) -> Option<Initial> {
    i.map(|i| match i {
        s::Initial::Exact => Initial::Exact,
        s::Initial::Approx => Initial::Approx,
        s::Initial::Calculated => Initial::Calculated,
    })
}

fn dims(d: &[s::Dimension]) -> Vec<Dimension> {
    d.iter()
        .map(|d| match d {
            s::Dimension::Fixed(n) => Dimension::Fixed(*n),
            s::Dimension::Variable(vr) => Dimension::Structural(*vr),
        })
        .collect()
}

/// The variable table of a model description, in the glue's terms (Float64,
/// UInt64 and Boolean variables; other types are not exchanged).
pub fn info_of(md: &s::Fmi3ModelDescription) -> UnitInfo {
    let mut variables = Vec::new();
    for v in &md.model_variables.variables {
        let var = match v {
            s::Variable::Float64(f) => Variable {
                name: f.name.clone(),
                vr: f.value_reference,
                causality: causality(f.causality),
                variability: variability(f.variability),
                initial: initial(f.initial),
                ty: VarType::Float64,
                unit: None,
                description: f.description.clone().unwrap_or_default(),
                start: f
                    .start
                    .as_ref()
                    .map_or(Start::None, |a| Start::Float64(a.0.clone())),
                dimensions: dims(&f.dimensions),
            },
            s::Variable::UInt64(u) => Variable {
                name: u.name.clone(),
                vr: u.value_reference,
                causality: causality(u.causality),
                variability: variability(u.variability),
                initial: initial(u.initial),
                ty: VarType::UInt64,
                unit: None,
                description: u.description.clone().unwrap_or_default(),
                start: u
                    .start
                    .as_ref()
                    .and_then(|a| a.0.first().copied())
                    .map_or(Start::None, Start::UInt64),
                dimensions: dims(&u.dimensions),
            },
            s::Variable::Boolean(x) => Variable {
                name: x.name.clone(),
                vr: x.value_reference,
                causality: causality(x.causality),
                variability: variability(x.variability),
                initial: initial(x.initial),
                ty: VarType::Boolean,
                unit: None,
                description: x.description.clone().unwrap_or_default(),
                start: x
                    .start
                    .as_ref()
                    .and_then(|a| a.0.first().copied())
                    .map_or(Start::None, Start::Boolean),
                dimensions: dims(&x.dimensions),
            },
            _ => continue,
        };
        variables.push(var);
    }
    UnitInfo {
        model_name: md.model_name.clone(),
        instantiation_token: md.instantiation_token.clone(),
        description: md.description.clone().unwrap_or_default(),
        default_step: md
            .default_experiment
            .as_ref()
            .and_then(|d| d.step_size)
            .unwrap_or(1e-3),
        variables,
    }
}

/// Reads an FMU's variable table (modelDescription.xml) without instantiating it.
pub fn describe(path: &Path) -> Result<UnitInfo, String> {
    let import = unpack(path)?;
    let md = import.model_description();
    if md.co_simulation.is_none() {
        return Err(format!(
            "{}: the FMU has no Co-Simulation interface",
            path.display()
        ));
    }
    Ok(info_of(md))
}

/// The model version an FMU's modelDescription.xml states (its `version`
/// attribute; None where it has none), for the run manifest.
pub fn model_version(path: &Path) -> Result<Option<String>, String> {
    Ok(unpack(path)?.model_description().version.clone())
}

/// A loaded and instantiated FMU.
pub struct FmuUnit {
    instance: b::fmi3Instance,
    state: b::fmi3FMUState,
    binding: b::Fmi3Binding,
    info: UnitInfo,
    name: String,
    /// Last: the unpacked folder outlives the library and the instance.
    _import: Fmi3Import,
}

impl Drop for FmuUnit {
    fn drop(&mut self) {
        // SAFETY: instance and state were created by this binding and are
        // freed once, before the library and the folder go.
        unsafe {
            if !self.state.is_null() {
                let mut st = self.state;
                self.binding.fmi3FreeFMUState(self.instance, &mut st);
            }
            self.binding.fmi3FreeInstance(self.instance);
        }
    }
}

impl FmuUnit {
    /// Unpacks, checks and instantiates an FMU on the calling thread.
    pub fn load(path: &Path, name: &str) -> Result<Self, RunError> {
        let fail = |m: String| RunError::Fmu {
            unit: name.to_string(),
            message: m,
        };
        let import = unpack(path).map_err(fail)?;
        let md = import.model_description();
        let cs = md
            .co_simulation
            .as_ref()
            .ok_or_else(|| fail(format!("{}: no Co-Simulation interface", path.display())))?;
        let id = cs.model_identifier.clone();
        let binding = import.binding(&id).map_err(|e| {
            fail(format!(
                "{}: cannot load the shared library '{id}': {e}",
                path.display()
            ))
        })?;
        let missing = required_functions!(
            binding,
            fmi3InstantiateCoSimulation,
            fmi3FreeInstance,
            fmi3EnterInitializationMode,
            fmi3ExitInitializationMode,
            fmi3DoStep,
            fmi3GetFloat64,
            fmi3SetFloat64,
            fmi3GetUInt64,
            fmi3SetUInt64,
            fmi3GetBoolean,
            fmi3SetBoolean,
            fmi3GetFMUState,
            fmi3SetFMUState,
            fmi3FreeFMUState,
            fmi3SerializedFMUStateSize,
            fmi3SerializeFMUState,
            fmi3DeserializeFMUState,
            fmi3Terminate,
        );
        if !missing.is_empty() {
            return Err(fail(format!(
                "{}: the shared library lacks {}",
                path.display(),
                missing.join(", ")
            )));
        }
        let info = info_of(md);
        let c = |s: &str| CString::new(s).map_err(|_| fail(format!("'{s}' contains a NUL byte")));
        let instance_name = c(name)?;
        let token = c(&md.instantiation_token)?;
        let resources = c(&import.canonical_resource_path_string())?;
        // SAFETY: all strings are NUL-terminated and live across the call; no
        // intermediate variables; the log callback is a plain function.
        let instance = unsafe {
            binding.fmi3InstantiateCoSimulation(
                instance_name.as_ptr(),
                token.as_ptr(),
                resources.as_ptr(),
                false,
                false,
                false,
                false,
                std::ptr::null(),
                0,
                std::ptr::null_mut(),
                Some(log_message),
                None,
            )
        };
        if instance.is_null() {
            return Err(fail(format!(
                "{}: fmi3InstantiateCoSimulation failed: {}",
                path.display(),
                last_log()
            )));
        }
        Ok(Self {
            instance,
            state: std::ptr::null_mut(),
            binding,
            info,
            name: name.to_string(),
            _import: import,
        })
    }

    fn check(&self, status: b::fmi3Status, call: &str) -> Result<(), UnitError> {
        match status {
            b::fmi3Status_fmi3OK | b::fmi3Status_fmi3Warning => Ok(()),
            s => Err(UnitError::NotAllowed(format!(
                "{call} returned {} ({}): {}",
                status_name(s),
                self.name,
                last_log()
            ))),
        }
    }
}

impl Unit for FmuUnit {
    fn info(&self) -> &UnitInfo {
        &self.info
    }
    fn set_float64(&mut self, vr: ValueRef, values: &[f64]) -> Result<(), UnitError> {
        // SAFETY: one value reference, `values` valid for its length.
        let st = unsafe {
            self.binding
                .fmi3SetFloat64(self.instance, &vr, 1, values.as_ptr(), values.len())
        };
        self.check(st, "fmi3SetFloat64")
    }
    fn get_float64(&mut self, vr: ValueRef, out: &mut [f64]) -> Result<(), UnitError> {
        // SAFETY: `out` is writable for its length.
        let st = unsafe {
            self.binding
                .fmi3GetFloat64(self.instance, &vr, 1, out.as_mut_ptr(), out.len())
        };
        self.check(st, "fmi3GetFloat64")
    }
    fn set_uint64(&mut self, vr: ValueRef, value: u64) -> Result<(), UnitError> {
        // SAFETY: one value.
        let st = unsafe { self.binding.fmi3SetUInt64(self.instance, &vr, 1, &value, 1) };
        self.check(st, "fmi3SetUInt64")
    }
    fn set_boolean(&mut self, vr: ValueRef, value: bool) -> Result<(), UnitError> {
        // SAFETY: one value.
        let st = unsafe {
            self.binding
                .fmi3SetBoolean(self.instance, &vr, 1, &value, 1)
        };
        self.check(st, "fmi3SetBoolean")
    }
    fn enter_initialization(&mut self, start_time: f64) -> Result<(), UnitError> {
        // SAFETY: plain values.
        let st = unsafe {
            self.binding.fmi3EnterInitializationMode(
                self.instance,
                false,
                0.0,
                start_time,
                false,
                0.0,
            )
        };
        self.check(st, "fmi3EnterInitializationMode")
    }
    fn exit_initialization(&mut self) -> Result<(), UnitError> {
        // SAFETY: plain call.
        let st = unsafe { self.binding.fmi3ExitInitializationMode(self.instance) };
        self.check(st, "fmi3ExitInitializationMode")
    }
    fn do_step(&mut self, t: f64, dt: f64) -> Result<StepReport, UnitError> {
        let (mut event, mut terminate, mut early) = (false, false, false);
        let mut last = t;
        // SAFETY: the out pointers are valid locals.
        let st = unsafe {
            self.binding.fmi3DoStep(
                self.instance,
                t,
                dt,
                false,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        match st {
            b::fmi3Status_fmi3OK | b::fmi3Status_fmi3Warning if !terminate => {
                Ok(StepReport::default())
            }
            b::fmi3Status_fmi3OK | b::fmi3Status_fmi3Warning => Err(UnitError::StepFailed(
                format!("the FMU asked to terminate at t = {last} s: {}", last_log()),
            )),
            b::fmi3Status_fmi3Discard | b::fmi3Status_fmi3Error => Err(UnitError::StepFailed(
                format!("fmi3DoStep returned {}: {}", status_name(st), last_log()),
            )),
            s => Err(UnitError::NotAllowed(format!(
                "fmi3DoStep returned {}: {}",
                status_name(s),
                last_log()
            ))),
        }
    }
    fn save_state(&mut self) -> Result<Vec<u8>, UnitError> {
        // SAFETY: `state` is null or a state of this instance (reused).
        let st = unsafe { self.binding.fmi3GetFMUState(self.instance, &mut self.state) };
        self.check(st, "fmi3GetFMUState")?;
        let mut size = 0usize;
        // SAFETY: valid state and out pointer.
        let st = unsafe {
            self.binding
                .fmi3SerializedFMUStateSize(self.instance, self.state, &mut size)
        };
        self.check(st, "fmi3SerializedFMUStateSize")?;
        let mut bytes = vec![0u8; size];
        // SAFETY: `bytes` holds `size` writable bytes.
        let st = unsafe {
            self.binding
                .fmi3SerializeFMUState(self.instance, self.state, bytes.as_mut_ptr(), size)
        };
        self.check(st, "fmi3SerializeFMUState")?;
        Ok(bytes)
    }
    fn restore_state(&mut self, state: &[u8]) -> Result<(), UnitError> {
        // SAFETY: `state` is readable for its length; `self.state` is null or reused.
        let st = unsafe {
            self.binding.fmi3DeserializeFMUState(
                self.instance,
                state.as_ptr(),
                state.len(),
                &mut self.state,
            )
        };
        self.check(st, "fmi3DeserializeFMUState")?;
        // SAFETY: a state of this instance.
        let st = unsafe { self.binding.fmi3SetFMUState(self.instance, self.state) };
        self.check(st, "fmi3SetFMUState")
    }
    fn refresh_info(&mut self) {}
}
