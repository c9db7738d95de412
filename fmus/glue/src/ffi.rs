//! The fmi3 C entry points, generic over the unit type. The
//! [`export_fmu!`](crate::export_fmu) macro generates the 75 `#[no_mangle]`
//! functions that forward here.
//!
//! Safety measures at the C boundary:
//! - every call runs inside `catch_unwind`: a panic becomes fmi3Error with a
//!   logged message and moves the instance to its error state;
//! - instance pointers are looked up in a per-library registry of live
//!   instances (with the unit's type) before they are dereferenced, so NULL,
//!   a foreign pointer or an already freed instance gives fmi3Error (or, for
//!   fmi3FreeInstance, nothing) instead of undefined behaviour. Limit: if the
//!   allocator reuses a freed instance's address for a new instance, a stale
//!   pointer reaches the new instance — no C API can detect that;
//! - FMU state pointers are checked against the instance's own list;
//! - array pointers are checked for NULL when their count is > 0.
//!
//! The registry only maps addresses to types; all model state is per
//! instance, so instances in one process are independent.

use crate::instance::{Instance, SavedState};
use crate::logger::Logger;
use crate::unit::CoSimUnit;
use fmi_sys::fmi3 as c;
use std::any::{Any, TypeId};
use std::collections::{BTreeMap, BTreeSet};
use std::ffi::CStr;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Mutex;

const OK: c::fmi3Status = c::fmi3Status_fmi3OK;
const ERROR: c::fmi3Status = c::fmi3Status_fmi3Error;

/// What an `fmi3Instance` points to.
pub struct FmuInstance<U: CoSimUnit> {
    core: Instance<U>,
    logger: Logger,
    name: String,
    /// Live FMU states created by this instance.
    states: BTreeSet<usize>,
}

impl<U: CoSimUnit> FmuInstance<U> {
    /// The state machine and unit (for tests and diagnostics).
    pub fn core(&self) -> &Instance<U> {
        &self.core
    }
}

impl<U: CoSimUnit> Drop for FmuInstance<U> {
    fn drop(&mut self) {
        for &p in &self.states {
            // SAFETY: every address in `states` came from Box::into_raw of a
            // SavedState and is removed from the set when freed.
            drop(unsafe { Box::from_raw(p as *mut SavedState) });
        }
    }
}

/// Live instances of this library: address -> unit type.
static LIVE: Mutex<BTreeMap<usize, TypeId>> = Mutex::new(BTreeMap::new());

fn live() -> std::sync::MutexGuard<'static, BTreeMap<usize, TypeId>> {
    LIVE.lock().unwrap_or_else(|e| e.into_inner())
}

fn is_live<U: 'static>(instance: c::fmi3Instance) -> bool {
    !instance.is_null() && live().get(&(instance as usize)) == Some(&TypeId::of::<U>())
}

fn panic_text(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".into()
    }
}

/// Runs `f` on a live instance; refusals and panics become fmi3Error with
/// a logged message naming the call.
///
/// # Safety
/// `instance` is anything; it is only dereferenced if it is registered.
unsafe fn with<U, F>(instance: c::fmi3Instance, call: &str, f: F) -> c::fmi3Status
where
    U: CoSimUnit + 'static,
    F: FnOnce(&mut FmuInstance<U>) -> Result<(), String>,
{
    if !is_live::<U>(instance) {
        // Nothing to log to: the pointer is not an instance of this FMU.
        return ERROR;
    }
    let ptr = instance as *mut FmuInstance<U>;
    // SAFETY: registered addresses are live Box<FmuInstance<U>> (checked
    // type); the importer must not call one instance from two threads at once
    // (FMI 3.0 section 2.2.4).
    let result = catch_unwind(AssertUnwindSafe(|| f(unsafe { &mut *ptr })));
    let inst = unsafe { &mut *ptr };
    match result {
        Ok(Ok(())) => OK,
        Ok(Err(msg)) => {
            inst.logger.error(&format!("{}: {call}: {msg}", inst.name));
            ERROR
        }
        Err(payload) => {
            inst.core.poison();
            inst.logger.error(&format!(
                "{}: {call}: internal error (panic: {}); the instance is now in its error state",
                inst.name,
                panic_text(&*payload)
            ));
            ERROR
        }
    }
}

/// A slice from a C array; NULL is only accepted for an empty array.
unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        Ok(&[])
    } else if ptr.is_null() {
        Err(format!("{what} is NULL but its count is {n}"))
    } else {
        // SAFETY: the importer promises `n` valid elements at `ptr`.
        Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
    }
}

unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        Ok(&mut [])
    } else if ptr.is_null() {
        Err(format!("{what} is NULL but its count is {n}"))
    } else {
        // SAFETY: the importer promises `n` writable elements at `ptr`.
        Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

unsafe fn c_str<'a>(p: c::fmi3String) -> Option<&'a str> {
    if p.is_null() {
        None
    } else {
        // SAFETY: FMI strings are NUL-terminated.
        unsafe { CStr::from_ptr(p) }.to_str().ok()
    }
}

/// fmi3GetVersion.
pub fn get_version() -> c::fmi3String {
    c"3.0".as_ptr()
}

/// fmi3InstantiateCoSimulation.
///
/// # Safety
/// Pointers as in the FMI 3.0 standard; NULL strings are rejected.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<U: CoSimUnit + Default + 'static>(
    instance_name: c::fmi3String,
    instantiation_token: c::fmi3String,
    _resource_path: c::fmi3String,
    _visible: c::fmi3Boolean,
    logging_on: c::fmi3Boolean,
    event_mode_used: c::fmi3Boolean,
    _early_return_allowed: c::fmi3Boolean,
    _required_intermediate_variables: *const c::fmi3ValueReference,
    n_required_intermediate_variables: usize,
    instance_environment: c::fmi3InstanceEnvironment,
    log_message: c::fmi3LogMessageCallback,
    _intermediate_update: c::fmi3IntermediateUpdateCallback,
) -> c::fmi3Instance {
    let logger = Logger::new(log_message, instance_environment, logging_on);
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: per the FMI standard these are NUL-terminated or NULL.
        let name = unsafe { c_str(instance_name) }
            .filter(|n| !n.trim().is_empty())
            .ok_or("instanceName must be a non-empty string")?
            .to_string();
        let token = unsafe { c_str(instantiation_token) }.ok_or("instantiationToken is NULL")?;
        let core = Instance::<U>::new();
        if token != core.info().instantiation_token {
            return Err(format!(
                "instantiationToken '{token}' does not match this FMU's '{}' \
                 (modelDescription.xml and binary differ)",
                core.info().instantiation_token
            ));
        }
        if event_mode_used {
            return Err("eventModeUsed = true, but this FMU has no Event Mode".into());
        }
        if n_required_intermediate_variables != 0 {
            return Err("this FMU provides no intermediate update".into());
        }
        Ok((name, core))
    }));
    match result {
        Ok(Ok((name, core))) => {
            logger.event(&format!("{name}: instantiated"));
            let boxed = Box::new(FmuInstance {
                core,
                logger,
                name,
                states: BTreeSet::new(),
            });
            let p = Box::into_raw(boxed) as usize;
            live().insert(p, TypeId::of::<U>());
            p as c::fmi3Instance
        }
        Ok(Err(msg)) => {
            logger.error(&format!("fmi3InstantiateCoSimulation: {msg}"));
            std::ptr::null_mut()
        }
        Err(payload) => {
            logger.error(&format!(
                "fmi3InstantiateCoSimulation: internal error (panic: {})",
                panic_text(&*payload)
            ));
            std::ptr::null_mut()
        }
    }
}

/// fmi3InstantiateModelExchange / ScheduledExecution: not provided.
pub fn instantiate_unsupported(
    kind: &str,
    log_message: c::fmi3LogMessageCallback,
    instance_environment: c::fmi3InstanceEnvironment,
) -> c::fmi3Instance {
    Logger::new(log_message, instance_environment, true).error(&format!(
        "fmi3Instantiate{kind}: this FMU supports Co-Simulation only"
    ));
    std::ptr::null_mut()
}

/// fmi3FreeInstance: NULL, unknown and already freed pointers are ignored.
///
/// # Safety
/// See the module documentation for the address-reuse limit.
pub unsafe fn free_instance<U: CoSimUnit + 'static>(instance: c::fmi3Instance) {
    let removed = {
        let mut map = live();
        if map.get(&(instance as usize)) == Some(&TypeId::of::<U>()) {
            map.remove(&(instance as usize));
            true
        } else {
            false
        }
    };
    if removed {
        // SAFETY: it was registered, so it is our Box; it is now unregistered,
        // so no other call can reach it.
        let boxed = unsafe { Box::from_raw(instance as *mut FmuInstance<U>) };
        let _ = catch_unwind(AssertUnwindSafe(move || drop(boxed)));
    }
}

/// Any call this FMU does not provide: fmi3Error with a logged reason.
///
/// # Safety
/// `instance` is checked before use.
pub unsafe fn unsupported<U: CoSimUnit + 'static>(
    instance: c::fmi3Instance,
    call: &str,
    reason: &str,
) -> c::fmi3Status {
    unsafe { with::<U, _>(instance, call, |_| Err(reason.to_string())) }
}

/// fmi3Get/Set of a type this FMU has no variables of: an empty request is
/// fine, any value reference is unknown.
///
/// # Safety
/// `instance` is checked before use.
pub unsafe fn no_variables_of_type<U: CoSimUnit + 'static>(
    instance: c::fmi3Instance,
    call: &str,
    n_value_references: usize,
) -> c::fmi3Status {
    unsafe {
        with::<U, _>(instance, call, |_| {
            if n_value_references == 0 {
                Ok(())
            } else {
                Err("this FMU has no variables of this type (unknown value reference)".into())
            }
        })
    }
}

/// fmi3SetDebugLogging (categories are accepted and not filtered).
///
/// # Safety
/// `instance` is checked before use.
pub unsafe fn set_debug_logging<U: CoSimUnit + 'static>(
    instance: c::fmi3Instance,
    logging_on: c::fmi3Boolean,
    n_categories: usize,
    categories: *const c::fmi3String,
) -> c::fmi3Status {
    unsafe {
        with::<U, _>(instance, "fmi3SetDebugLogging", |i| {
            let cats = slice(categories, n_categories, "categories")?;
            for &cat in cats {
                let name = c_str(cat).ok_or("a category is NULL or not UTF-8")?;
                if !crate::logger::CATEGORIES.iter().any(|(n, _)| *n == name) {
                    return Err(format!("unknown log category '{name}'"));
                }
            }
            i.logger.set_logging(logging_on);
            Ok(())
        })
    }
}

macro_rules! simple_call {
    ($(#[$doc:meta])* $fn_name:ident, $call:literal, $method:ident) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `instance` is checked before use.
        pub unsafe fn $fn_name<U: CoSimUnit + 'static>(instance: c::fmi3Instance) -> c::fmi3Status {
            unsafe {
                with::<U, _>(instance, $call, |i| {
                    i.core.$method()?;
                    i.logger.event(concat!($call, " done"));
                    Ok(())
                })
            }
        }
    };
}

simple_call!(
    /// fmi3ExitInitializationMode.
    exit_initialization_mode,
    "fmi3ExitInitializationMode",
    exit_initialization_mode
);
simple_call!(
    /// fmi3Terminate.
    terminate,
    "fmi3Terminate",
    terminate
);
simple_call!(
    /// fmi3EnterConfigurationMode.
    enter_configuration_mode,
    "fmi3EnterConfigurationMode",
    enter_configuration_mode
);
simple_call!(
    /// fmi3ExitConfigurationMode.
    exit_configuration_mode,
    "fmi3ExitConfigurationMode",
    exit_configuration_mode
);

/// fmi3Reset: a fresh unit with its defaults; saved FMU states stay valid.
///
/// # Safety
/// `instance` is checked before use.
pub unsafe fn reset<U: CoSimUnit + Default + 'static>(instance: c::fmi3Instance) -> c::fmi3Status {
    unsafe {
        with::<U, _>(instance, "fmi3Reset", |i| {
            i.core.reset();
            Ok(())
        })
    }
}

/// fmi3EnterInitializationMode (tolerance ignored; stop time checked).
///
/// # Safety
/// `instance` is checked before use.
pub unsafe fn enter_initialization_mode<U: CoSimUnit + 'static>(
    instance: c::fmi3Instance,
    _tolerance_defined: c::fmi3Boolean,
    _tolerance: c::fmi3Float64,
    start_time: c::fmi3Float64,
    stop_time_defined: c::fmi3Boolean,
    stop_time: c::fmi3Float64,
) -> c::fmi3Status {
    unsafe {
        with::<U, _>(instance, "fmi3EnterInitializationMode", |i| {
            if stop_time_defined && (stop_time.is_nan() || stop_time < start_time) {
                return Err(format!(
                    "stop time {stop_time} is before start time {start_time}"
                ));
            }
            i.core.enter_initialization_mode(start_time)
        })
    }
}

/// fmi3DoStep.
///
/// # Safety
/// `instance` is checked; the flag pointers may be NULL (then not written).
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<U: CoSimUnit + 'static>(
    instance: c::fmi3Instance,
    current_communication_point: c::fmi3Float64,
    communication_step_size: c::fmi3Float64,
    _no_set_fmu_state_prior: c::fmi3Boolean,
    event_handling_needed: *mut c::fmi3Boolean,
    terminate_simulation: *mut c::fmi3Boolean,
    early_return: *mut c::fmi3Boolean,
    last_successful_time: *mut c::fmi3Float64,
) -> c::fmi3Status {
    // SAFETY: non-NULL output pointers point to writable flags.
    unsafe {
        for p in [event_handling_needed, terminate_simulation, early_return] {
            if !p.is_null() {
                *p = false;
            }
        }
        if !last_successful_time.is_null() {
            *last_successful_time = current_communication_point;
        }
    }
    unsafe {
        with::<U, _>(instance, "fmi3DoStep", |i| {
            let skipped = i
                .core
                .do_step(current_communication_point, communication_step_size)?;
            if !last_successful_time.is_null() {
                *last_successful_time = i.core.time();
            }
            if skipped {
                i.logger
                    .event("fmi3DoStep: inputs unchanged, solve skipped");
            }
            Ok(())
        })
    }
}

macro_rules! getter_setter {
    ($get:ident, $set:ident, $ty:ty, $get_call:literal, $set_call:literal, $get_m:ident, $set_m:ident) => {
        /// fmi3Get of this type.
        ///
        /// # Safety
        /// `instance` is checked; arrays must hold their stated counts.
        pub unsafe fn $get<U: CoSimUnit + 'static>(
            instance: c::fmi3Instance,
            value_references: *const c::fmi3ValueReference,
            n_value_references: usize,
            values: *mut $ty,
            n_values: usize,
        ) -> c::fmi3Status {
            unsafe {
                with::<U, _>(instance, $get_call, |i| {
                    let vrs = slice(value_references, n_value_references, "valueReferences")?;
                    let out = slice_mut(values, n_values, "values")?;
                    i.core.$get_m(vrs, out)
                })
            }
        }

        /// fmi3Set of this type.
        ///
        /// # Safety
        /// `instance` is checked; arrays must hold their stated counts.
        pub unsafe fn $set<U: CoSimUnit + 'static>(
            instance: c::fmi3Instance,
            value_references: *const c::fmi3ValueReference,
            n_value_references: usize,
            values: *const $ty,
            n_values: usize,
        ) -> c::fmi3Status {
            unsafe {
                with::<U, _>(instance, $set_call, |i| {
                    let vrs = slice(value_references, n_value_references, "valueReferences")?;
                    let vals = slice(values, n_values, "values")?;
                    i.core.$set_m(vrs, vals)
                })
            }
        }
    };
}

getter_setter!(
    get_float64,
    set_float64,
    c::fmi3Float64,
    "fmi3GetFloat64",
    "fmi3SetFloat64",
    get_float64,
    set_float64
);
getter_setter!(
    get_uint64,
    set_uint64,
    c::fmi3UInt64,
    "fmi3GetUInt64",
    "fmi3SetUInt64",
    get_uint64,
    set_uint64
);
getter_setter!(
    get_boolean,
    set_boolean,
    c::fmi3Boolean,
    "fmi3GetBoolean",
    "fmi3SetBoolean",
    get_boolean,
    set_boolean
);

fn own_state<U: CoSimUnit>(
    i: &FmuInstance<U>,
    state: c::fmi3FMUState,
) -> Result<&'static mut SavedState, String> {
    if state.is_null() {
        return Err("FMUState is NULL".into());
    }
    if !i.states.contains(&(state as usize)) {
        return Err("FMUState was not created by this instance (or was freed)".into());
    }
    // SAFETY: registered in `states`: a live Box<SavedState> of this instance.
    Ok(unsafe { &mut *(state as *mut SavedState) })
}

/// Stores `saved` into `*slot`: reuses the state already there (if it is
/// one of ours) or allocates a new one.
///
/// # Safety
/// `slot` must be non-NULL and writable.
unsafe fn store_state<U: CoSimUnit>(
    i: &mut FmuInstance<U>,
    slot: *mut c::fmi3FMUState,
    saved: SavedState,
) -> Result<(), String> {
    let existing = unsafe { *slot };
    if existing.is_null() {
        let p = Box::into_raw(Box::new(saved));
        i.states.insert(p as usize);
        unsafe { *slot = p as c::fmi3FMUState };
    } else {
        *own_state(i, existing)? = saved;
    }
    Ok(())
}

/// fmi3GetFMUState.
///
/// # Safety
/// `instance` and `*fmu_state` are checked before use.
pub unsafe fn get_fmu_state<U: CoSimUnit + 'static>(
    instance: c::fmi3Instance,
    fmu_state: *mut c::fmi3FMUState,
) -> c::fmi3Status {
    unsafe {
        with::<U, _>(instance, "fmi3GetFMUState", |i| {
            if fmu_state.is_null() {
                return Err("FMUState pointer is NULL".into());
            }
            let saved = i.core.get_state()?;
            store_state(i, fmu_state, saved)
        })
    }
}

/// fmi3SetFMUState.
///
/// # Safety
/// `instance` and `fmu_state` are checked before use.
pub unsafe fn set_fmu_state<U: CoSimUnit + 'static>(
    instance: c::fmi3Instance,
    fmu_state: c::fmi3FMUState,
) -> c::fmi3Status {
    unsafe {
        with::<U, _>(instance, "fmi3SetFMUState", |i| {
            let saved = own_state(i, fmu_state)?.clone();
            i.core.set_state(&saved)
        })
    }
}

/// fmi3FreeFMUState: `*fmu_state == NULL` is a no-op; sets it to NULL.
///
/// # Safety
/// `instance` and `*fmu_state` are checked before use.
pub unsafe fn free_fmu_state<U: CoSimUnit + 'static>(
    instance: c::fmi3Instance,
    fmu_state: *mut c::fmi3FMUState,
) -> c::fmi3Status {
    unsafe {
        with::<U, _>(instance, "fmi3FreeFMUState", |i| {
            if fmu_state.is_null() {
                return Err("FMUState pointer is NULL".into());
            }
            let p = *fmu_state;
            if p.is_null() {
                return Ok(());
            }
            own_state(i, p)?;
            i.states.remove(&(p as usize));
            drop(Box::from_raw(p as *mut SavedState));
            *fmu_state = std::ptr::null_mut();
            Ok(())
        })
    }
}

/// fmi3SerializedFMUStateSize.
///
/// # Safety
/// `instance`, `fmu_state` and `size` are checked before use.
pub unsafe fn serialized_fmu_state_size<U: CoSimUnit + 'static>(
    instance: c::fmi3Instance,
    fmu_state: c::fmi3FMUState,
    size: *mut usize,
) -> c::fmi3Status {
    unsafe {
        with::<U, _>(instance, "fmi3SerializedFMUStateSize", |i| {
            if size.is_null() {
                return Err("size pointer is NULL".into());
            }
            let saved = own_state(i, fmu_state)?;
            *size = i.core.serialize(saved).len();
            Ok(())
        })
    }
}

/// fmi3SerializeFMUState: `size` must be at least the serialized size.
///
/// # Safety
/// `instance` and `fmu_state` are checked; the buffer must hold `size` bytes.
pub unsafe fn serialize_fmu_state<U: CoSimUnit + 'static>(
    instance: c::fmi3Instance,
    fmu_state: c::fmi3FMUState,
    serialized_state: *mut c::fmi3Byte,
    size: usize,
) -> c::fmi3Status {
    unsafe {
        with::<U, _>(instance, "fmi3SerializeFMUState", |i| {
            let saved = own_state(i, fmu_state)?;
            let bytes = i.core.serialize(saved);
            if size < bytes.len() {
                return Err(format!(
                    "buffer of {size} bytes is smaller than the state ({} bytes)",
                    bytes.len()
                ));
            }
            let out = slice_mut(serialized_state, bytes.len(), "serializedState")?;
            out.copy_from_slice(&bytes);
            Ok(())
        })
    }
}

/// fmi3DeserializeFMUState.
///
/// # Safety
/// `instance` and `*fmu_state` are checked; the buffer must hold `size` bytes.
pub unsafe fn deserialize_fmu_state<U: CoSimUnit + 'static>(
    instance: c::fmi3Instance,
    serialized_state: *const c::fmi3Byte,
    size: usize,
    fmu_state: *mut c::fmi3FMUState,
) -> c::fmi3Status {
    unsafe {
        with::<U, _>(instance, "fmi3DeserializeFMUState", |i| {
            if fmu_state.is_null() {
                return Err("FMUState pointer is NULL".into());
            }
            let bytes = slice(serialized_state, size, "serializedState")?;
            let saved = i.core.deserialize(bytes)?;
            store_state(i, fmu_state, saved)
        })
    }
}
