//! The arguments of the FMI functions as `functions` hands them to the instance:
//! raw pointers turned into checked Rust values ([`Arg`]).

use super::constants::MAX_NVR;
use fmi_sys::fmi2;
use std::ffi::CStr;
use std::fmt;

/// A bad pointer/length argument detected by the FFI layer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArgError {
    /// The named argument is NULL although its length is not zero.
    Null(&'static str),
    /// The named length is implausibly large.
    TooLong(&'static str, usize),
}

impl fmt::Display for ArgError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ArgError::Null(name) => write!(f, "argument `{name}` is NULL"),
            ArgError::TooLong(name, n) => write!(
                f,
                "argument `{name}` = {n} exceeds {MAX_NVR} (corrupted argument?)"
            ),
        }
    }
}

/// An argument as checked by the FFI layer.
pub type Arg<T> = Result<T, ArgError>;

/// Arguments of `fmi2Instantiate` after the FFI layer read them.
pub struct InstantiateArgs<'a> {
    /// `instanceName`.
    pub instance_name: Option<&'a CStr>,
    /// `fmuType`.
    pub fmu_type: fmi2::fmi2Type,
    /// `fmuGUID`.
    pub guid: Option<&'a CStr>,
    /// `fmuResourceLocation`.
    pub resource_location: Option<&'a CStr>,
    /// `functions->logger`.
    pub logger: fmi2::fmi2CallbackLogger,
    /// `functions->componentEnvironment`.
    pub environment: fmi2::fmi2ComponentEnvironment,
    /// `loggingOn`.
    pub logging_on: bool,
}

/// Where a `fmi2Get*Status` call writes its value.
pub enum StatusOut<'a> {
    /// `fmi2GetStatus`.
    Status(Arg<&'a mut fmi2::fmi2Status>),
    /// `fmi2GetRealStatus`.
    Real(Arg<&'a mut f64>),
    /// `fmi2GetIntegerStatus`.
    Integer(Arg<&'a mut i32>),
    /// `fmi2GetBooleanStatus`.
    Boolean(Arg<&'a mut fmi2::fmi2Boolean>),
    /// `fmi2GetStringStatus`.
    String(Arg<&'a mut fmi2::fmi2String>),
}
