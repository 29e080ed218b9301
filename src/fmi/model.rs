//! The model side of an instance: everything an FMU state holds, and the FMU state itself.
//! The field order of [`Model`] is the serialized layout ([`super::snapshot`]).

use super::buffers::{Inputs, ParamValues};
use super::plan_source;
use super::state::State;
use crate::generator::Generator;
use serde::{Deserialize, Serialize};

const STATE_MAGIC: u64 = 0x4d43_436f_4d53_7461; // "MCCoMSta"

/// Everything an FMU state contains (the whole model side of an instance).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Model {
    /// Call-sequence state.
    pub(super) state: State,
    /// Parameters as set (FMI units).
    pub(super) params: ParamValues,
    /// Value of the `plan` parameter.
    pub(super) plan: String,
    /// Inputs as set (FMI units).
    pub(super) inputs: Inputs,
    /// `startTime` of `fmi2SetupExperiment`.
    pub(super) start_time: f64,
    /// `stopTime` of `fmi2SetupExperiment`.
    pub(super) stop_time: Option<f64>,
    /// Instance (communication) time.
    pub(super) time: f64,
    /// Control cycles done since initialization.
    pub(super) cycle: u64,
    /// The generator (built at `fmi2ExitInitializationMode`, or earlier for outputs).
    pub(super) generator: Option<Generator>,
    /// Parameters or plan changed since `generator` was built (before initialization ends).
    pub(super) stale: bool,
    /// `fmi2LastSuccessfulTime`.
    pub(super) last_successful_time: f64,
    /// `fmi2Terminated`.
    pub(super) terminate_requested: bool,
}

impl Model {
    /// A model with every variable at its start value (state Instantiated).
    pub fn initial() -> Model {
        Model {
            state: State::Instantiated,
            params: ParamValues::initial(),
            plan: plan_source::START.to_string(),
            inputs: Inputs::default(),
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            cycle: 0,
            generator: None,
            stale: true,
            last_successful_time: 0.0,
            terminate_requested: false,
        }
    }

    /// The generator, if built.
    pub fn generator(&self) -> Option<&Generator> {
        self.generator.as_ref()
    }

    /// Check a model decoded from a serialized FMU state is one this FMU can be in (the
    /// frame's CRC only catches damage after framing): a call-sequence state the FMU enters
    /// by itself, a generator exactly where the state needs one and consistent
    /// ([`Generator::check_restored`]), every real finite, the parameter buffer valid, the
    /// output inside the physical envelope ([`Output::outside_envelope`]), and one cycle
    /// on a copy that steps without an error or a panic to a finite generator whose output
    /// is inside the envelope and below [`MAX_OUTPUT_MAGNITUDE`]. The error names what is
    /// wrong.
    ///
    /// [`Output::outside_envelope`]: crate::generator::Output::outside_envelope
    pub fn check_restored(&self) -> Result<(), String> {
        use State::*;
        if !matches!(
            self.state,
            Instantiated | InitializationMode | StepComplete | StepFailed | Terminated | Error
        ) {
            return Err(format!(
                "the state is in call-sequence state {:?}, which this FMU never saves",
                self.state
            ));
        }
        let needs_generator = matches!(self.state, StepComplete | StepFailed | Terminated);
        if needs_generator && self.generator.is_none() {
            return Err(format!("the state is in {:?} but holds no generator", self.state));
        }
        if let Some(field) = crate::generator::first_non_finite(self) {
            return Err(format!("field `{field}` is not finite"));
        }
        self.params
            .to_params()
            .map_err(|e| format!("its parameters are invalid: {e}"))?;
        if let Some(g) = &self.generator {
            g.check_restored()
                .map_err(|e| format!("its generator is inconsistent: {e}"))?;
            let min_h = g.params().min_pendulum_height;
            if let Some(why) = g.output().outside_envelope(min_h) {
                return Err(format!("its output is not physical: {why}"));
            }
            let mut trial = g.clone();
            let input = crate::generator::StepInput::default();
            let stepped =
                std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| trial.step(&input).map(|_| ())));
            match stepped {
                Ok(Ok(())) => {}
                Ok(Err(e)) => return Err(format!("its generator does not step: {e}")),
                Err(_) => return Err("its generator does not step (internal inconsistency)".to_string()),
            }
            // The whole stepped generator, not only its output: a state that steps into a
            // non-finite field could not be saved again.
            if let Some(field) = crate::generator::first_non_finite(&trial) {
                return Err(format!("its generator steps to a non-finite value `{field}`"));
            }
            // Forged magnitudes that are still finite grow to infinity within a few cycles; no
            // output of an accepted plan and input comes near 1e9 (positions ≤ 1000 m, times
            // ≤ 3.6e7 s, forces of the order of m·g ≤ 3e4 N).
            if let Some(why) = trial.output().outside_envelope(min_h) {
                return Err(format!(
                    "its generator steps to an output that is not physical: {why}"
                ));
            }
            if let Some(field) = crate::generator::first_real_beyond(trial.output(), MAX_OUTPUT_MAGNITUDE) {
                return Err(format!(
                    "its generator steps to an output `{field}` beyond {MAX_OUTPUT_MAGNITUDE:e} (SI units)"
                ));
            }
        }
        Ok(())
    }
}

/// Largest magnitude of any output of a restored generator after its trial cycle (SI units).
pub const MAX_OUTPUT_MAGNITUDE: f64 = 1e9;

/// An FMU state (`fmi2FMUstate` points to one); `repr(C)`: the tag is the first word.
#[derive(Clone, Debug)]
#[repr(C)]
pub struct FmuState {
    pub(super) magic: u64,
    model: Model,
}

impl FmuState {
    /// A snapshot holding `model`.
    pub fn new(model: Model) -> FmuState {
        FmuState {
            magic: STATE_MAGIC,
            model,
        }
    }

    /// `Err` (the log message) unless this is an FMU state of this FMU.
    pub fn check(&self) -> Result<(), String> {
        if self.magic == STATE_MAGIC {
            Ok(())
        } else {
            Err("argument `FMUstate` is not an FMU state of this FMU".to_string())
        }
    }

    /// The snapshot's model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Overwrite the snapshot's model.
    pub fn set_model(&mut self, model: &Model) {
        self.model.clone_from(model);
    }
}
