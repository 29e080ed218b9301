//! The FMI 2.0 Co-Simulation call-sequence state machine as data: one allowed-state mask
//! per FMI function ([`Call::allowed`]), checked in one place ([`check`]).
//!
//! The masks follow the state table of the FMI 2.0 standard, section 4.2.4. Model-Exchange
//! functions have an empty mask: they are exported but always refused.

use serde::{Deserialize, Serialize};
use std::fmt;

/// Call-sequence state of an instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum State {
    /// After `fmi2Instantiate` or `fmi2Reset`.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode,
    /// Ready for `fmi2DoStep`.
    StepComplete,
    /// Asynchronous step running (never entered: this FMU steps synchronously).
    StepInProgress,
    /// `fmi2DoStep` returned `fmi2Discard`.
    StepFailed,
    /// Asynchronous step canceled (never entered).
    StepCanceled,
    /// After `fmi2Terminate`.
    Terminated,
    /// After an internal failure (caught panic): only get, FMU-state, reset and free calls.
    Error,
    /// Unrecoverable: nothing but `fmi2FreeInstance` is answered.
    Fatal,
}

impl State {
    /// All states.
    pub const ALL: [State; 9] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepInProgress,
        State::StepFailed,
        State::StepCanceled,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];

    const fn bit(self) -> u16 {
        1 << self as u16
    }
}

impl fmt::Display for State {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::StepComplete => "StepComplete",
            State::StepInProgress => "StepInProgress",
            State::StepFailed => "StepFailed",
            State::StepCanceled => "StepCanceled",
            State::Terminated => "Terminated",
            State::Error => "Error",
            State::Fatal => "Fatal",
        })
    }
}

/// A set of states.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Mask(u16);

impl Mask {
    /// No state.
    pub const NONE: Mask = Mask(0);

    const fn of(states: &[State]) -> Mask {
        let mut m = 0;
        let mut i = 0;
        while i < states.len() {
            m |= states[i].bit();
            i += 1;
        }
        Mask(m)
    }

    /// Whether `s` is in the set.
    pub const fn contains(self, s: State) -> bool {
        self.0 & s.bit() != 0
    }
}

impl fmt::Display for Mask {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut first = true;
        for s in State::ALL {
            if self.contains(s) {
                if !first {
                    f.write_str(", ")?;
                }
                write!(f, "{s}")?;
                first = false;
            }
        }
        if first {
            f.write_str("none")?;
        }
        Ok(())
    }
}

use State::*;

const ANY_BUT_FATAL: Mask = Mask::of(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
const FREE_RESET: Mask = Mask::of(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
const GETTERS: Mask = Mask::of(&[
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
const SETTERS: Mask = Mask::of(&[Instantiated, InitializationMode, StepComplete]);
const STATUS: Mask = Mask::of(&[StepComplete, StepInProgress, StepFailed, Terminated]);

macro_rules! calls {
    ($($(#[$doc:meta])* $variant:ident = $name:literal, $mask:expr;)*) => {
        /// Every instance-based FMI 2.0 function.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum Call {
            $($(#[$doc])* $variant,)*
        }

        impl Call {
            /// All calls.
            pub const ALL: &'static [Call] = &[$(Call::$variant,)*];

            /// The C function name.
            pub const fn name(self) -> &'static str {
                match self {
                    $(Call::$variant => $name,)*
                }
            }

            /// States in which the call is allowed.
            pub const fn allowed(self) -> Mask {
                match self {
                    $(Call::$variant => $mask,)*
                }
            }
        }
    };
}

calls! {
    /// `fmi2SetDebugLogging`.
    SetDebugLogging = "fmi2SetDebugLogging", ANY_BUT_FATAL;
    /// `fmi2FreeInstance`.
    FreeInstance = "fmi2FreeInstance", FREE_RESET;
    /// `fmi2SetupExperiment`.
    SetupExperiment = "fmi2SetupExperiment", Mask::of(&[Instantiated]);
    /// `fmi2EnterInitializationMode`.
    EnterInitializationMode = "fmi2EnterInitializationMode", Mask::of(&[Instantiated]);
    /// `fmi2ExitInitializationMode`.
    ExitInitializationMode = "fmi2ExitInitializationMode", Mask::of(&[InitializationMode]);
    /// `fmi2Terminate`.
    Terminate = "fmi2Terminate", Mask::of(&[StepComplete, StepFailed]);
    /// `fmi2Reset`.
    Reset = "fmi2Reset", FREE_RESET;
    /// `fmi2GetReal`.
    GetReal = "fmi2GetReal", GETTERS;
    /// `fmi2GetInteger`.
    GetInteger = "fmi2GetInteger", GETTERS;
    /// `fmi2GetBoolean`.
    GetBoolean = "fmi2GetBoolean", GETTERS;
    /// `fmi2GetString`.
    GetString = "fmi2GetString", GETTERS;
    /// `fmi2SetReal`.
    SetReal = "fmi2SetReal", SETTERS;
    /// `fmi2SetInteger`.
    SetInteger = "fmi2SetInteger", SETTERS;
    /// `fmi2SetBoolean`.
    SetBoolean = "fmi2SetBoolean", SETTERS;
    /// `fmi2SetString`.
    SetString = "fmi2SetString", SETTERS;
    /// `fmi2GetFMUstate`.
    GetFmuState = "fmi2GetFMUstate", FREE_RESET;
    /// `fmi2SetFMUstate`.
    SetFmuState = "fmi2SetFMUstate", FREE_RESET;
    /// `fmi2FreeFMUstate`.
    FreeFmuState = "fmi2FreeFMUstate", FREE_RESET;
    /// `fmi2SerializedFMUstateSize`.
    SerializedFmuStateSize = "fmi2SerializedFMUstateSize", FREE_RESET;
    /// `fmi2SerializeFMUstate`.
    SerializeFmuState = "fmi2SerializeFMUstate", FREE_RESET;
    /// `fmi2DeSerializeFMUstate`.
    DeSerializeFmuState = "fmi2DeSerializeFMUstate", FREE_RESET;
    /// `fmi2GetDirectionalDerivative` (not provided: refused with a message where allowed).
    GetDirectionalDerivative = "fmi2GetDirectionalDerivative", GETTERS;
    /// `fmi2SetRealInputDerivatives` (inputs are not interpolated: refused where allowed).
    SetRealInputDerivatives = "fmi2SetRealInputDerivatives", SETTERS;
    /// `fmi2GetRealOutputDerivatives` (order 0 only: refused where allowed).
    GetRealOutputDerivatives = "fmi2GetRealOutputDerivatives",
        Mask::of(&[StepComplete, StepFailed, StepCanceled, Terminated, Error]);
    /// `fmi2DoStep`.
    DoStep = "fmi2DoStep", Mask::of(&[StepComplete]);
    /// `fmi2CancelStep` (only after an asynchronous step, which never happens).
    CancelStep = "fmi2CancelStep", Mask::of(&[StepInProgress]);
    /// `fmi2GetStatus`.
    GetStatus = "fmi2GetStatus", STATUS;
    /// `fmi2GetRealStatus`.
    GetRealStatus = "fmi2GetRealStatus", STATUS;
    /// `fmi2GetIntegerStatus`.
    GetIntegerStatus = "fmi2GetIntegerStatus", STATUS;
    /// `fmi2GetBooleanStatus`.
    GetBooleanStatus = "fmi2GetBooleanStatus", STATUS;
    /// `fmi2GetStringStatus`.
    GetStringStatus = "fmi2GetStringStatus", STATUS;
    /// `fmi2EnterEventMode` (Model Exchange only).
    EnterEventMode = "fmi2EnterEventMode", Mask::NONE;
    /// `fmi2NewDiscreteStates` (Model Exchange only).
    NewDiscreteStates = "fmi2NewDiscreteStates", Mask::NONE;
    /// `fmi2EnterContinuousTimeMode` (Model Exchange only).
    EnterContinuousTimeMode = "fmi2EnterContinuousTimeMode", Mask::NONE;
    /// `fmi2CompletedIntegratorStep` (Model Exchange only).
    CompletedIntegratorStep = "fmi2CompletedIntegratorStep", Mask::NONE;
    /// `fmi2SetTime` (Model Exchange only).
    SetTime = "fmi2SetTime", Mask::NONE;
    /// `fmi2SetContinuousStates` (Model Exchange only).
    SetContinuousStates = "fmi2SetContinuousStates", Mask::NONE;
    /// `fmi2GetDerivatives` (Model Exchange only).
    GetDerivatives = "fmi2GetDerivatives", Mask::NONE;
    /// `fmi2GetEventIndicators` (Model Exchange only).
    GetEventIndicators = "fmi2GetEventIndicators", Mask::NONE;
    /// `fmi2GetContinuousStates` (Model Exchange only).
    GetContinuousStates = "fmi2GetContinuousStates", Mask::NONE;
    /// `fmi2GetNominalsOfContinuousStates` (Model Exchange only).
    GetNominalsOfContinuousStates = "fmi2GetNominalsOfContinuousStates", Mask::NONE;
}

impl Call {
    /// Whether this is a Model-Exchange-only function.
    pub const fn model_exchange_only(self) -> bool {
        self.allowed().0 == 0
    }
}

/// Check that `call` is legal in `state`; `Err` is the message to log.
pub fn check(call: Call, state: State) -> Result<(), String> {
    if call.model_exchange_only() {
        return Err(format!(
            "{}: this is a Model Exchange function; this FMU implements Co-Simulation only",
            call.name()
        ));
    }
    if call.allowed().contains(state) {
        Ok(())
    } else {
        Err(format!(
            "{}: illegal call sequence: not allowed in state {state} (allowed in: {})",
            call.name(),
            call.allowed()
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn masks_follow_the_standard_table() {
        assert!(check(Call::DoStep, StepComplete).is_ok());
        for s in [
            Instantiated,
            InitializationMode,
            StepFailed,
            Terminated,
            Error,
            Fatal,
        ] {
            let e = check(Call::DoStep, s).unwrap_err();
            assert!(e.contains("fmi2DoStep") && e.contains(&s.to_string()), "{e}");
        }
        // Getters: not before initialization mode.
        assert!(check(Call::GetReal, Instantiated).is_err());
        assert!(check(Call::GetReal, InitializationMode).is_ok());
        assert!(check(Call::GetReal, Error).is_ok());
        // After Discard only get/status/terminate/reset/free (and FMU state).
        assert!(check(Call::SetReal, StepFailed).is_err());
        assert!(check(Call::Terminate, StepFailed).is_ok());
        // Nothing after Fatal.
        for c in Call::ALL {
            assert!(check(*c, Fatal).is_err(), "{}", c.name());
        }
        assert!(check(Call::SetTime, StepComplete)
            .unwrap_err()
            .contains("Model Exchange"));
    }

    #[test]
    fn names_are_unique() {
        let mut names: Vec<_> = Call::ALL.iter().map(|c| c.name()).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), Call::ALL.len());
    }
}
