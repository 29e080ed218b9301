//! A small FMI 2.0 Co-Simulation host, shared by the project's tests, benchmarks and the
//! Rust master (`examples/rust_master`); generic: it knows nothing of the FMUs it hosts.
//!
//! * [`Loader`] / [`Fmu`]: unzip a `.fmu` into a temporary folder, parse its
//!   modelDescription.xml ([`ModelDescription`]: variables by name → value reference, type,
//!   causality, variability, start; GUID; modelIdentifier), load
//!   `binaries/linux64/<modelIdentifier>.so` with `libloading` and bind it with fmi-sys's
//!   `Fmi2Binding`; pythonfmu FMUs get libpython loaded globally first ([`python`]).
//! * [`Instance`]: callbacks (a logger that keeps the messages of its instance, calloc /
//!   free), typed get/set by value reference and by name, doStep, FMU state get / set /
//!   serialize / deserialize, reset / terminate / free. Calls return the FMU's status;
//!   [`Instance::check`] makes one an error that carries the FMU's log.
//!
//! ```no_run
//! let fmu = fmu_host::Fmu::load("M.fmu".as_ref()).unwrap();
//! let mut s = fmu_host::Instance::instantiate(&fmu, "m", &fmu_host::Options::new(&fmu)).unwrap();
//! assert_eq!(s.setup_experiment(0.0, None), fmu_host::OK);
//! s.enter_init();
//! s.exit_init();
//! s.step(0.01);
//! ```

mod fmu;
mod instance;
mod logger;
pub mod model_description;
pub mod python;

pub use fmi_sys::fmi2;
pub use fmu::{temp_dir, unzip, Fmu, Loader};
pub use instance::{status_name, Instance, Options};
pub use logger::{error_suffix, LogEntry};
pub use model_description::{Causality, ModelDescription, ValueType, Variability, Variable};

/// The functions of the FMI 2.0 standard's `fmi2Functions.h`: common (§2.1), Model Exchange
/// (§3.2) and Co-Simulation (§4.2). An FMU exports all of them, whatever its type.
pub const FMI2_FUNCTIONS: [&str; 44] = [
    // common
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    // Model Exchange
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
    // Co-Simulation
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// `fmi2OK`.
pub const OK: fmi2::fmi2Status = fmi2::fmi2Status_fmi2OK;
/// `fmi2Warning`.
pub const WARNING: fmi2::fmi2Status = fmi2::fmi2Status_fmi2Warning;
/// `fmi2Discard`.
pub const DISCARD: fmi2::fmi2Status = fmi2::fmi2Status_fmi2Discard;
/// `fmi2Error`.
pub const ERROR: fmi2::fmi2Status = fmi2::fmi2Status_fmi2Error;
/// `fmi2Fatal`.
pub const FATAL: fmi2::fmi2Status = fmi2::fmi2Status_fmi2Fatal;
