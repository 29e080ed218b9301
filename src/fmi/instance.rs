//! The safe FMU instance: lifecycle, get/set through the variable rows, `fmi2DoStep` and
//! the FMU-state calls. Every FMI function of `functions` is one call into a
//! method here, made by the boundary (`boundary::guarded`) only after the
//! call-sequence check ([`Instance::enter`]) passed.
//!
//! The helpers sit below: [`super::variables`] (the rows and their bindings),
//! [`super::buffers`] (parameter and input buffers), [`super::model`] (what an FMU state
//! holds), [`super::snapshot`] (serialized states), [`super::plan_source`] (the `plan`
//! value and the resource directory) and [`super::errors`] (core errors in FMI names).
//!
//! # Error policy
//!
//! * A refused call (illegal call sequence, NULL or implausible argument, unknown value
//!   reference, wrong type, non-finite input, rejected parameter or plan, communication
//!   point mismatch, non-positive step) returns `fmi2Error`, logs the call, the cause and
//!   the state, and changes nothing: the call-sequence state and the model stay as they
//!   were (a master that wants to continue may; the standard's recovery path via
//!   `fmi2SetFMUstate`/`fmi2Reset` works as well). Parameters and inputs are checked by
//!   the core: the parameters when the generator is built or changed, the inputs by the
//!   first control cycle of a step (`Generator::step` refuses before it changes anything).
//! * A failure inside a control cycle after some cycles of the step were done returns
//!   `fmi2Discard` and enters `StepFailed` (`fmi2LastSuccessfulTime` tells how far it got).
//! * A caught panic enters `Error` (`Fatal` if it happened in `fmi2Reset`).
//!
//! # Time
//!
//! Control cycles run on the grid `startTime + k·dt`. `fmi2DoStep(t, h)` runs every cycle
//! whose grid point lies in `(t, t + h]` (within 10⁻⁶·dt), with the inputs held constant
//! over the step; between cycles the outputs hold the values of the last cycle at or
//! before the communication point. `t` must equal the instance time within
//! [`TIME_TOLERANCE`]·dt.

use super::args::{Arg, ArgError, InstantiateArgs, StatusOut};
use super::buffers::{Inputs, ParamValues};
use super::constants::{GRID_TOLERANCE, MAX_COMMUNICATION_STEP, MAX_CYCLES_PER_STEP, TIME_TOLERANCE};
use super::diagnostics::{Diagnostics, Warnings};
use super::errors;
use super::logger::{echo, Category, Logger, Status};
use super::model::{FmuState, Model};
use super::model_description;
use super::plan_source;
use super::snapshot;
use super::state::{self, Call, State};
use super::variables::{Binding, Causality, Table, VarType, Variability, Variable};
use crate::generator::plan::Plan;
use crate::generator::{CommandMode, Generator, Output, StepError};
use fmi_sys::fmi2;
use std::ffi::{CStr, CString};
use std::fmt;
use std::path::PathBuf;
use std::time::Instant;

const INSTANCE_MAGIC: u64 = 0x4d43_436f_4d49_6e73; // "MCCoMIns"

/// One FMU instance. `repr(C)` keeps the tag `magic` in the first word, so that a foreign
/// pointer is refused by reading that word only (however large the model grows).
#[repr(C)]
pub struct Instance {
    magic: u64,
    logger: Logger,
    name: String,
    resources: Option<PathBuf>,
    table: &'static Table,
    model: Model,
    strings: Vec<CString>,
    /// Wall-clock compute times: the instance's own, never part of an FMU state.
    diagnostics: Diagnostics,
    /// What has been warned about (each warning is logged once per occasion).
    warnings: Warnings,
}

impl fmt::Debug for Instance {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Instance")
            .field("name", &self.name)
            .field("state", &self.model.state)
            .finish()
    }
}

impl Instance {
    /// `fmi2Instantiate`: `None` after logging why (when a logger was given).
    pub fn new(args: InstantiateArgs<'_>) -> Option<Box<Instance>> {
        let name = args.instance_name.map(|n| n.to_string_lossy().into_owned());
        let logger = Logger::new(
            args.logger,
            args.environment,
            name.as_deref().unwrap_or("?"),
            args.logging_on,
        );
        let Some(name) = name else {
            logger.error("fmi2Instantiate: argument `instanceName` is NULL");
            return None;
        };
        if args.fmu_type != fmi2::fmi2Type_fmi2CoSimulation {
            logger.error(&format!(
                "fmi2Instantiate: fmuType = {} is not fmi2CoSimulation ({}): this FMU implements Co-Simulation only",
                args.fmu_type as i32,
                fmi2::fmi2Type_fmi2CoSimulation
            ));
            return None;
        }
        let table = Table::get();
        let guid = model_description::guid_of_built_in();
        match args.guid {
            None => {
                logger.error("fmi2Instantiate: argument `fmuGUID` is NULL");
                return None;
            }
            Some(g) if g.to_bytes() != guid.as_bytes() => {
                logger.error(&format!(
                    "fmi2Instantiate: fmuGUID `{}` does not match this binary's GUID `{guid}` (modelDescription.xml and binary from different builds?)",
                    echo(&g.to_string_lossy())
                ));
                return None;
            }
            Some(_) => {}
        }
        let resources = match args.resource_location.map(|r| r.to_string_lossy().into_owned()) {
            None => {
                logger.warning("fmi2Instantiate: fmuResourceLocation is NULL; the built-in copy of the default plan will be used");
                None
            }
            Some(uri) => {
                let dir = plan_source::resource_dir(&uri);
                if dir.is_none() {
                    logger.warning(&format!(
                        "fmi2Instantiate: fmuResourceLocation `{}` is not a local file: URI (file:///path or file://localhost/path); the built-in copy of the default plan will be used",
                        echo(&uri)
                    ));
                }
                dir
            }
        };
        let inst = Instance {
            magic: INSTANCE_MAGIC,
            logger,
            name,
            resources,
            table,
            model: Model::initial(),
            strings: Vec::new(),
            diagnostics: Diagnostics::default(),
            warnings: Warnings::default(),
        };
        inst.logger
            .event(|| format!("fmi2Instantiate: instance `{}` created (GUID {guid})", inst.name));
        Some(Box::new(inst))
    }

    /// Whether this looks like a live instance (guards against foreign pointers).
    pub fn is_valid(&self) -> bool {
        self.magic == INSTANCE_MAGIC
    }

    /// The call-sequence state.
    pub fn state(&self) -> State {
        self.model.state
    }

    /// The model (for tests and tools).
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The instance name.
    pub fn name(&self) -> &str {
        &self.name
    }

    fn fail(&self, call: Call, message: impl fmt::Display) -> Status {
        self.logger.error(&format!(
            "{}: {message} (state {})",
            call.name(),
            self.model.state
        ));
        Status::Error
    }

    /// The one place where the call-sequence rules are checked (the boundary calls it
    /// before every method below); `Err` is the status to return, already logged.
    pub fn enter(&self, call: Call) -> Result<(), Status> {
        match state::check(call, self.model.state) {
            Ok(()) => {
                self.logger
                    .trace(|| format!("{} (state {})", call.name(), self.model.state));
                Ok(())
            }
            Err(msg) => {
                self.logger.error(&msg);
                Err(Status::Error)
            }
        }
    }

    /// Record a caught panic: log it and enter `Error` (`Fatal` when it happened in reset).
    pub fn on_panic(&mut self, call: Call, payload: &(dyn std::any::Any + Send)) {
        let msg = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".to_string());
        let next = if call == Call::Reset {
            State::Fatal
        } else {
            State::Error
        };
        self.model.state = next;
        self.logger.log(
            if next == State::Fatal { Status::Fatal } else { Status::Error },
            Category::StatusError,
            &format!(
                "{}: internal error (caught panic: {msg}); the instance is now in state {next}: restore an FMU state, or call fmi2Reset or fmi2FreeInstance",
                call.name()
            ),
        );
    }

    // ---- lifecycle -----------------------------------------------------------------

    /// `fmi2SetDebugLogging`.
    pub fn set_debug_logging(&mut self, on: bool, categories: Arg<Vec<Option<&CStr>>>) -> Status {
        let call = Call::SetDebugLogging;
        let cats = match categories {
            Ok(c) => c,
            Err(e) => return self.fail(call, e),
        };
        let mut list = Vec::with_capacity(cats.len());
        for (i, c) in cats.into_iter().enumerate() {
            match c {
                Some(c) => list.push(c),
                None => return self.fail(call, format!("argument `categories[{i}]` is NULL")),
            }
        }
        match self.logger.set_debug_logging(on, &list) {
            Ok(()) => Status::Ok,
            Err(msg) => {
                self.logger.error(&msg);
                Status::Error
            }
        }
    }

    /// `fmi2SetupExperiment` (the tolerance is ignored: the generator has a fixed grid; a
    /// tolerance that is not a positive number is reported with a warning).
    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Status {
        let call = Call::SetupExperiment;
        if !start.is_finite() {
            return self.fail(call, format!("startTime = {start:?} is not finite"));
        }
        if let Some(t) = stop {
            if !t.is_finite() || t < start {
                return self.fail(
                    call,
                    format!("stopTime = {t:?} must be finite and >= startTime = {start:?}"),
                );
            }
        }
        if let Some(tol) = tolerance {
            if !(tol.is_finite() && tol > 0.0) {
                self.logger.warning_with(|| {
                    format!(
                        "fmi2SetupExperiment: tolerance = {tol:?} is not a positive number; ignored (the generator runs on \
                         its fixed control grid and uses no tolerance)"
                    )
                });
            }
        }
        self.model.start_time = start;
        self.model.stop_time = stop;
        self.model.time = start;
        Status::Ok
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Status {
        self.model.state = State::InitializationMode;
        Status::Ok
    }

    /// `fmi2ExitInitializationMode`: builds the generator from the parameters and plan.
    pub fn exit_initialization_mode(&mut self) -> Status {
        if let Err(msg) = self.ensure_generator() {
            return self.fail(Call::ExitInitializationMode, msg);
        }
        let m = &mut self.model;
        m.state = State::StepComplete;
        m.time = m.start_time;
        m.last_successful_time = m.start_time;
        m.cycle = 0;
        let phases = m.generator.as_ref().map_or(0, |g| g.plan().phases.len());
        self.logger.event(|| {
            format!(
                "fmi2ExitInitializationMode: generator ready, plan of {phases} phases, t = {:?} s",
                self.model.time
            )
        });
        Status::Ok
    }

    /// Build the generator if parameters or plan changed since the last build.
    fn ensure_generator(&mut self) -> Result<(), String> {
        if self.model.generator.is_some() && !self.model.stale {
            return Ok(());
        }
        let params = self
            .model
            .params
            .to_params()
            .map_err(|e| errors::param_error(self.table, &e))?;
        let (plan, source) = self.load_plan(&self.model.plan)?;
        let g = Generator::new(params, plan).map_err(|e| errors::generator_error(self.table, &e, &source))?;
        self.model.generator = Some(g);
        self.model.stale = false;
        Ok(())
    }

    /// The plan a value of `plan` names, and where it came from.
    fn load_plan(&self, value: &str) -> Result<(Plan, String), String> {
        plan_source::load(value, self.resources.as_deref(), self.table.plan_name())
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Status {
        self.model.state = State::Terminated;
        self.logger
            .event(|| format!("fmi2Terminate at t = {:?} s", self.model.time));
        Status::Ok
    }

    /// `fmi2Reset`: every variable back to its start value, state Instantiated.
    pub fn reset(&mut self) -> Status {
        self.model = Model::initial();
        self.diagnostics = Diagnostics::default();
        self.warnings = Warnings::default();
        self.logger
            .event(|| "fmi2Reset: back to state Instantiated".to_string());
        Status::Ok
    }

    /// `fmi2FreeInstance` (the FFI layer frees in any case; it calls this without the
    /// boundary, so the call sequence is checked here, for the log only).
    pub fn free_instance(&mut self) {
        let _ = self.enter(Call::FreeInstance);
        self.magic = 0;
    }

    // ---- get -----------------------------------------------------------------------

    /// The variable of value reference `r`, which must exist and be of type `ty`.
    fn lookup(&self, call: Call, r: u32, ty: VarType) -> Result<&'static Variable, Status> {
        let Some(v) = self.table.by_vr(r) else {
            return Err(self.fail(call, format!("unknown value reference {r}")));
        };
        if v.ty != ty {
            let msg = format!(
                "value reference {r} is {} variable `{}`, not {}",
                v.ty.xml(),
                v.name,
                ty.xml()
            );
            return Err(self.fail(call, msg));
        }
        Ok(v)
    }

    /// Resolve value references for a getter: checks existence and type, and builds the
    /// generator when outputs are asked for during initialization.
    fn resolve_get(&mut self, call: Call, vr: &[u32], ty: VarType) -> Result<(), Status> {
        let mut wants_output = false;
        for &r in vr {
            let v = self.lookup(call, r, ty)?;
            wants_output |= v.causality == Causality::Output;
        }
        if wants_output {
            if self.model.state == State::InitializationMode {
                if let Err(msg) = self.ensure_generator() {
                    return Err(self.fail(call, format!("outputs cannot be computed: {msg}")));
                }
            } else if self.model.generator.is_none() {
                return Err(self.fail(call, "outputs are not available: the generator was never built"));
            }
        }
        Ok(())
    }

    fn output(&self) -> Option<&Output> {
        self.model.generator.as_ref().map(|g| g.output())
    }

    /// Write the value of every variable in `vr` (resolved to type `ty`) to `values`;
    /// `read` gets copies of the buffers (bindings address them mutably), the generator's
    /// output and the compute time.
    fn get_values<T>(
        &mut self,
        call: Call,
        ty: VarType,
        vr: Arg<&[u32]>,
        values: Arg<&mut [T]>,
        read: impl Fn(&mut Reader<'_>, &Variable) -> T,
    ) -> Status {
        let (vr, values) = match (vr, values) {
            (Ok(v), Ok(x)) => (v, x),
            (Err(e), _) | (_, Err(e)) => return self.fail(call, e),
        };
        if let Err(s) = self.resolve_get(call, vr, ty) {
            return s;
        }
        let mut reader = Reader {
            params: self.model.params,
            inputs: self.model.inputs,
            output: self.output(),
            diagnostics: self.diagnostics,
        };
        for (r, out) in vr.iter().zip(values.iter_mut()) {
            if let Some(v) = self.table.by_vr(*r) {
                *out = read(&mut reader, v);
            }
        }
        Status::Ok
    }

    /// `fmi2GetReal`.
    pub fn get_real(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [f64]>) -> Status {
        self.get_values(Call::GetReal, VarType::Real, vr, values, |r, v| {
            match v.binding {
                Binding::RealParam(slot) => *slot(&mut r.params, v.at),
                Binding::RealInput(slot) => *slot(&mut r.inputs, v.at),
                Binding::RealOutput(get) => r.output.map_or(0.0, |o| get(o, v.at)),
                Binding::ComputeTime => r.diagnostics.last_us,
                Binding::ComputeTimeMax => r.diagnostics.max_us,
                // resolve_get checked the type.
                _ => 0.0,
            }
        })
    }

    /// `fmi2GetInteger`.
    pub fn get_integer(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [i32]>) -> Status {
        self.get_values(Call::GetInteger, VarType::Integer, vr, values, |r, v| {
            match v.binding {
                Binding::IntegerParam(slot) => *slot(&mut r.params, v.at),
                Binding::IntegerInput(slot) => *slot(&mut r.inputs, v.at),
                Binding::IntegerOutput(get) => r.output.map_or(0, |o| get(o, v.at)),
                _ => 0,
            }
        })
    }

    /// `fmi2GetBoolean`.
    pub fn get_boolean(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [fmi2::fmi2Boolean]>) -> Status {
        self.get_values(Call::GetBoolean, VarType::Boolean, vr, values, |r, v| {
            fmi2::fmi2Boolean::from(match v.binding {
                Binding::StepSwitch(slot) | Binding::BooleanParam(slot) => *slot(&mut r.params, v.at),
                Binding::BooleanOutput(get) => r.output.is_some_and(|o| get(o, v.at)),
                _ => false,
            })
        })
    }

    /// `fmi2GetString`: the returned pointers stay valid until the next call on this
    /// instance.
    pub fn get_string(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [fmi2::fmi2String]>) -> Status {
        let call = Call::GetString;
        let (vr, values) = match (vr, values) {
            (Ok(v), Ok(x)) => (v, x),
            (Err(e), _) | (_, Err(e)) => return self.fail(call, e),
        };
        if let Err(s) = self.resolve_get(call, vr, VarType::String) {
            return s;
        }
        self.strings.clear();
        self.strings
            .push(CString::new(self.model.plan.replace('\0', "")).unwrap_or_default());
        for out in values.iter_mut() {
            // `plan` is the only String variable (Binding::Plan).
            *out = self.strings[0].as_ptr();
        }
        Status::Ok
    }

    // ---- set -----------------------------------------------------------------------

    /// Check every value reference of a setter before anything changes.
    fn resolve_set(&self, call: Call, vr: &[u32], ty: VarType) -> Result<(), Status> {
        for &r in vr {
            let v = self.lookup(call, r, ty)?;
            if v.causality == Causality::Output {
                return Err(self.fail(
                    call,
                    format!("variable `{}` is an output and cannot be set", v.name),
                ));
            }
            if self.model.state == State::StepComplete
                && v.causality == Causality::Parameter
                && v.variability == Variability::Fixed
            {
                return Err(self.fail(
                    call,
                    format!(
                        "parameter `{}` is fixed: it can only be set before fmi2ExitInitializationMode",
                        v.name
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Apply a changed parameter set: buffered before initialization ends, given to the
    /// running generator afterwards. `Err` is the log message; nothing was changed then.
    fn apply_params(&mut self, new: ParamValues) -> Result<(), String> {
        if new == self.model.params {
            return Ok(());
        }
        if self.model.state == State::StepComplete {
            let p = new.to_params().map_err(|e| errors::param_error(self.table, &e))?;
            if let Some(g) = self.model.generator.as_mut() {
                g.set_params(p).map_err(|e| errors::param_error(self.table, &e))?;
            }
        } else {
            self.model.stale = true;
        }
        self.model.params = new;
        Ok(())
    }

    /// Common start of every `fmi2Set*`: the argument check and the value references
    /// (known, of type `ty`, settable in this state), in that order.
    fn begin_set<'v, T>(
        &self,
        call: Call,
        vr: Arg<&'v [u32]>,
        values: Arg<T>,
        ty: VarType,
    ) -> Result<(&'v [u32], T), Status> {
        let (vr, values) = match (vr, values) {
            (Ok(v), Ok(x)) => (v, x),
            (Err(e), _) | (_, Err(e)) => return Err(self.fail(call, e)),
        };
        self.resolve_set(call, vr, ty)?;
        Ok((vr, values))
    }

    /// The variables of checked value references, each with its value.
    fn with_values<'a, T>(
        &self,
        vr: &'a [u32],
        values: &'a [T],
    ) -> impl Iterator<Item = (&'static Variable, &'a T)> {
        let table = self.table;
        vr.iter()
            .zip(values)
            .filter_map(move |(r, x)| table.by_vr(*r).map(|v| (v, x)))
    }

    /// `fmi2SetReal`: all or nothing.
    pub fn set_real(&mut self, vr: Arg<&[u32]>, values: Arg<&[f64]>) -> Status {
        let call = Call::SetReal;
        let (vr, values) = match self.begin_set(call, vr, values, VarType::Real) {
            Ok(args) => args,
            Err(s) => return s,
        };
        let mut params = self.model.params;
        let mut inputs = self.model.inputs;
        for (v, x) in self.with_values(vr, values) {
            match v.binding {
                Binding::RealParam(slot) => *slot(&mut params, v.at) = *x,
                Binding::RealInput(slot) => *slot(&mut inputs, v.at) = *x,
                // resolve_set checked type and causality.
                _ => {}
            }
        }
        // A bad velocity command is refused when it is set: the previous one stays in force.
        if let Err(e) = inputs.command().check() {
            return self.fail(call, errors::command_refused(self.table, &e));
        }
        if let Err(msg) = self.apply_params(params) {
            return self.fail(call, msg);
        }
        self.model.inputs = inputs;
        Status::Ok
    }

    /// `fmi2SetInteger`.
    pub fn set_integer(&mut self, vr: Arg<&[u32]>, values: Arg<&[i32]>) -> Status {
        let call = Call::SetInteger;
        let (vr, values) = match self.begin_set(call, vr, values, VarType::Integer) {
            Ok(args) => args,
            Err(s) => return s,
        };
        let mut params = self.model.params;
        let mut inputs = self.model.inputs;
        for (v, x) in self.with_values(vr, values) {
            match v.binding {
                Binding::IntegerParam(slot) => *slot(&mut params, v.at) = *x,
                Binding::IntegerInput(slot) => *slot(&mut inputs, v.at) = *x,
                _ => {}
            }
        }
        // An unknown command mode is refused when it is set (the core's codes).
        if let Err(e) = CommandMode::from_code(i64::from(inputs.command_mode)) {
            return self.fail(call, errors::command_refused(self.table, &e));
        }
        if let Err(msg) = self.apply_params(params) {
            return self.fail(call, msg);
        }
        self.model.inputs = inputs;
        Status::Ok
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(&mut self, vr: Arg<&[u32]>, values: Arg<&[fmi2::fmi2Boolean]>) -> Status {
        let (vr, values) = match self.begin_set(Call::SetBoolean, vr, values, VarType::Boolean) {
            Ok(args) => args,
            Err(s) => return s,
        };
        let mut params = self.model.params;
        let mut core = false;
        for (v, x) in self.with_values(vr, values) {
            match v.binding {
                // Only enters the per-cycle input: no validation, no rebuild needed.
                Binding::StepSwitch(slot) => *slot(&mut params, v.at) = *x != 0,
                Binding::BooleanParam(slot) => {
                    *slot(&mut params, v.at) = *x != 0;
                    core = true;
                }
                _ => {}
            }
        }
        if !core {
            self.model.params = params;
            return Status::Ok;
        }
        match self.apply_params(params) {
            Ok(()) => Status::Ok,
            Err(msg) => self.fail(Call::SetBoolean, msg),
        }
    }

    /// `fmi2SetString`: `plan` before initialization ends is buffered (read at
    /// `fmi2ExitInitializationMode`); during the run it is loaded and replanned at once,
    /// and on any error the old plan keeps running.
    pub fn set_string(&mut self, vr: Arg<&[u32]>, values: Arg<Vec<Option<&CStr>>>) -> Status {
        let call = Call::SetString;
        // `plan` is the only String variable: resolve_set has checked every reference is it.
        let (_, values) = match self.begin_set(call, vr, values, VarType::String) {
            Ok(args) => args,
            Err(s) => return s,
        };
        let mut new_plan = None;
        for (i, x) in values.iter().enumerate() {
            match x {
                Some(s) => new_plan = Some(s.to_string_lossy().into_owned()),
                None => return self.fail(call, format!("argument `value[{i}]` is NULL")),
            }
        }
        let Some(text) = new_plan else { return Status::Ok };
        if self.model.state != State::StepComplete {
            if text != self.model.plan {
                self.model.plan = text;
                self.model.stale = true;
            }
            return Status::Ok;
        }
        let (plan, source) = match self.load_plan(&text) {
            Ok(p) => p,
            Err(msg) => return self.fail(call, format!("{msg}; the old plan keeps running")),
        };
        let Some(g) = self.model.generator.as_mut() else {
            return self.fail(call, "no generator to replan");
        };
        if let Err(e) = g.replan(plan) {
            let msg = errors::generator_error(self.table, &e, &source);
            return self.fail(call, format!("{msg}; the old plan keeps running"));
        }
        self.model.plan = text;
        self.logger.event(|| {
            format!(
                "fmi2SetString: replanned at t = {:?} s from {source}",
                self.model.time
            )
        });
        Status::Ok
    }

    // ---- step ----------------------------------------------------------------------

    /// `fmi2DoStep`: run every control cycle on the grid in `(t, t + h]`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        let call = Call::DoStep;
        let m = &self.model;
        let dt = m.params.dt;
        if !h.is_finite() || h <= 0.0 || h > MAX_COMMUNICATION_STEP {
            return self.fail(
                call,
                format!(
                    "communicationStepSize = {h:?} s must be finite, > 0 and at most {MAX_COMMUNICATION_STEP:?} s (one hour)"
                ),
            );
        }
        if !t.is_finite() || (t - m.time).abs() > TIME_TOLERANCE * dt {
            return self.fail(
                call,
                format!(
                    "currentCommunicationPoint = {t:?} s does not match the FMU time {:?} s (tolerance {:?} s)",
                    m.time,
                    TIME_TOLERANCE * dt
                ),
            );
        }
        let target = ((t + h - m.start_time) / dt + GRID_TOLERANCE).floor();
        let target = if target > 0.0 { target as u64 } else { 0 };
        if target.saturating_sub(m.cycle) > MAX_CYCLES_PER_STEP {
            return self.fail(
                call,
                format!(
                    "communicationStepSize = {h:?} s would run {} control cycles of dt = {dt:?} s, more than {MAX_CYCLES_PER_STEP}",
                    target.saturating_sub(m.cycle)
                ),
            );
        }
        let input = m
            .inputs
            .step_input(m.params.contact_sensing, m.params.positions_connected);
        let threshold = m.params.contact_threshold;
        let log_events = self.logger.enabled(Category::Events);
        let Some(g) = self.model.generator.as_mut() else {
            return self.fail(call, "no generator (internal error)");
        };
        // Refuse bad inputs even when the step is too short to run a cycle.
        if let Err(e) = g.check_input(&input) {
            return self.fail(call, errors::step_refused(self.table, &e));
        }
        let started = Instant::now();
        let first_cycle = self.model.cycle;
        let mut failure: Option<StepError> = None;
        while self.model.cycle < target {
            let before = if log_events { g.output().phase } else { 0 };
            match g.step(&input) {
                Ok(o) => {
                    self.model.cycle += 1;
                    if log_events && o.phase != before {
                        let (phase, time) = (o.phase, o.time);
                        self.logger
                            .event(|| format!("t = {time:?} s: phase {before} -> {phase}"));
                    }
                    self.warnings
                        .after_cycle(&self.logger, o, input.contact_sensing, threshold);
                }
                Err(e) => {
                    failure = Some(e);
                    break;
                }
            }
        }
        self.diagnostics.record(started.elapsed().as_secs_f64() * 1e6);
        let Some(e) = failure else {
            self.model.time = t + h;
            self.model.last_successful_time = self.model.time;
            return Status::Ok;
        };
        if self.model.cycle == first_cycle {
            // The core refused the inputs before the first cycle changed anything.
            return self.fail(call, errors::step_refused(self.table, &e));
        }
        let m = &mut self.model;
        m.last_successful_time = m.start_time + m.cycle as f64 * dt;
        m.time = m.last_successful_time;
        m.state = State::StepFailed;
        m.terminate_requested = true;
        self.logger.log(
            Status::Discard,
            Category::StatusError,
            &format!(
                "fmi2DoStep: control cycle at t = {:?} s failed: {e}; the step stopped there (see fmi2LastSuccessfulTime)",
                self.model.last_successful_time
            ),
        );
        Status::Discard
    }

    /// `fmi2CancelStep` (never legal: steps are synchronous, so the boundary refuses it).
    pub fn cancel_step(&mut self) -> Status {
        Status::Ok
    }

    /// `fmi2GetStatus` and its typed variants. Only `fmi2LastSuccessfulTime` (Real) and
    /// `fmi2Terminated` (Boolean) exist: steps are synchronous, so there is never a pending
    /// step to report on.
    pub fn get_status(&mut self, call: Call, kind: fmi2::fmi2StatusKind, out: StatusOut<'_>) -> Status {
        match (kind, out) {
            (_, StatusOut::Status(Err(e)) | StatusOut::Real(Err(e)) | StatusOut::Integer(Err(e))) => {
                self.fail(call, e)
            }
            (_, StatusOut::Boolean(Err(e)) | StatusOut::String(Err(e))) => self.fail(call, e),
            (fmi2::fmi2StatusKind_fmi2LastSuccessfulTime, StatusOut::Real(Ok(v))) => {
                *v = self.model.last_successful_time;
                Status::Ok
            }
            (fmi2::fmi2StatusKind_fmi2Terminated, StatusOut::Boolean(Ok(v))) => {
                *v = fmi2::fmi2Boolean::from(self.model.terminate_requested);
                Status::Ok
            }
            (fmi2::fmi2StatusKind_fmi2DoStepStatus | fmi2::fmi2StatusKind_fmi2PendingStatus, _) => self.fail(
                call,
                "no asynchronous fmi2DoStep is pending (this FMU never returns fmi2Pending)",
            ),
            (k, _) => self.fail(call, format!("status kind {k} is not provided by this function")),
        }
    }

    /// Functions that are exported but not supported (Model Exchange, derivatives).
    pub fn unsupported(&mut self, call: Call, what: &str) -> Status {
        self.fail(call, what)
    }

    // ---- FMU state -----------------------------------------------------------------

    /// `fmi2GetFMUstate`: a new snapshot, or overwrite `*slot` when it holds one.
    pub fn get_fmu_state(&mut self, slot: Arg<&mut Option<Box<FmuState>>>) -> Status {
        let call = Call::GetFmuState;
        let slot = match slot {
            Ok(s) => s,
            Err(e) => return self.fail(call, e),
        };
        match slot {
            Some(existing) => {
                if let Err(msg) = existing.check() {
                    return self.fail(call, msg);
                }
                existing.set_model(&self.model);
            }
            None => *slot = Some(Box::new(FmuState::new(self.model.clone()))),
        }
        Status::Ok
    }

    /// `fmi2SetFMUstate`: restore a snapshot (including its call-sequence state).
    pub fn set_fmu_state(&mut self, state: Arg<Option<&FmuState>>) -> Status {
        match self.state_and(Call::SetFmuState, state, Ok(())) {
            Ok((st, ())) => {
                self.model.clone_from(st.model());
                Status::Ok
            }
            Err(s) => s,
        }
    }

    /// `fmi2FreeFMUstate`.
    pub fn free_fmu_state(&mut self, slot: Arg<&mut Option<Box<FmuState>>>) -> Status {
        match slot {
            Ok(slot) => {
                if let Some(st) = slot {
                    if let Err(msg) = st.check() {
                        return self.fail(Call::FreeFmuState, msg);
                    }
                }
                *slot = None;
                Status::Ok
            }
            // A NULL pointer to the state pointer: nothing to free.
            Err(_) => Status::Ok,
        }
    }

    /// A non-NULL FMU state of this FMU and a second argument; the errors are checked in
    /// that order (NULL state, bad arguments, foreign state).
    fn state_and<'s, T>(
        &self,
        call: Call,
        state: Arg<Option<&'s FmuState>>,
        other: Arg<T>,
    ) -> Result<(&'s FmuState, T), Status> {
        let (st, x) = match (state, other) {
            (Ok(Some(st)), Ok(x)) => (st, x),
            (Ok(None), _) => return Err(self.fail(call, ArgError::Null("FMUstate"))),
            (Err(e), _) | (_, Err(e)) => return Err(self.fail(call, e)),
        };
        st.check().map_err(|msg| self.fail(call, msg))?;
        Ok((st, x))
    }

    /// `fmi2SerializedFMUstateSize`.
    pub fn serialized_size(&mut self, state: Arg<Option<&FmuState>>, size: Arg<&mut usize>) -> Status {
        let call = Call::SerializedFmuStateSize;
        let (st, size) = match self.state_and(call, state, size) {
            Ok(args) => args,
            Err(s) => return s,
        };
        match snapshot::encoded_len(model_description::guid_of_built_in(), st.model()) {
            Ok(n) => {
                *size = n;
                Status::Ok
            }
            Err(msg) => self.fail(call, msg),
        }
    }

    /// `fmi2SerializeFMUstate`: `bytes` must be at least the size reported by
    /// `fmi2SerializedFMUstateSize`.
    pub fn serialize_fmu_state(&mut self, state: Arg<Option<&FmuState>>, bytes: Arg<&mut [u8]>) -> Status {
        let call = Call::SerializeFmuState;
        let (st, bytes) = match self.state_and(call, state, bytes) {
            Ok(args) => args,
            Err(s) => return s,
        };
        match snapshot::encode(model_description::guid_of_built_in(), st.model(), bytes) {
            Ok(()) => Status::Ok,
            Err(msg) => self.fail(call, msg),
        }
    }

    /// `fmi2DeSerializeFMUstate`: a new snapshot (or overwrite `*slot`).
    pub fn deserialize_fmu_state(
        &mut self,
        bytes: Arg<&[u8]>,
        slot: Arg<&mut Option<Box<FmuState>>>,
    ) -> Status {
        let call = Call::DeSerializeFmuState;
        let (bytes, slot) = match (bytes, slot) {
            (Ok(b), Ok(s)) => (b, s),
            (Err(e), _) | (_, Err(e)) => return self.fail(call, e),
        };
        let decoded = snapshot::decode::<Model>(model_description::guid_of_built_in(), bytes).and_then(|m| {
            m.check_restored()
                .map(|()| m)
                .map_err(|e| format!("serialized FMU state refused: {e}"))
        });
        match decoded {
            Ok(model) => {
                *slot = Some(Box::new(FmuState::new(model)));
                Status::Ok
            }
            Err(msg) => self.fail(call, msg),
        }
    }
}

/// What a getter reads: copies of the buffers (the bindings address them mutably), the
/// generator's output and the compute time.
struct Reader<'a> {
    params: ParamValues,
    inputs: Inputs,
    output: Option<&'a Output>,
    diagnostics: Diagnostics,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Regression: the tag check of a foreign pointer (`fmi2Terminate` on a 256-byte buffer
    /// in tests/fmu_master.rs) read the tag where Rust's layout had put it, past the end of
    /// the buffer once the model grew (SIGSEGV). `repr(C)` keeps it in the first word.
    #[test]
    fn the_tags_are_the_first_words() {
        assert_eq!(std::mem::offset_of!(Instance, magic), 0);
        assert_eq!(std::mem::offset_of!(FmuState, magic), 0);
        assert!(
            std::mem::size_of::<Instance>() > 256,
            "the case the regression is about"
        );
    }
}
