//! The FMI 2.0 Co-Simulation FMU around the generator core.
//!
//! Layers, each module using only the ones below it (no import circle):
//!
//! * [`functions`]: every function of `fmi2Functions.h`, exported with its C name and the
//!   `fmi-sys` types; raw pointers become checked arguments ([`args`]). Each body is one
//!   `fmi_boundary!` around one call into [`instance::Instance`].
//! * [`boundary`]: the panic boundary (null-checked instance, call-sequence check,
//!   `catch_unwind`).
//! * [`instance`]: the safe instance: lifecycle, get/set, `fmi2DoStep`, FMU states.
//! * Helpers of the instance: [`model`] (what an FMU state holds), [`snapshot`] (serialized
//!   FMU states as pure `encode`/`decode`), [`plan_source`] (the `plan` value and the
//!   resource directory), [`errors`] (the core's errors in FMI names),
//!   [`model_description`] (`modelDescription.xml`, `documentation/index.html`, GUID).
//! * [`variables`]: THE variable table, one row per variable with its binding; [`buffers`]
//!   (parameter and input buffers the bindings address); [`encoding`] (integer codes of
//!   core enums).
//! * [`state`] (the call-sequence table), [`logger`], [`constants`].

#![warn(missing_docs)]

pub use constants::MODEL_IDENTIFIER;
pub use encoding::qp_status_code;

/// The panic boundary of every exported FMI function that takes an instance.
///
/// `fmi_boundary!(Call, c, |inst| body)` checks that `c` is a non-NULL pointer to a live
/// [`instance::Instance`] and that `Call` is legal in its state, runs `body` (a
/// [`logger::Status`]) with `inst: &mut Instance` inside `catch_unwind`, and returns the C
/// status. NULL or foreign `c` gives `fmi2Error` (there is no logger to tell); an illegal
/// call is logged and refused; a caught panic is logged and puts the instance into the
/// `Error` state; nothing ever unwinds into C.
macro_rules! fmi_boundary {
    ($call:ident, $c:expr, |$inst:ident| $body:expr) => {
        $crate::fmi::boundary::guarded($c, $crate::fmi::state::Call::$call, |$inst| $body).raw()
    };
}

pub mod args;
pub mod boundary;
pub mod buffers;
pub mod constants;
pub mod diagnostics;
pub mod encoding;
pub mod errors;
pub mod functions;
pub mod instance;
pub mod logger;
pub mod model;
pub mod model_description;
pub mod plan_source;
pub mod snapshot;
pub mod state;
pub mod variables;
