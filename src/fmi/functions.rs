//! Every function of the FMI 2.0 `fmi2Functions.h`, exported with its exact C name and the
//! `fmi-sys` types (checked at compile time against the `fmi2*TYPE` typedefs at the end).
//!
//! Each body is one `fmi_boundary!` ([`super::boundary::guarded`]: null-checked instance,
//! call-sequence check, panic boundary) around one call into [`Instance`]; the helpers here
//! only turn raw pointers into checked Rust arguments ([`Arg`]). Model-Exchange-only functions are exported and return `fmi2Error`
//! with a log message.

#![allow(non_snake_case)]
// Every export dereferences raw pointers handed over by the master; the safety contract
// is the FMI standard's (valid pointers, arrays of `nvr` elements).
#![allow(clippy::missing_safety_doc)]

use super::args::{Arg, ArgError, InstantiateArgs, StatusOut};
use super::boundary::{install_quiet_panic_hook, CallGuard};
use super::constants::MAX_NVR;
use super::instance::Instance;
use super::model::FmuState;
use super::state::Call;
use fmi_sys::fmi2::*;
use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// `n` elements at `p` (`p` may be NULL when `n == 0`).
unsafe fn slice<'a, T>(p: *const T, n: usize, name: &'static str) -> Arg<&'a [T]> {
    if n > MAX_NVR {
        Err(ArgError::TooLong("nvr", n))
    } else if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err(ArgError::Null(name))
    } else {
        // SAFETY: the master passes an array of `n` elements (FMI contract).
        Ok(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// `n` writable elements at `p`.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, name: &'static str) -> Arg<&'a mut [T]> {
    if n > MAX_NVR {
        Err(ArgError::TooLong("nvr", n))
    } else if n == 0 {
        Ok(&mut [])
    } else if p.is_null() {
        Err(ArgError::Null(name))
    } else {
        // SAFETY: the master passes an array of `n` elements (FMI contract).
        Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// A byte buffer (no `MAX_NVR` limit: FMU states may be large).
unsafe fn bytes<'a>(p: *const fmi2Byte, n: usize, name: &'static str) -> Arg<&'a [u8]> {
    if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err(ArgError::Null(name))
    } else {
        // SAFETY: the master passes a buffer of `n` bytes.
        Ok(unsafe { std::slice::from_raw_parts(p.cast::<u8>(), n) })
    }
}

/// A writable byte buffer.
unsafe fn bytes_mut<'a>(p: *mut fmi2Byte, n: usize, name: &'static str) -> Arg<&'a mut [u8]> {
    if n == 0 {
        Ok(&mut [])
    } else if p.is_null() {
        Err(ArgError::Null(name))
    } else {
        // SAFETY: the master passes a buffer of `n` bytes.
        Ok(unsafe { std::slice::from_raw_parts_mut(p.cast::<u8>(), n) })
    }
}

/// A C string (NULL → `None`).
unsafe fn cstr<'a>(p: fmi2String) -> Option<&'a CStr> {
    // SAFETY: a non-NULL fmi2String is a NUL-terminated string (FMI contract).
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) })
}

/// An array of `n` C strings (each entry may be NULL → `None`).
unsafe fn cstrs<'a>(p: *const fmi2String, n: usize, name: &'static str) -> Arg<Vec<Option<&'a CStr>>> {
    // SAFETY: forwarded contract.
    let raw = unsafe { slice(p, n, name) }?;
    // SAFETY: forwarded contract.
    Ok(raw.iter().map(|&s| unsafe { cstr(s) }).collect())
}

/// An out-parameter.
unsafe fn out<'a, T>(p: *mut T, name: &'static str) -> Arg<&'a mut T> {
    // SAFETY: a non-NULL out-pointer points to a writable `T` (FMI contract).
    unsafe { p.as_mut() }.ok_or(ArgError::Null(name))
}

/// The master's `fmi2FMUstate` slot. `Option<Box<FmuState>>` has the layout of a nullable
/// pointer, so the slot is read and written in place.
unsafe fn state_slot<'a>(p: *mut fmi2FMUstate) -> Arg<&'a mut Option<Box<FmuState>>> {
    // SAFETY: `*p` is NULL or a state this FMU returned (FMI contract).
    unsafe { p.cast::<Option<Box<FmuState>>>().as_mut() }.ok_or(ArgError::Null("FMUstate"))
}

/// An FMU state handed back by the master.
unsafe fn state_ref<'a>(p: fmi2FMUstate) -> Arg<Option<&'a FmuState>> {
    // SAFETY: `p` is NULL or a state this FMU returned (FMI contract).
    Ok(unsafe { p.cast::<FmuState>().as_ref() })
}

unsafe fn instantiate(
    name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resources: fmi2String,
    functions: *const fmi2CallbackFunctions,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let _guard = CallGuard::new();
    let made = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `functions` is NULL or points to the master's callback struct.
        let f = unsafe { functions.as_ref() }?;
        // SAFETY: string arguments are NULL or NUL-terminated (FMI contract).
        let args = unsafe {
            InstantiateArgs {
                instance_name: cstr(name),
                fmu_type,
                guid: cstr(guid),
                resource_location: cstr(resources),
                logger: f.logger,
                environment: f.componentEnvironment,
                logging_on: logging_on != 0,
            }
        };
        Instance::new(args)
    }));
    match made {
        Ok(Some(inst)) => {
            install_quiet_panic_hook();
            Box::into_raw(inst).cast()
        }
        _ => std::ptr::null_mut(),
    }
}

unsafe fn free_instance(c: fmi2Component) {
    let _guard = CallGuard::new();
    let p = c.cast::<Instance>();
    // SAFETY: `c` is NULL or a live instance (FMI contract); it is never used again.
    if let Some(inst) = unsafe { p.as_mut() } {
        if inst.is_valid() {
            let _ = catch_unwind(AssertUnwindSafe(|| {
                inst.free_instance();
                // SAFETY: `p` came from `Box::into_raw` in `instantiate`.
                drop(unsafe { Box::from_raw(p) });
            }));
        }
    }
}

const NO_DIRECTIONAL: &str =
    "directional derivatives are not provided (providesDirectionalDerivative = false)";
const NO_INPUT_DERIVATIVES: &str = "input derivatives are not used (canInterpolateInputs = false)";
const NO_OUTPUT_DERIVATIVES: &str = "output derivatives are not provided (maxOutputDerivativeOrder = 0)";

// ---- common functions --------------------------------------------------------------

/// `fmi2GetTypesPlatform`.
#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    fmi2TypesPlatform.as_ptr().cast()
}

/// `fmi2GetVersion`.
#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    fmi2Version.as_ptr().cast()
}

/// `fmi2SetDebugLogging`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    fmi_boundary!(SetDebugLogging, c, |i| i.set_debug_logging(
        loggingOn != 0,
        cstrs(categories, nCategories, "categories")
    ))
}

/// `fmi2Instantiate`: NULL on failure (logged when a logger was given).
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    instantiate(
        instanceName,
        fmuType,
        fmuGUID,
        fmuResourceLocation,
        functions,
        loggingOn,
    )
}

/// `fmi2FreeInstance`.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    free_instance(c)
}

/// `fmi2SetupExperiment`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    fmi_boundary!(SetupExperiment, c, |i| i.setup_experiment(
        (toleranceDefined != 0).then_some(tolerance),
        startTime,
        (stopTimeDefined != 0).then_some(stopTime)
    ))
}

/// `fmi2EnterInitializationMode`.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    fmi_boundary!(EnterInitializationMode, c, |i| i.enter_initialization_mode())
}

/// `fmi2ExitInitializationMode`.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    fmi_boundary!(ExitInitializationMode, c, |i| i.exit_initialization_mode())
}

/// `fmi2Terminate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    fmi_boundary!(Terminate, c, |i| i.terminate())
}

/// `fmi2Reset`.
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    fmi_boundary!(Reset, c, |i| i.reset())
}

/// `fmi2GetReal`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    fmi_boundary!(GetReal, c, |i| i
        .get_real(slice(vr, nvr, "vr"), slice_mut(value, nvr, "value")))
}

/// `fmi2GetInteger`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    fmi_boundary!(GetInteger, c, |i| i
        .get_integer(slice(vr, nvr, "vr"), slice_mut(value, nvr, "value")))
}

/// `fmi2GetBoolean`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    fmi_boundary!(GetBoolean, c, |i| i
        .get_boolean(slice(vr, nvr, "vr"), slice_mut(value, nvr, "value")))
}

/// `fmi2GetString`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    fmi_boundary!(GetString, c, |i| i
        .get_string(slice(vr, nvr, "vr"), slice_mut(value, nvr, "value")))
}

/// `fmi2SetReal`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    fmi_boundary!(SetReal, c, |i| i
        .set_real(slice(vr, nvr, "vr"), slice(value, nvr, "value")))
}

/// `fmi2SetInteger`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    fmi_boundary!(SetInteger, c, |i| i
        .set_integer(slice(vr, nvr, "vr"), slice(value, nvr, "value")))
}

/// `fmi2SetBoolean`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    fmi_boundary!(SetBoolean, c, |i| i
        .set_boolean(slice(vr, nvr, "vr"), slice(value, nvr, "value")))
}

/// `fmi2SetString`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    fmi_boundary!(SetString, c, |i| i
        .set_string(slice(vr, nvr, "vr"), cstrs(value, nvr, "value")))
}

/// `fmi2GetFMUstate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    fmi_boundary!(GetFmuState, c, |i| i.get_fmu_state(state_slot(FMUstate)))
}

/// `fmi2SetFMUstate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    fmi_boundary!(SetFmuState, c, |i| i.set_fmu_state(state_ref(FMUstate)))
}

/// `fmi2FreeFMUstate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    fmi_boundary!(FreeFmuState, c, |i| i.free_fmu_state(state_slot(FMUstate)))
}

/// `fmi2SerializedFMUstateSize`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    fmi_boundary!(SerializedFmuStateSize, c, |i| i
        .serialized_size(state_ref(FMUstate), out(size, "size")))
}

/// `fmi2SerializeFMUstate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    fmi_boundary!(SerializeFmuState, c, |i| i.serialize_fmu_state(
        state_ref(FMUstate),
        bytes_mut(serializedState, size, "serializedState")
    ))
}

/// `fmi2DeSerializeFMUstate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    fmi_boundary!(DeSerializeFmuState, c, |i| i.deserialize_fmu_state(
        bytes(serializedState, size, "serializedState"),
        state_slot(FMUstate)
    ))
}

/// `fmi2GetDirectionalDerivative` (not provided).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _vUnknown_ref: *const fmi2ValueReference,
    _nUnknown: usize,
    _vKnown_ref: *const fmi2ValueReference,
    _nKnown: usize,
    _dvKnown: *const fmi2Real,
    _dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    fmi_boundary!(GetDirectionalDerivative, c, |i| i
        .unsupported(Call::GetDirectionalDerivative, NO_DIRECTIONAL))
}

// ---- Model Exchange only: exported, always refused ---------------------------------

/// `fmi2EnterEventMode` (Model Exchange only).
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
    fmi_boundary!(EnterEventMode, c, |i| i.unsupported(Call::EnterEventMode, ""))
}

/// `fmi2NewDiscreteStates` (Model Exchange only).
#[no_mangle]
pub unsafe extern "C" fn fmi2NewDiscreteStates(
    c: fmi2Component,
    _fmi2eventInfo: *mut fmi2EventInfo,
) -> fmi2Status {
    fmi_boundary!(NewDiscreteStates, c, |i| i
        .unsupported(Call::NewDiscreteStates, ""))
}

/// `fmi2EnterContinuousTimeMode` (Model Exchange only).
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
    fmi_boundary!(EnterContinuousTimeMode, c, |i| i
        .unsupported(Call::EnterContinuousTimeMode, ""))
}

/// `fmi2CompletedIntegratorStep` (Model Exchange only).
#[no_mangle]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: fmi2Component,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    _enterEventMode: *mut fmi2Boolean,
    _terminateSimulation: *mut fmi2Boolean,
) -> fmi2Status {
    fmi_boundary!(CompletedIntegratorStep, c, |i| i
        .unsupported(Call::CompletedIntegratorStep, ""))
}

/// `fmi2SetTime` (Model Exchange only).
#[no_mangle]
pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, _time: fmi2Real) -> fmi2Status {
    fmi_boundary!(SetTime, c, |i| i.unsupported(Call::SetTime, ""))
}

/// `fmi2SetContinuousStates` (Model Exchange only).
#[no_mangle]
pub unsafe extern "C" fn fmi2SetContinuousStates(
    c: fmi2Component,
    _x: *const fmi2Real,
    _nx: usize,
) -> fmi2Status {
    fmi_boundary!(SetContinuousStates, c, |i| i
        .unsupported(Call::SetContinuousStates, ""))
}

/// `fmi2GetDerivatives` (Model Exchange only).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDerivatives(
    c: fmi2Component,
    _derivatives: *mut fmi2Real,
    _nx: usize,
) -> fmi2Status {
    fmi_boundary!(GetDerivatives, c, |i| i.unsupported(Call::GetDerivatives, ""))
}

/// `fmi2GetEventIndicators` (Model Exchange only).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetEventIndicators(
    c: fmi2Component,
    _eventIndicators: *mut fmi2Real,
    _ni: usize,
) -> fmi2Status {
    fmi_boundary!(GetEventIndicators, c, |i| i
        .unsupported(Call::GetEventIndicators, ""))
}

/// `fmi2GetContinuousStates` (Model Exchange only).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetContinuousStates(
    c: fmi2Component,
    _x: *mut fmi2Real,
    _nx: usize,
) -> fmi2Status {
    fmi_boundary!(GetContinuousStates, c, |i| i
        .unsupported(Call::GetContinuousStates, ""))
}

/// `fmi2GetNominalsOfContinuousStates` (Model Exchange only).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
    c: fmi2Component,
    _x_nominal: *mut fmi2Real,
    _nx: usize,
) -> fmi2Status {
    fmi_boundary!(GetNominalsOfContinuousStates, c, |i| i
        .unsupported(Call::GetNominalsOfContinuousStates, ""))
}

// ---- Co-Simulation ---------------------------------------------------------------

/// `fmi2SetRealInputDerivatives` (inputs are not interpolated).
#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    fmi_boundary!(SetRealInputDerivatives, c, |i| i
        .unsupported(Call::SetRealInputDerivatives, NO_INPUT_DERIVATIVES))
}

/// `fmi2GetRealOutputDerivatives` (not provided).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    fmi_boundary!(GetRealOutputDerivatives, c, |i| i
        .unsupported(Call::GetRealOutputDerivatives, NO_OUTPUT_DERIVATIVES))
}

/// `fmi2DoStep`.
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    fmi_boundary!(DoStep, c, |i| i
        .do_step(currentCommunicationPoint, communicationStepSize))
}

/// `fmi2CancelStep`.
#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    fmi_boundary!(CancelStep, c, |i| i.cancel_step())
}

/// `fmi2GetStatus`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    fmi_boundary!(GetStatus, c, |i| i.get_status(
        Call::GetStatus,
        s,
        StatusOut::Status(out(value, "value"))
    ))
}

/// `fmi2GetRealStatus`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    fmi_boundary!(GetRealStatus, c, |i| i.get_status(
        Call::GetRealStatus,
        s,
        StatusOut::Real(out(value, "value"))
    ))
}

/// `fmi2GetIntegerStatus`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    fmi_boundary!(GetIntegerStatus, c, |i| i.get_status(
        Call::GetIntegerStatus,
        s,
        StatusOut::Integer(out(value, "value"))
    ))
}

/// `fmi2GetBooleanStatus`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    fmi_boundary!(GetBooleanStatus, c, |i| i.get_status(
        Call::GetBooleanStatus,
        s,
        StatusOut::Boolean(out(value, "value"))
    ))
}

/// `fmi2GetStringStatus`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    fmi_boundary!(GetStringStatus, c, |i| i.get_status(
        Call::GetStringStatus,
        s,
        StatusOut::String(out(value, "value"))
    ))
}

// ---- the exports have exactly the standard's types ------------------------------------

const _: () = {
    let _: fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
    let _: fmi2GetVersionTYPE = Some(fmi2GetVersion);
    let _: fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);
    let _: fmi2InstantiateTYPE = Some(fmi2Instantiate);
    let _: fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);
    let _: fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);
    let _: fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);
    let _: fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);
    let _: fmi2TerminateTYPE = Some(fmi2Terminate);
    let _: fmi2ResetTYPE = Some(fmi2Reset);
    let _: fmi2GetRealTYPE = Some(fmi2GetReal);
    let _: fmi2GetIntegerTYPE = Some(fmi2GetInteger);
    let _: fmi2GetBooleanTYPE = Some(fmi2GetBoolean);
    let _: fmi2GetStringTYPE = Some(fmi2GetString);
    let _: fmi2SetRealTYPE = Some(fmi2SetReal);
    let _: fmi2SetIntegerTYPE = Some(fmi2SetInteger);
    let _: fmi2SetBooleanTYPE = Some(fmi2SetBoolean);
    let _: fmi2SetStringTYPE = Some(fmi2SetString);
    let _: fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);
    let _: fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);
    let _: fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);
    let _: fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);
    let _: fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);
    let _: fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);
    let _: fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);
    let _: fmi2EnterEventModeTYPE = Some(fmi2EnterEventMode);
    let _: fmi2NewDiscreteStatesTYPE = Some(fmi2NewDiscreteStates);
    let _: fmi2EnterContinuousTimeModeTYPE = Some(fmi2EnterContinuousTimeMode);
    let _: fmi2CompletedIntegratorStepTYPE = Some(fmi2CompletedIntegratorStep);
    let _: fmi2SetTimeTYPE = Some(fmi2SetTime);
    let _: fmi2SetContinuousStatesTYPE = Some(fmi2SetContinuousStates);
    let _: fmi2GetDerivativesTYPE = Some(fmi2GetDerivatives);
    let _: fmi2GetEventIndicatorsTYPE = Some(fmi2GetEventIndicators);
    let _: fmi2GetContinuousStatesTYPE = Some(fmi2GetContinuousStates);
    let _: fmi2GetNominalsOfContinuousStatesTYPE = Some(fmi2GetNominalsOfContinuousStates);
    let _: fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);
    let _: fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);
    let _: fmi2DoStepTYPE = Some(fmi2DoStep);
    let _: fmi2CancelStepTYPE = Some(fmi2CancelStep);
    let _: fmi2GetStatusTYPE = Some(fmi2GetStatus);
    let _: fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);
    let _: fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);
    let _: fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);
    let _: fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);
};

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi::boundary::guarded;
    use crate::fmi::logger::Status;
    use crate::fmi::model_description::guid_of_built_in;
    use crate::fmi::state::State;

    unsafe fn ready_instance() -> fmi2Component {
        let cb = fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        };
        let guid = std::ffi::CString::new(guid_of_built_in()).unwrap();
        let c = fmi2Instantiate(
            c"p".as_ptr(),
            fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2Status_fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(c), fmi2Status_fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2Status_fmi2OK);
        c
    }

    fn state(c: fmi2Component) -> State {
        // SAFETY: `c` is a live instance in these tests.
        unsafe { &*c.cast::<Instance>() }.state()
    }

    #[test]
    fn a_caught_panic_enters_error_and_never_unwinds() {
        unsafe {
            let c = ready_instance();
            assert_eq!(fmi2DoStep(c, 0.0, 0.005, 1), fmi2Status_fmi2OK);
            let s = guarded(c, Call::DoStep, |_| panic!("boom"));
            assert_eq!(s, Status::Error);
            assert_eq!(state(c), State::Error);
            // In Error: no stepping, but getters and reset work.
            assert_eq!(fmi2DoStep(c, 0.005, 0.005, 1), fmi2Status_fmi2Error);
            let (vr, mut v) = ([200u32], [0.0f64]);
            assert_eq!(fmi2GetReal(c, vr.as_ptr(), 1, v.as_mut_ptr()), fmi2Status_fmi2OK);
            assert_eq!(fmi2Reset(c), fmi2Status_fmi2OK);
            assert_eq!(state(c), State::Instantiated);
            // A panic during reset is fatal: nothing is answered any more but free.
            assert_eq!(guarded(c, Call::Reset, |_| panic!("in reset")), Status::Error);
            assert_eq!(state(c), State::Fatal);
            assert_eq!(fmi2Reset(c), fmi2Status_fmi2Error);
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2Status_fmi2Error);
            fmi2FreeInstance(c);
        }
    }

    #[test]
    fn an_fmu_state_taken_before_an_error_restores_the_run() {
        unsafe {
            let c = ready_instance();
            let mut st: fmi2FMUstate = std::ptr::null_mut();
            assert_eq!(fmi2GetFMUstate(c, &mut st), fmi2Status_fmi2OK);
            let _ = guarded(c, Call::DoStep, |_| panic!("boom"));
            assert_eq!(state(c), State::Error);
            assert_eq!(fmi2SetFMUstate(c, st), fmi2Status_fmi2OK);
            assert_eq!(state(c), State::StepComplete);
            assert_eq!(fmi2DoStep(c, 0.0, 0.005, 1), fmi2Status_fmi2OK);
            assert_eq!(fmi2FreeFMUstate(c, &mut st), fmi2Status_fmi2OK);
            fmi2FreeInstance(c);
        }
    }
}
