//! The FMI 2.0 Co-Simulation FMU around the generator core.
//!
//! * [`functions`]: every function of `fmi2Functions.h`, exported with its C name and the
//!   `fmi-sys` types. Each body is one `fmi_boundary!` (panic boundary + null-checked
//!   instance deref) around one call into [`instance::Instance`].
//! * [`state`]: the call-sequence state machine as data (one allowed-state mask per call).
//! * [`instance`]: the safe instance (buffers, generator, FMU states).
//! * [`logger`]: logging through the master's callback only.
//! * [`encoding`]: integer codes of core enums for Integer outputs.
//! * [`variables`]: THE variable table; [`model_description`] generates
//!   `modelDescription.xml`, `documentation/index.html` and the GUID from it.

#![warn(missing_docs)]

pub use encoding::qp_status_code;

/// The FMI `modelIdentifier` (and the name of the shared library in the FMU).
pub const MODEL_IDENTIFIER: &str = "MultiContactCoM";

/// The panic boundary of every exported FMI function that takes an instance.
///
/// `fmi_boundary!(Call, c, |inst| body)` checks that `c` is a non-NULL pointer to a live
/// [`instance::Instance`], runs `body` (a [`logger::Status`]) with `inst: &mut Instance`
/// inside `catch_unwind`, and returns the C status. NULL or foreign `c` gives `fmi2Error`
/// (there is no logger to tell); a caught panic is logged and puts the instance into the
/// `Error` state; nothing ever unwinds into C.
macro_rules! fmi_boundary {
    ($call:ident, $c:expr, |$inst:ident| $body:expr) => {
        $crate::fmi::functions::guarded($c, $crate::fmi::state::Call::$call, |$inst| $body).raw()
    };
}

pub mod encoding;
pub mod functions;
pub mod instance;
pub mod logger;
pub mod model_description;
pub mod state;
pub mod variables;
