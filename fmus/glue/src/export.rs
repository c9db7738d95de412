//! [`export_fmu!`](crate::export_fmu): the 75 fmi3 C functions of an FMU crate.

/// Generates every fmi3 function of the FMI 3.0 standard (75, with the C
/// signatures from fmi-sys) as `#[no_mangle] extern "C"`, forwarding to the
/// generic glue in [`crate::ffi`] for the unit type `$unit`
/// (`CoSimUnit + Default + 'static`). Invoke it once per cdylib:
///
/// ```ignore
/// fmu_glue::export_fmu!(my_crate::MyUnit);
/// ```
///
/// Co-Simulation (without Event Mode), Float64/UInt64/Boolean variables and
/// FMU state get/set/serialize are supported; everything else (Model
/// Exchange, Scheduled Execution, other variable types, clocks, intervals,
/// derivatives, dependencies) returns fmi3Error with a logged reason.
#[macro_export]
macro_rules! export_fmu {
    ($unit:ty) => {
        #[allow(non_snake_case, unused_imports, clippy::missing_safety_doc, clippy::too_many_arguments)]
        pub mod __fmu_glue_exports {
            use super::*;
            const UNSUPPORTED: &str = "not supported by this FMU (Co-Simulation only, no Event Mode, no clocks, no derivatives)";

        #[no_mangle]
        pub extern "C" fn fmi3GetVersion() -> $crate::fmi_sys::fmi3::fmi3String {
            $crate::ffi::get_version()
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetDebugLogging(instance: $crate::fmi_sys::fmi3::fmi3Instance, loggingOn: $crate::fmi_sys::fmi3::fmi3Boolean, nCategories: usize, categories: *const $crate::fmi_sys::fmi3::fmi3String) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::set_debug_logging::<$unit>(instance, loggingOn, nCategories, categories) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3InstantiateModelExchange(_instanceName: $crate::fmi_sys::fmi3::fmi3String, _instantiationToken: $crate::fmi_sys::fmi3::fmi3String, _resourcePath: $crate::fmi_sys::fmi3::fmi3String, _visible: $crate::fmi_sys::fmi3::fmi3Boolean, _loggingOn: $crate::fmi_sys::fmi3::fmi3Boolean, instanceEnvironment: $crate::fmi_sys::fmi3::fmi3InstanceEnvironment, logMessage: $crate::fmi_sys::fmi3::fmi3LogMessageCallback) -> $crate::fmi_sys::fmi3::fmi3Instance {
            $crate::ffi::instantiate_unsupported("ModelExchange", logMessage, instanceEnvironment)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3InstantiateCoSimulation(instanceName: $crate::fmi_sys::fmi3::fmi3String, instantiationToken: $crate::fmi_sys::fmi3::fmi3String, resourcePath: $crate::fmi_sys::fmi3::fmi3String, visible: $crate::fmi_sys::fmi3::fmi3Boolean, loggingOn: $crate::fmi_sys::fmi3::fmi3Boolean, eventModeUsed: $crate::fmi_sys::fmi3::fmi3Boolean, earlyReturnAllowed: $crate::fmi_sys::fmi3::fmi3Boolean, requiredIntermediateVariables: *const $crate::fmi_sys::fmi3::fmi3ValueReference, nRequiredIntermediateVariables: usize, instanceEnvironment: $crate::fmi_sys::fmi3::fmi3InstanceEnvironment, logMessage: $crate::fmi_sys::fmi3::fmi3LogMessageCallback, intermediateUpdate: $crate::fmi_sys::fmi3::fmi3IntermediateUpdateCallback) -> $crate::fmi_sys::fmi3::fmi3Instance {
            unsafe { $crate::ffi::instantiate_co_simulation::<$unit>(instanceName, instantiationToken, resourcePath, visible, loggingOn, eventModeUsed, earlyReturnAllowed, requiredIntermediateVariables, nRequiredIntermediateVariables, instanceEnvironment, logMessage, intermediateUpdate) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(_instanceName: $crate::fmi_sys::fmi3::fmi3String, _instantiationToken: $crate::fmi_sys::fmi3::fmi3String, _resourcePath: $crate::fmi_sys::fmi3::fmi3String, _visible: $crate::fmi_sys::fmi3::fmi3Boolean, _loggingOn: $crate::fmi_sys::fmi3::fmi3Boolean, instanceEnvironment: $crate::fmi_sys::fmi3::fmi3InstanceEnvironment, logMessage: $crate::fmi_sys::fmi3::fmi3LogMessageCallback, _clockUpdate: $crate::fmi_sys::fmi3::fmi3ClockUpdateCallback, _lockPreemption: $crate::fmi_sys::fmi3::fmi3LockPreemptionCallback, _unlockPreemption: $crate::fmi_sys::fmi3::fmi3UnlockPreemptionCallback) -> $crate::fmi_sys::fmi3::fmi3Instance {
            $crate::ffi::instantiate_unsupported("ScheduledExecution", logMessage, instanceEnvironment)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3FreeInstance(instance: $crate::fmi_sys::fmi3::fmi3Instance) {
            unsafe { $crate::ffi::free_instance::<$unit>(instance) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3EnterInitializationMode(instance: $crate::fmi_sys::fmi3::fmi3Instance, toleranceDefined: $crate::fmi_sys::fmi3::fmi3Boolean, tolerance: $crate::fmi_sys::fmi3::fmi3Float64, startTime: $crate::fmi_sys::fmi3::fmi3Float64, stopTimeDefined: $crate::fmi_sys::fmi3::fmi3Boolean, stopTime: $crate::fmi_sys::fmi3::fmi3Float64) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::enter_initialization_mode::<$unit>(instance, toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: $crate::fmi_sys::fmi3::fmi3Instance) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::exit_initialization_mode::<$unit>(instance) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3Terminate(instance: $crate::fmi_sys::fmi3::fmi3Instance) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::terminate::<$unit>(instance) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3Reset(instance: $crate::fmi_sys::fmi3::fmi3Instance) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::reset::<$unit>(instance) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3EnterConfigurationMode(instance: $crate::fmi_sys::fmi3::fmi3Instance) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::enter_configuration_mode::<$unit>(instance) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3ExitConfigurationMode(instance: $crate::fmi_sys::fmi3::fmi3Instance) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::exit_configuration_mode::<$unit>(instance) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetFloat64(instance: $crate::fmi_sys::fmi3::fmi3Instance, valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, nValueReferences: usize, values: *mut $crate::fmi_sys::fmi3::fmi3Float64, nValues: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::get_float64::<$unit>(instance, valueReferences, nValueReferences, values, nValues) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetFloat64(instance: $crate::fmi_sys::fmi3::fmi3Instance, valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, nValueReferences: usize, values: *const $crate::fmi_sys::fmi3::fmi3Float64, nValues: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::set_float64::<$unit>(instance, valueReferences, nValueReferences, values, nValues) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetUInt64(instance: $crate::fmi_sys::fmi3::fmi3Instance, valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, nValueReferences: usize, values: *mut $crate::fmi_sys::fmi3::fmi3UInt64, nValues: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::get_uint64::<$unit>(instance, valueReferences, nValueReferences, values, nValues) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetUInt64(instance: $crate::fmi_sys::fmi3::fmi3Instance, valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, nValueReferences: usize, values: *const $crate::fmi_sys::fmi3::fmi3UInt64, nValues: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::set_uint64::<$unit>(instance, valueReferences, nValueReferences, values, nValues) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetBoolean(instance: $crate::fmi_sys::fmi3::fmi3Instance, valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, nValueReferences: usize, values: *mut $crate::fmi_sys::fmi3::fmi3Boolean, nValues: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::get_boolean::<$unit>(instance, valueReferences, nValueReferences, values, nValues) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetBoolean(instance: $crate::fmi_sys::fmi3::fmi3Instance, valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, nValueReferences: usize, values: *const $crate::fmi_sys::fmi3::fmi3Boolean, nValues: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::set_boolean::<$unit>(instance, valueReferences, nValueReferences, values, nValues) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetFMUState(instance: $crate::fmi_sys::fmi3::fmi3Instance, FMUState: *mut $crate::fmi_sys::fmi3::fmi3FMUState) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::get_fmu_state::<$unit>(instance, FMUState) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetFMUState(instance: $crate::fmi_sys::fmi3::fmi3Instance, FMUState: $crate::fmi_sys::fmi3::fmi3FMUState) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::set_fmu_state::<$unit>(instance, FMUState) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3FreeFMUState(instance: $crate::fmi_sys::fmi3::fmi3Instance, FMUState: *mut $crate::fmi_sys::fmi3::fmi3FMUState) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::free_fmu_state::<$unit>(instance, FMUState) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SerializedFMUStateSize(instance: $crate::fmi_sys::fmi3::fmi3Instance, FMUState: $crate::fmi_sys::fmi3::fmi3FMUState, size: *mut usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::serialized_fmu_state_size::<$unit>(instance, FMUState, size) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SerializeFMUState(instance: $crate::fmi_sys::fmi3::fmi3Instance, FMUState: $crate::fmi_sys::fmi3::fmi3FMUState, serializedState: *mut $crate::fmi_sys::fmi3::fmi3Byte, size: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::serialize_fmu_state::<$unit>(instance, FMUState, serializedState, size) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3DeserializeFMUState(instance: $crate::fmi_sys::fmi3::fmi3Instance, serializedState: *const $crate::fmi_sys::fmi3::fmi3Byte, size: usize, FMUState: *mut $crate::fmi_sys::fmi3::fmi3FMUState) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::deserialize_fmu_state::<$unit>(instance, serializedState, size, FMUState) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3DoStep(instance: $crate::fmi_sys::fmi3::fmi3Instance, currentCommunicationPoint: $crate::fmi_sys::fmi3::fmi3Float64, communicationStepSize: $crate::fmi_sys::fmi3::fmi3Float64, noSetFMUStatePriorToCurrentPoint: $crate::fmi_sys::fmi3::fmi3Boolean, eventHandlingNeeded: *mut $crate::fmi_sys::fmi3::fmi3Boolean, terminateSimulation: *mut $crate::fmi_sys::fmi3::fmi3Boolean, earlyReturn: *mut $crate::fmi_sys::fmi3::fmi3Boolean, lastSuccessfulTime: *mut $crate::fmi_sys::fmi3::fmi3Float64) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::do_step::<$unit>(instance, currentCommunicationPoint, communicationStepSize, noSetFMUStatePriorToCurrentPoint, eventHandlingNeeded, terminateSimulation, earlyReturn, lastSuccessfulTime) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3EnterEventMode(instance: $crate::fmi_sys::fmi3::fmi3Instance) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3EnterEventMode", UNSUPPORTED) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetFloat32(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, n_value_references: usize, _values: *mut $crate::fmi_sys::fmi3::fmi3Float32, _nValues: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::no_variables_of_type::<$unit>(instance, "fmi3GetFloat32", n_value_references) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetInt8(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, n_value_references: usize, _values: *mut $crate::fmi_sys::fmi3::fmi3Int8, _nValues: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::no_variables_of_type::<$unit>(instance, "fmi3GetInt8", n_value_references) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetUInt8(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, n_value_references: usize, _values: *mut $crate::fmi_sys::fmi3::fmi3UInt8, _nValues: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::no_variables_of_type::<$unit>(instance, "fmi3GetUInt8", n_value_references) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetInt16(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, n_value_references: usize, _values: *mut $crate::fmi_sys::fmi3::fmi3Int16, _nValues: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::no_variables_of_type::<$unit>(instance, "fmi3GetInt16", n_value_references) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetUInt16(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, n_value_references: usize, _values: *mut $crate::fmi_sys::fmi3::fmi3UInt16, _nValues: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::no_variables_of_type::<$unit>(instance, "fmi3GetUInt16", n_value_references) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetInt32(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, n_value_references: usize, _values: *mut $crate::fmi_sys::fmi3::fmi3Int32, _nValues: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::no_variables_of_type::<$unit>(instance, "fmi3GetInt32", n_value_references) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetUInt32(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, n_value_references: usize, _values: *mut $crate::fmi_sys::fmi3::fmi3UInt32, _nValues: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::no_variables_of_type::<$unit>(instance, "fmi3GetUInt32", n_value_references) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetInt64(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, n_value_references: usize, _values: *mut $crate::fmi_sys::fmi3::fmi3Int64, _nValues: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::no_variables_of_type::<$unit>(instance, "fmi3GetInt64", n_value_references) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetString(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, n_value_references: usize, _values: *mut $crate::fmi_sys::fmi3::fmi3String, _nValues: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::no_variables_of_type::<$unit>(instance, "fmi3GetString", n_value_references) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetBinary(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, n_value_references: usize, _valueSizes: *mut usize, _values: *mut $crate::fmi_sys::fmi3::fmi3Binary, _nValues: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::no_variables_of_type::<$unit>(instance, "fmi3GetBinary", n_value_references) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetClock(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, n_value_references: usize, _values: *mut $crate::fmi_sys::fmi3::fmi3Clock) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::no_variables_of_type::<$unit>(instance, "fmi3GetClock", n_value_references) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetFloat32(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, n_value_references: usize, _values: *const $crate::fmi_sys::fmi3::fmi3Float32, _nValues: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::no_variables_of_type::<$unit>(instance, "fmi3SetFloat32", n_value_references) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetInt8(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, n_value_references: usize, _values: *const $crate::fmi_sys::fmi3::fmi3Int8, _nValues: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::no_variables_of_type::<$unit>(instance, "fmi3SetInt8", n_value_references) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetUInt8(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, n_value_references: usize, _values: *const $crate::fmi_sys::fmi3::fmi3UInt8, _nValues: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::no_variables_of_type::<$unit>(instance, "fmi3SetUInt8", n_value_references) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetInt16(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, n_value_references: usize, _values: *const $crate::fmi_sys::fmi3::fmi3Int16, _nValues: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::no_variables_of_type::<$unit>(instance, "fmi3SetInt16", n_value_references) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetUInt16(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, n_value_references: usize, _values: *const $crate::fmi_sys::fmi3::fmi3UInt16, _nValues: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::no_variables_of_type::<$unit>(instance, "fmi3SetUInt16", n_value_references) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetInt32(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, n_value_references: usize, _values: *const $crate::fmi_sys::fmi3::fmi3Int32, _nValues: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::no_variables_of_type::<$unit>(instance, "fmi3SetInt32", n_value_references) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetUInt32(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, n_value_references: usize, _values: *const $crate::fmi_sys::fmi3::fmi3UInt32, _nValues: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::no_variables_of_type::<$unit>(instance, "fmi3SetUInt32", n_value_references) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetInt64(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, n_value_references: usize, _values: *const $crate::fmi_sys::fmi3::fmi3Int64, _nValues: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::no_variables_of_type::<$unit>(instance, "fmi3SetInt64", n_value_references) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetString(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, n_value_references: usize, _values: *const $crate::fmi_sys::fmi3::fmi3String, _nValues: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::no_variables_of_type::<$unit>(instance, "fmi3SetString", n_value_references) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetBinary(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, n_value_references: usize, _valueSizes: *const usize, _values: *const $crate::fmi_sys::fmi3::fmi3Binary, _nValues: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::no_variables_of_type::<$unit>(instance, "fmi3SetBinary", n_value_references) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetClock(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, n_value_references: usize, _values: *const $crate::fmi_sys::fmi3::fmi3Clock) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::no_variables_of_type::<$unit>(instance, "fmi3SetClock", n_value_references) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReference: $crate::fmi_sys::fmi3::fmi3ValueReference, _nDependencies: *mut usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3GetNumberOfVariableDependencies", UNSUPPORTED) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetVariableDependencies(instance: $crate::fmi_sys::fmi3::fmi3Instance, _dependent: $crate::fmi_sys::fmi3::fmi3ValueReference, _elementIndicesOfDependent: *mut usize, _independents: *mut $crate::fmi_sys::fmi3::fmi3ValueReference, _elementIndicesOfIndependents: *mut usize, _dependencyKinds: *mut $crate::fmi_sys::fmi3::fmi3DependencyKind, _nDependencies: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3GetVariableDependencies", UNSUPPORTED) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetDirectionalDerivative(instance: $crate::fmi_sys::fmi3::fmi3Instance, _unknowns: *const $crate::fmi_sys::fmi3::fmi3ValueReference, _nUnknowns: usize, _knowns: *const $crate::fmi_sys::fmi3::fmi3ValueReference, _nKnowns: usize, _seed: *const $crate::fmi_sys::fmi3::fmi3Float64, _nSeed: usize, _sensitivity: *mut $crate::fmi_sys::fmi3::fmi3Float64, _nSensitivity: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3GetDirectionalDerivative", UNSUPPORTED) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetAdjointDerivative(instance: $crate::fmi_sys::fmi3::fmi3Instance, _unknowns: *const $crate::fmi_sys::fmi3::fmi3ValueReference, _nUnknowns: usize, _knowns: *const $crate::fmi_sys::fmi3::fmi3ValueReference, _nKnowns: usize, _seed: *const $crate::fmi_sys::fmi3::fmi3Float64, _nSeed: usize, _sensitivity: *mut $crate::fmi_sys::fmi3::fmi3Float64, _nSensitivity: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3GetAdjointDerivative", UNSUPPORTED) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetIntervalDecimal(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, _nValueReferences: usize, _intervals: *mut $crate::fmi_sys::fmi3::fmi3Float64, _qualifiers: *mut $crate::fmi_sys::fmi3::fmi3IntervalQualifier) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3GetIntervalDecimal", UNSUPPORTED) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetIntervalFraction(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, _nValueReferences: usize, _counters: *mut $crate::fmi_sys::fmi3::fmi3UInt64, _resolutions: *mut $crate::fmi_sys::fmi3::fmi3UInt64, _qualifiers: *mut $crate::fmi_sys::fmi3::fmi3IntervalQualifier) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3GetIntervalFraction", UNSUPPORTED) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetShiftDecimal(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, _nValueReferences: usize, _shifts: *mut $crate::fmi_sys::fmi3::fmi3Float64) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3GetShiftDecimal", UNSUPPORTED) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetShiftFraction(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, _nValueReferences: usize, _counters: *mut $crate::fmi_sys::fmi3::fmi3UInt64, _resolutions: *mut $crate::fmi_sys::fmi3::fmi3UInt64) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3GetShiftFraction", UNSUPPORTED) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetIntervalDecimal(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, _nValueReferences: usize, _intervals: *const $crate::fmi_sys::fmi3::fmi3Float64) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3SetIntervalDecimal", UNSUPPORTED) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetIntervalFraction(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, _nValueReferences: usize, _counters: *const $crate::fmi_sys::fmi3::fmi3UInt64, _resolutions: *const $crate::fmi_sys::fmi3::fmi3UInt64) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3SetIntervalFraction", UNSUPPORTED) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetShiftDecimal(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, _nValueReferences: usize, _shifts: *const $crate::fmi_sys::fmi3::fmi3Float64) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3SetShiftDecimal", UNSUPPORTED) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetShiftFraction(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, _nValueReferences: usize, _counters: *const $crate::fmi_sys::fmi3::fmi3UInt64, _resolutions: *const $crate::fmi_sys::fmi3::fmi3UInt64) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3SetShiftFraction", UNSUPPORTED) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(instance: $crate::fmi_sys::fmi3::fmi3Instance) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3EvaluateDiscreteStates", UNSUPPORTED) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3UpdateDiscreteStates(instance: $crate::fmi_sys::fmi3::fmi3Instance, _discreteStatesNeedUpdate: *mut $crate::fmi_sys::fmi3::fmi3Boolean, _terminateSimulation: *mut $crate::fmi_sys::fmi3::fmi3Boolean, _nominalsOfContinuousStatesChanged: *mut $crate::fmi_sys::fmi3::fmi3Boolean, _valuesOfContinuousStatesChanged: *mut $crate::fmi_sys::fmi3::fmi3Boolean, _nextEventTimeDefined: *mut $crate::fmi_sys::fmi3::fmi3Boolean, _nextEventTime: *mut $crate::fmi_sys::fmi3::fmi3Float64) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3UpdateDiscreteStates", UNSUPPORTED) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(instance: $crate::fmi_sys::fmi3::fmi3Instance) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3EnterContinuousTimeMode", UNSUPPORTED) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3CompletedIntegratorStep(instance: $crate::fmi_sys::fmi3::fmi3Instance, _noSetFMUStatePriorToCurrentPoint: $crate::fmi_sys::fmi3::fmi3Boolean, _enterEventMode: *mut $crate::fmi_sys::fmi3::fmi3Boolean, _terminateSimulation: *mut $crate::fmi_sys::fmi3::fmi3Boolean) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3CompletedIntegratorStep", UNSUPPORTED) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetTime(instance: $crate::fmi_sys::fmi3::fmi3Instance, _time: $crate::fmi_sys::fmi3::fmi3Float64) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3SetTime", UNSUPPORTED) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetContinuousStates(instance: $crate::fmi_sys::fmi3::fmi3Instance, _continuousStates: *const $crate::fmi_sys::fmi3::fmi3Float64, _nContinuousStates: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3SetContinuousStates", UNSUPPORTED) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(instance: $crate::fmi_sys::fmi3::fmi3Instance, _derivatives: *mut $crate::fmi_sys::fmi3::fmi3Float64, _nContinuousStates: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3GetContinuousStateDerivatives", UNSUPPORTED) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetEventIndicators(instance: $crate::fmi_sys::fmi3::fmi3Instance, _eventIndicators: *mut $crate::fmi_sys::fmi3::fmi3Float64, _nEventIndicators: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3GetEventIndicators", UNSUPPORTED) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetContinuousStates(instance: $crate::fmi_sys::fmi3::fmi3Instance, _continuousStates: *mut $crate::fmi_sys::fmi3::fmi3Float64, _nContinuousStates: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3GetContinuousStates", UNSUPPORTED) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(instance: $crate::fmi_sys::fmi3::fmi3Instance, _nominals: *mut $crate::fmi_sys::fmi3::fmi3Float64, _nContinuousStates: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3GetNominalsOfContinuousStates", UNSUPPORTED) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(instance: $crate::fmi_sys::fmi3::fmi3Instance, _nEventIndicators: *mut usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3GetNumberOfEventIndicators", UNSUPPORTED) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(instance: $crate::fmi_sys::fmi3::fmi3Instance, _nContinuousStates: *mut usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3GetNumberOfContinuousStates", UNSUPPORTED) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3EnterStepMode(instance: $crate::fmi_sys::fmi3::fmi3Instance) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3EnterStepMode", UNSUPPORTED) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetOutputDerivatives(instance: $crate::fmi_sys::fmi3::fmi3Instance, _valueReferences: *const $crate::fmi_sys::fmi3::fmi3ValueReference, _nValueReferences: usize, _orders: *const $crate::fmi_sys::fmi3::fmi3Int32, _values: *mut $crate::fmi_sys::fmi3::fmi3Float64, _nValues: usize) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3GetOutputDerivatives", UNSUPPORTED) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3ActivateModelPartition(instance: $crate::fmi_sys::fmi3::fmi3Instance, _clockReference: $crate::fmi_sys::fmi3::fmi3ValueReference, _activationTime: $crate::fmi_sys::fmi3::fmi3Float64) -> $crate::fmi_sys::fmi3::fmi3Status {
            unsafe { $crate::ffi::unsupported::<$unit>(instance, "fmi3ActivateModelPartition", UNSUPPORTED) }
        }
        }
    };
}

/// Names of the 75 functions [`export_fmu!`] generates (for tests that
/// resolve every symbol of a built library).
pub const FMI3_FUNCTIONS: [&str; 75] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetFloat64",
    "fmi3SetFloat64",
    "fmi3GetUInt64",
    "fmi3SetUInt64",
    "fmi3GetBoolean",
    "fmi3SetBoolean",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3DoStep",
    "fmi3EnterEventMode",
    "fmi3GetFloat32",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3ActivateModelPartition",
];
